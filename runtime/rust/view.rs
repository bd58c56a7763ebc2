//! Borrowing views of packets (feature `view`): [`parse`] checks a packet once
//! as [`crate::decode`] does (sync, size, CRC, message id, then every length,
//! count, inline id and the nesting), with the same error kinds, and gives a
//! [`Packet`] whose message is read in place: each message has a view here of
//! the same name ([`View`]) whose accessors read its fields from the packet's
//! bytes, lists as iterators ([`List`], [`AnyList`]) and inline messages as
//! views too (`Option<V>`, or [`Any`] for a field of a group or of any type),
//! and `to_owned()` makes the owning message. Reading a view allocates nothing.
//!
//! [`walk`] reads a packet in one pass instead: it checks each field as the
//! decoder does just before it gives it to a visitor ([`Visit`], any
//! `FnMut(&'static str, Value)`), with no view made and no field found twice
//! (`parse` then the accessors walk the packet's lengths twice).
//!
//! ```ignore
//! let packet = imc::view::parse(&bytes)?;
//! if let Some(plan) = packet.get::<imc::view::TrexPlan>() {
//!     for token in plan.tokens().iter().flatten() {
//!         println!("{:?}", token.predicate());
//!     }
//! }
//! ```

use core::marker::PhantomData;

use crate::crc::crc16;
use crate::error::{Error, ErrorKind};
use crate::packet::{DecodeOptions, Header, FOOTER_SIZE, HEADER_SIZE, NULL_ID, SYNC};
use crate::Message;

pub use crate::views::*;

/// What the view of every message is.
pub trait View<'a>: Copy + core::fmt::Debug {
    /// The message id.
    const ID: u16;
    /// The view of the fields at the start of `b`, which [`parse`] has checked.
    #[doc(hidden)]
    fn at(b: &'a [u8], big: bool) -> Self;
    /// How many bytes the fields at the start of `b` take (checked already).
    #[doc(hidden)]
    fn skip(b: &[u8], big: bool) -> usize;
    /// Checks the fields at the start of `b` as the decoder does; their size.
    #[doc(hidden)]
    fn check(c: &mut Check, b: &[u8]) -> Result<usize, Error>;
    /// The bytes of its fields.
    fn bytes(self) -> &'a [u8];
    /// Checks and visits the fields at the start of `b` as [`walk`] does (in
    /// the order `BIG`); the bytes after them.
    #[doc(hidden)]
    fn walk<V: Visit<'a>, const BIG: bool>(
        w: &mut Walk<'_, V>,
        b: &'a [u8],
        room: usize,
    ) -> Result<&'a [u8], Error>;
}

/// An inline message of a type known only at run time (a field of a group or
/// of any type): its id and its fields in place; [`Any::get`] gives the view
/// of its type.
#[derive(Clone, Copy, Debug)]
pub struct Any<'a> {
    id: u16,
    b: &'a [u8],
    big: bool,
}

impl<'a> Any<'a> {
    /// The message id.
    pub fn id(self) -> u16 {
        self.id
    }

    /// The abbreviation of its type.
    pub fn abbrev(self) -> &'static str {
        crate::abbrev_of(self.id).unwrap_or("")
    }

    /// The view of type `V`, or `None` when it holds another type.
    #[inline]
    pub fn get<V: View<'a>>(self) -> Option<V> {
        (self.id == V::ID).then(|| V::at(self.b, self.big))
    }

    /// The bytes of its fields.
    pub fn bytes(self) -> &'a [u8] {
        let n = skip_any(self.id, self.b, self.big);
        self.b.get(..n).unwrap_or(self.b)
    }

    /// A new owning message of the same fields.
    pub fn to_owned(self) -> Message {
        let mut r = rt::reader(self.bytes(), self.big);
        Message::decode_id_at(self.id, &mut r, 1)
            .ok()
            .flatten()
            .unwrap_or_default()
    }
}

/// A message-list of one type in place: its elements' views, `None` for a
/// null element.
#[derive(Clone, Copy, Debug)]
pub struct List<'a, V> {
    b: &'a [u8],
    len: u16,
    big: bool,
    v: PhantomData<V>,
}

impl<'a, V: View<'a>> List<'a, V> {
    #[doc(hidden)]
    #[inline]
    pub fn at(b: &'a [u8], at: usize, big: bool) -> Self {
        Self {
            b: rt::tail(b, at + 2),
            len: rt::u16_at(b, at, big),
            big,
            v: PhantomData,
        }
    }

    /// How many elements it has.
    #[inline]
    pub fn len(&self) -> usize {
        usize::from(self.len)
    }

    /// Whether it has none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Its elements, in order.
    #[inline]
    pub fn iter(&self) -> Iter<'a, V> {
        Iter {
            b: self.b,
            at: 0,
            left: self.len,
            big: self.big,
            v: PhantomData,
        }
    }
}

impl<'a, V: View<'a>> IntoIterator for List<'a, V> {
    type Item = Option<V>;
    type IntoIter = Iter<'a, V>;
    fn into_iter(self) -> Iter<'a, V> {
        self.iter()
    }
}

/// The elements of a [`List`].
#[derive(Clone, Debug)]
pub struct Iter<'a, V> {
    b: &'a [u8],
    at: usize,
    left: u16,
    big: bool,
    v: PhantomData<V>,
}

impl<'a, V: View<'a>> Iterator for Iter<'a, V> {
    type Item = Option<V>;

    #[inline]
    fn next(&mut self) -> Option<Option<V>> {
        if self.left == 0 {
            return None;
        }
        self.left -= 1;
        let id = rt::u16_at(self.b, self.at, self.big);
        let start = self.at + 2;
        if id == NULL_ID {
            self.at = start;
            return Some(None);
        }
        let fields = rt::tail(self.b, start);
        self.at = start + V::skip(fields, self.big);
        Some(Some(V::at(fields, self.big)))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        (usize::from(self.left), Some(usize::from(self.left)))
    }
}

impl<'a, V: View<'a>> ExactSizeIterator for Iter<'a, V> {}

/// A message-list of a group or of any type in place: its elements, `None`
/// for a null element.
#[derive(Clone, Copy, Debug)]
pub struct AnyList<'a> {
    b: &'a [u8],
    len: u16,
    big: bool,
}

impl<'a> AnyList<'a> {
    #[doc(hidden)]
    #[inline]
    pub fn at(b: &'a [u8], at: usize, big: bool) -> Self {
        Self {
            b: rt::tail(b, at + 2),
            len: rt::u16_at(b, at, big),
            big,
        }
    }

    /// How many elements it has.
    #[inline]
    pub fn len(&self) -> usize {
        usize::from(self.len)
    }

    /// Whether it has none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Its elements, in order.
    #[inline]
    pub fn iter(&self) -> AnyIter<'a> {
        AnyIter {
            b: self.b,
            at: 0,
            left: self.len,
            big: self.big,
        }
    }
}

impl<'a> IntoIterator for AnyList<'a> {
    type Item = Option<Any<'a>>;
    type IntoIter = AnyIter<'a>;
    fn into_iter(self) -> AnyIter<'a> {
        self.iter()
    }
}

/// The elements of an [`AnyList`].
#[derive(Clone, Debug)]
pub struct AnyIter<'a> {
    b: &'a [u8],
    at: usize,
    left: u16,
    big: bool,
}

impl<'a> Iterator for AnyIter<'a> {
    type Item = Option<Any<'a>>;

    fn next(&mut self) -> Option<Option<Any<'a>>> {
        if self.left == 0 {
            return None;
        }
        self.left -= 1;
        let id = rt::u16_at(self.b, self.at, self.big);
        let start = self.at + 2;
        if id == NULL_ID {
            self.at = start;
            return Some(None);
        }
        let b = rt::tail(self.b, start);
        self.at = start + skip_any(id, b, self.big);
        Some(Some(Any {
            id,
            b,
            big: self.big,
        }))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        (usize::from(self.left), Some(usize::from(self.left)))
    }
}

impl ExactSizeIterator for AnyIter<'_> {}

/// A packet checked by [`parse`]: its header, its message in place and the
/// payload bytes after the message's last field.
#[derive(Clone, Copy, Debug)]
pub struct Packet<'a> {
    /// The header.
    pub header: Header,
    /// The message.
    pub message: Any<'a>,
    /// Payload bytes after the last field.
    pub extra: &'a [u8],
    /// Whether the packet is big-endian.
    pub big_endian: bool,
}

impl<'a> Packet<'a> {
    /// The message's view of type `V`, or `None` when it is another type.
    pub fn get<V: View<'a>>(&self) -> Option<V> {
        self.message.get::<V>()
    }

    /// A new owning packet: what [`crate::decode`] gives for the same bytes.
    pub fn to_owned(&self) -> crate::Packet {
        crate::Packet {
            header: self.header,
            message: self.message.to_owned(),
            extra: self.extra.to_vec(),
        }
    }
}

/// Checks a packet at the start of `buf` as [`crate::decode`] does, and gives
/// its view, which borrows `buf`.
pub fn parse(buf: &[u8]) -> Result<Packet<'_>, Error> {
    parse_with(buf, &DecodeOptions::default())
}

/// [`parse`] with options: the same checks, in the same order, with the same
/// error kinds as [`crate::decode_with`].
pub fn parse_with<'a>(buf: &'a [u8], opts: &DecodeOptions) -> Result<Packet<'a>, Error> {
    let (header, id, payload, big) = frame(buf)?;
    let mut c = Check {
        big,
        depth: 1,
        max_depth: opts.max_depth,
    };
    let n = check_any(&mut c, id, payload)?;
    let extra = &payload[n..];
    if opts.strict && !extra.is_empty() {
        return Err(leftover());
    }
    Ok(Packet {
        header,
        message: Any {
            id,
            b: payload,
            big,
        },
        extra,
        big_endian: big,
    })
}

/// The checks before the payload's, in [`crate::decode`]'s order: sync, size,
/// CRC, a known message id. The header, the id, the payload and the order.
#[inline]
fn frame(buf: &[u8]) -> Result<(Header, u16, &[u8], bool), Error> {
    let big = match buf.get(..2) {
        Some(head) if head == SYNC.to_le_bytes() => false,
        Some(head) if head == SYNC.to_be_bytes() => true,
        Some(_) => {
            return Err(Error::new(
                ErrorKind::BadSync,
                "not this spec's sync number",
            ))
        }
        None => return Err(truncated()),
    };
    if buf.len() < HEADER_SIZE {
        return Err(truncated());
    }
    let id = rt::u16_at(buf, 2, big);
    let size = usize::from(rt::u16_at(buf, 4, big));
    let header = Header {
        timestamp: rt::f64_at(buf, 6, big),
        src: rt::u16_at(buf, 14, big),
        src_ent: rt::u8_at(buf, 16, big),
        dst: rt::u16_at(buf, 17, big),
        dst_ent: rt::u8_at(buf, 19, big),
    };
    let end = HEADER_SIZE + size;
    if buf.len() < end + FOOTER_SIZE {
        return Err(truncated());
    }
    if crc16(&buf[..end]) != rt::u16_at(buf, end, big) {
        return Err(Error::new(ErrorKind::BadCrc, "the CRC-16 does not match"));
    }
    if crate::abbrev_of(id).is_none() {
        return Err(Error::new(
            ErrorKind::UnknownMessage,
            "no message has this id",
        ));
    }
    Ok((header, id, &buf[HEADER_SIZE..end], big))
}

#[cold]
fn leftover() -> Error {
    Error::new(ErrorKind::BadPayload, "bytes left after the last field")
}

/// A field's value as [`walk`] gives it to the visitor: a number (an
/// enumerated or bitfield field as its integer), a plaintext's or a rawdata's
/// bytes in place, or one of the events of the structure: an inline message or
/// a list element of type id begins (`Enter`) or ends (`Leave`), holds none
/// (`Null`), a message-list of that many elements begins (`ListBegin`) or ends
/// (`ListEnd`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value<'a> {
    /// uint8_t (and an enumeration or bitfield of that width)
    U8(u8),
    /// int8_t
    I8(i8),
    /// uint16_t
    U16(u16),
    /// int16_t
    I16(i16),
    /// uint32_t
    U32(u32),
    /// int32_t
    I32(i32),
    /// int64_t
    I64(i64),
    /// fp32_t
    F32(f32),
    /// fp64_t
    F64(f64),
    /// plaintext, as the views' accessors give it
    Text(&'a [u8]),
    /// rawdata
    Bytes(&'a [u8]),
    /// an inline message or list element of this id: its fields follow
    Enter(u16),
    /// the fields of the inline message or list element of this id are over
    Leave(u16),
    /// an inline message field or list element holding none
    Null,
    /// a message-list of this many elements: they follow
    ListBegin(usize),
    /// the message-list's elements are over
    ListEnd,
}

/// What [`walk`] calls for each field; any `FnMut(&'static str, Value)` is one.
pub trait Visit<'a> {
    /// One field (or event) of the walk: the field's name on the wire (the
    /// spec's abbrev; a list element's events carry the list's name, the
    /// packet's own message's `Enter` and `Leave` the name "") and its value.
    fn field(&mut self, name: &'static str, value: Value<'a>);
}

impl<'a, F: FnMut(&'static str, Value<'a>)> Visit<'a> for F {
    #[inline(always)]
    fn field(&mut self, name: &'static str, value: Value<'a>) {
        self(name, value);
    }
}

/// What [`walk`] gives once every field has been visited: the header, the
/// message id, the payload bytes after the message's last field and the order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Walked<'a> {
    /// The header.
    pub header: Header,
    /// The message id.
    pub id: u16,
    /// Payload bytes after the last field.
    pub extra: &'a [u8],
    /// Whether the packet is big-endian.
    pub big: bool,
}

/// Checks the packet at the start of `buf` as [`crate::decode`] does and gives
/// `visit` each of its fields in wire order, in one pass: each field is
/// checked just before it is visited (a run of fixed-size fields together).
///
/// The events: `("", Enter(id))` first and `("", Leave(id))` last for the
/// packet's message; between them each field's value in wire order, an
/// inline message as `Enter(id)`, its fields, `Leave(id)` (or `Null`) under
/// the field's name, and a message-list as `ListBegin(len)`, each element as
/// an inline message, `ListEnd`, all under the list's name.
///
/// Errors: sync, size, CRC and a known message id are checked before the first
/// call; then the payload's checks come in the decoder's order with its error
/// kinds, so `walk` fails exactly when [`crate::decode`] does, with the same
/// kind. The first failure ends the walk: `visit` has seen the fields before
/// it (and not the last `Leave`), which it must then not trust as a packet.
pub fn walk<'a, V: Visit<'a>>(buf: &'a [u8], visit: &mut V) -> Result<Walked<'a>, Error> {
    walk_with(buf, visit, &DecodeOptions::default())
}

/// [`walk`] with options: the checks, their order and error kinds of
/// [`crate::decode_with`] (strict: bytes after the last field are an error,
/// found before the last `Leave`).
#[inline]
pub fn walk_with<'a, V: Visit<'a>>(
    buf: &'a [u8],
    visit: &mut V,
    opts: &DecodeOptions,
) -> Result<Walked<'a>, Error> {
    let (header, id, payload, big) = frame(buf)?;
    let mut w = Walk { visit };
    // how many levels of nesting the packet's message may hold
    let room = opts.max_depth.saturating_sub(1);
    w.visit.field("", Value::Enter(id));
    let extra = if big {
        walk_any::<V, true>(&mut w, id, payload, room)?
    } else {
        walk_any::<V, false>(&mut w, id, payload, room)?
    };
    if opts.strict && !extra.is_empty() {
        return Err(leftover());
    }
    w.visit.field("", Value::Leave(id));
    Ok(Walked {
        header,
        id,
        extra,
        big,
    })
}

/// The state of [`walk`]: the visitor. (The nesting room left is passed by
/// value: a depth in memory would be stored at every element.)
#[doc(hidden)]
pub struct Walk<'v, V> {
    visit: &'v mut V,
}

/// The fields of a `T` at the start of `b` walked, a function of its own: what
/// a field of a group or of any type calls (through `walk_any`'s switch by
/// id), where a field of one type has its walk inline.
#[doc(hidden)]
#[inline(never)]
pub fn walk_as<'a, T: View<'a>, V: Visit<'a>, const BIG: bool>(
    w: &mut Walk<'_, V>,
    b: &'a [u8],
    room: usize,
) -> Result<&'a [u8], Error> {
    T::walk::<V, BIG>(w, b, room)
}

/// The `N` bytes of fixed-size fields at the start of `b`, and the rest.
#[doc(hidden)]
#[inline(always)]
pub fn fixed<const N: usize>(b: &[u8]) -> Result<(&[u8; N], &[u8]), Error> {
    match b.split_first_chunk::<N>() {
        Some(split) => Ok(split),
        None => Err(Error::past_end()),
    }
}

/// The u16 at the start of `b` (a length, count or id), and the rest.
#[inline(always)]
fn prefix<const BIG: bool>(b: &[u8]) -> Result<(usize, &[u8]), Error> {
    let (two, rest) = fixed::<2>(b)?;
    let n = if BIG {
        u16::from_be_bytes(*two)
    } else {
        u16::from_le_bytes(*two)
    };
    Ok((usize::from(n), rest))
}

/// The plaintext or rawdata at the start of `b`, and the rest.
#[doc(hidden)]
#[inline(always)]
pub fn sized<const BIG: bool>(b: &[u8]) -> Result<(&[u8], &[u8]), Error> {
    let (n, rest) = prefix::<BIG>(b)?;
    match rest.split_at_checked(n) {
        Some(split) => Ok(split),
        None => Err(Error::past_end()),
    }
}

impl<'a, V: Visit<'a>> Walk<'_, V> {
    /// A leaf field.
    #[inline(always)]
    pub fn leaf(&mut self, name: &'static str, value: Value<'a>) {
        self.visit.field(name, value);
    }

    /// The inline message (or list element) of the one type `T` at the start
    /// of `b`; the rest.
    #[inline(always)]
    pub fn inline<T: View<'a>, const BIG: bool>(
        &mut self,
        name: &'static str,
        b: &'a [u8],
        room: usize,
    ) -> Result<&'a [u8], Error> {
        let (id, rest) = prefix::<BIG>(b)?;
        if id == usize::from(NULL_ID) {
            self.visit.field(name, Value::Null);
            return Ok(rest);
        }
        if id != usize::from(T::ID) {
            return Err(Error::not_allowed());
        }
        if room == 0 {
            return Err(Error::too_deep());
        }
        self.visit.field(name, Value::Enter(T::ID));
        let rest = T::walk::<V, BIG>(self, rest, room - 1)?;
        self.visit.field(name, Value::Leave(T::ID));
        Ok(rest)
    }

    /// The inline message (or list element) of a group (`allowed`) or of any
    /// type (`None`) at the start of `b`; the rest.
    #[inline]
    pub fn inline_any<const BIG: bool>(
        &mut self,
        name: &'static str,
        b: &'a [u8],
        allowed: Option<&[u16]>,
        room: usize,
    ) -> Result<&'a [u8], Error> {
        let (id, rest) = prefix::<BIG>(b)?;
        let id = id as u16; // from a u16
        if id == NULL_ID {
            self.visit.field(name, Value::Null);
            return Ok(rest);
        }
        if !allowed.is_none_or(|ids| ids.contains(&id)) || crate::abbrev_of(id).is_none() {
            return Err(Error::not_allowed());
        }
        if room == 0 {
            return Err(Error::too_deep());
        }
        self.visit.field(name, Value::Enter(id));
        let rest = walk_any::<V, BIG>(self, id, rest, room - 1)?;
        self.visit.field(name, Value::Leave(id));
        Ok(rest)
    }

    /// A list's count at the start of `b`, which its elements' ids alone must
    /// fit after it; the rest.
    #[inline(always)]
    fn count<const BIG: bool>(
        &mut self,
        name: &'static str,
        b: &'a [u8],
    ) -> Result<(usize, &'a [u8]), Error> {
        let (n, rest) = prefix::<BIG>(b)?;
        if rest.len() < n * 2 {
            return Err(count_past_end());
        }
        self.visit.field(name, Value::ListBegin(n));
        Ok((n, rest))
    }

    /// The message-list of the one type `T` at the start of `b`; the rest.
    #[inline(always)]
    pub fn list<T: View<'a>, const BIG: bool>(
        &mut self,
        name: &'static str,
        b: &'a [u8],
        room: usize,
    ) -> Result<&'a [u8], Error> {
        let (n, mut b) = self.count::<BIG>(name, b)?;
        for _ in 0..n {
            b = self.inline::<T, BIG>(name, b, room)?;
        }
        self.visit.field(name, Value::ListEnd);
        Ok(b)
    }

    /// The message-list of a group (`allowed`) or of any type (`None`) at the
    /// start of `b`; the rest.
    #[inline]
    pub fn list_any<const BIG: bool>(
        &mut self,
        name: &'static str,
        b: &'a [u8],
        allowed: Option<&[u16]>,
        room: usize,
    ) -> Result<&'a [u8], Error> {
        let (n, mut b) = self.count::<BIG>(name, b)?;
        for _ in 0..n {
            b = self.inline_any::<BIG>(name, b, allowed, room)?;
        }
        self.visit.field(name, Value::ListEnd);
        Ok(b)
    }
}

fn truncated() -> Error {
    Error::new(
        ErrorKind::Truncated,
        "the buffer is shorter than the packet",
    )
}

/// A list count whose elements' ids alone would not fit in the payload.
#[cold]
fn count_past_end() -> Error {
    Error::new(ErrorKind::BadPayload, "a list count runs past the payload")
}

/// The state of [`parse`]'s checks: the byte order and the nesting depth.
#[doc(hidden)]
#[derive(Debug)]
pub struct Check {
    big: bool,
    depth: usize,
    max_depth: usize,
}

impl Check {
    /// The u16 at `at`.
    #[inline(always)]
    fn u16(&self, b: &[u8], at: usize) -> Result<u16, Error> {
        match b.get(at..at + 2) {
            Some(&[x, y]) => Ok(if self.big {
                u16::from_be_bytes([x, y])
            } else {
                u16::from_le_bytes([x, y])
            }),
            _ => Err(Error::past_end()),
        }
    }

    /// `n` bytes of fixed-size fields at `at`; where they end.
    #[inline(always)]
    pub fn fixed(&self, b: &[u8], at: usize, n: usize) -> Result<usize, Error> {
        if b.len() - at < n {
            return Err(Error::past_end());
        }
        Ok(at + n)
    }

    /// A plaintext or rawdata at `at`; where it ends.
    #[inline(always)]
    pub fn sized(&self, b: &[u8], at: usize) -> Result<usize, Error> {
        let n = usize::from(self.u16(b, at)?);
        self.fixed(b, at + 2, n)
    }

    /// The fields of an inline message of type `id` one level deeper, at `at`.
    #[inline(always)]
    fn nested(
        &mut self,
        b: &[u8],
        at: usize,
        check: impl FnOnce(&mut Self, &[u8]) -> Result<usize, Error>,
    ) -> Result<usize, Error> {
        if self.depth + 1 > self.max_depth {
            return Err(Error::too_deep());
        }
        self.depth += 1;
        let n = check(self, rt::tail(b, at));
        self.depth -= 1;
        Ok(at + n?)
    }

    /// An inline message of the one type `V` at `at`; where it ends.
    #[inline(always)]
    pub fn inline<'a, V: View<'a>>(&mut self, b: &[u8], at: usize) -> Result<usize, Error> {
        let id = self.u16(b, at)?;
        if id == NULL_ID {
            return Ok(at + 2);
        }
        if id != V::ID {
            return Err(Error::not_allowed());
        }
        self.nested(b, at + 2, V::check)
    }

    /// An inline message of a group (`allowed`) or of any type (`None`) at `at`.
    pub fn inline_any(
        &mut self,
        b: &[u8],
        at: usize,
        allowed: Option<&[u16]>,
    ) -> Result<usize, Error> {
        let id = self.u16(b, at)?;
        if id == NULL_ID {
            return Ok(at + 2);
        }
        if !allowed.is_none_or(|ids| ids.contains(&id)) || crate::abbrev_of(id).is_none() {
            return Err(Error::not_allowed());
        }
        self.nested(b, at + 2, |c, fields| check_any(c, id, fields))
    }

    /// A list's count at `at`, which its elements' ids alone must fit after it.
    #[inline(always)]
    fn count(&self, b: &[u8], at: usize) -> Result<usize, Error> {
        let n = usize::from(self.u16(b, at)?);
        if b.len() - at - 2 < n * 2 {
            return Err(count_past_end());
        }
        Ok(n)
    }

    /// A message-list of the one type `V` at `at`; where it ends.
    #[inline(always)]
    pub fn list<'a, V: View<'a>>(&mut self, b: &[u8], at: usize) -> Result<usize, Error> {
        let mut at_ = at + 2;
        for _ in 0..self.count(b, at)? {
            at_ = self.inline::<V>(b, at_)?;
        }
        Ok(at_)
    }

    /// A message-list of a group (`allowed`) or of any type (`None`) at `at`.
    pub fn list_any(
        &mut self,
        b: &[u8],
        at: usize,
        allowed: Option<&[u16]>,
    ) -> Result<usize, Error> {
        let mut at_ = at + 2;
        for _ in 0..self.count(b, at)? {
            at_ = self.inline_any(b, at_, allowed)?;
        }
        Ok(at_)
    }
}

/// What the generated views read with: values at an offset of a checked
/// packet (a read past the end, which a checked packet never asks for, gives
/// zeros rather than a panic).
#[doc(hidden)]
pub mod rt {
    use alloc::boxed::Box;

    use crate::error::Error;
    use crate::packet::{MessageType, NULL_ID};
    use crate::wire::Reader;
    use crate::Message;

    use super::{Any, AnyList, List, View};

    /// `b` from `at` on (empty past its end).
    #[inline(always)]
    pub fn tail(b: &[u8], at: usize) -> &[u8] {
        b.get(at..).unwrap_or_default()
    }

    #[inline(always)]
    fn array<const N: usize>(b: &[u8], at: usize) -> [u8; N] {
        match tail(b, at).first_chunk::<N>() {
            Some(a) => *a,
            None => [0; N],
        }
    }

    macro_rules! value_at {
        ($($name:ident: $ty:ty),* $(,)?) => {$(
            /// The value at `at`, in the packet's byte order.
            #[inline(always)]
            pub fn $name(b: &[u8], at: usize, big: bool) -> $ty {
                let a = array::<{ core::mem::size_of::<$ty>() }>(b, at);
                if big {
                    <$ty>::from_be_bytes(a)
                } else {
                    <$ty>::from_le_bytes(a)
                }
            }
        )*};
    }

    value_at!(
        u8_at: u8, i8_at: i8, u16_at: u16, i16_at: i16, u32_at: u32, i32_at: i32, i64_at: i64,
        f32_at: f32, f64_at: f64,
    );

    /// The bytes of the plaintext or rawdata at `at`.
    #[inline(always)]
    pub fn sized(b: &[u8], at: usize, big: bool) -> &[u8] {
        let n = usize::from(u16_at(b, at, big));
        let t = tail(b, at + 2);
        t.get(..n).unwrap_or(t)
    }

    /// Where the plaintext or rawdata at `at` ends.
    #[inline(always)]
    pub fn after_sized(b: &[u8], at: usize, big: bool) -> usize {
        at + 2 + usize::from(u16_at(b, at, big))
    }

    /// The inline message of the one type `V` at `at` (its id first).
    #[inline(always)]
    pub fn inline<'a, V: View<'a>>(b: &'a [u8], at: usize, big: bool) -> Option<V> {
        (u16_at(b, at, big) != NULL_ID).then(|| V::at(tail(b, at + 2), big))
    }

    /// The inline message of a group or of any type at `at` (its id first).
    #[inline(always)]
    pub fn inline_any(b: &[u8], at: usize, big: bool) -> Option<super::Any<'_>> {
        let id = u16_at(b, at, big);
        (id != NULL_ID).then(|| super::Any {
            id,
            b: tail(b, at + 2),
            big,
        })
    }

    /// Where the inline message of the one type `V` at `at` ends.
    #[inline(always)]
    pub fn after_inline<'a, V: View<'a>>(b: &[u8], at: usize, big: bool) -> usize {
        if u16_at(b, at, big) == NULL_ID {
            at + 2
        } else {
            at + 2 + V::skip(tail(b, at + 2), big)
        }
    }

    /// Where the inline message of a group or of any type at `at` ends.
    #[inline]
    pub fn after_inline_any(b: &[u8], at: usize, big: bool) -> usize {
        let id = u16_at(b, at, big);
        if id == NULL_ID {
            at + 2
        } else {
            at + 2 + super::skip_any(id, tail(b, at + 2), big)
        }
    }

    /// Where the message-list of the one type `V` at `at` ends.
    #[inline]
    pub fn after_list<'a, V: View<'a>>(b: &[u8], at: usize, big: bool) -> usize {
        let mut end = at + 2;
        for _ in 0..u16_at(b, at, big) {
            end = after_inline::<V>(b, end, big);
        }
        end
    }

    /// Where the message-list of a group or of any type at `at` ends.
    #[inline]
    pub fn after_list_any(b: &[u8], at: usize, big: bool) -> usize {
        let mut end = at + 2;
        for _ in 0..u16_at(b, at, big) {
            end = after_inline_any(b, end, big);
        }
        end
    }

    /// A reader of the fields `b` (checked already), with no nesting limit.
    pub fn reader(b: &[u8], big: bool) -> Reader<'_> {
        let order = if big {
            crate::ByteOrder::Big
        } else {
            crate::ByteOrder::Little
        };
        Reader::new(b, order, usize::MAX)
    }

    /// The owning message of the fields `b` (checked already).
    pub fn owned<T: MessageType>(b: &[u8], big: bool) -> T {
        T::decode_at(&mut reader(b, big), 1).unwrap_or_default()
    }

    /// The error of an inline message of an id the spec does not have.
    #[cold]
    pub fn unknown_id() -> Error {
        Error::unknown_id()
    }

    /// Whether a field's value in the view and in the owning message agree.
    #[inline(always)]
    pub fn same<T: PartialEq>(a: T, b: T) -> bool {
        a == b
    }

    /// Whether an fp32_t field agrees: the same bits (a NaN agrees with itself).
    #[inline(always)]
    pub fn same_f32(a: f32, b: f32) -> bool {
        a.to_bits() == b.to_bits()
    }

    /// Whether an fp64_t field agrees: the same bits.
    #[inline(always)]
    pub fn same_f64(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits()
    }

    /// Whether an inline field's view and the owning message's field agree.
    pub fn eq_inline<V: PartialEq<T>, T>(v: Option<V>, m: &Option<Box<T>>) -> bool {
        match (v, m) {
            (None, None) => true,
            (Some(v), Some(m)) => v == **m,
            _ => false,
        }
    }

    /// Whether a message-list's elements and the owning message's agree.
    pub fn eq_list<'a, V: View<'a> + PartialEq<T>, T>(l: List<'a, V>, m: &[Option<T>]) -> bool {
        l.len() == m.len()
            && l.iter().zip(m).all(|(v, m)| match (v, m) {
                (None, None) => true,
                (Some(v), Some(m)) => v == *m,
                _ => false,
            })
    }

    /// Whether `a` holds a `V` that agrees with `m`.
    pub fn eq_as<'a, V: View<'a> + PartialEq<T>, T>(a: &Any<'a>, m: &T) -> bool {
        a.get::<V>().is_some_and(|v| v == *m)
    }

    /// Whether an inline field of a group or of any type agrees with the owning one.
    pub fn eq_inline_any(v: Option<Any<'_>>, m: &Option<Box<Message>>) -> bool {
        match (v, m) {
            (None, None) => true,
            (Some(v), Some(m)) => v == **m,
            _ => false,
        }
    }

    /// Whether a message-list of a group or of any type agrees with the owning one.
    pub fn eq_list_any(l: AnyList<'_>, m: &[Option<Message>]) -> bool {
        l.len() == m.len()
            && l.iter().zip(m).all(|(v, m)| match (v, m) {
                (None, None) => true,
                (Some(v), Some(m)) => v == *m,
                _ => false,
            })
    }
}
