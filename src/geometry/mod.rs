//! Surface geometry: Radiance's surface primitives as exact double-precision
//! shapes (scene-language.md §2.1, octree-file.md §6.4.3).
//!
//! Every shape follows the renderer's conventions:
//! * an intersection counts only at a distance `t > FTINY` (this is all the
//!   protection Radiance has against a ray re-hitting the surface it leaves:
//!   the originating object is *not* excluded, see [`crate::accel::bvh`]);
//! * normals are geometric and never flipped toward the ray.

pub mod cone;
pub mod polygon;
pub mod ring;
pub mod sphere;
pub mod triangle;
pub mod volume;

pub use cone::{Cone, ConeKind};
pub use polygon::Polygon;
pub use ring::Ring;
pub use sphere::Sphere;
pub use triangle::Triangle;
pub use volume::{InstanceShape, MeshShape, VolumeHit};

use crate::scene::{ObjType, Object};
use crate::{Error, FTINY, Result, Vec3};

/// One surface primitive, normalised the way Radiance normalises it, or a
/// volume (instance, mesh) that holds surfaces.
#[derive(Clone, Debug)]
pub enum Shape {
    Sphere(Sphere),
    Polygon(Polygon),
    /// A three-vertex polygon, held inline.
    Triangle(Triangle),
    /// Boxed: the largest shape, and rare beside polygons.
    Cone(Box<Cone>),
    Ring(Ring),
    Instance(Box<InstanceShape>),
    Mesh(Box<MeshShape>),
}

impl Shape {
    /// Build from a surface object (sphere, bubble, polygon, cone, cup,
    /// cylinder, tube, ring), applying Radiance's normalisation. `Ok(None)`
    /// for degenerate objects Radiance drops with a warning (zero-area polygon,
    /// zero radius, illegal radii, unknown orientation); `Err` for a wrong
    /// number of arguments or a type that is not a surface.
    pub fn from_object(obj: &Object) -> Result<Option<Shape>> {
        match obj.otype {
            ObjType::Sphere | ObjType::Bubble => Ok(Sphere::from_object(obj)?.map(Shape::Sphere)),
            ObjType::Polygon => Ok(Polygon::from_object(obj)?.map(|p| match Triangle::of(&p) {
                Some(t) => Shape::Triangle(t),
                None => Shape::Polygon(p),
            })),
            ObjType::Cone | ObjType::Cup | ObjType::Cylinder | ObjType::Tube => {
                Ok(Cone::from_object(obj)?.map(|c| Shape::Cone(Box::new(c))))
            }
            ObjType::Ring => Ok(Ring::from_object(obj)?.map(Shape::Ring)),
            _ => Err(obj.error("no surface geometry")),
        }
    }

    /// Nearest intersection distance `t` with `FTINY < t < tmax` along the
    /// unit direction `dir`, or `None`.
    pub fn intersect(&self, org: Vec3, dir: Vec3, tmax: f64) -> Option<f64> {
        match self {
            Shape::Sphere(s) => s.intersect(org, dir, tmax),
            Shape::Polygon(p) => p.intersect(org, dir, tmax),
            Shape::Triangle(t) => t.intersect(org, dir, tmax),
            Shape::Cone(c) => c.intersect(org, dir, tmax),
            Shape::Ring(r) => r.intersect(org, dir, tmax),
            Shape::Instance(_) | Shape::Mesh(_) => {
                self.intersect_volume(org, dir, tmax, &crate::accel::bvh::PLAIN).map(|v| v.t)
            }
        }
    }

    /// Is this an instance or a mesh?
    pub fn is_volume(&self) -> bool {
        matches!(self, Shape::Instance(_) | Shape::Mesh(_))
    }

    /// A volume's nearest hit strictly closer than `tmax`, with what shades
    /// it; None for surfaces and misses.
    pub fn intersect_volume(
        &self,
        org: Vec3,
        dir: Vec3,
        tmax: f64,
        rules: &crate::accel::bvh::HitRules,
    ) -> Option<VolumeHit> {
        match self {
            Shape::Instance(i) => i.intersect(org, dir, tmax, rules),
            Shape::Mesh(m) => m.intersect(org, dir, tmax),
            _ => None,
        }
    }

    /// Heap bytes held by the shape itself (not shared volume contents).
    pub fn heap_bytes(&self) -> usize {
        match self {
            Shape::Polygon(p) => p.vertices.len() * size_of::<Vec3>(),
            Shape::Cone(_) => size_of::<Cone>(),
            Shape::Instance(_) => size_of::<InstanceShape>(),
            Shape::Mesh(_) => size_of::<MeshShape>(),
            _ => 0,
        }
    }

    /// Unit geometric normal at a point on the surface (not flipped toward
    /// the ray): outward for sphere/cone/cylinder, inward for
    /// bubble/cup/tube, right-hand rule for polygons, the ring's normal.
    pub fn normal_at(&self, point: Vec3) -> Vec3 {
        match self {
            Shape::Sphere(s) => s.normal_at(point),
            Shape::Polygon(p) => p.normal,
            Shape::Triangle(t) => t.normal,
            Shape::Cone(c) => c.normal_at(point),
            Shape::Ring(r) => r.normal,
            // A volume has no normal of its own: its hits carry their
            // surface's (`VolumeHit::normal`).
            Shape::Instance(_) | Shape::Mesh(_) => Vec3::ZERO,
        }
    }

    /// Axis-aligned bounds (min, max), as oconv computes them (§6.3).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        match self {
            Shape::Sphere(s) => s.bounds(),
            Shape::Polygon(p) => p.bounds(),
            Shape::Triangle(t) => t.bounds(),
            Shape::Cone(c) => c.bounds(),
            Shape::Ring(r) => r.bounds(),
            Shape::Instance(i) => i.bounds(),
            Shape::Mesh(m) => m.bounds(),
        }
    }

    /// Flat shapes (polygon, ring): materials widen highlights on flat sources.
    pub fn is_flat(&self) -> bool {
        matches!(self, Shape::Polygon(_) | Shape::Triangle(_) | Shape::Ring(_))
    }
}

/// `bad # arguments for polygon "p"`, Radiance's fatal message.
pub(crate) fn bad_args(obj: &Object) -> Error {
    obj.error("bad # arguments")
}

/// Radiance's `normalize()`: scale `v` to unit length and return the old
/// length (0 for the zero vector, which is left alone). Lengths within
/// FTINY of 1 use the first-order correction Radiance uses, so normals come
/// out bit-compatible.
pub(crate) fn normalize(v: &mut Vec3) -> f64 {
    let d = v.dot(*v);
    if d == 0.0 {
        return 0.0;
    }
    let (len, factor) = if (d - 1.0).abs() <= FTINY {
        let len = 0.5 + 0.5 * d;
        (len, 2.0 - len)
    } else {
        let len = d.sqrt();
        (len, 1.0 / len)
    };
    *v *= factor;
    len
}

/// Real roots of `a t² + b t + c = 0` in ascending order, with Radiance's
/// tolerances: |a| ≤ FTINY solves linearly, a discriminant within FTINY² of
/// zero gives one double root. Returns the roots and how many are valid.
pub(crate) fn quadratic(a: f64, b: f64, c: f64) -> ([f64; 2], usize) {
    let first = if a < -FTINY {
        1
    } else if a > FTINY {
        0
    } else if b.abs() > FTINY {
        return ([-c / b, 0.0], 1);
    } else {
        return ([0.0; 2], 0);
    };
    let hb = 0.5 * b;
    let disc = hb * hb - a * c;
    if disc < -FTINY * FTINY {
        return ([0.0; 2], 0);
    }
    if disc <= FTINY * FTINY {
        return ([-hb / a, 0.0], 1);
    }
    let s = disc.sqrt();
    let mut r = [0.0; 2];
    r[first] = (-hb - s) / a;
    r[1 - first] = (-hb + s) / a;
    (r, 2)
}

#[cfg(test)]
pub(crate) mod testutil {

    use crate::scene::{Location, ObjType, Object};

    pub fn obj(otype: ObjType, name: &str, rargs: &[f64]) -> Object {
        Object {
            otype,
            name: name.into(),
            modifier: None,
            sargs: Box::default(),
            rargs: rargs.to_vec(),
            loc: Location::new("test", 1),
        }
    }

    /// Uniform numbers in [0, 1), the same sequence for the same `seed` (a
    /// 64-bit linear congruential generator, Knuth's MMIX constants).
    pub fn uniform_sequence(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        }
    }
}

#[cfg(test)]
mod tests {
    use super::testutil::obj;
    use super::*;

    #[test]
    fn quadratic_orders_roots_and_handles_degenerate_cases() {
        let (r, n) = quadratic(1.0, -3.0, 2.0);
        assert_eq!((n, r[0], r[1]), (2, 1.0, 2.0));
        let (r, n) = quadratic(-1.0, 3.0, -2.0);
        assert_eq!((n, r[0], r[1]), (2, 1.0, 2.0));
        let (r, n) = quadratic(0.0, 2.0, -4.0);
        assert_eq!((n, r[0]), (1, 2.0));
        assert_eq!(quadratic(0.0, 0.0, 1.0).1, 0);
        assert_eq!(quadratic(1.0, 0.0, 1.0).1, 0);
        assert_eq!(quadratic(1.0, -2.0, 1.0), ([1.0, 0.0], 1));
    }

    #[test]
    fn normalize_returns_length() {
        let mut v = Vec3::new(3.0, 0.0, 4.0);
        assert_eq!(normalize(&mut v), 5.0);
        assert!((v - Vec3::new(0.6, 0.0, 0.8)).length() < 1e-15);
        let mut z = Vec3::ZERO;
        assert_eq!(normalize(&mut z), 0.0);
    }

    #[test]
    fn non_surfaces_are_errors_naming_the_type() {
        let e = Shape::from_object(&obj(ObjType::Plastic, "m", &[0.5; 5])).unwrap_err();
        assert!(e.message.contains("plastic \"m\""), "{}", e.message);
    }

    #[test]
    fn flatness() {
        let p = Shape::from_object(&obj(ObjType::Polygon, "p", &[0., 0., 0., 1., 0., 0., 0., 1., 0.]))
            .unwrap()
            .unwrap();
        let s = Shape::from_object(&obj(ObjType::Sphere, "s", &[0., 0., 0., 1.])).unwrap().unwrap();
        assert!(p.is_flat());
        assert!(!s.is_flat());
    }
}
