//! `Text`, the value of a plaintext field: a byte string that decoding never
//! changes. Most IMC text is short ASCII (names, ids, `key=value;` tuples), so
//! the bytes live inline up to [`SmallBytes::INLINE`] (30) bytes and on the heap
//! only past that: decoding a message of short texts allocates nothing for them.

use alloc::string::String;
use alloc::vec::Vec;
use core::cmp::Ordering;
use core::fmt;
use core::hash::{Hash, Hasher};
use core::ops::Deref;

/// A byte string stored inline when short, on the heap when long.
#[derive(Clone)]
pub struct SmallBytes(Repr);

#[derive(Clone)]
enum Repr {
    Inline(u8, [u8; SmallBytes::INLINE]),
    Heap(Vec<u8>),
}

impl SmallBytes {
    /// The most bytes kept without allocating.
    pub const INLINE: usize = 30;

    /// An empty byte string.
    pub const fn new() -> Self {
        Self(Repr::Inline(0, [0; Self::INLINE]))
    }

    /// A copy of `b`.
    pub fn from_slice(b: &[u8]) -> Self {
        if b.len() <= Self::INLINE {
            let mut buf = [0; Self::INLINE];
            buf[..b.len()].copy_from_slice(b);
            Self(Repr::Inline(b.len() as u8, buf))
        } else {
            Self(Repr::Heap(b.to_vec()))
        }
    }

    /// A copy of the first `len` bytes of `src` (`len <= src.len()`). When
    /// `src` has room, a short string is copied as one fixed-size block, which
    /// compiles to a few moves instead of a call.
    #[inline(always)]
    pub fn from_prefix(src: &[u8], len: usize) -> Self {
        match src.get(..Self::INLINE) {
            Some(block) if len <= Self::INLINE => {
                let mut buf = [0; Self::INLINE];
                // The bytes past `len` (the rest of the same payload) are
                // never shown: every view, comparison and hash stops at `len`.
                buf.copy_from_slice(block);
                Self(Repr::Inline(len as u8, buf))
            }
            _ => Self::from_slice(&src[..len.min(src.len())]),
        }
    }

    /// Replace the bytes with the first `len` of `src` (`len <= src.len()`),
    /// keeping the heap buffer when there is one and the new bytes need it.
    #[inline(always)]
    pub fn assign_prefix(&mut self, src: &[u8], len: usize) {
        match (&mut self.0, src.get(..Self::INLINE)) {
            // Inline stays inline: one fixed-size block copy, as in `from_prefix`.
            (Repr::Inline(n, buf), Some(block)) if len <= Self::INLINE => {
                buf.copy_from_slice(block);
                *n = len as u8;
            }
            (Repr::Heap(v), _) if len > Self::INLINE => {
                v.clear();
                v.extend_from_slice(&src[..len.min(src.len())]);
            }
            _ => *self = Self::from_prefix(src, len),
        }
    }

    /// The inline buffer and the length, when the bytes are inline: the
    /// buffer's bytes past the length are initialised but mean nothing.
    #[inline(always)]
    pub(crate) fn inline_block(&self) -> Option<(&[u8; Self::INLINE], usize)> {
        match &self.0 {
            Repr::Inline(n, buf) => Some((buf, usize::from(*n))),
            Repr::Heap(_) => None,
        }
    }

    /// The bytes.
    pub fn as_slice(&self) -> &[u8] {
        match &self.0 {
            Repr::Inline(n, buf) => &buf[..usize::from(*n)],
            Repr::Heap(v) => v,
        }
    }

    /// Remove every byte.
    pub fn clear(&mut self) {
        match &mut self.0 {
            Repr::Inline(n, _) => *n = 0,
            Repr::Heap(v) => v.clear(),
        }
    }

    /// Append bytes.
    pub fn extend_from_slice(&mut self, more: &[u8]) {
        match &mut self.0 {
            Repr::Inline(n, buf) => {
                let len = usize::from(*n);
                if len + more.len() <= Self::INLINE {
                    buf[len..len + more.len()].copy_from_slice(more);
                    *n = (len + more.len()) as u8;
                } else {
                    let mut v = Vec::with_capacity(len + more.len());
                    v.extend_from_slice(&buf[..len]);
                    v.extend_from_slice(more);
                    self.0 = Repr::Heap(v);
                }
            }
            Repr::Heap(v) => v.extend_from_slice(more),
        }
    }

    /// Append one byte.
    pub fn push(&mut self, b: u8) {
        self.extend_from_slice(&[b]);
    }

    /// The bytes as a `Vec`.
    pub fn into_vec(self) -> Vec<u8> {
        match self.0 {
            Repr::Inline(n, buf) => buf[..usize::from(n)].to_vec(),
            Repr::Heap(v) => v,
        }
    }
}

impl Default for SmallBytes {
    fn default() -> Self {
        Self::new()
    }
}

impl Deref for SmallBytes {
    type Target = [u8];

    fn deref(&self) -> &[u8] {
        self.as_slice()
    }
}

impl PartialEq for SmallBytes {
    fn eq(&self, other: &Self) -> bool {
        self.as_slice() == other.as_slice()
    }
}

impl Eq for SmallBytes {}

impl PartialOrd for SmallBytes {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for SmallBytes {
    fn cmp(&self, other: &Self) -> Ordering {
        self.as_slice().cmp(other.as_slice())
    }
}

impl Hash for SmallBytes {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.as_slice().hash(state);
    }
}

impl fmt::Debug for SmallBytes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "\"{}\"", self.as_slice().escape_ascii())
    }
}

impl From<Vec<u8>> for SmallBytes {
    fn from(v: Vec<u8>) -> Self {
        if v.len() <= Self::INLINE {
            Self::from_slice(&v)
        } else {
            Self(Repr::Heap(v))
        }
    }
}

/// The bytes of a plaintext field, kept exactly as they came off the wire.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Text(pub SmallBytes);

impl Text {
    /// An empty text.
    pub const fn new() -> Self {
        Self(SmallBytes::new())
    }

    /// The bytes.
    pub fn as_bytes(&self) -> &[u8] {
        self.0.as_slice()
    }

    /// The text as UTF-8, if it is.
    pub fn as_str(&self) -> Option<&str> {
        core::str::from_utf8(self.as_bytes()).ok()
    }

    /// The bytes read as Latin-1: one char U+0000..U+00FF per byte, so every
    /// byte string has exactly one reading (what the canonical JSON shows).
    pub fn to_latin1(&self) -> String {
        self.as_bytes().iter().map(|&b| char::from(b)).collect()
    }

    /// The bytes as a `Vec`.
    pub fn into_bytes(self) -> Vec<u8> {
        self.0.into_vec()
    }

    /// The number of bytes.
    pub fn len(&self) -> usize {
        self.as_bytes().len()
    }

    /// Whether there are no bytes.
    pub fn is_empty(&self) -> bool {
        self.as_bytes().is_empty()
    }
}

impl fmt::Debug for Text {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(&self.0, f)
    }
}

impl fmt::Display for Text {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.as_bytes().escape_ascii())
    }
}

impl From<&str> for Text {
    fn from(s: &str) -> Self {
        Self(SmallBytes::from_slice(s.as_bytes()))
    }
}

impl From<String> for Text {
    fn from(s: String) -> Self {
        Self(SmallBytes::from(s.into_bytes()))
    }
}

impl From<Vec<u8>> for Text {
    fn from(b: Vec<u8>) -> Self {
        Self(SmallBytes::from(b))
    }
}

impl From<&[u8]> for Text {
    fn from(b: &[u8]) -> Self {
        Self(SmallBytes::from_slice(b))
    }
}

impl AsRef<[u8]> for Text {
    fn as_ref(&self) -> &[u8] {
        self.as_bytes()
    }
}

impl PartialEq<str> for Text {
    fn eq(&self, other: &str) -> bool {
        self.as_bytes() == other.as_bytes()
    }
}

impl PartialEq<&str> for Text {
    fn eq(&self, other: &&str) -> bool {
        self.as_bytes() == other.as_bytes()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_and_long_texts_keep_their_bytes() {
        let mut t = SmallBytes::new();
        for i in 0..40u8 {
            t.push(i);
            assert_eq!(t.as_slice(), (0..=i).collect::<Vec<u8>>().as_slice());
        }
        t.clear();
        assert!(t.is_empty());
        assert_eq!(Text::from(&[0xFFu8, 0][..]).as_bytes(), &[0xFF, 0]);
        assert_eq!(Text::from("a"), Text::from(alloc::vec![b'a']));
    }
}
