//! plasfunc, metfunc, transfunc, plasdata, metdata, transdata: a BRDF given
//! by a function (or a data table) for the direct highlight, the rest
//! Lambertian (`scene-language.md` §3.13; Radiance's m_brdf.c `m_brdf2`).
//!
//! Also the evaluation of a material's own functions for one hit
//! ([`Functions`]), shared with BRTDfunc and the anisotropic types.

use std::cell::{Cell, RefCell};
use std::f64::consts::PI;

use crate::cal::{Evaluator, Expr, SlotId};
use crate::error::{warning, Result};
use crate::pattern::data::{DataTable, MAX_DIMENSIONS};
use crate::pattern::func::{define_brdf_variables, FunctionSpace, RayHost};
use crate::pattern::Patterns;
use crate::render::ray::{rtype, Ray};
use crate::render::trace::{DirectCoefficient, Tracer};
use crate::scene::{ObjIndex, ObjType, Object};
use crate::{Color, Error, Vec3, FTINY};

/// A material's functions evaluated for one hit: the thread's evaluator
/// (taken from the tracer while the material holds it), the ray variables,
/// and what went wrong.
pub(crate) struct Functions<'a> {
    ev: RefCell<Option<Evaluator<'a>>>,
    pub host: RayHost<'a>,
    fatal: RefCell<Option<Error>>,
    /// A math error (`EDOM`/`ERANGE`) since the last [`Functions::clear`].
    raised: Cell<bool>,
}

impl<'a> Functions<'a> {
    /// Take the tracer's evaluator (made on first use) and start a frame
    /// for this hit's variables.
    pub(crate) fn new(tracer: &mut Tracer<'a>, host: RayHost<'a>) -> Functions<'a> {
        let mut ev = match tracer.eval.take() {
            Some(e) => Some(e),
            None => tracer.rs.patterns.evaluator(std::mem::take(&mut tracer.buffers.eval_state)),
        };
        if let Some(e) = ev.as_mut() {
            e.next_frame();
        }
        Functions { ev: RefCell::new(ev), host, fatal: RefCell::new(None), raised: Cell::new(false) }
    }

    /// Give the evaluator back to the tracer; a fatal error becomes the
    /// tracer's, naming material object `obj`. An evaluator the tracer made
    /// meanwhile (for patterns met by shadow rays) keeps its state for the
    /// next time.
    pub(crate) fn release(self, tracer: &mut Tracer<'a>, obj: ObjIndex) {
        if let Some(tmp) = tracer.eval.take() {
            tracer.buffers.eval_state = tmp.suspend();
        }
        tracer.eval = self.ev.into_inner();
        if let Some(e) = self.fatal.into_inner() {
            if tracer.fatal.is_none() {
                let o = &tracer.rs.scene.objects[obj];
                tracer.fatal = Some(Error { kind: e.kind, ..o.error(&e.message) });
            }
        }
    }

    pub(crate) fn clear(&self) {
        self.raised.set(false);
    }

    pub(crate) fn raised(&self) -> bool {
        self.raised.get()
    }

    /// A function call by name slot; None after a fatal error.
    pub(crate) fn call(&self, slot: SlotId, args: &[f64]) -> Option<f64> {
        self.run(|ev, host| ev.call(slot, args, host))
    }

    /// An expression's value; None after a fatal error.
    pub(crate) fn eval(&self, e: &Expr) -> Option<f64> {
        self.run(|ev, host| ev.eval(e, host))
    }

    fn run(&self, f: impl FnOnce(&mut Evaluator<'a>, &RayHost<'a>) -> Result<f64>) -> Option<f64> {
        if self.fatal.borrow().is_some() {
            return None;
        }
        let mut ev = self.ev.borrow_mut();
        let ev = ev.as_mut()?;
        match f(ev, &self.host) {
            Ok(v) => {
                if ev.errno().is_some() {
                    self.raised.set(true);
                }
                Some(v)
            }
            Err(e) => {
                *self.fatal.borrow_mut() = Some(e);
                None
            }
        }
    }
}

/// The start of shading for the types that block shadow rays and turn to
/// face the ray: false when done (a shadow ray, or a back face passed
/// through with `-bv-`); else the textures are applied and the surface
/// faces the ray.
pub(crate) fn face_ray(tracer: &mut Tracer, r: &mut Ray, omod: Option<ObjIndex>) -> bool {
    if r.crtype & rtype::SHADOW != 0 {
        return false;
    }
    if r.rod < 0.0 {
        if !tracer.options().backface_visible {
            tracer.raytrans(r);
            return false;
        }
        tracer.raytexture(r, omod);
        r.flip_surface();
    } else {
        tracer.raytexture(r, omod);
    }
    true
}

/// Radiance's warning for a math error in a material's function.
pub(crate) fn compute_error(tracer: &Tracer, obj: ObjIndex) {
    warning(format!("compute error for {}", tracer.rs.scene.objects[obj].describe()));
}

/// A world direction in function space (rotated, divided by the scale),
/// with ω: the arguments of BRDF functions.
pub(crate) fn function_direction(space: &FunctionSpace, l: Vec3, omega: f64) -> [f64; 4] {
    let d = space.inverse.vector(l) / space.inverse.scale;
    [d.x, d.y, d.z, omega]
}

/// Load a material's function file and make its names and expressions
/// (the strings at `exprs`), as patterns do; the BRDF variables are
/// defined first. The context is the file's until `done` is called.
pub(crate) fn compile_material(patterns: &mut Patterns, o: &Object, ffile: usize, exprs: &[usize]) -> Result<Vec<Expr>> {
    define_brdf_variables(patterns.calc()?)?;
    patterns.compile(o, ffile, exprs)
}

/// Back to the global context after decoding a material.
pub(crate) fn done(patterns: &mut Patterns) -> Result<()> {
    patterns.calc()?.set_context("");
    Ok(())
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BrdfKind {
    Plasfunc,
    Metfunc,
    Transfunc,
    Plasdata,
    Metdata,
    Transdata,
}

impl BrdfKind {
    fn has_data(self) -> bool {
        matches!(self, BrdfKind::Plasdata | BrdfKind::Metdata | BrdfKind::Transdata)
    }
    fn is_trans(self) -> bool {
        matches!(self, BrdfKind::Transfunc | BrdfKind::Transdata)
    }
    fn is_metal(self) -> bool {
        matches!(self, BrdfKind::Metfunc | BrdfKind::Metdata)
    }
}

/// A decoded plasfunc … transdata material.
#[derive(Clone, Debug, PartialEq)]
pub struct Brdf {
    pub obj: ObjIndex,
    pub kind: BrdfKind,
    pub color: Color,
    pub spec: f64,
    pub trans: f64,
    pub tspec: f64,
    /// The reflectance function (`refl`/`brtd`, or the data types' `func`).
    pub func: SlotId,
    /// Data types: the table and the coordinate functions, one per dimension.
    pub table: Option<usize>,
    pub coords: Vec<SlotId>,
    pub space: FunctionSpace,
}

impl Brdf {
    pub fn decode(obj: ObjIndex, o: &Object, patterns: &mut Patterns) -> Result<Brdf> {
        let kind = match o.otype {
            ObjType::Plasfunc => BrdfKind::Plasfunc,
            ObjType::Metfunc => BrdfKind::Metfunc,
            ObjType::Transfunc => BrdfKind::Transfunc,
            ObjType::Plasdata => BrdfKind::Plasdata,
            ObjType::Metdata => BrdfKind::Metdata,
            ObjType::Transdata => BrdfKind::Transdata,
            _ => return Err(o.error("not a BRDF material")),
        };
        let (ns, nr) = if kind.has_data() { (4, 4) } else { (2, 4) };
        let nr = if kind.is_trans() { nr + 2 } else { nr };
        if o.sargs.len() < ns || o.rargs.len() < nr {
            return Err(o.error("bad # arguments"));
        }
        let a = &o.rargs;
        let spec = a[3];
        let (trans, tspec) = if kind.is_trans() {
            let t = a[4] * (1.0 - spec);
            (t, t * a[5])
        } else {
            (0.0, 0.0)
        };
        let (ffile, table) = if kind.has_data() { (2, Some(patterns.table(&o.sargs[1])?)) } else { (1, None) };
        let nd = table.map_or(0, |t| patterns.tables[t].dimensions());
        if table.is_some() && o.sargs.len() < 3 + nd {
            return Err(o.error("bad # arguments"));
        }
        compile_material(patterns, o, ffile, &[])?;
        let func = patterns.function(&o.sargs[0])?;
        let mut coords = Vec::with_capacity(nd);
        for k in 0..nd {
            coords.push(patterns.function(&o.sargs[3 + k])?);
        }
        done(patterns)?;
        Ok(Brdf {
            obj,
            kind,
            color: Color::new(a[0], a[1], a[2]),
            spec,
            trans,
            tspec,
            func,
            table,
            coords,
            space: FunctionSpace::of(o, ffile)?,
        })
    }

    /// Shade a ray (`m_brdf2`): reoriented to face the ray, Lambertian
    /// ambient, the function only in the direct part.
    pub fn shade(&self, tracer: &mut Tracer, r: &mut Ray, omod: Option<ObjIndex>) -> bool {
        if !face_ray(tracer, r, omod) {
            return true;
        }
        let (pnorm, pdot) = r.perturbed_normal();
        let mcolor = self.color * r.pcol;
        let rdiff = 1.0 - self.trans - self.spec;
        if self.trans < 1.0 - FTINY {
            let a = tracer.multambient(mcolor * (1.0 - self.trans), r, pnorm);
            r.value += a;
        }
        if self.trans > FTINY {
            let a = tracer.multambient(mcolor * self.trans, r, -pnorm);
            r.value += a;
        }
        let rs = tracer.rs;
        let args = &rs.scene.objects[self.obj].rargs;
        let space = self.space.seen_by(r);
        let mut host = RayHost::new(r, &space, args);
        host.set_brdf(&space, pnorm, pdot, mcolor);
        let hit = BrdfHit {
            m: self,
            space,
            fns: Functions::new(tracer, host),
            tables: &rs.patterns.tables,
            pnorm,
            mcolor,
            rdiff: mcolor * rdiff,
            tdiff: mcolor * (self.trans - self.tspec),
            object: &rs.scene.objects[self.obj],
        };
        tracer.direct(r, &hit);
        hit.fns.release(tracer, self.obj);
        true
    }
}

/// One hit on a plasfunc … transdata surface (m_brdf.c's BRDFDAT).
struct BrdfHit<'m, 'a> {
    m: &'m Brdf,
    /// The material's function space as this hit sees it.
    space: std::borrow::Cow<'m, FunctionSpace>,
    fns: Functions<'a>,
    tables: &'a [DataTable],
    pnorm: Vec3,
    mcolor: Color,
    rdiff: Color,
    tdiff: Color,
    object: &'a Object,
}

impl BrdfHit<'_, '_> {
    /// The function's value for direction `l` (`dirbrdf`'s middle); None
    /// after an error.
    fn value(&self, l: Vec3, omega: f64) -> Option<f64> {
        let m = self.m;
        let lddx = function_direction(&self.space, l, omega);
        self.fns.clear();
        let v = match m.table {
            None => self.fns.call(m.func, &lddx)?,
            Some(t) => {
                let mut pt = [0.0; MAX_DIMENSIONS];
                let nd = m.coords.len().min(MAX_DIMENSIONS);
                for k in 0..nd {
                    pt[k] = self.fns.call(m.coords[k], &lddx)?;
                }
                let v = self.tables[t].value(&pt[..nd]);
                let vl = [v, lddx[0], lddx[1], lddx[2], lddx[3]];
                self.fns.call(m.func, &vl)?
            }
        };
        if self.fns.raised() {
            warning(format!("compute error for {}", self.object.describe()));
            return None;
        }
        Some(v)
    }
}

impl DirectCoefficient for BrdfHit<'_, '_> {
    fn coefficient(&self, l: Vec3, omega: f64) -> Color {
        let m = self.m;
        let ldot = self.pnorm.dot(l);
        if (-FTINY..=FTINY).contains(&ldot) {
            return Color::ZERO;
        }
        if if ldot < 0.0 { m.trans <= FTINY } else { m.trans >= 1.0 - FTINY } {
            return Color::ZERO;
        }
        let mut c = if ldot > 0.0 { self.rdiff * (ldot * omega / PI) } else { self.tdiff * (-ldot * omega / PI) };
        if if ldot > 0.0 { m.spec <= FTINY } else { m.tspec <= FTINY } {
            return c;
        }
        let Some(f) = self.value(l, omega) else { return c };
        if f <= FTINY {
            return c;
        }
        if ldot > 0.0 {
            let s = if m.kind.is_metal() { self.mcolor * f } else { Color::splat(f) };
            c += s * (ldot * omega * m.spec);
        } else {
            let s = if m.kind.is_trans() { self.mcolor * f } else { Color::splat(f) };
            c += s * (-ldot * omega * m.tspec);
        }
        c
    }
}
