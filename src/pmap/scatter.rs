//! Photon tracing through the scene's materials (pmap.c `tracePhoton`,
//! pmapmat.c's per-material photon functions), in one place: a photon
//! finds its next surface through the [`Tracer`] (the renderer's own
//! intersection and patterns), is stored where the surface is diffuse, and
//! is then reflected, transmitted or absorbed by Russian roulette on the
//! material's albedo. Plastic, metal, trans, mirror, glass, dielectric and
//! interface (absorbing along the way inside) and the emitters (which
//! absorb) are built; a photon meeting any other material
//! stops the run with an error naming it.

use super::perpendicular as frame;
use super::random::Rand48;
use super::{Photon, PmapType};
use crate::ambient::compute::AmbientSet;
use crate::color::mean;
use crate::io::picture::rgbe_f32;
use crate::material::{Model, NormalKind};
use crate::render::ray::{rtype, Ray, Target};
use crate::render::trace::Tracer;
use crate::{Color, Error, Result, Vec3, FTINY};
use std::f64::consts::PI;

/// Ray types of scattered photons (pmapmat.h).
const DIFFREFL: u32 = rtype::REFLECTED | rtype::RAMBIENT;
const DIFFTRANS: u32 = rtype::REFLECTED | rtype::TAMBIENT | rtype::TRANS;
const SPECREFL: u32 = rtype::REFLECTED | rtype::RSPECULAR;
const SPECTRANS: u32 = rtype::REFLECTED | rtype::TSPECULAR | rtype::TRANS;

/// Tries at sampling a rough specular direction (`MAXITER`).
const MAX_ITER: usize = 10;

/// The photons one map collects as they are traced (the photon heap).
#[derive(Clone, Debug)]
pub struct Heap {
    pub kind: PmapType,
    /// Photons wanted (this thread's share).
    pub target: u64,
    /// Probability of keeping a photon (`distribRatio`).
    pub ratio: f64,
    pub rng: Rand48,
    pub photons: Vec<Photon>,
}

/// The generators a thread's photons draw from (pmaprand.c).
#[derive(Clone, Debug)]
pub struct Rngs {
    pub medium: Rand48,
    pub part: Rand48,
    pub emit: Rand48,
    pub count: Rand48,
    pub scatter: Rand48,
    pub roulette: Rand48,
}

/// Everything tracing needs.
pub struct PhotonTracer<'a> {
    pub tracer: Tracer<'a>,
    pub rngs: Rngs,
    pub heaps: Vec<Heap>,
    pub max_bounce: i32,
    pub ambient_set: &'a AmbientSet,
    pub backface_visible: bool,
    /// Regions of interest (`-api`, `-apI`): photons are stored only inside one.
    pub regions: &'a [Region],
    /// Antimatter sensors (`-aps`): their materials (photons entering are stored).
    pub sensors: &'a [usize],
}

/// A region of interest: a box (centre and half sizes) or a sphere
/// (centre and squared radius).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Region {
    Box { center: Vec3, half: Vec3 },
    Sphere { center: Vec3, radius2: f64 },
}

impl Region {
    fn holds(&self, p: Vec3) -> bool {
        match *self {
            Region::Box { center, half } => {
                let d = (p - center).abs();
                d.x <= half.x && d.y <= half.y && d.z <= half.z
            }
            Region::Sphere { center, radius2 } => (p - center).length_squared() <= radius2,
        }
    }
}

/// What a photon does at a plastic-like surface.
enum Lobe {
    SpecularReflection,
    SpecularTransmission,
    DiffuseReflection,
    DiffuseTransmission,
}

/// A photon in flight: its ray and colour (mean 1).
struct InFlight {
    ray: Ray,
    color: Color,
}

/// Normalise a colour to mean 1 (`colorNorm`).
fn color_norm(c: Color) -> Color {
    let m = mean(c);
    if m == 0.0 { c } else { c / m }
}

impl PhotonTracer<'_> {
    /// Trace one emitted photon until it is absorbed or leaves the scene.
    /// A photon from a port (`port`: its surface) ends unless its first
    /// surface is the port or shares its material (the rejection that
    /// compensates the flux of partitions reaching past the port's edges).
    pub fn trace(&mut self, org: Vec3, dir: Vec3, color: Color, rmax: f64, src: usize, port: Option<usize>) -> Result<()> {
        let mut ray = Ray::primary(org, dir.normalize_or_zero(), rmax);
        ray.source = Some(src);
        let mut p = Some(InFlight { ray, color });
        let mut port = port;
        while let Some(InFlight { mut ray, color }) = p.take() {
            if ray.level > self.max_bounce {
                return Ok(());
            }
            // Inside an absorbing volume (a dielectric's), the photon meets
            // the medium after a random free path and is absorbed there
            // (`photonParticipate`, with no scattering albedo).
            let ext = ray.extinction;
            let m = mean(ext);
            if m > FTINY {
                ray.rmax = -self.rngs.medium.next().ln() / m;
            }
            if !self.tracer.local_hit(&mut ray) {
                return Ok(());
            }
            let color = if m > FTINY {
                let t = ray.t;
                color_norm(color * Color::new((-t * ext.x).exp(), (-t * ext.y).exp(), (-t * ext.z).exp()))
            } else {
                color
            };
            let Target::Surface(obj) = ray.target else { return Ok(()) };
            let rs = self.tracer.rs;
            if let Some(po) = port.take() {
                if obj != po && rs.surface_material(po) != rs.surface_material(obj) {
                    return Ok(());
                }
            }
            let o = &rs.scene.objects[obj];
            // Void surfaces, and those an antimatter the photon is inside
            // clips, pass it on unchanged.
            let clipped = o.modifier.is_some_and(|m| crate::render::clip::is_clipped(&ray.clip, m));
            p = if clipped {
                self.next(&ray, rtype::TRANS, ray.dir, color, None)
            } else {
                self.shade_chain(&mut ray, obj, color, o.modifier)?
            };
        }
        Ok(())
    }

    /// Walk the modifier chain from `m` as `rayshade` does: patterns and
    /// textures apply to the photon, a mixture picks one of its two
    /// modifiers by roulette on its coefficient (`mx_funcPhotonScatter`),
    /// the material scatters; no material (void) passes the photon on.
    fn shade_chain(&mut self, ray: &mut Ray, obj: usize, color: Color, m: Option<usize>) -> Result<Option<InFlight>> {
        use crate::pattern::Outcome;
        use crate::render::scene::Shader;
        let rs = self.tracer.rs;
        let mut m = m;
        for _ in 0..=rs.scene.len() {
            let Some(mi) = m else { break };
            match rs.shaders[mi] {
                None => break,
                Some(Shader::Synonym(t)) => m = Some(t),
                Some(Shader::Material(i)) => return self.scatter(ray, obj, color, &rs.materials[i]),
                Some(Shader::Pattern(p)) => match self.tracer.apply_modifier(ray, p) {
                    Outcome::Mix { fore, back, coef } => {
                        m = if self.rngs.roulette.next() < coef.clamp(0.0, 1.0) { fore } else { back };
                    }
                    Outcome::Select(chosen) => m = chosen,
                    Outcome::Done => m = rs.scene.objects[rs.patterns.mods[p].obj].modifier,
                },
            }
        }
        Ok(self.next(ray, rtype::TRANS, ray.dir, color, None))
    }

    /// Scatter by material `mat` (the per-material photon functions).
    fn scatter(&mut self, ray: &mut Ray, obj: usize, color: Color, mat: &crate::material::Material) -> Result<Option<InFlight>> {
        let rs = self.tracer.rs;
        Ok(match &mat.model {
            Model::Normal(n) => self.normal(ray, obj, color, n, mat.omod),
            Model::Mirror(m) => self.mirror(ray, color, m.color, mat.omod),
            Model::Glass(g) => self.glass(ray, color, g.transmissivity, g.index, mat.omod),
            Model::Dielectric(d) => self.dielectric(ray, color, d, mat.omod),
            Model::Aniso(a) => self.aniso(ray, obj, color, a, mat.omod),
            Model::Emitter(_) => None,
            Model::Antimatter(a) => {
                // `clipPhotonScatter`: entering adds its modifiers to the
                // clip set, leaving removes them; a sensor stores photons
                // entering it; inside a cut-out volume the face is
                // scattered by mod1, flipped.
                let entering = ray.rod > 0.0;
                ray.next_clip = crate::render::clip::after_antimatter(&ray.clip, &a.mods, entering);
                if entering && self.sensors.contains(&mat.obj) {
                    self.store(ray, obj, color);
                }
                if a.shades_face && crate::render::clip::crossings_of(&ray.clip, &a.mods) > 0 {
                    if let Some(face) = a.face.and_then(|f| rs.material_of_modifier(f)) {
                        ray.flip_surface();
                        return self.scatter(ray, obj, color, face);
                    }
                }
                self.next(ray, rtype::TRANS, ray.dir, color, None)
            }
            _ => {
                let m = &rs.scene.objects[mat.obj];
                return Err(Error::unsupported(format!(
                    "mkpmap: {} \"{}\" (the material of \"{}\"): photon scattering by {} is not built yet",
                    m.otype.name(),
                    m.name,
                    rs.scene.objects[obj].name,
                    m.otype.name()
                )));
            }
        })
    }

    /// The next photon ray from `ray`'s hit (`photonRay`): type `rt`,
    /// direction `dir`, colour attenuated by `atten` and renormalised.
    fn next(&mut self, ray: &Ray, rt: u32, dir: Vec3, color: Color, atten: Option<Color>) -> Option<InFlight> {
        // A transfer takes on the type of the photon it continues, so one
        // that continues a reflected photon does not count as crossing an
        // antimatter's listed surface (clipPhotonScatter's count skips
        // reflected links).
        let mut out = if rt == rtype::TRANS && ray.rtype & rtype::RAYREFL != 0 && ray.clip_hit != crate::render::ray::NO_CLIP_MOD {
            let mut r = ray.clone();
            r.clip_hit = crate::render::ray::NO_CLIP_MOD;
            r.spawn(rt, None)?
        } else {
            ray.spawn(rt, None)?
        };
        if rt == rtype::TRANS {
            out.rtype |= ray.rtype;
        }
        out.aim(dir.normalize_or_zero());
        out.rmax = if ray.rmax > FTINY { ray.rmax - ray.t } else { 0.0 };
        if ray.rmax > FTINY && out.rmax <= FTINY {
            return None; // travelled its limit
        }
        let color = match atten {
            Some(a) => color_norm(color * a),
            None => color,
        };
        Some(InFlight { ray: out, color })
    }

    /// Store the photon at `ray`'s hit in the maps that take it (`addPhotons`).
    fn store(&mut self, ray: &Ray, obj: usize, color: Color) {
        let rs = self.tracer.rs;
        let direct_mod = rs.scene.objects[obj].modifier;
        if direct_mod.is_some_and(|m| rs.scene.objects[m].otype.is_emitter()) {
            return;
        }
        if !self.ambient_set.allows(direct_mod) {
            return;
        }
        if !self.regions.is_empty() && !self.regions.iter().any(|r| r.holds(ray.point)) {
            return;
        }
        let caustic = ray.rtype & rtype::SPECULAR != 0;
        for h in &mut self.heaps {
            let wanted = match h.kind {
                PmapType::Direct => ray.level == 0,
                PmapType::Global | PmapType::PreComp => ray.level > 0,
                PmapType::Caustic => ray.level > 0 && caustic,
                _ => false,
            };
            if !wanted || h.rng.next() > h.ratio {
                continue;
            }
            let flux = color / if h.ratio != 0.0 { h.ratio } else { 1.0 };
            let p = ray.point;
            let n = ray.normal;
            h.photons.push(Photon {
                pos: [p.x as f32, p.y as f32, p.z as f32],
                norm: [(127.0 * n.x) as i8, (127.0 * n.y) as i8, (127.0 * n.z) as i8],
                flags: (caustic as u8) << 2,
                flux: rgbe_f32([flux.x as f32, flux.y as f32, flux.z as f32]),
                primary: 0,
            });
        }
    }

    /// A cosine-weighted direction about `n` (`diffPhotonScatter`).
    fn diffuse_dir(&mut self, n: Vec3) -> Vec3 {
        let cos2 = self.rngs.scatter.next();
        let (cos_t, sin_t) = (cos2.sqrt(), (1.0 - cos2).sqrt());
        let phi = 2.0 * PI * self.rngs.scatter.next();
        let (u, v) = frame(n);
        (u * (phi.cos() * sin_t) + v * (phi.sin() * sin_t) + n * cos_t).normalize_or_zero()
    }

    /// Turn the hit to face the photon, applying the material's patterns;
    /// false when a back face absorbs it (`-bv-`, opaque materials).
    fn face(&mut self, ray: &mut Ray, transmits: bool, omod: Option<usize>) -> bool {
        if ray.rod < 0.0 && !self.backface_visible && !transmits {
            return false;
        }
        self.tracer.raytexture(ray, omod);
        if ray.rod < 0.0 {
            ray.flip_surface();
        }
        true
    }

    /// plastic, metal, trans (`normalPhotonScatter`).
    fn normal(&mut self, ray: &mut Ray, obj: usize, color: Color, m: &crate::material::Normal, omod: Option<usize>) -> Option<InFlight> {
        let trans_kind = m.kind == NormalKind::Trans;
        if !self.face(ray, trans_kind, omod) {
            return None;
        }
        let mut alpha2 = m.rough * m.rough;
        let pure = alpha2 <= FTINY;
        let has_texture = ray.has_texture();
        let (pnorm, pdot) = if has_texture { ray.perturbed_normal() } else { (ray.normal, ray.rod) };
        let pdot = pdot.max(0.001);
        let mcolor = m.color * ray.pcol;
        let mut rspec = m.spec;
        let fresnel = if pure && rspec > FTINY {
            let f = (-5.85 * ray.rod).exp() - 0.00287989916;
            rspec += f * (1.0 - rspec);
            f
        } else {
            0.0
        };
        let (trans, tspec, tdiff) = if trans_kind {
            let t = m.trans * (1.0 - rspec);
            let ts = t * m.tspec;
            (t, ts, t - ts)
        } else {
            (0.0, 0.0, 0.0)
        };
        let scolor = if rspec > FTINY {
            if m.kind != NormalKind::Metal {
                Color::splat(rspec)
            } else if fresnel > FTINY {
                let d = rspec * (1.0 - fresnel);
                Color::splat(fresnel) + mcolor * d
            } else {
                mcolor * rspec
            }
        } else {
            Color::ZERO
        };
        let lobe = self.choose_lobe(ray, obj, color, mcolor, scolor, 1.0 - trans - rspec, tdiff, tspec)?;
        match lobe {
            Lobe::SpecularReflection => {
                let dir = if pure {
                    let mut v = ray.dir + pnorm * (2.0 * pdot);
                    if has_texture && v.dot(ray.normal) <= FTINY {
                        v = ray.dir + ray.normal * (2.0 * ray.rod);
                    }
                    v
                } else {
                    self.rough_reflection(ray, pnorm, alpha2)?
                };
                self.next(ray, SPECREFL, dir, color, Some(scolor))
            }
            Lobe::SpecularTransmission => {
                let prdir = ray.dir; // a texture's bend is not applied (Phong smoothing aside)
                let dir = if pure {
                    prdir
                } else {
                    alpha2 = alpha2.max(0.0);
                    self.rough_transmission(ray, pnorm, prdir, alpha2)?
                };
                self.next(ray, SPECTRANS, dir, color, Some(mcolor))
            }
            Lobe::DiffuseReflection => {
                let dir = self.diffuse_dir(if has_texture { pnorm } else { ray.normal });
                self.next(ray, DIFFREFL, dir, color, Some(mcolor))
            }
            Lobe::DiffuseTransmission => {
                ray.flip_surface();
                let dir = self.diffuse_dir(if has_texture { -pnorm } else { ray.normal });
                self.next(ray, DIFFTRANS, dir, color, Some(mcolor))
            }
        }
    }

    /// Store the photon where the surface is diffuse, then pick what
    /// becomes of it by Russian roulette on the lobes' albedos (None:
    /// absorbed), as `normalPhotonScatter` and `anisoPhotonScatter` do.
    #[allow(clippy::too_many_arguments)]
    fn choose_lobe(&mut self, ray: &Ray, obj: usize, color: Color, mcolor: Color, scolor: Color, rdiff: f64, tdiff: f64, tspec: f64) -> Option<Lobe> {
        let avg = mean(mcolor);
        let (prdiff, ptdiff, prspec, ptspec) = (avg * rdiff, avg * tdiff, mean(scolor), avg * tspec);
        if prdiff > FTINY || ptdiff > FTINY {
            self.store(ray, obj, color);
        }
        let xi = self.rngs.roulette.next();
        let mut albedo = prdiff + ptdiff + prspec + ptspec;
        if xi > albedo {
            return None;
        }
        albedo -= prspec;
        if xi > albedo {
            return Some(Lobe::SpecularReflection);
        }
        albedo -= ptspec;
        if xi > albedo {
            return Some(Lobe::SpecularTransmission);
        }
        albedo -= prdiff;
        Some(if xi > albedo { Lobe::DiffuseReflection } else { Lobe::DiffuseTransmission })
    }

    /// A Gaussian-rough reflection about `pnorm` (`isoSpecPhotonScatter`).
    fn rough_reflection(&mut self, ray: &Ray, pnorm: Vec3, alpha2: f64) -> Option<Vec3> {
        let (u, v) = frame(pnorm);
        for _ in 0..MAX_ITER {
            let phi = 2.0 * PI * self.rngs.scatter.next();
            let d2 = self.rngs.scatter.next();
            let d = if d2 <= FTINY { 1.0 } else { (alpha2 * -d2.ln()).sqrt() };
            let h = pnorm + (u * phi.cos() + v * phi.sin()) * d;
            let k = -2.0 * h.dot(ray.dir) / (1.0 + d * d);
            let dir = ray.dir + h * k;
            if dir.dot(ray.normal) > FTINY {
                return Some(dir);
            }
        }
        None
    }

    /// A Gaussian-rough transmission about `prdir`.
    fn rough_transmission(&mut self, ray: &Ray, pnorm: Vec3, prdir: Vec3, alpha2: f64) -> Option<Vec3> {
        let (u, v) = frame(pnorm);
        for _ in 0..MAX_ITER {
            let phi = 2.0 * PI * self.rngs.scatter.next();
            let d2 = self.rngs.scatter.next();
            let d = if d2 <= FTINY { 1.0 } else { (-d2.ln() * alpha2).sqrt() };
            let dir = prdir + (u * phi.cos() + v * phi.sin()) * d;
            if dir.dot(ray.normal) < -FTINY {
                return Some(dir.normalize_or_zero());
            }
        }
        None
    }

    /// plastic2, metal2, trans2 (`anisoPhotonScatter`): as plastic, with
    /// the specular directions drawn from the anisotropic Gaussian about
    /// the material's u and v; a u along the normal (no v) absorbs the
    /// specular part.
    fn aniso(&mut self, ray: &mut Ray, obj: usize, color: Color, m: &crate::material::Aniso, omod: Option<usize>) -> Option<InFlight> {
        use crate::material::AnisoKind;
        let trans_kind = m.kind == AnisoKind::Trans2;
        if !self.face(ray, trans_kind, omod) {
            return None;
        }
        let (pnorm, _) = ray.perturbed_normal();
        let mcolor = m.color * ray.pcol;
        let rspec = m.spec;
        let (trans, tspec, tdiff) = if trans_kind {
            let t = m.trans * (1.0 - rspec);
            (t, t * m.tspec, t - t * m.tspec)
        } else {
            (0.0, 0.0, 0.0)
        };
        let base = if m.kind == AnisoKind::Metal2 { mcolor } else { Color::ONE };
        let scolor = if rspec > FTINY { base * rspec } else { Color::ZERO };
        let (ua, va) = (m.urough, m.vrough);
        match self.choose_lobe(ray, obj, color, mcolor, scolor, 1.0 - trans - rspec, tdiff, tspec)? {
            Lobe::SpecularReflection => {
                let (u, v) = self.aniso_axes(ray, m, pnorm)?;
                let dir = self.aniso_dir(ray, pnorm, u, v, ua, va, false)?;
                self.next(ray, SPECREFL, dir, color, Some(scolor))
            }
            Lobe::SpecularTransmission => {
                let (u, v) = self.aniso_axes(ray, m, pnorm)?;
                let dir = self.aniso_dir(ray, pnorm, u, v, ua, va, true)?;
                self.next(ray, SPECTRANS, dir, color, Some(mcolor))
            }
            Lobe::DiffuseReflection => {
                let dir = self.diffuse_dir(pnorm);
                self.next(ray, DIFFREFL, dir, color, Some(mcolor))
            }
            Lobe::DiffuseTransmission => {
                ray.flip_surface();
                let dir = self.diffuse_dir(-pnorm);
                self.next(ray, DIFFTRANS, dir, color, Some(mcolor))
            }
        }
    }

    /// The material's u and v at the hit (`getacoords`), None when u lies
    /// along the normal (`SP_BADU`).
    fn aniso_axes(&mut self, ray: &Ray, m: &crate::material::Aniso, pnorm: Vec3) -> Option<(Vec3, Vec3)> {
        let u = crate::material::aniso::orientation_vector(&mut self.tracer, ray, m.obj, &m.space, &m.u);
        let v = pnorm.cross(u);
        let len = v.length();
        if len == 0.0 {
            return None;
        }
        let v = v / len;
        Some((v.cross(pnorm), v))
    }

    /// A direction from the anisotropic Gaussian (`anisoSpecPhotonScatter`).
    #[allow(clippy::too_many_arguments)]
    fn aniso_dir(&mut self, ray: &Ray, pnorm: Vec3, u: Vec3, v: Vec3, ua: f64, va: f64, transmit: bool) -> Option<Vec3> {
        let prdir = if transmit && ray.has_texture() {
            let p = ray.dir - ray.pert;
            if p.dot(ray.normal) < -FTINY { p.normalize_or_zero() } else { ray.dir }
        } else {
            ray.dir
        };
        for _ in 0..MAX_ITER {
            let phi = 2.0 * PI * self.rngs.scatter.next();
            let (mut cosp, mut sinp) = (phi.cos() * ua, phi.sin() * va);
            let d = (cosp * cosp + sinp * sinp).sqrt();
            cosp /= d;
            sinp /= d;
            let d2 = self.rngs.scatter.next();
            // Radiance's transmission divides by v·u where reflection has v².
            let vv = if transmit { va * ua } else { va * va };
            let d = if d2 <= FTINY { 1.0 } else { (-d2.ln() / (cosp * cosp / (ua * ua) + sinp * sinp / vv)).sqrt() };
            if transmit {
                let dir = prdir + (u * cosp + v * sinp) * d;
                if dir.dot(ray.normal) < -FTINY {
                    return Some(dir.normalize_or_zero());
                }
            } else {
                let h = pnorm + (u * cosp + v * sinp) * d;
                let k = -2.0 * h.dot(ray.dir) / (1.0 + d * d);
                let dir = ray.dir + h * k;
                if dir.dot(ray.normal) > FTINY {
                    return Some(dir);
                }
            }
        }
        None
    }

    /// mirror (`mirrorPhotonScatter`): the back is black.
    fn mirror(&mut self, ray: &mut Ray, color: Color, mcolor: Color, omod: Option<usize>) -> Option<InFlight> {
        if ray.rod < 0.0 {
            return None;
        }
        self.tracer.raytexture(ray, omod);
        let mcolor = mcolor * ray.pcol;
        if self.rngs.roulette.next() > mean(mcolor) {
            return None;
        }
        let mut dir = ray.dir + ray.normal * (2.0 * ray.rod);
        if ray.has_texture() {
            let (pn, pdot) = ray.perturbed_normal();
            let d = ray.dir + pn * (2.0 * pdot);
            if d.dot(ray.normal) > FTINY {
                dir = d;
            }
        }
        self.next(ray, SPECREFL, dir, color, Some(mcolor))
    }

    /// dielectric and interface (`dielectricPhotonScatter`): refracted or
    /// reflected by Fresnel's odds; the volume entered absorbs on the way.
    fn dielectric(&mut self, ray: &mut Ray, color: Color, d: &crate::material::Dielectric, omod: Option<usize>) -> Option<InFlight> {
        self.tracer.raytexture(ray, omod);
        let has_texture = ray.has_texture();
        let crate::material::dielectric::Boundary { dnorm, cos1, texture_sign: sign, nratio, trans_ext, .. } = d.boundary(ray, Color::ZERO, Color::ZERO);
        let d2 = 1.0 - nratio * nratio * (1.0 - cos1 * cos1);
        let (refl, cos2) = if d2 < FTINY {
            (1.0, 1.0)
        } else {
            let cos2 = d2.sqrt();
            let s = (cos1 - nratio * cos2) / (cos1 + nratio * cos2);
            let p = (1.0 / cos1 - nratio / cos2) / (1.0 / cos1 + nratio / cos2);
            (0.5 * (s * s + p * p), cos2)
        };
        if self.rngs.roulette.next() > refl {
            let d1 = nratio * cos1 - cos2;
            let mut dir = ray.dir * nratio + dnorm * d1;
            if has_texture && dir.dot(ray.normal) * sign >= -FTINY {
                dir = ray.dir * nratio + ray.normal * (d1 * sign);
            }
            let mut out = self.next(ray, rtype::REFRACTED | rtype::RSPECULAR, dir, color, None)?;
            out.ray.extinction = trans_ext;
            Some(out)
        } else {
            let mut dir = ray.dir + dnorm * (2.0 * cos1);
            if has_texture && dir.dot(ray.normal) * sign <= FTINY {
                dir = ray.dir + ray.normal * (2.0 * ray.rod);
            }
            self.next(ray, SPECREFL, dir, color, None)
        }
    }

    /// glass (`glassPhotonScatter`).
    fn glass(&mut self, ray: &mut Ray, color: Color, t: Color, index: f64, omod: Option<usize>) -> Option<InFlight> {
        self.tracer.raytexture(ray, omod);
        if ray.rod < 0.0 {
            ray.flip_surface();
        }
        let has_texture = ray.has_texture();
        let (pnorm, pdot) = if has_texture { ray.perturbed_normal() } else { (ray.normal, ray.rod) };
        let n = index;
        let mcolor = t * ray.pcol;
        let cos2 = ((1.0 - 1.0 / (n * n)) + (pdot / n).powi(2)).sqrt();
        let mcolor = Color::new(mcolor.x.powf(1.0 / cos2), mcolor.y.powf(1.0 / cos2), mcolor.z.powf(1.0 / cos2));
        let r1e = ((pdot - n * cos2) / (pdot + n * cos2)).powi(2);
        let r1m = ((1.0 / pdot - n / cos2) / (1.0 / pdot + n / cos2)).powi(2);
        let per = |d: f64| {
            let d2 = d * d;
            let (r1ed2, r1md2) = (r1e * r1e * d2, r1m * r1m * d2);
            let tr = 0.5 * d * ((1.0 - r1e).powi(2) / (1.0 - r1ed2) + (1.0 - r1m).powi(2) / (1.0 - r1md2));
            let rf = 0.5 * (r1e * (1.0 + (1.0 - 2.0 * r1e) * d2) / (1.0 - r1ed2) + r1m * (1.0 + (1.0 - 2.0 * r1m) * d2) / (1.0 - r1md2));
            (tr, rf)
        };
        let (tx, rx) = per(mcolor.x);
        let (ty, ry) = per(mcolor.y);
        let (tz, rz) = per(mcolor.z);
        let ptrans = (tx + ty + tz) / 3.0;
        let mut albedo = (rx + ry + rz) / 3.0 + ptrans;
        let xi = self.rngs.roulette.next();
        if xi > albedo {
            return None;
        }
        albedo -= ptrans;
        if xi > albedo {
            let mut dir = ray.dir;
            if has_texture {
                let d = ray.dir + ray.pert * (2.0 * (1.0 - n));
                if d.length() > 0.0 {
                    dir = d;
                }
            }
            self.next(ray, SPECTRANS, dir, color, Some(mcolor))
        } else {
            let dir = ray.dir + pnorm * (2.0 * pdot);
            self.next(ray, SPECREFL, dir, color, Some(mcolor))
        }
    }
}
