//! `scanray.draw` kernels: scanray's exact scan converters behind skimage.draw's calling
//! conventions (row/column order, `rr, cc` index arrays of dtype intp).
//!
//! Every kernel takes coordinates as given by Python (integers or floats), converts them
//! with the same checks everywhere ([`to_i32`]), runs the scanray algorithm with the GIL
//! released and returns numpy arrays. Clipping to `shape` uses the algorithms' clipped
//! forms, so a huge shape outside the image costs only its visible part.

use crate::errors;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use scanray::raster::{line_points, line_points_clipped, Point, Rect};

/// Row and column index arrays.
type Rc<'py> = (Bound<'py, PyArray1<isize>>, Bound<'py, PyArray1<isize>>);

/// A coordinate as `i32`, with the error message naming it.
pub fn to_i32(v: i64, what: &str) -> PyResult<i32> {
    i32::try_from(v).map_err(|_| errors::value(format!("{what} {v} is outside the i32 range")))
}

/// The clip rect of an optional `(rows, cols)` shape.
fn clip_of(shape: Option<(i64, i64)>) -> PyResult<Option<Rect>> {
    match shape {
        None => Ok(None),
        Some((h, w)) => {
            if h < 0 || w < 0 {
                return Err(errors::value(format!(
                    "shape ({h}, {w}) has a negative side"
                )));
            }
            let h = h.min(i32::MAX as i64) as i32;
            let w = w.min(i32::MAX as i64) as i32;
            Ok(Some(Rect::new(0, 0, w, h)))
        }
    }
}

/// Collects row and column vectors with the GIL released.
fn collect_rc<'py>(
    py: Python<'py>,
    f: impl FnOnce() -> (Vec<isize>, Vec<isize>) + Send,
) -> Rc<'py> {
    let (rr, cc) = py.allow_threads(f);
    (rr.into_pyarray(py), cc.into_pyarray(py))
}

fn split(pts: impl Iterator<Item = Point>) -> (Vec<isize>, Vec<isize>) {
    let (lo, _) = pts.size_hint();
    let mut rr = Vec::with_capacity(lo);
    let mut cc = Vec::with_capacity(lo);
    for p in pts {
        rr.push(p.y as isize);
        cc.push(p.x as isize);
    }
    (rr, cc)
}

/// The midpoint line from (r0, c0) to (r1, c1), optionally clipped to `shape`.
#[pyfunction]
#[pyo3(signature = (r0, c0, r1, c1, shape=None))]
fn line<'py>(
    py: Python<'py>,
    r0: i64,
    c0: i64,
    r1: i64,
    c1: i64,
    shape: Option<(i64, i64)>,
) -> PyResult<Rc<'py>> {
    let p0 = Point::new(to_i32(c0, "c0")?, to_i32(r0, "r0")?);
    let p1 = Point::new(to_i32(c1, "c1")?, to_i32(r1, "r1")?);
    let clip = clip_of(shape)?;
    Ok(collect_rc(py, move || match clip {
        None => split(line_points(p0, p1)),
        Some(c) => split(line_points_clipped(p0, p1, c)),
    }))
}

/// Adds the draw kernels to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(line, m)?)?;
    Ok(())
}
