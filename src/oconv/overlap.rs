//! Which cubes an object touches (octree-file.md §6.4): the exact tests
//! oconv makes, in IEEE double arithmetic in its order, so that our trees
//! are byte-identical with real oconv's. Also the per-type geometry set-up
//! (with oconv's warnings and in-memory normalisations, §4).

use crate::error::{warning, Result};
use crate::scene::{ObjType, Object};
use crate::{Vec3, FTINY};

/// `ROOT3` as Radiance writes it.
const ROOT3: f64 = 1.732050808;

/// The answer of an overlap test.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Overlap {
    Miss,
    Hit,
    /// The cube lies wholly inside a volume (instance/mesh).
    In,
}

// Vector arithmetic in Radiance's operand order (DOT, VCROSS, VSUB).

pub fn dot(a: Vec3, b: Vec3) -> f64 {
    a.x * b.x + a.y * b.y + a.z * b.z
}

pub fn cross(a: Vec3, b: Vec3) -> Vec3 {
    Vec3::new(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x)
}

pub fn dist2(a: Vec3, b: Vec3) -> f64 {
    let d = b - a;
    dot(d, d)
}

/// Radiance's `normalize`: scales `v` to unit length, returns the old length
/// (0 for the zero vector), with its first-order shortcut near length 1.
pub fn normalize(v: &mut Vec3) -> f64 {
    let d = dot(*v, *v);
    if d == 0.0 {
        return 0.0;
    }
    let (len, f) = if d <= 1.0 + FTINY && d >= 1.0 - FTINY {
        let len = 0.5 + 0.5 * d;
        (len, 2.0 - len)
    } else {
        let len = d.sqrt();
        (len, 1.0 / len)
    };
    v.x *= f;
    v.y *= f;
    v.z *= f;
    len
}

/// Squared distance from `p` to the segment `e0 e1` (`dist2lseg`).
pub fn dist2lseg(p: Vec3, e0: Vec3, e1: Vec3) -> f64 {
    let d = dist2(e0, e1);
    let d1 = dist2(e0, p);
    let d2 = dist2(e1, p);
    if d2 > d1 {
        if d2 - d1 > d {
            return d1;
        }
    } else if d1 - d2 > d {
        return d2;
    }
    let d2 = d + d1 - d2;
    d1 - 0.25 * d2 * d2 / d
}

/// `plocate`: which faces of the box `lo..hi` (widened by ε) `p` is beyond.
/// Bits: x below 0x01, above 0x02; y 0x04/0x08; z 0x10/0x20.
pub fn locate(p: Vec3, lo: Vec3, hi: Vec3) -> u32 {
    let mut loc = 0;
    for i in 0..3 {
        if p[i] < lo[i] - FTINY {
            loc |= 1 << (2 * i);
        } else if p[i] > hi[i] + FTINY {
            loc |= 2 << (2 * i);
        }
    }
    loc
}

/// Cohen–Sutherland clip of the segment `p q` to the box: does any part
/// remain inside (with `locate`'s tolerance)?
pub fn clip(p: Vec3, q: Vec3, lo: Vec3, hi: Vec3) -> bool {
    let (mut a, mut b) = (p, q);
    let mut la = locate(a, lo, hi);
    let mut lb = locate(b, lo, hi);
    let mut tries = 6;
    loop {
        if la | lb == 0 {
            return true;
        }
        if la & lb != 0 {
            return false;
        }
        if tries == 0 {
            return false;
        }
        tries -= 1;
        if la == 0 {
            std::mem::swap(&mut a, &mut b);
            std::mem::swap(&mut la, &mut lb);
        }
        for i in 0..3 {
            let t;
            if la & (1 << (2 * i)) != 0 {
                t = (lo[i] - a[i]) / (b[i] - a[i]);
                a[i] = lo[i];
            } else if la & (2 << (2 * i)) != 0 {
                t = (hi[i] - a[i]) / (b[i] - a[i]);
                a[i] = hi[i];
            } else {
                continue;
            }
            for j in 0..3 {
                if j != i {
                    a[j] += (b[j] - a[j]) * t;
                }
            }
            break;
        }
        la = locate(a, lo, hi);
    }
}

pub(crate) fn warn_obj(o: &Object, what: &str, warn: bool) {
    if warn {
        warning(format!("{what} for {}", o.describe()));
    }
}


// ---------------------------------------------------------------- spheres

/// A sphere's centre and radius once its arguments are checked.
pub fn sphere_args(o: &Object) -> Result<(Vec3, f64)> {
    if o.rargs.len() != 4 {
        return Err(o.error("bad arguments"));
    }
    let a = &o.rargs;
    Ok((Vec3::new(a[0], a[1], a[2]), a[3]))
}

/// The first test of a sphere/bubble: a radius below −ε swaps the type and
/// the sign (with a warning); a radius of about 0 warns and never touches
/// anything (`None`).
pub fn sphere_setup(o: &mut Object, warn: bool) -> Result<Option<(Vec3, f64)>> {
    let (c, r) = sphere_args(o)?;
    if r < -FTINY {
        warn_obj(o, "negative radius", warn);
        o.otype = if o.otype == ObjType::Sphere { ObjType::Bubble } else { ObjType::Sphere };
        o.rargs[3] = -r;
        return Ok(Some((c, -r)));
    }
    if r <= FTINY {
        warn_obj(o, "zero radius", warn);
        return Ok(None);
    }
    Ok(Some((c, r)))
}

/// Sphere (centre `c`, radius `r`) against the cube (`org`, `size`).
pub fn sphere_overlap(c: Vec3, r: f64, org: Vec3, size: f64) -> Overlap {
    let d1 = ROOT3 / 2.0 * size;
    let h = size * 0.5;
    let v = Vec3::new(org.x + h - c.x, org.y + h - c.y, org.z + h - c.z);
    let d2 = dot(v, v);
    if d2 > (r + d1 + FTINY) * (r + d1 + FTINY) {
        return Overlap::Miss;
    }
    if d1 < r {
        if d2 < (r - d1 - FTINY) * (r - d1 - FTINY) {
            return Overlap::Miss;
        }
        if d2 < (r + FTINY) * (r + FTINY) {
            return Overlap::Hit;
        }
    }
    let mut q = Vec3::ZERO;
    for i in 0..3 {
        q[i] = if c[i] < org[i] {
            org[i] - c[i]
        } else if c[i] > org[i] + size {
            c[i] - (org[i] + size)
        } else {
            0.0
        };
    }
    if dot(q, q) <= (r + FTINY) * (r + FTINY) { Overlap::Hit } else { Overlap::Miss }
}

// ---------------------------------------------------------------- polygons

/// Radiance allows vertices this far off the polygon's plane.
const VERTEPS: f64 = 1e-5;

/// A polygon's vertices, up to four kept in place (most polygons of big
/// scenes are triangles or quads: one fewer allocation and pointer to
/// follow in every overlap test).
#[derive(Clone, Debug)]
pub enum Verts {
    Few(u8, [Vec3; 4]),
    Many(Vec<Vec3>),
}

impl From<Vec<Vec3>> for Verts {
    fn from(v: Vec<Vec3>) -> Verts {
        if v.len() <= 4 {
            let mut few = [Vec3::ZERO; 4];
            few[..v.len()].copy_from_slice(&v);
            Verts::Few(v.len() as u8, few)
        } else {
            Verts::Many(v)
        }
    }
}

impl std::ops::Deref for Verts {
    type Target = [Vec3];
    fn deref(&self) -> &[Vec3] {
        match self {
            Verts::Few(n, v) => &v[..*n as usize],
            Verts::Many(v) => v,
        }
    }
}

/// A polygon as `getface` prepares it.
#[derive(Clone, Debug)]
pub struct Face {
    pub verts: Verts,
    pub norm: Vec3,
    pub offset: f64,
    /// Half the length of the un-normalised normal sum; 0 for degenerate.
    pub area: f64,
    /// The normal's dominant axis.
    pub ax: usize,
}

/// Set up a polygon: drop a repeated last vertex, normal, offset, axis;
/// warns "zero area" and "non-planar vertex" as oconv does.
pub fn face_setup(o: &Object, warn: bool) -> Result<Face> {
    let (f, warning) = face_prepare(o)?;
    if let Some(w) = warning {
        warn_obj(o, w, warn);
    }
    Ok(f)
}

/// `face_setup` without giving its warning: the face and the warning due.
pub fn face_prepare(o: &Object) -> Result<(Face, Option<&'static str>)> {
    let n = o.rargs.len();
    if n < 9 || n % 3 != 0 {
        return Err(o.error("bad # arguments"));
    }
    let mut verts: Vec<Vec3> =
        o.rargs.chunks(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect();
    if verts.len() > 3 && dist2(verts[0], verts[verts.len() - 1]) <= FTINY * FTINY {
        verts.pop();
    }
    let nv = verts.len();
    let mut norm = Vec3::ZERO;
    let mut v1 = verts[1] - verts[0];
    for v in &verts[2..] {
        let v2 = *v - verts[0];
        let c = cross(v1, v2);
        norm.x += c.x;
        norm.y += c.y;
        norm.z += c.z;
        v1 = v2;
    }
    let area = normalize(&mut norm);
    if area == 0.0 {
        return Ok((Face { verts: verts.into(), norm, offset: 0.0, area: 0.0, ax: 0 }, Some("zero area")));
    }
    let mut offset = dot(norm, verts[0]);
    let smalloff = offset.abs() <= VERTEPS;
    let mut badvert = false;
    for (i, v) in verts.iter().enumerate().skip(1) {
        let d1 = dot(norm, *v);
        let fi = i as f64;
        badvert |= if smalloff {
            (d1 - offset / fi).abs() > VERTEPS
        } else {
            (1.0 - d1 * fi / offset).abs() > VERTEPS
        };
        offset += d1;
    }
    offset /= nv as f64;
    let warning = (nv > 3 && badvert).then_some("non-planar vertex");
    let ax = crate::geometry::polygon::dominant_axis(norm);
    Ok((Face { verts: verts.into(), norm, offset, area: area * 0.5, ax }, warning))
}

/// Is `p` (on the polygon's plane) inside the polygon (`inface`)?
pub fn in_face(p: Vec3, f: &Face) -> bool {
    crate::geometry::polygon::inside_polygon(&f.verts, f.ax, p)
}

/// Polygon against the cube.
pub fn face_overlap(f: &Face, org: Vec3, size: f64) -> Overlap {
    if f.area == 0.0 {
        return Overlap::Miss;
    }
    let lo = Vec3::new(org.x - FTINY, org.y - FTINY, org.z - FTINY);
    let hi = Vec3::new(lo.x + size + 2.0 * FTINY, lo.y + size + 2.0 * FTINY, lo.z + size + 2.0 * FTINY);
    let mut vloc = 0x3f;
    for &v in f.verts.iter() {
        let l = locate(v, lo, hi);
        if l == 0 {
            return Overlap::Hit;
        }
        vloc &= l;
    }
    if vloc != 0 {
        return Overlap::Miss;
    }
    let n = f.verts.len();
    for i in 0..n {
        if clip(f.verts[i], f.verts[(i + 1) % n], lo, hi) {
            return Overlap::Hit;
        }
    }
    let mut a = Vec3::ZERO;
    let mut b = Vec3::ZERO;
    for j in 0..3 {
        if f.norm[j] > 0.0 {
            a[j] = lo[j];
            b[j] = hi[j];
        } else {
            a[j] = hi[j];
            b[j] = lo[j];
        }
    }
    let d1 = dot(a, f.norm) - f.offset;
    if d1 > FTINY {
        return Overlap::Miss;
    }
    let d2 = dot(b, f.norm) - f.offset;
    if d2 < -FTINY {
        return Overlap::Miss;
    }
    let mut q = Vec3::ZERO;
    for j in 0..3 {
        q[j] = (a[j] * d2 - b[j] * d1) / (d2 - d1);
    }
    if in_face(q, f) { Overlap::Hit } else { Overlap::Miss }
}

/// Which of the eight children of the cube (`org`, `size`) the polygon may
/// touch: bit `i` is clear only when `face_overlap` of child `i` misses by
/// its first check (every vertex beyond one face of the child's box), found
/// here for all children with one pass over the vertices.
pub fn face_kid_mask(f: &Face, org: Vec3, size: f64) -> u8 {
    let v = &*f.verts;
    let (mut min, mut max) = (v[0], v[0]);
    let mut sum = 0.0;
    for p in v {
        for j in 0..3 {
            min[j] = if p[j] < min[j] { p[j] } else { min[j] };
            max[j] = if p[j] > max[j] { p[j] } else { max[j] };
            sum += p[j];
        }
    }
    if !sum.is_finite() {
        // A NaN compares false with every bound: leave it to the exact test.
        return 0xff;
    }
    let h = size * 0.5;
    // The children allowed by each axis's lower and upper half.
    const HALVES: [[u8; 2]; 3] = [[0x55, 0xaa], [0x33, 0xcc], [0x0f, 0xf0]];
    let mut mask = 0xff;
    for j in 0..3 {
        let mut allowed = 0;
        for (side, o) in [org[j], org[j] + h].into_iter().enumerate() {
            // The bounds `locate` applies in `face_overlap` of that child:
            // every vertex below, or every vertex above, misses.
            let lo = o - FTINY;
            let hi = lo + h + 2.0 * FTINY;
            let (below, above) = (lo - FTINY, hi + FTINY);
            let all_below = max[j] < below;
            let all_above = min[j] >= below && min[j] > above;
            if !(all_below || all_above) {
                allowed |= HALVES[j][side];
            }
        }
        mask &= allowed;
    }
    mask
}

// ---------------------------------------------------------------- cones

/// A cone, cup, cylinder, tube or ring as `getcone` prepares it: the end
/// with the smaller radius first, and the unit axis (ring: normal).
#[derive(Clone, Debug)]
pub struct Cone {
    pub p0: Vec3,
    pub p1: Vec3,
    pub r0: f64,
    pub r1: f64,
    pub axis: Vec3,
    pub ring: bool,
}

/// `getcone`: check and normalise the arguments in place (negative radii
/// swap cone↔cup and cylinder↔tube, equal radii make a cone a cylinder);
/// `None` for a degenerate one, with its warning. Like oconv, a degenerate
/// cone is set up (and warned about) again each time it is asked for.
pub fn cone_setup(o: &mut Object, warn: bool) -> Result<Option<Cone>> {
    use ObjType::{Cylinder, Cup, Ring, Tube};
    let t = o.otype;
    let (i0, i1, ir0, ir1);
    if t == Cylinder || t == Tube {
        if o.rargs.len() != 7 {
            return Err(o.error("bad # arguments"));
        }
        let r = o.rargs[6];
        if r < -FTINY {
            warn_obj(o, "negative radius", warn);
            o.otype = if t == Cylinder { Tube } else { Cylinder };
            o.rargs[6] = -r;
        } else if r <= FTINY {
            warn_obj(o, "illegal radii", warn);
            return Ok(None);
        }
        (i0, i1, ir0, ir1) = (0, 3, 6, 6);
    } else {
        if o.rargs.len() != 8 {
            return Err(o.error("bad # arguments"));
        }
        let sgn = |r: f64| -> f64 {
            if r < -FTINY {
                -1.0
            } else if r > FTINY {
                1.0
            } else {
                0.0
            }
        };
        let (s0, s1) = (sgn(o.rargs[6]), sgn(o.rargs[7]));
        if s0 + s1 == 0.0 {
            warn_obj(o, "illegal radii", warn);
            return Ok(None);
        }
        if s0 < 0.0 || s1 < 0.0 {
            if t == Ring {
                // 6.0a: a ring with a negative radius is degenerate.
                warn_obj(o, "illegal radii", warn);
                return Ok(None);
            }
            warn_obj(o, "negative radii", warn);
            o.otype = if t == ObjType::Cone { Cup } else { ObjType::Cone };
        }
        o.rargs[6] *= s0;
        o.rargs[7] *= s1;
        let ring = t == Ring;
        if o.rargs[7] - o.rargs[6] > FTINY {
            (i0, i1, ir0, ir1) = if ring { (0, 0, 6, 7) } else { (0, 3, 6, 7) };
        } else if o.rargs[6] - o.rargs[7] > FTINY {
            (i0, i1, ir0, ir1) = if ring { (0, 0, 7, 6) } else { (3, 0, 7, 6) };
        } else {
            if ring {
                warn_obj(o, "illegal radii", warn);
                return Ok(None);
            }
            o.otype = if o.otype == ObjType::Cone { Cylinder } else { Tube };
            o.rargs.truncate(7);
            (i0, i1, ir0, ir1) = (0, 3, 6, 6);
        }
    }
    let a = &o.rargs;
    let pt = |i: usize| Vec3::new(a[i], a[i + 1], a[i + 2]);
    let ring = o.otype == Ring;
    let (p0, p1) = (pt(i0), pt(i1));
    let mut axis = if ring { pt(3) } else { p1 - p0 };
    if normalize(&mut axis) == 0.0 {
        warn_obj(o, "unknown orientation", warn);
        return Ok(None);
    }
    Ok(Some(Cone { p0, p1, r0: a[ir0], r1: a[ir1], axis, ring }))
}

/// Cone family against the cube; recursive, down to `mincusize`.
pub fn cone_overlap(co: &Cone, org: Vec3, size: f64, mincusize: f64) -> Overlap {
    let h = size * 0.5;
    let m = Vec3::new(org.x + h, org.y + h, org.z + h);
    let r = h * ROOT3;
    let mut v = m - co.p0;
    let d = dot(v, co.axis);
    v.x -= d * co.axis.x;
    v.y -= d * co.axis.y;
    v.z -= d * co.axis.z;
    if normalize(&mut v) != 0.0 {
        let e0 = Vec3::new(co.r0 * v.x + co.p0.x, co.r0 * v.y + co.p0.y, co.r0 * v.z + co.p0.z);
        let e1 = Vec3::new(co.r1 * v.x + co.p1.x, co.r1 * v.y + co.p1.y, co.r1 * v.z + co.p1.z);
        if dist2lseg(m, e0, e1) > (r + FTINY) * (r + FTINY) {
            return Overlap::Miss;
        }
        let hi = Vec3::new(org.x + size, org.y + size, org.z + size);
        if clip(e0, e1, org, hi) {
            return Overlap::Hit;
        }
    }
    if h < mincusize {
        return Overlap::Hit;
    }
    for j in 0..8 {
        let (ko, ks) = crate::io::octree::child_cube(org, size, j);
        if cone_overlap(co, ko, ks, mincusize) != Overlap::Miss {
            return Overlap::Hit;
        }
    }
    Overlap::Miss
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Location;

    fn obj(t: ObjType, r: &[f64]) -> Object {
        Object {
            otype: t,
            name: "x".into(),
            modifier: None,
            sargs: Box::default(),
            rargs: r.to_vec(),
            loc: Location::new("t", 1),
        }
    }

    #[test]
    fn clip_accepts_crossing_segments_only() {
        let (lo, hi) = (Vec3::ZERO, Vec3::ONE);
        assert!(clip(Vec3::new(-1.0, 0.5, 0.5), Vec3::new(2.0, 0.5, 0.5), lo, hi));
        assert!(!clip(Vec3::new(-1.0, 2.0, 0.5), Vec3::new(2.0, 2.0, 0.5), lo, hi));
        assert!(!clip(Vec3::new(-1.0, 0.6, 0.5), Vec3::new(0.6, -1.0, 0.5), lo, hi));
        assert_eq!(locate(Vec3::new(-1.0, 2.0, 0.5), lo, hi), 0x01 | 0x08);
    }

    #[test]
    fn sphere_cases() {
        let c = Vec3::ZERO;
        assert_eq!(sphere_overlap(c, 1.0, Vec3::splat(-1.0), 2.0), Overlap::Hit);
        assert_eq!(sphere_overlap(c, 1.0, Vec3::splat(2.0), 1.0), Overlap::Miss);
        // A small cube deep inside the sphere does not touch its surface.
        assert_eq!(sphere_overlap(c, 10.0, Vec3::splat(-0.5), 1.0), Overlap::Miss);
        // Near a corner: bounding spheres meet but the cube misses.
        assert_eq!(sphere_overlap(c, 1.0, Vec3::splat(0.7), 1.0), Overlap::Miss);
    }

    #[test]
    fn spheres_with_negative_radius_become_bubbles() {
        let mut o = obj(ObjType::Sphere, &[0.0, 0.0, 0.0, -2.0]);
        let g = sphere_setup(&mut o, false).unwrap();
        assert_eq!(g, Some((Vec3::ZERO, 2.0)));
        assert_eq!(o.otype, ObjType::Bubble);
        assert_eq!(o.rargs[3], 2.0);
        let mut z = obj(ObjType::Sphere, &[0.0, 0.0, 0.0, 0.0]);
        assert_eq!(sphere_setup(&mut z, false).unwrap(), None);
        assert!(sphere_setup(&mut obj(ObjType::Sphere, &[0.0; 3]), false).is_err());
    }

    #[test]
    fn polygon_inside_and_overlap() {
        // Concave L shape in the z = 0 plane.
        let l = [0., 0., 0., 2., 0., 0., 2., 1., 0., 1., 1., 0., 1., 2., 0., 0., 2., 0.];
        let f = face_setup(&obj(ObjType::Polygon, &l), false).unwrap();
        assert_eq!(f.ax, 2);
        assert!((f.area - 3.0).abs() < 1e-12);
        assert!(in_face(Vec3::new(0.5, 0.5, 0.0), &f));
        assert!(!in_face(Vec3::new(1.5, 1.5, 0.0), &f));
        assert_eq!(face_overlap(&f, Vec3::new(1.3, 1.3, -0.1), 0.5), Overlap::Miss);
        assert_eq!(face_overlap(&f, Vec3::new(0.2, 0.2, -0.1), 0.5), Overlap::Hit);
        // A large cube around a small polygon: the plane cut test decides.
        let tri = [0., 0., 0., 1., 0., 0., 0., 1., 0.];
        let t = face_setup(&obj(ObjType::Polygon, &tri), false).unwrap();
        assert_eq!(face_overlap(&t, Vec3::new(0.1, 0.1, -0.1), 0.2), Overlap::Hit);
        assert_eq!(face_overlap(&t, Vec3::new(0.7, 0.7, -0.1), 0.2), Overlap::Miss);
    }

    #[test]
    fn repeated_last_vertex_is_dropped() {
        let sq = [0., 0., 0., 1., 0., 0., 1., 1., 0., 0., 1., 0., 0., 0., 0.];
        let f = face_setup(&obj(ObjType::Polygon, &sq), false).unwrap();
        assert_eq!(f.verts.len(), 4);
        let flat = [0., 0., 0., 1., 0., 0., 2., 0., 0.];
        assert_eq!(face_setup(&obj(ObjType::Polygon, &flat), false).unwrap().area, 0.0);
        assert!(face_setup(&obj(ObjType::Polygon, &flat[..8]), false).is_err());
    }

    #[test]
    fn cone_normalisation() {
        let mut c = obj(ObjType::Cone, &[0., 0., 0., 0., 0., 1., 2., 1.]);
        let g = cone_setup(&mut c, false).unwrap().unwrap();
        assert_eq!((g.p0, g.r0, g.r1), (Vec3::new(0., 0., 1.), 1.0, 2.0));
        assert_eq!(g.axis, Vec3::new(0., 0., -1.));
        let mut e = obj(ObjType::Cone, &[0., 0., 0., 0., 0., 1., -1., -1.]);
        cone_setup(&mut e, false).unwrap().unwrap();
        assert_eq!((e.otype, e.rargs.len(), e.rargs[6]), (ObjType::Tube, 7, 1.0));
        let mut t = obj(ObjType::Cylinder, &[0., 0., 0., 0., 0., 1., -1.]);
        cone_setup(&mut t, false).unwrap().unwrap();
        assert_eq!(t.otype, ObjType::Tube);
        let mut r = obj(ObjType::Ring, &[0., 0., 0., 0., 0., 1., -1., -2.]);
        assert!(cone_setup(&mut r, false).unwrap().is_none());
        let mut r = obj(ObjType::Ring, &[0., 0., 0., 0., 0., 1., 1., 1.]);
        assert!(cone_setup(&mut r, false).unwrap().is_none());
        let mut z = obj(ObjType::Cone, &[1., 1., 1., 1., 1., 1., 0., 1.]);
        assert!(cone_setup(&mut z, false).unwrap().is_none());
    }

    #[test]
    fn cone_overlap_cases() {
        let mut c = obj(ObjType::Cylinder, &[0., 0., -1., 0., 0., 1., 1.]);
        let g = cone_setup(&mut c, false).unwrap().unwrap();
        assert_eq!(cone_overlap(&g, Vec3::new(0.9, -0.1, -0.1), 0.2, 0.01), Overlap::Hit);
        assert_eq!(cone_overlap(&g, Vec3::new(-0.2, -0.2, -0.2), 0.4, 0.01), Overlap::Miss);
        assert_eq!(cone_overlap(&g, Vec3::new(3.0, 3.0, 3.0), 0.4, 0.01), Overlap::Miss);
    }
}
