//! One ray of the ray tree, as Radiance's `RAY`: where it starts, what kind
//! it is, what it hit, and the value it brings back.

use crate::color::max_channel;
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
    pub albedo: Color,
    /// (Single precision, as Radiance's float `gecc`.)
    pub eccentricity: f32,
    pub lights: u32,
}

impl Ray {
    /// A primary ray (Radiance's `rayorigin(r, PRIMARY, NULL, NULL)`).
    pub fn primary(org: Vec3, dir: Vec3, rmax: f64) -> Ray {
        let mut r = Ray {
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
            albedo: Color::ZERO,
            eccentricity: 0.0,
            lights: 0,
        };
        r.clear();
        r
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
