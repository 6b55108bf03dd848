//! Light sources: which objects become sources, each source's sampling
//! geometry, and the stream of source samples a shaded point gets
//! (`scene-language.md` §3.9–§3.10; Radiance's `marksources`, the
//! `setsource` functions and `nextssamp`).
//!
//! * [`source`]: [`LightSource`] and [`collect_sources`].
//! * [`partition`]: splitting a source into at most [`MAXSPART`] cells.
//! * [`sample`]: [`source_samples`] and [`distant_source_hit`].
//! * [`virtual_source`]: images of sources in mirrors (`-dr`).

pub mod partition;
pub mod sample;
pub mod source;
pub mod virtual_source;

pub use partition::{Cell, MAXSPART};
pub use sample::{FHUGE, SourceSample, distant_source_hit, samples_of, source_samples, whole_source_sample};
pub use source::{
    AimStats, HitStats, LightSource, SourceFlags, Spot, collect_sources, collect_sources_with,
};

use crate::{FTINY, Vec3};

/// Normalise `v` the way Radiance's `normalize()` does, returning the unit
/// vector and the old length (0 for the zero vector, which is returned
/// unchanged). Lengths within `FTINY` of 1 use Radiance's first-order
/// shortcut, so results agree with it to the last bit.
pub(crate) fn normalize(v: Vec3) -> (Vec3, f64) {
    let d = v.dot(v);
    if d == 0.0 {
        return (v, 0.0);
    }
    let (len, scale) = if (1.0 - FTINY..=1.0 + FTINY).contains(&d) {
        let len = 0.5 + 0.5 * d;
        (len, 2.0 - len)
    } else {
        let len = d.sqrt();
        (len, 1.0 / len)
    };
    (v * scale, len)
}

/// Round to single precision: Radiance keeps several source quantities
/// (`ss2`, `srad`, proximity, spot size and focal length) in `float`.
pub(crate) fn f32r(x: f64) -> f64 {
    x as f32 as f64
}

/// A test object: `modifier otype name 0 0 N rargs`.
#[cfg(test)]
pub(crate) fn test_object(
    otype: crate::scene::ObjType,
    name: &str,
    modifier: Option<crate::scene::ObjIndex>,
    rargs: &[f64],
) -> crate::scene::Object {
    crate::scene::Object {
        otype,
        name: name.into(),
        modifier,
        sargs: Box::default(),
        rargs: rargs.to_vec(),
        loc: crate::scene::Location::new("test", 1),
    }
}

/// The sources of a test scene whose surfaces name their materials directly.
#[cfg(test)]
pub(crate) fn test_sources(objects: Vec<crate::scene::Object>) -> Vec<LightSource> {
    let scene = crate::scene::Scene { objects };
    collect_sources(&scene, &|i| scene.objects[i].modifier).unwrap()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalize_returns_length_and_unit_vector() {
        let (u, l) = normalize(Vec3::new(3.0, 0.0, 4.0));
        assert_eq!(l, 5.0);
        assert!((u - Vec3::new(0.6, 0.0, 0.8)).length() < 1e-15);
        assert_eq!(normalize(Vec3::ZERO).1, 0.0);
    }

    #[test]
    fn normalize_uses_first_order_shortcut_near_unit_length() {
        let v = Vec3::new(1.0 + 2e-7, 0.0, 0.0);
        let (u, l) = normalize(v);
        let d = v.dot(v);
        assert_eq!(l, 0.5 + 0.5 * d);
        assert_eq!(u.x, v.x * (2.0 - l));
    }

    #[test]
    fn f32r_rounds_to_single_precision() {
        assert_eq!(f32r(std::f64::consts::PI), std::f32::consts::PI as f64);
        assert_ne!(f32r(0.1), 0.1);
    }
}
