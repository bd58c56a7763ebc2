//! The base class of every message (`Message`: the Rust message, header,
//! leftover bytes, the constructor, equality, pickling), the making of message
//! objects from Rust messages, and the `Registry` of the spec's classes.
//!
//! `Message` is the one compiled class of a message: the classes of the spec's
//! messages and groups are Python subclasses of it made at import
//! ([`super::info::make_class`]), so that PyO3's code for a class (its type
//! object, allocation, deallocation, borrow checking) is compiled once, not once
//! per message. An object of a message class holds the Rust crate's
//! `Message` enum and the class's [`Info`]; the generated per-message functions
//! that `Info` points to read, set and write its fields by index.

use pyo3::exceptions::PyTypeError;
use pyo3::ffi;
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::pyclass::{PyTraverseError, PyVisit};
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyList, PyString, PyTuple, PyType};

use imc as rs;
use rs::ErrorKind;

use super::errors::error;
use super::info::Info;
use super::overrides::Overrides;
use super::values::{float_to_py, int_to_py, raw_to_py, set_f64, set_int, set_raw};

pub(super) const TIMESTAMP: u16 = 0;
pub(super) const SRC: u16 = 1;
pub(super) const SRC_ENT: u16 = 2;
pub(super) const DST: u16 = 3;
pub(super) const DST_ENT: u16 = 4;
pub(super) const EXTRA: u16 = 5;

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

/// The message state the generated per-message code reads and writes: the
/// Rust message, and the Python values of its fields that it does not hold.
#[derive(Debug, Default)]
pub struct Body {
    /// The Rust message (of the object's class).
    pub msg: rs::Message,
    /// Field values Python set that the Rust fields cannot hold as given, and
    /// the Python objects of fields that hold messages once read (by field index).
    pub over: Overrides,
}

/// Base of every message class: the Rust message, the header fields of a
/// top-level message (unused when the message is inlined) and the payload bytes
/// after the last field. Instantiate a message class, not this one.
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
    /// The message and its fields' Python values.
    pub body: Body,
}

/// The classes of the spec by id (sorted), for `Message::new`.
static INFOS: PyOnceLock<&'static [&'static Info]> = PyOnceLock::new();

/// The classes of the spec by the address of their type object (sorted), for
/// `Message::new` to find a class's `Info` without an attribute lookup.
static BY_TYPE: PyOnceLock<Vec<(usize, &'static Info)>> = PyOnceLock::new();

/// Give `Message::new` the spec's classes, sorted by id, once `make_classes`
/// made their Python classes.
pub fn init_infos(py: Python<'_>, infos: &'static [&'static Info]) {
    // A second import of the module finds them set: nothing to do.
    let _ = INFOS.set(py, infos);
    let mut by_type: Vec<(usize, &'static Info)> = infos
        .iter()
        .filter_map(|i| Some((i.cls.get(py)?.bind(py).as_type_ptr() as usize, *i)))
        .collect();
    by_type.sort_unstable_by_key(|(t, _)| *t);
    let _ = BY_TYPE.set(py, by_type);
}

/// The `Info` of the class `cls`: of a class `make_classes` made, found by
/// its address; of a subclass of one, by its `ID` attribute.
fn info_of_class(cls: &Bound<'_, PyType>) -> Option<&'static Info> {
    let py = cls.py();
    if let Some(by_type) = BY_TYPE.get(py) {
        let tp = cls.as_type_ptr() as usize;
        if let Ok(i) = by_type.binary_search_by_key(&tp, |(t, _)| *t) {
            return Some(by_type[i].1);
        }
    }
    cls.getattr(intern!(py, "ID"))
        .ok()
        .and_then(|id| id.extract::<u16>().ok())
        .and_then(|id| info_by_id(py, id))
}

/// The class of message `id`.
fn info_by_id(py: Python<'_>, id: u16) -> Option<&'static Info> {
    let infos = INFOS.get(py)?;
    infos
        .binary_search_by_key(&id, |i| i.id)
        .ok()
        .map(|i| infos[i])
}

/// The Python object of a Rust message of class `info` (the generated
/// `info_of(&msg)`), with a header and leftover bytes.
pub fn wrap(
    py: Python<'_>,
    info: &'static Info,
    msg: rs::Message,
    header: rs::Header,
    extra: Vec<u8>,
) -> PyResult<Py<PyAny>> {
    let Some(cls) = info.cls.get(py) else {
        return Err(error(
            py,
            ErrorKind::UnknownMessage,
            format!("no class made for {}", info.abbrev),
        ));
    };
    let state = Message {
        info: Some(info),
        header,
        extra,
        over: Overrides::default(),
        body: Body {
            msg,
            over: Overrides::default(),
        },
    };
    let obj = Bound::new(py, state)?;
    let cls = cls.bind(py);
    // SAFETY: `obj` is a new `Message` object that nothing else holds; `cls` is
    // a subclass of `Message` that `make_class` made without instance dict or
    // slots, so the two have one layout (checked there, as CPython checks an
    // assignment to `__class__`): the object becomes one of `cls` exactly as
    // `obj.__class__ = cls` would make it, the new (heap) type referenced and
    // the old one released. Nothing of the object depends on its type but
    // its methods and deallocation, which `cls` inherits from `Message`.
    unsafe {
        let raw = obj.as_ptr();
        let old = (*raw).ob_type;
        ffi::Py_INCREF(cls.as_ptr());
        (*raw).ob_type = cls.as_type_ptr();
        ffi::Py_DECREF(old.cast());
    }
    Ok(obj.into_any().unbind())
}

/// The Python object of an inline Rust message of class `info`.
pub fn wrap_inline(py: Python<'_>, info: &'static Info, msg: rs::Message) -> PyResult<Py<PyAny>> {
    wrap(py, info, msg, rs::Header::default(), Vec::new())
}

#[pymethods]
impl Message {
    /// An object of a message class with the default values; of no message
    /// class (`Message` itself, a group) an object `__init__` refuses.
    #[new]
    #[classmethod]
    #[pyo3(signature = (*_args, **_kwargs))]
    fn new(
        cls: &Bound<'_, PyType>,
        _args: &Bound<'_, PyTuple>,
        _kwargs: Option<&Bound<'_, PyDict>>,
    ) -> Self {
        let info = info_of_class(cls);
        let msg = info.and_then(|i| rs::Message::default_for_id(i.id));
        // (built field by field: `..Self::default()` would make and drop a second message)
        let (info, msg) = match msg {
            Some(msg) => (info, msg),
            None => (None, rs::Message::default()),
        };
        Self {
            info,
            header: rs::Header::default(),
            extra: Vec::new(),
            over: Overrides::default(),
            body: Body {
                msg,
                over: Overrides::default(),
            },
        }
    }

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

    /// The Python objects the message holds, for the cycle collector: the
    /// values kept of its fields (the objects of inline and list fields among
    /// them) and of its header and `extra`. (PyO3 skips the call while the
    /// object is borrowed mutably; then the collector counts what it holds as
    /// referenced from outside, and frees nothing of it that pass.)
    fn __traverse__(&self, visit: PyVisit<'_>) -> Result<(), PyTraverseError> {
        self.over.traverse(visit)?;
        self.body.over.traverse(visit)
    }

    /// Drop the Python objects the message holds, to break a cycle the
    /// collector found: the fields that held them read as the Rust message
    /// has them (an inline or list field as empty). They are dropped after
    /// the borrow ends, since dropping one may run Python code that reads
    /// this message.
    fn __clear__(slf: &Bound<'_, Self>) {
        let kept = match slf.try_borrow_mut() {
            Ok(mut m) => (m.over.take(), m.body.over.take()),
            Err(_) => return,
        };
        drop(kept);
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
