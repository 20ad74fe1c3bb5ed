//! `scanray-mesh`: triangle meshes from OBJ (with MTL) and PLY files.
//!
//! - [`load_obj`] reads Wavefront OBJ through `tobj` (polygons fan-triangulated, one index
//!   per vertex) and maps MTL materials to Phong parameters ([`MeshMaterial`]).
//! - [`load_ply`] reads Stanford PLY through `ply-rs-bw`, ASCII and binary of either byte
//!   order, with any extra vertex or face properties ignored.
//! - [`load`] picks one by the file extension.
//!
//! # Invariants of a loaded [`TriangleMesh`]
//! - every position (and normal) is finite;
//! - every index is `< positions.len()`;
//! - `face_material.len() == indices.len()` and every entry is `< materials.len()`;
//! - `normals`, when present, has one entry per position.
//!
//! Errors name the file and, where the format has lines, the line (`file:line: message`).
//! Nothing here panics on bad input; recoverable problems (a missing MTL file, an undefined
//! material) become [`TriangleMesh::warnings`] and a default material.
#![forbid(unsafe_code)]

mod error;
mod material;
mod obj;
mod ply;

pub use error::MeshError;
pub use material::MeshMaterial;
pub use obj::load_obj;
pub use ply::load_ply;

use std::path::Path;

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

/// Loads an `.obj` or `.ply` file (by extension, case-insensitive).
pub fn load(path: impl AsRef<Path>) -> Result<TriangleMesh, MeshError> {
    let path = path.as_ref();
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "obj" => load_obj(path),
        "ply" => load_ply(path),
        _ => Err(MeshError::new(
            path,
            None,
            "unknown mesh format (expected .obj or .ply)",
        )),
    }
}
