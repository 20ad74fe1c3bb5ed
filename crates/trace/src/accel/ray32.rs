//! The single-precision ray and hit records of the mesh queries.

/// A single-precision ray `origin + t·dir` with `t_min < t < t_max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray32 {
    /// Origin.
    pub origin: [f32; 3],
    /// Direction (any non-zero length).
    pub dir: [f32; 3],
    /// Lower bound on t (exclusive).
    pub t_min: f32,
    /// Upper bound on t (exclusive).
    pub t_max: f32,
}

impl Ray32 {
    /// A ray over `(0, ∞)`.
    pub const fn new(origin: [f32; 3], dir: [f32; 3]) -> Self {
        Self {
            origin,
            dir,
            t_min: 0.0,
            t_max: f32::INFINITY,
        }
    }

    /// A ray over `(t_min, t_max)`.
    pub const fn with_range(origin: [f32; 3], dir: [f32; 3], t_min: f32, t_max: f32) -> Self {
        Self {
            origin,
            dir,
            t_min,
            t_max,
        }
    }
}

/// A closest hit: `t = ∞` and `prim = u32::MAX` on a miss; `u, v` are the barycentric
/// weights of the triangle's second and third vertices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit32 {
    /// Ray parameter (∞ on a miss).
    pub t: f32,
    /// Triangle index in the mesh (`u32::MAX` on a miss).
    pub prim: u32,
    /// Weight of the second vertex.
    pub u: f32,
    /// Weight of the third vertex.
    pub v: f32,
}

impl Hit32 {
    /// The miss record.
    pub const MISS: Hit32 = Hit32 {
        t: f32::INFINITY,
        prim: u32::MAX,
        u: 0.0,
        v: 0.0,
    };

    /// True for a hit.
    pub fn is_hit(&self) -> bool {
        self.prim != u32::MAX
    }
}
