//! `cone`, `cup`, `cylinder`, `tube`: truncated cones and cylinders, open at
//! both ends; outward normal (cone, cylinder) or inward (cup, tube).

use crate::error::warning;
use crate::scene::{ObjType, Object};
use crate::{FTINY, Result, Vec3};

use super::{bad_args, normalize, quadratic};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConeKind {
    Cone,
    Cup,
    Cylinder,
    Tube,
}

impl ConeKind {
    fn inward(self) -> bool {
        matches!(self, ConeKind::Cup | ConeKind::Tube)
    }
}

/// A cone after Radiance's normalisation: `r0 <= r1` (the radius grows from
/// `p0` to `p1`), `axis` the unit vector from `p0` to `p1`, `length` their
/// distance. Cylinders and tubes have `r0 == r1`.
#[derive(Clone, Debug, PartialEq)]
pub struct Cone {
    pub p0: Vec3,
    pub p1: Vec3,
    pub r0: f64,
    pub r1: f64,
    pub axis: Vec3,
    pub length: f64,
    pub kind: ConeKind,
    /// Slant length: the side's length from end to end.
    slant: f64,
}

/// The sign of a radius with a dead band of FTINY.
fn sign(r: f64) -> i32 {
    if r < -FTINY {
        -1
    } else if r > FTINY {
        1
    } else {
        0
    }
}

/// Radius normalisation shared by cones and rings: `Ok(None)` when the radii
/// are illegal (both about zero, or of opposite signs); otherwise the radii
/// made non-negative, whether a sign flipped, and whether they were swapped
/// so that the first is the smaller. `None` from the inner option means the
/// radii are equal (a cone becomes a cylinder).
pub(crate) fn cone_radii(r0: f64, r1: f64) -> Option<(f64, f64, bool, Option<bool>)> {
    let (s0, s1) = (sign(r0), sign(r1));
    if s0 + s1 == 0 {
        return None;
    }
    let negative = s0 < 0 || s1 < 0;
    let (r0, r1) = (r0 * s0 as f64, r1 * s1 as f64);
    let order = if r1 - r0 > FTINY {
        Some(false)
    } else if r0 - r1 > FTINY {
        Some(true)
    } else {
        None
    };
    Some((r0, r1, negative, order))
}

impl Cone {
    /// Normalisation of octree-file.md §6.4.3: a negative radius flips
    /// cone↔cup or cylinder↔tube (warning); illegal radii and a zero-length
    /// axis drop the object with a warning, as oconv does.
    pub fn from_object(obj: &Object) -> Result<Option<Cone>> {
        let a = &obj.rargs;
        let cylinder = matches!(obj.otype, ObjType::Cylinder | ObjType::Tube);
        let want = if cylinder { 7 } else { 8 };
        if a.len() != want {
            return Err(bad_args(obj));
        }
        let mut p0 = Vec3::new(a[0], a[1], a[2]);
        let mut p1 = Vec3::new(a[3], a[4], a[5]);
        let illegal = || {
            warning(format!("illegal radii for {}", obj.describe()));
            Ok(None)
        };
        let (kind, r0, r1) = if cylinder {
            let mut kind = if obj.otype == ObjType::Tube { ConeKind::Tube } else { ConeKind::Cylinder };
            let mut r = a[6];
            if r < -FTINY {
                warning(format!("negative radius for {}", obj.describe()));
                kind = if kind == ConeKind::Tube { ConeKind::Cylinder } else { ConeKind::Tube };
                r = -r;
            } else if r <= FTINY {
                return illegal();
            }
            (kind, r, r)
        } else {
            let Some((r0, r1, negative, order)) = cone_radii(a[6], a[7]) else {
                return illegal();
            };
            let mut cup = obj.otype == ObjType::Cup;
            if negative {
                warning(format!("negative radii for {}", obj.describe()));
                cup = !cup;
            }
            match order {
                Some(swap) => {
                    let (r0, r1) = if swap {
                        std::mem::swap(&mut p0, &mut p1);
                        (r1, r0)
                    } else {
                        (r0, r1)
                    };
                    (if cup { ConeKind::Cup } else { ConeKind::Cone }, r0, r1)
                }
                None => (if cup { ConeKind::Tube } else { ConeKind::Cylinder }, r0, r0),
            }
        };
        let mut axis = p1 - p0;
        let length = normalize(&mut axis);
        if length == 0.0 {
            warning(format!("unknown orientation for {}", obj.describe()));
            return Ok(None);
        }
        let slant = if r0 == r1 { length } else { ((r1 - r0).powi(2) + length * length).sqrt() };
        Ok(Some(Cone { p0, p1, r0, r1, axis, length, kind, slant }))
    }

    fn is_cylinder(&self) -> bool {
        matches!(self.kind, ConeKind::Cylinder | ConeKind::Tube)
    }

    /// Solves the quadric in the cone's normalised frame (axis along z, the
    /// apex at the origin and slope 1 for a cone; radius `r0` for a
    /// cylinder), then keeps the first root beyond FTINY between the ends.
    pub fn intersect(&self, org: Vec3, dir: Vec3, tmax: f64) -> Option<f64> {
        let (a, b, c) = if self.is_cylinder() {
            let o = org - self.p0;
            let (oz, dz) = (o.dot(self.axis), dir.dot(self.axis));
            let (op, dp) = (o - self.axis * oz, dir - self.axis * dz);
            (dp.dot(dp), 2.0 * dp.dot(op), op.dot(op) - self.r0 * self.r0)
        } else {
            let k = (self.r1 - self.r0) / self.length;
            let apex = self.p0 - (self.p1 - self.p0) * (self.r0 / (self.r1 - self.r0));
            let o = org - apex;
            let (oz, dz) = (o.dot(self.axis), dir.dot(self.axis));
            let (op, dp) = (o - self.axis * oz, dir - self.axis * dz);
            let (koz, kdz) = (k * oz, k * dz);
            (dp.dot(dp) - kdz * kdz, 2.0 * (dp.dot(op) - kdz * koz), op.dot(op) - koz * koz)
        };
        let (roots, n) = quadratic(a, b, c);
        for &t in &roots[..n] {
            if t <= FTINY {
                continue;
            }
            if t >= tmax {
                break;
            }
            let h = (org + dir * t - self.p0).dot(self.axis);
            if (0.0..=self.length).contains(&h) {
                return Some(t);
            }
        }
        None
    }

    /// Outward normal for cones and cylinders, inward for cups and tubes.
    pub fn normal_at(&self, point: Vec3) -> Vec3 {
        let d = point - self.p0;
        let h = d.dot(self.axis);
        let radial = (d - self.axis * h).try_normalize().unwrap_or_else(|| self.axis.any_orthonormal_vector());
        let n = if self.is_cylinder() {
            radial
        } else {
            (radial * self.length - self.axis * (self.r1 - self.r0)) / self.slant
        };
        let n = n.normalize();
        if self.kind.inward() { -n } else { n }
    }

    /// Each end circle extends axis i by `r·√(1 − a_i²)` (§6.3).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let ext = (Vec3::ONE - self.axis * self.axis).max(Vec3::ZERO).map(f64::sqrt);
        let (e0, e1) = (ext * self.r0, ext * self.r1);
        ((self.p0 - e0).min(self.p1 - e1), (self.p0 + e0).max(self.p1 + e1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::testutil::obj;

    fn cone(t: ObjType, a: &[f64]) -> Option<Cone> {
        Cone::from_object(&obj(t, "c", a)).unwrap()
    }

    #[test]
    fn radii_are_ordered_and_equal_radii_make_a_cylinder() {
        let c = cone(ObjType::Cone, &[0., 0., 0., 0., 0., 2., 1., 0.5]).unwrap();
        assert_eq!((c.p0, c.p1, c.r0, c.r1), (Vec3::new(0., 0., 2.), Vec3::ZERO, 0.5, 1.0));
        assert_eq!(c.axis, -Vec3::Z);
        assert_eq!(c.kind, ConeKind::Cone);
        let y = cone(ObjType::Cup, &[0., 0., 0., 0., 0., 2., 1., 1.]).unwrap();
        assert_eq!(y.kind, ConeKind::Tube);
        let f = cone(ObjType::Cone, &[0., 0., 0., 0., 0., 2., -1., -0.5]).unwrap();
        assert_eq!((f.kind, f.r0, f.r1), (ConeKind::Cup, 0.5, 1.0));
        let t = cone(ObjType::Cylinder, &[0., 0., 0., 0., 0., 2., -1.]).unwrap();
        assert_eq!(t.kind, ConeKind::Tube);
    }

    #[test]
    fn illegal_cones_are_dropped_and_bad_arguments_fail() {
        assert_eq!(cone(ObjType::Cone, &[0., 0., 0., 0., 0., 1., 0., 0.]), None);
        assert_eq!(cone(ObjType::Cone, &[0., 0., 0., 0., 0., 1., -1., 1.]), None);
        assert_eq!(cone(ObjType::Cylinder, &[0., 0., 0., 0., 0., 1., 0.]), None);
        assert_eq!(cone(ObjType::Cylinder, &[1., 1., 1., 1., 1., 1., 1.]), None);
        let e = Cone::from_object(&obj(ObjType::Cone, "c", &[0.; 7])).unwrap_err();
        assert_eq!(e.message, "test:1: bad # arguments for cone \"c\"");
        assert!(Cone::from_object(&obj(ObjType::Tube, "t", &[0.; 8])).is_err());
    }

    #[test]
    fn cylinder_and_cone_hits_and_normals() {
        let c = cone(ObjType::Cylinder, &[0., 0., 0., 0., 0., 2., 1.]).unwrap();
        assert_eq!(c.intersect(Vec3::new(-5., 0., 1.), Vec3::X, 1e10), Some(4.0));
        assert_eq!(c.normal_at(Vec3::new(-1., 0., 1.)), -Vec3::X);
        // Open ends: along the axis misses, beyond the end misses.
        assert_eq!(c.intersect(Vec3::new(0., 0., -5.), Vec3::Z, 1e10), None);
        assert_eq!(c.intersect(Vec3::new(-5., 0., 3.), Vec3::X, 1e10), None);
        // From inside, leaving the wall: the far wall.
        let t = c.intersect(Vec3::new(-1., 0., 1.), Vec3::X, 1e10).unwrap();
        assert!((t - 2.0).abs() < 1e-12);
        // 45-degree cone from radius 0 at z=0 to radius 1 at z=1.
        let k = cone(ObjType::Cone, &[0., 0., 0., 0., 0., 1., 0., 1.]).unwrap();
        let t = k.intersect(Vec3::new(-5., 0., 0.5), Vec3::X, 1e10).unwrap();
        assert!((t - 4.5).abs() < 1e-12);
        let n = k.normal_at(Vec3::new(-0.5, 0., 0.5));
        assert!((n - Vec3::new(-1., 0., -1.) / 2f64.sqrt()).length() < 1e-12);
        let cup = cone(ObjType::Cup, &[0., 0., 0., 0., 0., 1., 0., 1.]).unwrap();
        assert!((cup.normal_at(Vec3::new(-0.5, 0., 0.5)) + n).length() < 1e-12);
    }

    #[test]
    fn bounds_follow_the_end_circles() {
        let c = cone(ObjType::Cone, &[0., 0., 0., 0., 0., 2., 1., 0.5]).unwrap();
        let (lo, hi) = c.bounds();
        assert_eq!(lo, Vec3::new(-1., -1., 0.));
        assert_eq!(hi, Vec3::new(1., 1., 2.));
    }
}
