//! `sphere` and `bubble`: centre and radius; outward (sphere) or inward
//! (bubble) normal.

use crate::error::warning;
use crate::scene::{ObjType, Object};
use crate::{FTINY, Result, Vec3};

use super::{bad_args, quadratic};

#[derive(Clone, Debug, PartialEq)]
pub struct Sphere {
    pub center: Vec3,
    pub radius: f64,
    /// A bubble: the normal points to the centre.
    pub inward: bool,
}

impl Sphere {
    /// A negative radius turns a sphere into a bubble and back (warning
    /// `negative radius`); a radius within FTINY of zero is dropped with the
    /// warning `zero radius`, as oconv does.
    pub fn from_object(obj: &Object) -> Result<Option<Sphere>> {
        let a = &obj.rargs;
        if a.len() != 4 {
            return Err(bad_args(obj));
        }
        let mut inward = obj.otype == ObjType::Bubble;
        let mut radius = a[3];
        if radius < -FTINY {
            warning(format!("negative radius for {}", obj.describe()));
            inward = !inward;
            radius = -radius;
        } else if radius <= FTINY {
            warning(format!("zero radius for {}", obj.describe()));
            return Ok(None);
        }
        Ok(Some(Sphere { center: Vec3::new(a[0], a[1], a[2]), radius, inward }))
    }

    /// The smallest root beyond FTINY, if it is below `tmax`.
    pub fn intersect(&self, org: Vec3, dir: Vec3, tmax: f64) -> Option<f64> {
        let oc = org - self.center;
        let (roots, n) = quadratic(dir.dot(dir), 2.0 * dir.dot(oc), oc.dot(oc) - self.radius * self.radius);
        let t = roots[..n].iter().copied().find(|&t| t > FTINY)?;
        (t < tmax).then_some(t)
    }

    pub fn normal_at(&self, point: Vec3) -> Vec3 {
        let n = (point - self.center) / self.radius;
        let n = n.try_normalize().unwrap_or(Vec3::Z);
        if self.inward { -n } else { n }
    }

    pub fn bounds(&self) -> (Vec3, Vec3) {
        let r = Vec3::splat(self.radius);
        (self.center - r, self.center + r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::testutil::obj;

    #[test]
    fn hits_near_side_from_outside_and_far_side_from_inside() {
        let s = Sphere::from_object(&obj(ObjType::Sphere, "s", &[0., 0., 0., 1.])).unwrap().unwrap();
        assert_eq!(s.intersect(Vec3::new(0., 0., -5.), Vec3::Z, 1e10), Some(4.0));
        assert_eq!(s.intersect(Vec3::ZERO, Vec3::Z, 1e10), Some(1.0));
        assert_eq!(s.intersect(Vec3::new(0., 0., -5.), Vec3::Z, 3.9), None);
        assert_eq!(s.intersect(Vec3::new(0., 2., -5.), Vec3::Z, 1e10), None);
        // Leaving the surface: the root at 0 is ignored, the far side is hit.
        assert!((s.intersect(Vec3::new(0., 0., -1.), Vec3::Z, 1e10).unwrap() - 2.0).abs() < 1e-12);
        assert_eq!(s.normal_at(Vec3::new(0., 0., -1.)), Vec3::new(0., 0., -1.));
    }

    #[test]
    fn negative_radius_flips_and_zero_radius_drops() {
        let b = Sphere::from_object(&obj(ObjType::Sphere, "s", &[0., 0., 0., -2.])).unwrap().unwrap();
        assert!(b.inward);
        assert_eq!(b.radius, 2.0);
        assert_eq!(b.normal_at(Vec3::new(0., 0., -2.)), Vec3::Z);
        let s = Sphere::from_object(&obj(ObjType::Bubble, "b", &[0., 0., 0., -2.])).unwrap().unwrap();
        assert!(!s.inward);
        assert_eq!(Sphere::from_object(&obj(ObjType::Sphere, "z", &[0., 0., 0., 1e-7])).unwrap(), None);
        let e = Sphere::from_object(&obj(ObjType::Sphere, "s", &[0., 0., 0.])).unwrap_err();
        assert_eq!(e.message, "test:1: bad # arguments for sphere \"s\"");
    }
}
