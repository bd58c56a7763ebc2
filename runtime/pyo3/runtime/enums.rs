//! Enumerated and bitfield fields read back as python-pure's `IntEnum` and
//! `IntFlag` members, as python-pure's `read_enum` and `read_flags` give them: the
//! member when the class defines the value (for a bitfield: when every set bit is
//! one of its flags, 0 included), a plain `int` otherwise.
//!
//! The member objects are cached at import: a value below 256 (most of IMC's
//! enumerations are `uint8_t`) is one index into a table; a larger one, or a
//! bitfield's combination of flags, is looked up in the class's own
//! `_value2member_map_`, which `enum` extends with each combination it makes.

use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple};

/// One enumeration or bitfield class of python-pure.
struct Values {
    /// The member of each value below 256 the class defines by name.
    small: Vec<Option<Py<PyAny>>>,
    /// The class's `_value2member_map_` (value -> member).
    members: Py<PyDict>,
    /// The class, called for a bitfield's combination not made yet.
    cls: Py<PyAny>,
    /// A bitfield's defined bits (the OR of its flags); `None` for an enumeration.
    bits: Option<i64>,
}

/// The classes, in the order of the generated `VALUE_CLASSES`.
static VALUES: PyOnceLock<Vec<Values>> = PyOnceLock::new();

const SMALL: usize = 256;

/// Cache the classes named in `classes` (paths in python-pure's messages module,
/// such as `VehicleState.OperationMode`; `true` for a bitfield).
pub fn init_values(
    py: Python<'_>,
    messages: &Bound<'_, PyModule>,
    classes: &[(&str, bool)],
) -> PyResult<()> {
    let mut table = Vec::with_capacity(classes.len());
    for (path, bitfield) in classes {
        let mut cls = messages.clone().into_any();
        for part in path.split('.') {
            cls = cls.getattr(part)?;
        }
        let mut small: Vec<Option<Py<PyAny>>> = (0..SMALL).map(|_| None).collect();
        let mut bits = 0i64;
        let mut any = false;
        let members = cls.getattr("__members__")?.call_method0("values")?;
        for member in members.try_iter()? {
            let member = member?;
            any = true;
            let value: i64 = member.extract()?;
            bits |= value;
            if let Some(slot) = usize::try_from(value).ok().and_then(|i| small.get_mut(i)) {
                if slot.is_none() {
                    *slot = Some(member.unbind());
                }
            }
        }
        table.push(Values {
            small,
            members: cls
                .getattr("_value2member_map_")?
                .cast_into::<PyDict>()?
                .unbind(),
            cls: cls.unbind(),
            // a bitfield without a flag (every value left out by the checker) makes
            // nothing: it is read as an enumeration with no member
            bits: (*bitfield && any).then_some(bits),
        });
    }
    // A second import of the module finds them set: nothing to do.
    let _ = VALUES.set(py, table);
    Ok(())
}

/// The Python value of an enumerated or bitfield field of class `class` (an index
/// into the cached classes): its member, or a plain `int`.
pub fn values_to_py(py: Python<'_>, class: usize, v: i64) -> PyResult<Py<PyAny>> {
    let Some(values) = VALUES.get(py).and_then(|t| t.get(class)) else {
        return Ok(super::int_to_py(py, v));
    };
    if let Some(Some(member)) = usize::try_from(v).ok().and_then(|i| values.small.get(i)) {
        return Ok(member.clone_ref(py));
    }
    let number = super::int_to_py(py, v);
    match values.bits {
        // an enumeration: the small table holds every member below 256
        None if (0..256).contains(&v) => Ok(number),
        None => Ok(match values.members.bind(py).get_item(&number)? {
            Some(member) => member.unbind(),
            None => number,
        }),
        Some(bits) if v >= 0 && v & !bits == 0 => {
            if let Some(member) = values.members.bind(py).get_item(&number)? {
                return Ok(member.unbind());
            }
            Ok(values
                .cls
                .bind(py)
                .call1(PyTuple::new(py, [number])?)?
                .unbind())
        }
        Some(_) => Ok(number),
    }
}
