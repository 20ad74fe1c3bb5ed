//! `scanray.Mesh`: ray queries against a triangle mesh on numpy arrays.
//!
//! The mesh's eight-wide BVH ([`Accel`]) is built once, when the `Mesh` is made; every query
//! reads the rays in place from the caller's arrays (float32 or float64, any strides, no
//! numpy-level copy), converts them to [`Ray32`] chunk by chunk and runs with the GIL
//! released, on all cores (`threads=None`, rayon's global pool), on the calling thread
//! (`threads=1`) or on a pool of `threads` threads.
//!
//! Queries:
//! - closest hit ([`Accel::intersect_serial`] per chunk) and any hit
//!   ([`Accel::occluded_serial`]): exactly the library's batch queries, so the results equal
//!   `scanray rays` bit for bit;
//! - every hit ([`Accel::all_hits`]) and hit counts ([`Accel::count_hits`]): the trace
//!   crate's every-hit traversal, which culls nothing the ray enters in `(t_min, t_max)` and
//!   counts a ray through a shared edge or vertex once, by a tie rule (a symbolic
//!   perturbation of the ray in the watertight test's sheared frame, Edelsbrunner and
//!   Mücke 1990), so inside/outside parity is exact. The closest- and any-hit queries keep
//!   the kernel's inclusive edges (a ray through a shared edge reports one of the two
//!   triangles).
//!
//! Invariants: no input crashes the interpreter (every problem is a `TypeError`,
//! `ValueError` or `OSError` with a one-line message naming the argument and row), and
//! results do not depend on the thread count (each ray is traced on its own, and chunk
//! outputs are concatenated in ray order).

use numpy::{
    ndarray::ArrayView2, PyArray1, PyArray2, PyArrayDescrMethods, PyArrayMethods, PyReadonlyArray2,
    PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::exceptions::{
    PyFileNotFoundError, PyIsADirectoryError, PyOSError, PyPermissionError, PyTypeError,
    PyValueError,
};
use pyo3::prelude::*;
use rayon::prelude::*;
use scanray::trace::{f32_down, f32_up, Accel, Ray32};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Rays per work item: a multiple of the batch engine's 64-ray coherence groups, so the
/// groups (which choose the traversal path, never a result) are those of one long batch.
const CHUNK: usize = 2048;

/// Adds `Mesh` to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Mesh>()?;
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Input arrays
// ---------------------------------------------------------------------------------------

/// An (N, 3) float array, read in place (a flat slice when it is C-contiguous).
enum Rows<'a> {
    F32(ArrayView2<'a, f32>, Option<&'a [f32]>),
    F64(ArrayView2<'a, f64>, Option<&'a [f64]>),
}

impl Rows<'_> {
    fn len(&self) -> usize {
        match self {
            Rows::F32(a, _) => a.nrows(),
            Rows::F64(a, _) => a.nrows(),
        }
    }

    /// Row `i` in f32 (float64 rounded to nearest, as `scanray rays` reads float64 rays).
    #[inline]
    fn get(&self, i: usize) -> [f32; 3] {
        match self {
            Rows::F32(_, Some(s)) => [s[3 * i], s[3 * i + 1], s[3 * i + 2]],
            Rows::F32(a, None) => [a[[i, 0]], a[[i, 1]], a[[i, 2]]],
            Rows::F64(_, Some(s)) => [s[3 * i] as f32, s[3 * i + 1] as f32, s[3 * i + 2] as f32],
            Rows::F64(a, None) => [a[[i, 0]] as f32, a[[i, 1]] as f32, a[[i, 2]] as f32],
        }
    }
}

/// A borrowed float32/float64 array (keeps the numpy read-only borrow alive).
enum FloatArray<'py> {
    F32(PyReadonlyArray2<'py, f32>),
    F64(PyReadonlyArray2<'py, f64>),
}

impl FloatArray<'_> {
    fn rows(&self) -> Rows<'_> {
        match self {
            // (`to_slice` of the view: C order only; a Fortran-ordered array is strided.)
            FloatArray::F32(a) => {
                let v = a.as_array();
                Rows::F32(v, v.to_slice())
            }
            FloatArray::F64(a) => {
                let v = a.as_array();
                Rows::F64(v, v.to_slice())
            }
        }
    }
}

/// `obj` as an (N, 3) float32 or float64 array: numpy arrays of those dtypes are used in
/// place; other array dtypes are a `TypeError`; anything else (lists, tuples) goes through
/// `numpy.asarray(obj, dtype="float64")`.
fn float_rows<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<FloatArray<'py>> {
    let py = obj.py();
    let arr: Bound<'py, PyUntypedArray> = match obj.downcast::<PyUntypedArray>() {
        Ok(a) => a.clone(),
        Err(_) => {
            let np = crate::numpy_module(py)?;
            let a = np
                .getattr("asarray")?
                .call1((obj, "float64"))
                .map_err(|e| {
                    PyTypeError::new_err(format!(
                        "{name}: expected an N×3 float array ({})",
                        e.value(py)
                    ))
                })?;
            a.downcast_into::<PyUntypedArray>()?
        }
    };
    let shape = arr.shape().to_vec();
    let dtype = arr.dtype();
    let out = if dtype.is_equiv_to(&numpy::dtype::<f32>(py)) {
        FloatArray::F32(
            arr.downcast::<PyArray2<f32>>()
                .map_err(|_| shape_err(name, &shape))?
                .try_readonly()?,
        )
    } else if dtype.is_equiv_to(&numpy::dtype::<f64>(py)) {
        FloatArray::F64(
            arr.downcast::<PyArray2<f64>>()
                .map_err(|_| shape_err(name, &shape))?
                .try_readonly()?,
        )
    } else {
        return Err(PyTypeError::new_err(format!(
            "{name}: expected float32 or float64, found dtype {}",
            dtype.str()?
        )));
    };
    if shape.len() != 2 || shape[1] != 3 {
        return Err(shape_err(name, &shape));
    }
    Ok(out)
}

fn shape_err(name: &str, shape: &[usize]) -> PyErr {
    PyValueError::new_err(format!(
        "{name}: expected an N×3 array, found shape {}",
        shape_str(shape)
    ))
}

fn shape_str(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// `obj` as (M, 3) triangle indices: any integer dtype (or a list of integers), checked
/// against `nv` vertices.
fn face_rows(obj: &Bound<'_, PyAny>, nv: usize) -> PyResult<Vec<[u32; 3]>> {
    let py = obj.py();
    let np = crate::numpy_module(py)?;
    let arr: Bound<'_, PyUntypedArray> = match obj.downcast::<PyUntypedArray>() {
        Ok(a) => a.clone(),
        Err(_) => np
            .getattr("asarray")?
            .call1((obj,))
            .map_err(|e| {
                PyTypeError::new_err(format!(
                    "faces: expected an M×3 integer array ({})",
                    e.value(py)
                ))
            })?
            .downcast_into::<PyUntypedArray>()?,
    };
    let shape = arr.shape().to_vec();
    let kind = arr.dtype().kind();
    // An empty list has dtype float64: read it as no faces (then rejected as empty below).
    let empty = shape.first() == Some(&0);
    if !(kind == b'i' || kind == b'u' || empty) {
        return Err(PyTypeError::new_err(format!(
            "faces: expected an integer array, found dtype {}",
            arr.dtype().str()?
        )));
    }
    if (shape.len() != 2 || shape[1] != 3) && !(empty && shape.len() == 1) {
        return Err(PyValueError::new_err(format!(
            "faces: expected an M×3 array, found shape {}",
            shape_str(&shape)
        )));
    }
    if empty {
        return Ok(Vec::new());
    }
    let a = arr.call_method1("astype", ("int64",))?;
    let a = a.downcast::<PyArray2<i64>>()?.try_readonly()?;
    let a = a.as_array();
    let mut out = Vec::with_capacity(a.nrows());
    for (i, row) in a.rows().into_iter().enumerate() {
        let mut tri = [0u32; 3];
        for (k, &x) in row.iter().enumerate() {
            if x < 0 || x as u128 >= nv as u128 {
                return Err(PyValueError::new_err(format!(
                    "faces[{i}]: vertex index {x} out of range (vertices: {nv})"
                )));
            }
            tri[k] = x as u32;
        }
        out.push(tri);
    }
    Ok(out)
}

/// The ray interval `(t_min, t_max)` in f32 with the same meaning as the f64 one for every
/// f32 `t`: `t > t_min ⇔ t > ⌊t_min⌋` and `t < t_max ⇔ t < ⌈t_max⌉` (rounded outward).
fn interval(t_min: f64, t_max: f64) -> PyResult<(f32, f32)> {
    if t_min.is_nan() || t_max.is_nan() {
        return Err(PyValueError::new_err("t_min and t_max must not be NaN"));
    }
    if t_min > t_max {
        return Err(PyValueError::new_err(format!(
            "t_min ({t_min}) must not exceed t_max ({t_max})"
        )));
    }
    Ok((f32_down(t_min), f32_up(t_max)))
}

/// `threads` as a count (`None` = rayon's global pool, all cores).
fn thread_count(threads: Option<i64>) -> PyResult<Option<usize>> {
    match threads {
        None => Ok(None),
        Some(n) if n >= 1 => Ok(Some(usize::try_from(n).unwrap_or(usize::MAX))),
        Some(n) => Err(PyValueError::new_err(format!(
            "threads must be at least 1, found {n}"
        ))),
    }
}

/// Origins and directions of a batch, checked: same length, every coordinate finite in
/// f32, every direction non-zero.
struct RaySet<'a> {
    o: Rows<'a>,
    d: Rows<'a>,
    t_min: f32,
    t_max: f32,
    /// The least bad row index seen (`usize::MAX`: none): every chunk is read, so this is
    /// the first bad row whatever the thread count.
    bad: AtomicUsize,
}

impl RaySet<'_> {
    fn len(&self) -> usize {
        self.o.len()
    }

    #[inline]
    fn ray(&self, i: usize) -> Ray32 {
        Ray32::with_range(self.o.get(i), self.d.get(i), self.t_min, self.t_max)
    }

    /// Rays `start..start + n`; the index of the first bad one (a non-finite coordinate
    /// or a zero direction) is noted in `bad`. The layouts are matched once per chunk, so
    /// the common ones (C-ordered float32 or float64) are read as flat slices.
    fn rays(&self, start: usize, n: usize) -> Vec<Ray32> {
        #[inline(always)]
        fn make(
            start: usize,
            n: usize,
            (t_min, t_max): (f32, f32),
            row: impl Fn(usize) -> ([f32; 3], [f32; 3]),
        ) -> (Vec<Ray32>, Option<usize>) {
            let mut out = Vec::with_capacity(n);
            let mut ok = true;
            for i in start..start + n {
                let (o, d) = row(i);
                ok &= o.iter().chain(&d).all(|c| c.is_finite()) & !d.iter().all(|&c| c == 0.0);
                out.push(Ray32::with_range(o, d, t_min, t_max));
            }
            if ok {
                return (out, None);
            }
            let bad = (start..start + n).find(|&i| {
                let (o, d) = row(i);
                !(o.iter().chain(&d).all(|c| c.is_finite()) && d.iter().any(|&c| c != 0.0))
            });
            (out, bad)
        }
        let t = (self.t_min, self.t_max);
        let (rays, bad) = match (&self.o, &self.d) {
            (Rows::F32(_, Some(o)), Rows::F32(_, Some(d))) => make(start, n, t, |i| {
                (
                    [o[3 * i], o[3 * i + 1], o[3 * i + 2]],
                    [d[3 * i], d[3 * i + 1], d[3 * i + 2]],
                )
            }),
            (Rows::F64(_, Some(o)), Rows::F64(_, Some(d))) => make(start, n, t, |i| {
                (
                    [o[3 * i] as f32, o[3 * i + 1] as f32, o[3 * i + 2] as f32],
                    [d[3 * i] as f32, d[3 * i + 1] as f32, d[3 * i + 2] as f32],
                )
            }),
            _ => make(start, n, t, |i| (self.o.get(i), self.d.get(i))),
        };
        if let Some(i) = bad {
            self.bad.fetch_min(i, Ordering::Relaxed);
        }
        rays
    }

    /// Notes the first bad row of the whole batch in `bad` (for the queries that read rays
    /// one at a time).
    fn check(&self, parallel: bool) {
        let chunks = self.len().div_ceil(CHUNK);
        let scan = |k: usize| {
            let start = k * CHUNK;
            self.rays(start, CHUNK.min(self.len() - start));
        };
        if parallel {
            (0..chunks).into_par_iter().for_each(scan);
        } else {
            (0..chunks).for_each(scan);
        }
    }

    /// The first bad row noted, as an error message.
    fn error(&self) -> Result<(), String> {
        let i = self.bad.load(Ordering::Relaxed);
        if i == usize::MAX {
            return Ok(());
        }
        let (o, d) = (self.o.get(i), self.d.get(i));
        Err(if !o.iter().all(|c| c.is_finite()) {
            format!("origins[{i}]: not finite in float32: {}", fmt3(&self.o, i))
        } else if !d.iter().all(|c| c.is_finite()) {
            format!(
                "directions[{i}]: not finite in float32: {}",
                fmt3(&self.d, i)
            )
        } else {
            format!(
                "directions[{i}]: zero-length direction: {}",
                fmt3(&self.d, i)
            )
        })
    }
}

/// Row `i` as the caller gave it.
fn fmt3(r: &Rows<'_>, i: usize) -> String {
    match r {
        Rows::F32(a, _) => format!("[{}, {}, {}]", a[[i, 0]], a[[i, 1]], a[[i, 2]]),
        Rows::F64(a, _) => format!("[{}, {}, {}]", a[[i, 0]], a[[i, 1]], a[[i, 2]]),
    }
}

/// Runs `f` with `parallel = true` on the chosen pool, or serially for one thread.
fn on_pool<R: Send>(threads: Option<usize>, f: impl FnOnce(bool) -> R + Send) -> Result<R, String> {
    match threads {
        None => Ok(f(true)),
        Some(1) => Ok(f(false)),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| format!("thread pool: {e}"))?;
            Ok(pool.install(|| f(true)))
        }
    }
}

// ---------------------------------------------------------------------------------------
// The Python class
// ---------------------------------------------------------------------------------------

/// A triangle mesh with its BVH, for ray queries on numpy arrays.
///
/// The BVH (binned SAH, collapsed into an eight-wide tree) is built once, here. Vertices
/// are stored in float32 (float64 input is rounded to nearest), like Embree.
///
/// Parameters
/// ----------
/// vertices : (N, 3) array_like of float
///     Vertex positions (float32 or float64; other lists are read as float64).
/// faces : (M, 3) array_like of int
///     Triangles as vertex indices, any integer dtype.
///
/// Raises
/// ------
/// TypeError
///     A non-float vertex array or a non-integer face array.
/// ValueError
///     A wrong shape, a non-finite vertex, an index out of range, or no triangles.
///
/// Examples
/// --------
/// >>> import numpy as np, scanray
/// >>> m = scanray.Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
/// >>> t, prim, u, v = m.intersect(np.array([[0.25, 0.25, 1.0]]), np.array([[0.0, 0.0, -1.0]]))
/// >>> float(t[0]), int(prim[0])
/// (1.0, 0)
#[pyclass(name = "Mesh", module = "scanray._scanray", frozen)]
pub struct Mesh {
    accel: Accel,
    positions: Vec<[f32; 3]>,
    indices: Vec<[u32; 3]>,
    warnings: Vec<String>,
}

impl Mesh {
    fn build(
        py: Python<'_>,
        positions: Vec<[f32; 3]>,
        indices: Vec<[u32; 3]>,
        warnings: Vec<String>,
        origin: &str,
    ) -> PyResult<Self> {
        if indices.is_empty() {
            return Err(PyValueError::new_err(format!(
                "{origin}: the mesh has no triangles"
            )));
        }
        let accel = py
            .allow_threads(|| Accel::build(&positions, &indices))
            .map_err(|e| PyValueError::new_err(format!("{origin}: {e}")))?;
        Ok(Mesh {
            accel,
            positions,
            indices,
            warnings,
        })
    }

    /// Checks a query's inputs and runs `f(rays, parallel)` with the GIL released; rows are
    /// checked first (`precheck`, for queries that read rays one by one with
    /// [`RaySet::ray`]) or while `f` reads them through [`RaySet::rays`].
    #[allow(clippy::too_many_arguments)]
    fn query<'py, R: Send>(
        &self,
        py: Python<'py>,
        origins: &Bound<'py, PyAny>,
        directions: &Bound<'py, PyAny>,
        t_min: f64,
        t_max: f64,
        threads: Option<i64>,
        precheck: bool,
        f: impl FnOnce(&Accel, &RaySet<'_>, bool) -> R + Send,
    ) -> PyResult<R> {
        let (o, d) = (
            float_rows(origins, "origins")?,
            float_rows(directions, "directions")?,
        );
        let (t_min, t_max) = interval(t_min, t_max)?;
        let threads = thread_count(threads)?;
        let set = RaySet {
            o: o.rows(),
            d: d.rows(),
            t_min,
            t_max,
            bad: AtomicUsize::new(usize::MAX),
        };
        if set.o.len() != set.d.len() {
            return Err(PyValueError::new_err(format!(
                "origins and directions differ in length: {} and {}",
                set.o.len(),
                set.d.len()
            )));
        }
        let accel = &self.accel;
        py.allow_threads(|| {
            on_pool(threads, |parallel| {
                if precheck {
                    set.check(parallel);
                    set.error()?;
                }
                let r = f(accel, &set, parallel);
                set.error().map(|()| r)
            })
            .and_then(|r| r)
        })
        .map_err(PyValueError::new_err)
    }
}

/// `f(chunk_index, chunk)` over `CHUNK`-sized chunks of `out`, in parallel or in order.
fn chunked<T: Send>(out: &mut [T], parallel: bool, f: impl Fn(usize, &mut [T]) + Sync) {
    if parallel {
        out.par_chunks_mut(CHUNK)
            .enumerate()
            .for_each(|(k, c)| f(k, c));
    } else {
        out.chunks_mut(CHUNK).enumerate().for_each(|(k, c)| f(k, c));
    }
}

/// `f(start, n)` for every chunk of `0..n`, results in chunk order.
fn map_chunks<R: Send>(n: usize, parallel: bool, f: impl Fn(usize, usize) -> R + Sync) -> Vec<R> {
    let starts: Vec<usize> = (0..n).step_by(CHUNK).collect();
    let g = |&s: &usize| f(s, CHUNK.min(n - s));
    if parallel {
        starts.par_iter().map(g).collect()
    } else {
        starts.iter().map(g).collect()
    }
}

type Arr1<'py, T> = Bound<'py, PyArray1<T>>;

#[pymethods]
impl Mesh {
    #[new]
    #[pyo3(signature = (vertices, faces))]
    fn new(
        py: Python<'_>,
        vertices: &Bound<'_, PyAny>,
        faces: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let v = float_rows(vertices, "vertices")?;
        let rows = v.rows();
        let positions: Vec<[f32; 3]> = (0..rows.len()).map(|i| rows.get(i)).collect();
        if let Some(i) = positions
            .iter()
            .position(|p| !p.iter().all(|c| c.is_finite()))
        {
            return Err(PyValueError::new_err(format!(
                "vertices[{i}]: not finite in float32: {}",
                fmt3(&rows, i)
            )));
        }
        let indices = face_rows(faces, positions.len())?;
        Mesh::build(py, positions, indices, Vec::new(), "faces")
    }

    /// Loads an ``.obj`` or ``.ply`` file (by extension) and builds its BVH.
    ///
    /// Parameters
    /// ----------
    /// path : str or os.PathLike
    ///     The mesh file. OBJ polygons are fan-triangulated; PLY may be ASCII or binary.
    ///
    /// Returns
    /// -------
    /// Mesh
    ///     The mesh; recoverable problems (a missing MTL file) are in ``warnings``.
    ///
    /// Raises
    /// ------
    /// OSError
    ///     The file cannot be opened (``FileNotFoundError``, ``PermissionError``, ...).
    /// ValueError
    ///     The file is malformed (``file:line: message``, as ``scanray rays`` prints it)
    ///     or has no triangles.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let shown = path.display().to_string();
        match std::fs::metadata(&path) {
            Ok(m) if m.is_dir() => {
                return Err(PyIsADirectoryError::new_err(format!(
                    "{shown}: is a directory"
                )))
            }
            Ok(_) => {}
            Err(e) => return Err(io_error(&shown, &e)),
        }
        if let Err(e) = std::fs::File::open(&path) {
            return Err(io_error(&shown, &e));
        }
        let mesh = py
            .allow_threads(|| scanray::mesh::load(&path))
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Mesh::build(py, mesh.positions, mesh.indices, mesh.warnings, &shown)
    }

    /// (N, 3) float32 vertex positions (a copy).
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        let flat: Vec<f32> = self.positions.iter().flatten().copied().collect();
        PyArray1::from_vec(py, flat)
            .reshape([self.positions.len(), 3])
            .expect("N·3 elements reshape to (N, 3)")
    }

    /// (M, 3) int64 triangle vertex indices (a copy).
    #[getter]
    fn faces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        let flat: Vec<i64> = self
            .indices
            .iter()
            .flatten()
            .map(|&i| i64::from(i))
            .collect();
        PyArray1::from_vec(py, flat)
            .reshape([self.indices.len(), 3])
            .expect("M·3 elements reshape to (M, 3)")
    }

    /// (2, 3) float32 bounds of all triangles: ``[min, max]``.
    #[getter]
    fn bounds<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        let (lo, hi) = self
            .accel
            .bounds()
            .expect("a mesh has at least one triangle");
        PyArray1::from_vec(py, [lo, hi].concat())
            .reshape([2, 3])
            .expect("6 elements reshape to (2, 3)")
    }

    /// Warnings of :meth:`load` (``file:line: message``), empty for in-memory meshes.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    fn __len__(&self) -> usize {
        self.indices.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "scanray.Mesh({} vertices, {} triangles)",
            self.positions.len(),
            self.indices.len()
        )
    }

    /// Closest hits of rays ``origins[i] + t·directions[i]``, ``t_min < t < t_max``.
    ///
    /// The rays are read in place (float32 or float64, any strides; float64 is rounded to
    /// float32) and traced with the GIL released. The results equal ``scanray rays`` on
    /// the same mesh and rays bit for bit, for any thread count. A ray through an edge
    /// shared by two triangles reports one of them (the test is watertight: no ray slips
    /// between triangles).
    ///
    /// Parameters
    /// ----------
    /// origins, directions : (N, 3) ndarray of float32 or float64
    ///     Ray origins and directions (any non-zero length; ``t`` is in units of it).
    /// t_min, t_max : float, optional
    ///     The open interval of ``t`` (default ``(0, inf)``).
    /// threads : int, optional
    ///     Threads to use; ``None`` (the default) uses all cores.
    ///
    /// Returns
    /// -------
    /// t : (N,) ndarray of float32
    ///     Hit distance, ``inf`` on a miss.
    /// prim : (N,) ndarray of int64
    ///     Triangle index, ``-1`` on a miss.
    /// u, v : (N,) ndarray of float32
    ///     Barycentric weights of the triangle's second and third vertex (the hit point is
    ///     ``(1-u-v)·a + u·b + v·c``); 0 on a miss.
    ///
    /// Raises
    /// ------
    /// TypeError
    ///     A dtype other than float32/float64.
    /// ValueError
    ///     A wrong shape, different lengths, a non-finite coordinate or a zero direction
    ///     (the message names the first such row), a NaN bound, ``threads < 1``.
    #[pyo3(signature = (origins, directions, t_min=0.0, t_max=f64::INFINITY, threads=None))]
    #[allow(clippy::type_complexity)]
    fn intersect<'py>(
        &self,
        py: Python<'py>,
        origins: &Bound<'py, PyAny>,
        directions: &Bound<'py, PyAny>,
        t_min: f64,
        t_max: f64,
        threads: Option<i64>,
    ) -> PyResult<(
        Arr1<'py, f32>,
        Arr1<'py, i64>,
        Arr1<'py, f32>,
        Arr1<'py, f32>,
    )> {
        let (t, prim, u, v) = self.query(
            py,
            origins,
            directions,
            t_min,
            t_max,
            threads,
            false,
            |a, set, par| {
                let n = set.len();
                let (mut t, mut prim, mut u, mut v) =
                    (vec![0f32; n], vec![0i64; n], vec![0f32; n], vec![0f32; n]);
                // Each chunk's hits go straight into the four output columns.
                let work =
                    |k: usize, t: &mut [f32], p: &mut [i64], u: &mut [f32], v: &mut [f32]| {
                        let hits = a.intersect_serial(&set.rays(k * CHUNK, t.len()));
                        for (j, h) in hits.iter().enumerate() {
                            (t[j], p[j], u[j], v[j]) = if h.is_hit() {
                                (h.t, i64::from(h.prim), h.u, h.v)
                            } else {
                                (f32::INFINITY, -1, 0.0, 0.0)
                            };
                        }
                    };
                if par {
                    t.par_chunks_mut(CHUNK)
                        .zip(prim.par_chunks_mut(CHUNK))
                        .zip(u.par_chunks_mut(CHUNK))
                        .zip(v.par_chunks_mut(CHUNK))
                        .enumerate()
                        .for_each(|(k, (((t, p), u), v))| work(k, t, p, u, v));
                } else {
                    t.chunks_mut(CHUNK)
                        .zip(prim.chunks_mut(CHUNK))
                        .zip(u.chunks_mut(CHUNK))
                        .zip(v.chunks_mut(CHUNK))
                        .enumerate()
                        .for_each(|(k, (((t, p), u), v))| work(k, t, p, u, v));
                }
                (t, prim, u, v)
            },
        )?;
        Ok((
            PyArray1::from_vec(py, t),
            PyArray1::from_vec(py, prim),
            PyArray1::from_vec(py, u),
            PyArray1::from_vec(py, v),
        ))
    }

    /// Whether each ray hits any triangle with ``t_min < t < t_max`` (shadow rays).
    ///
    /// Parameters and errors as :meth:`intersect`.
    ///
    /// Returns
    /// -------
    /// occluded : (N,) ndarray of bool
    #[pyo3(signature = (origins, directions, t_min=0.0, t_max=f64::INFINITY, threads=None))]
    fn occluded<'py>(
        &self,
        py: Python<'py>,
        origins: &Bound<'py, PyAny>,
        directions: &Bound<'py, PyAny>,
        t_min: f64,
        t_max: f64,
        threads: Option<i64>,
    ) -> PyResult<Arr1<'py, bool>> {
        let occ = self.query(
            py,
            origins,
            directions,
            t_min,
            t_max,
            threads,
            false,
            |a, set, par| {
                let mut occ = vec![false; set.len()];
                chunked(&mut occ, par, |k, out| {
                    let o = a.occluded_serial(&set.rays(k * CHUNK, out.len()));
                    out.copy_from_slice(&o);
                });
                occ
            },
        )?;
        Ok(PyArray1::from_vec(py, occ))
    }

    /// Every hit of each ray with ``t_min < t < t_max``, each surface crossing once.
    ///
    /// A real BVH traversal that collects every triangle the watertight test hits (no
    /// offset-and-requery, so no duplicates or skipped hits), with the tie rule: a ray
    /// exactly through an edge or vertex counts as if moved by an infinitesimal amount, so
    /// a crossing through an edge shared by two triangles hits exactly one of them, through
    /// a vertex exactly one triangle of its fan, and a ray grazing a silhouette edge
    /// meets both triangles or neither (inside/outside parity stays exact).
    ///
    /// Parameters
    /// ----------
    /// origins, directions, t_min, t_max, threads
    ///     As :meth:`intersect`.
    /// max_hits : int, optional
    ///     Keep only the nearest ``max_hits`` hits of each ray (default: all).
    ///
    /// Returns
    /// -------
    /// ray : (H,) ndarray of int64
    ///     The ray of each hit, ascending.
    /// prim : (H,) ndarray of int64
    ///     The triangle of each hit.
    /// t, u, v : (H,) ndarray of float32
    ///     As :meth:`intersect`; within one ray the hits are sorted by ``t`` (then by
    ///     triangle index).
    #[pyo3(signature = (origins, directions, t_min=0.0, t_max=f64::INFINITY, max_hits=None, threads=None))]
    #[allow(clippy::type_complexity, clippy::too_many_arguments)]
    fn intersect_all<'py>(
        &self,
        py: Python<'py>,
        origins: &Bound<'py, PyAny>,
        directions: &Bound<'py, PyAny>,
        t_min: f64,
        t_max: f64,
        max_hits: Option<i64>,
        threads: Option<i64>,
    ) -> PyResult<(
        Arr1<'py, i64>,
        Arr1<'py, i64>,
        Arr1<'py, f32>,
        Arr1<'py, f32>,
        Arr1<'py, f32>,
    )> {
        let max_hits = match max_hits {
            None => usize::MAX,
            Some(m) if m >= 0 => usize::try_from(m).unwrap_or(usize::MAX),
            Some(m) => {
                return Err(PyValueError::new_err(format!(
                    "max_hits must not be negative, found {m}"
                )))
            }
        };
        let chunks = self.query(
            py,
            origins,
            directions,
            t_min,
            t_max,
            threads,
            true,
            |a, set, par| {
                map_chunks(set.len(), par, |start, n| {
                    let (mut hits, mut rays) = (Vec::new(), Vec::new());
                    for i in start..start + n {
                        a.all_hits(&set.ray(i), max_hits, &mut hits);
                        rays.resize(hits.len(), i as i64);
                    }
                    (rays, hits)
                })
            },
        )?;
        let total: usize = chunks.iter().map(|c| c.1.len()).sum();
        let mut ray = Vec::with_capacity(total);
        let (mut prim, mut t, mut u, mut v) = (
            Vec::with_capacity(total),
            Vec::with_capacity(total),
            Vec::with_capacity(total),
            Vec::with_capacity(total),
        );
        for (r, hits) in chunks {
            ray.extend(r);
            for h in hits {
                prim.push(i64::from(h.prim));
                t.push(h.t);
                u.push(h.u);
                v.push(h.v);
            }
        }
        Ok((
            PyArray1::from_vec(py, ray),
            PyArray1::from_vec(py, prim),
            PyArray1::from_vec(py, t),
            PyArray1::from_vec(py, u),
            PyArray1::from_vec(py, v),
        ))
    }

    /// The number of hits of each ray, counted as :meth:`intersect_all` finds them (every
    /// crossing once); its parity tells whether the origin is inside a closed mesh.
    ///
    /// Parameters and errors as :meth:`intersect`.
    ///
    /// Returns
    /// -------
    /// count : (N,) ndarray of int64
    #[pyo3(signature = (origins, directions, t_min=0.0, t_max=f64::INFINITY, threads=None))]
    fn count_hits<'py>(
        &self,
        py: Python<'py>,
        origins: &Bound<'py, PyAny>,
        directions: &Bound<'py, PyAny>,
        t_min: f64,
        t_max: f64,
        threads: Option<i64>,
    ) -> PyResult<Arr1<'py, i64>> {
        let counts = self.query(
            py,
            origins,
            directions,
            t_min,
            t_max,
            threads,
            true,
            |a, set, par| {
                let mut counts = vec![0i64; set.len()];
                chunked(&mut counts, par, |k, out| {
                    for (j, c) in out.iter_mut().enumerate() {
                        *c = a.count_hits(&set.ray(k * CHUNK + j)) as i64;
                    }
                });
                counts
            },
        )?;
        Ok(PyArray1::from_vec(py, counts))
    }
}

/// An I/O error opening `path` as the matching `OSError` subclass.
fn io_error(path: &str, e: &std::io::Error) -> PyErr {
    let msg = format!("{path}: {e}");
    match e.kind() {
        std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(msg),
        std::io::ErrorKind::PermissionDenied => PyPermissionError::new_err(msg),
        _ => PyOSError::new_err(msg),
    }
}
