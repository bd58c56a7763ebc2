//! The codec of inline messages and message-lists, shared by every generated
//! message: ids, nulls, the allowed types and the nesting limit.

use alloc::boxed::Box;
use alloc::vec::Vec;

use crate::error::{Error, ErrorKind};
use crate::packet::{MessageType, NULL_ID};
use crate::wire::{Reader, Writer};
use crate::Message;

/// The bytes of an inline id (or null).
const ID_SIZE: usize = 2;

fn too_deep() -> Error {
    Error::new(ErrorKind::TooDeep, "inline messages nest past the limit")
}

fn not_allowed() -> Error {
    Error::new(ErrorKind::BadInline, "an inline message of a type the field does not allow")
}

/// Fail with `too_deep` when an inline message at `depth` passes `max`.
#[inline]
pub fn check_depth(depth: usize, max: usize) -> Result<(), Error> {
    if depth > max {
        Err(too_deep())
    } else {
        Ok(())
    }
}

fn allows(allowed: Option<&[u16]>, id: u16) -> bool {
    allowed.is_none_or(|ids| ids.contains(&id))
}

/// Size of an inline message of one type.
pub fn size_inline<T: MessageType>(v: &Option<Box<T>>, depth: usize) -> Result<usize, Error> {
    match v {
        None => Ok(ID_SIZE),
        Some(m) => {
            check_depth(depth + 1, crate::packet::DEFAULT_MAX_DEPTH)?;
            Ok(ID_SIZE + m.size_at(depth + 1)?)
        }
    }
}

/// Write an inline message of one type.
pub fn write_inline<T: MessageType>(w: &mut Writer<'_>, v: &Option<Box<T>>, depth: usize) -> Result<(), Error> {
    match v {
        None => w.u16(NULL_ID),
        Some(m) => {
            check_depth(depth + 1, crate::packet::DEFAULT_MAX_DEPTH)?;
            w.u16(T::ID)?;
            m.encode_at(w, depth + 1)
        }
    }
}

/// Read an inline message of one type.
pub fn read_inline<T: MessageType>(r: &mut Reader<'_>, depth: usize) -> Result<Option<Box<T>>, Error> {
    let id = r.u16()?;
    if id == NULL_ID {
        return Ok(None);
    }
    if id != T::ID {
        return Err(not_allowed());
    }
    check_depth(depth + 1, r.max_depth())?;
    Ok(Some(Box::new(T::decode_at(r, depth + 1)?)))
}

/// Size of an inline message of a group or of any type.
pub fn size_inline_any(v: &Option<Box<Message>>, depth: usize) -> Result<usize, Error> {
    match v {
        None => Ok(ID_SIZE),
        Some(m) => {
            check_depth(depth + 1, crate::packet::DEFAULT_MAX_DEPTH)?;
            Ok(ID_SIZE + m.size_at(depth + 1)?)
        }
    }
}

/// Write an inline message of a group (`allowed`) or of any type (`None`).
pub fn write_inline_any(
    w: &mut Writer<'_>,
    v: &Option<Box<Message>>,
    allowed: Option<&[u16]>,
    depth: usize,
) -> Result<(), Error> {
    match v {
        None => w.u16(NULL_ID),
        Some(m) => {
            if !allows(allowed, m.id()) {
                return Err(not_allowed());
            }
            check_depth(depth + 1, crate::packet::DEFAULT_MAX_DEPTH)?;
            w.u16(m.id())?;
            m.encode_at(w, depth + 1)
        }
    }
}

/// Read an inline message of a group (`allowed`) or of any type (`None`).
pub fn read_inline_any(
    r: &mut Reader<'_>,
    allowed: Option<&[u16]>,
    depth: usize,
) -> Result<Option<Box<Message>>, Error> {
    let id = r.u16()?;
    if id == NULL_ID {
        return Ok(None);
    }
    Ok(Some(Box::new(read_element(r, id, allowed, depth)?)))
}

fn read_element(r: &mut Reader<'_>, id: u16, allowed: Option<&[u16]>, depth: usize) -> Result<Message, Error> {
    if !allows(allowed, id) {
        return Err(not_allowed());
    }
    check_depth(depth + 1, r.max_depth())?;
    match Message::decode_id_at(id, r, depth + 1)? {
        Some(m) => Ok(m),
        None => Err(Error::new(ErrorKind::BadInline, "an inline message of an unknown id")),
    }
}

/// Size of a message-list of one type (a `None` element is a null id).
pub fn size_list<T: MessageType>(v: &[Option<T>], depth: usize) -> Result<usize, Error> {
    let mut n = ID_SIZE;
    for m in v.iter().flatten() {
        check_depth(depth + 1, crate::packet::DEFAULT_MAX_DEPTH)?;
        n += m.size_at(depth + 1)?;
    }
    Ok(n + ID_SIZE * v.len())
}

/// Write a message-list of one type.
pub fn write_list<T: MessageType>(w: &mut Writer<'_>, v: &[Option<T>], depth: usize) -> Result<(), Error> {
    w.count(v.len())?;
    for e in v {
        match e {
            None => w.u16(NULL_ID)?,
            Some(m) => {
                check_depth(depth + 1, crate::packet::DEFAULT_MAX_DEPTH)?;
                w.u16(T::ID)?;
                m.encode_at(w, depth + 1)?;
            }
        }
    }
    Ok(())
}

/// Every element takes at least its 2-byte id: a count the payload cannot
/// hold fails when it is read, before any element (or allocation).
fn read_count(r: &mut Reader<'_>) -> Result<usize, Error> {
    let n = usize::from(r.u16()?);
    if r.rest().len() < n * ID_SIZE {
        return Err(Error::new(ErrorKind::BadPayload, "a list count runs past the payload"));
    }
    Ok(n)
}

/// Read a message-list of one type; a null element is `None`.
pub fn read_list<T: MessageType>(r: &mut Reader<'_>, depth: usize) -> Result<Vec<Option<T>>, Error> {
    let n = read_count(r)?;
    let mut out = Vec::with_capacity(n.min(64));
    for _ in 0..n {
        let id = r.u16()?;
        if id == NULL_ID {
            out.push(None);
            continue;
        }
        if id != T::ID {
            return Err(not_allowed());
        }
        check_depth(depth + 1, r.max_depth())?;
        out.push(Some(T::decode_at(r, depth + 1)?));
    }
    Ok(out)
}

/// Size of a message-list of a group or of any type.
pub fn size_list_any(v: &[Option<Message>], depth: usize) -> Result<usize, Error> {
    let mut n = ID_SIZE;
    for m in v.iter().flatten() {
        check_depth(depth + 1, crate::packet::DEFAULT_MAX_DEPTH)?;
        n += m.size_at(depth + 1)?;
    }
    Ok(n + ID_SIZE * v.len())
}

/// Write a message-list of a group (`allowed`) or of any type (`None`).
pub fn write_list_any(
    w: &mut Writer<'_>,
    v: &[Option<Message>],
    allowed: Option<&[u16]>,
    depth: usize,
) -> Result<(), Error> {
    w.count(v.len())?;
    for e in v {
        match e {
            None => w.u16(NULL_ID)?,
            Some(m) => {
                if !allows(allowed, m.id()) {
                    return Err(not_allowed());
                }
                check_depth(depth + 1, crate::packet::DEFAULT_MAX_DEPTH)?;
                w.u16(m.id())?;
                m.encode_at(w, depth + 1)?;
            }
        }
    }
    Ok(())
}

/// Read a message-list of a group (`allowed`) or of any type (`None`); a
/// null element is `None`.
pub fn read_list_any(
    r: &mut Reader<'_>,
    allowed: Option<&[u16]>,
    depth: usize,
) -> Result<Vec<Option<Message>>, Error> {
    let n = read_count(r)?;
    let mut out = Vec::with_capacity(n.min(64));
    for _ in 0..n {
        let id = r.u16()?;
        if id == NULL_ID {
            out.push(None);
        } else {
            out.push(Some(read_element(r, id, allowed, depth)?));
        }
    }
    Ok(out)
}
