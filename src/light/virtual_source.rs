//! Virtual light sources: the image of a source in a planar mirror, lit
//! through the mirror (`scene-language.md` §3.8; Radiance's virtuals.c
//! `makevsrc` and `getdisk`, m_mirror.c `mir_proj`, the spot geometry of
//! srcsupp.c). Which images survive the pretest of their visibility needs
//! the tracer: `render::virtual_sources`.
//!
//! An image is a spot-limited source aimed at the disk bounding its relay
//! surface: a local source's image is a cone from the image point through
//! the disk, a distant source's a beam of the disk's cross-section.

use std::f64::consts::PI;

use super::source::{LightSource, SourceFlags, Spot};
use super::{f32r, normalize};
use crate::scene::ObjIndex;
use crate::{FTINY, Vec3};

/// What links a virtual source to the source it images.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VirtualLink {
    /// The source imaged (`sa.sv.sn`).
    pub parent: usize,
    /// The relay surface's plane: unit normal and offset (`getplaneq`).
    pub normal: Vec3,
    pub offset: f64,
    /// Which of its relay's projections made it (`sa.sv.pn`: prism2 has two).
    pub projection: usize,
}

/// A surface that relays sources: a mirror polygon or ring, with its plane
/// and the disk that bounds it (`getmaxdisk`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Relay {
    pub obj: ObjIndex,
    /// Its material (`findmaterial`), which a virtual source names.
    pub material: ObjIndex,
    pub normal: Vec3,
    pub offset: f64,
    pub center: Vec3,
    pub radius2: f64,
}

impl Relay {
    /// A polygon's disk: the mean of its vertices moved onto its plane, and
    /// the farthest vertex's squared distance from there (`fgetmaxdisk`).
    pub fn of_polygon(obj: ObjIndex, material: ObjIndex, vertices: &[Vec3], normal: Vec3, offset: f64) -> Relay {
        let n = vertices.len().max(1) as f64;
        let mean = vertices.iter().fold(Vec3::ZERO, |s, v| s + *v) / n;
        let center = mean + normal * (offset - mean.dot(normal));
        let radius2 = vertices.iter().map(|v| v.distance_squared(center)).fold(0.0, f64::max);
        Relay { obj, material, normal, offset, center, radius2 }
    }

    /// A ring's disk: its centre and outer radius (`rgetmaxdisk`).
    pub fn of_ring(obj: ObjIndex, material: ObjIndex, center: Vec3, normal: Vec3, outer_radius: f64) -> Relay {
        let offset = normal.dot(center);
        Relay { obj, material, normal, offset, center, radius2: outer_radius * outer_radius }
    }
}

/// An affine map as Radiance's MAT4 applies it to row vectors: p′ = p·M + T.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    pub m: [[f64; 3]; 3],
    pub t: [f64; 3],
}

impl Projection {
    /// Reflection through the plane n·p = offset (`mirrorproj`):
    /// M = I − 2nnᵀ, T = 2·offset·n.
    pub fn mirror(n: Vec3, offset: f64) -> Projection {
        let mut m = [[0.0; 3]; 3];
        for (i, row) in m.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = f64::from(u8::from(i == j)) - 2.0 * n[i] * n[j];
            }
        }
        Projection { m, t: [2.0 * offset * n.x, 2.0 * offset * n.y, 2.0 * offset * n.z] }
    }

    /// The projection of a redirecting surface in the plane n·p = offset
    /// that turns direction `old` into `new` (`dir_proj`): the shear
    /// I + n hᵀ with h = new/(new·n) − old/(old·n), which keeps the plane's
    /// points; when the two lie on opposite sides of the plane Radiance adds
    /// a reflection's terms, −2nnᵀ and 2·offset·n, to the shear's (not a
    /// composition: such an image is off the redirected ray, as real
    /// Radiance's is).
    pub fn redirection(n: Vec3, offset: f64, old: Vec3, new: Vec3) -> Projection {
        let (olddot, newdot) = (old.dot(n), new.dot(n));
        let h = new / newdot - old / olddot;
        let mut p = Projection { m: [[0.0; 3]; 3], t: [0.0; 3] };
        for i in 0..3 {
            for j in 0..3 {
                p.m[i][j] = f64::from(u8::from(i == j)) + n[i] * h[j];
            }
            p.t[i] = -offset * h[i];
        }
        if (newdot > 0.0) ^ (olddot > 0.0) {
            for i in 0..3 {
                for j in 0..3 {
                    p.m[i][j] -= 2.0 * n[i] * n[j];
                }
                p.t[i] += 2.0 * offset * n[i];
            }
        }
        p
    }

    /// A point mapped (`multp3`).
    pub fn point(&self, p: Vec3) -> Vec3 {
        self.vector(p) + Vec3::from_array(self.t)
    }

    /// A direction mapped (`multv3`).
    pub fn vector(&self, v: Vec3) -> Vec3 {
        let m = &self.m;
        Vec3::from_array(std::array::from_fn(|j| v.x * m[0][j] + v.y * m[1][j] + v.z * m[2][j]))
    }

    /// Is this (within FTINY per entry) the identity (`isident4`)?
    pub fn is_identity(&self) -> bool {
        let near = |a: f64, b: f64| (a - b).abs() <= FTINY;
        (0..3).all(|i| (0..3).all(|j| near(self.m[i][j], f64::from(u8::from(i == j)))) && near(self.t[i], 0.0))
    }
}

/// The mirror image of `src` in `relay`, unless the source's extreme
/// corner toward the mirror is not in front of it (`mir_proj`). The
/// corner test compares each axis's dot product with the plane's offset
/// (zero for distant sources), as Radiance does.
pub fn mirror_projection(relay: &Relay, src: &LightSource) -> Option<Projection> {
    let (nv, od) = (relay.normal, relay.offset);
    let offs = if src.flags.contains(SourceFlags::DISTANT) { 0.0 } else { od };
    // Radiance's corrections of the disk and ball its axes were fitted to.
    #[allow(clippy::approx_constant)]
    let corr = match src.flags {
        f if !f.contains(SourceFlags::CIRCULAR) => 1.0,
        f if f.intersects(SourceFlags::FLAT | SourceFlags::DISTANT) => 1.12837917,
        _ => 1.0 / 0.7236,
    };
    let last = if src.flags.contains(SourceFlags::FLAT) { 1 } else { 2 };
    let mut corner = src.center;
    for axis in src.axes[..=last].iter().rev() {
        corner += *axis * if nv.dot(*axis) > offs { corr } else { -corr };
    }
    (corner.dot(nv) > offs + FTINY).then(|| Projection::mirror(nv, od))
}

/// A virtual source before its pretest, with the disk of its relay that
/// its spot aims at.
#[derive(Clone, Debug)]
pub struct Candidate {
    pub source: LightSource,
    pub disk_center: Vec3,
    pub disk_radius2: f64,
}

/// The image of source `sn` through `relay` under `proj` (not the
/// identity: the caller deals with that as Radiance does), if it can light
/// anything (`makevsrc` up to its pretest): `None` when the relay disk is
/// on the wrong side of the parent's own relay, the image is at the
/// source, beyond a glow's reach, or its spot misses the parent's spot.
pub fn make_virtual(relay: &Relay, sources: &[LightSource], sn: usize, proj: &Projection, projection: usize) -> Option<Candidate> {
    let parent = &sources[sn];
    let pf = parent.flags;
    let mut flags = pf | SourceFlags::VIRTUAL | SourceFlags::SPOT | SourceFlags::FOLLOW;
    let (mut center, mut rad2) = visible_disk(relay, parent);
    if rad2 <= FTINY {
        return None;
    }
    let image;
    let mut normal = Vec3::ZERO;
    let mut spot;
    if pf.contains(SourceFlags::DISTANT) {
        if pf.contains(SourceFlags::PROX) {
            return None;
        }
        image = normalize(proj.vector(parent.center)).0;
        spot = Spot { solid_angle: f32r(PI * rad2), aim: center, focal_length: -1.0 };
        if let (true, Some(theirs)) = (pf.contains(SourceFlags::SPOT), parent.spot.as_ref()) {
            let aim = proj.point(theirs.aim);
            let d = (theirs.solid_angle / PI).sqrt() + spot.aim.distance(aim) * parent.radius;
            let theirs = Spot { solid_angle: f32r(PI * d * d), aim, focal_length: theirs.focal_length };
            spot.focal_length = theirs.focal_length;
            let before = spot.solid_angle;
            if !common_beam(&mut spot, &theirs, image) {
                return None;
            }
            if spot.solid_angle < before - FTINY {
                let (c, d) = beam_disk(relay, &spot, image)?;
                if d < rad2 {
                    (rad2, center) = (d, c);
                }
            }
        }
    } else {
        image = proj.point(parent.center);
        let (aim, d) = normalize(center - image);
        if d == 0.0 {
            return None;
        }
        if pf.contains(SourceFlags::PROX) && d > parent.max_radius {
            return None;
        }
        spot = Spot { solid_angle: 0.0, aim, focal_length: 0.0 };
        let s = (rad2.sqrt() + parent.radius) / d;
        if s < 1.0 - FTINY {
            spot.solid_angle = f32r(2.0 * PI * (1.0 - (1.0 - s * s).sqrt()));
        } else {
            flags = SourceFlags(flags.0 & !SourceFlags::SPOT.0);
        }
        if let (true, Some(theirs)) = (pf.contains(SourceFlags::SPOT), parent.spot.as_ref()) {
            let theirs = Spot { aim: normalize(proj.vector(theirs.aim)).0, ..theirs.clone() };
            let before;
            if flags.contains(SourceFlags::SPOT) {
                spot.focal_length = theirs.focal_length;
                before = spot.solid_angle;
                if !common_spot(&mut spot, &theirs) {
                    return None;
                }
            } else {
                flags |= SourceFlags::SPOT;
                spot = theirs;
                before = 2.0 * spot.solid_angle;
            }
            if spot.solid_angle < before - FTINY {
                let (c, d) = spot_disk(relay, &spot, image)?;
                if d < rad2 {
                    (rad2, center) = (d, c);
                }
            }
        }
        if pf.contains(SourceFlags::FLAT) {
            normal = normalize(proj.vector(parent.normal())).0;
            if flags.contains(SourceFlags::SPOT) && !spot.in_front_of(normal) {
                return None;
            }
        }
    }
    let mut source = parent.clone();
    source.flags = flags;
    source.center = image;
    source.axes[0] = proj.vector(parent.axes[0]);
    source.axes[1] = proj.vector(parent.axes[1]);
    source.axes[2] = if flags.contains(SourceFlags::FLAT) { normal } else { proj.vector(parent.axes[2]) };
    source.spot = flags.contains(SourceFlags::SPOT).then_some(spot);
    source.obj = relay.obj;
    source.material = relay.material;
    source.transparent_illum = false;
    source.frame_inside = None;
    source.virtual_of = Some(VirtualLink { parent: sn, normal: relay.normal, offset: relay.offset, projection });
    Some(Candidate { source, disk_center: center, disk_radius2: rad2 })
}

/// The relay's disk as the parent can reach it (`getdisk`): the whole disk,
/// or none when the parent is itself an image and the disk lies wholly on
/// the side of the parent's relay that the image is on.
fn visible_disk(relay: &Relay, parent: &LightSource) -> (Vec3, f64) {
    let (oc, rad2) = (relay.center, relay.radius2);
    let Some(link) = parent.virtual_of else { return (oc, rad2) };
    let mut rd = link.normal.dot(parent.center);
    if !parent.flags.contains(SourceFlags::DISTANT) {
        rd -= link.offset;
    }
    let d = link.normal.dot(oc) - link.offset;
    if (d > 0.0) ^ (rd > 0.0) {
        return (oc, rad2);
    }
    let cos = link.normal.dot(relay.normal);
    if d * d >= rad2 || d * d >= rad2 * (1.0 - cos * cos) {
        return (oc, 0.0);
    }
    (oc, rad2)
}

/// Narrow cone `ours` to its overlap with cone `theirs`, both from the
/// same apex (`commonspot`); false when they do not overlap.
fn common_spot(ours: &mut Spot, theirs: &Spot) -> bool {
    let cos1 = 1.0 - ours.solid_angle / (2.0 * PI);
    let cos2 = 1.0 - theirs.solid_angle / (2.0 * PI);
    if theirs.solid_angle >= 2.0 * PI - FTINY {
        return ours.aim.dot(theirs.aim) >= cos1 * cos2 - ((1.0 - cos1 * cos1) * (1.0 - cos2 * cos2)).sqrt();
    }
    // The cones as disks on the plane one unit along each aim.
    let (cent, rad2) = intersect_circles(ours.aim, theirs.aim, 1.0 / (cos1 * cos1) - 1.0, 1.0 / (cos2 * cos2) - 1.0);
    let (cent, len) = normalize(cent);
    if rad2 <= FTINY || len == 0.0 {
        return false;
    }
    ours.aim = cent;
    ours.solid_angle = f32r(2.0 * PI * (1.0 - 1.0 / (1.0 + rad2).sqrt()));
    true
}

/// Narrow beam `ours` (around the point `aim`) to its overlap with beam
/// `theirs`, both along unit `dir` (`commonbeam`).
fn common_beam(ours: &mut Spot, theirs: &Spot, dir: Vec3) -> bool {
    let c1 = ours.aim - dir * ours.aim.dot(dir);
    let c2 = theirs.aim - dir * theirs.aim.dot(dir);
    let (cent, rad2) = intersect_circles(c1, c2, ours.solid_angle / PI, theirs.solid_angle / PI);
    if rad2 <= FTINY {
        return false;
    }
    ours.aim = cent;
    ours.solid_angle = f32r(PI * rad2);
    true
}

/// The disk where cone `spot` from `apex` meets the relay's plane: its
/// centre and squared radius (`spotdisk`), or None when it does not.
fn spot_disk(relay: &Relay, spot: &Spot, apex: Vec3) -> Option<(Vec3, f64)> {
    let d = -relay.normal.dot(spot.aim);
    if d.abs() <= FTINY {
        return None;
    }
    let dist = (apex.dot(relay.normal) - relay.offset) / d;
    if dist < 0.0 {
        return None;
    }
    let r2 = spot.solid_angle * dist * dist / PI / (d * d);
    (r2 > FTINY).then(|| (apex + spot.aim * dist, r2))
}

/// The disk where beam `spot` along `dir` meets the relay's plane (`beamdisk`).
fn beam_disk(relay: &Relay, spot: &Spot, dir: Vec3) -> Option<(Vec3, f64)> {
    let d = -relay.normal.dot(dir);
    if d.abs() <= FTINY {
        return None;
    }
    let dist = (spot.aim.dot(relay.normal) - relay.offset) / d;
    let r2 = spot.solid_angle / PI / (d * d);
    (r2 > FTINY).then(|| (spot.aim + dir * dist, r2))
}

/// The circle of the lens where two circles (centres `c1`, `c2`, squared
/// radii `r1s`, `r2s`, in one plane) overlap: its centre and squared radius,
/// the smaller circle when it lies within the other, radius 0 when they do
/// not overlap (`intercircle`).
fn intersect_circles(c1: Vec3, c2: Vec3, r1s: f64, r2s: f64) -> (Vec3, f64) {
    let disp = c2 - c1;
    let d2 = disp.dot(disp);
    if r1s < r2s {
        if r2s >= r1s + d2 {
            return (c1, r1s);
        }
    } else if r1s >= r2s + d2 {
        return (c2, r2s);
    }
    let a2 = 0.25 * (2.0 * (r1s + r2s) - d2 - (r2s - r1s) * (r2s - r1s) / d2);
    if a2 <= 0.0 {
        return (c1, 0.0);
    }
    let l = ((r1s - a2) / d2).sqrt();
    (c1 + disp * l, a2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::light::{test_object as obj, test_sources};
    use crate::scene::ObjType;

    /// A 1×1 light at height 2 facing down, and a mirror in the plane
    /// x = 2 facing −x, 4 high, 4 wide, centred at (2, 0.5, 1).
    fn setup() -> (Vec<LightSource>, Relay) {
        let light = obj(ObjType::Light, "l", None, &[10.0, 10.0, 10.0]);
        let square = [0., 0., 2., 0., 1., 2., 1., 1., 2., 1., 0., 2.];
        let sources = test_sources(vec![light, obj(ObjType::Polygon, "p", Some(0), &square)]);
        let verts = [Vec3::new(2.0, -1.5, -1.0), Vec3::new(2.0, -1.5, 3.0), Vec3::new(2.0, 2.5, 3.0), Vec3::new(2.0, 2.5, -1.0)];
        (sources, Relay::of_polygon(7, 6, &verts, -Vec3::X, -2.0))
    }

    #[test]
    fn a_mirror_reflects_points_and_directions() {
        let p = Projection::mirror(-Vec3::X, -1.0);
        assert_eq!(p.point(Vec3::new(0.25, 2.0, 3.0)), Vec3::new(1.75, 2.0, 3.0));
        assert_eq!(p.vector(Vec3::new(0.25, 2.0, 3.0)), Vec3::new(-0.25, 2.0, 3.0));
        assert!(!p.is_identity());
    }

    #[test]
    fn the_image_of_a_light_is_behind_the_mirror_aimed_at_its_disk() {
        let (sources, relay) = setup();
        assert_eq!(relay.center, Vec3::new(2.0, 0.5, 1.0));
        assert_eq!(relay.radius2, 8.0);
        let proj = mirror_projection(&relay, &sources[0]).expect("the light is in front of the mirror");
        let c = make_virtual(&relay, &sources, 0, &proj, 0).expect("an image");
        let v = &c.source;
        assert_eq!(v.center, Vec3::new(3.5, 0.5, 2.0));
        assert_eq!(v.normal(), -Vec3::Z);
        assert!(v.flags.contains(SourceFlags::VIRTUAL | SourceFlags::FOLLOW | SourceFlags::FLAT));
        assert_eq!((v.obj, v.material), (7, 6));
        assert_eq!(v.virtual_of.map(|l| l.parent), Some(0));
        // The disk (radius √8) seen from 1.8 away covers more than a
        // hemisphere: no spot, the image lights everything in front.
        assert!(!v.flags.contains(SourceFlags::SPOT));
    }

    #[test]
    fn a_small_far_mirror_makes_a_spot() {
        let (sources, mut relay) = setup();
        relay.radius2 = 0.01;
        relay.center = Vec3::new(2.0, 0.5, -20.0);
        let proj = mirror_projection(&relay, &sources[0]).unwrap();
        let v = make_virtual(&relay, &sources, 0, &proj, 0).unwrap().source;
        let spot = v.spot.as_ref().expect("a spot");
        assert!(spot.solid_angle < 0.02, "{}", spot.solid_angle);
        // Toward the disk it is inside, away from it outside.
        let c = make_virtual(&relay, &sources, 0, &proj, 0).unwrap();
        let toward_image = |p: Vec3| (v.center - p).normalize();
        let through_disk = v.center + (c.disk_center - v.center) * 1.5;
        assert!(!spot.outside(through_disk, toward_image(through_disk)));
        let beside = Vec3::new(0.5, 0.5, 1.0);
        assert!(spot.outside(beside, toward_image(beside)));
    }

    #[test]
    fn a_source_behind_the_mirror_has_no_image() {
        let (sources, mut relay) = setup();
        relay.normal = Vec3::X;
        relay.offset = 2.0;
        assert!(mirror_projection(&relay, &sources[0]).is_none());
    }

    /// A redirection keeps the plane's points; when light goes on through
    /// the plane it maps a point along `old` before the plane to the line
    /// back along `new`; when it turns back, Radiance adds its reflection
    /// term to the shear (p′ = p + (n·p − offset)(h − 2n)), which we keep.
    #[test]
    fn a_redirection_is_radiance_s_shear() {
        let (n, offset) = (Vec3::new(0.0, 0.6, 0.8), 2.0);
        let on_plane = n * offset + Vec3::new(1.0, 0.8, -0.6);
        let (old, new) = (Vec3::new(0.3, -0.5, -0.8).normalize(), Vec3::new(-0.2, -0.9, -0.3).normalize());
        let p = Projection::redirection(n, offset, old, new);
        assert!((p.point(on_plane) - on_plane).length() < 1e-12);
        let along = p.point(on_plane - old) - on_plane;
        assert!(along.cross(new).length() < 1e-12 && along.dot(new) < 0.0, "{along} {new}");
        let back = -new;
        let p = Projection::redirection(n, offset, old, back);
        let h = back / back.dot(n) - old / old.dot(n);
        for q in [on_plane - old, Vec3::new(3.0, -1.0, 0.5)] {
            let expected = q + (h - 2.0 * n) * (n.dot(q) - offset);
            assert!((p.point(q) - expected).length() < 1e-12);
        }
    }

    #[test]
    fn circles_overlap_in_a_lens() {
        let (c, r2) = intersect_circles(Vec3::ZERO, Vec3::new(2.0, 0.0, 0.0), 1.0, 1.0);
        assert_eq!((c, r2), (Vec3::ZERO, 0.0));
        let (c, r2) = intersect_circles(Vec3::ZERO, Vec3::new(1.0, 0.0, 0.0), 1.0, 1.0);
        assert!((c.x - 0.5).abs() < 1e-12 && (r2 - 0.75).abs() < 1e-12, "{c} {r2}");
        let (c, r2) = intersect_circles(Vec3::ZERO, Vec3::new(0.1, 0.0, 0.0), 0.01, 1.0);
        assert_eq!((c, r2), (Vec3::ZERO, 0.01));
    }
}
