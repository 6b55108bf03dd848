//! `ring`: an annulus (or disk, inner radius 0) in the plane through its
//! centre with the given normal.

use crate::error::warning;
use crate::scene::Object;
use crate::{FTINY, Result, Vec3};

use super::cone::cone_radii;
use super::{bad_args, normalize};

#[derive(Clone, Debug, PartialEq)]
pub struct Ring {
    pub center: Vec3,
    /// Unit normal.
    pub normal: Vec3,
    /// Inner radius, `r0 < r1`.
    pub r0: f64,
    pub r1: f64,
}

impl Ring {
    /// Radii are ordered small to large; negative, both-zero or equal radii
    /// drop the ring with `illegal radii`, a zero normal with `unknown
    /// orientation` (oconv's behaviour: such a ring never reaches the
    /// renderer).
    pub fn from_object(obj: &Object) -> Result<Option<Ring>> {
        let a = &obj.rargs;
        if a.len() != 8 {
            return Err(bad_args(obj));
        }
        let (r0, r1) = match cone_radii(a[6], a[7]) {
            Some((r0, r1, false, Some(swap))) => {
                if swap { (r1, r0) } else { (r0, r1) }
            }
            _ => {
                warning(format!("illegal radii for {}", obj.describe()));
                return Ok(None);
            }
        };
        let mut normal = Vec3::new(a[3], a[4], a[5]);
        if normalize(&mut normal) == 0.0 {
            warning(format!("unknown orientation for {}", obj.describe()));
            return Ok(None);
        }
        Ok(Some(Ring { center: Vec3::new(a[0], a[1], a[2]), normal, r0, r1 }))
    }

    pub fn intersect(&self, org: Vec3, dir: Vec3, tmax: f64) -> Option<f64> {
        let dz = dir.dot(self.normal);
        if dz.abs() <= FTINY {
            return None; // parallel
        }
        let o = org - self.center;
        let num = -o.dot(self.normal);
        // t ≤ 0 (so not above FTINY) when the signs differ or num is 0.
        if num == 0.0 || (num < 0.0) != (dz < 0.0) {
            return None;
        }
        let t = num / dz;
        if t <= FTINY || t >= tmax {
            return None;
        }
        let p = o + dir * t;
        let p = p - self.normal * p.dot(self.normal);
        let rr = p.dot(p);
        (rr <= self.r1 * self.r1 && rr >= self.r0 * self.r0).then_some(t)
    }

    /// Only the outer circle counts (§6.3).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let ext = (Vec3::ONE - self.normal * self.normal).max(Vec3::ZERO).map(f64::sqrt) * self.r1;
        (self.center - ext, self.center + ext)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::testutil::obj;
    use crate::scene::ObjType;

    fn ring(a: &[f64]) -> Option<Ring> {
        Ring::from_object(&obj(ObjType::Ring, "r", a)).unwrap()
    }

    #[test]
    fn annulus_hits_between_radii() {
        let r = ring(&[0., 0., 1., 0., 0., 2., 2., 1.]).unwrap();
        assert_eq!((r.r0, r.r1, r.normal), (1.0, 2.0, Vec3::Z));
        assert_eq!(r.intersect(Vec3::new(1.5, 0., 3.), -Vec3::Z, 1e10), Some(2.0));
        assert_eq!(r.intersect(Vec3::new(0.5, 0., 3.), -Vec3::Z, 1e10), None);
        assert_eq!(r.intersect(Vec3::new(2.5, 0., 3.), -Vec3::Z, 1e10), None);
        assert_eq!(r.intersect(Vec3::new(1.5, 0., 3.), -Vec3::Z, 2.0), None);
        assert_eq!(r.intersect(Vec3::new(1.5, 0., 1.), Vec3::Z, 1e10), None);
        let (lo, hi) = r.bounds();
        assert_eq!((lo, hi), (Vec3::new(-2., -2., 1.), Vec3::new(2., 2., 1.)));
    }

    #[test]
    fn illegal_rings() {
        assert_eq!(ring(&[0., 0., 0., 0., 0., 1., 1., 1.]), None);
        assert_eq!(ring(&[0., 0., 0., 0., 0., 1., -1., -2.]), None);
        assert_eq!(ring(&[0., 0., 0., 0., 0., 0., 0., 1.]), None);
        assert!(ring(&[0., 0., 0., 0., 0., 1., 0., 1.]).is_some());
        assert!(Ring::from_object(&obj(ObjType::Ring, "r", &[0.; 7])).is_err());
    }
}
