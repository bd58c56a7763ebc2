//! Setting fields from Python (into the Rust struct, or kept in `Overrides`) and
//! reading them into Python objects.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyFloat, PyInt, PyList, PyString};

use imc as rs;

use super::overrides::Overrides;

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
/// Python object by `wrap` (the generated `wrap_any`).
pub fn list_to_py<T: Into<rs::Message>>(
    py: Python<'_>,
    items: Vec<Option<T>>,
    wrap: fn(Python<'_>, rs::Message) -> PyResult<Py<PyAny>>,
) -> PyResult<Py<PyAny>> {
    let objects = items
        .into_iter()
        .map(|m| match m {
            Some(m) => wrap(py, m.into()),
            None => Ok(py.None()),
        })
        .collect::<PyResult<Vec<_>>>()?;
    Ok(PyList::new(py, objects)?.into_any().unbind())
}

/// An inline Rust message as a Python object, or `None`.
pub fn inline_to_py<T: Into<rs::Message>>(
    py: Python<'_>,
    item: Option<Box<T>>,
    wrap: fn(Python<'_>, rs::Message) -> PyResult<Py<PyAny>>,
) -> PyResult<Py<PyAny>> {
    match item {
        None => Ok(py.None()),
        Some(m) => wrap(py, (*m).into()),
    }
}
