//! Packets: `decode` into the Rust crate's packet, `encode` of a top-level message.

use std::cell::RefCell;

use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyBytes, PyMemoryView, PyString};

use imc as rs;
use rs::{ByteOrder, ErrorKind, Writer};

use super::errors::{codec_error, error, ok};
use super::info::{Info, Wire};
use super::message::{Message, DST, DST_ENT, EXTRA, SRC, SRC_ENT, TIMESTAMP};
use super::writers::{set_encode_limit, write_body, write_kept};

/// The bytes of a `bytes`, `bytearray` or `memoryview`, borrowed when possible.
fn with_buffer<R>(buf: &Bound<'_, PyAny>, f: impl FnOnce(&[u8]) -> R) -> PyResult<R> {
    if let Ok(b) = buf.cast::<PyBytes>() {
        return Ok(f(b.as_bytes()));
    }
    if let Ok(b) = buf.cast::<PyByteArray>() {
        return Ok(f(&b.to_vec()));
    }
    if buf.is_instance_of::<PyMemoryView>() {
        let b = buf.call_method0("tobytes")?;
        return Ok(f(b.cast::<PyBytes>()?.as_bytes()));
    }
    let name = buf.get_type().name()?;
    Err(error(
        buf.py(),
        ErrorKind::BadValue,
        format!("expected bytes, got {name}"),
    ))
}

/// Decode one packet into a Rust packet (then made Python by the generated code).
pub fn decode_packet(
    buf: &Bound<'_, PyAny>,
    strict: bool,
    max_depth: usize,
) -> PyResult<rs::Packet> {
    let py = buf.py();
    let opts = rs::DecodeOptions { strict, max_depth };
    with_buffer(buf, |b| rs::decode_with(b, &opts))?.map_err(|e| codec_error(py, &e))
}

thread_local! {
    /// A packet-sized buffer to encode into, reused by every encode on this thread.
    static SCRATCH: RefCell<Vec<u8>> = RefCell::new(vec![0; rs::MAX_PACKET_SIZE]);
}

/// Encode the top-level message `msg` into a `bytes`.
pub fn encode_packet<'py>(
    msg: &Bound<'py, PyAny>,
    byte_order: Option<&Bound<'py, PyAny>>,
    max_depth: usize,
) -> PyResult<Bound<'py, PyBytes>> {
    let py = msg.py();
    let order = match byte_order {
        None => ByteOrder::Little,
        Some(o) => match o.cast::<PyString>().ok().and_then(|s| s.to_str().ok()) {
            Some("little") => ByteOrder::Little,
            Some("big") => ByteOrder::Big,
            _ => {
                return Err(error(
                    py,
                    ErrorKind::BadValue,
                    format!("byte_order must be 'little' or 'big', not {}", o.repr()?),
                ));
            }
        },
    };
    let base = msg.cast::<Message>().ok().and_then(|m| m.try_borrow().ok());
    let Some((base, info)) = base.and_then(|b| b.info.map(|i| (b, i))) else {
        let name = msg.get_type().name()?;
        return Err(error(
            py,
            ErrorKind::BadValue,
            format!("expected a message, got {name}"),
        ));
    };
    let previous = set_encode_limit(max_depth);
    let result = SCRATCH.with(|cell| match cell.try_borrow_mut() {
        Ok(mut buf) => write_packet(&base, info, order, &mut buf, py),
        Err(_) => write_packet(&base, info, order, &mut vec![0; rs::MAX_PACKET_SIZE], py),
    });
    set_encode_limit(previous);
    result
}

/// The packet of `base`, a message of class `info`.
fn write_packet<'py>(
    base: &Message,
    info: &'static Info,
    order: ByteOrder,
    buf: &mut [u8],
    py: Python<'py>,
) -> PyResult<Bound<'py, PyBytes>> {
    let header = base.header;
    let too_long = || {
        error(
            py,
            ErrorKind::TooLong,
            format!("a {} packet longer than 65535 bytes", info.abbrev),
        )
    };
    let mut w = Writer::new(buf, order);
    ok(py, w.u16(rs::SYNC))?;
    ok(py, w.u16(info.id))?;
    ok(py, w.u16(0))?; // the size, once known
    if base.over.is_empty() {
        ok(py, w.f64(header.timestamp))?;
        ok(py, w.u16(header.src))?;
        ok(py, w.u8(header.src_ent))?;
        ok(py, w.u16(header.dst))?;
        ok(py, w.u8(header.dst_ent))?;
    } else {
        let fields = [
            (TIMESTAMP, Wire::F64, "timestamp"),
            (SRC, Wire::U16, "src"),
            (SRC_ENT, Wire::U8, "src_ent"),
            (DST, Wire::U16, "dst"),
            (DST_ENT, Wire::U8, "dst_ent"),
        ];
        for (index, wire, attr) in fields {
            match base.over.value(index) {
                Some(v) => write_kept(&mut w, wire, v.bind(py), info.abbrev, attr)?,
                None => ok(
                    py,
                    match index {
                        TIMESTAMP => w.f64(header.timestamp),
                        SRC => w.u16(header.src),
                        SRC_ENT => w.u8(header.src_ent),
                        DST => w.u16(header.dst),
                        _ => w.u8(header.dst_ent),
                    },
                )?,
            }
        }
    }
    write_body(py, info, &base.body, &mut w, 1)?;
    {
        let r = match base.over.value(EXTRA) {
            Some(v) => {
                let v = v.bind(py);
                if let Ok(b) = v.cast::<PyBytes>() {
                    w.raw(b.as_bytes())
                } else if let Ok(b) = v.cast::<PyByteArray>() {
                    w.raw(&b.to_vec())
                } else {
                    return Err(error(
                        py,
                        ErrorKind::BadValue,
                        format!("{}.extra: expected bytes", info.abbrev),
                    ));
                }
            }
            None => w.raw(&base.extra),
        };
        r.map_err(|_| too_long())?;
    }
    let end = w.position();
    if end + rs::FOOTER_SIZE > rs::MAX_PACKET_SIZE {
        return Err(too_long());
    }
    let size = u16::try_from(end - rs::HEADER_SIZE).map_err(|_| too_long())?;
    let crc = {
        let size_bytes = match order {
            ByteOrder::Little => size.to_le_bytes(),
            ByteOrder::Big => size.to_be_bytes(),
        };
        buf[4..6].copy_from_slice(&size_bytes);
        rs::crc16(&buf[..end])
    };
    let crc_bytes = match order {
        ByteOrder::Little => crc.to_le_bytes(),
        ByteOrder::Big => crc.to_be_bytes(),
    };
    buf[end..end + 2].copy_from_slice(&crc_bytes);
    Ok(PyBytes::new(py, &buf[..end + 2]))
}
