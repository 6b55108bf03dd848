//! The ray tree: finding what a ray hits and asking its material for a
//! value (Radiance's raytrace.c: `raytrace`, `raycont`, `rayshade`,
//! `raytrans`, `rayorigin`'s limits).

use crate::material::Material;
use crate::pattern::Outcome;
use crate::render::ray::{rtype, Ray, Target, NO_CLIP_MOD};
use crate::accel::bvh::HitRules;
use crate::render::record::RayRecord;
use crate::render::scene::{RenderScene, Shader};
use crate::render::random::Rng;
use crate::render::RenderOptions;
use crate::scene::{ObjIndex, ObjType};
use crate::{Color, Vec3, FTINY};

/// What a search for the nearest surface found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hit {
    Nothing,
    Surface,
    /// A shadow ray certainly blocked before its source, by this object.
    Blocked(ObjIndex),
}

/// A material's direct-lighting coefficient for a source sample: BRDF × cos × ω.
pub trait DirectCoefficient {
    fn coefficient(&self, l: Vec3, omega: f64) -> Color;
}

/// The plastic Radiance substitutes for every material in an irradiance
/// calculation (`Lamb` in raytrace.c): colour π, no specular.
fn lambertian() -> crate::material::Normal {
    crate::material::Normal {
        kind: crate::material::NormalKind::Plastic,
        color: Color::splat(std::f64::consts::PI),
        spec: 0.0,
        rough: 0.0,
        trans: 0.0,
        tspec: 0.0,
    }
}

/// One thread's tracing state: the scene, random numbers, reusable buffers,
/// and the trace log when `-ot`/`-oT` asks for one.
pub struct Tracer<'a> {
    pub rs: &'a RenderScene,
    rng: Rng,
    /// `-i`: shade with the Lambertian substitute.
    pub irradiance: bool,
    /// Rays are only cast, not shaded.
    pub cast_only: bool,
    pub trace_log: Option<Vec<RayRecord>>,
    /// `-oT`: follow shadow rays into their sources, as Radiance's SFOLLOW.
    pub follow_sources: bool,
    /// Boxed, so that a thread's buffers move in and out of each ray's
    /// tracer as a pointer.
    pub(crate) buffers: Box<crate::render::direct::DirectBuffers>,
    /// Ambient recursion depth (`rdepth` in multambient).
    pub(crate) ambient_depth: u32,
    /// Evaluates pattern, texture and mixture functions; made on first use.
    pub(crate) eval: Option<crate::cal::Evaluator<'a>>,
    /// The first fatal error met tracing this ray.
    pub fatal: Option<crate::Error>,
    /// Rays this tracer cast into the scene ([`crate::render::ray_count`]).
    pub(crate) rays: std::cell::Cell<u64>,
    /// The source lists its rays' media scatter ([`crate::render::medium`]).
    pub(crate) media: crate::render::medium::SourceLists,
}

impl<'a> Tracer<'a> {
    pub fn new(rs: &'a RenderScene, seed: u64) -> Tracer<'a> {
        Tracer::with_buffers(rs, seed, Box::default())
    }

    /// A tracer that works in `buffers` (a thread's, kept between rays).
    pub(crate) fn with_buffers(rs: &'a RenderScene, seed: u64, buffers: Box<crate::render::direct::DirectBuffers>) -> Tracer<'a> {
        Tracer {
            rs,
            rng: Rng::new(seed),
            irradiance: rs.options.irradiance,
            cast_only: false,
            trace_log: None,
            follow_sources: false,
            buffers,
            ambient_depth: 0,
            eval: None,
            fatal: None,
            rays: std::cell::Cell::new(0),
            media: Default::default(),
        }
    }

    /// The buffers, for the next ray's tracer.
    pub(crate) fn into_buffers(self) -> Box<crate::render::direct::DirectBuffers> {
        self.buffers
    }

    pub fn reseed(&mut self, seed: u64) {
        self.rng = Rng::new(seed);
    }

    pub fn options(&self) -> &RenderOptions {
        &self.rs.options
    }

    pub fn uniform(&mut self) -> f64 {
        self.rng.uniform()
    }

    /// A spawned ray that passes Radiance's weight and depth limits
    /// (the tail of `rayorigin`), with Russian roulette when `-lr` ≤ 0.
    pub fn child(&mut self, parent: &Ray, rt: u32, coef: Option<Color>) -> Option<Ray> {
        let mut r = parent.spawn(rt, coef)?;
        if r.weight <= 0.0 {
            return None;
        }
        if r.crtype & rtype::SHADOW != 0 {
            return Some(r);
        }
        // Below an ambient ray the photon maps hold the rest of the path:
        // only plain transfers continue (all stop with a caustic map).
        if parent.crtype & rtype::AMBIENT != 0 && self.rs.photon_maps.enabled() {
            if self.rs.photon_maps.caustic.is_some() || rt != rtype::TRANS {
                return None;
            }
        }
        let maxdepth = self.rs.options.limit_reflection;
        let minweight = self.rs.options.limit_weight;
        if maxdepth <= 0 && coef.is_some() {
            if maxdepth < 0 && r.level > -maxdepth {
                return None;
            }
            if r.weight >= minweight {
                return Some(r);
            }
            if minweight <= 0.0 || self.rng.uniform() > r.weight / minweight {
                return None;
            }
            r.coef *= minweight / r.weight;
            r.weight = minweight;
            return Some(r);
        }
        if r.weight >= minweight && r.level <= maxdepth.abs() { Some(r) } else { None }
    }

    /// Does ray `r` descend from an ambient ray below which the photon maps
    /// hold the light (`ambRayInPmap`: at once with `-ab` < 0, else past
    /// the first reflection)? Materials then skip their specular parts.
    pub fn ambient_ray_in_pmap(&self, r: &Ray) -> bool {
        let pm = &self.rs.photon_maps;
        r.crtype & rtype::AMBIENT != 0 && pm.enabled() && (pm.preview || r.level > 1)
    }

    /// Trace a ray and compute its value (`raytrace`).
    pub fn rayvalue(&mut self, r: &mut Ray) {
        if r.eval_source {
            self.source_value(r);
            return;
        }
        if self.local_hit(r) {
            if !self.cast_only {
                self.raycont(r);
            }
        } else if r.rmax <= FTINY && self.source_hit(r) && !self.cast_only {
            // A distant source: shade it with its own modifier.
            let m = r.target.object().and_then(|o| self.rs.scene.objects[o].modifier);
            self.rayshade(r, m);
        }
        self.participate(r);
        if self.trace_log.is_some() {
            let rec = self.record_of(r);
            if let Some(log) = self.trace_log.as_mut() {
                log.push(rec);
            }
        }
    }

    /// Find the nearest surface along the ray (`localhit`), filling in the
    /// hit point, normal and `rod`.
    pub fn local_hit(&self, r: &mut Ray) -> bool {
        self.local_hit_or_blocked(r, None, false) == Hit::Surface
    }

    /// As `local_hit`; with `shadow_until` = Some((source object, distance
    /// at which the ray meets it)) the search is cut just past the source
    /// (which changes no answer: nothing beyond it can be the nearest), and
    /// with `stop` it also ends early at a surface that certainly blocks a
    /// shadow ray before it reaches the source (`Hit::Blocked`, nothing
    /// set).
    pub fn local_hit_or_blocked(&self, r: &mut Ray, shadow_until: Option<(ObjIndex, f64)>, stop: bool) -> Hit {
        self.rays.set(self.rays.get() + 1);
        let tmax = if r.rmax > FTINY { r.rmax } else { crate::render::record::FHUGE };
        let rs = self.rs;
        let (org, dir) = (r.org, r.dir);
        let prefer = |cand, cand_rod, best, best_rod| prefer_hit(rs, cand, cand_rod, best, best_rod);
        let rules = HitRules { skip: &|_| false, prefer: &prefer };
        let (hit, blocked) = match shadow_until {
            // Strictly before the source: ties with it are left to `prefer`.
            // Nothing beyond the source can be the closest hit: the source
            // itself is found at `until`, so the search is cut just past it.
            Some((src, until)) => {
                rs.bvh.closest_hit_or_stop(org, dir, tmax.min(until + 2.0 * FTINY), &rules, |obj, t| {
                    stop && rs.blocks_shadows[obj] && obj != src && t < until - FTINY
                })
            }
            None => (rs.bvh.closest_hit(org, dir, tmax, &rules), false),
        };
        if blocked {
            return hit.map_or(Hit::Nothing, |h| Hit::Blocked(h.obj));
        }
        let Some(h) = hit else { return Hit::Nothing };
        r.t = h.t;
        r.unmirrored_length = r.t;
        match h.volume {
            Some(v) => {
                r.target = Target::Surface(v.shading);
                r.point = v.point;
                r.normal = v.normal;
                r.rod = v.rod;
                r.pert = v.pert;
                r.uv = v.uv;
                r.rox = v.space;
            }
            None => {
                let Some(shape) = rs.bvh.shape(h.obj) else { return Hit::Nothing };
                r.target = Target::Surface(h.obj);
                r.point = org + dir * h.t;
                r.normal = shape.normal_at(r.point);
                r.rod = -dir.dot(r.normal);
            }
        }
        if let Target::Surface(o) = r.target {
            r.clip_hit = rs.clippable_modifier(o).map_or(NO_CLIP_MOD, |m| m as u32);
        }
        Hit::Surface
    }

    /// A ray that escaped the scene: does it see a distant source (`sourcehit`)?
    pub fn source_hit(&self, r: &mut Ray) -> bool {
        let ambient_or_specular = r.crtype & (rtype::AMBIENT | rtype::SPECULAR) != 0;
        match crate::light::distant_source_hit(&self.rs.sources, r.dir, r.source, ambient_or_specular) {
            Some(s) => {
                r.target = Target::Distant(self.rs.sources[s].obj);
                true
            }
            None => false,
        }
    }

    /// Shade what was hit, or pass through when it has no material or an
    /// antimatter the ray entered clips its modifier (`raycont`).
    pub fn raycont(&mut self, r: &mut Ray) {
        let Some(obj) = r.target.object() else { return };
        let m = self.rs.scene.objects[obj].modifier;
        let clipped = r.clip.is_some() && m.is_some_and(|m| crate::render::clip::is_clipped(&r.clip, m));
        if clipped || !self.rayshade(r, m) {
            self.raytrans(r);
        }
    }

    /// Continue the ray unchanged beyond the surface (`raytrans`).
    pub fn raytrans(&mut self, r: &mut Ray) {
        let Some(mut tr) = r.spawn(rtype::TRANS, None) else { return };
        tr.aim(r.dir);
        self.rayvalue(&mut tr);
        r.value = tr.value;
        r.mirrored = tr.mirrored;
        r.mirrored_length = r.t + tr.mirrored_length;
        r.unmirrored_length = r.t + tr.unmirrored_length;
    }

    /// Shade with a modifier chain (`rayshade`); false when no material.
    /// Patterns and textures met on the way apply to the ray and the walk
    /// goes on to their modifiers; a mixture shades its branches.
    pub fn rayshade(&mut self, r: &mut Ray, m: Option<ObjIndex>) -> bool {
        r.unmirrored_length = r.t;
        let rs = self.rs;
        let mut m = m;
        for _ in 0..=rs.scene.len() {
            let Some(mi) = m else { return false };
            match rs.shaders[mi] {
                None => return false,
                Some(Shader::Synonym(t)) => m = Some(t),
                Some(Shader::Material(i)) => return self.shade_material(r, &rs.materials[i]),
                Some(Shader::Pattern(p)) => {
                    let md = &rs.patterns.mods[p];
                    if md.is_mixture() && self.irradiance && r.crtype & !(rtype::PRIMARY | rtype::TRANS) == 0 {
                        r.pcol = Color::ONE;
                        return lambertian().shade(self, r, None);
                    }
                    match self.apply_modifier(r, p) {
                        Outcome::Mix { fore, back, coef } => {
                            if self.raymixture(r, fore, back, coef) {
                                return true;
                            }
                        }
                        // mixtext shades the ray with the modifier chosen.
                        Outcome::Select(chosen) => {
                            if self.rayshade(r, chosen) {
                                return true;
                            }
                        }
                        Outcome::Done => {}
                    }
                    m = rs.scene.objects[md.obj].modifier;
                }
            }
        }
        false
    }

    fn shade_material(&mut self, r: &mut Ray, material: &Material) -> bool {
        // Antimatter is left to itself (`raytirrad` passes MAT_CLIP by).
        let antimatter = matches!(material.model, crate::material::Model::Antimatter(_));
        if self.irradiance && r.crtype & !(rtype::PRIMARY | rtype::TRANS) == 0 && !antimatter {
            let proxy = crate::material::BsdfMaterial::is_proxy(&self.rs.scene.objects[material.obj]);
            if material.transparent || proxy {
                self.raytrans(r);
                return true;
            }
            if material.emitter().is_none() {
                r.pcol = Color::ONE;
                return lambertian().shade(self, r, None);
            }
        }
        material.shade(self, r)
    }

    /// Evaluate pattern, texture or mixture `p` for the ray.
    pub(crate) fn apply_modifier(&mut self, r: &mut Ray, p: usize) -> Outcome {
        let rs = self.rs;
        let md = &rs.patterns.mods[p];
        let o = &rs.scene.objects[md.obj];
        if let Some(out) = rs.patterns.apply_text(p, r) {
            return out;
        }
        if self.eval.is_none() {
            self.eval = rs.patterns.evaluator(std::mem::take(&mut self.buffers.eval_state));
        }
        let Some(ev) = self.eval.as_mut() else { return Outcome::Done };
        match rs.patterns.apply(p, o, ev, r) {
            Ok(out) => out,
            // Radiance stops here (an undefined name, a missing real
            // argument): so do we, naming the primitive, once the answers
            // before this ray are written.
            Err(e) => {
                if self.fatal.is_none() {
                    self.fatal = Some(crate::Error { kind: e.kind, ..o.error(&e.message) });
                }
                Outcome::Done
            }
        }
    }

    /// Mix the shading of two modifiers by `coef` (`raymixture`); true if
    /// either is a material. Pattern colours and perturbations blend too;
    /// when only one branch is a material the other lets the ray through.
    pub fn raymixture(&mut self, r: &mut Ray, fore: Option<ObjIndex>, back: Option<ObjIndex>, coef: f64) -> bool {
        let coef = coef.clamp(0.0, 1.0);
        let mut fr = r.clone();
        let mut foremat = false;
        if coef > FTINY {
            fr.weight *= coef;
            fr.coef *= coef;
            foremat = self.rayshade(&mut fr, fore);
        }
        let mut br = r.clone();
        let mut backmat = false;
        if coef < 1.0 - FTINY {
            br.weight *= 1.0 - coef;
            br.coef *= 1.0 - coef;
            backmat = self.rayshade(&mut br, back);
        }
        if backmat != foremat {
            if backmat && coef > FTINY {
                self.raytrans(&mut fr);
            } else if foremat && coef < 1.0 - FTINY {
                self.raytrans(&mut br);
            }
        }
        r.pert = fr.pert * coef + br.pert * (1.0 - coef);
        r.pcol = fr.pcol * coef + br.pcol * (1.0 - coef);
        if !foremat && !backmat {
            return false;
        }
        r.value = fr.value * coef + br.value * (1.0 - coef);
        r.mirrored = fr.mirrored * coef + br.mirrored * (1.0 - coef);
        let (mfore, mback) = (crate::color::bright(fr.mirrored * coef), crate::color::bright(br.mirrored * (1.0 - coef)));
        r.mirrored_length = if mfore > mback { fr.mirrored_length } else { br.mirrored_length };
        let fore_rest = crate::color::bright(fr.value * coef) - mfore;
        let back_rest = crate::color::bright(br.value * (1.0 - coef)) - mback;
        r.unmirrored_length = if fore_rest > back_rest { fr.unmirrored_length } else { br.unmirrored_length };
        true
    }

    /// Shade a ray with the Lambertian substitute, as `-I` does (`rayirrad`).
    pub fn shade_lambertian(&mut self, r: &mut Ray) {
        lambertian().shade(self, r, None);
    }

    /// Apply the patterns and textures above a material (`raytexture`):
    /// each multiplies `pcol` or adds to `pert`; mixtures of patterns blend
    /// them, mixtext applies the chain it selects. A mixture that reaches a
    /// material here is Radiance's fatal "conflicting material".
    pub fn raytexture(&mut self, r: &mut Ray, omod: Option<ObjIndex>) {
        let rs = self.rs;
        let mut m = omod;
        for _ in 0..=rs.scene.len() {
            let Some(mi) = m else { return };
            match rs.shaders[mi] {
                Some(Shader::Synonym(t)) => m = Some(t),
                Some(Shader::Pattern(p)) => {
                    let shaded = match self.apply_modifier(r, p) {
                        Outcome::Mix { fore, back, coef } => self.raymixture(r, fore, back, coef),
                        Outcome::Select(chosen) => self.rayshade(r, chosen),
                        Outcome::Done => false,
                    };
                    let obj = rs.patterns.mods[p].obj;
                    if shaded && self.fatal.is_none() {
                        let name = &rs.scene.objects[obj].name;
                        let surface = r.target.object().map(|o| &rs.scene.objects[o]);
                        let msg = format!("conflicting material \"{name}\"");
                        self.fatal = Some(surface.map_or_else(|| crate::Error::user(msg.clone()), |o| o.error(&msg)));
                    }
                    m = rs.scene.objects[obj].modifier;
                }
                None | Some(Shader::Material(_)) => return,
            }
        }
    }

    /// The ambient (indirect) term for a diffuse coefficient (`multambient`;
    /// src/ambient/compute.rs).
    pub fn multambient(&mut self, coef: Color, r: &Ray, normal: Vec3) -> Color {
        self.ambient_term(coef, r, normal)
    }

    /// Is the surface hit flat (polygon or ring; `isflat`)?
    pub fn hit_is_flat(&self, r: &Ray) -> bool {
        match r.target {
            Target::Surface(o) => matches!(self.rs.scene.objects[o].otype, ObjType::Polygon | ObjType::Ring),
            _ => false,
        }
    }

    /// The surface object of source `s` (for a virtual source, the
    /// surface that relays it).
    pub fn source_object(&self, s: usize) -> ObjIndex {
        self.rs.sources[s].obj
    }

    /// The source that virtual source `s` is an image of (None for a real
    /// source).
    pub fn imaged_source(&self, s: usize) -> Option<usize> {
        self.rs.sources[s].virtual_of.map(|link| link.parent)
    }

    /// An illum hit from the front blocks shadow rays aimed at a glow or
    /// illum behind it (`illumblock`).
    pub fn illum_blocks(&self, r: &Ray) -> bool {
        let Some(s) = r.source else { return false };
        let src = &self.rs.sources[s];
        src.virtual_of.is_none()
            && r.rod > 0.0
            && self.rs.surface_shader(src.obj).and_then(Material::emitter).is_some_and(|e| e.is_weak_source())
    }

    pub fn modifier_is_transparent(&self, m: ObjIndex) -> bool {
        self.rs.material_of_modifier(m).is_some_and(|mat| mat.transparent)
    }

    pub fn modifier_has_material(&self, m: ObjIndex) -> bool {
        self.rs.material_of_modifier(m).is_some()
    }

    /// A unit vector perpendicular to `n` for sampling frames
    /// (`getperpendicular`; random with `-u+`).
    pub fn perpendicular(&mut self, n: Vec3) -> Vec3 {
        let mut v = if self.rs.options.uncorrelated {
            Vec3::new(self.uniform() - 0.5, self.uniform() - 0.5, self.uniform() - 0.5)
        } else {
            Vec3::new(0.5, 0.5, 0.5)
        };
        // Take the axis least aligned with n when v happens to be parallel.
        let mut u = v - n * v.dot(n);
        if u.length_squared() < 1e-12 {
            v = if n.x.abs() < 0.6 { Vec3::X } else if n.y.abs() < 0.6 { Vec3::Y } else { Vec3::Z };
            u = v - n * v.dot(n);
        }
        u.normalize()
    }
}

/// Attenuate a shadow ray's value by the medium it crossed (the part of
/// `rayparticipate` a shadow ray gets: it scatters nothing in).
pub fn participate(r: &mut Ray) {
    crate::render::medium::attenuate(r);
}

/// The nearest surface along a ray, closer than `tmax`, with Radiance's
/// tie-break between coincident surfaces (`localhit`).
pub(crate) fn nearest_hit(rs: &RenderScene, org: Vec3, dir: Vec3, tmax: f64) -> Option<crate::accel::bvh::Hit> {
    let prefer = |cand, cand_rod, best, best_rod| prefer_hit(rs, cand, cand_rod, best, best_rod);
    rs.bvh.closest_hit(org, dir, tmax, &HitRules { skip: &|_| false, prefer: &prefer })
}

/// Coincident-hit tie-break (raytrace.c `rayreject`, §2.1): should the
/// candidate replace the current best? Both are shading objects, with the
/// −D·N of their hits.
fn prefer_hit(rs: &RenderScene, cand: ObjIndex, rod_new: f64, best: ObjIndex, rod_old: f64) -> bool {
    let mnew = rs.surface_material(cand);
    let mold = rs.surface_material(best);
    let transp = |m: ObjIndex| rs.scene.objects[m].otype.is_transparent();
    match (mnew, mold) {
        (None, Some(_)) => return false,
        (Some(_), None) => return true,
        (Some(a), Some(b)) => {
            if transp(a) && !transp(b) {
                return false;
            }
            if transp(b) && !transp(a) {
                return true;
            }
        }
        (None, None) => {}
    }
    if rod_new <= 0.0 {
        if rod_old > 0.0 {
            return false;
        }
    } else if rod_old <= 0.0 {
        return true;
    }
    // The later modifier definition wins; with the same modifier, the
    // later object: Radiance tests a leaf's set from its last member down
    // and keeps the first of equal hits.
    let omod = |o: ObjIndex| rs.scene.objects[o].modifier.map_or(-1, |m| m as i64);
    (omod(best), best) < (omod(cand), cand)
}

impl Tracer<'_> {
    /// The `-o` fields of a finished ray.
    pub fn record_of(&self, r: &Ray) -> RayRecord {
        let obj = r.target.object();
        let mut rec = RayRecord::missed(r.org, r.dir);
        rec.value = r.value;
        rec.weight = r.weight;
        rec.coefficient = match r.source {
            Some(s) if Some(self.source_object(s)) != obj => Color::ZERO,
            _ => r.path_coef * r.coef,
        };
        rec.contribution = r.path_coef * r.coef * r.value;
        rec.first_length = r.t;
        rec.effective_length = r.effective_length();
        rec.uv = r.uv;
        rec.point = r.point;
        rec.mirrored = r.mirrored;
        rec.mirrored_length = r.mirrored_length;
        rec.unmirrored = r.value - r.mirrored;
        rec.unmirrored_length = r.unmirrored_length;
        rec.depth = r.depth;
        rec.shadow = r.crtype & rtype::SHADOW != 0;
        rec.hit = obj.is_some();
        rec.surface = obj;
        if let Some(o) = obj {
            rec.modifier = self.rs.scene.objects[o].modifier;
            rec.material = self.rs.surface_material(o);
            rec.normal = r.perturbed_normal().0;
            rec.geometric_normal = r.geometric_normal();
        }
        rec
    }
}
