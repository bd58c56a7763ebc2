//! The hand-written part of the compiled `imc` module: the `Message` base class
//! (header, leftover bytes), value conversion between Python and the Rust
//! codec's types, the packet-level `decode` and `encode`, and errors.
//!
//! The Python API is python-pure's, exactly: the enumeration and error classes
//! *are* python-pure's (imported from `imc._pure`), and so are `to_json`,
//! `from_json`, `__eq__` and `__repr__`, which only read attributes. What is
//! compiled is storage and the codec: a message object holds the generated
//! Rust struct; decoding is the Rust crate's `decode`; encoding writes from the
//! Rust struct (or, for what Python code has replaced, from the Python values).
//!
//! Python-pure keeps any value assigned to an attribute and checks it only when
//! encoding. So do we: a value that converts losslessly to the Rust field is
//! stored there; any other value (a `bool`, an `IntEnum` member, an int out of
//! range, an fp32 value that would round, a `bytearray`, a wrong type) is kept
//! as given in the object's `Overrides` and checked and written at encode time.
//!
//! Inline messages and message-lists stay Rust values until Python reads them;
//! the first read turns them into Python objects (a real `list` for a
//! message-list), which from then on are the field's value, so changes made
//! through them are what `encode` writes.

use std::cell::RefCell;

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{
    PyBool, PyByteArray, PyBytes, PyDict, PyFloat, PyInt, PyList, PyMemoryView, PyString, PyTuple,
    PyType,
};
use pyo3::PyClass;

use imc as rs;
use rs::{ByteOrder, ErrorKind, Writer};

/// The nesting limit python-pure uses: a top-level message is at depth 1.
pub const DEFAULT_MAX_DEPTH: usize = 32;

// -- errors -------------------------------------------------------------------------

/// python-pure's error classes, in the order of [`kind_index`].
static ERRORS: PyOnceLock<Vec<Py<PyType>>> = PyOnceLock::new();

const ERROR_CLASSES: [&str; 10] = [
    "BadSync",
    "Truncated",
    "BadCrc",
    "UnknownMessage",
    "BadPayload",
    "BadInline",
    "TooDeep",
    "OutOfRange",
    "TooLong",
    "BadValue",
];

fn kind_index(kind: ErrorKind) -> usize {
    match kind {
        ErrorKind::BadSync => 0,
        ErrorKind::Truncated => 1,
        ErrorKind::BadCrc => 2,
        ErrorKind::UnknownMessage => 3,
        ErrorKind::BadPayload => 4,
        ErrorKind::BadInline => 5,
        ErrorKind::TooDeep => 6,
        ErrorKind::OutOfRange => 7,
        ErrorKind::TooLong => 8,
        _ => 9,
    }
}

/// Load python-pure's error classes from its runtime module.
pub fn init_errors(py: Python<'_>, runtime: &Bound<'_, PyModule>) -> PyResult<()> {
    let mut classes = Vec::with_capacity(ERROR_CLASSES.len());
    for name in ERROR_CLASSES {
        classes.push(runtime.getattr(name)?.cast_into::<PyType>()?.unbind());
    }
    // A second import of the module finds them set: nothing to do.
    let _ = ERRORS.set(py, classes);
    Ok(())
}

/// The `imc.IMCError` subclass of `kind`, raised with `detail`.
pub fn error(py: Python<'_>, kind: ErrorKind, detail: impl Into<String>) -> PyErr {
    match ERRORS.get(py) {
        Some(classes) => {
            PyErr::from_type(classes[kind_index(kind)].bind(py).clone(), (detail.into(),))
        }
        None => PyTypeError::new_err(format!("{}: {}", kind.as_str(), detail.into())),
    }
}

/// A Rust codec error as its Python exception.
pub fn codec_error(py: Python<'_>, e: &rs::Error) -> PyErr {
    error(py, e.kind(), e.detail().to_owned())
}

// -- what the generic code knows of each message class --------------------------------

/// The wire type of a scalar field, for the values kept in [`Overrides`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wire {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    I64,
    F32,
    F64,
    Text,
    Raw,
}

impl Wire {
    fn int_range(self) -> Option<(i64, i64)> {
        Some(match self {
            Wire::I8 => (i8::MIN.into(), i8::MAX.into()),
            Wire::U8 => (0, u8::MAX.into()),
            Wire::I16 => (i16::MIN.into(), i16::MAX.into()),
            Wire::U16 => (0, u16::MAX.into()),
            Wire::I32 => (i32::MIN.into(), i32::MAX.into()),
            Wire::U32 => (0, u32::MAX.into()),
            Wire::I64 => (i64::MIN, i64::MAX),
            _ => return None,
        })
    }

    fn name(self) -> &'static str {
        match self {
            Wire::I8 => "int8_t",
            Wire::U8 => "uint8_t",
            Wire::I16 => "int16_t",
            Wire::U16 => "uint16_t",
            Wire::I32 => "int32_t",
            Wire::U32 => "uint32_t",
            Wire::I64 => "int64_t",
            Wire::F32 => "fp32_t",
            Wire::F64 => "fp64_t",
            Wire::Text => "plaintext",
            Wire::Raw => "rawdata",
        }
    }
}

/// Writes the payload of the message `obj` (a message of this class) at
/// nesting `depth` (1 for a top-level message).
pub type WriteFn = fn(&Bound<'_, PyAny>, &mut Writer<'_>, usize) -> PyResult<()>;

/// Reads field `index` of the message `obj` (of this class).
pub type GetFn = fn(&Bound<'_, PyAny>, u16) -> PyResult<Py<PyAny>>;

/// Sets field `index` of the message `obj` (of this class).
pub type SetFn = fn(&Bound<'_, PyAny>, u16, &Bound<'_, PyAny>) -> PyResult<()>;

/// One message class: its identity, its attributes and how to read, set and
/// write them.
#[derive(Debug)]
pub struct Info {
    /// The message id.
    pub id: u16,
    /// The abbreviation.
    pub abbrev: &'static str,
    /// The Python attribute of each field, in field order.
    pub attrs: &'static [&'static str],
    /// Writes the payload.
    pub write: WriteFn,
    /// Reads a field.
    pub get: GetFn,
    /// Sets a field.
    pub set: SetFn,
}

/// The error of a field index a class does not have (a bug, never an input).
pub fn no_field(index: u16) -> PyErr {
    pyo3::exceptions::PyAttributeError::new_err(format!("no field {index}"))
}

/// A field of a message class: a data descriptor on the class that reads and
/// sets the value in the object's Rust struct.
#[pyclass(module = "imc", name = "Field", frozen)]
pub struct Field {
    info: &'static Info,
    index: u16,
}

#[pymethods]
impl Field {
    fn __get__(
        slf: &Bound<'_, Self>,
        obj: Option<&Bound<'_, PyAny>>,
        _owner: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Py<PyAny>> {
        let this = slf.get();
        match obj {
            Some(obj) if !obj.is_none() => (this.info.get)(obj, this.index),
            _ => Ok(slf.clone().into_any().unbind()),
        }
    }

    fn __set__(&self, obj: &Bound<'_, PyAny>, value: &Bound<'_, PyAny>) -> PyResult<()> {
        (self.info.set)(obj, self.index, value)
    }

    fn __delete__(&self, _obj: &Bound<'_, PyAny>) -> PyResult<()> {
        let attr = self.info.attrs[usize::from(self.index)];
        Err(pyo3::exceptions::PyAttributeError::new_err(format!(
            "cannot delete {}.{attr}",
            self.info.abbrev
        )))
    }

    fn __repr__(&self) -> String {
        format!(
            "<field {}.{}>",
            self.info.abbrev,
            self.info.attrs[usize::from(self.index)]
        )
    }
}

/// Put a [`Field`] on the class for every field of the message.
pub fn add_fields(cls: &Bound<'_, PyType>, info: &'static Info) -> PyResult<()> {
    for (index, attr) in info.attrs.iter().enumerate() {
        let index = u16::try_from(index).map_err(|_| no_field(u16::MAX))?;
        cls.setattr(*attr, Bound::new(cls.py(), Field { info, index })?)?;
    }
    Ok(())
}

/// Which messages an inline field or a message-list accepts.
#[derive(Debug, Clone, Copy)]
pub enum Allowed {
    /// Any message of the spec.
    Any,
    /// The messages of these ids (one message or a group).
    Ids(&'static [u16]),
}

impl Allowed {
    fn allows(self, id: u16) -> bool {
        match self {
            Allowed::Any => true,
            Allowed::Ids(ids) => ids.contains(&id),
        }
    }
}

// -- values kept as Python gave them ------------------------------------------------------

/// The attributes of one object whose value Python set and the Rust field
/// cannot hold as given; checked and written when encoding. Empty (no
/// allocation) for every decoded message.
#[derive(Debug, Default)]
pub struct Overrides(Option<Vec<(u16, Py<PyAny>)>>);

impl Overrides {
    /// Whether every value is in the Rust fields.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.0.is_none()
    }

    /// The value kept for field `index`, if any.
    #[inline]
    pub fn get(&self, py: Python<'_>, index: u16) -> Option<Py<PyAny>> {
        let kept = self.0.as_ref()?;
        kept.iter()
            .find(|(i, _)| *i == index)
            .map(|(_, v)| v.clone_ref(py))
    }

    /// The value kept for field `index`, borrowed.
    #[inline]
    pub fn value(&self, index: u16) -> Option<&Py<PyAny>> {
        let kept = self.0.as_ref()?;
        kept.iter().find(|(i, _)| *i == index).map(|(_, v)| v)
    }

    /// Keep `value` for field `index`.
    pub fn keep(&mut self, index: u16, value: &Bound<'_, PyAny>) {
        let kept = self.0.get_or_insert_with(Default::default);
        match kept.iter_mut().find(|(i, _)| *i == index) {
            Some(slot) => slot.1 = value.clone().unbind(),
            None => kept.push((index, value.clone().unbind())),
        }
    }

    /// Forget the value kept for field `index`: the Rust field holds it now.
    #[inline]
    pub fn clear(&mut self, index: u16) {
        if let Some(kept) = self.0.as_mut() {
            kept.retain(|(i, _)| *i != index);
            if kept.is_empty() {
                self.0 = None;
            }
        }
    }
}

// -- setting fields from Python ---------------------------------------------------------

/// Set an integer field: a plain `int` in range goes into the Rust field; any
/// other value is kept as given (an `int` subclass in range goes into both,
/// so reading it back gives the very object).
pub fn set_int<T: TryFrom<i64>>(
    dst: &mut T,
    over: &mut Overrides,
    index: u16,
    value: &Bound<'_, PyAny>,
) {
    if value.is_instance_of::<PyInt>() && !value.is_instance_of::<PyBool>() {
        if let Some(v) = value
            .extract::<i64>()
            .ok()
            .and_then(|v| T::try_from(v).ok())
        {
            *dst = v;
            if value.is_exact_instance_of::<PyInt>() {
                over.clear(index);
                return;
            }
        }
    }
    over.keep(index, value);
}

/// Set an fp64 field: a `float` goes into the Rust field; anything else is kept.
pub fn set_f64(dst: &mut f64, over: &mut Overrides, index: u16, value: &Bound<'_, PyAny>) {
    if value.is_exact_instance_of::<PyFloat>() {
        if let Ok(v) = value.extract::<f64>() {
            *dst = v;
            over.clear(index);
            return;
        }
    }
    over.keep(index, value);
}

/// Set an fp32 field: a `float` exact in single precision goes into the Rust
/// field; one that rounds goes in rounded and is kept as given too (python-pure
/// rounds only when writing); anything else is kept.
pub fn set_f32(dst: &mut f32, over: &mut Overrides, index: u16, value: &Bound<'_, PyAny>) {
    if value.is_exact_instance_of::<PyFloat>() {
        if let Ok(v) = value.extract::<f64>() {
            #[allow(clippy::cast_possible_truncation)]
            let single = v as f32;
            if single.is_finite() || !v.is_finite() {
                *dst = single;
                if f64::from(single) == v || v.is_nan() {
                    over.clear(index);
                    return;
                }
            }
        }
    }
    over.keep(index, value);
}

/// Set a plaintext field: a `str` goes into the Rust field as its bytes
/// (UTF-8, lone surrogates from `surrogateescape` back to their bytes); a
/// `str` no byte string maps to, or anything else, is kept.
pub fn set_text(dst: &mut rs::Text, over: &mut Overrides, index: u16, value: &Bound<'_, PyAny>) {
    if value.is_exact_instance_of::<PyString>() {
        if let Ok(bytes) = text_bytes(value) {
            dst.0.clear();
            dst.0.extend_from_slice(&bytes);
            over.clear(index);
            return;
        }
    }
    over.keep(index, value);
}

/// Set a rawdata field: `bytes` go into the Rust field; anything else is kept.
pub fn set_raw(dst: &mut Vec<u8>, over: &mut Overrides, index: u16, value: &Bound<'_, PyAny>) {
    if let Ok(b) = value.cast_exact::<PyBytes>() {
        dst.clear();
        dst.extend_from_slice(b.as_bytes());
        over.clear(index);
        return;
    }
    over.keep(index, value);
}

// -- reading fields into Python ---------------------------------------------------------

/// The `str` of plaintext bytes: UTF-8, every other byte as a lone surrogate
/// (`surrogateescape`), so that writing it back gives the same bytes.
pub fn text_to_py(py: Python<'_>, bytes: &[u8]) -> PyResult<Py<PyAny>> {
    match std::str::from_utf8(bytes) {
        Ok(s) => Ok(PyString::new(py, s).into_any().unbind()),
        Err(_) => {
            let raw = PyBytes::new(py, bytes);
            Ok(PyString::from_encoded_object(
                raw.as_any(),
                Some(c"utf-8"),
                Some(c"surrogateescape"),
            )?
            .into_any()
            .unbind())
        }
    }
}

/// The bytes a `str` (or subclass) stands for, as `text_to_py` maps them.
pub fn text_bytes(value: &Bound<'_, PyAny>) -> PyResult<Vec<u8>> {
    let s = value.cast::<PyString>()?;
    match s.to_str() {
        Ok(text) => Ok(text.as_bytes().to_vec()),
        Err(_) => {
            let raw = s.call_method1("encode", ("utf-8", "surrogateescape"))?;
            Ok(raw.cast::<PyBytes>()?.as_bytes().to_vec())
        }
    }
}

/// A Python `int`.
#[inline]
pub fn int_to_py(py: Python<'_>, v: i64) -> Py<PyAny> {
    match v.into_pyobject(py) {
        Ok(o) => o.into_any().unbind(),
        Err(never) => match never {},
    }
}

/// A Python `float`.
#[inline]
pub fn float_to_py(py: Python<'_>, v: f64) -> Py<PyAny> {
    PyFloat::new(py, v).into_any().unbind()
}

/// A Python `bytes`.
#[inline]
pub fn raw_to_py(py: Python<'_>, v: &[u8]) -> Py<PyAny> {
    PyBytes::new(py, v).into_any().unbind()
}

/// A Python `list` of Rust messages (`None` for a null element), each made a
/// Python object by `wrap`.
pub fn list_to_py<T>(
    py: Python<'_>,
    items: Vec<Option<T>>,
    wrap: fn(Python<'_>, T) -> PyResult<Py<PyAny>>,
) -> PyResult<Py<PyAny>> {
    let objects = items
        .into_iter()
        .map(|m| match m {
            Some(m) => wrap(py, m),
            None => Ok(py.None()),
        })
        .collect::<PyResult<Vec<_>>>()?;
    Ok(PyList::new(py, objects)?.into_any().unbind())
}

/// An inline Rust message as a Python object, or `None`.
pub fn inline_to_py<T>(
    py: Python<'_>,
    item: Option<Box<T>>,
    wrap: fn(Python<'_>, T) -> PyResult<Py<PyAny>>,
) -> PyResult<Py<PyAny>> {
    match item {
        None => Ok(py.None()),
        Some(m) => wrap(py, *m),
    }
}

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
    let info = match value.cast::<Message>() {
        Ok(m) => m.try_borrow()?.info,
        Err(_) => None,
    };
    let Some(info) = info.filter(|i| allowed.allows(i.id)) else {
        return Err(not_allowed(value, what));
    };
    check_depth(py, depth + 1, encode_limit())?;
    w.u16(info.id).map_err(|e| codec_error(py, &e))?;
    (info.write)(value, w, depth + 1)
}

/// What the generic writers need of a message class.
pub trait PyMessage: PyClass {
    /// The message id.
    const ID: u16;
    /// Write the payload at nesting `depth` (1 at the top).
    fn write_fields(&self, py: Python<'_>, w: &mut Writer<'_>, depth: usize) -> PyResult<()>;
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

/// Write one inline message Python holds (`None` for null) of the one type
/// `T` the field allows, inlined in a message at `depth`.
pub fn write_inline_one<T: PyMessage>(
    w: &mut Writer<'_>,
    value: &Bound<'_, PyAny>,
    depth: usize,
    what: &str,
) -> PyResult<()> {
    let py = value.py();
    if value.is_none() {
        return ok(py, w.u16(rs::NULL_ID));
    }
    let Ok(m) = value.cast::<T>() else {
        return Err(not_allowed(value, what));
    };
    check_depth(py, depth + 1, encode_limit())?;
    ok(py, w.u16(T::ID))?;
    m.try_borrow()?.write_fields(py, w, depth + 1)
}

/// Write a message-list Python holds (a `list` or `tuple`) of the one type `T`.
pub fn write_list_one<T: PyMessage>(
    w: &mut Writer<'_>,
    value: &Bound<'_, PyAny>,
    depth: usize,
    what: &str,
) -> PyResult<()> {
    let py = value.py();
    if let Ok(l) = value.cast::<PyList>() {
        ok(py, w.count(list_count(py, l.len(), what)?))?;
        for item in l.iter() {
            write_inline_one::<T>(w, &item, depth, what)?;
        }
    } else if let Ok(t) = value.cast::<PyTuple>() {
        ok(py, w.count(list_count(py, t.len(), what)?))?;
        for item in t.iter() {
            write_inline_one::<T>(w, &item, depth, what)?;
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

/// Map a Rust codec result into Python's.
#[inline]
pub fn ok(py: Python<'_>, r: Result<(), rs::Error>) -> PyResult<()> {
    r.map_err(|e| codec_error(py, &e))
}

// -- the base class ------------------------------------------------------------------------

const TIMESTAMP: u16 = 0;
const SRC: u16 = 1;
const SRC_ENT: u16 = 2;
const DST: u16 = 3;
const DST_ENT: u16 = 4;
const EXTRA: u16 = 5;

/// The attributes of a message's state besides its fields (`Message.__reduce__`).
const STATE_HEADER: &[&str] = &["timestamp", "src", "src_ent", "dst", "dst_ent", "extra"];

/// The message `Message.__reduce__` describes: an object of the class of that
/// abbrev with the attributes of the state set (as keyword arguments would).
/// What pickle and `copy` call; an abbrev this spec does not define is
/// unknown_message, an attribute the class lacks bad_value.
#[pyfunction]
#[pyo3(name = "_restore")]
pub fn restore(py: Python<'_>, abbrev: &str, state: &Bound<'_, PyDict>) -> PyResult<Py<PyAny>> {
    let registry = py.get_type::<Message>().getattr("_registry")?;
    let Some(cls) = registry
        .getattr("by_abbrev")?
        .cast_into::<PyDict>()?
        .get_item(abbrev)?
    else {
        return Err(error(
            py,
            ErrorKind::UnknownMessage,
            format!("no message {abbrev:?} in this spec"),
        ));
    };
    let obj = cls.call0()?;
    for (key, value) in state.iter() {
        let key = key.cast_into::<PyString>()?;
        if !obj.hasattr(&key)? {
            return Err(error(
                py,
                ErrorKind::BadValue,
                format!("{abbrev} has no attribute {key}"),
            ));
        }
        obj.setattr(&key, value)?;
    }
    Ok(obj.unbind())
}

/// Base of every message class: the header fields of a top-level message
/// (unused when the message is inlined) and the payload bytes after the last
/// field. Instantiate a message class, not this one.
#[pyclass(module = "imc", name = "Message", subclass)]
#[derive(Debug, Default)]
pub struct Message {
    /// The class's identity (`None` only for an object of no message class).
    pub info: Option<&'static Info>,
    /// The header values.
    pub header: rs::Header,
    /// Payload bytes after the last field.
    pub extra: Vec<u8>,
    /// Header values or `extra` that Python set and the fields cannot hold.
    pub over: Overrides,
}

impl Message {
    /// A message base with the default header.
    pub fn new(info: &'static Info) -> Self {
        Self {
            info: Some(info),
            ..Self::default()
        }
    }

    /// A message base with a decoded header and leftover bytes.
    pub fn with_header(info: &'static Info, header: rs::Header, extra: Vec<u8>) -> Self {
        Self {
            info: Some(info),
            header,
            extra,
            over: Overrides::default(),
        }
    }
}

#[pymethods]
impl Message {
    /// Keyword arguments set the attributes of the same names; a message-list
    /// given as None is an empty list.
    #[pyo3(signature = (*args, **kwargs))]
    fn __init__(
        slf: &Bound<'_, Self>,
        args: &Bound<'_, PyTuple>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<()> {
        let cls = slf.get_type();
        let name = cls.name()?;
        if slf.try_borrow()?.info.is_none() {
            return Err(PyTypeError::new_err(format!(
                "{name} is abstract: instantiate a message class"
            )));
        }
        if !args.is_empty() {
            return Err(PyTypeError::new_err(format!(
                "{name}() takes keyword arguments only"
            )));
        }
        let Some(kwargs) = kwargs else { return Ok(()) };
        let fields = cls.getattr("_FIELDS")?;
        for (key, value) in kwargs.iter() {
            let key = key.cast_into::<PyString>()?;
            let k = key.to_str()?;
            let mut wire = None;
            if matches!(k, "timestamp" | "src" | "src_ent" | "dst" | "dst_ent") {
                wire = Some(String::new());
            } else {
                for f in fields.try_iter()? {
                    let f = f?;
                    if f.getattr("attr")?.cast::<PyString>()?.to_str()? == k {
                        wire = Some(f.getattr("wire")?.extract::<String>()?);
                        break;
                    }
                }
            }
            match wire {
                None => {
                    return Err(PyTypeError::new_err(format!(
                        "{name}() got an unexpected keyword argument '{k}'"
                    )));
                }
                Some(w) if w == "message-list" && value.is_none() => {
                    slf.setattr(&key, PyList::empty(slf.py()))?;
                }
                Some(_) => slf.setattr(&key, value)?,
            }
        }
        Ok(())
    }

    /// Equal when of the same class with equal leftover bytes, header values
    /// and fields, as python-pure compares.
    fn __eq__(slf: &Bound<'_, Self>, other: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let py = slf.py();
        let cls = slf.get_type();
        if !other.get_type().is(&cls) {
            return Ok(py.NotImplemented());
        }
        let same = |attr: &Bound<'_, PyString>| -> PyResult<bool> {
            slf.getattr(attr)?.eq(other.getattr(attr)?)
        };
        for attr in ["extra", "timestamp", "src", "src_ent", "dst", "dst_ent"] {
            if !same(&PyString::new(py, attr))? {
                return Ok(false.into_pyobject(py)?.to_owned().into_any().unbind());
            }
        }
        for f in cls.getattr("_FIELDS")?.try_iter()? {
            if !same(&f?.getattr("attr")?.cast_into::<PyString>()?)? {
                return Ok(false.into_pyobject(py)?.to_owned().into_any().unbind());
            }
        }
        Ok(true.into_pyobject(py)?.to_owned().into_any().unbind())
    }

    /// Pickling, `copy.copy` and `copy.deepcopy`: the message's class, by
    /// abbrev, and its state (the header values, `extra` and every field, as
    /// the Python objects the attributes give), which the module's `_restore`
    /// sets again. A deep copy copies the state first, nested messages too.
    #[allow(clippy::type_complexity)]
    fn __reduce__(slf: &Bound<'_, Self>) -> PyResult<(Py<PyAny>, (&'static str, Py<PyDict>))> {
        let py = slf.py();
        let Some(info) = slf.try_borrow()?.info else {
            let name = slf.get_type().name()?;
            return Err(PyTypeError::new_err(format!(
                "cannot pickle {name}: not a message class"
            )));
        };
        let state = PyDict::new(py);
        for attr in STATE_HEADER.iter().chain(info.attrs) {
            state.set_item(*attr, slf.getattr(*attr)?)?;
        }
        let restore = py.get_type::<Message>().getattr("_restore")?;
        Ok((restore.unbind(), (info.abbrev, state.unbind())))
    }

    /// Seconds since the Unix epoch (header).
    #[getter]
    fn timestamp(&self, py: Python<'_>) -> Py<PyAny> {
        self.over
            .get(py, TIMESTAMP)
            .unwrap_or_else(|| float_to_py(py, self.header.timestamp))
    }

    #[setter]
    fn set_timestamp(&mut self, value: &Bound<'_, PyAny>) {
        set_f64(&mut self.header.timestamp, &mut self.over, TIMESTAMP, value);
    }

    /// Source system (header).
    #[getter]
    fn src(&self, py: Python<'_>) -> Py<PyAny> {
        self.over
            .get(py, SRC)
            .unwrap_or_else(|| int_to_py(py, self.header.src.into()))
    }

    #[setter]
    fn set_src(&mut self, value: &Bound<'_, PyAny>) {
        set_int(&mut self.header.src, &mut self.over, SRC, value);
    }

    /// Source entity (header).
    #[getter]
    fn src_ent(&self, py: Python<'_>) -> Py<PyAny> {
        self.over
            .get(py, SRC_ENT)
            .unwrap_or_else(|| int_to_py(py, self.header.src_ent.into()))
    }

    #[setter]
    fn set_src_ent(&mut self, value: &Bound<'_, PyAny>) {
        set_int(&mut self.header.src_ent, &mut self.over, SRC_ENT, value);
    }

    /// Destination system (header).
    #[getter]
    fn dst(&self, py: Python<'_>) -> Py<PyAny> {
        self.over
            .get(py, DST)
            .unwrap_or_else(|| int_to_py(py, self.header.dst.into()))
    }

    #[setter]
    fn set_dst(&mut self, value: &Bound<'_, PyAny>) {
        set_int(&mut self.header.dst, &mut self.over, DST, value);
    }

    /// Destination entity (header).
    #[getter]
    fn dst_ent(&self, py: Python<'_>) -> Py<PyAny> {
        self.over
            .get(py, DST_ENT)
            .unwrap_or_else(|| int_to_py(py, self.header.dst_ent.into()))
    }

    #[setter]
    fn set_dst_ent(&mut self, value: &Bound<'_, PyAny>) {
        set_int(&mut self.header.dst_ent, &mut self.over, DST_ENT, value);
    }

    /// Payload bytes after the last field, as read; written back after the fields.
    #[getter]
    fn extra(&self, py: Python<'_>) -> Py<PyAny> {
        self.over
            .get(py, EXTRA)
            .unwrap_or_else(|| raw_to_py(py, &self.extra))
    }

    #[setter]
    fn set_extra(&mut self, value: &Bound<'_, PyAny>) {
        set_raw(&mut self.extra, &mut self.over, EXTRA, value);
    }
}

/// The messages of the spec by id and abbrev, and the groups by abbrev: what
/// python-pure's generic code (JSON, checks) looks classes up in.
#[pyclass(module = "imc", name = "Registry", frozen)]
pub struct Registry {
    /// Message classes by id.
    #[pyo3(get)]
    by_id: Py<PyDict>,
    /// Message classes by abbrev.
    #[pyo3(get)]
    by_abbrev: Py<PyDict>,
    /// Group classes by abbrev.
    #[pyo3(get)]
    groups: Py<PyDict>,
}

impl Registry {
    /// A registry of these classes.
    pub fn new(by_id: Py<PyDict>, by_abbrev: Py<PyDict>, groups: Py<PyDict>) -> Self {
        Self {
            by_id,
            by_abbrev,
            groups,
        }
    }
}

#[pymethods]
impl Registry {
    /// The class an inline field of this target (a message or group abbrev,
    /// or None for any message) holds.
    #[pyo3(signature = (abbrev))]
    fn target(&self, py: Python<'_>, abbrev: Option<&str>) -> PyResult<Py<PyAny>> {
        let Some(abbrev) = abbrev else {
            return Ok(py.get_type::<Message>().into_any().unbind());
        };
        if let Some(cls) = self.by_abbrev.bind(py).get_item(abbrev)? {
            return Ok(cls.unbind());
        }
        match self.groups.bind(py).get_item(abbrev)? {
            Some(cls) => Ok(cls.unbind()),
            None => Err(pyo3::exceptions::PyKeyError::new_err(abbrev.to_owned())),
        }
    }
}

// -- decode and encode -------------------------------------------------------------------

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
    let base = msg.cast::<Message>().ok().and_then(|m| {
        let b = m.try_borrow().ok()?;
        b.info.map(|i| (i, b.header, b.over.is_empty()))
    });
    let Some((info, header, plain_header)) = base else {
        let name = msg.get_type().name()?;
        return Err(error(
            py,
            ErrorKind::BadValue,
            format!("expected a message, got {name}"),
        ));
    };
    let previous = ENCODE_LIMIT.with(|l| l.replace(max_depth));
    let result = SCRATCH.with(|cell| match cell.try_borrow_mut() {
        Ok(mut buf) => write_packet(msg, info, header, plain_header, order, &mut buf, py),
        Err(_) => write_packet(
            msg,
            info,
            header,
            plain_header,
            order,
            &mut vec![0; rs::MAX_PACKET_SIZE],
            py,
        ),
    });
    ENCODE_LIMIT.with(|l| l.set(previous));
    result
}

fn write_packet<'py>(
    msg: &Bound<'py, PyAny>,
    info: &'static Info,
    header: rs::Header,
    plain_header: bool,
    order: ByteOrder,
    buf: &mut [u8],
    py: Python<'py>,
) -> PyResult<Bound<'py, PyBytes>> {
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
    if plain_header {
        ok(py, w.f64(header.timestamp))?;
        ok(py, w.u16(header.src))?;
        ok(py, w.u8(header.src_ent))?;
        ok(py, w.u16(header.dst))?;
        ok(py, w.u8(header.dst_ent))?;
    } else {
        let base = msg.cast::<Message>()?.try_borrow()?;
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
    (info.write)(msg, &mut w, 1)?;
    {
        let base = msg.cast::<Message>()?.try_borrow()?;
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
