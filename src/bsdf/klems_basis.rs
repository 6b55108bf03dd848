//! Klems angle bases: a hemisphere cut into rings of equal polar width
//! (bounded by `tmin` angles in degrees) and each ring into equal
//! azimuth patches centred on φ = 0, with the `LBNL/Klems Full`, `Half`
//! and `Quarter` definitions built in and others read from a file's
//! `AngleBasis` blocks (bsdf_m.c's `abase_list`).
//!
//! Directions are in the BSDF's local frame (z the surface normal, y up).
//! The patch functions below work on front-exiting vectors; [`Orient`]
//! turns the other three kinds of vector into those and back.

use std::f64::consts::PI;

use crate::bsdf::sample::multi_sample;
use crate::Vec3;

/// One ring: its lower polar bound (degrees) and patch count; the last
/// entry of a basis has no patches and closes the one before.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ring {
    pub tmin: f64,
    pub nphis: usize,
}

#[derive(Clone, Debug, PartialEq)]
pub struct AngleBasis {
    pub name: String,
    pub rings: Vec<Ring>,
    pub nangles: usize,
}

fn ring_list(name: &str, rings: &[(f64, usize)]) -> AngleBasis {
    let rings: Vec<Ring> = rings.iter().map(|&(tmin, nphis)| Ring { tmin, nphis }).collect();
    let nangles = rings.iter().map(|r| r.nphis).sum();
    AngleBasis { name: name.to_string(), rings, nangles }
}

/// The three bases every reader knows.
pub fn builtin() -> Vec<AngleBasis> {
    vec![
        ring_list(
            "LBNL/Klems Full",
            &[(0., 1), (5., 8), (15., 16), (25., 20), (35., 24), (45., 24), (55., 24), (65., 16), (75., 12), (90., 0)],
        ),
        ring_list("LBNL/Klems Half", &[(0., 1), (6.5, 8), (19.5, 12), (32.5, 16), (45.5, 20), (58.5, 12), (71.5, 8), (90., 0)]),
        ring_list("LBNL/Klems Quarter", &[(0., 1), (9., 8), (27., 12), (45., 12), (63., 8), (90., 0)]),
    ]
}

/// Radiance's `Acos`: the arc cosine of a value clamped to [−1, 1].
fn clamped_acos(x: f64) -> f64 {
    x.clamp(-1.0, 1.0).acos()
}

impl AngleBasis {
    /// A basis from rings given as (upper polar bound, patch count), in
    /// order from the pole; the first ring starts at 0.
    pub fn from_rings(name: &str, uppers: &[(f64, usize)]) -> AngleBasis {
        let mut rings = Vec::with_capacity(uppers.len() + 1);
        let mut lower = 0.0;
        for &(upper, nphis) in uppers {
            rings.push(Ring { tmin: lower, nphis });
            lower = upper;
        }
        rings.push(Ring { tmin: lower, nphis: 0 });
        let nangles = uppers.iter().map(|u| u.1).sum();
        AngleBasis { name: name.to_string(), rings, nangles }
    }

    /// The ring of patch `ndx` and the patch's place in it.
    fn ring_of(&self, mut ndx: usize) -> Option<(usize, usize)> {
        if ndx >= self.nangles {
            return None;
        }
        for (li, r) in self.rings.iter().enumerate() {
            if ndx < r.nphis {
                return Some((li, ndx));
            }
            ndx -= r.nphis;
        }
        None
    }

    /// The patch a front-exiting direction falls in (`fo_getndx`): none
    /// below the surface, or at and past the last ring's bound.
    pub fn patch_of(&self, v: Vec3) -> Option<usize> {
        if v.z < 0.0 || v.z > 1.00001 {
            return None;
        }
        let pol = clamped_acos(v.z).to_degrees();
        let mut azi = v.y.atan2(v.x).to_degrees();
        if azi < 0.0 {
            azi += 360.0;
        }
        let mut li = 1;
        while li < self.rings.len() && self.rings[li].tmin <= pol {
            if self.rings[li].nphis == 0 {
                return None;
            }
            li += 1;
        }
        let li = li - 1;
        let nphis = self.rings[li].nphis;
        let mut ndx = ((1.0 / 360.0) * azi * nphis as f64 + 0.5) as usize;
        if ndx >= nphis {
            ndx = 0;
        }
        Some(ndx + self.rings[..li].iter().map(|r| r.nphis).sum::<usize>())
    }

    /// A front-exiting direction in patch `ndx`, placed by `frac` ∈ [0, 1)
    /// spread over the patch's two dimensions (`fo_getvec`): uniform in
    /// projected solid angle.
    pub fn direction(&self, ndx: usize, frac: f64) -> Option<Vec3> {
        let (li, k) = self.ring_of(ndx)?;
        let rx = multi_sample(frac);
        let c0 = (self.rings[li].tmin.to_radians()).cos();
        let c1 = (self.rings[li + 1].tmin.to_radians()).cos();
        let cos_pol = ((1.0 - rx[0]) * c0 * c0 + rx[0] * c1 * c1).sqrt();
        let azi = 2.0 * PI * (k as f64 + rx[1] - 0.5) / self.rings[li].nphis as f64;
        let sin_pol = (1.0 - cos_pol * cos_pol).sqrt();
        Some(Vec3::new(azi.cos() * sin_pol, azi.sin() * sin_pol, cos_pol))
    }

    /// The projected solid angle of patch `ndx` (`io_getohm`), −1 for none.
    pub fn proj_solid_angle(&self, ndx: Option<usize>) -> f64 {
        let Some((li, _)) = ndx.and_then(|n| self.ring_of(n)) else { return -1.0 };
        let t0 = self.rings[li].tmin.to_radians();
        let t1 = self.rings[li + 1].tmin.to_radians();
        PI * (t0.cos().powi(2) - t1.cos().powi(2)) / self.rings[li].nphis as f64
    }
}

/// Which way a basis's vectors point: Radiance's four `xx_getvec` /
/// `xx_getndx` pairs, each a reflection of front-exiting vectors.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Orient {
    FrontOut,
    FrontIn,
    BackOut,
    BackIn,
}

impl Orient {
    /// The front-exiting vector this one stands for (its own inverse).
    pub fn to_front_out(self, v: Vec3) -> Vec3 {
        match self {
            Orient::FrontOut => v,
            Orient::FrontIn => Vec3::new(-v.x, -v.y, v.z),
            Orient::BackOut => Vec3::new(v.x, v.y, -v.z),
            Orient::BackIn => -v,
        }
    }
}

/// A basis seen through one orientation: the patches of vectors.
#[derive(Clone, Copy, Debug)]
pub struct Oriented<'a> {
    pub basis: &'a AngleBasis,
    pub orient: Orient,
}

impl Oriented<'_> {
    pub fn patch_of(&self, v: Vec3) -> Option<usize> {
        self.basis.patch_of(self.orient.to_front_out(v))
    }
    pub fn direction(&self, ndx: usize, frac: f64) -> Option<Vec3> {
        self.basis.direction(ndx, frac).map(|v| self.orient.to_front_out(v))
    }
    pub fn proj_solid_angle(&self, ndx: Option<usize>) -> f64 {
        self.basis.proj_solid_angle(ndx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_sizes_are_klems() {
        let b = builtin();
        assert_eq!(b.iter().map(|b| b.nangles).collect::<Vec<_>>(), vec![145, 77, 41]);
    }

    #[test]
    fn projected_solid_angles_sum_to_pi() {
        for b in builtin() {
            let s: f64 = (0..b.nangles).map(|i| b.proj_solid_angle(Some(i))).sum();
            assert!((s - PI).abs() < 1e-12, "{} {s}", b.name);
        }
    }

    #[test]
    fn a_patch_direction_falls_back_in_its_patch() {
        for b in builtin() {
            for i in 0..b.nangles {
                for frac in [0.01, 0.37, 0.5, 0.93] {
                    let v = b.direction(i, frac).unwrap();
                    assert!((v.length() - 1.0).abs() < 1e-12);
                    assert_eq!(b.patch_of(v), Some(i), "{} patch {i} frac {frac}", b.name);
                }
            }
        }
    }

    #[test]
    fn orientations_reflect_the_vector() {
        let b = &builtin()[2];
        let v = b.direction(10, 0.5).unwrap();
        for o in [Orient::FrontOut, Orient::FrontIn, Orient::BackOut, Orient::BackIn] {
            let ob = Oriented { basis: b, orient: o };
            let w = ob.direction(10, 0.5).unwrap();
            assert_eq!(ob.patch_of(w), Some(10));
            assert_eq!(o.to_front_out(w), v);
        }
        // Below the surface for front-exiting patches: no patch.
        assert_eq!(b.patch_of(Vec3::new(0.0, 0.0, -1.0)), None);
        assert_eq!(Oriented { basis: b, orient: Orient::BackIn }.patch_of(Vec3::new(0.0, 0.0, 1.0)), None);
        assert_eq!(Oriented { basis: b, orient: Orient::BackIn }.patch_of(Vec3::new(0.0, 0.0, -1.0)), Some(0));
        assert_eq!(Oriented { basis: b, orient: Orient::BackOut }.patch_of(Vec3::new(0.0, 0.0, -1.0)), Some(0));
    }

    #[test]
    fn grazing_direction_has_no_patch() {
        let b = &builtin()[0];
        assert_eq!(b.patch_of(Vec3::new(1.0, 0.0, 0.0)), None);
        assert_eq!(b.patch_of(Vec3::new(1.0, 0.0, 1e-3).normalize()), Some(133));
    }

    #[test]
    fn custom_rings_equal_the_builtin() {
        let q = AngleBasis::from_rings("x", &[(9., 1), (27., 8), (45., 12), (63., 12), (90., 8)]);
        assert_eq!(q.rings, builtin()[2].rings);
        assert_eq!(q.nangles, 41);
    }
}
