//! light, glow, illum and spotlight: what a ray sees when it meets an
//! emitting surface (`scene-language.md` §3.9; source.c `m_light`).

use crate::error::{Error, Result};
use crate::light::Spot;
use crate::render::ray::{rtype, Ray};
use crate::render::trace::Tracer;
use crate::scene::{ObjIndex, ObjType, Object};
use crate::{Color, FTINY};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EmitterKind {
    Light,
    Glow,
    Illum,
    Spotlight,
}

/// What stands in for an illum (or mirror) to rays that do not sample it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Alternate {
    /// No string argument.
    None,
    /// The string `void`: the surface lets rays pass.
    Void,
    /// A named modifier (latest definition before the material).
    Modifier(ObjIndex),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Emitter {
    pub kind: EmitterKind,
    pub color: Color,
    /// glow: radius within which it acts as a source.
    pub max_radius: f64,
    pub spot: Option<Spot>,
    /// illum: its alternate material.
    pub alternate: Alternate,
}

impl Emitter {
    /// Build from an emitting material object.
    pub fn new(m: &Object, alternate: Alternate) -> Result<Emitter> {
        let (kind, n) = match m.otype {
            ObjType::Light => (EmitterKind::Light, 3),
            ObjType::Illum => (EmitterKind::Illum, 3),
            ObjType::Glow => (EmitterKind::Glow, 4),
            ObjType::Spotlight => (EmitterKind::Spotlight, 7),
            _ => return Err(Error::user(format!("{} is not an emitter", m.describe()))),
        };
        let a = &m.rargs;
        if a.len() != n {
            return Err(Error::user(format!("bad number of arguments for {}", m.describe())));
        }
        let spot = if kind == EmitterKind::Spotlight { Some(Spot::from_material(m)?) } else { None };
        Ok(Emitter {
            kind,
            color: Color::new(a[0], a[1], a[2]),
            max_radius: if kind == EmitterKind::Glow { a[3] } else { 0.0 },
            spot,
            alternate,
        })
    }

    /// A glow too far from the point to act as a source there (`distglow`).
    fn distant_glow(&self, d: f64) -> bool {
        self.kind == EmitterKind::Glow && self.max_radius >= -FTINY && d > self.max_radius
    }

    /// Shade a ray that hit this emitter (`m_light`).
    pub fn shade(&self, tracer: &mut Tracer, r: &mut Ray, omod: Option<ObjIndex>) -> bool {
        // Ambient and specular samples must not count sources twice; nor
        // must rays that reach a source through glass when photon maps
        // carry that light (`srcRayInPmap`).
        if tracer.rs.photon_maps.holds_transmitted_source_rays()
            && r.crtype & (rtype::AMBIENT | rtype::SHADOW) != 0
            && r.rtype & (rtype::TRANS | rtype::REFRACTED) != 0
        {
            r.coef = Color::ZERO;
            return true;
        }
        if r.crtype & (rtype::AMBIENT | rtype::SPECULAR) != 0
            && !(r.crtype & rtype::SHADOW != 0 || r.rod < 0.0 || self.distant_glow(r.t))
        {
            r.coef = Color::ZERO;
            return true;
        }
        let aimed_elsewhere = match r.source {
            Some(s) => Some(tracer.source_object(s)) != r.target.object(),
            None => false,
        };
        if aimed_elsewhere && (self.kind != EmitterKind::Illum || tracer.illum_blocks(r)) {
            r.coef = Color::ZERO;
            return true;
        }
        // An illum not being sampled, or relaying a virtual source, shows
        // its alternate (`passillum`).
        let relaying = r.source.is_some_and(|s| tracer.imaged_source(s).is_some());
        if self.kind == EmitterKind::Illum && (r.source.is_none() || aimed_elsewhere || relaying) {
            return match self.alternate {
                Alternate::Modifier(m) => tracer.rayshade(r, Some(m)),
                Alternate::None | Alternate::Void => {
                    tracer.raytrans(r);
                    true
                }
            };
        }
        if !(tracer.options().direct_visibility
            || r.crtype & rtype::SHADOW != 0
            || self.distant_glow(r.path_length + r.t))
        {
            r.coef = Color::ZERO;
            return true;
        }
        if r.rod < 0.0 {
            if !tracer.options().backface_visible {
                tracer.raytrans(r);
            }
            return true;
        }
        if let Some(spot) = &self.spot {
            if spot.outside(r.org, r.dir) {
                return true;
            }
        }
        tracer.raytexture(r, omod);
        r.value = self.color * r.pcol;
        true
    }

    /// Does this emitter act as a weak source (glow or illum) that an illum
    /// in front of it blocks (`weaksrcmat`)?
    pub fn is_weak_source(&self) -> bool {
        matches!(self.kind, EmitterKind::Glow | EmitterKind::Illum)
    }
}
