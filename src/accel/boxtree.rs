//! The culling half of a BVH: obvhs's compressed wide BVH over
//! single-precision boxes of any primitives, walked along a double-precision
//! ray. What the primitives are (shapes, mesh triangles) and how they are
//! intersected is the caller's: [`BoxTree::traverse`] hands it each
//! primitive whose box the ray reaches, in tree order.
//!
//! # Robustness
//! The f32 boxes must never lose a hit the f64 primitives would report. So:
//! * boxes are built in coordinates centred on the scene, enlarged by a
//!   margin `m = 1e-5·(R + BACK)` (R: the scene's half extent) and rounded
//!   outward to f32, which covers the f32 rounding of the ray (≈ 1e-7·R) many
//!   times over;
//! * the ray is first clipped in f64 to the scene box (so its f32 origin is
//!   near the scene however far away it starts) and then backed up by
//!   `BACK`, because obvhs's node test ignores boxes left before t = 1e-4;
//! * the f32 culling distance is the f64 limit widened by a relative 1e-6
//!   and the margin.

use obvhs::aabb::Aabb;
use obvhs::bvh2::Bvh2;
use obvhs::bvh2::reinsertion::ReinsertionOptimizer;
use obvhs::cwbvh::CwBvh;
use obvhs::cwbvh::bvh2_to_cwbvh::bvh2_to_cwbvh;
use obvhs::ploc::{PlocBuilder, PlocSearchDistance, SortPrecision};
use obvhs::ray::{Ray, RayHit};

use crate::{FTINY, Vec3};

/// How far the f32 ray starts before its (clipped) f64 origin: more than
/// obvhs's node-test epsilon of 1e-4.
const BACK: f64 = 2e-4;

/// obvhs's wide-BVH traversal keeps a fixed stack of 32 node groups; deeper
/// trees (pathological inputs only) use the binary BVH instead.
const MAX_WIDE_DEPTH: usize = 30;

enum Tree {
    Empty,
    Wide(CwBvh),
    Binary(Bvh2),
}

/// What a primitive's test tells the walk.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Visit {
    /// Nothing new: go on with the same limit.
    Keep,
    /// A hit: boxes beyond this distance need not be visited.
    Limit(f64),
    /// The search is over.
    Stop,
}

/// Leaves of big trees are runs of primitives neighbouring in Morton order,
/// not single ones: the builder's working memory (some 250 bytes a leaf
/// through the wide-tree conversion) would otherwise be the peak memory of
/// scenes of millions of surfaces. Runs of 4 above 250k primitives, of 8
/// above 500k (a 1M-triangle scene: 39 MB of builder instead of 78, for
/// some 30% more exact tests a ray).
fn leaf_run(n: usize) -> usize {
    match n {
        0..=250_000 => 1,
        250_001..=500_000 => 4,
        _ => 8,
    }
}

/// Boxes of primitives in a wide BVH, with the frame their f32 copies use.
pub struct BoxTree {
    tree: Tree,
    /// Grouped leaves: leaf `k` holds the primitives at positions
    /// `starts[k]..starts[k + 1]` (empty: one primitive per leaf).
    starts: Vec<u32>,
    lo: Vec3,
    hi: Vec3,
    center: Vec3,
    margin: f64,
}

fn down(x: f64) -> f32 {
    let f = x as f32;
    if f as f64 > x { f.next_down() } else { f }
}

fn up(x: f64) -> f32 {
    let f = x as f32;
    if (f as f64) < x { f.next_up() } else { f }
}

/// To f32, with -0 made +0: obvhs picks a box's near side by `d < 0` but
/// inverts -0 to a negative number, which would reject every box.
fn to_f32(v: Vec3) -> glam::Vec3A {
    glam::Vec3A::new(v.x as f32 + 0.0, v.y as f32 + 0.0, v.z as f32 + 0.0)
}

/// Primitives in Morton order of their centres in the box (lo, hi), 21
/// bits an axis.
fn morton_order(n: usize, bound: &impl Fn(usize) -> (Vec3, Vec3), lo: Vec3, hi: Vec3) -> Vec<u32> {
    let scale = (hi - lo).max(Vec3::splat(1e-300));
    let spread = |mut x: u64| {
        x &= 0x1f_ffff;
        x = (x | x << 32) & 0x1f_0000_0000_ffff;
        x = (x | x << 16) & 0x1f_0000_ff00_00ff;
        x = (x | x << 8) & 0x100f_00f0_0f00_f00f;
        x = (x | x << 4) & 0x10c3_0c30_c30c_30c3;
        (x | x << 2) & 0x1249_2492_4924_9249
    };
    let mut keys: Vec<(u64, u32)> = (0..n)
        .map(|i| {
            let (a, b) = bound(i);
            let c = ((a + b) * 0.5 - lo) / scale;
            let q = |v: f64| (v.clamp(0.0, 1.0) * 2097151.0) as u64;
            (spread(q(c.x)) | spread(q(c.y)) << 1 | spread(q(c.z)) << 2, i as u32)
        })
        .collect();
    keys.sort_unstable();
    keys.into_iter().map(|(_, i)| i).collect()
}

/// Depth of a wide BVH, walked without recursion.
fn wide_depth(bvh: &CwBvh) -> usize {
    if bvh.nodes.is_empty() {
        return 0;
    }
    let mut max = 0;
    let mut stack = vec![(0u32, 1usize)];
    while let Some((i, d)) = stack.pop() {
        max = max.max(d);
        let node = &bvh.nodes[i as usize];
        for k in 0..node.imask.count_ones() {
            stack.push((node.child_base_idx + k, d + 1));
        }
    }
    max
}

impl BoxTree {
    /// Build over `n` primitives with bounds (min, max) `bound(i)`; also
    /// returns the primitives' order in the tree (position → index), in
    /// which the caller stores them: [`traverse`](Self::traverse) reports
    /// positions. (Bounds are asked for twice rather than held: a million
    /// of them are 48 MB.)
    pub fn build(n: usize, bound: impl Fn(usize) -> (Vec3, Vec3)) -> (BoxTree, Vec<u32>) {
        Self::build_grouped(n, bound, leaf_run(n))
    }

    /// [`build`](Self::build) with leaves of `group` primitives (runs
    /// neighbouring in Morton order when more than 1).
    pub fn build_grouped(n: usize, bound: impl Fn(usize) -> (Vec3, Vec3), group: usize) -> (BoxTree, Vec<u32>) {
        if n == 0 {
            let empty = BoxTree {
                tree: Tree::Empty,
                starts: vec![],
                lo: Vec3::ZERO,
                hi: Vec3::ZERO,
                center: Vec3::ZERO,
                margin: 0.0,
            };
            return (empty, vec![]);
        }
        let (lo, hi) = (0..n).map(&bound).fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), (a, b)| (lo.min(a), hi.max(b)));
        let center = (lo + hi) * 0.5;
        let half = ((hi - lo) * 0.5).max_element();
        let margin = 1e-5 * (half + BACK);
        let aabb_of = |i: usize| {
            let (a, b) = bound(i);
            let (a, b) = (a - center - margin, b - center + margin);
            Aabb::new(
                glam::Vec3A::new(down(a.x), down(a.y), down(a.z)),
                glam::Vec3A::new(up(b.x), up(b.y), up(b.z)),
            )
        };
        // The leaves: single primitives, or runs of `group` in Morton order
        // of their centres (`members`, run k at k·group..).
        let members: Vec<u32> = if group > 1 { morton_order(n, &bound, lo, hi) } else { vec![] };
        let leaves = if group > 1 { n.div_ceil(group) } else { n };
        let aabbs: Vec<Aabb> = if group > 1 {
            (0..leaves)
                .map(|k| {
                    let run = &members[k * group..((k + 1) * group).min(n)];
                    run.iter().skip(1).fold(aabb_of(run[0] as usize), |b, &i| b.union(&aabb_of(i as usize)))
                })
                .collect()
        } else {
            (0..n).map(aabb_of).collect()
        };
        let n = leaves;
        let mut bvh2 = PlocBuilder::with_capacity(n).build(
            PlocSearchDistance::Medium,
            &aabbs,
            (0..n as u32).collect(),
            SortPrecision::U64,
            3,
        );
        drop(aabbs);
        ReinsertionOptimizer::default().run(&mut bvh2, 0.05, None);
        // One primitive per leaf: fewer exact tests than 3 (5% fewer
        // instructions at -ab 2 on the room, 0.7% on the office).
        let wide = bvh2_to_cwbvh(&bvh2, 1, true, false);
        let (order, tree) = if wide_depth(&wide) <= MAX_WIDE_DEPTH {
            let mut wide = wide;
            let order = std::mem::take(&mut wide.primitive_indices);
            // The walk reports leaf positions; the map back to input order
            // is the caller's (it stores the primitives in this order).
            wide.nodes.shrink_to_fit();
            (order, Tree::Wide(wide))
        } else {
            let order = std::mem::take(&mut bvh2.primitive_indices);
            (order, Tree::Binary(bvh2))
        };
        if group == 1 {
            return (BoxTree { tree, starts: vec![], lo, hi, center, margin }, order);
        }
        // Leaf k of the tree is run order[k]: its members, in that order.
        let total = members.len();
        let mut starts = Vec::with_capacity(order.len() + 1);
        let mut prims = Vec::with_capacity(total);
        for &run in &order {
            starts.push(prims.len() as u32);
            let r = run as usize;
            prims.extend_from_slice(&members[r * group..((r + 1) * group).min(total)]);
        }
        starts.push(prims.len() as u32);
        (BoxTree { tree, starts, lo, hi, center, margin }, prims)
    }

    /// The union of the primitives' bounds (exact, double precision).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        (self.lo, self.hi)
    }

    pub fn is_empty(&self) -> bool {
        matches!(self.tree, Tree::Empty)
    }

    /// The wide tree, when the tree is one.
    #[cfg(test)]
    pub(crate) fn wide(&self) -> Option<&CwBvh> {
        match &self.tree {
            Tree::Wide(w) => Some(w),
            _ => None,
        }
    }

    /// Approximate heap bytes held by the tree.
    pub fn memory_bytes(&self) -> usize {
        let tree = match &self.tree {
            Tree::Empty => 0,
            Tree::Wide(w) => {
                w.nodes.capacity() * size_of::<obvhs::cwbvh::node::CwBvhNode>() + w.primitive_indices.capacity() * 4
            }
            Tree::Binary(b) => {
                b.nodes.capacity() * size_of::<obvhs::bvh2::node::Bvh2Node>() + b.primitive_indices.capacity() * 4
            }
        };
        tree + self.starts.capacity() * 4
    }

    /// Walk the boxes the ray from `org` along the unit `dir` reaches
    /// before `tmax`, calling `test(position)` for each primitive in them;
    /// a [`Visit::Limit`] shortens the walk, [`Visit::Stop`] ends it.
    #[inline]
    pub fn traverse(&self, org: Vec3, dir: Vec3, tmax: f64, mut test: impl FnMut(usize) -> Visit) {
        if matches!(self.tree, Tree::Empty) || !(tmax > FTINY) {
            return;
        }
        // Clip to the scene box, enlarged beyond the boxes' margin, in f64.
        let pad = 2.0 * self.margin;
        let (lo, hi) = (self.lo - pad, self.hi + pad);
        let (mut tn, mut tf) = (f64::NEG_INFINITY, f64::INFINITY);
        for i in 0..3 {
            if dir[i] != 0.0 {
                let (a, b) = ((lo[i] - org[i]) / dir[i], (hi[i] - org[i]) / dir[i]);
                tn = tn.max(a.min(b));
                tf = tf.min(a.max(b));
            } else if org[i] < lo[i] || org[i] > hi[i] {
                return;
            }
        }
        if tf < tn || tf <= FTINY || tn >= tmax {
            return;
        }
        let ts = tn.max(0.0) - BACK - pad;
        let local_org = org + dir * ts - self.center;
        let cull = |limit: f64| up((limit - ts) * (1.0 + 1e-6) + self.margin);
        let ray = Ray::new(to_f32(local_org), to_f32(dir), 0.0, cull(tmax.min(tf)));
        let mut stopped = false;
        let mut visit = |_: &Ray, id: usize| -> f32 {
            if stopped {
                return -1.0; // below the ray's range: every node is culled
            }
            let members = match self.starts.get(id..id + 2) {
                Some(&[a, b]) => a as usize..b as usize,
                _ => id..id + 1,
            };
            // obvhs keeps the smallest limit a leaf returns.
            let mut limit = f32::INFINITY;
            for pos in members {
                match test(pos) {
                    Visit::Keep => {}
                    Visit::Limit(t) => limit = limit.min(cull(t.min(tmax))),
                    Visit::Stop => {
                        stopped = true;
                        return -1.0;
                    }
                }
            }
            limit
        };
        match &self.tree {
            Tree::Empty => {}
            Tree::Wide(w) => super::wide_walk::ray_traverse(w, ray, &mut visit),
            Tree::Binary(b) => {
                b.ray_traverse(ray, &mut RayHit::none(), &mut visit);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Grouped leaves find what single ones find: every primitive whose box
    /// the ray crosses is offered to the test, once.
    #[test]
    fn grouped_leaves_offer_every_crossed_primitive() {
        let mut rnd = crate::geometry::testutil::uniform_sequence(99);
        let boxes: Vec<(Vec3, Vec3)> = (0..3001)
            .map(|_| {
                let c = Vec3::new(rnd(), rnd(), rnd()) * 10.0;
                let h = Vec3::new(rnd(), rnd(), rnd()) * 0.3 + 0.01;
                (c - h, c + h)
            })
            .collect();
        let (tree, order) = BoxTree::build_grouped(boxes.len(), |i| boxes[i], 4);
        let mut seen = order.clone();
        seen.sort_unstable();
        assert_eq!(seen, (0..boxes.len() as u32).collect::<Vec<_>>(), "order is not a permutation");
        for _ in 0..500 {
            let org = Vec3::new(rnd(), rnd(), rnd()) * 14.0 - 2.0;
            let dir = (Vec3::new(rnd(), rnd(), rnd()) - 0.5).normalize();
            let crosses = |(lo, hi): (Vec3, Vec3)| {
                let (mut tn, mut tf) = (0.0f64, 1e30f64);
                for i in 0..3 {
                    let (a, b) = ((lo[i] - org[i]) / dir[i], (hi[i] - org[i]) / dir[i]);
                    tn = tn.max(a.min(b));
                    tf = tf.min(a.max(b));
                }
                tn <= tf
            };
            let mut offered = vec![0u32; boxes.len()];
            tree.traverse(org, dir, 1e30, |pos| {
                offered[order[pos] as usize] += 1;
                Visit::Keep
            });
            for (i, b) in boxes.iter().enumerate() {
                assert!(offered[i] <= 1, "offered twice");
                if crosses(*b) {
                    assert_eq!(offered[i], 1, "a crossed box was not offered");
                }
            }
        }
    }
}
