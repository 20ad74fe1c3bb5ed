//! The eight-wide node layout and the leaf encoding.
//!
//! A [`Node8`] holds its eight child boxes in SoA layout (`b[plane][lane]`: min x, y, z,
//! max x, y, z), so one [`Lanes8`] operation tests eight boxes; nodes are 256 bytes,
//! 64-byte aligned (four cache lines, boxes first), so a node never straddles more lines
//! than it must. Boxes are stored moved outward ([`outward`]) so that rays lying in a face
//! plane are never culled.
//!
//! Child references ([`leaf_ref`], [`leaf_range`]): an inner node's index, or, with the
//! [`LEAF`] bit, a run of at most 15 packets (4 bits of count, 27 bits of start).

use crate::accel::build::Box3;
use crate::accel::simd::Lanes8;
use crate::accel::slab::{outward, TravRay, SLAB_SCALE};
use crate::accel::triangle::Tri8;

/// Children per node.
pub const WIDTH: usize = 8;

/// High bit of a child reference: a leaf.
pub const LEAF: u32 = 1 << 31;
const COUNT_SHIFT: u32 = 27;
const START_MASK: u32 = (1 << COUNT_SHIFT) - 1;

/// A leaf reference: `count` packets starting at `start`.
#[inline]
pub fn leaf_ref(start: usize, count: usize) -> u32 {
    debug_assert!(count > 0 && count < 16 && start <= START_MASK as usize);
    LEAF | ((count as u32) << COUNT_SHIFT) | start as u32
}

/// The packet range of a leaf reference.
#[inline(always)]
pub fn leaf_range(r: u32) -> std::ops::Range<usize> {
    let start = (r & START_MASK) as usize;
    let count = ((r & !LEAF) >> COUNT_SHIFT) as usize;
    start..start + count
}

/// An eight-wide node: child boxes (SoA) and child references.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
pub struct Node8 {
    /// `b[plane][lane]`: min x, min y, min z, max x, max y, max z.
    pub b: [[f32; WIDTH]; 6],
    /// Inner node index, or [`LEAF`]-tagged packet range; unused lanes have empty boxes.
    pub child: [u32; WIDTH],
}

impl Node8 {
    /// Sets lane `lane` to child reference `child` with bounds `bounds`, stored moved
    /// outward ([`outward`]: so that rays lying in a face plane are never culled).
    pub(super) fn set(&mut self, lane: usize, child: u32, bounds: &Box3) {
        self.child[lane] = child;
        let (min, max) = outward(bounds.min.to_array(), bounds.max.to_array());
        for axis in 0..3 {
            self.b[axis][lane] = min[axis];
            self.b[axis + 3][lane] = max[axis];
        }
    }

    /// A node with every lane empty (an inverted box no ray enters).
    pub(super) const EMPTY: Node8 = Node8 {
        b: [
            [f32::INFINITY; WIDTH],
            [f32::INFINITY; WIDTH],
            [f32::INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
        ],
        child: [0; WIDTH],
    };

    /// Near and far slab distances of the eight boxes along `axis`.
    #[inline(always)]
    fn slab<N: Lanes8>(&self, r: &TravRay, axis: usize) -> (N, N) {
        let o = N::splat(r.org[axis]);
        let id = N::splat(r.idir[axis]);
        let n = N::load(&self.b[r.near[axis]]).sub(o).mul(id);
        let f = N::load(&self.b[r.far[axis]]).sub(o).mul(id);
        (n, f)
    }

    /// Mask of children the ray enters within `(t_min, t_max·SLAB_SCALE)`, and the entry
    /// distances.
    #[inline(always)]
    pub fn test<N: Lanes8>(&self, r: &TravRay, t_min: f32, t_max: f32) -> (u32, [f32; WIDTH]) {
        let (mask, tn) = self.test_lanes::<N>(r, t_min, t_max);
        (mask, tn.store())
    }

    /// [`Node8::test`] with the entry distances left in lanes.
    #[inline(always)]
    pub fn test_lanes<N: Lanes8>(&self, r: &TravRay, t_min: f32, t_max: f32) -> (u32, N) {
        // (No closures here: they would not inherit `#[inline(always)]`, and the AVX2
        // backend must be inlined into its `#[target_feature]` caller.)
        let (nx, fx) = self.slab::<N>(r, 0);
        let (ny, fy) = self.slab::<N>(r, 1);
        let (nz, fz) = self.slab::<N>(r, 2);
        let tn = nx.max(ny).max(nz.max(N::splat(t_min)));
        let tf = fx
            .min(fy)
            .min(fz.min(N::splat(t_max)))
            .mul(N::splat(SLAB_SCALE));
        (tn.le(tf), tn)
    }
}

/// Triangles per leaf packet.
pub const PACKET: u32 = 8;

/// The eight-wide BVH over triangle packets.
#[derive(Debug, Clone, Default)]
pub(crate) struct Bvh8 {
    /// Nodes, depth first.
    pub nodes: Vec<Node8>,
    /// Triangle packets in traversal order.
    pub tris: Vec<Tri8>,
    /// Root reference (inner index or leaf), `None` for an empty mesh.
    pub root: Option<u32>,
}
