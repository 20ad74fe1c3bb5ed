//! The trace area of the module (registered by [`register`]).

use pyo3::prelude::*;

/// Adds the trace functions to the module.
pub fn register(_m: &Bound<'_, PyModule>) -> PyResult<()> {
    Ok(())
}
