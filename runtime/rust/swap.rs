//! The other byte order. The decoders are compiled once, for little-endian
//! payloads: a big-endian payload is copied, its numbers are swapped into
//! little-endian order in the copy, and the copy is decoded as a little-endian
//! one. (Compiled once per byte order, the decoders were half the crate's
//! code.)
//!
//! The swap walks the fields as the decoder reads them, by each message's
//! plan (data: steps and counts, which `message::swaps_of` gives by id), and stops where
//! the payload is malformed: a field past its end, an inline message of an id
//! the spec lacks, nesting past the limit. The decoder then fails at that
//! point or before it, having read only bytes the walk swapped, so a
//! big-endian packet decodes, and fails, exactly as the little-endian one of
//! the same values does.

use alloc::vec::Vec;

use crate::packet::NULL_ID;

// The steps of a message's swap plan (`message::swaps_of`), each followed by a
// count: of fields, and for KEEP also of bytes.

/// One-byte fields: left as they are.
pub(crate) const KEEP: u8 = 0;
/// Two-byte numbers.
pub(crate) const TWO: u8 = 1;
/// Four-byte numbers.
pub(crate) const FOUR: u8 = 2;
/// Eight-byte numbers.
pub(crate) const EIGHT: u8 = 3;
/// Plaintext or rawdata fields: a u16 length, then that many bytes.
pub(crate) const SIZED: u8 = 4;
/// Inline message fields: a u16 id (or null), then that message's fields.
pub(crate) const INLINE: u8 = 5;
/// Message-lists: a u16 count, then each element as an inline message.
pub(crate) const LIST: u8 = 6;

/// Payloads up to this size are swapped in a buffer on the stack.
pub(crate) const STACK_SIZE: usize = 256;

/// Swap the big-endian payload `b` of message `id` into little-endian order
/// in place, as far as it is well formed (see the module's doc). An id the
/// spec lacks leaves it as it is: the decoder refuses that id first.
#[inline]
pub(crate) fn to_little(id: u16, b: &mut [u8], max_depth: usize) {
    if let Some(plan) = crate::message::swaps_of(id) {
        let _ = fields(b, plan, 1, max_depth);
    }
}

/// `f` of a little-endian copy of the big-endian fields `b` of message `id`.
pub(crate) fn with_little<R>(id: u16, b: &[u8], max_depth: usize, f: impl FnOnce(&[u8]) -> R) -> R {
    let mut stack = [0u8; STACK_SIZE];
    let mut heap = Vec::new();
    let copy = match stack.get_mut(..b.len()) {
        Some(s) => s,
        None => {
            heap.extend_from_slice(b);
            &mut heap[..]
        }
    };
    copy.copy_from_slice(b);
    to_little(id, copy, max_depth);
    f(copy)
}

/// The fields of `plan` at the start of `b`, at nesting `depth`, swapped: the
/// bytes they take, or `None` where the walk stops.
fn fields(b: &mut [u8], plan: &[u8], depth: usize, max_depth: usize) -> Option<usize> {
    let mut at = 0;
    for step in plan.chunks_exact(2) {
        let n = step[1];
        at = match step[0] {
            KEEP => at + usize::from(n),
            TWO => numbers::<2>(b, at, n, |c| {
                *c = u16::from_be_bytes(*c).to_le_bytes();
            })?,
            FOUR => numbers::<4>(b, at, n, |c| {
                *c = u32::from_be_bytes(*c).to_le_bytes();
            })?,
            EIGHT => numbers::<8>(b, at, n, |c| {
                *c = u64::from_be_bytes(*c).to_le_bytes();
            })?,
            SIZED => {
                for _ in 0..n {
                    at += 2 + usize::from(prefix(b, at)?);
                }
                at
            }
            INLINE => {
                for _ in 0..n {
                    at = inline(b, at, depth, max_depth)?;
                }
                at
            }
            LIST => {
                for _ in 0..n {
                    let count = prefix(b, at)?;
                    at += 2;
                    for _ in 0..count {
                        at = inline(b, at, depth, max_depth)?;
                    }
                }
                at
            }
            _ => return None,
        };
    }
    Some(at)
}

/// Swap `n` numbers of `N` bytes at `at`, or as many as `b` holds whole and
/// `None` when that is fewer: where they end.
#[inline(always)]
fn numbers<const N: usize>(
    b: &mut [u8],
    at: usize,
    n: u8,
    swap: impl Fn(&mut [u8; N]),
) -> Option<usize> {
    let end = at + N * usize::from(n);
    let (chunks, _) = b.get_mut(at..)?.as_chunks_mut::<N>();
    let whole = chunks.len() >= usize::from(n);
    for c in chunks.iter_mut().take(usize::from(n)) {
        swap(c);
    }
    whole.then_some(end)
}

/// The u16 at `at`, swapped in place: its value.
#[inline(always)]
fn prefix(b: &mut [u8], at: usize) -> Option<u16> {
    let c = b.get_mut(at..)?.first_chunk_mut::<2>()?;
    let v = u16::from_be_bytes(*c);
    *c = v.to_le_bytes();
    Some(v)
}

/// The inline message at `at` (its id, then its fields) of a message at
/// `depth`, swapped: where it ends.
fn inline(b: &mut [u8], at: usize, depth: usize, max_depth: usize) -> Option<usize> {
    let id = prefix(b, at)?;
    let start = at + 2;
    if id == NULL_ID {
        return Some(start);
    }
    if depth + 1 > max_depth {
        return None;
    }
    let plan = crate::message::swaps_of(id)?;
    Some(start + fields(b.get_mut(start..)?, plan, depth + 1, max_depth)?)
}
