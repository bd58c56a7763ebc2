//! The compiled `imc.Framer`, `imc.Frame`, `imc.Skipped` and `imc.frames`:
//! python-pure's framer API (`imc/_pure/framer.py`) over the Rust crate's
//! `imc::framer`, so a stream is framed at Rust speed. Events are the same
//! values as python-pure's: `Frame(offset, data)` and
//! `Skipped(offset, length, reason)`, equal, hashable and shown alike.

use std::collections::VecDeque;

use pyo3::exceptions::{PyStopIteration, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::pyclass::{PyTraverseError, PyVisit};
use pyo3::types::{PyByteArray, PyBytes, PyList, PyMemoryView, PyTuple};

use imc::framer::{Event, Framer as RsFramer};

/// The names this module adds to `imc._native.__all__`.
pub const NAMES: [&str; 4] = ["Frame", "Framer", "Skipped", "frames"];

/// Adds the classes and `frames` to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Frame>()?;
    m.add_class::<Skipped>()?;
    m.add_class::<Framer>()?;
    m.add_class::<Frames>()?;
    m.add_function(wrap_pyfunction!(frames, m)?)?;
    Ok(())
}

/// A packet found in the stream: its stream offset and its bytes, header to CRC.
#[pyclass(module = "imc", name = "Frame", frozen)]
pub struct Frame {
    /// Stream offset of its first byte.
    #[pyo3(get)]
    offset: u64,
    /// The whole packet.
    #[pyo3(get)]
    data: Py<PyBytes>,
}

#[pymethods]
impl Frame {
    #[new]
    fn new(offset: u64, data: Py<PyBytes>) -> Self {
        Frame { offset, data }
    }

    /// The packet's length in bytes.
    #[getter]
    fn length(&self, py: Python<'_>) -> usize {
        self.data.bind(py).as_bytes().len()
    }

    fn __eq__(&self, py: Python<'_>, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<Frame>().is_ok_and(|o| {
            let o = o.get();
            o.offset == self.offset && o.data.bind(py).as_bytes() == self.data.bind(py).as_bytes()
        })
    }

    fn __hash__(&self, py: Python<'_>) -> PyResult<isize> {
        PyTuple::new(
            py,
            [
                self.offset.into_pyobject(py)?.into_any(),
                self.data.bind(py).clone().into_any(),
            ],
        )?
        .hash()
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "Frame(offset={}, data={})",
            self.offset,
            self.data.bind(py).repr()?
        ))
    }
}

/// Bytes the framer skipped: `reason` is "garbage", "bad_crc" or "truncated".
#[pyclass(module = "imc", name = "Skipped", frozen)]
pub struct Skipped {
    /// Stream offset of the first byte skipped.
    #[pyo3(get)]
    offset: u64,
    /// How many bytes.
    #[pyo3(get)]
    length: u64,
    /// Why.
    #[pyo3(get)]
    reason: &'static str,
}

#[pymethods]
impl Skipped {
    #[new]
    fn new(offset: u64, length: u64, reason: &str) -> PyResult<Self> {
        let reason = ["garbage", "bad_crc", "truncated"]
            .into_iter()
            .find(|r| *r == reason)
            .ok_or_else(|| PyValueError::new_err(format!("unknown reason {reason:?}")))?;
        Ok(Skipped {
            offset,
            length,
            reason,
        })
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<Skipped>().is_ok_and(|o| {
            let o = o.get();
            (o.offset, o.length, o.reason) == (self.offset, self.length, self.reason)
        })
    }

    fn __hash__(&self, py: Python<'_>) -> PyResult<isize> {
        (self.offset, self.length, self.reason)
            .into_pyobject(py)?
            .hash()
    }

    fn __repr__(&self) -> String {
        format!(
            "Skipped(offset={}, length={}, reason='{}')",
            self.offset, self.length, self.reason
        )
    }
}

fn to_python(py: Python<'_>, event: Event) -> PyResult<Py<PyAny>> {
    Ok(match event {
        Event::Packet { offset, data } => {
            let data = PyBytes::new(py, &data).unbind();
            Bound::new(py, Frame { offset, data })?.into_any().unbind()
        }
        Event::Skipped {
            offset,
            length,
            reason,
        } => Bound::new(
            py,
            Skipped {
                offset,
                length,
                reason: reason.as_str(),
            },
        )?
        .into_any()
        .unbind(),
    })
}

/// Feeds the bytes of a `bytes`, `bytearray` or `memoryview` to the framer.
fn feed_buffer(
    framer: &mut RsFramer,
    data: &Bound<'_, PyAny>,
    out: &mut Vec<Event>,
) -> PyResult<()> {
    if let Ok(b) = data.cast::<PyBytes>() {
        framer.feed(b.as_bytes(), out);
    } else if let Ok(b) = data.cast::<PyByteArray>() {
        framer.feed(&b.to_vec(), out);
    } else if data.is_instance_of::<PyMemoryView>() {
        let b = data.call_method0("tobytes")?;
        framer.feed(b.cast::<PyBytes>()?.as_bytes(), out);
    } else {
        let name = data.get_type().name()?;
        return Err(PyTypeError::new_err(format!("expected bytes, got {name}")));
    }
    Ok(())
}

fn new_framer(max_packet: usize) -> PyResult<RsFramer> {
    if !(22..=65535).contains(&max_packet) {
        return Err(PyValueError::new_err(format!(
            "max_packet must be 22..65535, not {max_packet}"
        )));
    }
    Ok(RsFramer::with_max_packet(max_packet))
}

/// Finds packets in a byte stream fed in chunks of any size.
///
/// `feed(data)` returns the events that data completes, `finish()` those of
/// the end of the stream; `offset` is the number of bytes fed so far and
/// `buffered` the number held (at most `max_packet`).
#[pyclass(module = "imc", name = "Framer")]
pub struct Framer {
    inner: RsFramer,
    scratch: Vec<Event>,
}

impl Framer {
    fn take(&mut self, py: Python<'_>) -> PyResult<Py<PyList>> {
        let list = PyList::empty(py);
        for e in self.scratch.drain(..) {
            list.append(to_python(py, e)?)?;
        }
        Ok(list.unbind())
    }
}

#[pymethods]
impl Framer {
    #[new]
    #[pyo3(signature = (*, max_packet = 65535))]
    fn new(max_packet: usize) -> PyResult<Self> {
        Ok(Framer {
            inner: new_framer(max_packet)?,
            scratch: Vec::new(),
        })
    }

    /// Bytes fed so far: the stream offset of the next byte fed.
    #[getter]
    fn offset(&self) -> u64 {
        self.inner.offset()
    }

    /// Bytes held, not yet decided (at most `max_packet`).
    #[getter]
    fn buffered(&self) -> usize {
        self.inner.buffered()
    }

    /// The events the bytes `data` complete, in stream order.
    fn feed(&mut self, py: Python<'_>, data: &Bound<'_, PyAny>) -> PyResult<Py<PyList>> {
        feed_buffer(&mut self.inner, data, &mut self.scratch)?;
        self.take(py)
    }

    /// The events of the end of the stream: what is held is scanned once more,
    /// a candidate without all its bytes is truncated. The framer is then empty.
    fn finish(&mut self, py: Python<'_>) -> PyResult<Py<PyList>> {
        self.inner.finish(&mut self.scratch);
        self.take(py)
    }
}

/// The iterator `frames` returns.
#[pyclass(module = "imc", name = "Frames")]
pub struct Frames {
    /// The stream's `read` method, or an iterator of chunks.
    read: Option<Py<PyAny>>,
    chunks: Option<Py<PyAny>>,
    chunk_size: usize,
    framer: RsFramer,
    ready: VecDeque<Event>,
    scratch: Vec<Event>,
    done: bool,
}

#[pymethods]
impl Frames {
    fn __iter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    /// The stream it reads, for the cycle collector (a stream that holds its
    /// own iterator is a cycle). Skipped by PyO3 while `__next__` runs.
    fn __traverse__(&self, visit: PyVisit<'_>) -> Result<(), PyTraverseError> {
        visit.call(&self.read)?;
        visit.call(&self.chunks)
    }

    /// Let go of the stream, to break a cycle the collector found: the
    /// iterator ends. The stream is dropped after the borrow ends.
    fn __clear__(slf: &Bound<'_, Self>) {
        let stream = match slf.try_borrow_mut() {
            Ok(mut f) => (f.read.take(), f.chunks.take()),
            Err(_) => return,
        };
        drop(stream);
    }

    fn __next__(&mut self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        loop {
            if let Some(e) = self.ready.pop_front() {
                return to_python(py, e);
            }
            if self.done {
                return Err(PyStopIteration::new_err(()));
            }
            let chunk = if let Some(read) = &self.read {
                let chunk = read.bind(py).call1((self.chunk_size,))?;
                if chunk.is_truthy()? {
                    Some(chunk)
                } else {
                    None
                }
            } else if let Some(chunks) = &self.chunks {
                match chunks.bind(py).call_method0("__next__") {
                    Ok(chunk) => Some(chunk),
                    Err(e) if e.is_instance_of::<PyStopIteration>(py) => None,
                    Err(e) => return Err(e),
                }
            } else {
                None
            };
            match chunk {
                Some(chunk) => feed_buffer(&mut self.framer, &chunk, &mut self.scratch)?,
                None => {
                    self.done = true;
                    self.framer.finish(&mut self.scratch);
                }
            }
            self.ready.extend(self.scratch.drain(..));
        }
    }
}

/// Every event of a stream: a binary file (read `chunk_size` bytes at a time)
/// or an iterable of byte chunks; the end of the stream is its end.
#[pyfunction]
#[pyo3(signature = (stream, chunk_size = 65536, *, max_packet = 65535))]
fn frames(stream: &Bound<'_, PyAny>, chunk_size: usize, max_packet: usize) -> PyResult<Frames> {
    let framer = new_framer(max_packet)?;
    let (read, chunks) = match stream.getattr("read") {
        Ok(read) => (Some(read.unbind()), None),
        Err(_) => (None, Some(stream.try_iter()?.into_any().unbind())),
    };
    Ok(Frames {
        read,
        chunks,
        chunk_size: chunk_size.max(1),
        framer,
        ready: VecDeque::new(),
        scratch: Vec::new(),
        done: false,
    })
}
