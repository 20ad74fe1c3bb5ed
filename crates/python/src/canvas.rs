//! `scanray.Canvas`: an RGBA8 premultiplied canvas (the raster crate's [`Canvas`]) with its
//! pixels exposed to numpy without a copy.
//!
//! - Coordinates are continuous (x right, y down) with integer values at pixel centres,
//!   as everywhere in scanray; points are `(x, y)` pairs, as in Pillow and skia.
//! - Colours are straight (non-premultiplied) sRGB bytes `(r, g, b)` or `(r, g, b, a)`;
//!   the canvas stores them premultiplied and blends source-over on the sRGB bytes.
//! - `pixels` is a writable `(H, W, 4)` uint8 view of the canvas memory whose base object
//!   is the canvas, so the view keeps the canvas alive; the memory never moves because a
//!   canvas never changes size.
//! - `to_png` writes atomically: a temporary file in the target folder, renamed into place.

use crate::errors;
use numpy::ndarray::ArrayViewMut3;
use numpy::{PyArray3, PyArrayMethods, PyReadonlyArray2};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};
use scanray::raster::{
    Antialias, BlendSpace, Canvas as RasterCanvas, Dash, FillRule, LineCap, LineJoin,
    PolygonPainter, Polyline, Rgba8, Stroke,
};
use std::path::PathBuf;

/// A straight sRGB colour from a Python sequence of 3 or 4 integers in 0..=255.
pub fn color_of(obj: &Bound<'_, PyAny>) -> PyResult<Rgba8> {
    // A tuple or list of ints is read in place (the common case, a few hundred ns cheaper
    // than the generic sequence extraction); anything else goes through it.
    let v: Vec<i64> = if let Ok(t) = obj.downcast::<PyTuple>() {
        t.iter()
            .map(|c| c.extract::<i64>())
            .collect::<PyResult<_>>()
    } else if let Ok(l) = obj.downcast::<PyList>() {
        l.iter()
            .map(|c| c.extract::<i64>())
            .collect::<PyResult<_>>()
    } else {
        obj.extract()
    }
    .map_err(|_| PyTypeError::new_err("color must be a sequence of 3 or 4 integers in 0..=255"))?;
    if !(v.len() == 3 || v.len() == 4) || v.iter().any(|c| !(0..=255).contains(c)) {
        return Err(errors::value(format!(
            "color {v:?} must be 3 or 4 integers in 0..=255"
        )));
    }
    Ok(Rgba8::new(
        v[0] as u8,
        v[1] as u8,
        v[2] as u8,
        v.get(3).copied().unwrap_or(255) as u8,
    ))
}

/// An antialiasing mode by name: "exact", "none" or "ssaaN" (N in 1..=16).
pub fn antialias(name: &str) -> PyResult<Antialias> {
    match name {
        "exact" => Ok(Antialias::Exact),
        "none" => Ok(Antialias::None),
        s if s.starts_with("ssaa") => match s[4..].parse::<u8>() {
            Ok(n) if (1..=16).contains(&n) => Ok(Antialias::Supersample(n)),
            _ => Err(errors::value(format!(
                "aa {s:?}: supersampling factor must be in 1..=16 (e.g. \"ssaa4\")"
            ))),
        },
        other => Err(errors::value(format!(
            "aa {other:?} is not \"exact\", \"ssaa4\" (ssaaN) or \"none\""
        ))),
    }
}

/// Contours from one (N, 2) array or a list of them, checked for finite values.
fn contours_of(obj: &Bound<'_, PyAny>) -> PyResult<Vec<Vec<[f64; 2]>>> {
    // The common case, one float64 (N, 2) array, needs no numpy call.
    if let Ok(a) = obj.downcast::<numpy::PyArray2<f64>>() {
        return Ok(vec![points_of(a.readonly())?]);
    }
    let np = crate::numpy_module(obj.py())?;
    let one = |o: &Bound<'_, PyAny>| -> PyResult<Vec<[f64; 2]>> {
        if let Ok(a) = o.downcast::<numpy::PyArray2<f64>>() {
            return points_of(a.readonly());
        }
        let raw = np.call_method1("asarray", (o,))?;
        let kind: String = raw.getattr("dtype")?.getattr("kind")?.extract()?;
        if !"biuf".contains(kind.as_str()) || kind.is_empty() {
            return Err(PyTypeError::new_err(format!(
                "points must hold numbers, got dtype {}",
                raw.getattr("dtype")?.str()?
            )));
        }
        let a = raw.call_method1("astype", ("float64",))?;
        let a: PyReadonlyArray2<'_, f64> = a.extract().map_err(|_| {
            PyTypeError::new_err("points must be an (N, 2) array of (x, y) or a list of them")
        })?;
        points_of(a)
    };
    // A list whose first item is itself 2-D is a list of contours.
    let is_list_of_contours = obj.is_instance_of::<PyList>()
        && obj.len()? > 0
        && np
            .call_method1("ndim", (obj.get_item(0)?,))?
            .extract::<usize>()?
            == 2;
    if is_list_of_contours {
        obj.try_iter()?.map(|o| one(&o?)).collect()
    } else {
        Ok(vec![one(obj)?])
    }
}

/// The (x, y) rows of an (N, 2) float64 array, checked for finite values.
fn points_of(a: PyReadonlyArray2<'_, f64>) -> PyResult<Vec<[f64; 2]>> {
    let a = a.as_array();
    if a.ncols() != 2 {
        return Err(errors::value(format!(
            "points must have shape (N, 2), got ({}, {})",
            a.nrows(),
            a.ncols()
        )));
    }
    let pts: Vec<[f64; 2]> = a.rows().into_iter().map(|r| [r[0], r[1]]).collect();
    if pts.iter().flatten().any(|v| !v.is_finite()) {
        return Err(errors::value("polygon vertex is NaN or infinite"));
    }
    Ok(pts)
}

/// An RGBA8 canvas with premultiplied pixels.
///
/// Parameters
/// ----------
/// width, height : int
///     Size in pixels (at least 1, at most 2^28 pixels in all).
///
/// Notes
/// -----
/// Coordinates are continuous ``(x, y)``, x to the right and y down, with integer values
/// at pixel centres (pixel (0, 0) covers [-1/2, 1/2]^2). Colours are straight sRGB bytes
/// ``(r, g, b)`` or ``(r, g, b, a)``; blending is source-over on the sRGB bytes.
///
/// Examples
/// --------
/// >>> import scanray
/// >>> cv = scanray.Canvas(4, 3)
/// >>> cv.fill_polygon([[-0.5, -0.5], [1.5, -0.5], [1.5, 2.5], [-0.5, 2.5]], (255, 0, 0))
/// >>> cv.pixels[:, :, 0].tolist()
/// [[255, 255, 0, 0], [255, 255, 0, 0], [255, 255, 0, 0]]
#[pyclass(module = "scanray._scanray")]
pub struct Canvas {
    pub(crate) inner: RasterCanvas,
    painter: PolygonPainter,
}

impl Canvas {
    fn fill(
        &mut self,
        py: Python<'_>,
        contours: &[Vec<[f64; 2]>],
        rule: FillRule,
        color: Rgba8,
        aa: Antialias,
    ) -> PyResult<()> {
        let Canvas { inner, painter } = self;
        py.allow_threads(|| painter.fill(inner, contours, rule, color, aa, BlendSpace::Srgb))
            .map_err(errors::raster)
    }
}

#[pymethods]
impl Canvas {
    /// A transparent canvas of `width` × `height` pixels.
    #[new]
    fn new(width: i64, height: i64) -> PyResult<Self> {
        let w = u32::try_from(width)
            .map_err(|_| errors::value(format!("canvas width {width} must be in 1..2^32")))?;
        let h = u32::try_from(height)
            .map_err(|_| errors::value(format!("canvas height {height} must be in 1..2^32")))?;
        Ok(Self {
            inner: RasterCanvas::new(w, h).map_err(errors::raster)?,
            painter: PolygonPainter::new(),
        })
    }

    /// Width in pixels.
    #[getter]
    fn width(&self) -> u32 {
        self.inner.width()
    }

    /// Height in pixels.
    #[getter]
    fn height(&self) -> u32 {
        self.inner.height()
    }

    /// The pixels: a writable (H, W, 4) uint8 view of the canvas memory (no copy).
    ///
    /// Premultiplied RGBA. The view keeps the canvas alive and sees every later drawing.
    #[getter]
    fn pixels<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let (h, w, ptr) = {
            let mut c = slf.borrow_mut();
            let (h, w) = (c.inner.height() as usize, c.inner.width() as usize);
            (h, w, c.inner.data_mut().as_mut_ptr())
        };
        view(slf.into_any(), h, w, ptr)
    }

    /// Set every pixel to one colour (straight sRGB bytes), replacing what was there.
    fn clear(&mut self, color: &Bound<'_, PyAny>) -> PyResult<()> {
        let c = color_of(color)?;
        self.inner.clear(c);
        Ok(())
    }

    /// Fill a polygon.
    ///
    /// Parameters
    /// ----------
    /// points : (N, 2) array_like or list of them
    ///     Vertices ``(x, y)``; a list of arrays gives several contours (holes, islands).
    /// color : sequence of int
    ///     ``(r, g, b)`` or ``(r, g, b, a)``, straight sRGB bytes.
    /// rule : {'nonzero', 'evenodd'}, optional
    ///     Fill rule.
    /// aa : {'exact', 'ssaa4', 'none'}, optional
    ///     Exact area coverage (default), n x n supersampling (``'ssaaN'``, N in 1..16),
    ///     or none (the pixel-centre rule of :func:`scanray.draw.polygon`).
    ///
    /// Returns
    /// -------
    /// None
    #[pyo3(signature = (points, color, rule="nonzero", aa="exact"))]
    fn fill_polygon(
        &mut self,
        py: Python<'_>,
        points: &Bound<'_, PyAny>,
        color: &Bound<'_, PyAny>,
        rule: &str,
        aa: &str,
    ) -> PyResult<()> {
        let contours = contours_of(points)?;
        let (rule, color, aa) = (
            crate::draw::fill_rule(rule)?,
            color_of(color)?,
            antialias(aa)?,
        );
        self.fill(py, &contours, rule, color, aa)
    }

    /// Stroke a polyline.
    ///
    /// Parameters
    /// ----------
    /// points : (N, 2) array_like or list of them
    ///     Vertices ``(x, y)`` of one or several polylines.
    /// width : float
    ///     Stroke width in pixels.
    /// color : sequence of int, optional
    ///     Straight sRGB bytes; black by default.
    /// join : {'miter', 'bevel', 'round'}, optional
    ///     Join style (miters longer than ``miter_limit`` widths become bevels).
    /// cap : {'butt', 'square', 'round'}, optional
    ///     Cap style of open ends.
    /// dash : sequence of float, optional
    ///     Alternating on/off lengths, starting with "on".
    /// closed : bool, optional
    ///     Close each polyline back to its first point.
    /// miter_limit : float, optional
    ///     SVG's ``stroke-miterlimit`` (default 4).
    /// aa : {'exact', 'ssaa4', 'none'}, optional
    ///     Antialiasing of the stroke outline.
    ///
    /// Returns
    /// -------
    /// None
    #[pyo3(signature = (points, width, color=None, join="miter", cap="butt", dash=None,
                        closed=false, miter_limit=4.0, aa="exact"))]
    #[allow(clippy::too_many_arguments)]
    fn stroke(
        &mut self,
        py: Python<'_>,
        points: &Bound<'_, PyAny>,
        width: f64,
        color: Option<&Bound<'_, PyAny>>,
        join: &str,
        cap: &str,
        dash: Option<Vec<f64>>,
        closed: bool,
        miter_limit: f64,
        aa: &str,
    ) -> PyResult<()> {
        let lines: Vec<Polyline> = contours_of(points)?
            .into_iter()
            .map(|points| Polyline { points, closed })
            .collect();
        let color = match color {
            Some(c) => color_of(c)?,
            None => Rgba8::BLACK,
        };
        let mut st = Stroke::new(width);
        st.join = match join {
            "miter" => LineJoin::Miter(miter_limit),
            "bevel" => LineJoin::Bevel,
            "round" => LineJoin::Round,
            o => {
                return Err(errors::value(format!(
                    "join {o:?} is not \"miter\", \"bevel\" or \"round\""
                )))
            }
        };
        st.cap = match cap {
            "butt" => LineCap::Butt,
            "square" => LineCap::Square,
            "round" => LineCap::Round,
            o => {
                return Err(errors::value(format!(
                    "cap {o:?} is not \"butt\", \"square\" or \"round\""
                )))
            }
        };
        if let Some(d) = dash {
            st.dash = Some(Dash::new(d, 0.0));
        }
        let aa = antialias(aa)?;
        let tol = scanray::raster::DEFAULT_TOLERANCE;
        let outline = py
            .allow_threads(|| st.outline_polylines(&lines, tol))
            .map_err(errors::raster)?;
        self.fill(py, &outline, FillRule::NonZero, color, aa)
    }

    /// Draw a line from (x0, y0) to (x1, y1).
    ///
    /// Parameters
    /// ----------
    /// x0, y0, x1, y1 : float
    ///     Endpoints.
    /// color : sequence of int
    ///     Straight sRGB bytes.
    /// width : float, optional
    ///     When given, the line is stroked with this width (butt caps, exact coverage).
    /// aa : {'none', 'wu'}, optional
    ///     Without a width: the midpoint line between the rounded endpoints (``'none'``,
    ///     the pixels of :func:`scanray.draw.line`) or Wu's antialiased line.
    ///
    /// Returns
    /// -------
    /// None
    #[pyo3(signature = (x0, y0, x1, y1, color, width=None, aa="none"))]
    #[allow(clippy::too_many_arguments)]
    fn line(
        &mut self,
        py: Python<'_>,
        x0: f64,
        y0: f64,
        x1: f64,
        y1: f64,
        color: &Bound<'_, PyAny>,
        width: Option<f64>,
        aa: &str,
    ) -> PyResult<()> {
        let c = color_of(color)?;
        for v in [x0, y0, x1, y1] {
            if !v.is_finite() {
                return Err(errors::value("line endpoint is NaN or infinite"));
            }
        }
        if let Some(w) = width {
            let pts = numpy::ndarray::arr2(&[[x0, y0], [x1, y1]]);
            let arr = numpy::PyArray2::from_owned_array(py, pts);
            let aa = if aa == "none" || aa == "wu" {
                "exact"
            } else {
                aa
            };
            return self.stroke(
                py,
                arr.as_any(),
                w,
                Some(color),
                "miter",
                "butt",
                None,
                false,
                4.0,
                aa,
            );
        }
        match aa {
            "wu" => self
                .inner
                .draw_line_wu([x0, y0], [x1, y1], c, BlendSpace::Srgb)
                .map_err(errors::raster),
            "none" => {
                let p = |v: f64, what| crate::draw::to_i32(v.round() as i64, what);
                let (a, b) = ((p(x0, "x0")?, p(y0, "y0")?), (p(x1, "x1")?, p(y1, "y1")?));
                self.inner.draw_line(a, b, c);
                Ok(())
            }
            o => Err(errors::value(format!(
                "line aa {o:?} is not \"none\" or \"wu\" (pass width= for a stroked line)"
            ))),
        }
    }

    /// Draw a disk, or a circle outline.
    ///
    /// Parameters
    /// ----------
    /// cx, cy : float
    ///     Centre.
    /// radius : float
    ///     Radius (at least 0).
    /// color : sequence of int
    ///     Straight sRGB bytes.
    /// width : float, optional
    ///     Outline width; without it the disk is filled.
    /// aa : {'exact', 'none'}, optional
    ///     Exact area coverage, or the midpoint circle / disk of the rounded centre and
    ///     radius (the pixels of :func:`scanray.draw.circle_perimeter` and
    ///     :func:`scanray.draw.disk`).
    ///
    /// Returns
    /// -------
    /// None
    #[pyo3(signature = (cx, cy, radius, color, width=None, aa="exact"))]
    #[allow(clippy::too_many_arguments)]
    fn circle(
        &mut self,
        cx: f64,
        cy: f64,
        radius: f64,
        color: &Bound<'_, PyAny>,
        width: Option<f64>,
        aa: &str,
    ) -> PyResult<()> {
        let c = color_of(color)?;
        if ![cx, cy, radius].iter().all(|v| v.is_finite()) || width.is_some_and(|w| !w.is_finite())
        {
            return Err(errors::value(
                "circle centre, radius or width is NaN or infinite",
            ));
        }
        if radius < 0.0 {
            return Err(errors::value(format!("circle radius {radius} is negative")));
        }
        match aa {
            "exact" => match width {
                None => self
                    .inner
                    .fill_ellipse_aa([cx, cy], radius, radius, c, BlendSpace::Srgb),
                Some(w) => self
                    .inner
                    .stroke_circle_aa([cx, cy], radius, w, c, BlendSpace::Srgb),
            }
            .map_err(errors::raster),
            "none" => {
                let centre = (
                    crate::draw::to_i32(cx.round() as i64, "cx")?,
                    crate::draw::to_i32(cy.round() as i64, "cy")?,
                );
                let r = radius.round();
                if r > u32::MAX as f64 {
                    return Err(errors::value(format!(
                        "circle radius {radius} is too large"
                    )));
                }
                match width {
                    None => self.inner.fill_disk(centre, r as u32, c),
                    Some(_) => self.inner.draw_circle(centre, r as u32, c),
                }
                Ok(())
            }
            o => Err(errors::value(format!(
                "circle aa {o:?} is not \"exact\" or \"none\""
            ))),
        }
    }

    /// Render an SVG document onto the canvas.
    ///
    /// Parameters
    /// ----------
    /// svg : str, bytes or path-like
    ///     SVG text or a file; rendered at the canvas width and composited source-over.
    /// aa : {'exact', 'ssaa4', 'none'}, optional
    ///     Antialiasing mode.
    ///
    /// Returns
    /// -------
    /// warnings : list of str
    ///     Skipped features, ``file:line:column: what``.
    #[pyo3(signature = (svg, aa="exact"))]
    fn draw_svg(
        &mut self,
        py: Python<'_>,
        svg: &Bound<'_, PyAny>,
        aa: &str,
    ) -> PyResult<Vec<String>> {
        let (data, name) = crate::svg::svg_input(svg)?;
        let opts = scanray::svg::SvgOptions {
            aa: antialias(aa)?,
            width: Some(self.inner.width()),
            ..Default::default()
        };
        let (layer, warnings) = py
            .allow_threads(|| scanray::svg::render_svg(&data, &opts))
            .map_err(|e| errors::value(e.with_file(&name)))?;
        composite(&mut self.inner, &layer);
        Ok(warnings.iter().map(|w| w.with_file(&name)).collect())
    }

    /// Write the canvas as a PNG (8-bit straight RGBA).
    ///
    /// Parameters
    /// ----------
    /// path : str or path-like
    ///     Output file. It is written to a temporary file in the same folder and renamed
    ///     into place, so a failure never leaves a half-written file.
    ///
    /// Returns
    /// -------
    /// None
    fn to_png(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let bytes = py
            .allow_threads(|| self.inner.encode_png())
            .map_err(errors::raster)?;
        write_atomic(&path, &bytes)
    }

    fn __repr__(&self) -> String {
        format!("Canvas({}, {})", self.inner.width(), self.inner.height())
    }
}

/// `round(a·b / 255)` for bytes.
fn mul_div255(a: u8, b: u8) -> u8 {
    let t = a as u32 * b as u32 + 128;
    ((t + (t >> 8)) >> 8) as u8
}

/// Source-over of a premultiplied `layer` onto `dst` (their common top-left region).
fn composite(dst: &mut RasterCanvas, layer: &RasterCanvas) {
    let w = dst.width().min(layer.width()) as usize;
    let h = dst.height().min(layer.height()) as usize;
    let (dw, lw) = (dst.width() as usize * 4, layer.width() as usize * 4);
    let src = layer.data();
    let out = dst.data_mut();
    for y in 0..h {
        let s = &src[y * lw..y * lw + w * 4];
        let d = &mut out[y * dw..y * dw + w * 4];
        for (dp, sp) in d.chunks_exact_mut(4).zip(s.chunks_exact(4)) {
            let inv = 255 - sp[3];
            for k in 0..4 {
                dp[k] = sp[k].saturating_add(mul_div255(dp[k], inv));
            }
        }
    }
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so
/// that a failure never leaves a half-written file.
pub fn write_atomic(path: &std::path::Path, bytes: &[u8]) -> PyResult<()> {
    use std::io::Write;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path.file_name().ok_or_else(|| {
        pyo3::exceptions::PyOSError::new_err(format!("{}: not a file path", path.display()))
    })?;
    let tmp = dir.join(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    let io = |e: std::io::Error, p: &std::path::Path| {
        pyo3::exceptions::PyOSError::new_err(format!("{}: {e}", p.display()))
    };
    let result = (|| {
        let mut f = std::fs::File::create(&tmp).map_err(|e| io(e, path))?;
        f.write_all(bytes).map_err(|e| io(e, path))?;
        f.sync_all().map_err(|e| io(e, path))?;
        std::fs::rename(&tmp, path).map_err(|e| io(e, path))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// The one place that hands canvas memory to numpy.
#[allow(unsafe_code)]
fn view<'py>(
    owner: Bound<'py, PyAny>,
    h: usize,
    w: usize,
    ptr: *mut u8,
) -> PyResult<Bound<'py, PyArray3<u8>>> {
    // SAFETY: `ptr` points at the canvas's `h·w·4` bytes, which live as long as the canvas
    // object `owner` (numpy keeps it as the array's base) and never move: a canvas is
    // never resized. Every mutation from Rust happens while the caller holds the GIL
    // through a `&mut Canvas` borrow; numpy reads and writes only under the GIL too.
    unsafe {
        let v = ArrayViewMut3::from_shape_ptr((h, w, 4), ptr);
        Ok(PyArray3::borrow_from_array(&v, owner))
    }
}

/// Adds `Canvas` to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Canvas>()
}
