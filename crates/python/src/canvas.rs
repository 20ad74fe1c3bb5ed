//! The canvas area of the module (registered by [`register`]).

use pyo3::prelude::*;

/// Adds the canvas functions to the module.
pub fn register(_m: &Bound<'_, PyModule>) -> PyResult<()> {
    Ok(())
}
