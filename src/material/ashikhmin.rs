//! ashik2: the Ashikhmin–Shirley anisotropic model, a Lambertian diffuse
//! part weakened by Schlick's Fresnel term under a Blinn-like lobe whose
//! exponents differ along u and v (`scene-language.md` §3.5; Radiance's
//! ashikhmin.c). The u vector comes from three expressions in function
//! space, as plastic2's does.

use std::f64::consts::PI;

use crate::cal::Expr;
use crate::color::{bright, max_channel};
use crate::error::{warning, Result};
use crate::light::normalize;
use crate::material::aniso::{decode_orientation, fixed_perpendicular, orientation_vector};
use crate::material::brdf::face_ray;
use crate::material::normal::sample_count;
use crate::pattern::func::FunctionSpace;
use crate::pattern::Patterns;
use crate::render::ray::{rtype, Ray};
use crate::render::trace::{DirectCoefficient, Tracer};
use crate::scene::{ObjIndex, Object};
use crate::{Color, Vec3, FTINY};

/// Attempts per wanted specular sample (MAXITER).
const MAX_SPECULAR_TRIES: usize = 10;

/// A decoded ashik2 material.
#[derive(Clone, Debug, PartialEq)]
pub struct Ashikhmin {
    pub obj: ObjIndex,
    pub diffuse: Color,
    pub specular: Color,
    pub u_power: f64,
    pub v_power: f64,
    /// The u vector's components, in function space.
    pub u: [Expr; 3],
    pub space: FunctionSpace,
}

impl Ashikhmin {
    pub fn decode(obj: ObjIndex, o: &Object, patterns: &mut Patterns) -> Result<Ashikhmin> {
        if o.rargs.len() != 8 {
            return Err(o.error("bad number of real arguments"));
        }
        if o.sargs.len() < 4 {
            return Err(o.error("bad # arguments"));
        }
        let (u, space) = decode_orientation(o, patterns)?;
        let a = &o.rargs;
        Ok(Ashikhmin {
            obj,
            diffuse: Color::new(a[0], a[1], a[2]),
            specular: Color::new(a[3], a[4], a[5]),
            u_power: a[6],
            v_power: a[7],
            u,
            space,
        })
    }
}

/// Schlick's approximation of the Fresnel factor's rise, (1 − cos)⁵.
fn schlick(cos: f64) -> f64 {
    (1.0 - cos).powi(5)
}

/// The material as seen from one hit (ashikhmin.c's ASHIKDAT).
struct AshikHit {
    /// The ray descends from an ambient ray whose specular light the
    /// photon maps hold (`ambRayInPmap`): diffuse direct light only.
    diffuse_only: bool,
    /// Has a specular part (SPA_REFL).
    reflects: bool,
    /// The specular part is below `-st` (SPA_RBLT): no sampling, it goes
    /// to the ambient term instead.
    below_threshold: bool,
    mcolor: Color,
    scolor: Color,
    u: Vec3,
    v: Vec3,
    u_power: f64,
    v_power: f64,
    pnorm: Vec3,
    pdot: f64,
    rdir: Vec3,
}

impl DirectCoefficient for AshikHit {
    /// `dirashik` (§3.5).
    fn coefficient(&self, l: Vec3, omega: f64) -> Color {
        let ldot = self.pnorm.dot(l);
        if ldot <= FTINY {
            return Color::ZERO;
        }
        let mut c = self.mcolor * (ldot * omega * (1.0 / PI) * (1.0 - schlick(ldot)));
        if !self.reflects || self.diffuse_only {
            return c;
        }
        let (h, _) = normalize(l - self.rdir);
        let du = self.u.dot(h);
        let dv = self.v.dot(h);
        let hn = self.pnorm.dot(h);
        let e = (du * du * self.u_power + dv * dv * self.v_power) / (1.0 - hn * hn);
        let mut k = hn.powf(e) * ((self.u_power + 1.0) * (self.v_power + 1.0)).sqrt();
        k /= 8.0 * PI * l.dot(h) * ldot.max(self.pdot);
        if k > FTINY {
            c += self.scolor * (k * ldot * omega);
        }
        c
    }
}

impl Ashikhmin {
    /// Shade a ray (`m_ashikhmin`).
    pub fn shade(&self, tracer: &mut Tracer, r: &mut Ray, omod: Option<ObjIndex>) -> bool {
        if !face_ray(tracer, r, omod) {
            return true;
        }
        let (pnorm, pdot) = r.perturbed_normal();
        let mut nd = AshikHit {
            diffuse_only: tracer.ambient_ray_in_pmap(r),
            reflects: false,
            below_threshold: false,
            mcolor: self.diffuse * r.pcol,
            scolor: self.specular,
            u: Vec3::ZERO,
            v: Vec3::ZERO,
            u_power: self.u_power,
            v_power: self.v_power,
            pnorm,
            pdot: pdot.max(0.001),
            rdir: r.dir,
        };
        if max_channel(nd.scolor) > FTINY {
            nd.reflects = true;
            nd.below_threshold = tracer.options().specular_threshold >= bright(nd.scolor) - FTINY;
            let f = schlick(nd.pdot);
            nd.scolor += (Color::ONE - nd.scolor) * f;
        }
        self.orient(tracer, r, &mut nd);
        if nd.reflects && !nd.below_threshold {
            Self::specular_samples(tracer, r, &nd);
        }
        if max_channel(nd.mcolor) > FTINY {
            let mut a = nd.mcolor;
            if nd.below_threshold {
                a += nd.scolor;
            }
            let a = tracer.multambient(a, r, nd.pnorm);
            r.value += a;
        }
        tracer.direct(r, &nd);
        true
    }

    /// The u and v vectors (`getacoords_as`): v = N′ × u made unit, then
    /// u = v × N′. Where u is parallel to N′ (or zero) any perpendicular
    /// will do, and both exponents become their harmonic mean.
    fn orient(&self, tracer: &mut Tracer, r: &Ray, nd: &mut AshikHit) {
        let u = orientation_vector(tracer, r, self.obj, &self.space, &self.u);
        let (v, len) = normalize(nd.pnorm.cross(u));
        if len == 0.0 {
            if (nd.u_power - nd.v_power).abs() > 0.1 {
                warning(format!("bad orientation vector for {}", tracer.rs.scene.objects[self.obj].describe()));
            }
            nd.u = fixed_perpendicular(nd.pnorm);
            nd.v = nd.pnorm.cross(nd.u);
            let p = 2.0 / (1.0 / (nd.u_power + 1e-5) + 1.0 / (nd.v_power + 1e-5));
            nd.u_power = p;
            nd.v_power = p;
        } else {
            nd.v = v;
            nd.u = v.cross(nd.pnorm);
        }
    }

    /// Reflected rays about half vectors drawn from the lobe
    /// (`ashiksamp`); `-ss` above 1.5 asks for several, each carrying its
    /// share of the coefficient.
    fn specular_samples(tracer: &mut Tracer, r: &mut Ray, nd: &AshikHit) {
        let Some(mut sr) = tracer.child(r, rtype::RSPECULAR, Some(nd.scolor)) else { return };
        let ss = tracer.options().specular_sampling;
        let minweight = tracer.options().limit_weight;
        let ntarget = sample_count(ss, r.weight, &mut sr, minweight);
        let (mut taken, mut tries) = (0, 0);
        while taken < ntarget && tries < MAX_SPECULAR_TRIES * ntarget {
            tries += 1;
            let phi = 2.0 * PI * tracer.uniform();
            let x = tracer.uniform();
            let mut cosp = (nd.v_power + 1.0).sqrt() * phi.cos();
            let mut sinp = (nd.u_power + 1.0).sqrt() * phi.sin();
            let d = 1.0 / (cosp * cosp + sinp * sinp).sqrt();
            cosp *= d;
            sinp *= d;
            let cost = x.powf(1.0 / (nd.u_power * cosp * cosp + nd.v_power * sinp * sinp + 1.0));
            if cost <= FTINY {
                continue;
            }
            let sint = (1.0 - cost * cost).sqrt();
            let h = nd.u * (cosp * sint) + nd.v * (sinp * sint) + nd.pnorm * cost;
            let dir = r.dir + h * (-2.0 * h.dot(r.dir));
            if dir.dot(r.normal) <= FTINY {
                continue;
            }
            if taken > 0 {
                sr.clear();
            }
            sr.aim(dir);
            tracer.rayvalue(&mut sr);
            r.value += sr.value * sr.coef;
            taken += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hit(u_power: f64, v_power: f64) -> AshikHit {
        AshikHit {
            diffuse_only: false,
            reflects: true,
            below_threshold: false,
            mcolor: Color::splat(0.5),
            scolor: Color::splat(0.1),
            u: Vec3::X,
            v: Vec3::Y,
            u_power,
            v_power,
            pnorm: Vec3::Z,
            pdot: 1.0,
            rdir: -Vec3::Z,
        }
    }

    #[test]
    fn schlick_is_zero_at_normal_incidence_and_one_at_grazing() {
        assert_eq!(schlick(1.0), 0.0);
        assert_eq!(schlick(0.0), 1.0);
        assert!((schlick(0.5) - 0.03125).abs() < 1e-15);
    }

    #[test]
    fn nothing_from_below_the_surface() {
        let c = hit(10.0, 10.0).coefficient(Vec3::new(0.0, 0.6, -0.8), 0.01);
        assert_eq!(c, Color::ZERO);
    }

    #[test]
    fn head_on_source_gives_the_peak_of_the_lobe() {
        // l = N, D = −N: h = N, the exponent's 0/0 makes pow(1, NaN) = 1,
        // so K = sqrt((nu+1)(nv+1)) / (8π · 1 · 1).
        let nd = hit(15.0, 3.0);
        let omega = 1e-3;
        let c = nd.coefficient(Vec3::Z, omega);
        let k = (16.0f64 * 4.0).sqrt() / (8.0 * PI);
        let want = 0.5 * omega / PI + 0.1 * k * omega;
        assert!((c.x - want).abs() < 1e-15 * want.abs().max(1.0), "{} vs {want}", c.x);
    }

    #[test]
    fn the_lobe_is_narrower_along_the_higher_exponent() {
        // Tilting the source along u (exponent 100) loses more than the
        // same tilt along v (exponent 10).
        let mut nd = hit(100.0, 10.0);
        nd.mcolor = Color::ZERO;
        let t = 0.1f64;
        let along_u = nd.coefficient(Vec3::new(t.sin(), 0.0, t.cos()), 1e-3).x;
        let along_v = nd.coefficient(Vec3::new(0.0, t.sin(), t.cos()), 1e-3).x;
        assert!(along_u < along_v, "{along_u} {along_v}");
        assert!(along_u > 0.0);
    }

    #[test]
    fn isotropic_lobe_is_symmetric_about_the_normal() {
        let mut nd = hit(50.0, 50.0);
        nd.mcolor = Color::ZERO;
        let t = 0.2f64;
        let a = nd.coefficient(Vec3::new(t.sin(), 0.0, t.cos()), 1e-3).x;
        let b = nd.coefficient(Vec3::new(0.0, -t.sin(), t.cos()), 1e-3).x;
        assert!((a - b).abs() <= 1e-12 * a);
    }
}
