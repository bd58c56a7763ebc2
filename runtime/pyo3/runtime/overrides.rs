//! Values kept as Python gave them: what the Rust fields cannot hold as given,
//! checked and written at encode time.

use pyo3::prelude::*;
use pyo3::pyclass::{PyTraverseError, PyVisit};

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

    /// Visit every value kept, for the cycle collector (the holder's
    /// `__traverse__`).
    pub fn traverse(&self, visit: PyVisit<'_>) -> Result<(), PyTraverseError> {
        for (_, v) in self.0.iter().flatten() {
            visit.call(v)?;
        }
        Ok(())
    }

    /// Give up every value kept (the holder's `__clear__`), to be dropped by
    /// the caller once it no longer borrows the holder.
    #[inline]
    pub fn take(&mut self) -> Self {
        std::mem::take(self)
    }
}
