//! Materials: how a surface answers a ray. Each kind lives in its own file.

pub mod aniso;
pub mod antimatter;
pub mod ashikhmin;
pub mod brdf;
pub mod bsdf;
pub mod brtdfunc;
pub mod dielectric;
pub mod emitter;
pub mod glass;
pub mod mirror;
pub mod mist;
pub mod normal;
pub mod prism;
pub mod wgmdfunc;

pub use aniso::{Aniso, AnisoKind};
pub use antimatter::Antimatter;
pub use ashikhmin::Ashikhmin;
pub use brdf::{Brdf, BrdfKind};
pub use bsdf::BsdfMaterial;
pub use brtdfunc::BrtdFunc;
pub use dielectric::Dielectric;
pub use emitter::{Alternate, Emitter, EmitterKind};
pub use glass::Glass;
pub use mirror::Mirror;
pub use mist::Mist;
pub use normal::{Normal, NormalKind};
pub use prism::Prism;
pub use wgmdfunc::Wgmd;

use crate::render::ray::Ray;
use crate::render::trace::Tracer;
use crate::scene::ObjIndex;

/// A material's shading model with its arguments decoded.
#[derive(Clone, Debug, PartialEq)]
pub enum Model {
    Normal(Normal),
    Mirror(Mirror),
    Emitter(Emitter),
    Glass(Glass),
    Dielectric(Dielectric),
    Aniso(Aniso),
    Ashikhmin(Ashikhmin),
    Brdf(Brdf),
    BrtdFunc(BrtdFunc),
    Prism(Prism),
    Wgmd(Wgmd),
    Antimatter(Antimatter),
    Mist(Mist),
    Bsdf(BsdfMaterial),
}

/// A material ready to shade: the object that defines it (named by `-oM`),
/// its model, and the modifiers above it (patterns and textures).
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub obj: ObjIndex,
    pub model: Model,
    pub omod: Option<ObjIndex>,
    /// Transparent materials lose coincident-hit ties (§2.1).
    pub transparent: bool,
}

impl Material {
    pub fn shade(&self, tracer: &mut Tracer, r: &mut Ray) -> bool {
        match &self.model {
            Model::Normal(m) => m.shade(tracer, r, self.omod),
            Model::Mirror(m) => m.shade(tracer, r, self.omod),
            Model::Emitter(m) => m.shade(tracer, r, self.omod),
            Model::Glass(m) => m.shade(tracer, r, self.omod),
            Model::Dielectric(m) => m.shade(tracer, r, self.omod),
            Model::Aniso(m) => m.shade(tracer, r, self.omod),
            Model::Ashikhmin(m) => m.shade(tracer, r, self.omod),
            Model::Brdf(m) => m.shade(tracer, r, self.omod),
            Model::BrtdFunc(m) => m.shade(tracer, r, self.omod),
            Model::Prism(m) => m.shade(tracer, r, self.omod),
            Model::Wgmd(m) => m.shade(tracer, r, self.omod),
            Model::Bsdf(m) => m.shade(tracer, r, self.omod),
            // Its own modifiers are never applied: it shades with mod1 or
            // lets the ray through.
            Model::Antimatter(m) => m.shade(tracer, r),
            Model::Mist(m) => m.shade(tracer, r, self.omod),
        }
    }

    /// Does this material stop every shadow ray that is not aimed at the
    /// surface itself, whatever the angle or side (§3.3)? A rough trans
    /// does only while back faces are visible (else its back lets rays by).
    pub fn blocks_shadows(&self, backface_visible: bool) -> bool {
        match &self.model {
            Model::Normal(n) => n.kind != NormalKind::Trans || (n.rough > 0.001 && backface_visible),
            Model::Mirror(m) => m.alternate == Alternate::None,
            Model::Emitter(e) => e.kind != EmitterKind::Illum,
            // plastic2, metal2, trans2, ashik2 and the *func/*data types block all.
            Model::Aniso(_) | Model::Ashikhmin(_) | Model::Brdf(_) => true,
            // prism1 and prism2 pass only rays aimed at their own images.
            Model::Prism(_) => true,
            // WGMDfunc stops shadow rays when its transmission is the string 0.
            Model::Wgmd(w) => w.opaque,
            // BRTDfunc passes shadow rays with its through coefficient.
            Model::Glass(_) | Model::Dielectric(_) | Model::BrtdFunc(_) | Model::Mist(_) => false,
            // Antimatter lets rays through, or shades them with mod1.
            Model::Antimatter(_) => false,
            // BSDF stops shadow rays only where its thickness is 0 (an
            // expression) and aBSDF passes its through component.
            Model::Bsdf(_) => false,
        }
    }

    pub fn emitter(&self) -> Option<&Emitter> {
        match &self.model {
            Model::Emitter(e) => Some(e),
            _ => None,
        }
    }
}
