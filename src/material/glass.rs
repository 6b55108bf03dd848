//! glass: a thin pane with multiple internal reflections
//! (`scene-language.md` §3.6; Radiance's glass.c).

use crate::render::ray::{rtype, Ray};
use crate::render::trace::Tracer;
use crate::scene::ObjIndex;
use crate::Color;

/// Index of refraction when the material gives none (RINDEX).
const DEFAULT_INDEX: f64 = 1.52;

#[derive(Clone, Debug, PartialEq)]
pub struct Glass {
    /// Transmissivity at normal incidence, per channel.
    pub transmissivity: Color,
    pub index: f64,
}

impl Glass {
    pub fn new(rargs: &[f64]) -> Option<Glass> {
        let index = match rargs.len() {
            3 => DEFAULT_INDEX,
            4 => rargs[3],
            _ => return None,
        };
        Some(Glass { transmissivity: Color::new(rargs[0], rargs[1], rargs[2]), index })
    }

    /// Shade a ray that hit a glass pane (`m_glass`).
    pub fn shade(&self, tracer: &mut Tracer, r: &mut Ray, omod: Option<ObjIndex>) -> bool {
        if tracer.ambient_ray_in_pmap(r) {
            return true; // the photon maps carry what it passes
        }
        if !tracer.options().backface_visible && r.rod <= 0.0 {
            tracer.raytrans(r);
            return true;
        }
        let n = self.index;
        let mut t = self.transmissivity;
        let has_trans = crate::color::max_channel(t) > 1e-15;
        if has_trans {
            t = t.max(Color::splat(1e-15));
        } else if r.crtype & rtype::SHADOW != 0 {
            return true; // opaque to shadow rays
        }
        tracer.raytexture(r, omod);
        if r.rod < 0.0 {
            r.flip_surface();
        }
        let has_texture = r.has_texture();
        let (pnorm, pdot) = if has_texture { r.perturbed_normal() } else { (r.normal, r.rod) };
        // Angular transmission through the pane (§3.6).
        let cos2 = ((1.0 - 1.0 / (n * n)) + pdot * pdot / (n * n)).sqrt();
        if has_trans {
            t = Color::new(t.x.powf(1.0 / cos2), t.y.powf(1.0 / cos2), t.z.powf(1.0 / cos2));
        }
        let r1e = ((pdot - n * cos2) / (pdot + n * cos2)).powi(2);
        let r1m = ((1.0 / pdot - n / cos2) / (1.0 / pdot + n / cos2)).powi(2);
        if has_trans {
            let tr = |d: f64| {
                0.5 * (1.0 - r1e).powi(2) * d / (1.0 - r1e * r1e * d * d)
                    + 0.5 * (1.0 - r1m).powi(2) * d / (1.0 - r1m * r1m * d * d)
            };
            let coef = Color::new(tr(t.x), tr(t.y), tr(t.z)) * r.pcol;
            if let Some(mut p) = tracer.child(r, rtype::TRANS, Some(coef)) {
                let mut dir = r.dir;
                if r.crtype & (rtype::SHADOW | rtype::AMBIENT) == 0 && has_texture {
                    let d = r.dir + r.pert * (2.0 * (1.0 - n));
                    if d.length() > 0.0 {
                        dir = d.normalize();
                    }
                }
                p.aim(dir);
                tracer.rayvalue(&mut p);
                r.value += p.value * p.coef;
                if !has_texture || r.crtype & (rtype::SHADOW | rtype::AMBIENT) != 0 {
                    r.unmirrored_length = r.t + p.effective_length();
                }
            }
        }
        if r.crtype & rtype::SHADOW != 0 {
            return true;
        }
        let rf = |d: f64| {
            let d = d * d;
            0.5 * r1e * (1.0 + (1.0 - 2.0 * r1e) * d) / (1.0 - r1e * r1e * d)
                + 0.5 * r1m * (1.0 + (1.0 - 2.0 * r1m) * d) / (1.0 - r1m * r1m * d)
        };
        let coef = Color::new(rf(t.x), rf(t.y), rf(t.z));
        if let Some(mut p) = tracer.child(r, rtype::REFLECTED, Some(coef)) {
            p.aim((r.dir + pnorm * (2.0 * pdot)).normalize());
            tracer.rayvalue(&mut p);
            let v = p.value * p.coef;
            r.mirrored = v;
            r.value += v;
            r.mirrored_length = r.t;
            if tracer.hit_is_flat(r) && (!has_texture || r.crtype & rtype::AMBIENT != 0) {
                r.mirrored_length += p.effective_length();
            }
        }
        true
    }
}
