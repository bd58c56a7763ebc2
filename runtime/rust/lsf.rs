//! LSF logs: DUNE's log files, read and written (feature `lsf`, or
//! `lsf-core` with the compressions chosen one by one: see the crate's
//! Cargo.toml).
//!
//! DUNE logs into a folder `log/<system>/<date>/<time>[_<label>]/` holding
//! `Data.lsf.gz` (the packets back to back, no file header; the gzip stream is
//! made of many members), `IMC.xml.gz` (the spec DUNE was built with),
//! `Config.ini` and `Output.txt`. [`LogReader::open`] takes such a folder or a
//! data file (`.lsf`, `.lsf.gz` with any number of members, `.lsf.bz2` with
//! the feature `lsf-bz2` or `lsf-bzip2`; the compression is told by the first
//! bytes, not the name; a compression whose feature is off is an error that
//! names it) and gives its packets raw ([`LogReader::packets`]: header and bytes,
//! nothing decoded) or decoded ([`LogReader::messages`]), filtered on the
//! header by message id, source system and entity and a time window
//! ([`Filter`]) without decoding the rest:
//!
//! ```no_run
//! use imc::lsf::{Filter, LogItem, LogReader};
//!
//! let log = LogReader::open("log/lauv-xplore-1/20261217/082435_rows").unwrap();
//! let wanted = Filter::new().message(imc::EstimatedState::ID).src(0x1E);
//! let mut items = log.messages(wanted).unwrap();
//! for item in &mut items {
//!     match item.unwrap() {
//!         LogItem::Message(packet) => println!("{:?}", packet.message),
//!         LogItem::Raw(raw) => println!("raw {} at {}", raw.mgid(), raw.offset),
//!     }
//! }
//! println!("{} packets, {} skipped bytes", items.stats().packets, items.stats().skipped_bytes());
//! println!("{:?} gzip members", items.stats().gzip_members);
//! ```
//!
//! Nothing is lost silently:
//!
//! - Bytes that are not packets (garbage, a bad CRC, a packet cut short) are
//!   skipped with the rules of [`Framer`] (the same packets and skipped ranges
//!   the framer alone gives) and listed in [`LogStats::skipped`].
//! - A compressed stream cut short ends the log: every packet before the cut
//!   is given, and a warning is kept in [`Packets::problems`]. A corrupt one
//!   gives every packet before the damage, then one `Err`. Bytes after the
//!   last gzip member that do not start another are ignored, with a warning.
//! - A packet whose id this crate does not know (or whose payload does not
//!   decode) is given as a [`RawPacket`] and counted in [`LogStats::raw`].
//!
//! [`LogWriter`] writes LSF, gzipped (a new member every so many bytes, as
//! DUNE does; gzip needs `lsf`, or `lsf-gzip` and a backend) or not.

use alloc::boxed::Box;
use alloc::collections::BTreeMap;
use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use core::fmt;
use std::fs::File;
#[cfg(feature = "lsf-gzip")]
use std::io::BufRead;
#[cfg(any(feature = "lsf-gzip", feature = "lsf-bzip2"))]
use std::io::BufReader;
use std::io::{self, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use crate::crc::crc16;
use crate::framer::{u16_at, Event, Framer, SkipReason};
use crate::packet::{decode, encode, Packet, FOOTER_SIZE, HEADER_SIZE, SYNC};
use crate::wire::ByteOrder;
use crate::ErrorKind;

/// Names of a log folder's data file, in the order they are looked for.
pub const DATA_NAMES: [&str; 3] = ["Data.lsf.gz", "Data.lsf", "Data.lsf.bz2"];

/// Bytes read from the data file at once.
const READ_SIZE: usize = 1 << 20;
/// Bytes fed to the framer at once while it has the stream.
const FRAMER_STEP: usize = 1 << 16;
/// Bytes a candidate needs for its size field.
const SIZE_END: usize = 6;

/// A log that cannot be read on: not a log, unreadable, corrupt compression.
#[derive(Debug)]
pub struct LogError {
    message: String,
    source: Option<io::Error>,
}

impl LogError {
    fn new(message: impl Into<String>) -> Self {
        LogError {
            message: message.into(),
            source: None,
        }
    }

    fn io(message: impl Into<String>, e: io::Error) -> Self {
        LogError {
            message: message.into(),
            source: Some(e),
        }
    }

    /// What went wrong, in one line.
    pub fn message(&self) -> &str {
        &self.message
    }
}

impl fmt::Display for LogError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for LogError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.source
            .as_ref()
            .map(|e| e as &(dyn std::error::Error + 'static))
    }
}

/// How a data file is compressed, told by its first bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Compression {
    /// Plain LSF.
    None,
    /// gzip, any number of members.
    Gzip,
    /// bzip2, any number of streams.
    Bzip2,
}

impl Compression {
    /// The compression of data that starts with `head`.
    pub fn of(head: &[u8]) -> Self {
        if head.starts_with(&[0x1F, 0x8B]) {
            Compression::Gzip
        } else if head.starts_with(b"BZh") {
            Compression::Bzip2
        } else {
            Compression::None
        }
    }
}

/// A packet of the log, not decoded: its stream offset (in the decompressed
/// bytes) and its bytes, header to CRC.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RawPacket {
    /// Offset of its first byte in the (decompressed) log.
    pub offset: u64,
    /// The whole packet, header to CRC, in its own byte order.
    pub data: Vec<u8>,
}

/// The header fields of a packet's bytes (at least a header long).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RawHeader {
    /// The message id.
    pub mgid: u16,
    /// The payload size.
    pub size: u16,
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
    /// Whether the packet is big-endian.
    pub big_endian: bool,
}

impl RawHeader {
    /// The header of `packet` (its byte order from its sync number).
    ///
    /// # Panics
    ///
    /// If `packet` is shorter than a header.
    #[inline]
    pub fn parse(packet: &[u8]) -> Self {
        let big = packet[0] == SYNC.to_be_bytes()[0] && packet[1] == SYNC.to_be_bytes()[1];
        let u16_at = |k: usize| u16_at(packet, k, !big);
        let mut t = [0u8; 8];
        t.copy_from_slice(&packet[6..14]);
        RawHeader {
            mgid: u16_at(2),
            size: u16_at(4),
            timestamp: if big {
                f64::from_be_bytes(t)
            } else {
                f64::from_le_bytes(t)
            },
            src: u16_at(14),
            src_ent: packet[16],
            dst: u16_at(17),
            dst_ent: packet[19],
            big_endian: big,
        }
    }
}

impl RawPacket {
    /// The packet's header fields.
    pub fn header(&self) -> RawHeader {
        RawHeader::parse(&self.data)
    }

    /// The message id.
    pub fn mgid(&self) -> u16 {
        self.header().mgid
    }

    /// The payload bytes.
    pub fn payload(&self) -> &[u8] {
        &self.data[HEADER_SIZE..self.data.len() - FOOTER_SIZE]
    }

    /// The packet decoded.
    pub fn decode(&self) -> Result<Packet, crate::Error> {
        decode(&self.data)
    }
}

/// A range of the (decompressed) log that holds no packet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Skip {
    /// Offset of its first byte.
    pub offset: u64,
    /// How many bytes.
    pub length: u64,
    /// Why.
    pub reason: SkipReason,
}

/// What reading a log found; filled in as it is read.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LogStats {
    /// Packets found (all of them, whatever the filter).
    pub packets: u64,
    /// Packets found, by message id.
    pub counts: BTreeMap<u16, u64>,
    /// Packets given raw by [`LogReader::messages`], by message id.
    pub raw: BTreeMap<u16, u64>,
    /// Skipped byte ranges, in log order.
    pub skipped: Vec<Skip>,
    /// The first packet's timestamp.
    pub first_time: Option<f64>,
    /// The last packet's timestamp.
    pub last_time: Option<f64>,
    /// The smallest timestamp (they are not monotonic).
    pub min_time: Option<f64>,
    /// The largest timestamp.
    pub max_time: Option<f64>,
    /// The gzip members begun so far (a last one cut short or corrupt
    /// included); `None` when the log is not gzip.
    pub gzip_members: Option<usize>,
}

impl LogStats {
    /// Skipped bytes in all.
    pub fn skipped_bytes(&self) -> u64 {
        self.skipped.iter().map(|s| s.length).sum()
    }

    /// Raw packets in all.
    pub fn raw_packets(&self) -> u64 {
        self.raw.values().sum()
    }

    fn count(&mut self, h: &RawHeader) {
        self.packets += 1;
        *self.counts.entry(h.mgid).or_insert(0) += 1;
        let t = h.timestamp;
        if self.first_time.is_none() {
            self.first_time = Some(t);
        }
        self.last_time = Some(t);
        // NaN never replaces a number, as numpy's min/max would not either way
        self.min_time = Some(self.min_time.map_or(t, |m| if t < m { t } else { m }));
        self.max_time = Some(self.max_time.map_or(t, |m| if t > m { t } else { m }));
    }
}

/// Which packets to give, decided on the header alone: message ids, source
/// systems and entities (each a set; `None` any), and a time window
/// (`start` inclusive, `end` exclusive).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Filter {
    /// Message ids.
    pub ids: Option<Vec<u16>>,
    /// Source systems.
    pub src: Option<Vec<u16>>,
    /// Source entities.
    pub src_ent: Option<Vec<u8>>,
    /// The first timestamp given.
    pub start: Option<f64>,
    /// The timestamp from which nothing is given.
    pub end: Option<f64>,
}

impl Filter {
    /// Every packet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a message id to those given.
    pub fn message(mut self, id: u16) -> Self {
        self.ids.get_or_insert_with(Vec::new).push(id);
        self
    }

    /// Adds a source system to those given.
    pub fn src(mut self, src: u16) -> Self {
        self.src.get_or_insert_with(Vec::new).push(src);
        self
    }

    /// Adds a source entity to those given.
    pub fn src_ent(mut self, ent: u8) -> Self {
        self.src_ent.get_or_insert_with(Vec::new).push(ent);
        self
    }

    /// Only packets stamped in `start..end` (either bound may be `None`).
    pub fn window(mut self, start: Option<f64>, end: Option<f64>) -> Self {
        self.start = start;
        self.end = end;
        self
    }

    /// Whether a packet of this header passes.
    #[inline]
    pub fn passes(&self, h: &RawHeader) -> bool {
        self.ids.as_ref().is_none_or(|v| v.contains(&h.mgid))
            && self.src.as_ref().is_none_or(|v| v.contains(&h.src))
            && self.src_ent.as_ref().is_none_or(|v| v.contains(&h.src_ent))
            && self.start.is_none_or(|s| h.timestamp >= s)
            && self.end.is_none_or(|e| h.timestamp < e)
    }
}

/// The decompressed bytes of a log: a slice in memory, a reader, or a gzip
/// stream read a member at a time.
enum Input<'a> {
    Slice(&'a [u8]),
    Reader(Box<dyn Read + 'a>),
    #[cfg(feature = "lsf-gzip")]
    Gzip(Box<GzMembers<'a>>),
}

/// The first bytes of every gzip member.
#[cfg(feature = "lsf-gzip")]
const GZIP_MAGIC: [u8; 2] = [0x1F, 0x8B];

/// A gzip stream of any number of members (DUNE starts one about every
/// 128 KiB), decompressed one member after the other over one buffered
/// reader, and counted: when a member ends and bytes remain, a new decoder
/// reads on from the byte after it.
#[cfg(feature = "lsf-gzip")]
struct GzMembers<'a> {
    /// The member being read; `None` once the stream is over.
    member: Option<flate2::bufread::GzDecoder<BufReader<Box<dyn Read + 'a>>>>,
    /// Members begun.
    count: usize,
    /// How many bytes after the last member do not start another, once found.
    trailing: Option<u64>,
}

#[cfg(feature = "lsf-gzip")]
impl<'a> GzMembers<'a> {
    fn new(stored: Box<dyn Read + 'a>) -> Self {
        let first = flate2::bufread::GzDecoder::new(BufReader::with_capacity(READ_SIZE, stored));
        GzMembers {
            member: Some(first),
            count: 1,
            trailing: None,
        }
    }
}

#[cfg(feature = "lsf-gzip")]
impl Read for GzMembers<'_> {
    fn read(&mut self, out: &mut [u8]) -> io::Result<usize> {
        loop {
            let Some(member) = self.member.as_mut() else {
                return Ok(0);
            };
            // a member cut short gives UnexpectedEof, a corrupt one another error
            let n = member.read(out)?;
            if n > 0 || out.is_empty() {
                return Ok(n);
            }
            // the member ended, its CRC and size checked: what follows?
            let Some(mut rest) = self.member.take().map(|m| m.into_inner()) else {
                return Ok(0);
            };
            let head = rest.fill_buf()?;
            if head.is_empty() {
                return Ok(0);
            }
            if !GZIP_MAGIC.starts_with(&head[..head.len().min(2)]) {
                // not another member (as Python's reader, ignored with a word)
                self.trailing = Some(io::copy(&mut rest, &mut io::sink())?);
                return Ok(0);
            }
            self.member = Some(flate2::bufread::GzDecoder::new(rest));
            self.count += 1;
        }
    }
}

/// The framer while it has the stream: from a packet that did not check
/// until the next one it finds.
struct Resync {
    framer: Framer,
    /// Stream offset of the framer's offset 0.
    start: u64,
    /// Stream offset of the next byte to feed it.
    fed: u64,
    finished: bool,
}

/// Packets out of the decompressed bytes of a log, without a copy or an
/// allocation per packet: [`next_packet`](Self::next_packet) gives each
/// packet's stream offset and bytes in the scanner's buffer.
///
/// Packets that follow each other back to back are taken as they are, their
/// CRCs checked; where that chain breaks (no packet where the last one ended)
/// a [`Framer`] takes over until it finds the next packet, so the packets and
/// skipped ranges are exactly what the framer alone would give. The scanner
/// holds at most about a megabyte of a reader's bytes.
pub struct Scanner<'a> {
    input: Input<'a>,
    buf: Vec<u8>,
    /// Stream offset of the window's first byte.
    base: u64,
    /// Window index of the next byte to scan.
    pos: usize,
    eof: bool,
    resync: Option<Resync>,
    skipped: Vec<Skip>,
    problems: Vec<String>,
    error: Option<LogError>,
    name: String,
    compression: Compression,
    verify_crc: bool,
}

impl<'a> Scanner<'a> {
    /// A scanner of an uncompressed log in memory.
    pub fn from_slice(data: &'a [u8]) -> Self {
        Self::with_input(Input::Slice(data), "<bytes>", Compression::None)
    }

    /// A scanner of the decompressed bytes `reader` gives (`name` in messages).
    pub fn from_reader(reader: impl Read + 'a, name: &str) -> Self {
        Self::with_input(Input::Reader(Box::new(reader)), name, Compression::None)
    }

    /// A scanner of a log's bytes as they are stored, compressed or not (told
    /// by the first bytes): a gzip stream of any number of members (a
    /// feature with gzip: `lsf`, or `lsf-gzip` and a backend), a bzip2
    /// stream (feature `lsf-bz2` or `lsf-bzip2`), or plain LSF.
    pub fn from_stored(mut reader: impl Read + 'a, name: &str) -> Result<Self, LogError> {
        let mut head = [0u8; 3];
        let mut got = 0;
        while got < head.len() {
            match reader.read(&mut head[got..]) {
                Ok(0) => break,
                Ok(n) => got += n,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(e) => return Err(LogError::io(format!("{name}: {e}"), e)),
            }
        }
        let whole = io::Cursor::new(head[..got].to_vec()).chain(reader);
        let compression = Compression::of(&head[..got]);
        let input = match compression {
            Compression::None => Input::Reader(Box::new(whole)),
            #[cfg(feature = "lsf-gzip")]
            Compression::Gzip => Input::Gzip(Box::new(GzMembers::new(Box::new(whole)))),
            #[cfg(not(feature = "lsf-gzip"))]
            Compression::Gzip => return Err(LogError::new(format!("{name}: {NO_GZIP}"))),
            #[cfg(feature = "lsf-bzip2")]
            Compression::Bzip2 => Input::Reader(Box::new(bzip2::read::MultiBzDecoder::new(
                BufReader::with_capacity(READ_SIZE, whole),
            ))),
            #[cfg(not(feature = "lsf-bzip2"))]
            Compression::Bzip2 => {
                return Err(LogError::new(format!(
                    "{name}: a bzip2 log needs the crate feature lsf-bz2 (or lsf-bzip2)"
                )))
            }
        };
        Ok(Self::with_input(input, name, compression))
    }

    fn with_input(input: Input<'a>, name: &str, compression: Compression) -> Self {
        Scanner {
            eof: matches!(input, Input::Slice(_)),
            input,
            buf: Vec::new(),
            base: 0,
            pos: 0,
            resync: None,
            skipped: Vec::new(),
            problems: Vec::new(),
            error: None,
            name: name.to_string(),
            compression,
            verify_crc: true,
        }
    }

    /// With `false`, trusts the log: a packet that starts where the last one
    /// ended (the sync number there, its bytes all present) is taken without
    /// checking its CRC. Where that chain breaks the framer still takes over,
    /// CRCs checked.
    pub fn verify_crc(mut self, on: bool) -> Self {
        self.verify_crc = on;
        self
    }

    /// The skipped ranges so far, in log order.
    pub fn skipped(&self) -> &[Skip] {
        &self.skipped
    }

    /// Takes the skipped ranges found so far.
    pub fn take_skipped(&mut self) -> Vec<Skip> {
        core::mem::take(&mut self.skipped)
    }

    /// What was read around so far (a compressed stream cut short).
    pub fn problems(&self) -> &[String] {
        &self.problems
    }

    /// The compression of the stored log.
    pub fn compression(&self) -> Compression {
        self.compression
    }

    /// How many gzip members were begun so far: all of them once the log is
    /// read, a last one cut short or corrupt included. `None` when the log
    /// is not gzip.
    pub fn members(&self) -> Option<usize> {
        match &self.input {
            #[cfg(feature = "lsf-gzip")]
            Input::Gzip(g) => Some(g.count),
            _ => None,
        }
    }

    fn window(&self) -> &[u8] {
        match &self.input {
            Input::Slice(s) => s,
            Input::Reader(_) => &self.buf,
            #[cfg(feature = "lsf-gzip")]
            Input::Gzip(_) => &self.buf,
        }
    }

    /// Reads more of a reader into the window, dropping what is decided.
    fn refill(&mut self) {
        let reader: &mut dyn Read = match &mut self.input {
            Input::Slice(_) => {
                self.eof = true;
                return;
            }
            Input::Reader(r) => r,
            #[cfg(feature = "lsf-gzip")]
            Input::Gzip(g) => &mut **g,
        };
        // keep from the next byte to scan, or from what the framer still
        // holds (a packet it finds starts there at the earliest)
        let keep = match &self.resync {
            Some(r) => (r.fed - r.framer.buffered() as u64 - self.base) as usize,
            None => self.pos,
        };
        if keep > 0 {
            self.buf.drain(..keep);
            self.base += keep as u64;
            self.pos = self.pos.saturating_sub(keep);
        }
        let old = self.buf.len();
        self.buf.resize(old + READ_SIZE, 0);
        let mut filled = old;
        while filled < self.buf.len() {
            match reader.read(&mut self.buf[filled..]) {
                Ok(0) => {
                    self.eof = true;
                    break;
                }
                Ok(n) => filled += n,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(e) if e.kind() == io::ErrorKind::UnexpectedEof => {
                    let what = match (self.compression, self.members()) {
                        (Compression::Bzip2, _) => "bz2 stream is cut short".to_string(),
                        (_, Some(m)) => format!("gzip stream is cut short in member {m}"),
                        _ => "gzip stream is cut short".to_string(),
                    };
                    self.problems.push(format!(
                        "{}: the {what}: every packet before the cut was read",
                        self.name
                    ));
                    self.eof = true;
                    break;
                }
                Err(e) => {
                    let what = match (self.compression, self.members()) {
                        (Compression::None, _) => "read error".to_string(),
                        (Compression::Gzip, Some(m)) => format!("corrupt gzip in member {m}"),
                        (Compression::Gzip, None) => "corrupt gzip".to_string(),
                        (Compression::Bzip2, _) => "corrupt bz2".to_string(),
                    };
                    self.error = Some(LogError::io(
                        format!(
                            "{}: {what} after {} bytes: {e}",
                            self.name,
                            self.base + filled as u64
                        ),
                        e,
                    ));
                    self.eof = true;
                    break;
                }
            }
        }
        self.buf.truncate(filled);
        #[cfg(feature = "lsf-gzip")]
        if let Input::Gzip(g) = &mut self.input {
            if let Some(n) = g.trailing.take() {
                self.problems.push(format!(
                    "{}: {n} bytes after the last gzip member are not gzip: ignored",
                    self.name
                ));
            }
        }
    }

    /// The length of the packet that starts at window index `i`, if one
    /// whose CRC checks does (`None` also when its bytes are not all here).
    #[inline]
    fn packet_at(v: &[u8], i: usize, verify: bool) -> Option<usize> {
        let lo = SYNC.to_le_bytes();
        let w = v.get(i..i + SIZE_END)?;
        let little = if w[0] == lo[0] && w[1] == lo[1] {
            true
        } else if w[0] == lo[1] && w[1] == lo[0] {
            false
        } else {
            return None;
        };
        let field = |k: usize| u16_at(v, k, little);
        let size = usize::from(field(i + 4));
        let end = i + HEADER_SIZE + size;
        if end + FOOTER_SIZE > v.len() || (verify && crc16(&v[i..end]) != field(end)) {
            return None;
        }
        Some(HEADER_SIZE + size + FOOTER_SIZE)
    }

    /// The next packet: its stream offset and bytes (valid until the next
    /// call), `Ok(None)` at the end of the log, or the error that ended it
    /// (once, after every packet before it).
    #[inline]
    pub fn next_packet(&mut self) -> Result<Option<(u64, &[u8])>, LogError> {
        loop {
            if self.resync.is_some() {
                if let Some((start, len)) = self.framer_step() {
                    let i = (start - self.base) as usize;
                    self.pos = i + len;
                    return Ok(Some((start, &self.window()[i..i + len])));
                }
                if self.resync.is_some() {
                    continue;
                }
            }
            let avail = self.window().len() - self.pos;
            if !self.eof && avail < crate::MAX_PACKET_SIZE {
                self.refill();
                continue;
            }
            if avail == 0 {
                return match self.error.take() {
                    Some(e) => Err(e),
                    None => Ok(None),
                };
            }
            if let Some(len) = Self::packet_at(self.window(), self.pos, self.verify_crc) {
                let i = self.pos;
                self.pos += len;
                return Ok(Some((self.base + i as u64, &self.window()[i..i + len])));
            }
            let at = self.base + self.pos as u64;
            self.resync = Some(Resync {
                framer: Framer::new(),
                start: at,
                fed: at,
                finished: false,
            });
        }
    }

    /// Feeds the framer one step; gives the first packet it finds (the framer
    /// is then dropped: the scan goes on after the packet) and keeps its
    /// skipped ranges. Refills the window when the framer has all of it.
    fn framer_step(&mut self) -> Option<(u64, usize)> {
        let base = self.base;
        let win_len = self.window().len();
        let (start, fed, finished) = match &self.resync {
            Some(r) => (r.start, r.fed, r.finished),
            None => return None,
        };
        let fed_i = (fed - base) as usize;
        let mut events = Vec::new();
        if fed_i < win_len {
            let stop = win_len.min(fed_i + FRAMER_STEP);
            let chunk = match &self.input {
                Input::Slice(s) => &s[fed_i..stop],
                Input::Reader(_) => &self.buf[fed_i..stop],
                #[cfg(feature = "lsf-gzip")]
                Input::Gzip(_) => &self.buf[fed_i..stop],
            };
            if let Some(r) = self.resync.as_mut() {
                r.framer.feed(chunk, &mut events);
                r.fed = base + stop as u64;
            }
        } else if !self.eof {
            self.refill();
            return None;
        } else if !finished {
            if let Some(r) = self.resync.as_mut() {
                r.framer.finish(&mut events);
                r.finished = true;
            }
        } else {
            // the framer had the rest of the log and found no packet in it
            self.resync = None;
            self.pos = win_len;
            return None;
        }
        for e in events {
            match e {
                Event::Skipped {
                    offset,
                    length,
                    reason,
                } => self.skipped.push(Skip {
                    offset: start + offset,
                    length,
                    reason,
                }),
                Event::Packet { offset, data } => {
                    self.resync = None;
                    return Some((start + offset, data.len()));
                }
            }
        }
        None
    }
}

impl fmt::Debug for Scanner<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Scanner")
            .field("name", &self.name)
            .field("offset", &(self.base + self.pos as u64))
            .field("skipped", &self.skipped.len())
            .finish()
    }
}

/// Where a log's bytes are.
#[derive(Debug, Clone)]
enum Source {
    File(PathBuf),
    Bytes(Vec<u8>),
}

/// An LSF log: a folder, a data file, or the bytes of a log; see the module.
///
/// [`packets`](Self::packets) and [`messages`](Self::messages) read the log
/// from its start each time they are called.
#[derive(Debug, Clone)]
pub struct LogReader {
    source: Source,
    /// The log folder, when one was opened.
    pub folder: Option<PathBuf>,
    /// The log's own spec beside the data (`IMC.xml.gz` or `IMC.xml`), if any.
    pub spec_path: Option<PathBuf>,
}

impl LogReader {
    /// A log folder (its `Data.lsf.gz`, `Data.lsf` or `Data.lsf.bz2`) or a
    /// data file.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, LogError> {
        let path = path.as_ref();
        let spec_in = |dir: &Path| {
            ["IMC.xml.gz", "IMC.xml"]
                .iter()
                .map(|n| dir.join(n))
                .find(|p| p.is_file())
        };
        if path.is_dir() {
            let data = DATA_NAMES
                .iter()
                .map(|n| path.join(n))
                .find(|p| p.is_file())
                .ok_or_else(|| {
                    LogError::new(format!(
                        "{}: not a log folder (no {})",
                        path.display(),
                        DATA_NAMES.join(" or ")
                    ))
                })?;
            Ok(LogReader {
                source: Source::File(data),
                folder: Some(path.to_path_buf()),
                spec_path: spec_in(path),
            })
        } else if path.is_file() {
            Ok(LogReader {
                source: Source::File(path.to_path_buf()),
                folder: None,
                spec_path: path.parent().and_then(spec_in),
            })
        } else {
            Err(LogError::new(format!(
                "{}: no such file or folder",
                path.display()
            )))
        }
    }

    /// A log in memory: its bytes as stored (plain, gzip or bzip2).
    pub fn from_bytes(data: Vec<u8>) -> Self {
        LogReader {
            source: Source::Bytes(data),
            folder: None,
            spec_path: None,
        }
    }

    /// The data file, when the log is one.
    pub fn data_path(&self) -> Option<&Path> {
        match &self.source {
            Source::File(p) => Some(p),
            Source::Bytes(_) => None,
        }
    }

    /// A scanner of the log's decompressed bytes, from the start.
    pub fn scanner(&self) -> Result<Scanner<'_>, LogError> {
        match &self.source {
            Source::Bytes(b) => {
                if Compression::of(b) == Compression::None {
                    Ok(Scanner::from_slice(b))
                } else {
                    Scanner::from_stored(&b[..], "<bytes>")
                }
            }
            Source::File(p) => {
                let name = p.display().to_string();
                let f = File::open(p).map_err(|e| LogError::io(format!("{name}: {e}"), e))?;
                Scanner::from_stored(f, &name)
            }
        }
    }

    /// The packets that pass `filter`, raw, in log order.
    pub fn packets(&self, filter: Filter) -> Result<Packets<'_>, LogError> {
        Ok(Packets {
            scanner: self.scanner()?,
            filter,
            stats: LogStats::default(),
            done: false,
        })
    }

    /// The messages that pass `filter`, decoded; a packet this crate does not
    /// decode comes out raw and is counted in [`LogStats::raw`].
    pub fn messages(&self, filter: Filter) -> Result<Messages<'_>, LogError> {
        Ok(Messages {
            packets: self.packets(filter)?,
        })
    }
}

/// A packet in a scanner's buffer: its offset, header and bytes.
#[derive(Debug, Clone, Copy)]
pub struct PacketRef<'a> {
    /// Offset of its first byte in the (decompressed) log.
    pub offset: u64,
    /// Its header fields.
    pub header: RawHeader,
    /// The whole packet, header to CRC.
    pub data: &'a [u8],
}

/// The packets of a log that pass a filter (see [`LogReader::packets`]).
#[derive(Debug)]
pub struct Packets<'a> {
    scanner: Scanner<'a>,
    filter: Filter,
    stats: LogStats,
    done: bool,
}

impl Packets<'_> {
    /// What was read so far: every packet counted, skipped ranges.
    pub fn stats(&self) -> &LogStats {
        &self.stats
    }

    /// What was read around (a compressed stream cut short).
    pub fn problems(&self) -> &[String] {
        self.scanner.problems()
    }

    /// The next packet that passes, as the scanner's bytes (valid until the
    /// next call): no copy. `Ok(None)` at the end.
    pub fn next_slice(&mut self) -> Result<Option<PacketRef<'_>>, LogError> {
        if self.done {
            return Ok(None);
        }
        loop {
            let step = self.scanner.next_packet().map(|found| {
                found.map(|(offset, data)| (offset, RawHeader::parse(data), data.len()))
            });
            self.stats.skipped.extend(self.scanner.take_skipped());
            self.stats.gzip_members = self.scanner.members();
            match step {
                Ok(Some((offset, h, len))) => {
                    self.stats.count(&h);
                    if self.filter.passes(&h) {
                        let i = (offset - self.scanner.base) as usize;
                        return Ok(Some(PacketRef {
                            offset,
                            header: h,
                            data: &self.scanner.window()[i..i + len],
                        }));
                    }
                }
                Ok(None) => {
                    self.done = true;
                    return Ok(None);
                }
                Err(e) => {
                    self.done = true;
                    return Err(e);
                }
            }
        }
    }
}

impl Iterator for Packets<'_> {
    type Item = Result<RawPacket, LogError>;

    fn next(&mut self) -> Option<Self::Item> {
        match self.next_slice() {
            Ok(Some(p)) => Some(Ok(RawPacket {
                offset: p.offset,
                data: p.data.to_vec(),
            })),
            Ok(None) => None,
            Err(e) => Some(Err(e)),
        }
    }
}

/// A message of the log: decoded, or raw when this crate does not decode it.
#[derive(Debug, Clone, PartialEq)]
pub enum LogItem {
    /// A packet decoded.
    Message(Packet),
    /// A packet of an id this crate does not know, or that does not decode.
    Raw(RawPacket),
}

/// The messages of a log that pass a filter (see [`LogReader::messages`]).
#[derive(Debug)]
pub struct Messages<'a> {
    packets: Packets<'a>,
}

impl Messages<'_> {
    /// What was read so far (with the raw packets counted).
    pub fn stats(&self) -> &LogStats {
        self.packets.stats()
    }

    /// What was read around (a compressed stream cut short).
    pub fn problems(&self) -> &[String] {
        self.packets.problems()
    }
}

impl Iterator for Messages<'_> {
    type Item = Result<LogItem, LogError>;

    fn next(&mut self) -> Option<Self::Item> {
        let PacketRef {
            offset,
            header: h,
            data,
        } = match self.packets.next_slice() {
            Ok(Some(x)) => x,
            Ok(None) => return None,
            Err(e) => return Some(Err(e)),
        };
        match decode(data) {
            Ok(p) => Some(Ok(LogItem::Message(p))),
            Err(e) => {
                // unknown ids, and payloads that do not decode, come out raw
                debug_assert!(e.kind() != ErrorKind::BadCrc);
                let data = data.to_vec();
                *self.packets.stats.raw.entry(h.mgid).or_insert(0) += 1;
                Some(Ok(LogItem::Raw(RawPacket { offset, data })))
            }
        }
    }
}

/// Why gzip is refused when the crate has no gzip backend.
#[cfg(not(feature = "lsf-gzip"))]
const NO_GZIP: &str =
    "gzip needs the crate feature lsf (or lsf-gzip with a backend: lsf-miniz or lsf-zlib-rs)";

/// Where a [`LogWriter`] writes: plain, or a gzip member at a time.
enum Sink<W: Write> {
    Plain(W),
    #[cfg(feature = "lsf-gzip")]
    // boxed: zlib-rs's encoder holds its state inline, kilobytes
    Gzip(Box<flate2::write::GzEncoder<W>>),
    /// Gzip asked for, without a gzip feature: every write is refused.
    #[cfg(not(feature = "lsf-gzip"))]
    NoGzip,
    /// Between members, or after an error.
    Gone,
}

/// Writes an LSF log: packets back to back, plain or gzipped. Gzipped, a new
/// member starts every `member_size` bytes of packets (128 KiB by default,
/// as DUNE does), so a log cut short loses at most its last member.
pub struct LogWriter<W: Write> {
    sink: Sink<W>,
    #[cfg_attr(not(feature = "lsf-gzip"), allow(dead_code))]
    member_size: usize,
    #[cfg_attr(not(feature = "lsf-gzip"), allow(dead_code))]
    in_member: usize,
    #[cfg(feature = "lsf-gzip")]
    level: flate2::Compression,
    /// Packets written.
    pub packets: u64,
}

impl LogWriter<BufWriter<File>> {
    /// A new data file: gzipped if its name ends in `.gz` (an error, before
    /// the file is made, when the crate has no gzip feature).
    pub fn create(path: impl AsRef<Path>) -> Result<Self, LogError> {
        let path = path.as_ref();
        #[cfg(not(feature = "lsf-gzip"))]
        if path.extension().is_some_and(|x| x == "gz") {
            return Err(LogError::new(format!("{}: {NO_GZIP}", path.display())));
        }
        let f =
            File::create(path).map_err(|e| LogError::io(format!("{}: {e}", path.display()), e))?;
        let gz = path.extension().is_some_and(|x| x == "gz");
        Ok(LogWriter::new(BufWriter::new(f), gz))
    }
}

impl<W: Write> LogWriter<W> {
    /// A writer of packets into `out`, gzipped or not (without a gzip
    /// feature, a gzipped one refuses every write, with an
    /// [`io::ErrorKind::Unsupported`] error).
    pub fn new(out: W, gzip: bool) -> Self {
        #[cfg(feature = "lsf-gzip")]
        let level = flate2::Compression::default();
        LogWriter {
            sink: match gzip {
                false => Sink::Plain(out),
                #[cfg(feature = "lsf-gzip")]
                true => Sink::Gzip(Box::new(flate2::write::GzEncoder::new(out, level))),
                #[cfg(not(feature = "lsf-gzip"))]
                true => Sink::NoGzip,
            },
            member_size: 128 << 10,
            in_member: 0,
            #[cfg(feature = "lsf-gzip")]
            level,
            packets: 0,
        }
    }

    /// Starts a new gzip member after this many bytes of packets.
    pub fn member_size(mut self, bytes: usize) -> Self {
        self.member_size = bytes.max(1);
        self
    }

    /// Writes a packet's bytes as they are (header to CRC).
    pub fn write_raw(&mut self, packet: &[u8]) -> io::Result<()> {
        match &mut self.sink {
            Sink::Plain(w) => w.write_all(packet)?,
            #[cfg(feature = "lsf-gzip")]
            Sink::Gzip(z) => {
                z.write_all(packet)?;
                self.in_member += packet.len();
                if self.in_member >= self.member_size {
                    self.new_member()?;
                }
            }
            #[cfg(not(feature = "lsf-gzip"))]
            Sink::NoGzip => return Err(io::Error::new(io::ErrorKind::Unsupported, NO_GZIP)),
            Sink::Gone => return Err(io::Error::other("the log writer failed before")),
        }
        self.packets += 1;
        Ok(())
    }

    /// Encodes and writes a packet.
    pub fn write(&mut self, packet: &Packet, order: ByteOrder) -> io::Result<()> {
        let bytes = encode(packet, order).map_err(|e| io::Error::other(e.to_string()))?;
        self.write_raw(&bytes)
    }

    #[cfg(feature = "lsf-gzip")]
    fn new_member(&mut self) -> io::Result<()> {
        if let Sink::Gzip(z) = core::mem::replace(&mut self.sink, Sink::Gone) {
            let w = z.finish()?;
            self.sink = Sink::Gzip(Box::new(flate2::write::GzEncoder::new(w, self.level)));
            self.in_member = 0;
        }
        Ok(())
    }

    /// Ends the log (the last gzip member) and gives the writer back.
    pub fn finish(mut self) -> io::Result<W> {
        let mut w = match core::mem::replace(&mut self.sink, Sink::Gone) {
            Sink::Plain(w) => w,
            #[cfg(feature = "lsf-gzip")]
            Sink::Gzip(z) => z.finish()?,
            #[cfg(not(feature = "lsf-gzip"))]
            Sink::NoGzip => return Err(io::Error::new(io::ErrorKind::Unsupported, NO_GZIP)),
            Sink::Gone => return Err(io::Error::other("the log writer failed before")),
        };
        w.flush()?;
        Ok(w)
    }
}

impl<W: Write> fmt::Debug for LogWriter<W> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("LogWriter")
            .field("packets", &self.packets)
            .finish()
    }
}
