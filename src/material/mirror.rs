//! mirror: planar specular reflection (`scene-language.md` §3.8), and the
//! relay of shadow rays aimed at the virtual sources it makes
//! (`light::virtual_source`).

use crate::material::emitter::Alternate;
use crate::render::ray::{rtype, Ray};
use crate::render::trace::Tracer;
use crate::scene::ObjIndex;
use crate::{Color, FTINY};

#[derive(Clone, Debug, PartialEq)]
pub struct Mirror {
    pub color: Color,
    pub alternate: Alternate,
}

impl Mirror {
    /// Shade a ray that hit a mirror (m_mirror.c).
    pub fn shade(&self, tracer: &mut Tracer, r: &mut Ray, omod: Option<ObjIndex>) -> bool {
        let not_aimed_here = match r.source {
            Some(s) => Some(tracer.source_object(s)) != r.target.object(),
            None => true,
        };
        if self.alternate != Alternate::None && not_aimed_here {
            let pass_ok = r.rod < 0.0 || r.crtype & (rtype::AMBIENT | rtype::SPECULAR) == 0;
            match self.alternate {
                Alternate::Modifier(m) => {
                    if pass_ok || tracer.modifier_is_transparent(m) {
                        return tracer.rayshade(r, Some(m));
                    }
                    if !tracer.modifier_has_material(m) {
                        return false;
                    }
                }
                Alternate::Void if pass_ok => {
                    tracer.raytrans(r);
                    return true;
                }
                _ => {}
            }
        }
        if r.source.is_some() && not_aimed_here {
            return true; // a shadow ray that did not aim at us: blocked
        }
        if r.rod < 0.0 {
            if !tracer.options().backface_visible {
                tracer.raytrans(r);
            }
            return true; // the back is black
        }
        tracer.raytexture(r, omod);
        let mcolor = self.color * r.pcol;
        let Some(mut nr) = tracer.child(r, rtype::REFLECTED, Some(mcolor)) else {
            return true;
        };
        // A shadow ray aimed at a source imaged here goes on to the source
        // imaged, reflected about the unperturbed normal.
        if let Some(s) = r.source {
            nr.source = tracer.imaged_source(s);
            nr.aim((r.dir + r.normal * (2.0 * r.rod)).normalize());
            tracer.rayvalue(&mut nr);
            self.add_reflection(tracer, r, &nr, true);
            return true;
        }
        let mut pure = true;
        let mut dir = r.dir + r.normal * (2.0 * r.rod);
        if r.crtype & rtype::AMBIENT == 0 && r.has_texture() {
            let (pn, pdot) = r.perturbed_normal();
            let d = r.dir + pn * (2.0 * pdot);
            pure = false;
            if d.dot(r.normal) > FTINY {
                dir = d;
            }
        }
        nr.aim(dir.normalize());
        tracer.rayvalue(&mut nr);
        self.add_reflection(tracer, r, &nr, pure);
        true
    }

    /// Add the reflected ray's value to the ray's, as its mirrored part.
    fn add_reflection(&self, tracer: &Tracer, r: &mut Ray, nr: &Ray, pure: bool) {
        let v = nr.value * nr.coef;
        r.mirrored = v;
        r.value += v;
        r.mirrored_length = r.t;
        if pure && tracer.hit_is_flat(r) {
            r.mirrored_length += nr.effective_length();
        }
    }
}
