//! Packets: the header, the message trait every generated message implements,
//! and the top-level `decode` and `encode`.

use alloc::vec;
use alloc::vec::Vec;

use crate::crc::crc16;
use crate::error::{Error, ErrorKind};
use crate::wire::{ByteOrder, Reader, Writer, TOO_SMALL};
use crate::Message;

/// Bytes before the payload.
pub const HEADER_SIZE: usize = 20;
/// Bytes after the payload (the CRC-16).
pub const FOOTER_SIZE: usize = 2;
/// The largest packet.
pub const MAX_PACKET_SIZE: usize = 65535;
/// The largest payload a packet can carry.
pub const MAX_PAYLOAD_SIZE: usize = MAX_PACKET_SIZE - HEADER_SIZE - FOOTER_SIZE;
/// The synchronisation number of the spec's header (0xFE54 for IMC 5.4.x,
/// 0xFE55 for 5.5.x): a packet starts with it, in the writer's byte order.
pub const SYNC: u16 = crate::SPEC_SYNC;
/// The first two bytes of a little-endian packet.
const SYNC_LE: [u8; 2] = SYNC.to_le_bytes();
/// The first two bytes of a big-endian packet.
const SYNC_BE: [u8; 2] = SYNC.to_be_bytes();
/// The id an inline message field carries when it holds nothing.
pub const NULL_ID: u16 = 0xFFFF;
/// The default limit of nesting: the top-level message is depth 1, and a
/// chain of 32 messages decodes while one of 33 is `too_deep`.
pub const DEFAULT_MAX_DEPTH: usize = 32;

/// What every generated message is: its identity, its size and its codec.
///
/// The `*_at` methods carry the nesting depth of inline messages; a top-level
/// payload is at depth 1, an inline message in it at 2, and so on. Use [`decode`] and [`encode`] for whole packets.
pub trait MessageType:
    Sized + Default + Clone + PartialEq + core::fmt::Debug + Into<Message>
{
    /// The message id.
    const ID: u16;
    /// The abbreviation (the wire and JSON name).
    const ABBREV: &'static str;
    /// The full name.
    const NAME: &'static str;
    /// The payload size when every field has a fixed size.
    const FIXED_SIZE: Option<usize>;
    /// The least payload size, as the IMC docs count it (an inline message of
    /// one type at its own minimum).
    const MIN_SIZE: usize;
    /// The spec's flags for the message, as it writes them.
    const FLAGS: &'static [&'static str];
    /// Whether the spec marks the message deprecated.
    const DEPRECATED: bool;
    /// The fields' wire names (their JSON keys), in spec order.
    const FIELD_NAMES: &'static [&'static str];

    /// The payload size of the message at nesting `depth`.
    fn size_at(&self, depth: usize) -> Result<usize, Error>;
    /// Write the payload (no header, no CRC).
    fn encode_at(&self, w: &mut Writer<'_>, depth: usize) -> Result<(), Error>;
    /// Read the payload (no header, no CRC).
    #[inline]
    fn decode_at(r: &mut Reader<'_>, depth: usize) -> Result<Self, Error> {
        let mut m = Self::default();
        m.decode_into_at(r, depth)?;
        Ok(m)
    }
    /// Read the payload (no header, no CRC) into `self`, reusing its storage:
    /// the capacity of its lists and byte strings, the boxes of its inline
    /// messages. After an error `self` is valid but holds a mix of old and new values.
    fn decode_into_at(&mut self, r: &mut Reader<'_>, depth: usize) -> Result<(), Error>;

    /// The payload's size in bytes, without encoding it.
    fn payload_size(&self) -> Result<usize, Error> {
        self.size_at(1)
    }

    /// The canonical JSON object of the fields.
    #[cfg(feature = "serde")]
    fn to_json_fields(&self) -> crate::json::Map;
    /// The message from a canonical JSON object of fields: missing keys take
    /// their defaults, an unknown key is `bad_value`.
    #[cfg(feature = "serde")]
    fn from_json_fields(fields: &crate::json::Map, depth: usize) -> Result<Self, Error>;
}

/// The header fields a user sets (sync, id and size follow from the rest).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Header {
    /// Seconds since the Unix epoch.
    pub timestamp: f64,
    /// Source system.
    pub src: u16,
    /// Source entity.
    pub src_ent: u8,
    /// Destination system.
    pub dst: u16,
    /// Destination entity.
    pub dst_ent: u8,
}

impl Default for Header {
    /// DUNE's defaults, so a message whose header is never set encodes to the
    /// same bytes as DUNE's.
    fn default() -> Self {
        Self {
            timestamp: -1.0,
            src: 0xFFFF,
            src_ent: 0xFF,
            dst: 0xFFFF,
            dst_ent: 0xFF,
        }
    }
}

/// A whole packet: header, message and any payload bytes past the message's
/// last field (a newer spec may have appended fields; they are re-emitted).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Packet {
    /// The header.
    pub header: Header,
    /// The message.
    pub message: Message,
    /// Payload bytes after the last field, kept as they were.
    pub extra: Vec<u8>,
}

impl Packet {
    /// A packet with the default header and no extra bytes.
    pub fn new(message: impl Into<Message>) -> Self {
        Self {
            header: Header::default(),
            message: message.into(),
            extra: Vec::new(),
        }
    }

    /// The packet's size on the wire, without encoding it.
    pub fn encoded_size(&self) -> Result<usize, Error> {
        let size = HEADER_SIZE + self.message.size_at(1)? + self.extra.len() + FOOTER_SIZE;
        if size > MAX_PACKET_SIZE {
            return Err(Error::new(
                ErrorKind::TooLong,
                "the packet passes 65535 bytes",
            ));
        }
        Ok(size)
    }
}

/// How to decode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DecodeOptions {
    /// Refuse payload bytes past the last field (`bad_payload`) instead of
    /// keeping them in [`Packet::extra`].
    pub strict: bool,
    /// The deepest inline nesting accepted (`too_deep` past it).
    pub max_depth: usize,
}

impl Default for DecodeOptions {
    fn default() -> Self {
        Self {
            strict: false,
            max_depth: DEFAULT_MAX_DEPTH,
        }
    }
}

/// Decode one packet from the start of `buf`, in either byte order.
// `decode` and `decode_with` are inline so that the packet is built where the
// caller keeps it: out of line, the 144-byte `Packet` was copied on return
// (a tenth of an EstimatedState's decode).
#[inline]
pub fn decode(buf: &[u8]) -> Result<Packet, Error> {
    decode_with(buf, &DecodeOptions::default())
}

/// Decode one packet with options. Checks, in order: sync, length, CRC,
/// message id, payload. Bytes in `buf` after the packet are ignored.
#[inline]
pub fn decode_with(buf: &[u8], opts: &DecodeOptions) -> Result<Packet, Error> {
    let mut packet = Packet::default();
    decode_into_with(buf, opts, &mut packet)?;
    Ok(packet)
}

/// Decode one packet into `packet`, reusing its storage: when it already
/// holds a message of the same id, that message's lists, byte strings and
/// boxes are refilled in place, so a loop that decodes a stream into one
/// `Packet` allocates only when a message outgrows the previous one. After
/// an error `packet` is valid but its contents are unspecified.
pub fn decode_into(buf: &[u8], packet: &mut Packet) -> Result<(), Error> {
    decode_into_with(buf, &DecodeOptions::default(), packet)
}

/// [`decode_into`] with options; the same checks as [`decode_with`].
pub fn decode_into_with(
    buf: &[u8],
    opts: &DecodeOptions,
    packet: &mut Packet,
) -> Result<(), Error> {
    match buf.get(..2) {
        Some(head) if head == SYNC_LE => decode_ordered(buf, opts, packet, ByteOrder::Little),
        Some(head) if head == SYNC_BE => decode_ordered(buf, opts, packet, ByteOrder::Big),
        Some(_) => Err(Error::new(
            ErrorKind::BadSync,
            "not this spec's sync number",
        )),
        None => Err(truncated()),
    }
}

/// [`decode_into_with`] for a packet in byte order `order` (its sync number read).
#[inline(always)]
fn decode_ordered(
    buf: &[u8],
    opts: &DecodeOptions,
    packet: &mut Packet,
    order: ByteOrder,
) -> Result<(), Error> {
    if buf.len() < HEADER_SIZE {
        return Err(truncated());
    }
    let mut r = Reader::new(&buf[2..HEADER_SIZE], order, opts.max_depth);
    let id = r.u16()?;
    let size = usize::from(r.u16()?);
    let header = Header {
        timestamp: r.f64()?,
        src: r.u16()?,
        src_ent: r.u8()?,
        dst: r.u16()?,
        dst_ent: r.u8()?,
    };
    let end = HEADER_SIZE + size;
    let Some(crc_bytes) = buf.get(end..end + FOOTER_SIZE) else {
        return Err(truncated());
    };
    if crc16(&buf[..end]) != Reader::new(crc_bytes, order, 0).u16()? {
        return Err(Error::new(ErrorKind::BadCrc, "the CRC-16 does not match"));
    }
    let mut r = Reader::new(&buf[HEADER_SIZE..end], order, opts.max_depth);
    if !packet.message.decode_id_into_at(id, &mut r, 1)? {
        return Err(Error::new(
            ErrorKind::UnknownMessage,
            "no message has this id",
        ));
    }
    let extra = r.rest();
    if opts.strict && !extra.is_empty() {
        return Err(Error::new(
            ErrorKind::BadPayload,
            "bytes left after the last field",
        ));
    }
    packet.header = header;
    packet.extra.clear();
    packet.extra.extend_from_slice(extra);
    Ok(())
}

fn truncated() -> Error {
    Error::new(
        ErrorKind::Truncated,
        "the buffer is shorter than the packet",
    )
}

/// Encode a packet into a new buffer of exactly its size: the size pass of
/// [`Packet::encoded_size`], then the one pass of [`encode_into`] into it
/// (the size field written with the header).
pub fn encode(packet: &Packet, order: ByteOrder) -> Result<Vec<u8>, Error> {
    let size = packet.encoded_size()?;
    let mut buf = vec![0u8; size];
    let payload = size - HEADER_SIZE - FOOTER_SIZE;
    let n = write_packet(packet, order, &mut buf, Some(payload))?;
    debug_assert_eq!(n, size);
    Ok(buf)
}

/// Encode a packet into `buf` without allocating; returns the bytes written,
/// `buf[..n]`. A buffer too small for the packet is `too_long`, as is a packet
/// over 65535 bytes.
///
/// The packet is written in one pass, its size field and CRC filled in at the
/// end: no size pass first. So a short text (30 bytes or fewer) is written as
/// its length and its whole inline block where `buf` has room for it, and the
/// fields after it cover the extra bytes; at the packet's end they are not
/// covered. **Bytes of `buf` past the returned length may be overwritten**
/// (at most 30 of them, and never past `buf`'s end); their contents are
/// unspecified. After an error every byte of `buf` is unspecified.
pub fn encode_into(packet: &Packet, order: ByteOrder, buf: &mut [u8]) -> Result<usize, Error> {
    // The largest buffer the writer gets: the packet's own limit; bytes of the
    // caller's buffer past 65535 are never written.
    let len = buf.len();
    let capped = len > MAX_PACKET_SIZE;
    let buf = &mut buf[..len.min(MAX_PACKET_SIZE)];
    // A message of fixed-size fields has its size field written with the
    // header: filled in at the end, it is the last store before the CRC
    // reads the header back, which then waits for every store before it.
    let known = packet.message.fixed_size().map(|n| n + packet.extra.len());
    write_packet(packet, order, buf, known).map_err(|e| {
        if capped && e.kind() == ErrorKind::TooLong && e.detail() == TOO_SMALL {
            Error::new(ErrorKind::TooLong, "the packet passes 65535 bytes")
        } else {
            e
        }
    })
}

/// [`encode_into`]'s one pass into `buf` (at most 65535 bytes long); the
/// payload's size is written with the header when it is `known` (and
/// corrected at the end if it was not right), else filled in at the end.
fn write_packet(
    packet: &Packet,
    order: ByteOrder,
    buf: &mut [u8],
    known: Option<usize>,
) -> Result<usize, Error> {
    let Some(limit) = buf.len().checked_sub(FOOTER_SIZE) else {
        return Err(Error::new(ErrorKind::TooLong, TOO_SMALL));
    };
    // The header and payload: the footer's two bytes are kept back.
    let mut w = Writer::filling(&mut buf[..limit], order);
    let h = &packet.header;
    w.u16(SYNC)?;
    w.u16(packet.message.id())?;
    let guess = known.and_then(|n| u16::try_from(n).ok()).unwrap_or(0);
    w.u16(guess)?;
    w.f64(h.timestamp)?;
    w.u16(h.src)?;
    w.u8(h.src_ent)?;
    w.u16(h.dst)?;
    w.u8(h.dst_ent)?;
    packet.message.encode_at(&mut w, 1)?;
    w.raw(&packet.extra)?;
    let end = w.position();
    // At most 65533 bytes, so the payload's size fits its u16.
    let payload = (end - HEADER_SIZE) as u16;
    if payload != guess {
        Writer::new(&mut buf[4..6], order).u16(payload)?;
    }
    let crc = crc16(&buf[..end]);
    Writer::new(&mut buf[end..end + FOOTER_SIZE], order).u16(crc)?;
    Ok(end + FOOTER_SIZE)
}
