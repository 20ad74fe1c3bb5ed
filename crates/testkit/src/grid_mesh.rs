//! Decoding of fuzz bytes into a grid mesh and rays: the `accel_brute_force` target's input
//! format. The trace crate's `bvh_brute_force` test uses it to replay saved inputs and to
//! build seeded meshes of the same kind.

use scanray_trace::Ray32;

/// One of 16 grid values per axis, scaled so that some products are inexact.
pub fn coord(b: u8) -> f32 {
    f32::from(b & 15) * 0.375 - 2.5
}

/// Vertex positions, triangles (indices into them) and rays.
pub type GridCase = (Vec<[f32; 3]>, Vec<[u32; 3]>, Vec<Ray32>);

/// A mesh and rays decoded from bytes, or `None` when they hold no triangle: the first byte
/// picks 1-96 triangles of 9 bytes (three grid vertices each, none shared, so collinear and
/// coincident triangles are common); every following 6 bytes make a ray from a point of a
/// 1.7× larger grid toward a grid point (often a vertex), never with a zero direction.
pub fn decode(data: &[u8]) -> Option<GridCase> {
    let (&head, rest) = data.split_first()?;
    let nt = (usize::from(head) % 96 + 1).min(rest.len() / 9);
    if nt == 0 {
        return None;
    }
    let (tri_bytes, ray_bytes) = rest.split_at(nt * 9);
    let mut positions = Vec::with_capacity(nt * 3);
    let mut indices = Vec::with_capacity(nt);
    for (t, c) in tri_bytes.chunks_exact(9).enumerate() {
        for v in 0..3 {
            positions.push([coord(c[3 * v]), coord(c[3 * v + 1]), coord(c[3 * v + 2])]);
        }
        let i = 3 * t as u32;
        indices.push([i, i + 1, i + 2]);
    }
    let rays = ray_bytes
        .chunks_exact(6)
        .map(|c| {
            let o = [coord(c[0]) * 1.7, coord(c[1]) * 1.7, coord(c[2]) * 1.7];
            let mut d = [coord(c[3]) - o[0], coord(c[4]) - o[1], coord(c[5]) - o[2]];
            if d == [0.0; 3] {
                d = [0.0, 0.0, 1.0];
            }
            Ray32::new(o, d)
        })
        .collect();
    Some((positions, indices, rays))
}
