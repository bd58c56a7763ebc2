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

/// Fail with `too_deep` when an inline message at `depth` passes `max`.
#[inline]
pub fn check_depth(depth: usize, max: usize) -> Result<(), Error> {
    if depth > max {
        Err(Error::too_deep())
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
pub fn write_inline<T: MessageType>(
    w: &mut Writer<'_>,
    v: &Option<Box<T>>,
    depth: usize,
) -> Result<(), Error> {
    match v {
        None => w.u16(NULL_ID),
        Some(m) => {
            check_depth(depth + 1, crate::packet::DEFAULT_MAX_DEPTH)?;
            w.u16(T::ID)?;
            m.encode_at(w, depth + 1)
        }
    }
}

/// Read an inline message of one type into `v`, reusing its box.
pub fn read_inline_into<T: MessageType>(
    r: &mut Reader<'_>,
    v: &mut Option<Box<T>>,
    depth: usize,
) -> Result<(), Error> {
    let id = r.u16()?;
    if id == NULL_ID {
        *v = None;
        return Ok(());
    }
    if id != T::ID {
        return Err(Error::not_allowed());
    }
    check_depth(depth + 1, r.max_depth())?;
    v.get_or_insert_with(Box::default)
        .decode_into_at(r, depth + 1)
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
                return Err(Error::not_allowed());
            }
            check_depth(depth + 1, crate::packet::DEFAULT_MAX_DEPTH)?;
            w.u16(m.id())?;
            m.encode_at(w, depth + 1)
        }
    }
}

/// Read an inline message of a group (`allowed`) or of any type (`None`)
/// into `v`, reusing its box (and the message's storage when it has the same id).
pub fn read_inline_any_into(
    r: &mut Reader<'_>,
    v: &mut Option<Box<Message>>,
    allowed: Option<&[u16]>,
    depth: usize,
) -> Result<(), Error> {
    let id = r.u16()?;
    if id == NULL_ID {
        *v = None;
        return Ok(());
    }
    check_element(r, id, allowed, depth)?;
    read_element_into(r, id, v.get_or_insert_with(Box::default), depth)
}

/// The checks before an element of a group or of any type: allowed (for any
/// type: an id the spec has), then not too deep.
fn check_element(
    r: &Reader<'_>,
    id: u16,
    allowed: Option<&[u16]>,
    depth: usize,
) -> Result<(), Error> {
    if !allows(allowed, id) {
        return Err(Error::not_allowed());
    }
    if allowed.is_none() && crate::abbrev_of(id).is_none() {
        return Err(Error::unknown_id());
    }
    check_depth(depth + 1, r.max_depth())
}

fn read_element_into(
    r: &mut Reader<'_>,
    id: u16,
    m: &mut Message,
    depth: usize,
) -> Result<(), Error> {
    if m.decode_id_into_at(id, r, depth + 1)? {
        Ok(())
    } else {
        Err(Error::unknown_id())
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
pub fn write_list<T: MessageType>(
    w: &mut Writer<'_>,
    v: &[Option<T>],
    depth: usize,
) -> Result<(), Error> {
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
        return Err(Error::new(
            ErrorKind::BadPayload,
            "a list count runs past the payload",
        ));
    }
    Ok(n)
}

/// Read a message-list of one type into `v`, reusing its elements and capacity.
pub fn read_list_into<T: MessageType>(
    r: &mut Reader<'_>,
    v: &mut Vec<Option<T>>,
    depth: usize,
) -> Result<(), Error> {
    // The elements are read through a copy of the cursor, which the compiler
    // keeps in registers across the elements' reads decoded in line; read
    // through `r`, the cursor went back to memory after every field.
    let mut local = r.clone();
    let res = read_elements_into(&mut local, v, depth);
    *r = local;
    res
}

#[inline(always)]
fn read_elements_into<T: MessageType>(
    r: &mut Reader<'_>,
    v: &mut Vec<Option<T>>,
    depth: usize,
) -> Result<(), Error> {
    let n = read_count(r)?;
    v.truncate(n);
    reserve_for(v, n);
    for i in 0..n {
        let id = r.u16()?;
        // A new element is pushed as `None` and then given its default in
        // place. (Pushed as `Some(T::default())`, the default was built on
        // the stack and copied, and the copy's loads stalled on the stores.)
        if i == v.len() {
            v.push(None);
        }
        let slot = &mut v[i];
        if id == NULL_ID {
            *slot = None;
            continue;
        }
        if id != T::ID {
            return Err(Error::not_allowed());
        }
        check_depth(depth + 1, r.max_depth())?;
        slot.get_or_insert_with(T::default)
            .decode_into_at(r, depth + 1)?;
    }
    Ok(())
}

/// Room for `n` elements (64 at most ahead of time: the count is not yet
/// proven by the elements). A list with no storage yet (a new message's) is
/// allocated directly, not through the growth path.
#[inline(always)]
fn reserve_for<E>(v: &mut Vec<E>, n: usize) {
    if v.capacity() == 0 {
        if n > 0 {
            *v = Vec::with_capacity(n.min(64));
        }
    } else {
        v.reserve(n.min(64).saturating_sub(v.len()));
    }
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
                    return Err(Error::not_allowed());
                }
                check_depth(depth + 1, crate::packet::DEFAULT_MAX_DEPTH)?;
                w.u16(m.id())?;
                m.encode_at(w, depth + 1)?;
            }
        }
    }
    Ok(())
}

/// Read a message-list of a group (`allowed`) or of any type (`None`) into
/// `v`, reusing its elements (those of the same id keep their storage) and capacity.
pub fn read_list_any_into(
    r: &mut Reader<'_>,
    v: &mut Vec<Option<Message>>,
    allowed: Option<&[u16]>,
    depth: usize,
) -> Result<(), Error> {
    let n = read_count(r)?;
    v.truncate(n);
    reserve_for(v, n);
    for i in 0..n {
        let id = r.u16()?;
        if i == v.len() {
            v.push(None);
        }
        let slot = &mut v[i];
        if id == NULL_ID {
            *slot = None;
            continue;
        }
        check_element(r, id, allowed, depth)?;
        read_element_into(r, id, slot.get_or_insert_with(Message::default), depth)?;
    }
    Ok(())
}
