//! BSDF and aBSDF: materials whose scattering comes from an XML BSDF file
//! (Radiance's m_bsdf.c). The file is read once a process (see
//! [`crate::bsdf::load_cached`]); the material's real arguments add
//! diffuse front and back reflection and diffuse transmission; patterns
//! multiply everything but non-diffuse reflection.
//!
//! - BSDF: strings `thick file ux uy uz funcfile [transform]`. A non-zero
//!   thickness makes the surface a proxy: view and shadow rays (and rays
//!   from the hidden side) pass, transmitted samples and the far side's
//!   ambient and direct light start `thick` behind it. Otherwise shadow
//!   rays stop here, and light comes through only by direct() at this
//!   surface and by sampling.
//! - aBSDF: strings `file ux uy uz funcfile [transform]`. A strong peak
//!   in the transmission ("through" component) passes view and shadow
//!   rays unscattered; samples near it are dropped.

use std::cell::Cell;
use std::f64::consts::PI;
use std::sync::Arc;

use crate::bsdf::{Bsdf, Frame, Query, SampleFlags};
use crate::cal::Expr;
use crate::color::{bright, max_channel};
use crate::error::{warning, Result};
use crate::material::brdf::{compile_material, done, Functions};
use crate::pattern::func::{FunctionSpace, RayHost};
use crate::pattern::Patterns;
use crate::render::ray::{rtype, Ray};
use crate::render::trace::{DirectCoefficient, Tracer};
use crate::scene::{ObjIndex, ObjType, Object};
use crate::{Color, Vec3, FTINY};

#[derive(Clone, Debug, PartialEq)]
pub struct BsdfMaterial {
    pub obj: ObjIndex,
    /// aBSDF (no thickness; a through component).
    pub aperture: bool,
    pub sd: Arc<Bsdf>,
    /// Thickness (BSDF only) then the up vector's three components.
    pub exprs: Vec<Expr>,
    pub space: FunctionSpace,
    pub front: Color,
    pub back: Color,
    pub trans: Color,
    /// How many of the three diffuse triplets were given.
    pub ntriplets: usize,
}

impl BsdfMaterial {
    pub fn decode(obj: ObjIndex, o: &Object, patterns: &mut Patterns) -> Result<BsdfMaterial> {
        let aperture = o.otype == ObjType::ABSDF;
        let first = usize::from(!aperture);
        if o.sargs.len() < first + 5 || o.rargs.len() > 9 || !o.rargs.len().is_multiple_of(3) {
            return Err(o.error("bad # arguments"));
        }
        let exprs: Vec<usize> = if aperture { vec![1, 2, 3] } else { vec![0, 2, 3, 4] };
        let ffile = first + 4;
        let compiled = compile_material(patterns, o, ffile, &exprs)?;
        done(patterns)?;
        let space = FunctionSpace::of(o, ffile)?;
        let file = &o.sargs[first];
        let sd = crate::bsdf::load_cached(file).map_err(|e| e.context(format!("{}: {}", o.loc, o.describe())))?;
        let a = &o.rargs;
        let triplet = |k: usize| if a.len() >= 3 * k + 3 { Color::new(a[3 * k], a[3 * k + 1], a[3 * k + 2]) } else { Color::ZERO };
        Ok(BsdfMaterial {
            obj,
            aperture,
            sd,
            exprs: compiled,
            space,
            front: triplet(0),
            back: triplet(1),
            trans: triplet(2),
            ntriplets: a.len() / 3,
        })
    }

    /// A BSDF whose thickness string is not "0" is a proxy for the detail
    /// geometry around it (`isBSDFproxy`): transparent to `-i` and the
    /// ambient leak test.
    pub fn is_proxy(o: &Object) -> bool {
        o.otype == ObjType::BSDF && o.sargs.first().is_some_and(|s| s != "0")
    }

    /// The expressions' values at this hit (zeros after an error).
    fn evaluate(&self, tracer: &mut Tracer, r: &Ray) -> Vec<f64> {
        let args = &tracer.rs.scene.objects[self.obj].rargs;
        let fns = Functions::new(tracer, RayHost::new(r, &self.space.seen_by(r), args));
        let mut v: Vec<f64> = self.exprs.iter().map(|e| fns.eval(e).unwrap_or(0.0)).collect();
        if fns.raised() {
            v.iter_mut().for_each(|x| *x = 0.0);
        }
        fns.release(tracer, self.obj);
        v
    }

    /// Shade a ray (`m_bsdf`).
    pub fn shade(&self, tracer: &mut Tracer, r: &mut Ray, omod: Option<ObjIndex>) -> bool {
        let hitfront = r.rod > 0.0;
        if !hitfront && !tracer.options().backface_visible {
            tracer.raytrans(r);
            return true;
        }
        let vals = self.evaluate(tracer, r);
        let (mut thick, up) = if self.aperture {
            (0.0, Vec3::new(vals[0], vals[1], vals[2]))
        } else {
            (vals[0], Vec3::new(vals[1], vals[2], vals[3]))
        };
        if (-FTINY..=FTINY).contains(&thick) {
            thick = 0.0;
        }
        let shadow = r.crtype & rtype::SHADOW != 0;
        if thick != 0.0 && (shadow || r.crtype & (rtype::SPECULAR | rtype::AMBIENT) == 0 || (thick > 0.0) != hitfront) {
            tracer.raytrans(r);
            return true;
        }
        if !self.aperture && shadow {
            return true;
        }
        let sd = &*self.sd;
        if shadow && !sd.transmits() {
            return true;
        }
        let mut rdiff = Color::splat(if hitfront { sd.r_lamb_front } else { sd.r_lamb_back });
        if hitfront && self.ntriplets >= 1 {
            rdiff += self.front;
        }
        if !hitfront && self.ntriplets >= 2 {
            rdiff += self.back;
        }
        let mut tdiff = Color::splat(if hitfront { sd.t_lamb_front } else { sd.t_lamb_back });
        if self.ntriplets >= 3 {
            tdiff += self.trans;
        }
        tracer.raytexture(r, omod);
        rdiff *= r.pcol;
        tdiff *= r.pcol;
        let space = self.space.seen_by(r);
        let up = space.forward.vector(up);
        thick *= space.forward.scale;
        let (mut pnorm, _) = r.perturbed_normal();
        let Some((frame, vray)) = Frame::new(pnorm, up).and_then(|f| f.to_local(-r.dir).map(|v| (f, v))) else {
            warning(format!("Illegal orientation vector for {}", tracer.rs.scene.objects[self.obj].describe()));
            return true;
        };
        let seed = (tracer.uniform() * u64::MAX as f64) as u64 | 1;
        let mut nd = BsdfHit {
            sd,
            frame,
            vray,
            pnorm,
            rdiff,
            tdiff,
            pcol: r.pcol,
            cthru: Color::ZERO,
            cthru_surr: Color::ZERO,
            hitfront,
            weight: r.weight,
            ss: tracer.options().specular_sampling,
            sr_vpsa: [0.0; 2],
            mode: Cell::new(Mode::Both),
            rng: Cell::new(seed),
        };
        if self.aperture {
            nd.compute_through();
            if shadow {
                if let Some(mut tr) = tracer.child(r, rtype::TRANS, Some(nd.cthru)) {
                    tr.aim(r.dir);
                    tracer.rayvalue(&mut tr);
                    r.value = tr.value * tr.coef;
                }
                return true;
            }
        }
        let psa = sd.size(vray, None, Query::MinMax);
        nd.sr_vpsa = [psa[0].sqrt(), psa[1].sqrt()];
        if !hitfront {
            pnorm = -pnorm;
            nd.pnorm = pnorm;
        }
        let runsamp = self.sample_sdf(tracer, r, &nd, false, thick);
        let tunsamp = self.sample_sdf(tracer, r, &nd, true, thick);
        let c = rdiff + runsamp;
        if max_channel(c) > FTINY {
            let a = tracer.multambient(c, r, pnorm);
            r.value += a;
        }
        let c = tdiff + tunsamp;
        if max_channel(c) > FTINY {
            let at = r.point;
            if thick != 0.0 {
                r.point += r.normal * thick;
            }
            let a = tracer.multambient(c, r, -pnorm);
            r.point = at;
            r.value += a;
        }
        if !sd.transmits() && max_channel(tdiff) <= FTINY {
            nd.mode.set(Mode::Reflection);
            tracer.direct(r, &nd);
        } else if thick == 0.0 {
            tracer.direct(r, &nd);
        } else {
            nd.mode.set(Mode::Reflection);
            tracer.direct(r, &nd);
            let at = r.point;
            r.point -= r.normal * thick;
            nd.mode.set(Mode::Transmission);
            tracer.direct(r, &nd);
            r.point = at;
        }
        true
    }

    /// Sample the non-diffuse reflection or transmission (`sample_sdf`),
    /// or, below `-st`, return it as a colour for the ambient term.
    fn sample_sdf(&self, tracer: &mut Tracer, r: &mut Ray, nd: &BsdfHit, xmit: bool, thick: f64) -> Color {
        let sd = nd.sd;
        let front = r.rod > 0.0;
        let Some(dfp) = (if xmit { sd.transmission(front) } else { sd.reflection(front) }) else { return Color::ZERO };
        let mut hasthru = xmit && r.crtype & (rtype::SPECULAR | rtype::AMBIENT) == 0 && max_channel(nd.cthru) > FTINY;
        let mut b = 0.0;
        if hasthru {
            if let Some(mut tr) = tracer.child(r, rtype::TRANS, Some(nd.cthru)) {
                tr.aim(r.dir);
                tracer.rayvalue(&mut tr);
                r.value += tr.value * tr.coef;
                r.unmirrored_length = r.t + tr.effective_length();
                b = bright(nd.cthru);
            } else {
                hasthru = false;
            }
        }
        let flags = if xmit { SampleFlags::SPECULAR_T } else { SampleFlags::SPECULAR_R };
        if dfp.max_hemi - b <= FTINY {
            b = 0.0;
        } else {
            let vjit = nd.jitter(nd.sr_vpsa[1]);
            b = (sd.direct_hemi(vjit, flags) - b).max(0.0);
        }
        if b <= tracer.options().specular_threshold + FTINY {
            if b > FTINY {
                return if xmit { r.pcol * b } else { Color::splat(b) };
            }
            return Color::ZERO;
        }
        for comp in dfp.comps.iter().rev() {
            self.sample_component(tracer, r, nd, comp, xmit, hasthru, thick);
        }
        Color::ZERO
    }

    /// Send the samples of one component (`sample_sdcomp`).
    #[allow(clippy::too_many_arguments)]
    fn sample_component(&self, tracer: &mut Tracer, r: &mut Ray, nd: &BsdfHit, comp: &crate::bsdf::Component, xmit: bool, hasthru: bool, thick: f64) {
        let ss = nd.ss;
        let mut ntarget: i64 = 1;
        if ss > 1.5 {
            ntarget = ((ss * r.weight + 0.5) as i64).max(1);
        }
        let minweight = tracer.options().limit_weight;
        let mut n: i64 = 0;
        while n < ntarget {
            let x = if ntarget == 1 {
                let x = tracer.uniform();
                if ss < 1.0 { 0.5 + ss * (x - 0.5) } else { x }
            } else {
                (n as f64 + tracer.uniform()) / ntarget as f64
            };
            let vinc = nd.jitter(nd.sr_vpsa[0]);
            let Some((mut val, dir)) = comp.sample(vinc, x) else { break };
            if val <= FTINY {
                break;
            }
            if hasthru {
                let (dx, dy) = (vinc.x + dir.x, vinc.y + dir.y);
                if dx * dx + dy * dy <= nd.sr_vpsa[0] * nd.sr_vpsa[0] {
                    n += 1;
                    continue;
                }
            }
            let Some(world) = nd.frame.to_world(dir) else { break };
            if ntarget > 1 {
                val /= ntarget as f64;
            }
            let mut coef = Color::splat(val);
            if xmit {
                coef *= r.pcol;
            }
            let rt = if xmit { rtype::TSPECULAR } else { rtype::RSPECULAR };
            let Some(mut sr) = tracer.child(r, rt, Some(coef)) else {
                if n == 0 && ntarget > 1 {
                    let sweight = r.weight * max_channel(coef).min(1.0);
                    let was = ntarget;
                    ntarget = (ntarget as f64 * sweight / (minweight + 1e-20)) as i64;
                    if was == ntarget {
                        break;
                    }
                    n = 0;
                    continue;
                }
                n += 1;
                continue;
            };
            sr.aim(world);
            if xmit && thick != 0.0 {
                sr.org -= r.normal * thick;
            }
            tracer.rayvalue(&mut sr);
            r.value += sr.value * sr.coef;
            n += 1;
        }
    }
}

/// Which part of the scattering a direct() pass takes (`dir_bsdf`,
/// `dir_brdf`, `dir_btdf`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    Both,
    Reflection,
    Transmission,
}

/// The material at one hit (m_bsdf.c's `BSDFDAT`).
struct BsdfHit<'a> {
    sd: &'a Bsdf,
    frame: Frame,
    /// The direction back along the ray, in the BSDF's frame.
    vray: Vec3,
    /// The perturbed normal, toward the ray's side.
    pnorm: Vec3,
    rdiff: Color,
    tdiff: Color,
    pcol: Color,
    cthru: Color,
    cthru_surr: Color,
    hitfront: bool,
    weight: f64,
    ss: f64,
    /// Square roots of the least and largest projected solid angles.
    sr_vpsa: [f64; 2],
    mode: Cell<Mode>,
    /// For the jitter of direct samples (a coefficient has no tracer).
    rng: Cell<u64>,
}

impl BsdfHit<'_> {
    fn random(&self) -> f64 {
        // xorshift64*, seeded from the tracer's stream per hit.
        let mut x = self.rng.get();
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.rng.set(x);
        (x.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// The view direction moved at random within `sr_psa` (scaled by
    /// `-ss` below 1), to blur the BSDF's cells (`bsdf_jitter`).
    fn jitter(&self, sr_psa: f64) -> Vec3 {
        let mut sr = sr_psa;
        if self.ss < 1.0 {
            sr *= self.ss;
        }
        if sr <= FTINY {
            return self.vray;
        }
        let v = Vec3::new(self.vray.x + sr * (0.5 - self.random()), self.vray.y + sr * (0.5 - self.random()), self.vray.z);
        crate::light::normalize(v).0
    }

    /// The non-diffuse BSDF toward a source, averaged over jittered view
    /// directions, less the diffuse part (`direct_specular_OK`); None when
    /// there is none.
    fn direct_specular(&self, ldir: Vec3, omega: f64) -> Option<Color> {
        let sd = self.sd;
        let vsrc = self.frame.to_local(ldir)?;
        if (vsrc.z > 0.0) != (self.vray.z > 0.0) && max_channel(self.cthru) > FTINY {
            let (dx, dy) = (vsrc.x + self.vray.x, vsrc.y + self.vray.y);
            let min_psa = sd.transmission(self.hitfront).map_or(0.0, |d| d.min_proj_sa);
            let tomega = omega * vsrc.z.abs();
            if dx * dx + dy * dy <= (2.5 * 4.0 / PI) * (tomega + min_psa + 2.0 * (tomega * min_psa).sqrt()) {
                // Near the through direction: the surround's BTDF, or nothing.
                return (max_channel(self.cthru_surr) > FTINY).then_some(self.cthru_surr);
            }
        }
        let lamb = match (vsrc.z > 0.0, self.vray.z > 0.0) {
            (true, true) => sd.rf.as_ref().map(|_| sd.r_lamb_front),
            (false, false) => sd.rb.as_ref().map(|_| sd.r_lamb_back),
            (false, true) => sd.transmits().then_some(sd.t_lamb_front),
            (true, false) => sd.transmits().then_some(sd.t_lamb_back),
        }?;
        let diff_y = if lamb > FTINY { lamb / PI } else { 0.0 };
        let tomega = sd.size(self.vray, Some(vsrc), Query::Min)[0];
        let mut nsamp = 1;
        let tsr = tomega.sqrt();
        if tsr > 0.0 {
            nsamp = ((4.0 * self.ss * self.weight + 0.5) as usize).max(1);
        }
        let (mut sum, mut count) = (0.0, 0);
        for _ in 0..nsamp {
            let vjit = self.jitter(tsr);
            let v = sd.eval(vjit, vsrc);
            if v - diff_y <= FTINY {
                count += 1;
                continue;
            }
            let tomega2 = sd.size(vjit, Some(vsrc), Query::Min)[0];
            if tomega2 < 0.12 * tomega {
                continue;
            }
            sum += v;
            count += 1;
        }
        if count == 0 {
            return None;
        }
        let mut v = sum / count as f64;
        if diff_y > FTINY {
            v = (v - diff_y).max(0.0);
        }
        Some(Color::splat(v))
    }

    /// The through component of an aBSDF (`compute_through`): the peak of
    /// the transmission around the view direction, if it stands out from
    /// its surround, less the diffuse transmission.
    fn compute_through(&mut self) {
        const DIRS: [(f64, f64); 29] = [
            (0., 0.), (-0.6, 0.), (0., 0.6), (0., -0.6), (0.6, 0.), (-0.6, 0.6), (-0.6, -0.6), (0.6, 0.6), (0.6, -0.6),
            (-1.2, 0.), (0., 1.2), (0., -1.2), (1.2, 0.), (-1.2, 1.2), (-1.2, -1.2), (1.2, 1.2), (1.2, -1.2), (-1.8, 0.),
            (0., 1.8), (0., -1.8), (1.8, 0.), (-1.8, 1.8), (-1.8, -1.8), (1.8, 1.8), (1.8, -1.8), (-2.4, 0.), (0., 2.4),
            (0., -2.4), (2.4, 0.),
        ];
        let sd = self.sd;
        let Some(dfp) = sd.transmission(self.hitfront) else { return };
        if max_channel(self.pcol) <= FTINY {
            return;
        }
        let rad = dfp.min_proj_sa.sqrt();
        let v = self.vray;
        let mut samples: Vec<(f64, Vec3)> = DIRS
            .iter()
            .map(|&(a, b)| {
                // The direction search is done in single precision in Radiance.
                let (a, b) = (a as f32 as f64, b as f32 as f64);
                let t = crate::light::normalize(Vec3::new(-v.x + a * rad, -v.y + b * rad, -v.z)).0;
                (sd.eval(v, t), t)
            })
            .collect();
        samples.sort_by(|a, b| b.0.total_cmp(&a.0));
        if samples[0].0 <= FTINY {
            return;
        }
        let (mut vpeak, mut vsurr, mut vypeak, mut tomsum, mut tomsurr) = (0.0, 0.0, 0.0, 0.0, 0.0);
        let mut ns = 0.0;
        for i in 0..samples.len() {
            let (vy, t) = samples[i];
            if i > 0 && vy == samples[i - 1].0 {
                continue;
            }
            let tomega = sd.size(v, Some(t), Query::Min)[0];
            let c = vy * tomega;
            if tomega > 1.5 * dfp.min_proj_sa || vypeak > 8.0 * vy * ns {
                if i == 0 {
                    return;
                }
                vsurr += c;
                tomsurr += tomega;
                continue;
            }
            vpeak += c;
            tomsum += tomega;
            vypeak += vy;
            ns += 1.0;
        }
        if tomsurr < 0.2 * tomsum {
            return;
        }
        vsurr /= tomsurr;
        let btdiff = if v.z > 0.0 { sd.t_lamb_front } else { sd.t_lamb_back } / PI;
        let vpeak = (vpeak - tomsum * btdiff).max(0.0);
        let vsurr = (vsurr - btdiff).max(0.0);
        if bright(Color::splat(vpeak)) < 0.0005 {
            return;
        }
        self.cthru = self.pcol * vpeak;
        self.cthru_surr = self.pcol * vsurr;
    }
}

impl DirectCoefficient for BsdfHit<'_> {
    fn coefficient(&self, l: Vec3, omega: f64) -> Color {
        let ldot = self.pnorm.dot(l);
        let mode = self.mode.get();
        let skip = match mode {
            Mode::Both => (-FTINY..=FTINY).contains(&ldot),
            Mode::Reflection => ldot <= FTINY,
            Mode::Transmission => ldot >= -FTINY,
        };
        if skip {
            return Color::ZERO;
        }
        let mut c = Color::ZERO;
        if ldot > 0.0 && max_channel(self.rdiff) > FTINY {
            c += self.rdiff * (ldot * omega / PI);
        }
        if ldot < 0.0 && max_channel(self.tdiff) > FTINY {
            c += self.tdiff * (-ldot * omega / PI);
        }
        let Some(spec) = self.direct_specular(l, omega) else { return c };
        if ldot < 0.0 {
            c += spec * self.pcol * (-ldot * omega);
        } else {
            c += spec * (ldot * omega);
        }
        c
    }
}
