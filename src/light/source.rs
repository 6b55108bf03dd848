//! Which objects become light sources, and each source's sampling geometry
//! (`scene-language.md` §3.9 "which objects become sources" and the §3.10
//! table; Radiance's `marksources` and `setsource` functions).

use std::f64::consts::PI;
use std::ops::{BitOr, BitOrAssign};
use std::sync::atomic::{AtomicBool, Ordering::Relaxed};

use super::{f32r, normalize};
use crate::error::{Result, warning};
use crate::scene::{Class, ObjIndex, ObjType, Object, Scene};
use crate::{FTINY, Vec3};

/// A source's flags, with Radiance's bit values.
#[derive(Clone, Copy, PartialEq, Eq, Default, Debug, Hash)]
pub struct SourceFlags(pub u32);

impl SourceFlags {
    /// At infinity: `center` is a unit direction.
    pub const DISTANT: SourceFlags = SourceFlags(0o1);
    /// Never sampled (distant glows, misaimed spotlights).
    pub const SKIP: SourceFlags = SourceFlags(0o2);
    /// A glow: lights only points within `max_radius`.
    pub const PROX: SourceFlags = SourceFlags(0o4);
    pub const SPOT: SourceFlags = SourceFlags(0o10);
    pub const VIRTUAL: SourceFlags = SourceFlags(0o20);
    /// Polygon or ring: `axes[2]` is the unit normal.
    pub const FLAT: SourceFlags = SourceFlags(0o40);
    /// Ring, sphere or distant disk: samples are warped into the disk.
    pub const CIRCULAR: SourceFlags = SourceFlags(0o100);
    pub const CYLINDER: SourceFlags = SourceFlags(0o200);
    /// Shadow rays must follow the whole path (virtual sources).
    pub const FOLLOW: SourceFlags = SourceFlags(0o400);

    pub const fn empty() -> SourceFlags {
        SourceFlags(0)
    }

    /// All of `other`'s bits are set.
    pub fn contains(self, other: SourceFlags) -> bool {
        self.0 & other.0 == other.0
    }

    /// Any of `other`'s bits is set.
    pub fn intersects(self, other: SourceFlags) -> bool {
        self.0 & other.0 != 0
    }
}

impl BitOr for SourceFlags {
    type Output = SourceFlags;
    fn bitor(self, rhs: SourceFlags) -> SourceFlags {
        SourceFlags(self.0 | rhs.0)
    }
}

impl BitOrAssign for SourceFlags {
    fn bitor_assign(&mut self, rhs: SourceFlags) {
        self.0 |= rhs.0;
    }
}

/// A spotlight's cone, as Radiance's `SPOT` holds it.
#[derive(Clone, Debug, PartialEq)]
pub struct Spot {
    /// Solid angle of the cone, 2π(1 − cos(angle/2)), in single precision
    /// as Radiance stores it (its `siz`).
    pub solid_angle: f64,
    /// Unit direction the light is aimed in.
    pub aim: Vec3,
    /// Length of the aim vector as given (single precision); negative marks
    /// a beam of a distant virtual source whose `aim` is a point.
    pub focal_length: f64,
}

impl Spot {
    /// The spot of a `spotlight` material: `r g b angle ax ay az`.
    pub fn from_material(m: &Object) -> Result<Spot> {
        let a = &m.rargs;
        if a[3] <= FTINY {
            return Err(m.error("zero angle"));
        }
        let solid_angle = f32r(2.0 * PI * (1.0 - (PI / 180.0 / 2.0 * a[3]).cos()));
        let (aim, len) = normalize(Vec3::new(a[4], a[5], a[6]));
        if len == 0.0 {
            return Err(m.error("zero focus vector"));
        }
        Ok(Spot {
            solid_angle,
            aim,
            focal_length: f32r(len),
        })
    }

    /// Whether a ray from `origin` in unit direction `dir` (toward the
    /// source) lies outside the cone (Radiance's `spotout`).
    pub fn outside(&self, origin: Vec3, dir: Vec3) -> bool {
        if self.focal_length < -FTINY {
            let vd = self.aim - origin;
            let d = dir.dot(vd);
            let d = vd.dot(vd) - d * d;
            return PI * d > self.solid_angle;
        }
        self.solid_angle < 2.0 * PI * (1.0 + self.aim.dot(dir))
    }

    /// Whether any of the cone lies in front of a flat source with unit
    /// normal `normal` (Radiance's `checkspot`).
    pub(crate) fn in_front_of(&self, normal: Vec3) -> bool {
        let d = self.aim.dot(normal);
        if d > FTINY {
            return true;
        }
        let d1 = 1.0 - self.solid_angle / (2.0 * PI);
        1.0 - FTINY - d * d < d1 * d1
    }
}

/// Shadow-test statistics of a source. They start at Radiance's 1 hit in
/// 2 tests (an initial hit probability of ½). Each rendering thread keeps
/// its own, so shadow tests never contend for a shared counter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HitStats {
    ntests: u64,
    nhits: u64,
}

impl HitStats {
    pub fn new() -> HitStats {
        HitStats { ntests: 2, nhits: 1 }
    }

    /// Count one shadow test; both counts are halved (after the count)
    /// when the test count was past Radiance's 0xfffffff0 limit.
    pub fn record_test(&mut self) {
        let before = self.ntests;
        self.ntests += 1;
        if before > 0xffff_fff0 {
            self.ntests >>= 1;
            self.nhits >>= 1;
        }
    }

    /// Count one shadow test that reached the source.
    pub fn record_hit(&mut self) {
        self.nhits += 1;
    }

    pub fn tests(&self) -> u64 {
        self.ntests
    }

    pub fn hits(&self) -> u64 {
        self.nhits
    }

    /// hits / tests, the weight `direct()` gives untested samples.
    pub fn hit_ratio(&self) -> f64 {
        self.nhits as f64 / self.ntests as f64
    }
}

impl Default for HitStats {
    fn default() -> HitStats {
        HitStats::new()
    }
}

/// Radiance's required aim success per failure (`AIMREQT`).
const AIMREQT: i64 = 100;

/// Aiming statistics for the "aiming failure" warning (Radiance's
/// `sa.success`): the warning is given on the first miss after the
/// leniency (one miss for most sources, three for cylinders) is used up,
/// each miss costing [`AIMREQT`] hits. Each rendering thread counts in a
/// counter of its own (as each of rtrace -n's processes does), starting at
/// [`start`](AimStats::start); the warning is given once per source.
#[derive(Debug)]
pub struct AimStats {
    start: i64,
    warned: AtomicBool,
}

impl AimStats {
    fn new(leniency: i64) -> AimStats {
        AimStats { start: (leniency + 1) * AIMREQT - 1, warned: AtomicBool::new(false) }
    }

    /// Where a thread's counter starts.
    pub fn start(&self) -> i64 {
        self.start
    }

    /// Record on a thread's counter `success` whether a ray aimed at the
    /// source hit it. Returns true exactly when the caller should warn
    /// `aiming failure for light source "name"`.
    pub fn record(&self, success: &mut i64, hit: bool) -> bool {
        if *success < 0 {
            return false;
        }
        if hit {
            *success += 1;
            return false;
        }
        *success -= AIMREQT;
        *success < 0 && !self.warned.swap(true, Relaxed)
    }
}

impl Clone for AimStats {
    fn clone(&self) -> AimStats {
        AimStats { start: self.start, warned: AtomicBool::new(self.warned.load(Relaxed)) }
    }
}

/// One light source (Radiance's `SRCREC`).
#[derive(Clone, Debug)]
pub struct LightSource {
    /// The surface: polygon, sphere, ring, cylinder or source.
    pub obj: ObjIndex,
    /// The emitting material, after alias resolution.
    pub material: ObjIndex,
    pub flags: SourceFlags,
    /// Centre, or unit direction for distant sources (`sloc`).
    pub center: Vec3,
    /// Half-extent vectors U, V, W (`ss`); for flat sources W is the unit
    /// normal; for distant sources W is zero.
    pub axes: [Vec3; 3],
    /// Area, or solid angle for distant sources (`ss2`, single precision).
    pub area: f64,
    /// Largest distance from the centre to the surface (`srad`, single
    /// precision; approximate for distant sources).
    pub radius: f64,
    /// A glow's reach (`PROX`); 0 otherwise.
    pub max_radius: f64,
    pub spot: Option<Spot>,
    /// The material is an `illum` with no (or a `void`) alternate.
    pub transparent_illum: bool,
    pub aim_stats: AimStats,
    /// For a parallelogram polygon: where in its frame a sample is
    /// certainly inside the polygon.
    pub frame_inside: Option<FrameInside>,
    /// For a virtual source, the source it is an image of and the plane
    /// of the surface that relays it (`sa.sv`; `obj` is that surface).
    pub virtual_of: Option<super::virtual_source::VirtualLink>,
}

/// How far inside a parallelogram source a point of its sampling frame
/// certainly is. The frame of a four-sided polygon is the parallelogram
/// centre ± U ± V; a frame point (a, b) lies at least
/// (1 − max(|a|, |b|))·`reach` from the frame's edges in its plane, and the
/// polygon's edges and plane are within `slack` of the frame's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameInside {
    /// |U × V| / max(|U|, |V|): the frame's inset per unit of 1 − max(|a|, |b|).
    pub reach: f64,
    /// The corners' mismatch |v0 + v2 − v1 − v3| plus the vertices'
    /// largest distance from the plane of the normal through the centre.
    pub slack: f64,
    /// The vertices' largest coordinate magnitude (what rounding scales with).
    pub scale: f64,
}

impl FrameInside {
    /// Of a quadrilateral with frame `center`, `u`, `v` and unit `normal`.
    fn of(verts: &[Vec3], center: Vec3, u: Vec3, v: Vec3, normal: Vec3) -> Option<FrameInside> {
        let [v0, v1, v2, v3] = verts else { return None };
        let reach = u.cross(v).length() / u.length().max(v.length());
        let off_plane = verts.iter().map(|p| (*p - center).dot(normal).abs()).fold(0.0, f64::max);
        let slack = (*v0 + *v2 - *v1 - *v3).length() + off_plane;
        let scale = verts.iter().map(|p| p.abs().max_element()).fold(0.0, f64::max);
        (reach > 0.0 && reach.is_finite() && slack.is_finite()).then_some(FrameInside { reach, slack, scale })
    }

    /// Is the frame point `pos` (a, b, 0), seen from `point` at distance
    /// `d` along unit `dir` with cosine `cos` to the normal, certainly
    /// inside the polygon where that ray meets the polygon's plane? Its
    /// inset must beat the slack and the rounding of the ray's hit point
    /// (bounded by 1e-9 of the coordinates, some 10^7 times the rounding
    /// of double arithmetic) with room to spare, both magnified by
    /// 1/cos along the plane.
    pub fn holds(&self, pos: [f64; 3], point: Vec3, d: f64, cos: f64) -> bool {
        let inset = 1.0 - pos[0].abs().max(pos[1].abs());
        let rounding = 1e-9 * (1.0 + self.scale + point.abs().max_element() + d);
        pos[2] == 0.0 && inset > 0.0 && cos > 0.0 && inset * self.reach * cos > 4.0 * (self.slack + rounding)
    }
}

impl LightSource {
    /// A source of `flags` with nothing set yet; `collect_sources` fills
    /// in the objects.
    fn new(flags: SourceFlags, leniency: i64) -> LightSource {
        LightSource {
            obj: 0,
            material: 0,
            flags,
            center: Vec3::ZERO,
            axes: [Vec3::ZERO; 3],
            area: 0.0,
            radius: 0.0,
            max_radius: 0.0,
            spot: None,
            transparent_illum: false,
            aim_stats: AimStats::new(leniency),
            frame_inside: None,
            virtual_of: None,
        }
    }

    /// The unit normal of a flat source (`snorm`).
    pub fn normal(&self) -> Vec3 {
        self.axes[2]
    }
}

/// The random numbers `-u+` uses for perpendiculars, or `None` for `-u-`.
type PerpRand<'r, 'o> = Option<&'r mut (dyn FnMut() -> f64 + 'o)>;

/// Scan the scene in object order and make every source, with `-u-`
/// (deterministic) perpendiculars. `material_of(obj)` gives the material
/// that shades a surface after alias resolution.
pub fn collect_sources(
    scene: &Scene,
    material_of: &dyn Fn(ObjIndex) -> Option<ObjIndex>,
) -> Result<Vec<LightSource>> {
    collect_sources_with(scene, material_of, None)
}

/// As [`collect_sources`]; with `perp_rand` (uniform numbers in [0,1)) the
/// perpendiculars that orient rings, distant sources, cylinders and
/// polygons of other than 3 or 4 vertices are randomised as `-u+` does.
pub fn collect_sources_with(
    scene: &Scene,
    material_of: &dyn Fn(ObjIndex) -> Option<ObjIndex>,
    mut perp_rand: PerpRand<'_, '_>,
) -> Result<Vec<LightSource>> {
    let mut sources = Vec::new();
    for (i, o) in scene.objects.iter().enumerate() {
        if o.otype.class() != Class::Surface || o.modifier.is_none() {
            continue;
        }
        let Some(mi) = material_of(i) else { continue };
        let Some(m) = scene.objects.get(mi) else {
            continue;
        };
        if !m.otype.is_emitter() {
            continue;
        }
        let nargs = match m.otype {
            ObjType::Glow => 4,
            ObjType::Spotlight => 7,
            _ => 3,
        };
        let a = real_args(m, nargs, "bad # arguments")?;
        if a[0] <= FTINY && a[1] <= FTINY && a[2] <= FTINY {
            continue;
        }
        if m.otype == ObjType::Glow && o.otype != ObjType::Source && a[3] <= FTINY {
            continue;
        }
        let rand = perp_rand.as_deref_mut();
        let mut src = match o.otype {
            ObjType::Polygon => polygon_source(o, rand)?,
            ObjType::Source => distant_source(o, rand)?,
            ObjType::Sphere => sphere_source(o)?,
            ObjType::Ring => ring_source(o, rand)?,
            ObjType::Cylinder => cylinder_source(o, rand)?,
            _ => return Err(o.error("illegal material")),
        };
        (src.obj, src.material) = (i, mi);
        match m.otype {
            ObjType::Glow => {
                src.flags |= SourceFlags::PROX;
                src.max_radius = f32r(a[3]);
                if src.flags.contains(SourceFlags::DISTANT) {
                    src.flags |= SourceFlags::SKIP;
                }
            }
            ObjType::Spotlight => {
                if src.flags.contains(SourceFlags::DISTANT) {
                    warning(format!(
                        "distant source is a spotlight for {}",
                        o.describe()
                    ));
                }
                src.flags |= SourceFlags::SPOT;
                let spot = Spot::from_material(m)?;
                if src.flags.contains(SourceFlags::FLAT) && !spot.in_front_of(src.normal()) {
                    warning(format!("invalid spotlight direction for {}", o.describe()));
                    src.flags |= SourceFlags::SKIP;
                }
                src.spot = Some(spot);
            }
            _ => {}
        }
        src.transparent_illum =
            m.otype == ObjType::Illum && m.sargs.first().is_none_or(|alt| alt == "void");
        sources.push(src);
    }
    Ok(sources)
}

/// `msg for type "name"`, as Radiance's `objerror` words it.

/// `o`'s real arguments, which must number `n` (else the error `msg`).
fn real_args<'a>(o: &'a Object, n: usize, msg: &str) -> Result<&'a [f64]> {
    if o.rargs.len() == n {
        Ok(&o.rargs)
    } else {
        Err(o.error(msg))
    }
}

/// A unit vector perpendicular to the unit vector `v` (Radiance's
/// `getperpendicular`): crossed from the last coordinate axis (in a
/// random order with `rand`) whose component of `v` is within ±0.6.
fn perpendicular(v: Vec3, rand: PerpRand<'_, '_>) -> Vec3 {
    let mut v1 = [0.0; 3];
    let mut ord = [0, 1, 2];
    if let Some(rand) = rand {
        for c in &mut v1 {
            *c = 0.5 - rand();
        }
        ord = match ((rand() * 6.0) as usize).min(5) {
            0 => [0, 1, 2],
            1 => [0, 2, 1],
            2 => [1, 0, 2],
            3 => [1, 2, 0],
            4 => [2, 0, 1],
            _ => [2, 1, 0],
        };
    }
    let Some(&axis) = ord.iter().rev().find(|&&k| -0.6 < v[k] && v[k] < 0.6) else {
        return Vec3::ZERO;
    };
    v1[axis] = 1.0;
    normalize(Vec3::from_array(v1).cross(v)).0
}

/// U from a perpendicular scaled to half the side of a square of the
/// source's area, V = n × U (Radiance's `setflatss`).
fn set_flat_axes(src: &mut LightSource, rand: PerpRand<'_, '_>) {
    let n = src.axes[2];
    let u = perpendicular(n, rand) * (0.5 * src.area.sqrt());
    src.axes[0] = u;
    src.axes[1] = n.cross(u);
}

/// A polygon's vertices, normal and area as Radiance's `getface` makes
/// them (`scene-language.md` §2.1), with the point-in-polygon test.
// TODO(merge): the same normalisation lives in geometry's Polygon.
#[derive(Clone, Debug)]
pub(crate) struct Face {
    pub verts: Vec<Vec3>,
    pub normal: Vec3,
    pub area: f64,
    /// The coordinate axis closest to the normal (dropped for inside tests).
    pub ax: usize,
}

impl Face {
    pub fn new(o: &Object) -> Result<Face> {
        let a = &o.rargs;
        if a.len() < 9 || !a.len().is_multiple_of(3) {
            return Err(o.error("bad # arguments"));
        }
        let mut verts: Vec<Vec3> = a.chunks_exact(3).map(Vec3::from_slice).collect();
        let n = verts.len();
        if n > 3 && verts[0].distance_squared(verts[n - 1]) <= FTINY * FTINY {
            verts.pop();
        }
        let mut sum = Vec3::ZERO;
        let mut v1 = verts[1] - verts[0];
        for v in &verts[2..] {
            let v2 = *v - verts[0];
            sum += v1.cross(v2);
            v1 = v2;
        }
        let (normal, len) = normalize(sum);
        let ax = crate::geometry::polygon::dominant_axis(normal);
        Ok(Face {
            verts,
            normal,
            area: 0.5 * len,
            ax,
        })
    }

    /// Whether `p` (assumed in the plane) is inside, edges included.
    pub fn contains(&self, p: Vec3) -> bool {
        crate::geometry::polygon::inside_polygon(&self.verts, self.ax, p)
    }
}

/// Squared distance from `p` to the line through `a` and `b`.
fn dist2_line(p: Vec3, a: Vec3, b: Vec3) -> f64 {
    let d = a.distance_squared(b);
    let d1 = a.distance_squared(p);
    let d2 = d + d1 - b.distance_squared(p);
    d1 - 0.25 * d2 * d2 / d
}

/// The source record of a photon port (a polygon or ring that emits, in
/// mkpmap, the photons of the distant sources behind it: pmapsrc.c
/// `getPhotonPorts` through `setsource`).
pub fn port_source(o: &Object) -> Result<LightSource> {
    match o.otype {
        ObjType::Polygon => polygon_source(o, None),
        ObjType::Ring => ring_source(o, None),
        _ => Err(o.error("illegal photon port")),
    }
}

fn polygon_source(o: &Object, rand: PerpRand<'_, '_>) -> Result<LightSource> {
    let f = Face::new(o)?;
    if f.area == 0.0 {
        return Err(o.error("zero source area"));
    }
    let nv = f.verts.len();
    let center = f.verts.iter().fold(Vec3::ZERO, |s, v| s + *v) / nv as f64;
    if !f.contains(center) {
        return Err(o.error("cannot hit source center"));
    }
    let mut src = LightSource::new(SourceFlags::FLAT, 1);
    src.center = center;
    src.axes[2] = f.normal;
    src.area = f32r(f.area);
    let r2 = f
        .verts
        .iter()
        .map(|v| v.distance_squared(center))
        .fold(0.0, f64::max);
    src.radius = f32r(r2.sqrt());
    let v = &f.verts;
    if nv == 4 {
        src.axes[0] = 0.5 * (v[1] - v[0]);
        src.axes[1] = 0.5 * (v[3] - v[0]);
        src.frame_inside = FrameInside::of(v, center, src.axes[0], src.axes[1], f.normal);
    } else if nv == 3 {
        // U runs along the edge nearest the centre, as long as that distance.
        let mut near0 = 2;
        let mut dmin = dist2_line(center, v[2], v[0]);
        for k in 0..2 {
            let d2 = dist2_line(center, v[k], v[k + 1]);
            if d2 < dmin {
                near0 = k;
                dmin = d2;
            }
        }
        if dmin < 0.08 * f.area {
            warning(format!(
                "triangular source with poor aspect for {}",
                o.describe()
            ));
        }
        let u = normalize(v[(near0 + 1) % 3] - v[near0]).0 * dmin.sqrt();
        src.axes[0] = u;
        src.axes[1] = f.normal.cross(u);
    } else {
        set_flat_axes(&mut src, rand);
    }
    Ok(src)
}

fn distant_source(o: &Object, rand: PerpRand<'_, '_>) -> Result<LightSource> {
    let a = real_args(o, 4, "bad arguments")?;
    let mut src = LightSource::new(SourceFlags::DISTANT | SourceFlags::CIRCULAR, 1);
    let (dir, len) = normalize(Vec3::new(a[0], a[1], a[2]));
    if len == 0.0 {
        return Err(o.error("zero direction"));
    }
    let theta = PI / 180.0 / 2.0 * a[3];
    if theta <= FTINY {
        return Err(o.error("zero size"));
    }
    src.center = dir;
    src.area = f32r(2.0 * PI * (1.0 - theta.cos()));
    src.radius = f32r((src.area / PI).sqrt());
    src.axes[2] = dir;
    set_flat_axes(&mut src, rand);
    src.axes[2] = Vec3::ZERO;
    Ok(src)
}

fn sphere_source(o: &Object) -> Result<LightSource> {
    let a = real_args(o, 4, "bad # arguments")?;
    if a[3] <= FTINY {
        return Err(o.error("illegal source radius"));
    }
    let mut src = LightSource::new(SourceFlags::CIRCULAR, 1);
    src.center = Vec3::new(a[0], a[1], a[2]);
    src.radius = f32r(a[3]);
    src.area = f32r(PI * src.radius * src.radius);
    let s = 0.7236 * a[3];
    src.axes = [Vec3::X * s, Vec3::Y * s, Vec3::Z * s];
    Ok(src)
}

/// Radiance's sign of a radius: ±1, or 0 within `FTINY` of zero.
fn radius_sign(r: f64) -> f64 {
    if r < -FTINY {
        -1.0
    } else if r > FTINY {
        1.0
    } else {
        0.0
    }
}

fn ring_source(o: &Object, rand: PerpRand<'_, '_>) -> Result<LightSource> {
    let a = real_args(o, 8, "bad # arguments")?;
    let illegal = || o.error("illegal source");
    let (s0, s1) = (radius_sign(a[6]), radius_sign(a[7]));
    if s0 + s1 == 0.0 || s0 < 0.0 || s1 < 0.0 {
        return Err(illegal());
    }
    let (ra, rb) = (a[6] * s0, a[7] * s1);
    let (r0, r1) = if rb - ra > FTINY {
        (ra, rb)
    } else if ra - rb > FTINY {
        (rb, ra)
    } else {
        return Err(illegal());
    };
    let (normal, len) = normalize(Vec3::new(a[3], a[4], a[5]));
    if len == 0.0 {
        return Err(illegal());
    }
    if r1 <= FTINY {
        return Err(o.error("illegal source radius"));
    }
    if r0 > 0.0 {
        return Err(o.error("cannot hit source center"));
    }
    let mut src = LightSource::new(SourceFlags::FLAT | SourceFlags::CIRCULAR, 1);
    src.center = Vec3::new(a[0], a[1], a[2]);
    src.axes[2] = normal;
    src.radius = f32r(r1);
    src.area = f32r(PI * src.radius * src.radius);
    set_flat_axes(&mut src, rand);
    Ok(src)
}

fn cylinder_source(o: &Object, rand: PerpRand<'_, '_>) -> Result<LightSource> {
    let a = real_args(o, 7, "bad # arguments")?;
    // A negative radius makes a tube, but the source keeps the cylinder's
    // sampling with the radius made positive, as Radiance's does.
    let r = a[6].abs();
    if r <= FTINY {
        return Err(o.error("illegal source"));
    }
    let (p0, p1) = (Vec3::new(a[0], a[1], a[2]), Vec3::new(a[3], a[4], a[5]));
    let (axis, len) = normalize(p1 - p0);
    if len == 0.0 {
        return Err(o.error("illegal source"));
    }
    if r > 0.2 * len {
        warning(format!("source aspect too small for {}", o.describe()));
    }
    let mut src = LightSource::new(SourceFlags::CYLINDER, 3);
    src.center = 0.5 * (p1 + p0);
    src.radius = f32r(0.5 * len);
    src.area = f32r(2.0 * r * len);
    src.axes[0] = axis * (0.5 * len);
    let w = perpendicular(axis, rand) * (0.8559 * r);
    src.axes[2] = w;
    src.axes[1] = w.cross(axis);
    Ok(src)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::light::test_object as obj;

    /// A scene of one material and one surface modified by it.
    fn one(mat: Object, surf: Object) -> Result<Vec<LightSource>> {
        let scene = Scene {
            objects: vec![mat, surf],
        };
        collect_sources(&scene, &|i| scene.objects[i].modifier)
    }

    fn light() -> Object {
        obj(ObjType::Light, "l", None, &[1.0, 1.0, 1.0])
    }

    const SQUARE: [f64; 12] = [0., 0., 0., 1., 0., 0., 1., 1., 0., 0., 1., 0.];

    #[test]
    fn square_polygon_geometry() {
        let s = one(light(), obj(ObjType::Polygon, "p", Some(0), &SQUARE)).unwrap();
        assert_eq!(s.len(), 1);
        let s = &s[0];
        assert_eq!(s.flags, SourceFlags::FLAT);
        assert_eq!(s.center, Vec3::new(0.5, 0.5, 0.0));
        assert_eq!(
            s.axes,
            [Vec3::new(0.5, 0.0, 0.0), Vec3::new(0.0, 0.5, 0.0), Vec3::Z]
        );
        assert_eq!(s.area, 1.0);
        assert_eq!(s.radius, f32r(0.5f64.sqrt()));
        assert_eq!((s.obj, s.material), (1, 0));
    }

    #[test]
    fn duplicated_last_vertex_is_dropped() {
        let mut a = SQUARE.to_vec();
        a.extend_from_slice(&[0., 0., 0.]);
        let s = one(light(), obj(ObjType::Polygon, "p", Some(0), &a)).unwrap();
        assert_eq!(s[0].center, Vec3::new(0.5, 0.5, 0.0));
        assert_eq!(s[0].axes[1], Vec3::new(0.0, 0.5, 0.0));
    }

    #[test]
    fn triangle_axes_follow_edge_nearest_centre() {
        // Centroid (2, 1): the base v0→v1 is 1 away, the sides 4/√13.
        let t = [0., 0., 0., 4., 0., 0., 2., 3., 0.];
        let s = one(light(), obj(ObjType::Polygon, "t", Some(0), &t)).unwrap();
        let s = &s[0];
        assert_eq!(s.center, Vec3::new(2.0, 1.0, 0.0));
        assert!((s.axes[0] - Vec3::X).length() < 1e-12, "{:?}", s.axes);
        assert!((s.axes[1] - Vec3::Y).length() < 1e-12);
        assert_eq!(s.area, 6.0);
    }

    #[test]
    fn pentagon_gets_square_axes_of_its_area() {
        // Unit square with an extra vertex on the bottom edge: area 1, so
        // the axes are half the side of a unit square, along +x (the
        // y axis crossed with the normal +z).
        let p = [0., 0., 0., 0.5, 0., 0., 1., 0., 0., 1., 1., 0., 0., 1., 0.];
        let s = one(light(), obj(ObjType::Polygon, "p", Some(0), &p)).unwrap();
        let s = &s[0];
        assert!(
            (s.axes[0] - Vec3::new(0.5, 0.0, 0.0)).length() < 1e-15,
            "{:?}",
            s.axes
        );
        assert!((s.axes[1] - Vec3::new(0.0, 0.5, 0.0)).length() < 1e-15);
    }

    #[test]
    fn concave_polygon_with_outside_centre_is_an_error() {
        // A thin "U": the vertex mean lies in the notch.
        let u = [
            0., 0., 0., 3., 0., 0., 3., 3., 0., 2., 3., 0., 2., 0.2, 0., 1., 0.2, 0., 1., 3., 0.,
            0., 3., 0.,
        ];
        let e = one(light(), obj(ObjType::Polygon, "u", Some(0), &u)).unwrap_err();
        assert!(e.message.ends_with(": cannot hit source center for polygon \"u\""), "{}", e.message);
    }

    #[test]
    fn face_contains_edges_and_rejects_outside() {
        let f = Face::new(&obj(ObjType::Polygon, "p", None, &SQUARE)).unwrap();
        assert!(f.contains(Vec3::new(0.5, 0.5, 0.0)));
        assert!(f.contains(Vec3::new(0.0, 0.5, 0.0)));
        assert!(f.contains(Vec3::new(0.5, 1.0, 0.0)));
        // Radiance's test counts a corner as outside.
        assert!(!f.contains(Vec3::new(1.0, 1.0, 0.0)));
        assert!(!f.contains(Vec3::new(1.5, 0.5, 0.0)));
        assert!(!f.contains(Vec3::new(0.5, -0.1, 0.0)));
    }

    #[test]
    fn sphere_ring_cylinder_distant_geometry() {
        let s = one(
            light(),
            obj(ObjType::Sphere, "s", Some(0), &[1., 2., 3., 0.2]),
        )
        .unwrap();
        assert_eq!(s[0].flags, SourceFlags::CIRCULAR);
        assert_eq!(s[0].area, f32r(PI * f32r(0.2) * f32r(0.2)));
        assert_eq!(s[0].axes[1], Vec3::new(0.0, 0.7236 * 0.2, 0.0));

        let r = one(
            light(),
            obj(
                ObjType::Ring,
                "r",
                Some(0),
                &[0., 0., 2., 0., 0., -2., 0.3, 0.],
            ),
        )
        .unwrap();
        assert_eq!(r[0].flags, SourceFlags::FLAT | SourceFlags::CIRCULAR);
        assert_eq!(r[0].normal(), Vec3::new(0.0, 0.0, -1.0));
        // U = perpendicular ((0,1,0) × n = -x) × ½√A; V = n × U.
        let h = 0.5 * r[0].area.sqrt();
        assert_eq!(r[0].axes[0], Vec3::new(-h, 0.0, 0.0));
        assert_eq!(r[0].axes[1], Vec3::new(0.0, h, 0.0));

        let c = one(
            light(),
            obj(
                ObjType::Cylinder,
                "c",
                Some(0),
                &[-0.5, 0., 2., 0.5, 0., 2., 0.05],
            ),
        )
        .unwrap();
        assert_eq!(c[0].flags, SourceFlags::CYLINDER);
        assert_eq!(c[0].center, Vec3::new(0.0, 0.0, 2.0));
        assert_eq!(c[0].axes[0], Vec3::new(0.5, 0.0, 0.0));
        assert_eq!(c[0].area, f32r(0.1));
        // W from the z axis: z × x = +y, scaled .8559 r; V = W × axis.
        assert!((c[0].axes[2] - Vec3::new(0.0, 0.8559 * 0.05, 0.0)).length() < 1e-15);
        assert!((c[0].axes[1] - Vec3::new(0.0, 0.0, -0.8559 * 0.05)).length() < 1e-15);

        let d = one(
            light(),
            obj(ObjType::Source, "sun", Some(0), &[0., 0., 2., 0.5]),
        )
        .unwrap();
        assert_eq!(d[0].flags, SourceFlags::DISTANT | SourceFlags::CIRCULAR);
        assert_eq!(d[0].center, Vec3::Z);
        assert_eq!(d[0].area, f32r(2.0 * PI * (1.0 - (PI / 720.0).cos())));
        assert_eq!(d[0].axes[2], Vec3::ZERO);
    }

    #[test]
    fn randomised_perpendiculars_stay_perpendicular() {
        let scene = Scene {
            objects: vec![
                light(),
                obj(
                    ObjType::Ring,
                    "r",
                    Some(0),
                    &[0., 0., 0., 1., 2., 3., 0., 1.],
                ),
            ],
        };
        let mut seq = [0.9, 0.1, 0.4, 0.7].into_iter().cycle();
        let mut rand = move || seq.next().unwrap_or(0.0);
        let s =
            collect_sources_with(&scene, &|i| scene.objects[i].modifier, Some(&mut rand)).unwrap();
        let s = &s[0];
        assert!(s.axes[0].dot(s.normal()).abs() < 1e-12);
        assert!((s.axes[0].length() - 0.5 * s.area.sqrt()).abs() < 1e-12);
        let fixed = one(light(), scene.objects[1].clone()).unwrap();
        assert!((fixed[0].axes[0] - s.axes[0]).length() > 1e-3);
    }

    #[test]
    fn which_objects_become_sources() {
        let glow0 = obj(ObjType::Glow, "g0", None, &[1., 1., 1., 0.]);
        let sph = |m| obj(ObjType::Sphere, "s", Some(m), &[0., 0., 0., 1.]);
        assert!(one(glow0.clone(), sph(0)).unwrap().is_empty());
        let sun = obj(ObjType::Source, "sky", Some(0), &[0., 0., 1., 180.]);
        let g = one(glow0, sun).unwrap();
        assert_eq!(
            g[0].flags,
            SourceFlags::DISTANT | SourceFlags::CIRCULAR | SourceFlags::PROX | SourceFlags::SKIP
        );

        let glow5 = obj(ObjType::Glow, "g5", None, &[1., 1., 1., 5.]);
        let g = one(glow5, sph(0)).unwrap();
        assert_eq!(g[0].flags, SourceFlags::CIRCULAR | SourceFlags::PROX);
        assert_eq!(g[0].max_radius, 5.0);

        let black = obj(ObjType::Light, "b", None, &[0., 0., 0.]);
        assert!(one(black, sph(0)).unwrap().is_empty());
        let plastic = obj(ObjType::Plastic, "p", None, &[1., 1., 1., 0., 0.]);
        assert!(one(plastic, sph(0)).unwrap().is_empty());
        assert!(
            one(light(), obj(ObjType::Sphere, "v", None, &[0., 0., 0., 1.]))
                .unwrap()
                .is_empty()
        );

        let illum = obj(ObjType::Illum, "i", None, &[1., 1., 1.]);
        assert!(one(illum, sph(0)).unwrap()[0].transparent_illum);
        let mut alt = obj(ObjType::Illum, "i", None, &[1., 1., 1.]);
        alt.sargs = vec!["glass".into()].into();
        assert!(!one(alt, sph(0)).unwrap()[0].transparent_illum);
    }

    #[test]
    fn errors_name_the_object() {
        use ObjType::*;
        let spot = [1., 1., 1., 30., 0., 0., 0.];
        type Case<'a> = (ObjType, &'a [f64], ObjType, &'a [f64], &'a str);
        #[rustfmt::skip]
        let cases: [Case; 11] = [
            (Light, &[1., 1.], Sphere, &[0., 0., 0., 1.], "bad # arguments for light \"m\""),
            (Light, &[1.; 3], Cone, &[0., 0., 0., 0., 0., 1., 1., 0.5], "illegal material for cone \"s\""),
            (Light, &[1.; 3], Bubble, &[0., 0., 0., 1.], "illegal material for bubble \"s\""),
            (Light, &[1.; 3], Ring, &[0., 0., 0., 0., 0., 1., 0.5, 1.], "cannot hit source center for ring \"s\""),
            (Light, &[1.; 3], Ring, &[0., 0., 0., 0., 0., 1., 0.5, 0.5], "illegal source for ring \"s\""),
            (Light, &[1.; 3], Sphere, &[0., 0., 0., -1.], "illegal source radius for sphere \"s\""),
            (Light, &[1.; 3], Polygon, &[0.; 9], "zero source area for polygon \"s\""),
            (Light, &[1.; 3], Polygon, &[0.; 8], "bad # arguments for polygon \"s\""),
            (Light, &[1.; 3], Source, &[0., 0., 1.], "bad arguments for source \"s\""),
            (Light, &[1.; 3], Source, &[0., 0., 1., 0.], "zero size for source \"s\""),
            (Spotlight, &spot, Sphere, &[0., 0., 0., 1.], "zero focus vector for spotlight \"m\""),
        ];
        for (mtype, margs, stype, sargs, msg) in cases {
            let e = one(
                obj(mtype, "m", None, margs),
                obj(stype, "s", Some(0), sargs),
            );
            let m = e.unwrap_err().message;
            assert!(m.ends_with(&format!(": {msg}")), "{m}");
        }
    }

    #[test]
    fn spotlight_geometry_and_direction_check() {
        let spot = obj(
            ObjType::Spotlight,
            "sp",
            None,
            &[1., 1., 1., 90., 0., 0., -2.],
        );
        // SQUARE faces +z. Radiance's check only compares the cone with the
        // horizon, so aiming straight behind passes [measured: rtrace gives
        // no warning], while aiming along the plane fails.
        let s = one(spot.clone(), obj(ObjType::Polygon, "p", Some(0), &SQUARE)).unwrap();
        assert_eq!(s[0].flags, SourceFlags::FLAT | SourceFlags::SPOT);
        let sideways = obj(
            ObjType::Spotlight,
            "sp",
            None,
            &[1., 1., 1., 90., 1., 0., 0.],
        );
        let s2 = one(sideways, obj(ObjType::Polygon, "p", Some(0), &SQUARE)).unwrap();
        assert!(s2[0].flags.contains(SourceFlags::SPOT | SourceFlags::SKIP));
        let sp = s[0].spot.as_ref().unwrap();
        assert_eq!(sp.focal_length, 2.0);
        assert_eq!(sp.aim, -Vec3::Z);
        assert_eq!(sp.solid_angle, f32r(2.0 * PI * (1.0 - (PI / 4.0).cos())));
        // Seen from below along -z the direction toward the light is +z: inside.
        assert!(!sp.outside(Vec3::new(0.0, 0.0, -1.0), Vec3::Z));
        // 50° off the aim is outside a 45° half-angle.
        let off = Vec3::new(50f64.to_radians().sin(), 0.0, 50f64.to_radians().cos());
        assert!(sp.outside(Vec3::ZERO, off));
        let s = one(spot, obj(ObjType::Sphere, "s", Some(0), &[0., 0., 0., 1.])).unwrap();
        assert_eq!(s[0].flags, SourceFlags::CIRCULAR | SourceFlags::SPOT);
    }

    #[test]
    fn hit_and_aim_statistics() {
        let mut h = HitStats::new();
        assert_eq!((h.tests(), h.hits()), (2, 1));
        h.record_test();
        h.record_hit();
        assert_eq!((h.tests(), h.hits()), (3, 2));
        assert_eq!(h.hit_ratio(), 2.0 / 3.0);
        // source.c: `if (ntests++ > 0xfffffff0)` halves the incremented count.
        let mut h = HitStats { ntests: 0xffff_fff1, nhits: 11 };
        h.record_test();
        assert_eq!((h.tests(), h.hits()), (0x7fff_fff9, 5));
        let mut h = HitStats { ntests: 0xffff_fff0, nhits: 11 };
        h.record_test();
        assert_eq!((h.tests(), h.hits()), (0xffff_fff1, 11));
        let a = AimStats::new(1);
        let mut s = a.start();
        assert!(!a.record(&mut s, false));
        assert!(a.record(&mut s, false));
        assert!(!a.record(&mut s, false));
        let a = AimStats::new(1);
        let mut s = a.start();
        assert!(!a.record(&mut s, true));
        assert!(!a.record(&mut s, false));
        assert!(!a.record(&mut s, false));
        assert!(a.record(&mut s, false));
        // Another thread's counter runs out too, but the warning was given.
        let mut t = a.start();
        assert!(!a.record(&mut t, false) && !a.record(&mut t, false));
    }
}
