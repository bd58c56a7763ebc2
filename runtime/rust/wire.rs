//! Byte order and the bounds-checked cursors that read and write a payload.

use alloc::vec::Vec;

use crate::error::{Error, ErrorKind};
use crate::text::{SmallBytes, Text};

/// The byte order of every multi-byte value of a packet, CRC included.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ByteOrder {
    /// Least significant byte first (what encoders write by default).
    #[default]
    Little,
    /// Most significant byte first.
    Big,
}

macro_rules! reader_methods {
    ($($name:ident: $ty:ty),* $(,)?) => {
        $(
            #[doc = concat!("Read one `", stringify!($ty), "`.")]
            #[inline(always)]
            pub fn $name(&mut self) -> Result<$ty, Error> {
                let b = self.array()?;
                if self.big {
                    other_order();
                    return Ok(<$ty>::from_be_bytes(b));
                }
                Ok(<$ty>::from_le_bytes(b))
            }
        )*
    };
}

macro_rules! writer_methods {
    ($($name:ident: $ty:ty),* $(,)?) => {
        $(
            #[doc = concat!("Write one `", stringify!($ty), "`.")]
            #[inline(always)]
            pub fn $name(&mut self, v: $ty) -> Result<(), Error> {
                self.array(if self.big { v.to_be_bytes() } else { v.to_le_bytes() })
            }
        )*
    };
}

/// Marks the big-endian side of a read as the less likely one, so that the
/// compiler keeps a branch there (predicted, off the data's path) rather than
/// a conditional move: a length read chooses where the next field starts, and
/// a conditional move put its two cycles on that chain of dependent reads.
#[cold]
#[inline(always)]
fn other_order() {}

/// A cursor over a payload being decoded in either byte order. Every read
/// checks the bounds and fails with `bad_payload` past the end.
///
/// The order is a run-time value, as the [`Writer`]'s is: the decoders are
/// compiled once for both orders (compiled once per order, they were half
/// the crate's code), each read of a number testing it.
#[derive(Debug, Clone)]
pub struct Reader<'a> {
    /// The bytes not read yet: a read is one length check, then a split.
    rest: &'a [u8],
    max_depth: usize,
    big: bool,
}

impl<'a> Reader<'a> {
    /// A reader over `buf` in `order`, refusing inline nesting past `max_depth`.
    pub fn new(buf: &'a [u8], order: ByteOrder, max_depth: usize) -> Self {
        Self {
            rest: buf,
            max_depth,
            big: order == ByteOrder::Big,
        }
    }

    /// The deepest inline nesting this reader accepts.
    pub fn max_depth(&self) -> usize {
        self.max_depth
    }

    /// The bytes not read yet.
    pub fn rest(&self) -> &'a [u8] {
        self.rest
    }

    /// A reader over the next `N` bytes, taken off this one with a single
    /// bounds check. The generated decoders read a run of fixed-size fields
    /// through it: its length is a constant, so the compiler drops the checks
    /// of the reads that follow.
    #[inline(always)]
    pub fn take<const N: usize>(&mut self) -> Result<Self, Error> {
        Ok(Self {
            rest: self.advance(N)?,
            max_depth: self.max_depth,
            big: self.big,
        })
    }

    /// The next `n` bytes, stepped over, or an error when the payload ends first.
    #[inline(always)]
    fn advance(&mut self, n: usize) -> Result<&'a [u8], Error> {
        match self.rest.split_at_checked(n) {
            Some((head, tail)) => {
                self.rest = tail;
                Ok(head)
            }
            None => Err(Error::past_end()),
        }
    }

    #[inline(always)]
    fn array<const N: usize>(&mut self) -> Result<[u8; N], Error> {
        match self.rest.split_first_chunk::<N>() {
            Some((head, tail)) => {
                self.rest = tail;
                Ok(*head)
            }
            None => Err(Error::past_end()),
        }
    }

    reader_methods!(
        u8: u8, i8: i8, u16: u16, i16: i16, u32: u32, i32: i32, i64: i64, f32: f32, f64: f64,
    );

    /// Read a u16 length, then that many bytes (rawdata, plaintext).
    #[inline]
    pub fn bytes(&mut self) -> Result<&'a [u8], Error> {
        let n = usize::from(self.u16()?);
        self.advance(n)
    }

    /// Read a u16 length, then that many bytes as plaintext. (Always inlined:
    /// a `Result<Text>` returned through memory costs more than the copy.)
    #[inline(always)]
    pub fn text(&mut self) -> Result<Text, Error> {
        let mut t = Text::new();
        self.text_into(&mut t)?;
        Ok(t)
    }

    /// Read a u16 length, then that many bytes as plaintext into `t`,
    /// reusing its heap buffer when it has one.
    #[inline(always)]
    pub fn text_into(&mut self, t: &mut Text) -> Result<(), Error> {
        let n = usize::from(self.u16()?);
        let rest = self.rest;
        let Some(tail) = rest.get(n..) else {
            return Err(Error::past_end());
        };
        self.rest = tail;
        t.0.assign_prefix(rest, n);
        Ok(())
    }

    /// Read a u16 length, then that many bytes into `v` (rawdata), reusing its capacity.
    #[inline]
    pub fn bytes_into(&mut self, v: &mut Vec<u8>) -> Result<(), Error> {
        let b = self.bytes()?;
        v.clear();
        v.extend_from_slice(b);
        Ok(())
    }
}

/// The detail of the `too_long` error of a write past the buffer's end.
pub(crate) const TOO_SMALL: &str = "the buffer is too small for the packet";

/// A cursor over a caller's buffer being encoded into. Every write checks the
/// bounds and fails with `too_long` past the end.
#[derive(Debug)]
pub struct Writer<'a> {
    buf: &'a mut [u8],
    pos: usize,
    big: bool,
    /// Whether the bytes past the position may be written before their turn
    /// (see [`Writer::filling`]).
    ahead: bool,
}

impl<'a> Writer<'a> {
    /// A writer into `buf` in `order`. It writes no byte past its position.
    pub fn new(buf: &'a mut [u8], order: ByteOrder) -> Self {
        Self {
            buf,
            pos: 0,
            big: order == ByteOrder::Big,
            ahead: false,
        }
    }

    /// A writer that may put scratch bytes past its position, before their
    /// turn (never past `buf`'s end): a short text is written as its whole
    /// inline buffer, one fixed-size copy instead of a call of `memcpy`. The
    /// writes after it cover the extra bytes; those past the last write are
    /// left as scratch, which [`crate::encode_into`] documents (at most 30
    /// bytes past the packet's end).
    pub(crate) fn filling(buf: &'a mut [u8], order: ByteOrder) -> Self {
        Self {
            ahead: true,
            ..Self::new(buf, order)
        }
    }

    /// How many bytes have been written.
    pub fn position(&self) -> usize {
        self.pos
    }

    /// A writer into the next `N` bytes, taken off this one with a single
    /// bounds check: the encoders' counterpart of [`Reader::take`]. The
    /// generated encoders write a run of fixed-size fields through it; its
    /// length is a constant, so the compiler drops the checks of the writes.
    #[inline(always)]
    pub fn take<const N: usize>(&mut self) -> Result<Writer<'_>, Error> {
        let big = self.big;
        Ok(Writer {
            buf: self.advance(N)?,
            pos: 0,
            big,
            ahead: false,
        })
    }

    /// The next `n` bytes of the buffer, stepped over, or an error when it ends first.
    #[inline(always)]
    fn advance(&mut self, n: usize) -> Result<&mut [u8], Error> {
        let end = self.pos + n;
        match self.buf.get_mut(self.pos..end) {
            Some(s) => {
                self.pos = end;
                Ok(s)
            }
            None => Err(Error::new(ErrorKind::TooLong, TOO_SMALL)),
        }
    }

    #[inline(always)]
    fn array<const N: usize>(&mut self, b: [u8; N]) -> Result<(), Error> {
        self.raw(&b)
    }

    /// Write bytes as they are.
    #[inline]
    pub fn raw(&mut self, b: &[u8]) -> Result<(), Error> {
        self.advance(b.len())?.copy_from_slice(b);
        Ok(())
    }

    writer_methods!(
        u8: u8, i8: i8, u16: u16, i16: i16, u32: u32, i32: i32, i64: i64, f32: f32, f64: f64,
    );

    /// Write a u16 count (of a list, of bytes), refusing one past 65535.
    #[inline]
    pub fn count(&mut self, n: usize) -> Result<(), Error> {
        match u16::try_from(n) {
            Ok(n) => self.u16(n),
            Err(_) => Err(Error::new(
                ErrorKind::TooLong,
                "a length or count passes 65535",
            )),
        }
    }

    /// Write a u16 length, then the bytes (rawdata, plaintext).
    #[inline]
    pub fn bytes(&mut self, b: &[u8]) -> Result<(), Error> {
        self.count(b.len())?;
        self.raw(b)
    }

    /// Write a plaintext: a u16 length, then the bytes. When this writer
    /// fills its buffer and has room, an inline text is written as its
    /// length and its whole inline buffer (one bounds check, a fixed-size
    /// copy), then the position steps over its bytes only.
    #[inline(always)]
    pub fn text(&mut self, t: &Text) -> Result<(), Error> {
        const BLOCK: usize = 2 + SmallBytes::INLINE;
        if let (true, Some((inline, n))) = (self.ahead, t.0.inline_block()) {
            if let Some(dst) = self.buf.get_mut(self.pos..self.pos + BLOCK) {
                let len = n as u16;
                let (head, tail) = dst.split_at_mut(2);
                head.copy_from_slice(&if self.big {
                    len.to_be_bytes()
                } else {
                    len.to_le_bytes()
                });
                tail.copy_from_slice(inline);
                self.pos += 2 + n;
                return Ok(());
            }
        }
        self.text_exactly(t)
    }

    /// [`Writer::text`] byte for byte: a long text, a writer that writes
    /// nothing ahead, or the end of the buffer. Out of line, so that each of
    /// the encoders' texts compiles to the short path and one call.
    #[inline(never)]
    fn text_exactly(&mut self, t: &Text) -> Result<(), Error> {
        self.bytes(t.as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A text written by a plain writer and by a filling one: the same bytes up
    /// to the position, in both orders and at every length around the inline
    /// limit, with room after it and with none; the plain writer leaves every
    /// byte past its position as it was.
    #[test]
    fn texts_written_ahead_give_the_same_bytes() {
        for order in [ByteOrder::Little, ByteOrder::Big] {
            for n in 0..=40usize {
                let text = Text::from((0..n as u8).map(|i| i + 1).collect::<Vec<u8>>());
                for room in [0usize, 1, 29, 30, 40] {
                    let size = 2 + n + room;
                    let mut plain = alloc::vec![0xAAu8; size];
                    let mut ahead = alloc::vec![0xAAu8; size];
                    let mut w = Writer::new(&mut plain, order);
                    w.text(&text).expect("fits");
                    assert_eq!(w.position(), 2 + n);
                    let mut f = Writer::filling(&mut ahead, order);
                    f.text(&text).expect("fits");
                    assert_eq!(f.position(), 2 + n);
                    assert_eq!(plain[..2 + n], ahead[..2 + n]);
                    assert!(plain[2 + n..].iter().all(|&b| b == 0xAA));
                    let len = n as u16;
                    let want = match order {
                        ByteOrder::Little => len.to_le_bytes(),
                        ByteOrder::Big => len.to_be_bytes(),
                    };
                    assert_eq!(plain[..2], want);
                    assert_eq!(&plain[2..2 + n], text.as_bytes());
                }
                let mut short = alloc::vec![0u8; 1 + n];
                assert!(Writer::filling(&mut short, order).text(&text).is_err());
            }
        }
    }
}
