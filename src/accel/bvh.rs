//! A bounding-volume hierarchy over exact shapes: a [`BoxTree`] of
//! single-precision boxes for culling, double-precision intersections on
//! the shapes themselves. Instances and meshes are shapes too: their
//! intersection walks the hierarchy of the instanced octree or the mesh and
//! brings back a [`VolumeHit`] with what shades the hit.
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
//! As `rayreject()`: a candidate surface closer than the best by more than
//! FTINY replaces it; one within FTINY of the best replaces it only if
//! `prefer` says so (material / transparency / front-side / modifier order,
//! decided by the caller from the shading objects and the sides hit);
//! farther ones are ignored. An instance or mesh replaces the best only when
//! strictly closer (`o_instance`, `o_mesh` make no such comparison).

use super::boxtree::{BoxTree, Visit};
use crate::geometry::volume::VolumeHit;
use crate::geometry::Shape;
use crate::scene::ObjIndex;
use crate::{FTINY, Vec3};

/// The nearest surface along a ray.
#[derive(Clone, Debug, PartialEq)]
pub struct Hit {
    /// The object of this hierarchy that was hit (for an instance or mesh,
    /// the volume itself: Radiance's `robj`).
    pub obj: ObjIndex,
    pub t: f64,
    /// What an instance or mesh hit brings back.
    pub volume: Option<VolumeHit>,
}

impl Hit {
    /// The object whose modifiers shade the hit (Radiance's `ro`).
    pub fn shading(&self) -> ObjIndex {
        self.volume.as_ref().map_or(self.obj, |v| v.shading)
    }
}

/// The caller's rules for a search, passed down into instances.
pub struct HitRules<'a> {
    /// True: ignore this object. (Not how antimatter's clip sets work:
    /// Radiance hits a clipped surface and continues the ray from it,
    /// which the crossing counts, traces and `FTINY` gaps depend on; see
    /// `Tracer::raycont`.)
    pub skip: &'a dyn Fn(ObjIndex) -> bool,
    /// Coincident hits: should the candidate (shading object, −D·N)
    /// replace the best (shading object, −D·N)?
    pub prefer: &'a dyn Fn(ObjIndex, f64, ObjIndex, f64) -> bool,
}

/// Rules that skip nothing and never prefer a coincident candidate.
pub const PLAIN: HitRules<'static> = HitRules { skip: &|_| false, prefer: &|_, _, _, _| false };

/// A BVH over shapes, each tagged with its scene object index.
pub struct Bvh {
    /// Shapes in the tree's primitive order.
    shapes: Vec<Shape>,
    /// Their scene objects (32 bits: a scene of 4 billion objects would
    /// not fit in memory anyway).
    objs: Vec<u32>,
    /// Object index -> position in `shapes` (`u32::MAX`: none).
    slot: Vec<u32>,
    tree: BoxTree,
}

/// Shapes with their scene objects, as two lists (the renderer's million
/// triangles are not held twice when the tree reorders them).
#[derive(Default)]
pub struct ShapeList {
    pub objs: Vec<ObjIndex>,
    pub shapes: Vec<Shape>,
}

impl ShapeList {
    pub fn with_capacity(n: usize) -> ShapeList {
        ShapeList { objs: Vec::with_capacity(n), shapes: Vec::with_capacity(n) }
    }

    pub fn push(&mut self, obj: ObjIndex, shape: Shape) {
        self.objs.push(obj);
        self.shapes.push(shape);
    }

    pub fn len(&self) -> usize {
        self.shapes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.shapes.is_empty()
    }
}

impl Bvh {
    /// Build over shapes, each tagged with its scene object index.
    pub fn build(shapes: Vec<(ObjIndex, Shape)>) -> Bvh {
        let (objs, shapes) = shapes.into_iter().unzip();
        Bvh::from_list(ShapeList { objs, shapes })
    }

    /// Build over a shape list, reordering it in place.
    pub fn from_list(list: ShapeList) -> Bvh {
        let ShapeList { objs, mut shapes } = list;
        let slot_len = objs.iter().map(|o| o + 1).max().unwrap_or(0);
        let (tree, order) = BoxTree::build(shapes.len(), |i| shapes[i].bounds());
        let mut objs: Vec<u32> = objs.into_iter().map(|o| o as u32).collect();
        // Put the shapes in tree order in place: each primitive appears
        // once (the builder does no spatial splits), so `order` is a
        // permutation, applied cycle by cycle.
        let mut done = vec![false; order.len()];
        for start in 0..order.len() {
            let mut pos = start;
            while !done[pos] {
                done[pos] = true;
                let from = order[pos] as usize;
                if from == start {
                    break;
                }
                shapes.swap(pos, from);
                objs.swap(pos, from);
                pos = from;
            }
        }
        let mut slot = vec![u32::MAX; slot_len];
        for (pos, &o) in objs.iter().enumerate() {
            slot[o as usize] = pos as u32;
        }
        Bvh { shapes, objs, slot, tree }
    }

    /// The shape of a scene object, if it is in the tree.
    pub fn shape(&self, obj: ObjIndex) -> Option<&Shape> {
        let s = *self.slot.get(obj)?;
        self.shapes.get(s as usize)
    }

    /// The union of the shapes' bounds (exact, double precision).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.tree.bounds()
    }

    pub fn len(&self) -> usize {
        self.shapes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.shapes.is_empty()
    }

    /// Approximate heap bytes held (tree nodes, index maps and shapes; not
    /// the instanced octrees and meshes, which are shared).
    pub fn memory_bytes(&self) -> usize {
        let shapes: usize = self.shapes.iter().map(Shape::heap_bytes).sum();
        self.tree.memory_bytes()
            + shapes
            + self.shapes.capacity() * size_of::<Shape>()
            + self.objs.capacity() * size_of::<u32>()
            + self.slot.capacity() * 4
    }

    /// Closest hit with `t` in (FTINY, tmax) along the unit direction `dir`.
    pub fn closest_hit(&self, org: Vec3, dir: Vec3, tmax: f64, rules: &HitRules) -> Option<Hit> {
        self.closest_hit_or_stop(org, dir, tmax, rules, |_, _| false).0
    }

    /// As [`closest_hit`](Self::closest_hit), but the search ends at the
    /// first hit for which `stop(shading object, t)` is true, which is then
    /// returned with `true` (it need not be the closest). Shadow rays use it
    /// to quit at the first surface that certainly blocks them.
    pub fn closest_hit_or_stop<Q: Fn(ObjIndex, f64) -> bool>(
        &self,
        org: Vec3,
        dir: Vec3,
        tmax: f64,
        rules: &HitRules,
        stop: Q,
    ) -> (Option<Hit>, bool) {
        let mut best: Option<Hit> = None;
        let mut stopped = false;
        // −D·N of a surface of this tree hit at distance t.
        let rod = |pos: usize, t: f64| -dir.dot(self.shapes[pos].normal_at(org + dir * t));
        let mut best_pos = usize::MAX;
        self.tree.traverse(org, dir, tmax, |pos| {
            let obj = self.objs[pos] as ObjIndex;
            if (rules.skip)(obj) {
                return Visit::Keep;
            }
            let shape = &self.shapes[pos];
            if shape.is_volume() {
                let limit = best.as_ref().map_or(tmax, |b| b.t.min(tmax));
                let Some(v) = shape.intersect_volume(org, dir, limit, rules) else { return Visit::Keep };
                let t = v.t;
                if stop(v.shading, t) {
                    best = Some(Hit { obj, t, volume: Some(v) });
                    stopped = true;
                    return Visit::Stop;
                }
                best = Some(Hit { obj, t, volume: Some(v) });
                best_pos = pos;
                return Visit::Limit(t + FTINY);
            }
            let limit = match &best {
                Some(b) => (b.t + FTINY).min(tmax),
                None => tmax,
            };
            let Some(t) = shape.intersect(org, dir, limit) else { return Visit::Keep };
            if stop(obj, t) {
                best = Some(Hit { obj, t, volume: None });
                stopped = true;
                return Visit::Stop;
            }
            let take = match &best {
                None => true,
                Some(b) if t < b.t - FTINY => true,
                Some(b) if obj == b.obj => false,
                Some(b) => {
                    let best_rod = match &b.volume {
                        Some(v) => v.rod,
                        None => rod(best_pos, b.t),
                    };
                    (rules.prefer)(obj, rod(pos, t), b.shading(), best_rod)
                }
            };
            if !take {
                return Visit::Keep;
            }
            best = Some(Hit { obj, t, volume: None });
            best_pos = pos;
            Visit::Limit(t + FTINY)
        });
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
                if best.as_ref().is_none_or(|b| t < b.t - FTINY || (t <= b.t + FTINY && *o > b.obj)) {
                    best = Some(Hit { obj: *o, t, volume: None });
                }
            }
        }
        best
    }

    #[test]
    fn empty_and_single() {
        let e = Bvh::build(vec![]);
        assert!(e.closest_hit(Vec3::ZERO, Vec3::Z, 1e10, &PLAIN).is_none());
        let b = Bvh::build(vec![(7, shape(ObjType::Sphere, &[0., 0., 0., 1.]))]);
        let h = b.closest_hit(Vec3::new(0., 0., -5.), Vec3::Z, 1e10, &PLAIN).unwrap();
        assert_eq!((h.obj, h.t), (7, 4.0));
        assert!(b.shape(7).is_some());
        assert!(b.shape(6).is_none());
        assert!(b.shape(100).is_none());
        assert!(b.closest_hit(Vec3::new(0., 0., -5.), Vec3::Z, 3.0, &PLAIN).is_none());
        assert!(b.closest_hit(Vec3::new(0., 0., -5.), Vec3::Z, 1e10, &HitRules { skip: &|o| o == 7, prefer: &|_, _, _, _| false }).is_none());
    }

    #[test]
    fn matches_brute_force_on_random_scene() {
        let mut rnd = crate::geometry::testutil::uniform_sequence(12345);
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
            let got = bvh.closest_hit(org, dir, f64::INFINITY, &HitRules { skip: &|_| false, prefer: &|a, _, b, _| a > b });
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
        let h = bvh.closest_hit(org, dir, f64::INFINITY, &PLAIN).unwrap();
        assert_eq!(h.obj, 1);
        // Leaving surface 0 upward: surface 1 is 3e-6 away (> FTINY), found.
        let h = bvh.closest_hit(target, Vec3::Z, f64::INFINITY, &PLAIN).unwrap();
        assert_eq!(h.obj, 1);
        assert!((h.t - 3e-6).abs() < 1e-12);
        // Leaving surface 1 downward finds surface 0.
        let h = bvh.closest_hit(target + Vec3::Z * 3e-6, -Vec3::Z, f64::INFINITY, &PLAIN);
        assert_eq!(h.map(|h| h.obj), Some(0));
    }

    #[test]
    fn coincident_hits_use_prefer() {
        let shapes = vec![(3, quad(0., 0., 0., 1.)), (5, quad(0., 0., 5e-7, 1.)), (9, quad(0., 0., 1., 1.))];
        let bvh = Bvh::build(shapes);
        let org = Vec3::new(0.5, 0.5, -1.0);
        let pick = |pref: &dyn Fn(usize, f64, usize, f64) -> bool| {
            bvh.closest_hit(org, Vec3::Z, 1e10, &HitRules { skip: &|_| false, prefer: pref }).unwrap().obj
        };
        assert_eq!(pick(&|a, _, b, _| a > b), 5);
        assert_eq!(pick(&|a, _, b, _| a < b), 3);
        // Skipping the coincident pair leaves the far quad.
        let h = bvh.closest_hit(org, Vec3::Z, 1e10, &HitRules { skip: &|o| o != 9, prefer: &|_, _, _, _| false }).unwrap();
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
                        let h = bvh.closest_hit(org, -Vec3::Z, 1e10, &PLAIN).unwrap();
                        assert_eq!(h.obj, i);
                    }
                });
            }
        });
    }
}
