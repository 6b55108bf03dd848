//! One ray of the ray tree, as Radiance's `RAY`: where it starts, what kind
//! it is, what it hit, and the value it brings back.

use crate::color::max_channel;
use crate::render::clip::{self, Clip};
use crate::render::record::FHUGE;
use crate::scene::ObjIndex;
use crate::{Color, Vec3};

/// Ray types (Radiance's ray.h): a ray's own type, and the union of its
/// ancestors' types (`crtype`).
pub mod rtype {
    pub const PRIMARY: u32 = 0o1;
    pub const RSHADOW: u32 = 0o2;
    pub const REFLECTED: u32 = 0o4;
    pub const REFRACTED: u32 = 0o10;
    pub const TRANS: u32 = 0o20;
    pub const RAMBIENT: u32 = 0o40;
    pub const RSPECULAR: u32 = 0o100;
    pub const TSHADOW: u32 = 0o200;
    pub const TAMBIENT: u32 = 0o400;
    pub const TSPECULAR: u32 = 0o1000;
    pub const SHADOW: u32 = RSHADOW | TSHADOW;
    pub const AMBIENT: u32 = RAMBIENT | TAMBIENT;
    pub const SPECULAR: u32 = RSPECULAR | TSPECULAR;
    /// Types that count as a reflection (raise the ray level).
    pub const RAYREFL: u32 = RSHADOW | REFLECTED | RAMBIENT | RSPECULAR;
}

/// What a ray hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Target {
    Nothing,
    /// A surface in the scene (`ro`).
    Surface(ObjIndex),
    /// A distant `source` object, found by direction.
    Distant(ObjIndex),
}

impl Target {
    pub fn object(self) -> Option<ObjIndex> {
        match self {
            Target::Nothing => None,
            Target::Surface(o) | Target::Distant(o) => Some(o),
        }
    }
}

#[derive(Clone, Debug)]
pub struct Ray {
    pub org: Vec3,
    /// Unit direction.
    pub dir: Vec3,
    /// Maximum distance, 0 for none (`rmax`).
    pub rmax: f64,
    pub rtype: u32,
    pub crtype: u32,
    /// Reflection level (`rlvl`).
    pub level: i32,
    pub weight: f64,
    /// Coefficient from the parent (`rcoef`).
    pub coef: Color,
    /// The source this shadow ray aims at (`rsrc`).
    pub source: Option<usize>,
    /// Length of the path from the view point to this ray's origin
    /// (`raydist(r, PRIMARY)` minus this ray's own length).
    pub path_length: f64,
    /// Length of the chain of shadow-ray ancestors ending at this ray's
    /// origin (`raydist(parent, SHADOW)`, for `Ts`).
    pub shadow_length: f64,
    /// Product of the coefficients of this ray's ancestors (for `-oW`, `-oV`).
    pub path_coef: Color,
    // What it hit.
    pub target: Target,
    /// Distance to the hit (`rot`).
    pub t: f64,
    /// Hit point (`rop`).
    pub point: Vec3,
    /// Surface normal as the ray holds it (`ron`), and `rod` = −D·N.
    pub normal: Vec3,
    pub rod: f64,
    /// Normal perturbation from textures and the pattern colour.
    pub pert: Vec3,
    pub pcol: Color,
    /// Number of flips applied to the normal (`rflips`).
    pub flips: u32,
    pub uv: [f64; 2],
    /// The space of the instance or mesh whose own materials shade the hit
    /// (`rox`): patterns see the hit in its coordinates.
    pub rox: crate::geometry::volume::Space,
    // What it brings back.
    /// Value (`rcol`), mirrored part (`mcol`), and their distances.
    pub value: Color,
    pub mirrored: Color,
    pub mirrored_length: f64,
    pub unmirrored_length: f64,
    /// Depth in the tree, for trace output.
    pub depth: u32,
    /// Extinction coefficient of the medium the ray travels in (`cext`),
    /// its scattering albedo and Henyey–Greenstein eccentricity (`gecc`),
    /// and the sources it scatters (`slights`: a list of the tracer's
    /// [`SourceLists`](crate::render::medium::SourceLists), 0 for none).
    pub extinction: Color,
    /// The ray and its children are evaluated as the unobstructed value of
    /// their source (Radiance's `revf` = `srcvalue`), not traced.
    pub eval_source: bool,
    /// The antimatter clip set the ray travels with (`clipset`) and the
    /// crossings of its ancestry ([`crate::render::clip`]).
    pub clip: Clip,
    /// What its transmitted children take (`newcset`): `clip` until an
    /// antimatter it hits changes it.
    pub next_clip: Clip,
    /// The surface hit is modified by this modifier, which some antimatter
    /// lists (`NO_CLIP_MOD` when not): a ray continuing from it without
    /// reflection counts a crossing of it.
    pub clip_hit: u32,
    pub albedo: Color,
    /// (Single precision, as Radiance's float `gecc`.)
    pub eccentricity: f32,
    pub lights: u32,
}

/// `Ray::clip_hit` when the surface hit is none an antimatter lists.
pub const NO_CLIP_MOD: u32 = u32::MAX;

impl Ray {
    /// A primary ray (Radiance's `rayorigin(r, PRIMARY, NULL, NULL)`).
    pub fn primary(org: Vec3, dir: Vec3, rmax: f64) -> Ray {
        // Every field as `clear` would leave it (a test checks).
        Ray {
            org,
            dir,
            rmax,
            rtype: rtype::PRIMARY,
            crtype: rtype::PRIMARY,
            level: 0,
            weight: 1.0,
            coef: Color::ONE,
            source: None,
            path_length: 0.0,
            shadow_length: 0.0,
            path_coef: Color::ONE,
            target: Target::Nothing,
            t: FHUGE,
            point: org,
            normal: -dir,
            rod: 1.0,
            pert: Vec3::ZERO,
            pcol: Color::ONE,
            flips: 0,
            uv: [0.0, 0.0],
            rox: crate::geometry::volume::Space::World,
            value: Color::ZERO,
            mirrored: Color::ZERO,
            mirrored_length: FHUGE,
            unmirrored_length: FHUGE,
            depth: 0,
            extinction: Color::ZERO,
            eval_source: false,
            clip: None,
            next_clip: None,
            clip_hit: NO_CLIP_MOD,
            albedo: Color::ZERO,
            eccentricity: 0.0,
            lights: 0,
        }
    }

    /// Forget what the ray hit, for (re)evaluation (`rayclear`).
    pub fn clear(&mut self) {
        self.target = Target::Nothing;
        self.t = FHUGE;
        self.mirrored_length = FHUGE;
        self.unmirrored_length = FHUGE;
        self.point = self.org;
        self.normal = -self.dir;
        self.rod = 1.0;
        self.pert = Vec3::ZERO;
        self.flips = 0;
        self.uv = [0.0, 0.0];
        self.rox = crate::geometry::volume::Space::World;
        self.pcol = Color::ONE;
        self.mirrored = Color::ZERO;
        self.value = Color::ZERO;
        self.clip_hit = NO_CLIP_MOD;
        self.next_clip.clone_from(&self.clip);
    }

    /// A ray spawned from this one's hit point (`rayorigin` for a child):
    /// its direction is set by the caller. `None` when the parent is a
    /// continuation past infinity.
    pub fn spawn(&self, rt: u32, coef: Option<Color>) -> Option<Ray> {
        if self.t >= FHUGE * 0.99 {
            return None;
        }
        let (rw, coef) = match coef {
            None => (1.0, Color::ONE),
            Some(c) => (max_channel(c).min(1.0), c),
        };
        let mut level = self.level;
        let mut source = self.source;
        let rmax;
        if rt & rtype::RAYREFL != 0 {
            level += 1;
            // Reflected rays lose their source; direct() re-aims shadow rays.
            source = None;
            rmax = 0.0;
        } else {
            rmax = if self.rmax > crate::FTINY { self.rmax - self.t } else { 0.0 };
        }
        // Reflected rays keep the parent's clip set, the others take the
        // one it continues with, and count a crossing of the surface left
        // when an antimatter lists its modifier (`rayorigin`, m_clip.c).
        let clip = if rt & rtype::RAYREFL != 0 {
            self.clip.clone()
        } else if self.clip_hit != NO_CLIP_MOD {
            clip::crossed(&self.next_clip, self.clip_hit as ObjIndex, self.rod > 0.0)
        } else {
            self.next_clip.clone()
        };
        let mut r = Ray {
            rtype: rt,
            crtype: self.crtype | rt,
            level,
            weight: self.weight * rw,
            coef,
            source,
            path_length: self.path_length + self.t,
            shadow_length: if self.crtype & rtype::SHADOW != 0 { self.shadow_length + self.t } else { 0.0 },
            path_coef: self.path_coef * self.coef,
            depth: self.depth + 1,
            extinction: self.extinction,
            eval_source: self.eval_source,
            next_clip: clip.clone(),
            clip,
            albedo: self.albedo,
            eccentricity: self.eccentricity,
            lights: self.lights,
            ..Ray::primary(self.point, self.dir, rmax)
        };
        // Estimate the parent's extinction for the weight (`rayorigin`).
        let re = self.extinction.min_element() * self.t;
        if re > 0.1 {
            r.weight = if re > 92.0 { 0.0 } else { r.weight * (-re).exp() };
        }
        Some(r)
    }

    /// Set the direction (unit) of a freshly spawned ray.
    pub fn aim(&mut self, dir: Vec3) {
        self.dir = dir;
        self.normal = -dir;
    }

    /// Reverse the surface orientation (`flipsurface`).
    pub fn flip_surface(&mut self) {
        self.rod = -self.rod;
        self.normal = -self.normal;
        self.pert = -self.pert;
        self.flips += 1;
    }

    /// The perturbed normal and its dot product with −D (`raynormal`).
    pub fn perturbed_normal(&self) -> (Vec3, f64) {
        let mut n = self.normal + self.pert;
        if crate::geometry::normalize(&mut n) == 0.0 {
            return (self.normal, self.rod);
        }
        let mut newdot = -n.dot(self.dir);
        if (newdot > 0.0) != (self.rod > 0.0) {
            n += 2.0 * newdot * self.dir;
            newdot = -newdot;
        }
        (n, newdot)
    }

    /// Is a texture perturbing the normal?
    pub fn has_texture(&self) -> bool {
        self.pert.dot(self.pert) > crate::FTINY * crate::FTINY
    }

    /// Effective distance of the ray (`raydistance`).
    pub fn effective_length(&self) -> f64 {
        if crate::color::bright(self.mirrored) > 0.5 * crate::color::bright(self.value) {
            self.mirrored_length
        } else {
            self.unmirrored_length
        }
    }

    /// Is `v` on the other side of the surface from the ray (`thrudir`)?
    pub fn through(&self, v: Vec3) -> bool {
        (self.rod > 0.0) ^ (self.normal.dot(v) > 0.0)
    }

    /// The unperturbed geometric normal, undoing flips (`-oN`).
    pub fn geometric_normal(&self) -> Vec3 {
        if self.flips & 1 == 1 { -self.normal } else { self.normal }
    }
}

#[cfg(test)]
mod tests {
    /// A primary ray is already as `clear` leaves a ray.
    #[test]
    fn a_primary_ray_is_clear() {
        let r = Ray::primary(Vec3::new(1.0, 2.0, 3.0), Vec3::new(0.0, 0.6, 0.8), 5.0);
        let mut c = r.clone();
        c.clear();
        assert_eq!(format!("{r:?}"), format!("{c:?}"));
    }

    use super::*;

    /// A ray that hit something at distance 1, its clip set {3}, and {3, 5}
    /// for the rays continuing from it.
    fn hit_ray() -> Ray {
        let mut r = Ray::primary(Vec3::ZERO, Vec3::Z, 0.0);
        r.t = 1.0;
        r.point = Vec3::Z;
        r.target = Target::Surface(0);
        r.clip = clip::after_antimatter(&None, &[3], true);
        r.next_clip = clip::after_antimatter(&r.clip, &[5], true);
        r
    }

    #[test]
    fn reflected_rays_keep_the_clip_set_others_take_the_next() {
        let r = hit_ray();
        for rt in [rtype::REFLECTED, rtype::RSHADOW, rtype::RAMBIENT, rtype::RSPECULAR] {
            let c = r.spawn(rt, None).unwrap();
            assert!(clip::is_clipped(&c.clip, 3) && !clip::is_clipped(&c.clip, 5));
            assert_eq!(c.next_clip, c.clip);
        }
        for rt in [rtype::TRANS, rtype::TSHADOW, rtype::TAMBIENT, rtype::TSPECULAR, rtype::REFRACTED] {
            let c = r.spawn(rt, None).unwrap();
            assert!(clip::is_clipped(&c.clip, 3) && clip::is_clipped(&c.clip, 5));
            assert_eq!(clip::crossings_of(&c.clip, &[0, 3, 5]), 0);
        }
    }

    #[test]
    fn crossings_count_on_transmission_from_a_listed_surface() {
        let mut r = hit_ray();
        r.clip_hit = 7;
        r.rod = 0.5;
        let front = r.spawn(rtype::TRANS, None).unwrap();
        assert_eq!(clip::crossings_of(&front.clip, &[7]), 1);
        // Reflections do not count, but keep what the ancestry counted.
        assert_eq!(clip::crossings_of(&r.spawn(rtype::REFLECTED, None).unwrap().clip, &[7]), 0);
        let mut child = front.clone();
        child.t = 1.0;
        child.clip_hit = 7;
        child.rod = -0.5;
        assert_eq!(clip::crossings_of(&child.spawn(rtype::RAMBIENT, None).unwrap().clip, &[7]), 1);
        assert_eq!(clip::crossings_of(&child.spawn(rtype::TSHADOW, None).unwrap().clip, &[7]), 0);
        // Clearing a ray forgets its hit and restarts its next set.
        child.next_clip = None;
        child.clear();
        assert_eq!(child.clip_hit, NO_CLIP_MOD);
        assert_eq!(child.next_clip, child.clip);
    }

    #[test]
    fn a_ray_without_antimatter_holds_no_clip_state() {
        let r = Ray::primary(Vec3::ZERO, Vec3::Z, 0.0);
        assert!(r.clip.is_none() && r.next_clip.is_none());
        let mut r = r;
        r.t = 1.0;
        assert!(r.spawn(rtype::TRANS, None).unwrap().clip.is_none());
    }
}
