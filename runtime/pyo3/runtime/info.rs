//! What the generic code knows of each message class: the wire type of a scalar
//! field, the class's `Info` (id, abbrev, attributes, how to read, set and write
//! them, its Python class), the `Field` descriptor on the class, the making of
//! the class at import, and which messages an inline field accepts.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

use imc::Writer;

use super::errors::ok;
use super::message::{Body, Message};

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
    pub(super) fn int_range(self) -> Option<(i64, i64)> {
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

    pub(super) fn name(self) -> &'static str {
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

/// Writes the payload of a message of this class whose `Body` holds values
/// Python set (a message with none is written by the Rust crate alone) at
/// nesting `depth` (1 for a top-level message).
pub type WriteFn = fn(Python<'_>, &Body, &mut Writer<'_>, usize) -> PyResult<()>;

/// Reads field `index` of the message `obj` (of this class).
pub type GetFn = fn(&Bound<'_, Message>, u16) -> PyResult<Py<PyAny>>;

/// Sets field `index` of the message `obj` (of this class).
pub type SetFn = fn(&Bound<'_, Message>, u16, &Bound<'_, PyAny>) -> PyResult<()>;

/// One message class: its identity, its attributes, how to read, set and
/// write them, and the Python class made for it at import.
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
    /// The Python class (a subclass of `Message`), made by [`make_class`].
    pub cls: PyOnceLock<Py<PyType>>,
}

impl std::fmt::Debug for Info {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Info")
            .field("id", &self.id)
            .field("abbrev", &self.abbrev)
            .finish_non_exhaustive()
    }
}

/// The error of a field index a class does not have (a bug, never an input).
pub fn no_field(index: u16) -> PyErr {
    pyo3::exceptions::PyAttributeError::new_err(format!("no field {index}"))
}

/// The [`GetFn`] of a message without fields.
pub fn get_none(_obj: &Bound<'_, Message>, index: u16) -> PyResult<Py<PyAny>> {
    Err(no_field(index))
}

/// The [`SetFn`] of a message without fields.
pub fn set_none(_obj: &Bound<'_, Message>, index: u16, _value: &Bound<'_, PyAny>) -> PyResult<()> {
    Err(no_field(index))
}

/// The [`WriteFn`] of a message without fields (it never holds a Python value).
pub fn write_none(py: Python<'_>, body: &Body, w: &mut Writer<'_>, depth: usize) -> PyResult<()> {
    ok(py, body.msg.encode_at(w, depth))
}

/// A field of a message class: a data descriptor on the class that reads and
/// sets the value in the object's Rust message.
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
            Some(obj) if !obj.is_none() => (this.info.get)(obj.cast::<Message>()?, this.index),
            _ => Ok(slf.clone().into_any().unbind()),
        }
    }

    fn __set__(&self, obj: &Bound<'_, PyAny>, value: &Bound<'_, PyAny>) -> PyResult<()> {
        (self.info.set)(obj.cast::<Message>()?, self.index, value)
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

/// Make the Python class of a message (or, with no `info`, of a group): a
/// subclass of `bases` named `name`, in module `imc`, without an instance dict
/// (`__slots__ = ()`), with a [`Field`] for every field of the message. The
/// compiled state is the `Message` base's; the class adds only its name, its
/// bases (the groups), its docstring and its descriptors.
pub fn make_class<'py>(
    name: &Bound<'py, PyAny>,
    bases: &Bound<'py, PyTuple>,
    doc: &Bound<'py, PyAny>,
    info: Option<&'static Info>,
) -> PyResult<Bound<'py, PyType>> {
    let py = name.py();
    let ns = PyDict::new(py);
    ns.set_item("__slots__", PyTuple::empty(py))?;
    ns.set_item("__module__", "imc")?;
    ns.set_item("__qualname__", name)?;
    ns.set_item("__doc__", doc)?;
    if let Some(info) = info {
        for (index, attr) in info.attrs.iter().enumerate() {
            let index = u16::try_from(index).map_err(|_| no_field(u16::MAX))?;
            ns.set_item(*attr, Bound::new(py, Field { info, index })?)?;
        }
    }
    let cls = py
        .get_type::<PyType>()
        .call1((name, bases, ns))?
        .cast_into::<PyType>()?;
    // `wrap` makes a `Message` object one of this class: the two must have one
    // layout, as CPython requires of an assignment to `__class__`
    let base = py.get_type::<Message>();
    for attr in [
        "__basicsize__",
        "__itemsize__",
        "__dictoffset__",
        "__weakrefoffset__",
    ] {
        if !cls.getattr(attr)?.eq(base.getattr(attr)?)? {
            return Err(PyTypeError::new_err(format!(
                "{name}: its {attr} is not Message's"
            )));
        }
    }
    if let Some(info) = info {
        // a second import of the module (the same library) keeps the first classes
        let _ = info.cls.set(py, cls.clone().unbind());
    }
    Ok(cls)
}

/// Give `ours` the class attributes of python-pure's `theirs` that are plain
/// values or classes (ids, names, sizes, flags, field tables, nested
/// enumerations): the same objects, so both implementations share them.
pub fn share_class_attributes(ours: &Bound<'_, PyType>, theirs: &Bound<'_, PyAny>) -> PyResult<()> {
    let items = theirs.getattr("__dict__")?.call_method0("items")?;
    for item in items.try_iter()? {
        let (key, value): (String, Bound<'_, PyAny>) = item?.extract()?;
        if key.starts_with("__") || value.hasattr("__get__")? {
            continue;
        }
        ours.setattr(key.as_str(), value)?;
    }
    Ok(())
}

/// The spec's classes, as [`make_classes`] made them.
pub struct Classes<'py> {
    /// The group classes by abbrev, in python-pure's order.
    pub groups: Bound<'py, PyDict>,
    /// The message classes by id, in id order.
    pub by_id: Bound<'py, PyDict>,
    /// The message classes by abbrev, in id order.
    pub by_abbrev: Bound<'py, PyDict>,
}

/// Make python-pure's group and message classes again over the compiled
/// `base`: the same names, bases, docstrings and class attributes, the message
/// classes with the fields of `infos` (the spec's classes in id order, as
/// python-pure's `MESSAGES`).
pub fn make_classes<'py>(
    base: &Bound<'py, PyType>,
    pure: &Bound<'py, PyModule>,
    infos: &'static [&'static Info],
) -> PyResult<Classes<'py>> {
    let py = base.py();
    let pure_base = pure.getattr("Message")?;
    // python-pure's class -> ours, for the bases
    let made = PyDict::new(py);
    made.set_item(&pure_base, base)?;
    let remake = |theirs: &Bound<'py, PyAny>, info: Option<&'static Info>| {
        let mut bases = Vec::new();
        for b in theirs.getattr("__bases__")?.try_iter()? {
            let b = b?;
            match made.get_item(&b)? {
                Some(ours) => bases.push(ours),
                None => {
                    return Err(PyTypeError::new_err(format!(
                        "{theirs}: its base {b} has no compiled class"
                    )))
                }
            }
        }
        let bases = PyTuple::new(py, bases)?;
        let doc = theirs.getattr("__doc__")?;
        let ours = make_class(&theirs.getattr("__name__")?, &bases, &doc, info)?;
        share_class_attributes(&ours, theirs)?;
        made.set_item(theirs, &ours)?;
        Ok(ours)
    };
    let groups = PyDict::new(py);
    let registry = pure_base.getattr("_registry")?;
    for (abbrev, theirs) in registry.getattr("groups")?.cast_into::<PyDict>()?.iter() {
        groups.set_item(abbrev, remake(&theirs, None)?)?;
    }
    let by_id = PyDict::new(py);
    let by_abbrev = PyDict::new(py);
    let messages = pure.getattr("MESSAGES")?.cast_into::<PyTuple>()?;
    if messages.len() != infos.len() {
        return Err(PyTypeError::new_err(format!(
            "python-pure has {} messages, the compiled module {}",
            messages.len(),
            infos.len()
        )));
    }
    for (theirs, info) in messages.iter().zip(infos) {
        if theirs.getattr("ID")?.extract::<u16>()? != info.id {
            return Err(PyTypeError::new_err(format!(
                "{theirs} is not message {}",
                info.id
            )));
        }
        let ours = remake(&theirs, Some(info))?;
        by_id.set_item(info.id, &ours)?;
        by_abbrev.set_item(info.abbrev, &ours)?;
    }
    Ok(Classes {
        groups,
        by_id,
        by_abbrev,
    })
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
    pub(super) fn allows(self, id: u16) -> bool {
        match self {
            Allowed::Any => true,
            Allowed::Ids(ids) => ids.contains(&id),
        }
    }
}
