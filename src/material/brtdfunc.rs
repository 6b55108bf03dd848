//! BRTDfunc: expressions for the mirror and through components, functions
//! for the directional-diffuse ones, diffuse triplets for front, back and
//! transmission (`scene-language.md` §3.13; Radiance's m_brdf.c `m_brdf`).
//! The surface is not reoriented to the ray, and shadow rays pass with the
//! through coefficient.

use std::f64::consts::PI;

use crate::cal::{Expr, SlotId};
use crate::color::{bright, max_channel};
use crate::error::{warning, Result};
use crate::material::brdf::{compile_material, compute_error, done, function_direction, Functions};
use crate::pattern::func::{FunctionSpace, RayHost};
use crate::pattern::Patterns;
use crate::render::ray::{rtype, Ray};
use crate::render::trace::{DirectCoefficient, Tracer};
use crate::scene::{ObjIndex, Object};
use crate::{Color, Vec3, FTINY};

/// One channel of the directional-diffuse part.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DirFunc {
    /// `0`: none.
    Zero,
    Call(SlotId),
    /// The same name as an earlier channel: its value.
    Same(usize),
}

#[derive(Clone, Debug, PartialEq)]
pub struct BrtdFunc {
    pub obj: ObjIndex,
    /// Mirror reflection coefficient (strings 1–3).
    pub reflect: [Expr; 3],
    /// Through (specular transmission) coefficient (strings 4–6).
    pub through: [Expr; 3],
    pub dir_funcs: [DirFunc; 3],
    /// Whether the seventh string does not start with `0` (then the
    /// direct part is computed even without diffuse components).
    pub direct_always: bool,
    pub front: Color,
    pub back: Color,
    pub trans: Color,
    pub space: FunctionSpace,
}

impl BrtdFunc {
    pub fn decode(obj: ObjIndex, o: &Object, patterns: &mut Patterns) -> Result<BrtdFunc> {
        if o.sargs.len() < 10 || o.rargs.len() < 9 {
            return Err(o.error("bad # arguments"));
        }
        let e = compile_material(patterns, o, 9, &[0, 1, 2, 3, 4, 5])?;
        let mut dir_funcs = [DirFunc::Zero; 3];
        for k in 0..3 {
            let name = &o.sargs[6 + k];
            dir_funcs[k] = if name == "0" {
                DirFunc::Zero
            } else if let Some(j) = (0..k).find(|&j| o.sargs[6 + j] == *name) {
                DirFunc::Same(j)
            } else {
                DirFunc::Call(patterns.function(name)?)
            };
        }
        done(patterns)?;
        let [r0, r1, r2, t0, t1, t2]: [Expr; 6] = e.try_into().map_err(|_| o.error("bad # arguments"))?;
        let a = &o.rargs;
        Ok(BrtdFunc {
            obj,
            reflect: [r0, r1, r2],
            through: [t0, t1, t2],
            dir_funcs,
            direct_always: !o.sargs[6].starts_with('0'),
            front: Color::new(a[0], a[1], a[2]),
            back: Color::new(a[3], a[4], a[5]),
            trans: Color::new(a[6], a[7], a[8]),
            space: FunctionSpace::of(o, 9)?,
        })
    }

    /// The ray variables with the BRDF ones of this hit.
    fn host<'a>(&self, tracer: &Tracer<'a>, r: &Ray, pnorm: Vec3, pdot: f64, mcolor: Color) -> RayHost<'a> {
        let args = &tracer.rs.scene.objects[self.obj].rargs;
        let space = self.space.seen_by(r);
        let mut host = RayHost::new(r, &space, args);
        host.set_brdf(&space, pnorm, pdot, mcolor);
        host
    }

    /// A coefficient from three expressions; None after an error.
    fn coefficient_of<'a>(&self, tracer: &mut Tracer<'a>, host: RayHost<'a>, e: &[Expr; 3]) -> Option<Color> {
        let fns = Functions::new(tracer, host);
        let mut c = [0.0; 3];
        let mut ok = true;
        for k in 0..3 {
            match fns.eval(&e[k]) {
                Some(v) => c[k] = v,
                None => ok = false,
            }
        }
        let raised = fns.raised();
        fns.release(tracer, self.obj);
        if !ok {
            return None;
        }
        if raised {
            compute_error(tracer, self.obj);
            return None;
        }
        Some(Color::from_array(c))
    }

    /// Shade a ray (`m_brdf`).
    pub fn shade(&self, tracer: &mut Tracer, r: &mut Ray, omod: Option<ObjIndex>) -> bool {
        let front = r.rod > 0.0;
        let mut rdiff = if front { self.front } else { self.back };
        let mut tdiff = self.trans;
        tracer.raytexture(r, omod);
        let has_texture = r.has_texture();
        let (mut pnorm, mut pdot) = if has_texture { r.perturbed_normal() } else { (r.normal, r.rod) };
        if r.rod < 0.0 {
            pdot = -pdot;
            pnorm = -pnorm;
            r.pert = -r.pert;
        }
        let mcolor = r.pcol;
        rdiff *= mcolor;
        tdiff *= mcolor;
        let hasrefl = max_channel(rdiff) > FTINY;
        let hastrans = max_channel(tdiff) > FTINY;
        // Through component.
        let host = self.host(tracer, r, pnorm, pdot, mcolor);
        if let Some(coef) = self.coefficient_of(tracer, host, &self.through) {
            if let Some(mut sr) = tracer.child(r, rtype::TRANS, Some(coef)) {
                let plain = !has_texture || r.crtype & (rtype::SHADOW | rtype::AMBIENT) != 0;
                let mut dir = r.dir;
                if !plain {
                    let d = r.dir - r.pert;
                    let len = d.length();
                    if len == 0.0 {
                        warning(format!("illegal perturbation for {}", tracer.rs.scene.objects[self.obj].describe()));
                    } else {
                        dir = d / len;
                    }
                }
                sr.aim(dir);
                tracer.rayvalue(&mut sr);
                r.value += sr.value * sr.coef;
                if plain && 1.0 > bright(tdiff) + bright(rdiff) {
                    r.unmirrored_length = r.t + sr.effective_length();
                }
            }
        }
        if r.crtype & rtype::SHADOW != 0 {
            return true;
        }
        // Mirror component.
        if let Some(coef) = self.coefficient_of(tracer, host, &self.reflect) {
            if let Some(mut sr) = tracer.child(r, rtype::REFLECTED, Some(coef)) {
                // Unit already (Radiance does not renormalise it).
                sr.aim(r.dir + pnorm * (2.0 * pdot));
                tracer.rayvalue(&mut sr);
                let v = sr.value * sr.coef;
                r.mirrored = v;
                r.value += v;
                r.mirrored_length = r.t;
                if tracer.hit_is_flat(r) && (!has_texture || r.crtype & rtype::AMBIENT != 0) {
                    r.mirrored_length += sr.effective_length();
                }
            }
        }
        if hasrefl {
            let a = tracer.multambient(rdiff, r, pnorm);
            r.value += a;
        }
        if hastrans {
            let a = tracer.multambient(tdiff, r, -pnorm);
            r.value += a;
        }
        if hasrefl || hastrans || self.direct_always {
            let rs = tracer.rs;
            let hit = BrtdHit {
                m: self,
                space: self.space.seen_by(r),
                fns: Functions::new(tracer, host),
                pnorm,
                rdiff,
                tdiff,
                object: &rs.scene.objects[self.obj],
            };
            tracer.direct(r, &hit);
            hit.fns.release(tracer, self.obj);
        }
        true
    }
}

struct BrtdHit<'m, 'a> {
    m: &'m BrtdFunc,
    /// The material's function space as this hit sees it.
    space: std::borrow::Cow<'m, FunctionSpace>,
    fns: Functions<'a>,
    pnorm: Vec3,
    rdiff: Color,
    tdiff: Color,
    object: &'a Object,
}

impl DirectCoefficient for BrtdHit<'_, '_> {
    /// `dirbrdf` for BRTDfunc: diffuse from the triplets, the three
    /// directional functions for the rest.
    fn coefficient(&self, l: Vec3, omega: f64) -> Color {
        let ldot = self.pnorm.dot(l);
        if (-FTINY..=FTINY).contains(&ldot) {
            return Color::ZERO;
        }
        let mut c = if ldot > 0.0 { self.rdiff * (ldot * omega / PI) } else { self.tdiff * (-ldot * omega / PI) };
        let lddx = function_direction(&self.space, l, omega);
        self.fns.clear();
        let mut f = [0.0; 3];
        for k in 0..3 {
            f[k] = match self.m.dir_funcs[k] {
                DirFunc::Zero => 0.0,
                DirFunc::Same(j) => f[j],
                DirFunc::Call(s) => match self.fns.call(s, &lddx) {
                    Some(v) => v,
                    None => return c,
                },
            };
        }
        if self.fns.raised() {
            warning(format!("compute error for {}", self.object.describe()));
            return c;
        }
        let f = Color::from_array(f);
        if bright(f) <= FTINY {
            return c;
        }
        c += f * (ldot.abs() * omega);
        c
    }
}
