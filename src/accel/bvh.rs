//! A bounding-volume hierarchy over exact shapes: obvhs's compressed wide
//! BVH (single-precision boxes) for culling, double-precision intersections
//! on the shapes themselves.
//!
//! # Robustness
//! The f32 boxes must never lose a hit the f64 shapes would report. So:
//! * boxes are built in coordinates centred on the scene, enlarged by a
//!   margin `m = 1e-5·(R + BACK)` (R: the scene's half extent) and rounded
//!   outward to f32, which covers the f32 rounding of the ray (≈ 1e-7·R) many
//!   times over;
//! * the ray is first clipped in f64 to the scene box (so its f32 origin is
//!   near the scene however far away it starts) and then backed up by
//!   `BACK`, because obvhs's node test ignores boxes left before t = 1e-4;
//! * the f32 culling distance is the f64 limit widened by a relative 1e-6
//!   and the margin.
//!
//! # Self-intersection (Radiance's rule)
//! Radiance does not exclude the object a ray leaves: `rayorigin()` starts a
//! secondary ray exactly at the parent's hit point and every intersection
//! routine rejects distances `t <= FTINY` (`rayreject()` in raytrace.c). A
//! ray leaving a plane therefore never re-hits it, and one leaving a curved
//! surface sees only the surface's other root (e.g. the far side of a sphere
//! from inside). `closest_hit` applies exactly this rule and nothing more, so
//! secondary rays behave as Radiance's do.
//!
//! # Coincident hits
//! As `rayreject()`: a candidate closer than the best by more than FTINY
//! replaces it; one within FTINY of the best replaces it only if
//! `prefer(candidate, best)` (material / transparency / front-side /
//! modifier order, decided by the caller); farther ones are ignored.

use obvhs::aabb::Aabb;
use obvhs::bvh2::Bvh2;
use obvhs::bvh2::reinsertion::ReinsertionOptimizer;
use obvhs::cwbvh::CwBvh;
use obvhs::cwbvh::bvh2_to_cwbvh::bvh2_to_cwbvh;
use obvhs::ploc::{PlocBuilder, PlocSearchDistance, SortPrecision};
use obvhs::ray::{Ray, RayHit};

use crate::geometry::Shape;
use crate::scene::ObjIndex;
use crate::{FTINY, Vec3};

/// The nearest surface along a ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub obj: ObjIndex,
    pub t: f64,
}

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

/// A BVH over shapes, each tagged with its scene object index.
pub struct Bvh {
    /// Shapes in the tree's primitive order.
    shapes: Vec<Shape>,
    objs: Vec<ObjIndex>,
    /// Object index -> position in `shapes` (`u32::MAX`: none).
    slot: Vec<u32>,
    tree: Tree,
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

impl Bvh {
    /// Build over shapes, each tagged with its scene object index.
    pub fn build(shapes: Vec<(ObjIndex, Shape)>) -> Bvh {
        let bounds: Vec<(Vec3, Vec3)> = shapes.iter().map(|(_, s)| s.bounds()).collect();
        let (lo, hi) = bounds
            .iter()
            .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), (a, b)| (lo.min(*a), hi.max(*b)));
        let slot_len = shapes.iter().map(|(o, _)| o + 1).max().unwrap_or(0);
        if shapes.is_empty() {
            return Bvh {
                shapes: vec![],
                objs: vec![],
                slot: vec![],
                tree: Tree::Empty,
                lo: Vec3::ZERO,
                hi: Vec3::ZERO,
                center: Vec3::ZERO,
                margin: 0.0,
            };
        }
        let center = (lo + hi) * 0.5;
        let half = ((hi - lo) * 0.5).max_element();
        let margin = 1e-5 * (half + BACK);
        let aabbs: Vec<Aabb> = bounds
            .iter()
            .map(|(a, b)| {
                let (a, b) = (*a - center - margin, *b - center + margin);
                Aabb::new(
                    glam::Vec3A::new(down(a.x), down(a.y), down(a.z)),
                    glam::Vec3A::new(up(b.x), up(b.y), up(b.z)),
                )
            })
            .collect();
        let n = aabbs.len();
        let mut bvh2 = PlocBuilder::with_capacity(n).build(
            PlocSearchDistance::Medium,
            &aabbs,
            (0..n as u32).collect(),
            SortPrecision::U64,
            3,
        );
        ReinsertionOptimizer::default().run(&mut bvh2, 0.05, None);
        // One primitive per leaf: fewer exact tests than 3 (5% fewer
        // instructions at -ab 2 on the room, 0.7% on the office).
        let wide = bvh2_to_cwbvh(&bvh2, 1, true, false);
        let (order, tree) = if wide_depth(&wide) <= MAX_WIDE_DEPTH {
            (wide.primitive_indices.clone(), Tree::Wide(wide))
        } else {
            (bvh2.primitive_indices.clone(), Tree::Binary(bvh2))
        };
        let mut taken: Vec<Option<(ObjIndex, Shape)>> = shapes.into_iter().map(Some).collect();
        let mut ordered = Vec::with_capacity(n);
        let mut objs = Vec::with_capacity(n);
        let mut slot = vec![u32::MAX; slot_len];
        for (pos, &i) in order.iter().enumerate() {
            // Each primitive appears once: the builder does no spatial splits.
            if let Some((obj, shape)) = taken[i as usize].take() {
                slot[obj] = pos as u32;
                objs.push(obj);
                ordered.push(shape);
            }
        }
        Bvh { shapes: ordered, objs, slot, tree, lo, hi, center, margin }
    }

    /// The shape of a scene object, if it is in the tree.
    pub fn shape(&self, obj: ObjIndex) -> Option<&Shape> {
        let s = *self.slot.get(obj)?;
        self.shapes.get(s as usize)
    }

    /// The union of the shapes' bounds (exact, double precision).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        (self.lo, self.hi)
    }

    pub fn len(&self) -> usize {
        self.shapes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.shapes.is_empty()
    }

    /// Approximate heap bytes held (tree nodes, index maps and shapes).
    pub fn memory_bytes(&self) -> usize {
        let tree = match &self.tree {
            Tree::Empty => 0,
            Tree::Wide(w) => {
                w.nodes.capacity() * size_of::<obvhs::cwbvh::node::CwBvhNode>()
                    + w.primitive_indices.capacity() * 4
            }
            Tree::Binary(b) => {
                b.nodes.capacity() * size_of::<obvhs::bvh2::node::Bvh2Node>() + b.primitive_indices.capacity() * 4
            }
        };
        let shapes: usize = self
            .shapes
            .iter()
            .map(|s| match s {
                Shape::Polygon(p) => p.vertices.capacity() * size_of::<Vec3>() + p.vertices.len() * size_of::<[f64; 2]>(),
                _ => 0,
            })
            .sum();
        tree + shapes
            + self.shapes.capacity() * size_of::<Shape>()
            + self.objs.capacity() * size_of::<ObjIndex>()
            + self.slot.capacity() * 4
    }

    /// Closest hit with `t` in (FTINY, tmax) along the unit direction `dir`.
    /// `skip(obj)` true ignores that object (antimatter clip sets).
    /// Coincident hits (|t − best.t| ≤ FTINY): the candidate replaces the
    /// current best iff `prefer(candidate, best)`.
    pub fn closest_hit<S: Fn(ObjIndex) -> bool, P: Fn(ObjIndex, ObjIndex) -> bool>(
        &self,
        org: Vec3,
        dir: Vec3,
        tmax: f64,
        skip: S,
        prefer: P,
    ) -> Option<Hit> {
        self.closest_hit_or_stop(org, dir, tmax, skip, prefer, |_, _| false).0
    }

    /// As [`closest_hit`](Self::closest_hit), but the search ends at the
    /// first hit for which `stop(obj, t)` is true, which is then returned
    /// with `true` (it need not be the closest). Shadow rays use it to quit
    /// at the first surface that certainly blocks them.
    pub fn closest_hit_or_stop<
        S: Fn(ObjIndex) -> bool,
        P: Fn(ObjIndex, ObjIndex) -> bool,
        Q: Fn(ObjIndex, f64) -> bool,
    >(
        &self,
        org: Vec3,
        dir: Vec3,
        tmax: f64,
        skip: S,
        prefer: P,
        stop: Q,
    ) -> (Option<Hit>, bool) {
        if matches!(self.tree, Tree::Empty) || !(tmax > FTINY) {
            return (None, false);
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
                return (None, false);
            }
        }
        if tf < tn || tf <= FTINY || tn >= tmax {
            return (None, false);
        }
        let ts = tn.max(0.0) - BACK - pad;
        let local_org = org + dir * ts - self.center;
        let cull = |limit: f64| up((limit - ts) * (1.0 + 1e-6) + self.margin);
        let ray = Ray::new(to_f32(local_org), to_f32(dir), 0.0, cull(tmax.min(tf)));

        let mut best: Option<Hit> = None;
        let mut stopped = false;
        let mut test = |_: &Ray, id: usize| -> f32 {
            if stopped {
                return -1.0; // below the ray's range: every node is culled
            }
            let obj = self.objs[id];
            if skip(obj) {
                return f32::INFINITY;
            }
            let limit = match best {
                Some(b) => (b.t + FTINY).min(tmax),
                None => tmax,
            };
            let Some(t) = self.shapes[id].intersect(org, dir, limit) else {
                return f32::INFINITY;
            };
            if stop(obj, t) {
                best = Some(Hit { obj, t });
                stopped = true;
                return -1.0;
            }
            let take = match best {
                None => true,
                Some(b) => t < b.t - FTINY || (obj != b.obj && prefer(obj, b.obj)),
            };
            if !take {
                return f32::INFINITY;
            }
            best = Some(Hit { obj, t });
            cull((t + FTINY).min(tmax))
        };
        let mut rh = RayHit::none();
        match &self.tree {
            Tree::Empty => {}
            Tree::Wide(w) => {
                w.ray_traverse(ray, &mut rh, &mut test);
            }
            Tree::Binary(b) => {
                b.ray_traverse(ray, &mut rh, &mut test);
            }
        }
        (best, stopped)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::testutil::obj;
    use crate::scene::ObjType;

    fn shape(t: ObjType, a: &[f64]) -> Shape {
        Shape::from_object(&obj(t, "x", a)).unwrap().unwrap()
    }

    fn quad(x: f64, y: f64, z: f64, s: f64) -> Shape {
        shape(ObjType::Polygon, &[x, y, z, x + s, y, z, x + s, y + s, z, x, y + s, z])
    }

    /// Brute-force closest hit with the same rules.
    fn brute(shapes: &[(ObjIndex, Shape)], org: Vec3, dir: Vec3) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        for (o, s) in shapes {
            if let Some(t) = s.intersect(org, dir, 1e30) {
                if best.is_none_or(|b| t < b.t - FTINY || (t <= b.t + FTINY && *o > b.obj)) {
                    best = Some(Hit { obj: *o, t });
                }
            }
        }
        best
    }

    #[test]
    fn empty_and_single() {
        let e = Bvh::build(vec![]);
        assert!(e.closest_hit(Vec3::ZERO, Vec3::Z, 1e10, |_| false, |_, _| false).is_none());
        let b = Bvh::build(vec![(7, shape(ObjType::Sphere, &[0., 0., 0., 1.]))]);
        let h = b.closest_hit(Vec3::new(0., 0., -5.), Vec3::Z, 1e10, |_| false, |_, _| false).unwrap();
        assert_eq!((h.obj, h.t), (7, 4.0));
        assert!(b.shape(7).is_some());
        assert!(b.shape(6).is_none());
        assert!(b.shape(100).is_none());
        assert!(b.closest_hit(Vec3::new(0., 0., -5.), Vec3::Z, 3.0, |_| false, |_, _| false).is_none());
        assert!(b.closest_hit(Vec3::new(0., 0., -5.), Vec3::Z, 1e10, |o| o == 7, |_, _| false).is_none());
    }

    #[test]
    fn matches_brute_force_on_random_scene() {
        let mut seed = 12345u64;
        let mut rnd = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut shapes = vec![];
        for i in 0..400 {
            let (x, y, z) = (rnd() * 10.0, rnd() * 10.0, rnd() * 10.0);
            let s = match i % 4 {
                0 => quad(x, y, z, 0.5 + rnd()),
                1 => shape(ObjType::Sphere, &[x, y, z, 0.1 + rnd() * 0.5]),
                2 => shape(ObjType::Cone, &[x, y, z, x + rnd(), y + rnd(), z + 1.0, 0.1, 0.4]),
                _ => shape(ObjType::Ring, &[x, y, z, rnd() - 0.5, rnd() - 0.5, 1.0, 0.1, 0.6]),
            };
            shapes.push((2 * i + 1, s));
        }
        let bvh = Bvh::build(shapes.clone());
        let mut hits = 0;
        for _ in 0..3000 {
            let org = Vec3::new(rnd() * 14.0 - 2.0, rnd() * 14.0 - 2.0, rnd() * 14.0 - 2.0);
            let dir = Vec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5).normalize();
            let want = brute(&shapes, org, dir);
            let got = bvh.closest_hit(org, dir, f64::INFINITY, |_| false, |a, b| a > b);
            assert_eq!(got, want, "org {org} dir {dir}");
            hits += usize::from(got.is_some());
        }
        assert!(hits > 500, "only {hits} hits");
    }

    #[test]
    fn far_origin_small_scene_and_tiny_gaps() {
        // A tiny scene seen from far away: the f32 ray must not lose it.
        let shapes = vec![(0, quad(1e-4, 1e-4, 0.0, 1e-5)), (1, quad(1e-4, 1e-4, 3e-6, 1e-5))];
        let bvh = Bvh::build(shapes);
        let target = Vec3::new(1.05e-4, 1.05e-4, 0.0);
        let org = target + Vec3::new(3e3, -2e3, 5e3);
        let dir = (target - org).normalize();
        let h = bvh.closest_hit(org, dir, f64::INFINITY, |_| false, |_, _| false).unwrap();
        assert_eq!(h.obj, 1);
        // Leaving surface 0 upward: surface 1 is 3e-6 away (> FTINY), found.
        let h = bvh.closest_hit(target, Vec3::Z, f64::INFINITY, |_| false, |_, _| false).unwrap();
        assert_eq!(h.obj, 1);
        assert!((h.t - 3e-6).abs() < 1e-12);
        // Leaving surface 1 downward finds surface 0.
        let h = bvh.closest_hit(target + Vec3::Z * 3e-6, -Vec3::Z, f64::INFINITY, |_| false, |_, _| false);
        assert_eq!(h.map(|h| h.obj), Some(0));
    }

    #[test]
    fn coincident_hits_use_prefer() {
        let shapes = vec![(3, quad(0., 0., 0., 1.)), (5, quad(0., 0., 5e-7, 1.)), (9, quad(0., 0., 1., 1.))];
        let bvh = Bvh::build(shapes);
        let org = Vec3::new(0.5, 0.5, -1.0);
        let pick = |pref: &dyn Fn(usize, usize) -> bool| {
            bvh.closest_hit(org, Vec3::Z, 1e10, |_| false, pref).unwrap().obj
        };
        assert_eq!(pick(&|a, b| a > b), 5);
        assert_eq!(pick(&|a, b| a < b), 3);
        // Skipping the coincident pair leaves the far quad.
        let h = bvh.closest_hit(org, Vec3::Z, 1e10, |o| o != 9, |_, _| false).unwrap();
        assert_eq!((h.obj, h.t), (9, 2.0));
    }

    #[test]
    fn concurrent_queries() {
        let shapes: Vec<_> = (0..1000).map(|i| (i, quad((i % 32) as f64, (i / 32) as f64, 0.0, 0.9))).collect();
        let bvh = Bvh::build(shapes);
        std::thread::scope(|s| {
            for k in 0..2 {
                let bvh = &bvh;
                s.spawn(move || {
                    for i in 0..1000usize {
                        let org = Vec3::new((i % 32) as f64 + 0.45, (i / 32) as f64 + 0.45, 1.0 + k as f64);
                        let h = bvh.closest_hit(org, -Vec3::Z, 1e10, |_| false, |_, _| false).unwrap();
                        assert_eq!(h.obj, i);
                    }
                });
            }
        });
    }
}
