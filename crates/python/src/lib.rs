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
