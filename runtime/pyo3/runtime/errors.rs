//! Errors: python-pure's exception classes, raised from the Rust codec's error kinds.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;

use imc as rs;
use rs::ErrorKind;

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

/// Map a Rust codec result into Python's.
#[inline]
pub fn ok(py: Python<'_>, r: Result<(), rs::Error>) -> PyResult<()> {
    r.map_err(|e| codec_error(py, &e))
}
