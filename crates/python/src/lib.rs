//! `scanray._scanray`: the compiled core of the `scanray` Python package (PyO3, abi3).
//!
//! One `register` function per area adds its functions and classes to the module; the
//! Python package (`python/scanray`) wraps them with skimage-style signatures and
//! docstrings. Invariants: no call panics or aborts the interpreter on user input (every
//! failure is a Python exception carrying the library's one-line message), and heavy work
//! runs with the GIL released.

mod canvas;
mod draw;
mod errors;
mod explain;
mod mesh;
mod svg;
mod trace;

use pyo3::prelude::*;
use pyo3::sync::GILOnceCell;

/// The numpy module, imported once: `PyImport_Import` on every call builds an argument
/// tuple and globals dict and costs about as much as drawing a small polygon.
pub(crate) fn numpy_module(py: Python<'_>) -> PyResult<&Bound<'_, PyModule>> {
    static NUMPY: GILOnceCell<Py<PyModule>> = GILOnceCell::new();
    Ok(NUMPY
        .get_or_try_init(py, || py.import("numpy").map(Bound::unbind))?
        .bind(py))
}

/// The extension module.
#[pymodule]
fn _scanray(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    draw::register(m)?;
    canvas::register(m)?;
    svg::register(m)?;
    trace::register(m)?;
    mesh::register(m)?;
    explain::register(m)?;
    Ok(())
}
