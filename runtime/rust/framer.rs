//! Packets out of a byte stream: a [`Framer`] is fed bytes in chunks of any
//! size (one byte at a time included) and reports, in stream order, each
//! packet it finds ([`Event::Packet`]: its stream offset and bytes, header to
//! CRC, for [`decode`](crate::decode)) and each range of bytes it skipped
//! ([`Event::Skipped`], with a [`SkipReason`]). `FrameReader` (feature
//! `std`) does the same over a `std::io::Read`.
//!
//! It resynchronises as DUNE does: it looks for [`SYNC`] in either byte
//! order, reads the size field, checks the CRC-16, and on any failure moves
//! ONE byte on, so a good packet after garbage, a bad CRC or a packet cut
//! short is never lost. The rules, which every backend's framer follows:
//!
//! - A candidate starts where two bytes are the sync number in either byte
//!   order. Its size field gives the packet length `20 + size + 2`; a
//!   candidate longer than the framer's maximum is no packet (its first byte
//!   is skipped). One whose CRC matches is a packet, and the scan goes on
//!   after it; one whose CRC does not is rejected (`bad_crc`), and the scan
//!   goes on at its second byte. At the end of the stream a candidate without
//!   all its bytes (even a lone last byte that starts a sync) is rejected
//!   (`truncated`).
//! - A rejected candidate claims its extent (to its announced end; for
//!   `truncated` to the end of the stream): a skipped byte inside a claim has
//!   the claim's reason, any other is `garbage`. A candidate rejected inside a
//!   claim extends it and keeps its reason; a packet ends the claim.
//! - Adjacent skipped bytes of one reason are one range, reported when it is
//!   complete, so the events do not depend on how the stream was cut.
//!
//! The framer holds at most one maximum-size packet of bytes.

use alloc::vec::Vec;

use crate::crc::crc16;
use crate::packet::{FOOTER_SIZE, HEADER_SIZE, MAX_PACKET_SIZE, SYNC};

/// Bytes of a candidate needed to read its size field.
const SIZE_END: usize = 6;

/// Why the framer skipped a range of bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SkipReason {
    /// No packet starts there.
    Garbage,
    /// A candidate (and what it announced) whose CRC-16 did not match.
    BadCrc,
    /// A candidate the stream ended inside.
    Truncated,
}

impl SkipReason {
    /// The reason's name: `garbage`, `bad_crc` or `truncated`.
    pub const fn as_str(self) -> &'static str {
        match self {
            SkipReason::Garbage => "garbage",
            SkipReason::BadCrc => "bad_crc",
            SkipReason::Truncated => "truncated",
        }
    }
}

/// What the framer found in the stream.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Event {
    /// A packet: its stream offset and its bytes, header to CRC.
    Packet {
        /// Stream offset of its first byte.
        offset: u64,
        /// The whole packet.
        data: Vec<u8>,
    },
    /// Bytes the framer skipped.
    Skipped {
        /// Stream offset of the first byte skipped.
        offset: u64,
        /// How many bytes.
        length: u64,
        /// Why.
        reason: SkipReason,
    },
}

impl Event {
    /// The stream offset of the event's first byte.
    pub fn offset(&self) -> u64 {
        match self {
            Event::Packet { offset, .. } | Event::Skipped { offset, .. } => *offset,
        }
    }

    /// How many bytes of the stream the event covers.
    pub fn length(&self) -> u64 {
        match self {
            Event::Packet { data, .. } => data.len() as u64,
            Event::Skipped { length, .. } => *length,
        }
    }
}

/// Finds packets in a byte stream fed in chunks of any size; see the module.
#[derive(Debug, Clone)]
pub struct Framer {
    max: usize,
    lo: u8,
    hi: u8,
    /// Bytes not decided yet (at most `max`).
    buf: Vec<u8>,
    /// Stream offset of `buf[0]`.
    base: u64,
    fed: u64,
    claim_end: u64,
    claim_reason: SkipReason,
    /// The skipped range not reported yet (length 0: none).
    pending: (u64, u64, SkipReason),
}

impl Default for Framer {
    fn default() -> Self {
        Self::new()
    }
}

impl Framer {
    /// A framer for packets of up to [`MAX_PACKET_SIZE`] bytes.
    pub fn new() -> Self {
        Self::with_max_packet(MAX_PACKET_SIZE)
    }

    /// A framer for packets of up to `max_packet` bytes (clamped to
    /// `22..=65535`): a longer candidate is garbage.
    pub fn with_max_packet(max_packet: usize) -> Self {
        Framer {
            max: max_packet.clamp(HEADER_SIZE + FOOTER_SIZE, MAX_PACKET_SIZE),
            lo: SYNC.to_le_bytes()[0],
            hi: SYNC.to_le_bytes()[1],
            buf: Vec::new(),
            base: 0,
            fed: 0,
            claim_end: 0,
            claim_reason: SkipReason::Garbage,
            pending: (0, 0, SkipReason::Garbage),
        }
    }

    /// Bytes fed so far: the stream offset of the next byte fed.
    pub fn offset(&self) -> u64 {
        self.fed
    }

    /// Bytes held, not decided yet (at most the maximum packet size).
    pub fn buffered(&self) -> usize {
        self.buf.len()
    }

    /// Feeds bytes; appends the events they complete to `out`, in order.
    pub fn feed(&mut self, data: &[u8], out: &mut Vec<Event>) {
        self.fed += data.len() as u64;
        let mut rest = data;
        while !rest.is_empty() {
            if self.buf.is_empty() {
                // nothing held: scan the caller's bytes where they are, keep the tail
                let used = self.scan(rest, false, out);
                self.buf.extend_from_slice(&rest[used..]);
                self.base += used as u64;
                return;
            }
            let take = rest.len().min(self.max - self.buf.len());
            self.buf.extend_from_slice(&rest[..take]);
            rest = &rest[take..];
            let buf = core::mem::take(&mut self.buf);
            let used = self.scan(&buf, false, out);
            self.buf = buf;
            self.buf.drain(..used);
            self.base += used as u64;
        }
    }

    /// Ends the stream: what is held is scanned once more (a candidate
    /// without all its bytes is `truncated`) and the events are appended to
    /// `out`. The framer is then empty; a further `feed` goes on at the same
    /// offset.
    pub fn finish(&mut self, out: &mut Vec<Event>) {
        let buf = core::mem::take(&mut self.buf);
        let used = self.scan(&buf, true, out);
        debug_assert_eq!(used, buf.len());
        self.base += used as u64;
        self.buf = buf;
        self.buf.clear();
        self.flush(out);
        self.claim_end = 0;
    }

    /// The sync's byte order at `v[j..]`: `Some(true)` little-endian.
    fn sync_at(&self, v: &[u8], j: usize) -> Option<bool> {
        match (v.get(j), v.get(j + 1)) {
            (Some(&a), Some(&b)) if a == self.lo && b == self.hi => Some(true),
            (Some(&a), Some(&b)) if a == self.hi && b == self.lo => Some(false),
            _ => None,
        }
    }

    /// Decides what it can of `v` (at stream offset `self.base`); returns the
    /// index of the first byte not decided (`v.len()` when `last`).
    fn scan(&mut self, v: &[u8], last: bool, out: &mut Vec<Event>) -> usize {
        let n = v.len();
        let base = self.base;
        let mut i = 0;
        while i < n {
            // the next sync at or after i
            let mut j = i;
            let little = loop {
                if j + 1 >= n {
                    break None;
                }
                if let Some(order) = self.sync_at(v, j) {
                    break Some(order);
                }
                j += 1;
            };
            let Some(little) = little else {
                // no sync in v[i..]; the last byte may start one
                let end = n - 1;
                if v[end] == self.lo || v[end] == self.hi {
                    self.skip(base + i as u64, base + end as u64, out);
                    if !last {
                        return end;
                    }
                    self.reject(
                        base + end as u64,
                        SkipReason::Truncated,
                        base + n as u64,
                        out,
                    );
                } else {
                    self.skip(base + i as u64, base + n as u64, out);
                }
                return n;
            };
            self.skip(base + i as u64, base + j as u64, out);
            let at = base + j as u64;
            let avail = n - j;
            if avail < SIZE_END {
                if !last {
                    return j;
                }
                self.reject(at, SkipReason::Truncated, base + n as u64, out);
                i = j + 1;
                continue;
            }
            let u16_at = |k: usize| u16_at(v, k, little);
            let size = usize::from(u16_at(j + 4));
            let total = HEADER_SIZE + size + FOOTER_SIZE;
            if total > self.max {
                self.skip(at, at + 1, out);
                i = j + 1;
                continue;
            }
            if avail < total {
                if !last {
                    return j;
                }
                self.reject(at, SkipReason::Truncated, base + n as u64, out);
                i = j + 1;
                continue;
            }
            let end = j + HEADER_SIZE + size;
            if crc16(&v[j..end]) == u16_at(end) {
                self.flush(out);
                out.push(Event::Packet {
                    offset: at,
                    data: v[j..j + total].to_vec(),
                });
                self.claim_end = 0;
                i = j + total;
            } else {
                self.reject(at, SkipReason::BadCrc, at + total as u64, out);
                i = j + 1;
            }
        }
        n
    }

    /// The candidate at stream offset `at` is no packet: it claims up to `end`.
    fn reject(&mut self, at: u64, reason: SkipReason, end: u64, out: &mut Vec<Event>) {
        if at < self.claim_end {
            self.claim_end = self.claim_end.max(end);
        } else {
            self.claim_reason = reason;
            self.claim_end = end;
        }
        self.skip(at, at + 1, out);
    }

    /// Stream bytes `start..stop` are skipped.
    fn skip(&mut self, mut start: u64, stop: u64, out: &mut Vec<Event>) {
        if start < self.claim_end {
            let cut = stop.min(self.claim_end);
            self.add(start, cut, self.claim_reason, out);
            start = cut;
        }
        if start < stop {
            self.add(start, stop, SkipReason::Garbage, out);
        }
    }

    fn add(&mut self, start: u64, stop: u64, reason: SkipReason, out: &mut Vec<Event>) {
        if start >= stop {
            return;
        }
        let (p_start, p_len, p_reason) = self.pending;
        if p_len > 0 && p_reason == reason && p_start + p_len == start {
            self.pending.1 += stop - start;
            return;
        }
        self.flush(out);
        self.pending = (start, stop - start, reason);
    }

    fn flush(&mut self, out: &mut Vec<Event>) {
        let (offset, length, reason) = self.pending;
        if length > 0 {
            out.push(Event::Skipped {
                offset,
                length,
                reason,
            });
            self.pending.1 = 0;
        }
    }
}

/// The events of a [`std::io::Read`], read `chunk` bytes at a time (64 KiB
/// by default); the end of the reader is the end of the stream.
#[cfg(feature = "std")]
#[derive(Debug)]
pub struct FrameReader<R> {
    inner: R,
    framer: Framer,
    chunk: Vec<u8>,
    ready: alloc::collections::VecDeque<Event>,
    scratch: Vec<Event>,
    done: bool,
}

#[cfg(feature = "std")]
impl<R: std::io::Read> FrameReader<R> {
    /// A reader of `inner` with a framer for packets of any size.
    pub fn new(inner: R) -> Self {
        Self::with_framer(inner, Framer::new(), 1 << 16)
    }

    /// A reader of `inner` through `framer`, reading `chunk` bytes at a time.
    pub fn with_framer(inner: R, framer: Framer, chunk: usize) -> Self {
        FrameReader {
            inner,
            framer,
            chunk: alloc::vec![0; chunk.max(1)],
            ready: alloc::collections::VecDeque::new(),
            scratch: Vec::new(),
            done: false,
        }
    }

    /// The framer (its offset: bytes read so far).
    pub fn framer(&self) -> &Framer {
        &self.framer
    }

    /// The reader back.
    pub fn into_inner(self) -> R {
        self.inner
    }
}

#[cfg(feature = "std")]
impl<R: std::io::Read> Iterator for FrameReader<R> {
    type Item = std::io::Result<Event>;

    fn next(&mut self) -> Option<Self::Item> {
        loop {
            if let Some(e) = self.ready.pop_front() {
                return Some(Ok(e));
            }
            if self.done {
                return None;
            }
            let n = match self.inner.read(&mut self.chunk) {
                Ok(n) => n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                Err(e) => return Some(Err(e)),
            };
            if n == 0 {
                self.done = true;
                self.framer.finish(&mut self.scratch);
            } else {
                self.framer.feed(&self.chunk[..n], &mut self.scratch);
            }
            self.ready.extend(self.scratch.drain(..));
        }
    }
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;
    use alloc::vec;
    use proptest::prelude::*;

    /// A packet of `payload` in the given byte order, CRC included.
    fn packet(payload: &[u8], little: bool) -> Vec<u8> {
        let u16b = |x: u16| {
            if little {
                x.to_le_bytes()
            } else {
                x.to_be_bytes()
            }
        };
        let mut p = Vec::new();
        p.extend_from_slice(&u16b(SYNC));
        p.extend_from_slice(&u16b(7));
        p.extend_from_slice(&u16b(payload.len() as u16));
        p.extend_from_slice(&[0; 14]);
        p.extend_from_slice(payload);
        let crc = crc16(&p);
        p.extend_from_slice(&u16b(crc));
        p
    }

    fn events(stream: &[u8], chunk: usize) -> Vec<Event> {
        let mut f = Framer::new();
        let mut out = Vec::new();
        for c in stream.chunks(chunk.max(1)) {
            f.feed(c, &mut out);
            assert!(f.buffered() <= MAX_PACKET_SIZE);
        }
        f.finish(&mut out);
        out
    }

    /// Checks the events cover the stream in order, byte for byte.
    fn assert_tiles(stream: &[u8], evs: &[Event]) {
        let mut at = 0u64;
        for e in evs {
            assert_eq!(e.offset(), at, "{evs:?}");
            if let Event::Packet { offset, data } = e {
                let o = *offset as usize;
                assert_eq!(&stream[o..o + data.len()], &data[..]);
            }
            at += e.length();
        }
        assert_eq!(at, stream.len() as u64);
    }

    #[test]
    fn garbage_bad_crc_and_truncated() {
        let good = packet(b"hello", true);
        let big = packet(b"world!", false);
        let mut bad = packet(b"oops", true);
        let last = bad.len() - 1;
        bad[last] ^= 1;
        let mut s = vec![1, 2, 3];
        s.extend_from_slice(&good);
        s.extend_from_slice(&bad);
        s.extend_from_slice(&big);
        s.extend_from_slice(&good[..10]);
        for chunk in [1, 2, 5, 1000] {
            let evs = events(&s, chunk);
            assert_tiles(&s, &evs);
            let kinds: Vec<_> = evs
                .iter()
                .map(|e| match e {
                    Event::Packet { .. } => "packet",
                    Event::Skipped { reason, .. } => reason.as_str(),
                })
                .collect();
            assert_eq!(
                kinds,
                ["garbage", "packet", "bad_crc", "packet", "truncated"]
            );
        }
    }

    #[test]
    fn zeros_and_one_max_packet() {
        let evs = events(&vec![0u8; 200_000], 4096);
        assert_eq!(
            evs,
            [Event::Skipped {
                offset: 0,
                length: 200_000,
                reason: SkipReason::Garbage
            }]
        );
        let max = packet(&vec![0x78; MAX_PACKET_SIZE - 22], true);
        for chunk in [1, 7, 65535, 1 << 20] {
            let evs = events(&max, chunk);
            assert_eq!(evs.len(), 1);
            assert_eq!(
                evs[0],
                Event::Packet {
                    offset: 0,
                    data: max.clone()
                }
            );
        }
    }

    #[test]
    fn reader_over_read() {
        let good = packet(b"abc", false);
        let mut s = vec![0x54];
        s.extend_from_slice(&good);
        s.extend_from_slice(&good);
        let evs: Vec<Event> = FrameReader::with_framer(&s[..], Framer::new(), 3)
            .map(|e| e.unwrap())
            .collect();
        assert_eq!(evs, events(&s, 1 << 16));
        assert_eq!(evs.len(), 3);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// Garbage spliced in anywhere, any chunk size: every packet is found
        /// at its offset, the events tile the stream, and chunking changes
        /// nothing.
        #[test]
        fn never_loses_a_packet(
            payloads in proptest::collection::vec((proptest::collection::vec(any::<u8>(), 0..40), any::<bool>()), 1..8),
            garbage in proptest::collection::vec(proptest::collection::vec(any::<u8>(), 0..30), 9),
            chunk in 1usize..50,
        ) {
            let mut s = Vec::new();
            let mut placed = Vec::new();
            for (k, (payload, little)) in payloads.iter().enumerate() {
                s.extend_from_slice(&garbage[k]);
                let p = packet(payload, *little);
                placed.push((s.len() as u64, p.clone()));
                s.extend_from_slice(&p);
            }
            s.extend_from_slice(&garbage[8]);
            let evs = events(&s, chunk);
            assert_tiles(&s, &evs);
            prop_assert_eq!(&evs, &events(&s, s.len().max(1)));
            let found: Vec<(u64, Vec<u8>)> = evs.iter().filter_map(|e| match e {
                Event::Packet { offset, data } => Some((*offset, data.clone())),
                _ => None,
            }).collect();
            for p in &placed {
                // a packet can be lost only to a false candidate whose CRC
                // matches (about 1 in 65536 per false sync): a packet found
                // over it
                let over = |f: &(u64, Vec<u8>)| f.0 < p.0 + p.1.len() as u64 && p.0 < f.0 + f.1.len() as u64;
                prop_assert!(found.contains(p) || found.iter().any(over), "lost the packet at {}", p.0);
            }
        }
    }
}

/// The `u16` at `k` in `v`, in a packet's byte order (little-endian or not).
#[inline(always)]
pub(crate) fn u16_at(v: &[u8], k: usize, little: bool) -> u16 {
    let b = [v[k], v[k + 1]];
    if little {
        u16::from_le_bytes(b)
    } else {
        u16::from_be_bytes(b)
    }
}
