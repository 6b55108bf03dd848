//! Where a world point lands in the image (Radiance's `viewloc`, image.c):
//! the inverse of [`View::ray`] for the six view types.

use super::View;
use crate::{Vec3, FTINY};

use std::f64::consts::PI;

/// A world point's image position (x, y ∈ [0,1] inside the frame, (0,0)
/// lower left) and its distance along the view from the fore plane
/// (`ip[2]`), with viewloc's flags.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Location {
    pub x: f64,
    pub y: f64,
    pub depth: f64,
    /// The point is behind the fore clipping plane (`VL_BEHIND`).
    pub behind: bool,
    /// Outside the frame: x or y not strictly inside (0, 1) (`VL_OUTSIDE`).
    pub outside: bool,
    /// Beyond the aft clipping plane (`VL_BEYOND`).
    pub beyond: bool,
}

impl Location {
    /// viewloc returned `VL_GOOD` alone: in front, inside the frame and
    /// not clipped.
    pub fn good(&self) -> bool {
        !(self.behind || self.outside || self.beyond)
    }
}

impl View {
    /// The image position of world point `p` (after `setup`); `None` where
    /// viewloc has none (`VL_BAD`): the view point itself, the edge of a
    /// perspective view's half space, the cylinder's axis, the point
    /// straight behind a planisphere.
    ///
    /// Per type, with D = p − vp: parallel: x = D·h/|h|² + ½ − hoff, depth
    /// D·vd − vfore. Perspective: D scaled by 1/|D·vd| (a point behind is
    /// folded to the front with negative depth), depth |D|(1 − vfore/(D·vd)).
    /// Hemispherical: the unit D in place of D, depth ±|D| − vfore (negative
    /// behind). Cylinder: x from the angle atan2(D·h, D·vd) over the
    /// horizontal size, y = D·v/(ρ|v|²) with ρ the distance from the axis.
    /// Angular: the unit D's angle θ from vd, x, y = ½ + D·h θ/(sin θ · vh)
    /// (degrees). Planispheric: x, y = ½ + D·h/((1 + cos θ)|h|).
    pub fn locate(&self, p: Vec3) -> Option<Location> {
        let mut disp = p - self.vp;
        let (x0, y0) = (0.5 - self.hoff, 0.5 - self.voff);
        let clips_aft = self.vaft > FTINY;
        let mut beyond = false;
        let (x, y, depth);
        // viewloc's generic image position for the (scaled) displacement.
        let plane = |d: Vec3| (d.dot(self.hvec) / self.hn2 + x0, d.dot(self.vvec) / self.vn2 + y0);
        match self.vtype {
            b'l' => {
                depth = disp.dot(self.vdir) - self.vfore;
                (x, y) = plane(disp);
            }
            b'v' => {
                let mut d = disp.dot(self.vdir);
                beyond = clips_aft && d >= self.vaft;
                let mut len = disp.length();
                if d < -FTINY {
                    len = -len;
                    d = -d;
                } else if d <= FTINY {
                    return None;
                }
                let mut inv = 1.0 / d;
                disp *= inv;
                if len < 0.0 {
                    inv = -inv;
                }
                depth = len * (1.0 - self.vfore * inv);
                (x, y) = plane(disp);
            }
            b'h' => {
                let (u, len) = crate::light::normalize(disp);
                depth = if u.dot(self.vdir) < 0.0 { -len } else { len } - self.vfore;
                (x, y) = plane(u);
            }
            b'c' => {
                let dh = disp.dot(self.hvec);
                let dd = disp.dot(self.vdir);
                x = 180.0 / PI * dh.atan2(dd) / self.horiz + x0;
                let rho2 = dh * dh + dd * dd;
                if rho2 <= FTINY * FTINY {
                    return None;
                }
                beyond = clips_aft && rho2 >= self.vaft * self.vaft;
                let inv = 1.0 / rho2.sqrt();
                y = disp.dot(self.vvec) * inv / self.vn2 + y0;
                depth = disp.length() * (1.0 - self.vfore * inv);
            }
            b'a' | b's' => {
                // Fisheyes: the unit direction's angle θ from the view.
                let (u, len) = crate::light::normalize(disp);
                depth = len - self.vfore;
                let d = u.dot(self.vdir);
                let angular = self.vtype == b'a';
                (x, y) = if d >= 1.0 - FTINY {
                    (x0, y0)
                } else if d <= -(1.0 - FTINY) {
                    if !angular {
                        return None;
                    }
                    (x0 + 180.0 / self.horiz, y0)
                } else if angular {
                    let s = (180.0 / PI) * d.acos() / (1.0 - d * d).sqrt();
                    (x0 + u.dot(self.hvec) * s / self.horiz, y0 + u.dot(self.vvec) * s / self.vert)
                } else {
                    (x0 + u.dot(self.hvec) / ((1.0 + d) * self.hn2.sqrt()), y0 + u.dot(self.vvec) / ((1.0 + d) * self.vn2.sqrt()))
                };
            }
            _ => return None,
        }
        let behind = depth <= 0.0;
        if !behind && self.vtype != b'v' && self.vtype != b'c' {
            beyond = clips_aft && depth >= self.vaft - self.vfore;
        }
        let outside = 0.0 >= x || x >= 1.0 || 0.0 >= y || y >= 1.0;
        Some(Location { x, y, depth, behind, outside, beyond })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view(t: u8, h: f64, v: f64) -> View {
        let mut view = View { vtype: t, vp: Vec3::new(1.0, -2.0, 0.5), vdir: Vec3::new(0.3, 1.0, 0.1), horiz: h, vert: v, ..View::default() };
        view.setup().unwrap();
        view
    }

    /// Every view type: the point along a pixel's ray lands on that pixel.
    #[test]
    fn locate_inverts_the_view_ray() {
        for (t, h, v) in [(b'v', 45.0, 30.0), (b'l', 4.0, 3.0), (b'h', 170.0, 170.0), (b'c', 300.0, 60.0), (b'a', 180.0, 180.0), (b's', 200.0, 200.0)] {
            let view = view(t, h, v);
            for &(px, py) in &[(0.5, 0.5), (0.13, 0.71), (0.9, 0.2), (0.31, 0.05)] {
                let Some(r) = view.ray(px, py) else { continue };
                let loc = view.locate(r.org + 3.7 * r.dir).unwrap();
                assert!((loc.x - px).abs() < 1e-9 && (loc.y - py).abs() < 1e-9, "-vt{} {px},{py}: {loc:?}", t as char);
                assert!(loc.good() && loc.depth > 0.0, "-vt{}: {loc:?}", t as char);
            }
        }
    }

    #[test]
    fn behind_outside_and_bad_points() {
        let v = view(b'v', 45.0, 45.0);
        let back = v.locate(v.vp - v.vdir).unwrap();
        assert!(back.behind && back.depth < 0.0);
        assert!(v.locate(v.vp + v.hvec).is_none(), "in the view plane");
        assert!(v.locate(v.vp + v.vdir + 2.0 * v.hvec).unwrap().outside);
        assert!(view(b's', 200.0, 200.0).locate(Vec3::new(1.0, -2.0, 0.5) - Vec3::new(0.3, 1.0, 0.1)).is_none());
        let mut clipped = View { vaft: 2.0, ..View::default() };
        clipped.setup().unwrap();
        assert!(clipped.locate(Vec3::new(0.0, 3.0, 0.0)).unwrap().beyond);
        assert!(clipped.locate(Vec3::new(0.0, 1.0, 0.0)).unwrap().good());
    }
}
