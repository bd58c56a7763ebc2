//! Writing what Python holds: values kept as given, inline messages and
//! message-lists (as Python objects or still Rust values), with the nesting limit.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyByteArray, PyBytes, PyFloat, PyInt, PyList, PyString, PyTuple};

use imc as rs;
use rs::{ErrorKind, Writer};

use super::errors::{codec_error, error, ok};
use super::info::{Allowed, Info, Wire};
use super::message::{Body, Message};
use super::values::text_bytes;
use super::DEFAULT_MAX_DEPTH;

// -- writing values kept as Python gave them ---------------------------------------------

fn where_(abbrev: &str, attr: &str) -> String {
    format!("{abbrev}.{attr}")
}

/// Write a value Python set (python-pure's checks, python-pure's errors).
pub fn write_kept(
    w: &mut Writer<'_>,
    wire: Wire,
    value: &Bound<'_, PyAny>,
    abbrev: &str,
    attr: &str,
) -> PyResult<()> {
    let py = value.py();
    let bad = |what: &str| {
        error(
            py,
            ErrorKind::BadValue,
            format!("{}: expected {what}", where_(abbrev, attr)),
        )
    };
    if let Some((lo, hi)) = wire.int_range() {
        if !value.is_instance_of::<PyInt>() || value.is_instance_of::<PyBool>() {
            return Err(bad("an integer"));
        }
        let v = match value.extract::<i64>() {
            Ok(v) if (lo..=hi).contains(&v) => v,
            _ => {
                return Err(error(
                    py,
                    ErrorKind::OutOfRange,
                    format!(
                        "{}: {value} is outside {}",
                        where_(abbrev, attr),
                        wire.name()
                    ),
                ))
            }
        };
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let r = match wire {
            Wire::I8 => w.i8(v as i8),
            Wire::U8 => w.u8(v as u8),
            Wire::I16 => w.i16(v as i16),
            Wire::U16 => w.u16(v as u16),
            Wire::I32 => w.i32(v as i32),
            Wire::U32 => w.u32(v as u32),
            _ => w.i64(v),
        };
        return r.map_err(|e| codec_error(py, &e));
    }
    let r = match wire {
        Wire::F32 | Wire::F64 => {
            if !(value.is_instance_of::<PyInt>() || value.is_instance_of::<PyFloat>())
                || value.is_instance_of::<PyBool>()
            {
                return Err(bad("a number"));
            }
            let out_of_range = || {
                error(
                    py,
                    ErrorKind::OutOfRange,
                    format!(
                        "{}: {value} is outside {}",
                        where_(abbrev, attr),
                        wire.name()
                    ),
                )
            };
            let v: f64 = value.extract().map_err(|_| out_of_range())?;
            if wire == Wire::F64 {
                w.f64(v)
            } else {
                #[allow(clippy::cast_possible_truncation)]
                let single = v as f32;
                if v.is_finite() && !single.is_finite() {
                    return Err(out_of_range());
                }
                w.f32(single)
            }
        }
        Wire::Text => {
            if !value.is_instance_of::<PyString>() {
                return Err(bad("str"));
            }
            let bytes = text_bytes(value).map_err(|_| {
                error(
                    py,
                    ErrorKind::BadValue,
                    format!("{}: text that no byte string maps to", where_(abbrev, attr)),
                )
            })?;
            w.bytes(&bytes)
        }
        _ => {
            if let Ok(b) = value.cast::<PyBytes>() {
                w.bytes(b.as_bytes())
            } else if let Ok(b) = value.cast::<PyByteArray>() {
                w.bytes(&b.to_vec())
            } else {
                return Err(bad("bytes"));
            }
        }
    };
    r.map_err(|e| codec_error(py, &e))
}

/// Fail with `too_deep` when a message inlined at `depth` passes the limit.
#[inline]
pub fn check_depth(py: Python<'_>, depth: usize, max: usize) -> PyResult<()> {
    if depth > max {
        Err(error(
            py,
            ErrorKind::TooDeep,
            "inline messages nested too deep",
        ))
    } else {
        Ok(())
    }
}

thread_local! {
    /// The nesting limit of the `encode` running on this thread.
    static ENCODE_LIMIT: std::cell::Cell<usize> = const { std::cell::Cell::new(DEFAULT_MAX_DEPTH) };
}

fn encode_limit() -> usize {
    ENCODE_LIMIT.with(std::cell::Cell::get)
}

/// Set the nesting limit of the `encode` running on this thread; returns the
/// limit it replaces.
pub(super) fn set_encode_limit(max: usize) -> usize {
    ENCODE_LIMIT.with(|l| l.replace(max))
}

/// Write the payload of a message of class `info` at nesting `depth`: the Rust
/// crate writes it, unless Python set a value its Rust fields cannot hold or
/// read a field that holds messages (then the class's own writer does).
#[inline]
pub fn write_body(
    py: Python<'_>,
    info: &'static Info,
    body: &Body,
    w: &mut Writer<'_>,
    depth: usize,
) -> PyResult<()> {
    if body.over.is_empty() {
        ok(py, body.msg.encode_at(w, depth))
    } else {
        (info.write)(py, body, w, depth)
    }
}

/// Write one inline message Python holds (`None` for null), of a type `allowed`
/// accepts, inlined in a message at `depth`.
pub fn write_inline_py(
    w: &mut Writer<'_>,
    value: &Bound<'_, PyAny>,
    allowed: Allowed,
    depth: usize,
    what: &str,
) -> PyResult<()> {
    let py = value.py();
    if value.is_none() {
        return w.u16(rs::NULL_ID).map_err(|e| codec_error(py, &e));
    }
    let Ok(m) = value.cast::<Message>() else {
        return Err(not_allowed(value, what));
    };
    let m = m.try_borrow()?;
    let Some(info) = m.info.filter(|i| allowed.allows(i.id)) else {
        return Err(not_allowed(value, what));
    };
    check_depth(py, depth + 1, encode_limit())?;
    w.u16(info.id).map_err(|e| codec_error(py, &e))?;
    write_body(py, info, &m.body, w, depth + 1)
}

fn not_allowed(value: &Bound<'_, PyAny>, what: &str) -> PyErr {
    let name = value
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_default();
    error(
        value.py(),
        ErrorKind::BadInline,
        format!("{what}: {name} is not allowed here"),
    )
}

fn list_count(py: Python<'_>, n: usize, what: &str) -> PyResult<usize> {
    if n > rs::MAX_PAYLOAD_SIZE / 2 {
        return Err(error(
            py,
            ErrorKind::TooLong,
            format!("{what}: a list of {n} messages"),
        ));
    }
    Ok(n)
}

/// Refuse, as python-pure does when the attribute is set, an inline message of
/// a type the field does not allow.
pub fn check_inline(value: &Bound<'_, PyAny>, allowed: Allowed, what: &str) -> PyResult<()> {
    if value.is_none() {
        return Ok(());
    }
    let info = value
        .cast::<Message>()
        .ok()
        .and_then(|m| m.try_borrow().ok().and_then(|b| b.info));
    if info.is_some_and(|i| allowed.allows(i.id)) {
        return Ok(());
    }
    let name = value
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_default();
    Err(error(
        value.py(),
        ErrorKind::BadInline,
        format!("{what}: {name} is not allowed"),
    ))
}

/// Write a message-list Python holds (a `list` or `tuple`) of a group or of any type.
pub fn write_list_py(
    w: &mut Writer<'_>,
    value: &Bound<'_, PyAny>,
    allowed: Allowed,
    depth: usize,
    what: &str,
) -> PyResult<()> {
    let py = value.py();
    if let Ok(l) = value.cast::<PyList>() {
        ok(py, w.count(list_count(py, l.len(), what)?))?;
        for item in l.iter() {
            write_inline_py(w, &item, allowed, depth, what)?;
        }
    } else if let Ok(t) = value.cast::<PyTuple>() {
        ok(py, w.count(list_count(py, t.len(), what)?))?;
        for item in t.iter() {
            write_inline_py(w, &item, allowed, depth, what)?;
        }
    } else {
        return Err(error(
            py,
            ErrorKind::BadValue,
            format!("{what}: expected a list"),
        ));
    }
    Ok(())
}

/// Write an inline message still held in Rust, inlined in a message at `depth`.
pub fn write_inline_rs<T: rs::MessageType>(
    py: Python<'_>,
    w: &mut Writer<'_>,
    v: &Option<Box<T>>,
    depth: usize,
) -> PyResult<()> {
    match v {
        None => ok(py, w.u16(rs::NULL_ID)),
        Some(m) => write_element_rs(py, w, T::ID, |w| m.encode_at(w, depth + 1), depth),
    }
}

/// Write an inline message of a group or of any type still held in Rust.
pub fn write_inline_any_rs(
    py: Python<'_>,
    w: &mut Writer<'_>,
    v: &Option<Box<rs::Message>>,
    depth: usize,
) -> PyResult<()> {
    match v {
        None => ok(py, w.u16(rs::NULL_ID)),
        Some(m) => write_element_rs(py, w, m.id(), |w| m.encode_at(w, depth + 1), depth),
    }
}

/// Write a message-list still held in Rust.
pub fn write_list_rs<T: rs::MessageType>(
    py: Python<'_>,
    w: &mut Writer<'_>,
    v: &[Option<T>],
    depth: usize,
) -> PyResult<()> {
    ok(py, w.count(v.len()))?;
    for e in v {
        match e {
            None => ok(py, w.u16(rs::NULL_ID))?,
            Some(m) => write_element_rs(py, w, T::ID, |w| m.encode_at(w, depth + 1), depth)?,
        }
    }
    Ok(())
}

/// Write a message-list of a group or of any type still held in Rust.
pub fn write_list_any_rs(
    py: Python<'_>,
    w: &mut Writer<'_>,
    v: &[Option<rs::Message>],
    depth: usize,
) -> PyResult<()> {
    ok(py, w.count(v.len()))?;
    for e in v {
        match e {
            None => ok(py, w.u16(rs::NULL_ID))?,
            Some(m) => write_element_rs(py, w, m.id(), |w| m.encode_at(w, depth + 1), depth)?,
        }
    }
    Ok(())
}

fn write_element_rs(
    py: Python<'_>,
    w: &mut Writer<'_>,
    id: u16,
    write: impl FnOnce(&mut Writer<'_>) -> Result<(), rs::Error>,
    depth: usize,
) -> PyResult<()> {
    check_depth(py, depth + 1, encode_limit())?;
    ok(py, w.u16(id))?;
    ok(py, write(w))
}
