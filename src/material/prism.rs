//! prism1 and prism2: surfaces that send a ray on in a direction and with
//! a coefficient given by functions of the ray (one redirection or two),
//! and the virtual sources those redirections make (`scene-language.md`
//! §3.8; Radiance's m_direct.c `m_direct`, `redirect` and `dir_proj`).
//! A shadow ray aimed at one of its virtual sources is redirected only by
//! the redirection that made the source, with `DxA`, `DyA`, `DzA` the
//! direction toward the source imaged; other shadow rays are stopped.

use crate::cal::Expr;
use crate::light::virtual_source::{Projection, Relay};
use crate::light::{normalize, LightSource, SourceFlags};
use crate::material::brdf::{compile_material, done, Functions};
use crate::pattern::func::{define_relay_variables, FunctionSpace, RayHost};
use crate::pattern::Patterns;
use crate::render::ray::{rtype, Ray};
use crate::render::trace::Tracer;
use crate::scene::{ObjIndex, ObjType, Object};
use crate::{Color, Vec3, FTINY};

#[derive(Clone, Debug, PartialEq)]
pub struct Prism {
    pub obj: ObjIndex,
    /// Per redirection: the coefficient and the direction's three
    /// components (strings 1–4, and 5–8 for prism2).
    pub redirections: Vec<[Expr; 4]>,
    pub space: FunctionSpace,
}

impl Prism {
    pub fn decode(obj: ObjIndex, o: &Object, patterns: &mut Patterns) -> Result<Prism, crate::Error> {
        let n = if o.otype == ObjType::Prism2 { 2 } else { 1 };
        if o.sargs.len() < 4 * n + 1 {
            return Err(o.error("bad # arguments"));
        }
        let exprs: Vec<usize> = (0..4 * n).collect();
        let compiled = compile_material(patterns, o, 4 * n, &exprs)?;
        define_relay_variables(patterns.calc()?)?;
        done(patterns)?;
        let mut redirections = Vec::with_capacity(n);
        let mut it = compiled.into_iter();
        for _ in 0..n {
            let four: Vec<Expr> = it.by_ref().take(4).collect();
            redirections.push(four.try_into().map_err(|_| o.error("bad # arguments"))?);
        }
        Ok(Prism { obj, redirections, space: FunctionSpace::of(o, 4 * n)? })
    }

    /// Shade a ray (`m_direct`): a shadow ray aimed elsewhere is stopped;
    /// one aimed at a source this surface relays takes the redirection
    /// that made it; any other ray takes them all.
    pub fn shade(&self, tracer: &mut Tracer, r: &mut Ray, _omod: Option<ObjIndex>) -> bool {
        let made_by = match r.source {
            Some(s) if Some(tracer.source_object(s)) != r.target.object() => return true,
            Some(s) => tracer.rs.sources[s].virtual_of.map(|link| link.projection),
            None => None,
        };
        for n in 0..self.redirections.len() {
            if made_by.is_none_or(|p| p == n) {
                self.redirect(tracer, r, n);
            }
        }
        true
    }

    /// Evaluate redirection `n` for `host`: the coefficient and direction
    /// (in function space), or None after a math error (warned about as
    /// `what`) or a fatal one.
    fn evaluate<'a>(&self, tracer: &mut Tracer<'a>, host: RayHost<'a>, n: usize, what: &str) -> Option<(f64, Vec3)> {
        let fns = Functions::new(tracer, host);
        let e = &self.redirections[n];
        let mut v = [0.0; 4];
        let mut ok = true;
        for k in 0..4 {
            match fns.eval(&e[k]) {
                Some(x) => v[k] = x,
                None => ok = false,
            }
        }
        let raised = fns.raised();
        fns.release(tracer, self.obj);
        if raised {
            crate::error::warning(format!("{what} for {}", tracer.rs.scene.objects[self.obj].describe()));
        }
        (ok && !raised).then(|| (v[0], Vec3::new(v[1], v[2], v[3])))
    }

    /// Send the ray on by redirection `n` (`redirect`).
    fn redirect(&self, tracer: &mut Tracer, r: &mut Ray, n: usize) {
        let space = self.space.seen_by(r);
        let args = &tracer.rs.scene.objects[self.obj].rargs;
        let mut host = RayHost::new(r, &space, args);
        // Toward the source imaged, when the ray is aimed at an image.
        let toward = r.source.and_then(|s| tracer.imaged_source(s)).map(|p| {
            let src = &tracer.rs.sources[p];
            if src.flags.contains(SourceFlags::DISTANT) { src.center } else { normalize(src.center - r.point).0 }
        });
        let inv = &space.inverse;
        host.set_relay(toward.map_or(Vec3::ZERO, |d| inv.vector(d) / inv.scale));
        let Some((coef, dir)) = self.evaluate(tracer, host, n, "compute error") else { return };
        let Some(mut nr) = tracer.child(r, rtype::TRANS, Some(Color::splat(coef))) else { return };
        let (dir, len) = normalize(space.forward.vector(dir));
        if len == 0.0 {
            crate::error::warning(format!("compute error for {}", tracer.rs.scene.objects[self.obj].describe()));
            return;
        }
        nr.aim(dir);
        if let Some(s) = r.source {
            nr.source = tracer.imaged_source(s);
        }
        tracer.rayvalue(&mut nr);
        r.value += nr.value * nr.coef;
        if tracer.hit_is_flat(r) {
            r.unmirrored_length = r.t + nr.effective_length();
        }
    }

    /// The projection of source `src` by redirection `n` of this surface
    /// (`dir_proj`): follow a ray from the source to the centre of the
    /// relay's disk and redirect it there; None when either direction
    /// parallels the plane, the ray misses the surface, or the coefficient
    /// is insignificant.
    pub fn projection(&self, tracer: &mut Tracer, relay: &Relay, src: &LightSource, n: usize) -> Option<Projection> {
        let (org, old) = if src.flags.contains(SourceFlags::DISTANT) {
            (relay.center + src.center, -src.center)
        } else {
            let (dir, d) = normalize(relay.center - src.center);
            if d == 0.0 {
                return None;
            }
            (src.center, dir)
        };
        let olddot = old.dot(relay.normal);
        if olddot.abs() <= FTINY {
            return None;
        }
        let mut tr = Ray::primary(org, old, 0.0);
        if !tracer.meet_alone(&mut tr, relay.obj) {
            return None;
        }
        let args = &tracer.rs.scene.objects[self.obj].rargs;
        let mut host = RayHost::new(&tr, &self.space, args);
        host.set_relay(Vec3::ZERO);
        let (coef, dir) = self.evaluate(tracer, host, n, "projection compute error")?;
        if coef <= FTINY {
            return None;
        }
        let new = self.space.forward.vector(dir);
        let newdot = new.dot(relay.normal);
        if newdot.abs() <= FTINY {
            return None;
        }
        Some(Projection::redirection(relay.normal, relay.offset, old, new))
    }
}
