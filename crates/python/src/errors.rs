//! Mapping of the library's errors to Python exceptions.
//!
//! Rule: invalid values (NaN, out of range, a malformed scene or SVG) raise `ValueError`,
//! wrong types or array layouts raise `TypeError`, files that cannot be read or written
//! raise `OSError`. The message is the library's own one-line `Display` text, so Python
//! users see what the CLI prints.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// Nothing to register yet: the exceptions are Python's built-in ones.
pub fn register(_m: &Bound<'_, PyModule>) -> PyResult<()> {
    Ok(())
}

/// A `ValueError` with `msg`.
pub fn value(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

/// A raster error as a Python exception.
pub fn raster(e: scanray::raster::RasterError) -> PyErr {
    match e {
        scanray::raster::RasterError::Io(msg) => pyo3::exceptions::PyOSError::new_err(msg),
        other => PyValueError::new_err(other.to_string()),
    }
}
