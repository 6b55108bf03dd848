//! Bounding boxes of scene objects and the global cube oconv puts around
//! them (octree-file.md §6.2–6.3).

use super::overlap::{Cone, Face};
use crate::{Vec3, FTINY};

/// `OMARGIN`: the margin around the global cube.
pub const OMARGIN: f64 = 10.0 * FTINY;

/// An axis-aligned box; empty until a point is added.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BBox {
    pub min: Vec3,
    pub max: Vec3,
}

/// Radiance's `FHUGE`.
const FHUGE: f64 = 1e10;

impl Default for BBox {
    fn default() -> BBox {
        BBox { min: Vec3::splat(FHUGE), max: Vec3::splat(-FHUGE) }
    }
}

impl BBox {
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x
    }

    pub fn add_point(&mut self, p: Vec3) {
        for i in 0..3 {
            if p[i] < self.min[i] {
                self.min[i] = p[i];
            }
            if p[i] > self.max[i] {
                self.max[i] = p[i];
            }
        }
    }

    /// A sphere (centre `c`, signed radius `r` as given): the 6 axis points.
    pub fn add_sphere(&mut self, c: Vec3, r: f64) {
        for i in 0..3 {
            let mut v = c;
            v[i] -= r;
            self.add_point(v);
            v[i] += 2.0 * r;
            self.add_point(v);
        }
    }

    pub fn add_face(&mut self, f: &Face) {
        for &v in f.verts.iter().rev() {
            self.add_point(v);
        }
    }

    /// A circle (centre, unit normal, radius): along axis i it reaches
    /// `±r·√(1 − n_i²)` from its centre (6.0a; 5.x used cross products).
    pub fn add_circle(&mut self, cent: Vec3, norm: Vec3, rad: f64) {
        for i in 0..3 {
            let d = rad * (1.0 - norm[i] * norm[i]).sqrt();
            if cent[i] - d < self.min[i] {
                self.min[i] = cent[i] - d;
            }
            if cent[i] + d > self.max[i] {
                self.max[i] = cent[i] + d;
            }
        }
    }

    /// Cone family: both end circles (ring: its outer circle only).
    pub fn add_cone(&mut self, c: &Cone) {
        if !c.ring {
            self.add_circle(c.p0, c.axis, c.r0);
        }
        self.add_circle(c.p1, c.axis, c.r1);
    }

    /// The cube oconv chooses for this box: margin `OMARGIN`, centred on
    /// every axis; `(0, 0)` for an empty box.
    pub fn cube(&self) -> (Vec3, f64) {
        if self.is_empty() {
            return (Vec3::ZERO, 0.0);
        }
        let mut lo = self.min;
        let mut hi = self.max;
        for i in 0..3 {
            lo[i] -= OMARGIN;
            hi[i] += OMARGIN;
        }
        let mut size = 0.0;
        for i in 0..3 {
            if hi[i] - lo[i] > size {
                size = hi[i] - lo[i];
            }
        }
        let mut org = Vec3::ZERO;
        for i in 0..3 {
            org[i] = (hi[i] + lo[i] - size) * 0.5;
        }
        (org, size)
    }

    /// Does the cube (`org`, `size`) hold the box (without margin)?
    pub fn inside_cube(&self, org: Vec3, size: f64) -> bool {
        (0..3).all(|i| self.min[i] >= org[i] && self.max[i] <= org[i] + size)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_sphere_cube_matches_oconv() {
        let mut b = BBox::default();
        assert!(b.is_empty());
        assert_eq!(b.cube(), (Vec3::ZERO, 0.0));
        b.add_sphere(Vec3::ZERO, 1.0);
        let (o, s) = b.cube();
        assert_eq!(crate::io::cformat::format_g(o.x, 12), "-1.00001");
        assert_eq!(crate::io::cformat::format_g(s, 12), "2.00002");
    }

    #[test]
    fn circle_extent_follows_cross_products() {
        let mut b = BBox::default();
        b.add_circle(Vec3::ZERO, Vec3::Z, 2.0);
        assert_eq!((b.min, b.max), (Vec3::new(-2.0, -2.0, 0.0), Vec3::new(2.0, 2.0, 0.0)));
        assert!(b.inside_cube(Vec3::splat(-2.0), 4.0));
        assert!(!b.inside_cube(Vec3::splat(-1.0), 4.0));
    }
}
