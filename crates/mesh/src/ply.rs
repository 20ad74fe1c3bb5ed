//! Stanford PLY through `ply-rs-bw`: ASCII, binary little- and big-endian.
//!
//! Only `vertex` (`x y z`, optional `nx ny nz`) and `face` (`vertex_indices` or
//! `vertex_index`, a list of any integer type) are used; every other property (such as the
//! armadillo's per-face `uchar intensity`, stored before the index list) and every other
//! element is read and dropped. Polygons are fan-triangulated. Errors carry the line for
//! ASCII files and the element number for binary ones.

use crate::{MeshError, MeshMaterial, TriangleMesh};
use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::{DefaultElement, Encoding, Property, PropertyAccess};
use std::io::BufRead;
use std::path::Path;

fn scalar(p: &Property) -> Option<f64> {
    Some(match *p {
        Property::Char(x) => x as f64,
        Property::UChar(x) => x as f64,
        Property::Short(x) => x as f64,
        Property::UShort(x) => x as f64,
        Property::Int(x) => x as f64,
        Property::UInt(x) => x as f64,
        Property::Float(x) => x as f64,
        Property::Double(x) => x,
        _ => return None,
    })
}

fn int_list(p: Property) -> Option<Vec<i64>> {
    Some(match p {
        Property::ListChar(v) => v.into_iter().map(i64::from).collect(),
        Property::ListUChar(v) => v.into_iter().map(i64::from).collect(),
        Property::ListShort(v) => v.into_iter().map(i64::from).collect(),
        Property::ListUShort(v) => v.into_iter().map(i64::from).collect(),
        Property::ListInt(v) => v.into_iter().map(i64::from).collect(),
        Property::ListUInt(v) => v.into_iter().map(i64::from).collect(),
        _ => return None,
    })
}

/// A PLY vertex: position and optional normal (NaN marks "absent").
struct PlyVertex {
    p: [f64; 3],
    n: [f64; 3],
    has_p: [bool; 3],
}

impl PropertyAccess for PlyVertex {
    fn new() -> Self {
        Self {
            p: [f64::NAN; 3],
            n: [f64::NAN; 3],
            has_p: [false; 3],
        }
    }
    fn set_property(&mut self, key: String, property: Property) {
        let v = scalar(&property);
        match (key.as_str(), v) {
            ("x", Some(v)) => (self.p[0], self.has_p[0]) = (v, true),
            ("y", Some(v)) => (self.p[1], self.has_p[1]) = (v, true),
            ("z", Some(v)) => (self.p[2], self.has_p[2]) = (v, true),
            ("nx", Some(v)) => self.n[0] = v,
            ("ny", Some(v)) => self.n[1] = v,
            ("nz", Some(v)) => self.n[2] = v,
            _ => {}
        }
    }
}

/// A PLY face: its vertex index list.
struct PlyFace {
    idx: Option<Vec<i64>>,
}

impl PropertyAccess for PlyFace {
    fn new() -> Self {
        Self { idx: None }
    }
    fn set_property(&mut self, key: String, property: Property) {
        if key == "vertex_indices" || key == "vertex_index" {
            self.idx = int_list(property);
        }
    }
}

/// Loads a PLY file.
pub fn load_ply(path: impl AsRef<Path>) -> Result<TriangleMesh, MeshError> {
    let file = path.as_ref();
    let bytes = std::fs::read(file).map_err(|e| MeshError::new(file, None, e.to_string()))?;
    let mut reader = std::io::Cursor::new(&bytes[..]);
    let header = Parser::<DefaultElement>::new()
        .read_header(&mut reader)
        .map_err(|e| {
            MeshError::new(
                file,
                None,
                format!("PLY header: {}", first_line(&e.to_string())),
            )
        })?;
    // Header lines, for locating ASCII elements.
    let header_lines = bytes[..reader.position() as usize]
        .iter()
        .filter(|&&b| b == b'\n')
        .count();
    let ascii = header.encoding == Encoding::Ascii;
    let mut elements_before = 0usize;

    let mut positions: Vec<[f32; 3]> = Vec::new();
    let mut normals: Vec<[f32; 3]> = Vec::new();
    let mut faces: Vec<(Vec<i64>, usize)> = Vec::new();
    let mut face_start = 0usize;
    let locate = |start: usize, k: usize, elem: &str| -> (Option<usize>, String) {
        if ascii {
            (Some(header_lines + start + k + 1), format!("{elem} {k}"))
        } else {
            (None, format!("{elem} {k} (binary)"))
        }
    };
    for (name, def) in &header.elements {
        let read_err = |e: std::io::Error| {
            MeshError::new(
                file,
                None,
                format!("PLY element '{name}': {}", first_line(&e.to_string())),
            )
        };
        match name.as_str() {
            "vertex" => {
                let vs = Parser::<PlyVertex>::new()
                    .read_payload_for_element(&mut reader, def, &header)
                    .map_err(read_err)?;
                for (k, v) in vs.iter().enumerate() {
                    if !v.has_p.iter().all(|&b| b) {
                        let (line, what) = locate(elements_before, k, "vertex");
                        return Err(MeshError::new(
                            file,
                            line,
                            format!("{what} lacks x, y or z"),
                        ));
                    }
                    let p = v.p.map(|c| c as f32);
                    if !p.iter().all(|c| c.is_finite()) {
                        let (line, what) = locate(elements_before, k, "vertex");
                        return Err(MeshError::new(
                            file,
                            line,
                            format!("{what} is not finite: {:?}", v.p),
                        ));
                    }
                    positions.push(p);
                    normals.push(v.n.map(|c| c as f32));
                }
            }
            "face" => {
                face_start = elements_before;
                let fs = Parser::<PlyFace>::new()
                    .read_payload_for_element(&mut reader, def, &header)
                    .map_err(read_err)?;
                for (k, f) in fs.into_iter().enumerate() {
                    match f.idx {
                        Some(idx) => faces.push((idx, k)),
                        None => {
                            let (line, what) = locate(elements_before, k, "face");
                            return Err(MeshError::new(
                                file,
                                line,
                                format!("{what} has no vertex_indices list"),
                            ));
                        }
                    }
                }
            }
            _ => {
                Parser::<DefaultElement>::new()
                    .read_payload_for_element(&mut reader, def, &header)
                    .map_err(read_err)?;
            }
        }
        elements_before += def.count;
    }
    let _ = reader.fill_buf();

    let nv = positions.len() as i64;
    let mut mesh = TriangleMesh::default();
    for (idx, k) in &faces {
        if idx.len() < 3 {
            let (line, what) = locate(face_start, *k, "face");
            return Err(MeshError::new(
                file,
                line,
                format!("{what} has {} vertices (need at least 3)", idx.len()),
            ));
        }
        if let Some(bad) = idx.iter().find(|&&i| i < 0 || i >= nv) {
            let (line, what) = locate(face_start, *k, "face");
            return Err(MeshError::new(
                file,
                line,
                format!("{what}: vertex index {bad} out of range (vertices: {nv})"),
            ));
        }
        for j in 1..idx.len() - 1 {
            mesh.indices
                .push([idx[0] as u32, idx[j] as u32, idx[j + 1] as u32]);
        }
    }
    mesh.face_material = vec![0; mesh.indices.len()];
    mesh.materials = vec![MeshMaterial::default_named("default")];
    if !normals.is_empty() && normals.iter().all(|n| n.iter().all(|c| c.is_finite())) {
        mesh.normals = Some(normals);
    }
    mesh.positions = positions;
    mesh.validate(file)?;
    Ok(mesh)
}

fn first_line(s: &str) -> String {
    s.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}
