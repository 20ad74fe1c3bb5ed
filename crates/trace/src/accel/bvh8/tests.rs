//! The collapse's invariants and cost, the branch-free child order, and every lane backend
//! (those the CPU has) and the interleaved traversals against the scalar one-ray reference
//! `intersect_with::<Scalar8>`, bit for bit.
use super::collapse::CollapseParams;
use super::dispatch::{intersect8_isa, intersect8_stream_isa, occluded8_isa, occluded8_stream_isa};
use super::node::Bvh8;
use super::node::{leaf_range, Node8, LEAF, WIDTH};
use super::stream::{place_children, IN_FLIGHT};
use crate::accel::build::{build, BuildParams, PrimRef};
use crate::accel::ray32::{Hit32, Ray32};
use crate::accel::simd::{Isa, Scalar8};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

fn soup(r: &mut Pcg64, n: usize) -> Vec<[[f32; 3]; 3]> {
    (0..n)
        .map(|_| {
            let c: [f32; 3] = std::array::from_fn(|_| r.gen_range(-1.0..1.0));
            let s = if r.gen_bool(0.1) { 0.5 } else { 0.05 };
            std::array::from_fn(|_| std::array::from_fn(|a| c[a] + r.gen_range(-s..s)))
        })
        .collect()
}

/// The BVH of `tris` by the SAH-optimal collapse, or the greedy one.
fn bvh_with(tris: &[[[f32; 3]; 3]], params: BuildParams, greedy: bool) -> Bvh8 {
    let prims = tris
        .iter()
        .enumerate()
        .map(|(i, t)| PrimRef::triangle(i as u32, *t))
        .collect();
    let tree = build(prims, params);
    let tri = |k: usize| (tris[tree.order[k] as usize], tree.order[k]);
    let root = tree.root.as_ref().unwrap();
    if greedy {
        Bvh8::collapse_greedy(root, &tri)
    } else {
        Bvh8::collapse_with(root, &CollapseParams::default(), &tri)
    }
}

/// The collapse's cost model evaluated on a finished tree, in f64: every wide node
/// costs `node_cost` × its box's half-area, every leaf its packet count × its box's.
fn model_cost(b: &Bvh8, node_cost: f32) -> f64 {
    let half = |n: &Node8, l: usize| {
        let d: [f64; 3] = std::array::from_fn(|a| f64::from(n.b[a + 3][l]) - f64::from(n.b[a][l]));
        d[0] * d[1] + d[1] * d[2] + d[2] * d[0]
    };
    let root = b.root.unwrap();
    if root & LEAF != 0 {
        return 0.0; // a single leaf: nothing to choose
    }
    // The root node's own box: the union of its children's.
    let r = &b.nodes[root as usize];
    let lanes = r.child.iter().take_while(|&&c| c != 0).count();
    let ext =
        |a: usize, f: fn(f32, f32) -> f32, init: f32| (0..lanes).map(|l| r.b[a][l]).fold(init, f);
    let d: [f64; 3] = std::array::from_fn(|a| {
        f64::from(ext(a + 3, f32::max, f32::NEG_INFINITY))
            - f64::from(ext(a, f32::min, f32::INFINITY))
    });
    let mut cost = f64::from(node_cost) * (d[0] * d[1] + d[1] * d[2] + d[2] * d[0]);
    for n in &b.nodes {
        for l in 0..WIDTH {
            let c = n.child[l];
            if c == 0 {
                break;
            }
            cost += half(n, l)
                * if c & LEAF != 0 {
                    leaf_range(c).len() as f64
                } else {
                    f64::from(node_cost)
                };
        }
    }
    cost
}

#[test]
fn sah_optimal_collapse_keeps_every_triangle_and_never_costs_more_than_greedy() {
    let mut r = Pcg64::seed_from_u64(5);
    for (n, tc) in [
        (1usize, 1.0f32),
        (9, 1.0),
        (200, 1.0),
        (200, 0.5),
        (5000, 0.5),
        (5000, 0.25),
    ] {
        let tris = soup(&mut r, n);
        let params = BuildParams {
            traversal_cost: tc,
            ..BuildParams::default()
        };
        let (dp, greedy) = (
            bvh_with(&tris, params, false),
            bvh_with(&tris, params, true),
        );
        for b in [&dp, &greedy] {
            // Every triangle exactly once, each leaf at most `max_leaf` (8, the binary
            // build's too) triangles in one packet, and
            // lanes filled from 0.
            let mut ids: Vec<u32> = b
                .tris
                .iter()
                .flat_map(|p| p.prim.iter().copied().filter(|&i| i != u32::MAX))
                .collect();
            ids.sort_unstable();
            assert_eq!(ids, (0..n as u32).collect::<Vec<_>>(), "n = {n}");
            for node in &b.nodes {
                let used = node.child.iter().take_while(|&&c| c != 0).count();
                assert!(
                    used >= 2 || b.nodes.len() == 1,
                    "n = {n}: node with {used} children"
                );
                assert!(node.child[used..].iter().all(|&c| c == 0));
                for &c in &node.child[..used] {
                    if c & LEAF != 0 {
                        assert_eq!(leaf_range(c).len(), 1);
                    }
                }
            }
        }
        let (cd, cg) = (model_cost(&dp, 1.0), model_cost(&greedy, 1.0));
        assert!(
            cd <= cg * (1.0 + 1e-5),
            "n = {n}, tc = {tc}: SAH-optimal {cd} > greedy {cg}"
        );
    }
}

#[test]
fn branch_free_child_order_equals_a_stable_sort() {
    // Every mask, distances drawn from a few values so ties are common.
    let mut r = Pcg64::seed_from_u64(3);
    let child: [u32; WIDTH] = std::array::from_fn(|i| 100 + i as u32);
    for mask in 1u32..256 {
        for _ in 0..20 {
            let d: [f32; WIDTH] = std::array::from_fn(|_| r.gen_range(0..4) as f32 * 0.5);
            let mut want: Vec<(u32, f32)> = (0..WIDTH)
                .filter(|&i| mask >> i & 1 != 0)
                .map(|i| (child[i], d[i]))
                .collect();
            want.sort_by(|a, b| a.1.total_cmp(&b.1)); // stable: ties keep lane order
            let mut st = [(0u32, 0f32); WIDTH + 3];
            let k = place_children(mask, Scalar8(d), &child, &mut st, 3);
            let mut got = st[3..3 + k].to_vec();
            got.reverse(); // nearest on top
            assert_eq!(got, want, "mask {mask:08b}, d {d:?}");
        }
    }
}

#[test]
fn backends_and_streams_equal_the_scalar_reference() {
    let mut r = Pcg64::seed_from_u64(88);
    for n in [1usize, 6, 70, 3000] {
        let tris = soup(&mut r, n);
        for greedy in [false, true] {
            let b = bvh_with(&tris, BuildParams::default(), greedy);
            let rays: Vec<Ray32> = (0..2000)
                .map(|_| {
                    let o: [f32; 3] = std::array::from_fn(|_| r.gen_range(-2.0..2.0));
                    let t: [f32; 3] = std::array::from_fn(|_| r.gen_range(-0.8..0.8));
                    Ray32::new(o, std::array::from_fn(|a| t[a] - o[a]))
                })
                .collect();
            let mut st = Vec::new();
            let mut st2 = Vec::new();
            let want: Vec<Hit32> = rays
                .iter()
                .map(|x| b.intersect_with::<Scalar8>(x, &mut st))
                .collect();
            let want_occ: Vec<bool> = rays
                .iter()
                .map(|x| b.occluded_with::<Scalar8>(x, &mut st2))
                .collect();
            assert!(n < 70 || want.iter().any(|h| h.is_hit()));
            let mut out = vec![Hit32::MISS; rays.len()];
            let mut occ = vec![false; rays.len()];
            b.intersect_stream::<Scalar8>(&rays, &mut out);
            assert_eq!(out, want, "scalar-node stream, n = {n}");
            b.occluded_stream::<Scalar8>(&rays, &mut occ);
            assert_eq!(occ, want_occ, "scalar any-hit stream, n = {n}");
            // Every backend this CPU has (the others fall back, and are tested where run).
            for isa in Isa::ALL.into_iter().filter(|i| i.available()) {
                intersect8_isa(isa, &b, &rays, &mut out, &mut st);
                assert_eq!(out, want, "{isa:?} one-ray traversal, n = {n}");
                intersect8_stream_isa(isa, &b, &rays, &mut out);
                assert_eq!(out, want, "{isa:?} stream, n = {n}");
                occluded8_isa(isa, &b, &rays, &mut occ, &mut st2);
                assert_eq!(occ, want_occ, "{isa:?} any-hit, n = {n}");
                occluded8_stream_isa(isa, &b, &rays, &mut occ);
                assert_eq!(occ, want_occ, "{isa:?} any-hit stream, n = {n}");
                // Batches around the number of rays in flight: launch, retire and refill.
                for len in [
                    1,
                    IN_FLIGHT - 1,
                    IN_FLIGHT,
                    IN_FLIGHT + 1,
                    2 * IN_FLIGHT + 3,
                ] {
                    intersect8_stream_isa(isa, &b, &rays[..len], &mut out[..len]);
                    assert_eq!(out[..len], want[..len], "{isa:?} stream of {len}, n = {n}");
                    occluded8_stream_isa(isa, &b, &rays[..len], &mut occ[..len]);
                    assert_eq!(
                        occ[..len],
                        want_occ[..len],
                        "{isa:?} any-hit stream of {len}, n = {n}"
                    );
                }
            }
        }
    }
}
