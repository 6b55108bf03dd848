//! Depth of field (rpict `-pd`): a view ray's origin moved to a random
//! point of a lens disk and the ray re-aimed at the point it would have
//! reached at the focal distance, the length of `-vd` (Radiance's
//! jitteraperture.c).

use super::{normalize, View, ViewRay};
use crate::ambient::sample::square_to_disk;
use crate::FTINY;

use std::f64::consts::PI;

impl View {
    /// `ray` (from [`View::ray`]) through an aperture of diameter `dia`,
    /// with three uniform numbers `u`; `None` when the re-aimed direction
    /// is zero (rpict leaves that pixel black). The maximum length is kept.
    ///
    /// As jitteraperture: the disk point (Shirley–Chiu map of u0, u1,
    /// radius dia/2) is in image-plane units along the unit horizontal and
    /// vertical vectors. Perspective: the focal point is on the plane at
    /// `vdist` along the view direction (dir·vdist/(dir·vdir)). Parallel:
    /// the origin is the view point plus the disk point and the focal point
    /// is the view point plus vdist·vdir for every pixel (so the picture
    /// shows that one point, blurred: real rpict does this). The fisheyes
    /// and the cylinder: the focal point is on the sphere of radius vdist
    /// and the origin also moves along the view direction by
    /// π/4·dia·(½ − u2). A fore clipping plane then moves the origin
    /// forward by vfore (perspective: vfore/(dir·vdir)).
    pub fn through_aperture(&self, ray: ViewRay, dia: f64, u: [f64; 3]) -> Option<ViewRay> {
        if dia <= FTINY {
            return Some(ray);
        }
        let disk = square_to_disk(u[0], u[1]);
        let (mut dh, mut dv) = (disk[0] * 0.5 * dia, disk[1] * 0.5 * dia);
        let (org, mut dir);
        match self.vtype {
            b'v' | b'l' => {
                let adj = if self.vtype == b'v' { 1.0 / ray.dir.dot(self.vdir) } else { 1.0 };
                dh /= self.hn2.sqrt();
                dv /= self.vn2.sqrt();
                org = self.vp + dh * self.hvec + dv * self.vvec;
                dir = self.vp + (adj * self.vdist) * ray.dir - org;
            }
            _ => {
                let along = PI / 4.0 * dia * (0.5 - u[2]);
                // hvec and vvec carry the size factors for these types only.
                if self.vtype != b'a' && self.vtype != b's' {
                    if self.vtype != b'c' {
                        dh /= self.hn2.sqrt();
                    }
                    dv /= self.vn2.sqrt();
                }
                org = self.vp + dh * self.hvec + dv * self.vvec + along * self.vdir;
                dir = self.vp + self.vdist * ray.dir - org;
            }
        }
        if normalize(&mut dir) == 0.0 {
            return None;
        }
        let mut org = org;
        if self.vfore > FTINY {
            let fore = if self.vtype == b'v' { self.vfore / dir.dot(self.vdir) } else { self.vfore };
            org += dir * fore;
        }
        Some(ViewRay { org, dir, rmax: ray.rmax })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::view::tests::view;
    use crate::Vec3;

    /// The point a ray reaches where it crosses the plane `vdist` ahead.
    fn on_focal_plane(v: &View, r: &ViewRay) -> Vec3 {
        let t = (v.vdist - (r.org - v.vp).dot(v.vdir)) / r.dir.dot(v.vdir);
        r.org + t * r.dir
    }

    #[test]
    fn a_pinhole_changes_nothing() {
        let v = view("-vd 0 3 0");
        let r = v.ray(0.3, 0.7).unwrap();
        assert_eq!(v.through_aperture(r, 0.0, [0.1, 0.9, 0.5]), Some(r));
        assert_eq!(v.through_aperture(r, 1e-7, [0.1, 0.9, 0.5]), Some(r));
    }

    #[test]
    fn perspective_rays_meet_at_the_focal_plane_from_the_lens() {
        // -vd of length 3: focus 3 units ahead; aperture 0.5.
        let v = view("-vp 1 2 3 -vd 0 3 0 -vh 60 -vv 40");
        let pin = v.ray(0.8, 0.35).unwrap();
        let want = on_focal_plane(&v, &pin);
        for u in [[0.0, 0.0, 0.5], [1.0, 0.5, 0.5], [0.2, 0.9, 0.1], [0.5, 0.5, 0.5]] {
            let r = v.through_aperture(pin, 0.5, u).unwrap();
            assert!((r.dir.length() - 1.0).abs() < 1e-12);
            // The origin is on the lens disk (in the view plane, radius 0.25).
            let off = r.org - v.vp;
            assert!(off.dot(v.vdir).abs() < 1e-12 && off.length() <= 0.25 + 1e-12, "{u:?}: {off}");
            assert!((on_focal_plane(&v, &r) - want).length() < 1e-9, "{u:?}");
        }
        // The disk's edge: u = (1, ½) is the +horizontal rim.
        let r = v.through_aperture(pin, 0.5, [1.0, 0.5, 0.5]).unwrap();
        assert!((r.org - (v.vp + 0.25 * Vec3::X)).length() < 1e-9, "{}", r.org);
    }

    #[test]
    fn fore_clipping_moves_the_origin_to_the_clip_plane() {
        let v = view("-vd 0 2 0 -vo 0.5");
        let r = v.through_aperture(v.ray(0.1, 0.6).unwrap(), 0.3, [0.7, 0.2, 0.5]).unwrap();
        assert!(((r.org - v.vp).dot(v.vdir) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn parallel_views_look_at_the_one_focal_point() {
        // As real rpict: every pixel's ray aims at vp + vdist·vdir.
        let v = view("-vtl -vh 4 -vv 3 -vd 0 5 0");
        for (x, y) in [(0.1, 0.2), (0.9, 0.5)] {
            let r = v.through_aperture(v.ray(x, y).unwrap(), 0.2, [0.3, 0.8, 0.5]).unwrap();
            let t = (5.0 - (r.org - v.vp).dot(v.vdir)) / r.dir.dot(v.vdir);
            assert!((r.org + t * r.dir - Vec3::new(0.0, 5.0, 0.0)).length() < 1e-9);
        }
    }

    #[test]
    fn fisheye_rays_focus_on_the_sphere_of_the_view_distance() {
        for line in ["-vth -vh 180 -vv 180 -vd 0 2 0", "-vta -vh 180 -vv 180 -vd 0 2 0", "-vtc -vh 180 -vv 60 -vd 0 2 0", "-vts -vh 180 -vv 180 -vd 0 2 0"] {
            let v = view(line);
            let pin = v.ray(0.7, 0.4).unwrap();
            let want = v.vp + 2.0 * pin.dir;
            let r = v.through_aperture(pin, 0.4, [0.9, 0.1, 0.0]).unwrap();
            // The origin is within the disk (radius 0.2) plus the shift along
            // the view direction (at most π/4·0.4·½).
            let off = r.org - v.vp;
            let along = off.dot(v.vdir);
            assert!(along.abs() <= PI / 4.0 * 0.2 + 1e-12, "{line}");
            assert!((off - along * v.vdir).length() <= 0.2 + 1e-12, "{line}");
            // And the ray passes through the focal point.
            let to = want - r.org;
            assert!((to.normalize() - r.dir).length() < 1e-9, "{line}");
        }
    }
}
