//! What the generic code knows of each message class: the wire type of a scalar
//! field, the class's `Info` (id, abbrev, attributes, how to read, set and write
//! them), the `Field` descriptor on the class, and which messages an inline field
//! accepts.

use pyo3::prelude::*;
use pyo3::types::PyType;

use imc::Writer;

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
    pub(super) fn allows(self, id: u16) -> bool {
        match self {
            Allowed::Any => true,
            Allowed::Ids(ids) => ids.contains(&id),
        }
    }
}
