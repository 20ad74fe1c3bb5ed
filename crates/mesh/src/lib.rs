//! `scanray-mesh`: triangle meshes from OBJ (with MTL) and PLY files.
//!
//! - [`load_obj`] reads Wavefront OBJ through `tobj` (polygons fan-triangulated, one index
//!   per vertex) and maps MTL materials to Phong parameters ([`MeshMaterial`]).
//! - [`load_ply`] reads Stanford PLY (ASCII and binary of either byte order, with any extra
//!   vertex or face properties ignored) with its own reader, whose work is bounded by the
//!   file's size whatever the header claims.
//! - [`load`] picks one by the file extension; [`load_with_limit`] also takes the largest
//!   file size to accept. [`parse_obj`] and [`parse_ply`] read bytes already in memory.
//!
//! Every file (mesh and MTL) must be a regular file (a device such as `/dev/zero` is
//! refused before reading) of at most the size limit ([`MAX_MESH_BYTES`] by default);
//! [`read_limited`] is that check.
//!
//! # Invariants of a loaded [`TriangleMesh`]
//! - every position (and normal) is finite;
//! - every index is `< positions.len()`;
//! - `face_material.len() == indices.len()` and every entry is `< materials.len()`;
//! - `normals`, when present, has one entry per position.
//!
//! Errors name the file and, where the format has lines, the line (`file:line: message`).
//! Nothing here panics on bad input; recoverable problems (a missing MTL file, an undefined
//! material) become [`TriangleMesh::warnings`] and a default material, and a mesh without
//! any face loads with a warning (every ray misses it).
#![forbid(unsafe_code)]

mod error;
mod material;
mod obj;
mod ply;

pub use error::MeshError;
pub use material::MeshMaterial;
pub use obj::{load_obj, parse_obj};
pub use ply::{load_ply, parse_ply};

use std::io::Read;
use std::path::Path;

/// The default largest mesh file, in bytes: 4 GiB.
pub const MAX_MESH_BYTES: u64 = 4 << 30;

/// Reads `path`, which must be a regular file (after following links) of at most
/// `max_bytes` bytes; `what` names the file's role in the messages ("mesh", "material
/// library"). The size is checked before reading and enforced while reading, so a file
/// that grows meanwhile cannot exceed it either.
pub fn read_limited(path: &Path, max_bytes: u64, what: &str) -> Result<Vec<u8>, MeshError> {
    let err = |m: String| MeshError::new(path, None, m);
    let f = std::fs::File::open(path).map_err(|e| err(e.to_string()))?;
    let meta = f.metadata().map_err(|e| err(e.to_string()))?;
    if !meta.is_file() {
        return Err(err(format!(
            "the {what} is not a regular file (devices, pipes and folders are refused)"
        )));
    }
    let too_big = |n: u64| {
        err(format!(
            "the {what} is {n} bytes, over the limit of {max_bytes} bytes"
        ))
    };
    if meta.len() > max_bytes {
        return Err(too_big(meta.len()));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    f.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| err(e.to_string()))?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_big(bytes.len() as u64));
    }
    Ok(bytes)
}

/// An indexed triangle mesh.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TriangleMesh {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Per-vertex normals (one per position), when the file has them.
    pub normals: Option<Vec<[f32; 3]>>,
    /// Triangles as vertex indices; the geometric normal is `(b−a)×(c−a)`.
    pub indices: Vec<[u32; 3]>,
    /// Per-triangle index into [`TriangleMesh::materials`].
    pub face_material: Vec<u32>,
    /// Materials (at least one when there are faces).
    pub materials: Vec<MeshMaterial>,
    /// Recoverable problems found while loading, one line each (`file:line: ...`).
    pub warnings: Vec<String>,
}

impl TriangleMesh {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len()
    }

    /// The three corners of triangle `i`.
    pub fn triangle(&self, i: usize) -> [[f32; 3]; 3] {
        let [a, b, c] = self.indices[i];
        [
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        ]
    }

    /// Checks the invariants listed in the crate docs; `file` names the source in errors.
    pub fn validate(&self, file: &Path) -> Result<(), MeshError> {
        for (i, p) in self.positions.iter().enumerate() {
            if !p.iter().all(|c| c.is_finite()) {
                return Err(MeshError::new(
                    file,
                    None,
                    format!("vertex {i} is not finite: {p:?}"),
                ));
            }
        }
        if let Some(n) = &self.normals {
            if n.len() != self.positions.len() {
                return Err(MeshError::new(
                    file,
                    None,
                    "normal count differs from vertex count",
                ));
            }
        }
        let nv = self.positions.len();
        for (i, t) in self.indices.iter().enumerate() {
            if t.iter().any(|&k| k as usize >= nv) {
                return Err(MeshError::new(
                    file,
                    None,
                    format!("triangle {i} has index {t:?} out of range (vertices: {nv})"),
                ));
            }
        }
        if self.face_material.len() != self.indices.len()
            || self
                .face_material
                .iter()
                .any(|&m| m as usize >= self.materials.len())
        {
            return Err(MeshError::new(file, None, "face materials out of range"));
        }
        Ok(())
    }
}

/// Loads an `.obj` or `.ply` file (by extension, case-insensitive) of at most
/// [`MAX_MESH_BYTES`].
pub fn load(path: impl AsRef<Path>) -> Result<TriangleMesh, MeshError> {
    load_with_limit(path, MAX_MESH_BYTES)
}

/// [`load`] with the largest file size to accept, in bytes (the mesh and each MTL file).
pub fn load_with_limit(path: impl AsRef<Path>, max_bytes: u64) -> Result<TriangleMesh, MeshError> {
    let path = path.as_ref();
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "obj" => {
            let bytes = read_limited(path, max_bytes, "mesh")?;
            obj::parse_obj_reading_mtl(&bytes, path, max_bytes)
        }
        "ply" => parse_ply(&read_limited(path, max_bytes, "mesh")?, path),
        _ => Err(MeshError::new(
            path,
            None,
            "unknown mesh format (expected .obj or .ply)",
        )),
    }
}
