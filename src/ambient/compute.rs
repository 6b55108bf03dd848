//! The ambient term for a diffuse coefficient (Radiance's ambient.c
//! `multambient`, `makeambient`; ambcomp.c `doambient`): interpolate from
//! the cache, or sample a new hemisphere and store its record, or fall back
//! on the `-av` value.

use crate::ambient::cache::AmbientCache;
use crate::ambient::gradient::{derive, Derived, RadiusLimits, Wanted};
use crate::ambient::interpolate::{extrapolate, sum_ambient, Query};
use crate::ambient::record::AmbientRecord;
use crate::ambient::sample::{sample_hemisphere, AmbientRays, SampleSettings, AVG_REFL};
use crate::color::bright;
use crate::render::ray::{rtype, Ray, Target};
use crate::render::trace::Tracer;
use crate::render::options::ModifierList;
use crate::render::RenderOptions;
use crate::scene::{Class, Scene};
use crate::{Color, Vec3, FTINY};

/// ln(1 − AVGREFL), the assumed absorption per bounce in the `-aw` average.
fn log_avg_absorption() -> f64 {
    (1.0 - AVG_REFL).ln()
}

/// Which surfaces get an ambient calculation (`-ae/-ai`): the modifiers
/// whose names are listed, and whether the list includes or excludes them.
#[derive(Clone, Debug, Default)]
pub struct AmbientSet {
    /// None: every surface; Some(true): only listed; Some(false): all but listed.
    pub include: Option<bool>,
    /// Per object: a modifier whose name is in the list (`ambset`).
    pub listed: Vec<bool>,
}

impl AmbientSet {
    pub fn new(scene: &Scene, list: &ModifierList) -> AmbientSet {
        let (include, names) = match list {
            ModifierList::None => return AmbientSet::default(),
            ModifierList::Include(n) => (true, n),
            ModifierList::Exclude(n) => (false, n),
        };
        let listed = scene
            .objects
            .iter()
            .map(|o| !matches!(o.otype.class(), Class::Surface | Class::Volume) && names.iter().any(|n| *n == o.name))
            .collect();
        AmbientSet { include: Some(include), listed }
    }

    /// Does a surface with modifier `m` get ambient?
    pub fn allows(&self, m: Option<usize>) -> bool {
        match self.include {
            None => true,
            Some(incl) => incl == m.is_some_and(|m| self.listed.get(m).copied().unwrap_or(false)),
        }
    }
}

/// Build the cache for a scene's cube and options.
pub fn cache_for(cube_origin: Vec3, cube_size: f64, o: &RenderOptions) -> AmbientCache {
    AmbientCache::new(cube_origin, cube_size, o.ambient_accuracy, o.ambient_resolution, o.no_gradients)
}

/// Ambient samples traced from a ray's hit point.
struct Sampler<'t, 'a> {
    tracer: &'t mut Tracer<'a>,
    parent: &'t Ray,
    rtype: u32,
}

impl AmbientRays for Sampler<'_, '_> {
    fn uniform(&mut self) -> f64 {
        self.tracer.uniform()
    }

    fn trace(&mut self, dir: Vec3, coef: Color) -> Option<(Color, f64)> {
        let mut ar = self.tracer.child(self.parent, self.rtype, Some(coef))?;
        ar.aim(dir);
        self.tracer.rayvalue(&mut ar);
        Some((ar.value, ar.effective_length()))
    }
}

/// Result of `doambient`: the value (the caller's colour × mean radiance)
/// and, when possible, the record's other parts.
struct Computed {
    value: Color,
    derived: Option<Derived>,
}

impl Tracer<'_> {
    /// Sample a hemisphere at the ray's hit point (`doambient`). `rcol` is
    /// the colour to multiply, `wt` the weight (negative: back side).
    fn do_ambient(&mut self, rcol: Color, r: &Ray, wt: f64, want: Wanted) -> Option<Computed> {
        let rs = self.rs;
        let o = &rs.options;
        let cache = &rs.ambient;
        let settings = SampleSettings {
            divisions: o.ambient_divisions,
            super_samples: o.ambient_super_samples,
            accuracy: o.ambient_accuracy,
            min_weight: o.limit_weight,
            cube_size: cache.cube_size,
        };
        let rt = if wt < 0.0 { rtype::TAMBIENT } else { rtype::RAMBIENT };
        let (origin, normal, weight) = (r.point, r.normal, r.weight);
        let h = {
            let mut s = Sampler { tracer: self, parent: r, rtype: rt };
            sample_hemisphere(rcol, weight, wt, origin, normal, &settings, &mut s)?
        };
        let limits = RadiusLimits { min_radius: cache.min_radius, max_radius: cache.max_radius, accuracy: cache.accuracy };
        Some(Computed { value: h.acol, derived: derive(&h, wt, want, &limits) })
    }

    /// Is there an opaque surface within `dist` of `org` along `dir`?
    /// (the leak test of `plugaleak`; transparent surfaces are passed, and
    /// so are those the clip set `clip` of the ray asking clips; an
    /// antimatter surface is opaque here).
    fn opaque_between(&self, org: Vec3, dir: Vec3, dist: f64, clip: &crate::render::clip::Clip) -> bool {
        let mut ray = Ray::primary(org, dir, dist);
        ray.rtype = rtype::RSHADOW;
        ray.crtype = rtype::RSHADOW;
        for _ in 0..64 {
            if ray.rmax <= FTINY || !self.local_hit(&mut ray) {
                return false;
            }
            let Target::Surface(obj) = ray.target else { return false };
            let clipped = || self.rs.scene.objects[obj].modifier.is_some_and(|m| crate::render::clip::is_clipped(clip, m));
            if let Some(m) = self.rs.surface_material(obj) {
                let mo = &self.rs.scene.objects[m];
                if !mo.otype.is_transparent() && !crate::material::BsdfMaterial::is_proxy(mo) && !clipped() {
                    return true;
                }
            }
            let rest = ray.rmax - ray.t;
            ray = Ray::primary(ray.point, dir, rest);
        }
        false
    }

    /// The ambient term for diffuse coefficient `coef` at ray `r`'s hit
    /// point, for shading normal `normal` (`multambient`). With photon
    /// maps (pmapamb.c): below the primary hit (or at once with `-ab` < 0)
    /// the global map's irradiance is the whole term; at primary hits (or
    /// everywhere, with no global map) the caustic map's is added to it.
    pub(crate) fn ambient_term(&mut self, coef: Color, r: &Ray, normal: Vec3) -> Color {
        let rs = self.rs;
        let pm = &rs.photon_maps;
        if !pm.enabled() {
            return self.usual_ambient_term(coef, r, normal);
        }
        if let Some(m) = pm.ambient_map() {
            if self.ambient_depth > 0 || pm.preview {
                return coef * self.photon_irradiance(m, r, false);
            }
        }
        let no_global = pm.global.is_none() && pm.precomp.is_none() && pm.contrib.is_none();
        let caustic = match pm.caustic_map() {
            Some(c) if self.ambient_depth == 0 || no_global => coef * self.photon_irradiance(c, r, true),
            _ => Color::ZERO,
        };
        self.usual_ambient_term(coef, r, normal) + caustic
    }

    /// A photon map's irradiance at the ray's hit point and normal.
    fn photon_irradiance(&mut self, m: &crate::pmap::density::LoadedMap, r: &Ray, caustic: bool) -> Color {
        let (p, n) = (r.point, r.normal);
        let mut random = || self.uniform();
        let e = m.irradiance([p.x, p.y, p.z], [n.x, n.y, n.z], caustic && m.kind() == crate::pmap::PmapType::Contrib, &mut random);
        Color::new(e[0] as f64, e[1] as f64, e[2] as f64)
    }

    /// `multambient` without photon maps.
    fn usual_ambient_term(&mut self, coef: Color, r: &Ray, normal: Vec3) -> Color {
        let rs = self.rs;
        let o = &rs.options;
        if o.ambient_divisions <= 0 || self.ambient_depth >= o.ambient_bounces.max(0) as u32 {
            return self.default_ambient(coef);
        }
        if let Target::Surface(obj) = r.target {
            if !rs.ambient_set.allows(rs.scene.objects[obj].modifier) {
                return self.default_ambient(coef);
            }
        }
        let rdot = normal.dot(r.normal);
        let sgn = if rdot < 0.0 { -1.0 } else { 1.0 };
        if !rs.ambient.enabled() {
            // No cache: compute every time, for this coefficient and weight.
            let textured = sgn * rdot < 0.9999;
            let want = Wanted { dir_gradient: textured, ..Default::default() };
            self.ambient_depth += 1;
            let got = self.do_ambient(coef, r, r.weight * sgn, want);
            self.ambient_depth -= 1;
            let Some(got) = got else { return self.default_ambient(coef) };
            let mut value = got.value;
            if let (Some(d), true) = (got.derived, textured) {
                let v1 = r.normal.cross(normal);
                let f = 1.0 + sgn * v1.dot(d.uv[0] * d.dir_gradient[0] + d.uv[1] * d.dir_gradient[1]);
                if f >= 0.05 {
                    value *= f;
                }
            }
            return value;
        }
        let level = self.ambient_depth.min(255) as u8;
        let q = Query { point: r.point, ray_normal: r.normal, normal, level, weight: r.weight };
        let mut acc = Color::ZERO;
        let wsum = {
            let this = &*self;
            sum_ambient(&rs.ambient, &q, &mut acc, &mut |org, dir, dist| this.opaque_between(org, dir, dist, &r.clip))
        };
        if wsum > FTINY {
            return coef * (acc / wsum);
        }
        self.ambient_depth += 1;
        let made = self.make_ambient(r, normal, level, sgn);
        self.ambient_depth -= 1;
        match made {
            Some(v) => coef * v,
            None => self.default_ambient(coef),
        }
    }

    /// Compute a new value at level `level` and store it (`makeambient`).
    /// Returns the (mean radiance) value, or None on failure.
    fn make_ambient(&mut self, r: &Ray, normal: Vec3, level: u8, sgn: f64) -> Option<Color> {
        let mut weight = AVG_REFL.powi(level as i32);
        if r.weight < 0.1 * weight {
            weight = 1.25 * r.weight;
        }
        let want = Wanted { radii: true, pos_gradient: true, dir_gradient: true, corral: true };
        let got = self.do_ambient(Color::splat(AVG_REFL), r, weight * sgn, want)?;
        let value = got.value / AVG_REFL;
        let Some(d) = got.derived else { return Some(value) };
        if d.radius[0] <= FTINY {
            return Some(value);
        }
        let rec = AmbientRecord {
            pos: r.point,
            normal: r.normal * sgn,
            u: d.uv[0],
            level,
            weight,
            radius: d.radius,
            pos_gradient: d.pos_gradient,
            dir_gradient: d.dir_gradient,
            corral: d.corral,
            value,
        };
        let cache = &self.rs.ambient;
        cache.add_new(rec);
        if rec.normal.dot(normal) < 0.9999 {
            // A perturbed normal: turn the value to it with the gradient.
            let g = !cache.no_gradients;
            let f = if g { extrapolate(&rec, r.point, normal, true) } else { Some(value) };
            return Some(f.unwrap_or(value * 0.05));
        }
        Some(value)
    }

    /// The `-av` value, or with `-aw` its running average with the computed
    /// values (the `dumbamb` case of `multambient`).
    fn default_ambient(&self, coef: Color) -> Color {
        let o = &self.rs.options;
        let av = o.ambient_value;
        if o.ambient_value_weight <= 0 {
            return coef * av; // the common case: no lock on the shared sum
        }
        let (sum, n) = self.rs.ambient.log_brightness_sum();
        if n == 0 {
            return coef * av;
        }
        let l = bright(av);
        let w = o.ambient_value_weight as f64;
        if l > FTINY {
            let d = ((l.ln() * w + sum + log_avg_absorption() * n as f64) / (w + n as f64)).exp() / l;
            coef * d * av
        } else {
            coef * (sum / n as f64 + log_avg_absorption()).exp()
        }
    }
}
