//! plastic, metal and trans: Ward's isotropic Gaussian model with Radiance's
//! Fresnel estimate and specular-threshold rules (`scene-language.md` §3.1–3.2).

use std::f64::consts::PI;

use crate::render::ray::{rtype, Ray};
use crate::render::trace::{DirectCoefficient, Tracer};
use crate::scene::ObjType;
use crate::{Color, Vec3, FTINY};

/// Radiance 6.0a's Fresnel estimate F(c) = e^(−5.85c) − 0.00202943064 (§3.0).
pub fn fresnel_estimate(c: f64) -> f64 {
    (-5.85 * c).exp() - 0.00202943064
}

/// Minimum specularity for the Fresnel approximation (FRESTHRESH).
const FRESNEL_THRESHOLD: f64 = 0.017999;
/// Attempts at a specular sample above the surface (MAXITER).
const MAX_SPECULAR_TRIES: usize = 10;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalKind {
    Plastic,
    Metal,
    Trans,
}

/// The real arguments of a plastic, metal or trans material.
#[derive(Clone, Debug, PartialEq)]
pub struct Normal {
    pub kind: NormalKind,
    pub color: Color,
    pub spec: f64,
    pub rough: f64,
    pub trans: f64,
    pub tspec: f64,
}

impl Normal {
    pub fn new(otype: ObjType, rargs: &[f64]) -> Option<Normal> {
        let kind = match otype {
            ObjType::Plastic => NormalKind::Plastic,
            ObjType::Metal => NormalKind::Metal,
            ObjType::Trans => NormalKind::Trans,
            _ => return None,
        };
        let want = if kind == NormalKind::Trans { 7 } else { 5 };
        if rargs.len() != want {
            return None;
        }
        Some(Normal {
            kind,
            color: Color::new(rargs[0], rargs[1], rargs[2]),
            spec: rargs[3],
            rough: rargs[4],
            trans: if want == 7 { rargs[5] } else { 0.0 },
            tspec: if want == 7 { rargs[6] } else { 0.0 },
        })
    }
}

/// Specularity flags of one hit (normal.c's SP_*).
mod sp {
    pub const REFL: u32 = 0o1;
    pub const TRAN: u32 = 0o2;
    pub const PURE: u32 = 0o4;
    pub const FLAT: u32 = 0o10;
    pub const RBLT: u32 = 0o20;
    pub const TBLT: u32 = 0o40;
}

/// The material as seen from one hit (normal.c's NORMDAT).
struct NormalHit {
    /// The ray descends from an ambient ray whose specular light the
    /// photon maps hold (`ambRayInPmap`): diffuse direct light only.
    diffuse_only: bool,
    flags: u32,
    /// Material colour × pattern colour.
    mcolor: Color,
    /// Specular colour.
    scolor: Color,
    /// Direction of transmission.
    prdir: Vec3,
    alpha2: f64,
    rdiff: f64,
    rspec: f64,
    trans: f64,
    tdiff: f64,
    tspec: f64,
    pnorm: Vec3,
    pdot: f64,
    /// The ray's direction.
    rdir: Vec3,
    /// Highlight widening for flat sources: (1 − dj) (§3.1).
    flat_widening: f64,
}

impl DirectCoefficient for NormalHit {
    /// Coefficient for a source sample in direction `l` of solid angle ω
    /// (normal.c `dirnorm`, §3.1/§3.2).
    fn coefficient(&self, l: Vec3, omega: f64) -> Color {
        let mut c = Color::ZERO;
        let ldot = self.pnorm.dot(l);
        if if ldot < 0.0 { self.trans <= FTINY } else { self.trans >= 1.0 - FTINY } {
            return c; // wrong side
        }
        let mut lrdiff = self.rdiff;
        let mut ltdiff = self.tdiff;
        if self.flags & sp::PURE != 0
            && self.rspec >= FRESNEL_THRESHOLD
            && (lrdiff > FTINY || ltdiff > FTINY)
        {
            let f = 1.0 - fresnel_estimate(ldot.abs());
            lrdiff *= f;
            ltdiff *= f;
        }
        if ldot > FTINY && lrdiff > FTINY {
            c += self.mcolor * (ldot * omega * lrdiff / PI);
        }
        if ldot < -FTINY && ltdiff > FTINY {
            c += self.mcolor * (-ldot * omega * ltdiff / PI);
        }
        if self.diffuse_only {
            return c;
        }
        if ldot > FTINY && self.flags & (sp::REFL | sp::PURE) == sp::REFL {
            // Gaussian highlight, roughness widened by flat sources (§3.1).
            let mut a2 = self.alpha2;
            if self.flags & sp::FLAT != 0 {
                a2 += self.flat_widening * omega * (0.25 / PI);
            }
            let h = l - self.rdir;
            let hn2 = h.dot(self.pnorm).powi(2);
            let hh = h.dot(h);
            let rho = (-(hh - hn2) / hn2 / a2).exp() * hh / (PI * hn2 * hn2 * a2);
            if rho > FTINY {
                c += self.scolor * (rho * ldot * omega);
            }
        }
        if ldot < -FTINY && self.flags & (sp::TRAN | sp::PURE) == sp::TRAN {
            let a2 = self.alpha2 + omega / PI;
            let rho = ((2.0 * self.prdir.dot(l) - 2.0) / a2).exp() / (PI * a2);
            if rho > FTINY {
                c += self.mcolor * (rho * self.tspec * omega * (-ldot / self.pdot).sqrt());
            }
        }
        c
    }
}

impl Normal {
    /// Shade a ray that hit a surface of this material (normal.c `m_normal`).
    pub fn shade(&self, tracer: &mut Tracer, r: &mut Ray, omod: Option<usize>) -> bool {
        if r.crtype & rtype::SHADOW != 0 && self.kind != NormalKind::Trans {
            return true; // blocks shadow rays
        }
        if r.rod < 0.0 {
            if !tracer.options().backface_visible {
                tracer.raytrans(r);
                return true;
            }
            tracer.raytexture(r, omod);
            r.flip_surface();
        } else {
            tracer.raytexture(r, omod);
        }
        let mut nd = NormalHit {
            diffuse_only: tracer.ambient_ray_in_pmap(r),
            flags: 0,
            mcolor: self.color,
            scolor: Color::ZERO,
            prdir: r.dir,
            alpha2: self.rough * self.rough,
            rdiff: 0.0,
            rspec: self.spec,
            trans: 0.0,
            tdiff: 0.0,
            tspec: 0.0,
            pnorm: r.normal,
            pdot: r.rod,
            rdir: r.dir,
            flat_widening: 1.0 - tracer.options().direct_jitter,
        };
        if nd.alpha2 <= FTINY {
            nd.flags |= sp::PURE;
        }
        let has_texture = r.has_texture();
        if has_texture {
            let (n, d) = r.perturbed_normal();
            nd.pnorm = n;
            nd.pdot = d;
        } else if tracer.hit_is_flat(r) {
            nd.flags |= sp::FLAT;
        }
        if nd.pdot < 0.001 {
            nd.pdot = 0.001;
        }
        nd.mcolor *= r.pcol;
        let fest = if nd.flags & sp::PURE != 0 && nd.rspec >= FRESNEL_THRESHOLD {
            let f = fresnel_estimate(nd.pdot);
            nd.rspec += f * (1.0 - nd.rspec);
            f
        } else {
            0.0
        };
        let specthresh = tracer.options().specular_threshold;
        if self.kind == NormalKind::Trans {
            nd.trans = self.trans * (1.0 - nd.rspec);
            nd.tspec = nd.trans * self.tspec;
            nd.tdiff = nd.trans - nd.tspec;
            if nd.tspec > FTINY {
                nd.flags |= sp::TRAN;
                if nd.flags & sp::PURE == 0 && specthresh >= nd.tspec - FTINY {
                    nd.flags |= sp::TBLT;
                }
                if has_texture && r.crtype & (rtype::SHADOW | rtype::AMBIENT) == 0 {
                    let p = r.dir - r.pert;
                    if p.dot(r.normal) < -FTINY {
                        nd.prdir = p.normalize();
                    }
                }
            }
        }
        nd.rdiff = 1.0 - nd.trans - nd.rspec;
        // Straight transmitted ray (pure transmission).
        if nd.flags & (sp::TRAN | sp::PURE | sp::TBLT) == (sp::TRAN | sp::PURE) {
            let coef = nd.mcolor * nd.tspec;
            if let Some(mut lr) = tracer.child(r, rtype::TRANS, Some(coef)) {
                lr.aim(nd.prdir);
                tracer.rayvalue(&mut lr);
                let v = lr.value * lr.coef;
                r.value += v;
                if nd.tspec >= 1.0 - FTINY {
                    r.mirrored = lr.mirrored * lr.coef;
                    r.mirrored_length = r.t + lr.mirrored_length;
                    r.unmirrored_length = r.t + lr.unmirrored_length;
                } else if nd.tspec > nd.tdiff + nd.rdiff {
                    r.unmirrored_length = r.t + lr.effective_length();
                }
            }
        }
        if r.crtype & rtype::SHADOW != 0 {
            return true;
        }
        if nd.rspec > FTINY {
            nd.flags |= sp::REFL;
            nd.scolor = if self.kind != NormalKind::Metal {
                Color::splat(nd.rspec)
            } else if fest > FTINY {
                let d = self.spec * (1.0 - fest);
                Color::splat(fest) + nd.mcolor * d
            } else {
                nd.mcolor * nd.rspec
            };
            if nd.flags & sp::PURE == 0 && specthresh >= nd.rspec - FTINY {
                nd.flags |= sp::RBLT;
            }
        }
        // Mirror reflection (pure specular).
        if nd.flags & (sp::REFL | sp::PURE | sp::RBLT) == (sp::REFL | sp::PURE) {
            if let Some(mut lr) = tracer.child(r, rtype::REFLECTED, Some(nd.scolor)) {
                let mut d = r.dir + nd.pnorm * (2.0 * nd.pdot);
                if has_texture && d.dot(r.normal) <= FTINY {
                    d = r.dir + r.normal * (2.0 * r.rod);
                }
                lr.aim(d.normalize());
                tracer.rayvalue(&mut lr);
                let v = lr.value * lr.coef;
                r.mirrored = v;
                r.value += v;
                r.mirrored_length = r.t;
                if nd.flags & sp::FLAT != 0 && r.crtype & rtype::AMBIENT != 0 {
                    r.mirrored_length += lr.effective_length();
                }
            }
        }
        if nd.flags & sp::PURE != 0 && nd.rdiff <= FTINY && nd.tdiff <= FTINY {
            return true; // purely specular
        }
        if nd.flags & sp::PURE == 0 {
            self.gaussian_samples(tracer, r, &nd);
        }
        if nd.rdiff > FTINY {
            let mut a = nd.mcolor * nd.rdiff;
            if nd.flags & sp::RBLT != 0 {
                a += nd.scolor;
            }
            let a = tracer.multambient(a, r, nd.pnorm);
            r.value += a;
        }
        if nd.tdiff > FTINY {
            let a = nd.mcolor * if nd.flags & sp::TBLT != 0 { nd.trans } else { nd.tdiff };
            let a = tracer.multambient(a, r, -nd.pnorm);
            r.value += a;
        }
        tracer.direct(r, &nd);
        true
    }

    /// One stochastic specular reflection and transmission sample each
    /// (normal.c `gaussamp`; §3.1), with `-ss` > 1.5 multi-sampling.
    fn gaussian_samples(&self, tracer: &mut Tracer, r: &mut Ray, np: &NormalHit) {
        let want_refl = np.flags & (sp::REFL | sp::RBLT) == sp::REFL;
        let want_tran = np.flags & (sp::TRAN | sp::TBLT) == sp::TRAN;
        if !want_refl && !want_tran {
            return;
        }
        let u = tracer.perpendicular(np.pnorm);
        let v = np.pnorm.cross(u);
        let ss = tracer.options().specular_sampling;
        let minweight = tracer.options().limit_weight;
        if want_refl {
            if let Some(mut sr) = tracer.child(r, rtype::RSPECULAR, Some(np.scolor)) {
                let ntarget = sample_count(ss, r.weight, &mut sr, minweight);
                let mut total = Color::ZERO;
                let (mut taken, mut tries) = (0, 0);
                while taken < ntarget && tries < MAX_SPECULAR_TRIES * ntarget {
                    tries += 1;
                    let (cosp, sinp, d) = gaussian_offset(tracer, np.alpha2, ss);
                    let h = np.pnorm + (u * cosp + v * sinp) * d;
                    let f = -2.0 * h.dot(r.dir) / (1.0 + d * d);
                    let dir = r.dir + h * f;
                    let dn = dir.dot(r.normal);
                    if dn <= FTINY {
                        continue;
                    }
                    sr.clear();
                    sr.aim(dir.normalize());
                    tracer.rayvalue(&mut sr);
                    if ntarget > 1 {
                        // W-G-M-D weighting (§3.1).
                        total += sr.value * (2.0 / (1.0 + r.rod / dn));
                    } else {
                        r.value += sr.value * sr.coef;
                    }
                    taken += 1;
                }
                if ntarget > 1 {
                    r.value += total * sr.coef * (ntarget as f64 / tries as f64);
                }
            }
        }
        if want_tran {
            let coef = np.mcolor * np.tspec;
            if let Some(mut sr) = tracer.child(r, rtype::TSPECULAR, Some(coef)) {
                let ntarget = sample_count(ss, r.weight, &mut sr, minweight);
                let (mut taken, mut tries) = (0, 0);
                while taken < ntarget && tries < MAX_SPECULAR_TRIES * ntarget {
                    tries += 1;
                    let (cosp, sinp, d) = gaussian_offset(tracer, np.alpha2, ss);
                    let dir = np.prdir + (u * cosp + v * sinp) * d;
                    if dir.dot(r.normal) >= -FTINY {
                        continue;
                    }
                    sr.clear();
                    sr.aim(dir.normalize());
                    tracer.rayvalue(&mut sr);
                    r.value += sr.value * sr.coef;
                    taken += 1;
                }
            }
        }
    }
}

/// How many specular samples `-ss` asks for, scaling the child's
/// coefficient and weight to share them.
pub(crate) fn sample_count(ss: f64, parent_weight: f64, sr: &mut Ray, minweight: f64) -> usize {
    if ss <= 1.5 {
        return 1;
    }
    let mut n = (ss * parent_weight + 0.5) as usize;
    if sr.weight <= minweight * n as f64 {
        n = (sr.weight / minweight) as usize;
    }
    if n > 1 {
        let d = 1.0 / n as f64;
        sr.coef *= d;
        sr.weight *= d;
        n
    } else {
        1
    }
}

/// A Gaussian facet offset: azimuth and tangent of the slope (§3.1).
fn gaussian_offset(tracer: &mut Tracer, alpha2: f64, ss: f64) -> (f64, f64, f64) {
    let phi = 2.0 * PI * tracer.uniform();
    let mut x = tracer.uniform();
    if (0.0..1.0).contains(&ss) {
        x = 1.0 - ss * x;
    }
    let d = if x <= FTINY { 1.0 } else { (alpha2 * -x.ln()).sqrt() };
    (phi.cos(), phi.sin(), d)
}
