//! `scanray.svg.render`: an SVG document to a straight-alpha RGBA8 array, through
//! scanray-svg (usvg parsing, scanray's rasterizer).
//!
//! The input is SVG text (`str` starting with `<`, or `bytes`) or a file path; errors are
//! `ValueError`s reading `file:line:column: what is wrong` (the file is `<string>` for
//! text), and a file that cannot be read is an `OSError`.

use crate::canvas::antialias;
use crate::errors;
use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray3};
use pyo3::exceptions::{PyOSError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyString};

/// The SVG bytes and the name to report errors with.
pub fn svg_input(obj: &Bound<'_, PyAny>) -> PyResult<(Vec<u8>, String)> {
    if let Ok(b) = obj.downcast::<PyBytes>() {
        return Ok((b.as_bytes().to_vec(), "<string>".into()));
    }
    if let Ok(s) = obj.downcast::<PyString>() {
        let s = s.to_cow()?;
        if s.trim_start().starts_with('<') {
            return Ok((s.as_bytes().to_vec(), "<string>".into()));
        }
    }
    let path: std::path::PathBuf = obj.extract().map_err(|_| {
        PyTypeError::new_err("svg must be SVG text, bytes or a path to an .svg file")
    })?;
    let data =
        std::fs::read(&path).map_err(|e| PyOSError::new_err(format!("{}: {e}", path.display())))?;
    Ok((data, path.display().to_string()))
}

/// Renders `svg` to an (H, W, 4) uint8 array of straight (non-premultiplied) sRGB RGBA
/// and returns it with the warnings.
#[pyfunction]
#[pyo3(signature = (svg, width=None, aa="exact"))]
fn svg_render<'py>(
    py: Python<'py>,
    svg: &Bound<'py, PyAny>,
    width: Option<i64>,
    aa: &str,
) -> PyResult<(Bound<'py, PyArray3<u8>>, Vec<String>)> {
    let (data, name) = svg_input(svg)?;
    let width = match width {
        None => None,
        Some(w) => Some(
            u32::try_from(w)
                .ok()
                .filter(|&w| w > 0)
                .ok_or_else(|| errors::value(format!("width {w} must be a positive integer")))?,
        ),
    };
    let opts = scanray::svg::SvgOptions {
        aa: antialias(aa)?,
        width,
        ..Default::default()
    };
    let (canvas, warnings) = py
        .allow_threads(|| scanray::svg::render_svg(&data, &opts))
        .map_err(|e| errors::value(e.with_file(&name)))?;
    let (w, h) = (canvas.width() as usize, canvas.height() as usize);
    let straight: Vec<u8> = canvas
        .data()
        .chunks_exact(4)
        .flat_map(|p| unpremultiply([p[0], p[1], p[2], p[3]]))
        .collect();
    let arr =
        Array3::from_shape_vec((h, w, 4), straight).map_err(|e| errors::value(e.to_string()))?;
    Ok((
        arr.into_pyarray(py),
        warnings.iter().map(|w| w.with_file(&name)).collect(),
    ))
}

/// Straight colour of a premultiplied pixel, `round(c·255/a)` (as PNG encoding does).
fn unpremultiply(p: [u8; 4]) -> [u8; 4] {
    let a = p[3] as u32;
    if a == 0 {
        return [0, 0, 0, 0];
    }
    let f = |c: u8| ((c as u32 * 255 + a / 2) / a).min(255) as u8;
    [f(p[0]), f(p[1]), f(p[2]), p[3]]
}

/// Adds the SVG functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("svg_render", wrap_pyfunction!(svg_render, m)?)?;
    Ok(())
}
