//! dielectric and interface: refracting boundaries of absorbing volumes
//! (`scene-language.md` §3.7; Radiance's dielectric.c, without dispersion).

use crate::render::ray::{rtype, Ray};
use crate::render::trace::Tracer;
use crate::scene::{ObjIndex, ObjType};
use crate::{Color, FTINY};

/// Wavelength for the Hartmann constant (MLAMBDA, nm).
const HARTMANN_WAVELENGTH: f64 = 500.0;

#[derive(Clone, Debug, PartialEq)]
pub struct Dielectric {
    /// Transmission per unit length inside (and outside, for interface).
    pub inside: Color,
    pub outside: Option<Color>,
    /// Index ratio inside / outside.
    pub index_ratio: f64,
}

/// Extinction coefficient for a transmission per unit length (`mylog`).
fn extinction(t: f64) -> f64 {
    if t < 1e-40 {
        100.0
    } else if t >= 1.0 {
        0.0
    } else {
        -t.ln()
    }
}

pub(crate) fn extinctions(t: Color, pcol: Color) -> Color {
    Color::new(extinction(t.x * pcol.x), extinction(t.y * pcol.y), extinction(t.z * pcol.z))
}

/// A boundary as a ray meets it (after its texture): the normal facing the
/// ray and the cosine, the sign a texture's bend takes (0: none), the
/// index ratio across it, and the extinction and albedo of the medium
/// beyond.
pub(crate) struct Boundary {
    pub dnorm: crate::Vec3,
    pub cos1: f64,
    pub texture_sign: f64,
    pub nratio: f64,
    pub trans_ext: Color,
    pub trans_albedo: Color,
}

impl Dielectric {
    /// Orient the boundary for ray `r`, setting the extinction of the
    /// medium it travelled (`global`, `global_albedo`: the mist's, outside a
    /// dielectric).
    pub(crate) fn boundary(&self, r: &mut Ray, global: Color, global_albedo: Color) -> Boundary {
        let has_texture = r.has_texture();
        let (mut dnorm, mut cos1) = if has_texture { r.perturbed_normal() } else { (r.normal, r.rod) };
        let mut texture_sign = if has_texture { 1.0 } else { 0.0 };
        let mut nratio = self.index_ratio;
        // The medium of the transmitted ray: extinction and albedo (the
        // inside of a dielectric only absorbs).
        let trans_ext;
        let mut trans_albedo = Color::ZERO;
        if cos1 < 0.0 {
            // Leaving the volume: the arriving ray travelled inside it.
            texture_sign = -texture_sign;
            cos1 = -cos1;
            dnorm = -dnorm;
            r.extinction = extinctions(self.inside, r.pcol);
            (r.albedo, r.eccentricity) = (Color::ZERO, 0.0);
            trans_ext = match self.outside {
                Some(o) => extinctions(o, r.pcol),
                None => {
                    trans_albedo = global_albedo;
                    global
                }
            };
        } else {
            nratio = 1.0 / nratio;
            trans_ext = extinctions(self.inside, r.pcol);
            if let Some(o) = self.outside {
                r.extinction = extinctions(o, r.pcol);
                (r.albedo, r.eccentricity) = (Color::ZERO, 0.0);
            }
        }
        Boundary { dnorm, cos1, texture_sign, nratio, trans_ext, trans_albedo }
    }

    pub fn new(otype: ObjType, a: &[f64]) -> Option<Dielectric> {
        match (otype, a.len()) {
            (ObjType::Dielectric, 5) => Some(Dielectric {
                inside: Color::new(a[0], a[1], a[2]),
                outside: None,
                index_ratio: a[3] + a[4] / HARTMANN_WAVELENGTH,
            }),
            (ObjType::Interface, 8) => Some(Dielectric {
                inside: Color::new(a[0], a[1], a[2]),
                outside: Some(Color::new(a[4], a[5], a[6])),
                index_ratio: a[3] / a[7],
            }),
            _ => None,
        }
    }

    /// Shade a ray that hit the boundary (`m_dielectric`).
    pub fn shade(&self, tracer: &mut Tracer, r: &mut Ray, omod: Option<ObjIndex>) -> bool {
        if tracer.ambient_ray_in_pmap(r) {
            return true; // the photon maps carry what it refracts
        }
        tracer.raytexture(r, omod);
        let has_texture = r.has_texture();
        let flat = tracer.hit_is_flat(r) && (!has_texture || r.crtype & rtype::AMBIENT != 0);
        let o = tracer.options();
        let Boundary { dnorm, cos1, texture_sign, nratio, trans_ext, trans_albedo } = self.boundary(r, o.mist_extinction, o.mist_albedo);
        let d2 = 1.0 - nratio * nratio * (1.0 - cos1 * cos1);
        let refl = if d2 < FTINY {
            1.0 // total internal reflection
        } else {
            let cos2 = d2.sqrt();
            let s = (cos1 - nratio * cos2) / (cos1 + nratio * cos2);
            let p = (1.0 / cos1 - nratio / cos2) / (1.0 / cos1 + nratio / cos2);
            let refl = 0.5 * (s * s + p * p);
            let trans = (1.0 - refl) * nratio * nratio; // solid angle ratio
            if let Some(mut p) = tracer.child(r, rtype::REFRACTED, Some(Color::splat(trans))) {
                let d1 = nratio * cos1 - cos2;
                let mut dir = r.dir * nratio + dnorm * d1;
                if has_texture && dir.dot(r.normal) * texture_sign >= -FTINY {
                    dir = r.dir * nratio + r.normal * (d1 * texture_sign);
                }
                p.aim(dir.normalize());
                p.extinction = trans_ext;
                p.albedo = trans_albedo;
                tracer.rayvalue(&mut p);
                r.value += p.value * p.coef;
                if flat || (1.0 - FTINY <= nratio && nratio <= 1.0 + FTINY) {
                    r.unmirrored_length = r.t + p.effective_length();
                }
            }
            refl
        };
        if r.crtype & rtype::SHADOW == 0 {
            if let Some(mut p) = tracer.child(r, rtype::REFLECTED, Some(Color::splat(refl))) {
                let mut dir = r.dir + dnorm * (2.0 * cos1);
                if has_texture && dir.dot(r.normal) * texture_sign <= FTINY {
                    dir = r.dir + r.normal * (2.0 * r.rod);
                }
                p.aim(dir.normalize());
                tracer.rayvalue(&mut p);
                let v = p.value * p.coef;
                r.mirrored = v;
                r.value += v;
                r.mirrored_length = r.t;
                if flat {
                    r.mirrored_length += p.effective_length();
                }
            }
        }
        true
    }
}
