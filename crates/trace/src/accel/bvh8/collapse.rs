//! Collapsing the binary SAH tree into the eight-wide BVH.
//!
//! By default SAH-optimal ([`Bvh8::collapse_with`], dynamic programming, Ylitie et al. 2017),
//! or greedy ([`Bvh8::collapse_greedy`]; Wald et al. 2008, "Getting rid of packets";
//! Embree's BVH8): starting from a binary node's two children, the inner child of largest
//! surface area is repeatedly replaced by its two children until there are eight or only
//! leaves remain. Leaves become runs of [`Tri8`] packets in traversal order. Invariant:
//! every triangle of the leaf order lands in exactly one packet lane, and every wide node
//! fills its lanes from 0.

use super::node::{leaf_ref, Bvh8, Node8, PACKET, WIDTH};
use crate::accel::build::{Box3, BuildNode};
use crate::accel::triangle::Tri8;

/// The cost model of the eight-wide BVH's SAH-optimal collapse
/// ([`BuildOptions::collapse`](crate::BuildOptions::collapse)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollapseParams {
    /// SAH cost of a wide node test relative to one packet test.
    pub node_cost: f32,
    /// Largest leaf the collapse may form by merging binary subtrees, in triangles (binary
    /// leaves larger than this stay as they are).
    pub max_leaf: u32,
}

impl Default for CollapseParams {
    fn default() -> Self {
        Self {
            node_cost: 1.0,
            max_leaf: 8,
        }
    }
}

/// What a binary subtree becomes when it may use `i` slots of a wide node.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Choice {
    /// One slot: a leaf holding all its triangles.
    Leaf,
    /// One slot: a wide node whose slots hold the left child's subtree in `k` slots and
    /// the right's in `8 − k`.
    Node(u8),
    /// `i` slots: the left child's subtree in `k`, the right's in `i − k`.
    Split(u8),
    /// `i` slots: as with `i − 1`.
    Fewer,
}

/// The SAH-optimal collapse of a binary tree into an eight-wide one (Ylitie, Karras,
/// Laine 2017, "Efficient incoherent ray traversal on GPUs through compressed wide BVHs",
/// §3.1), by dynamic programming over the binary nodes: `cost[i − 1]` is the least SAH cost
/// (half-areas × test costs: a wide node [`CollapseParams::node_cost`], a packet of
/// [`PACKET`] triangles 1) of representing a subtree in at most `i` slots of its parent.
/// One slot holds a leaf (a subtree of at most [`CollapseParams::max_leaf`] triangles,
/// which may merge binary leaves) or a
/// new wide node, whose eight slots are shared between the two children; `i > 1` slots are
/// shared between the children directly. Unlike the greedy collapse (open the largest child
/// until eight), it fills nodes where that pays and merges small leaves.
#[derive(Debug)]
struct Plan {
    cost: [f32; WIDTH],
    choice: [Choice; WIDTH],
    bounds: Box3,
    /// The subtree's triangles: `start..start + count` of the leaf order.
    start: u32,
    count: u32,
    kids: Option<Box<[Plan; 2]>>,
}

impl Plan {
    fn new(node: &BuildNode, p: &CollapseParams) -> Plan {
        match node {
            BuildNode::Leaf {
                bounds,
                start,
                count,
            } => {
                let c = bounds.half_area() * count.div_ceil(PACKET) as f32;
                Plan {
                    cost: [c; WIDTH],
                    choice: [Choice::Leaf; WIDTH],
                    bounds: *bounds,
                    start: *start,
                    count: *count,
                    kids: None,
                }
            }
            BuildNode::Inner {
                bounds, children, ..
            } => {
                let (l, r) = (Plan::new(&children[0], p), Plan::new(&children[1], p));
                let (start, count) = (l.start.min(r.start), l.count + r.count);
                let area = bounds.half_area();
                let mut cost = [f32::INFINITY; WIDTH];
                let mut choice = [Choice::Fewer; WIDTH];
                // Both children in `i` slots: the best split of them.
                let best_split = |i: usize| {
                    (1..i)
                        .map(|k| (l.cost[k - 1] + r.cost[i - k - 1], k))
                        .fold((f32::INFINITY, 1), |a, b| if b.0 < a.0 { b } else { a })
                };
                let (c_int, k_int) = best_split(WIDTH);
                let c_node = area * p.node_cost + c_int;
                let c_leaf = if count <= p.max_leaf {
                    area * count.div_ceil(PACKET) as f32
                } else {
                    f32::INFINITY
                };
                if c_leaf <= c_node {
                    (cost[0], choice[0]) = (c_leaf, Choice::Leaf);
                } else {
                    (cost[0], choice[0]) = (c_node, Choice::Node(k_int as u8));
                }
                for i in 2..=WIDTH {
                    let (c, k) = best_split(i);
                    if c < cost[i - 2] {
                        (cost[i - 1], choice[i - 1]) = (c, Choice::Split(k as u8));
                    } else {
                        (cost[i - 1], choice[i - 1]) = (cost[i - 2], Choice::Fewer);
                    }
                }
                Plan {
                    cost,
                    choice,
                    bounds: *bounds,
                    start,
                    count,
                    kids: Some(Box::new([l, r])),
                }
            }
        }
    }

    /// Appends the slot contents of this subtree given `i` slots: `(subtree, as a leaf)`.
    fn slots<'a>(&'a self, i: usize, out: &mut Vec<(&'a Plan, bool)>) {
        match self.choice[i - 1] {
            Choice::Fewer => self.slots(i - 1, out),
            Choice::Split(k) => {
                let kids = self.kids.as_ref().expect("a split plan has children");
                kids[0].slots(k as usize, out);
                kids[1].slots(i - k as usize, out);
            }
            Choice::Leaf => out.push((self, true)),
            Choice::Node(_) => out.push((self, false)),
        }
    }
}

impl Bvh8 {
    /// Collapses `root` by the SAH-optimal cut for the cost model `params` (dynamic
    /// programming over the binary tree); `tri(k)` gives the k-th triangle of the leaf
    /// order and its id.
    pub fn collapse_with(
        root: &BuildNode,
        params: &CollapseParams,
        tri: &dyn Fn(usize) -> ([[f32; 3]; 3], u32),
    ) -> Self {
        let plan = Plan::new(root, params);
        let mut b = Bvh8::default();
        let r = match plan.choice[0] {
            Choice::Leaf => b.leaf(plan.start, plan.count, tri),
            _ => b.emit_node(&plan, tri),
        };
        b.root = Some(r);
        b
    }

    /// The packets of triangles `start..start + count` of the leaf order, as a leaf
    /// reference.
    fn leaf(&mut self, start: u32, count: u32, tri: &dyn Fn(usize) -> ([[f32; 3]; 3], u32)) -> u32 {
        let first = self.tris.len();
        let items: Vec<_> = (start as usize..(start + count) as usize)
            .map(tri)
            .collect();
        for chunk in items.chunks(PACKET as usize) {
            self.tris.push(Tri8::pack(chunk));
        }
        leaf_ref(first, self.tris.len() - first)
    }

    /// A wide node for `plan` (an inner binary node whose choice for one slot is a node).
    fn emit_node(&mut self, plan: &Plan, tri: &dyn Fn(usize) -> ([[f32; 3]; 3], u32)) -> u32 {
        let Choice::Node(k) = plan.choice[0] else {
            unreachable!("emit_node on a plan whose one-slot choice is not a node")
        };
        let kids = plan.kids.as_ref().expect("an inner plan has children");
        let mut slots = Vec::with_capacity(WIDTH);
        kids[0].slots(k as usize, &mut slots);
        kids[1].slots(WIDTH - k as usize, &mut slots);
        let idx = self.nodes.len();
        self.nodes.push(Node8::EMPTY);
        for (lane, &(sub, as_leaf)) in slots.iter().enumerate() {
            let r = if as_leaf {
                self.leaf(sub.start, sub.count, tri)
            } else {
                self.emit_node(sub, tri)
            };
            self.nodes[idx].set(lane, r, &sub.bounds);
        }
        idx as u32
    }

    /// Collapses `root` greedily (Wald et al. 2008; Embree's BVH8):
    /// starting from a binary node's two children, the inner child of largest surface area
    /// is repeatedly replaced by its two children until there are eight or only leaves
    /// remain, and every binary leaf becomes a leaf of packets. `tri(k)` gives the k-th
    /// triangle of the leaf order and its id.
    pub fn collapse_greedy(root: &BuildNode, tri: &dyn Fn(usize) -> ([[f32; 3]; 3], u32)) -> Self {
        let mut b = Bvh8::default();
        let r = b.emit_greedy(root, tri);
        b.root = Some(r);
        b
    }

    /// The greedy collapse of `node`, appended depth first; returns its reference.
    fn emit_greedy(
        &mut self,
        node: &BuildNode,
        tri: &dyn Fn(usize) -> ([[f32; 3]; 3], u32),
    ) -> u32 {
        match node {
            BuildNode::Leaf { start, count, .. } => self.leaf(*start, *count, tri),
            BuildNode::Inner { children, .. } => {
                let mut kids: Vec<&BuildNode> = vec![&children[0], &children[1]];
                while kids.len() < WIDTH {
                    let pick = kids
                        .iter()
                        .enumerate()
                        .filter(|(_, k)| matches!(k, BuildNode::Inner { .. }))
                        .max_by(|a, b| {
                            a.1.bounds()
                                .half_area()
                                .total_cmp(&b.1.bounds().half_area())
                        })
                        .map(|(i, _)| i);
                    let Some(i) = pick else { break };
                    let BuildNode::Inner { children: gc, .. } = kids[i] else {
                        break;
                    };
                    kids[i] = &gc[0];
                    kids.insert(i + 1, &gc[1]);
                }
                let idx = self.nodes.len();
                self.nodes.push(Node8::EMPTY);
                for (lane, k) in kids.iter().enumerate() {
                    let r = self.emit_greedy(k, tri);
                    self.nodes[idx].set(lane, r, &k.bounds());
                }
                idx as u32
            }
        }
    }
}
