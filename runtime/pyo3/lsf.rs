//! `imc._native._lsf_records`: the rows of one fixed-size message in an LSF
//! log, found, filtered and gathered in Rust (the Rust crate's `imc::lsf`
//! scanner: gzip of any number of members and bzip2 decompressed in Rust,
//! every packet framed and, unless trusted, CRC-checked), with no Python
//! object per message. `imc.lsf.read_table` turns the rows into numpy columns
//! (views through one structured dtype); see `imc/lsf.py`.

use std::fs::File;

use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyBytes, PyDict, PyList, PyTuple};

use imc::lsf::{Filter, LogError, RawHeader, Scanner};

/// Adds `_lsf_records` to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_lsf_records, m)?)?;
    Ok(())
}

/// The rows of message `mgid` in a log: each selected packet's first
/// `itemsize` bytes (header and the message's fixed fields), little-endian (a
/// big-endian packet's `fields`, as (offset, width) pairs within the row, are
/// swapped).
///
/// `source`: the bytes of an uncompressed log, or a data file's path (plain,
/// gzip of any number of members, or bzip2; told by its first bytes).
/// Returns a tuple: the rows back to back (a bytearray), or None when they
/// lie in `source`'s bytes evenly spaced and little-endian (then row i is at
/// `first + i * step` there, and nothing is copied); how many rows; `first`;
/// `step`; how many packets of `mgid` passed the filter but were too short
/// for `itemsize` (not in the rows); the packet count; the count by id (a
/// dict); the skipped ranges as (offset, length, reason); (first, last, min,
/// max) timestamps or None; the gzip members begun (None: the log is not
/// gzip); the problems read around (a gzip or bzip2 stream cut short, bytes
/// after the last gzip member); and the error that ended the read, or None.
#[pyfunction]
#[pyo3(signature = (source, mgid, itemsize, fields, src = None, src_ent = None, start = None, end = None, verify_crc = true))]
#[allow(clippy::too_many_arguments)]
fn _lsf_records<'py>(
    py: Python<'py>,
    source: &Bound<'py, PyAny>,
    mgid: u16,
    itemsize: usize,
    fields: Vec<(usize, usize)>,
    src: Option<Vec<u16>>,
    src_ent: Option<Vec<u8>>,
    start: Option<f64>,
    end: Option<f64>,
    verify_crc: bool,
) -> PyResult<Bound<'py, PyTuple>> {
    let filter = Filter {
        ids: Some(vec![mgid]),
        src,
        src_ent,
        start,
        end,
    };
    if itemsize < imc::HEADER_SIZE || fields.iter().any(|&(o, w)| o + w > itemsize) {
        return Err(pyo3::exceptions::PyValueError::new_err(
            "a field lies outside the row",
        ));
    }
    let os_error = |e: String| pyo3::exceptions::PyOSError::new_err(e);
    let mut rows = Rows::new(itemsize);
    let (found, records) = if let Ok(b) = source.cast::<PyBytes>() {
        // bytes are an uncompressed log, as imc.lsf.open takes them: the rows
        // are found first, then copied once (or not at all)
        let data = b.as_bytes();
        let scanner = Scanner::from_slice(data).verify_crc(verify_crc);
        let found = scan(scanner, &filter, itemsize, |off, big, _| rows.at(off, big));
        let records = if rows.is_view() {
            None
        } else {
            Some(PyByteArray::new_with(py, rows.n * itemsize, |out| {
                rows.copy(data, out, &fields);
                Ok(())
            })?)
        };
        (found, records)
    } else {
        let path: std::path::PathBuf = source.extract()?;
        let name = path.display().to_string();
        let f = File::open(&path).map_err(|e| os_error(format!("{name}: {e}")))?;
        let scanner = Scanner::from_stored(f, &name)
            .map_err(|e| os_error(e.to_string()))?
            .verify_crc(verify_crc);
        // the bytes go by: each row is copied as it is found
        let mut buf: Vec<u8> = Vec::new();
        let found = scan(scanner, &filter, itemsize, |_, big, data| {
            let at = buf.len();
            buf.extend_from_slice(&data[..itemsize]);
            if big {
                swap(&mut buf[at..], &fields);
            }
        });
        rows.n = buf.len() / itemsize;
        rows.view = false;
        (found, Some(PyByteArray::new(py, &buf)))
    };
    let counts = PyDict::new(py);
    for (id, &n) in found.counts.iter().enumerate() {
        if n > 0 {
            counts.set_item(id, n)?;
        }
    }
    let skipped = PyList::empty(py);
    for s in &found.skipped {
        skipped.append((s.offset, s.length, s.reason.as_str()))?;
    }
    let times = found.times.map(|t| (t[0], t[1], t[2], t[3]));
    PyTuple::new(
        py,
        [
            records.into_pyobject(py)?.into_any(),
            rows.n.into_pyobject(py)?.into_any(),
            rows.first.into_pyobject(py)?.into_any(),
            rows.step.into_pyobject(py)?.into_any(),
            found.short.into_pyobject(py)?.into_any(),
            found.packets.into_pyobject(py)?.into_any(),
            counts.into_any(),
            skipped.into_any(),
            times.into_pyobject(py)?.into_any(),
            found.members.into_pyobject(py)?.into_any(),
            PyList::new(py, &found.problems)?.into_any(),
            found.error.into_pyobject(py)?.into_any(),
        ],
    )
}

/// Where the rows of an in-memory log are: while they are evenly spaced and
/// little-endian, only the first offset and the step; else every offset and
/// byte order.
struct Rows {
    itemsize: usize,
    n: usize,
    first: usize,
    step: usize,
    view: bool,
    /// (offset, big-endian) of every row, once they are not a view.
    each: Vec<(usize, bool)>,
}

impl Rows {
    fn new(itemsize: usize) -> Self {
        Rows {
            itemsize,
            n: 0,
            first: 0,
            step: itemsize,
            view: true,
            each: Vec::new(),
        }
    }

    fn is_view(&self) -> bool {
        self.view
    }

    /// One more row, at `off`.
    fn at(&mut self, off: usize, big: bool) {
        if self.view {
            let fits = match self.n {
                0 => {
                    self.first = off;
                    true
                }
                1 => {
                    self.step = off - self.first;
                    self.step >= self.itemsize
                }
                n => off == self.first + n * self.step,
            };
            if fits && !big {
                self.n += 1;
                return;
            }
            // the rows so far, one by one
            self.view = false;
            self.each = (0..self.n)
                .map(|i| (self.first + i * self.step, false))
                .collect();
        }
        self.each.push((off, big));
        self.n += 1;
    }

    /// The rows copied from `data` into `out`, made little-endian.
    fn copy(&self, data: &[u8], out: &mut [u8], fields: &[(usize, usize)]) {
        let w = self.itemsize;
        for (row, &(off, big)) in out.chunks_exact_mut(w).zip(&self.each) {
            row.copy_from_slice(&data[off..off + w]);
            if big {
                swap(row, fields);
            }
        }
    }
}

/// What a scan of the log gave.
struct Found {
    short: u64,
    packets: u64,
    counts: Vec<u64>,
    skipped: Vec<imc::lsf::Skip>,
    times: Option<[f64; 4]>,
    problems: Vec<String>,
    error: Option<String>,
    members: Option<usize>,
}

/// Scans the whole log, counting every packet, and gives `row` the offset,
/// byte order and bytes of each that passes and holds `itemsize` bytes.
fn scan(
    mut scanner: Scanner<'_>,
    filter: &Filter,
    itemsize: usize,
    mut row: impl FnMut(usize, bool, &[u8]),
) -> Found {
    let mut counts = vec![0u64; 1 << 16];
    let mut packets = 0u64;
    let mut short = 0u64;
    let mut times: Option<[f64; 4]> = None;
    let error = loop {
        let h = match scanner.next_packet() {
            Ok(Some((offset, data))) => {
                let h = RawHeader::parse(data);
                if filter.passes(&h) {
                    if data.len() >= itemsize + imc::FOOTER_SIZE {
                        row(offset as usize, h.big_endian, data);
                    } else {
                        short += 1;
                    }
                }
                h
            }
            Ok(None) => break None,
            Err(e) => break Some(e),
        };
        packets += 1;
        counts[usize::from(h.mgid)] += 1;
        let t = h.timestamp;
        times = Some(match times {
            None => [t, t, t, t],
            Some([first, _, lo, hi]) => [
                first,
                t,
                if t < lo { t } else { lo },
                if t > hi { t } else { hi },
            ],
        });
    };
    Found {
        short,
        packets,
        counts,
        skipped: scanner.take_skipped(),
        times,
        problems: scanner.problems().to_vec(),
        error: error.map(|e: LogError| e.to_string()),
        members: scanner.members(),
    }
}

/// A big-endian row made little-endian: the header's fields and the
/// message's.
fn swap(row: &mut [u8], fields: &[(usize, usize)]) {
    for &(o, w) in fields {
        row[o..o + w].reverse();
    }
}
