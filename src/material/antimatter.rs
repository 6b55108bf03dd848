//! antimatter: a material that cuts other materials out of the scene
//! (`scene-language.md` §3.15; Radiance's m_clip.c).
//!
//! `void antimatter name N mod1 mod2 ... 0 0`: a ray that enters an
//! antimatter surface from its front continues with `mod1 mod2 ...` added to
//! its clip set, and surfaces modified by a clipped modifier let it through
//! ([`Tracer::raycont`]); leaving from the back removes them. When `mod1` is
//! not `void` and the ray's ancestry crossed surfaces of the listed
//! modifiers from their front more often than from their back, the ray is
//! inside what was cut, at its new face: the antimatter surface is shaded,
//! flipped, with `mod1`. The clip set and those crossings travel in the ray
//! ([`crate::render::clip`]).

use crate::error::Result;
use crate::render::clip;
use crate::render::ray::Ray;
use crate::render::trace::Tracer;
use crate::scene::{ObjIndex, Object};

/// Radiance's largest set (MAXSET): the most modifiers one antimatter may
/// list, and the most a clip set may hold.
pub const MAXSET: usize = 8191;

#[derive(Clone, Debug, PartialEq)]
pub struct Antimatter {
    /// The modifiers it cuts out, sorted, each once (`void` and unknown
    /// names left out).
    pub mods: Vec<ObjIndex>,
    /// Is `mod1` not `void`? Then the cut face may be shaded.
    pub shades_face: bool,
    /// What shades it: `mod1`'s definition, None when it has none.
    pub face: Option<ObjIndex>,
}

impl Antimatter {
    /// Decode antimatter `o`, resolving its names with `lastmod` (the
    /// modifier of that name defined last before it). Unknown and repeated
    /// names are Radiance's warnings; integer and real arguments are never
    /// looked at.
    pub fn decode(o: &Object, lastmod: &dyn Fn(&str) -> Option<ObjIndex>) -> Result<Antimatter> {
        if o.sargs.is_empty() || o.sargs.len() > MAXSET {
            return Err(o.error("bad # arguments"));
        }
        let mut mods = Vec::with_capacity(o.sargs.len());
        for name in o.sargs.iter().filter(|s| s.as_str() != "void") {
            let Some(m) = lastmod(name) else {
                crate::error::warning(format!("unknown modifier \"{name}\" for {}", o.describe()));
                continue;
            };
            match mods.binary_search(&m) {
                Ok(_) => crate::error::warning(format!("duplicate modifier for {}", o.describe())),
                Err(k) => mods.insert(k, m),
            }
        }
        let shades_face = o.sargs[0] != "void";
        let face = if shades_face { lastmod(&o.sargs[0]) } else { None };
        Ok(Antimatter { mods, shades_face, face })
    }

    /// Shade a ray that hit an antimatter surface (`m_clip`): set the clip
    /// set its transmitted children take, then shade the cut face or let
    /// the ray through. False when `mod1` has no material (the ray then
    /// goes through, as after any surface without one).
    pub fn shade(&self, tracer: &mut Tracer, r: &mut Ray) -> bool {
        let entering = r.rod > 0.0;
        let next = clip::after_antimatter(&r.clip, &self.mods, entering);
        if clip::clipped_len(&next) > MAXSET {
            // Radiance's internal error: only many overlapping antimatters
            // listing thousands of modifiers get here.
            if tracer.fatal.is_none() {
                tracer.fatal = Some(crate::Error::internal("set overflow in m_clip"));
            }
            return true;
        }
        r.next_clip = next;
        if self.shades_face && clip::crossings_of(&r.clip, &self.mods) > 0 {
            r.flip_surface();
            return tracer.rayshade(r, self.face);
        }
        tracer.raytrans(r);
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::ObjType;

    fn am(sargs: &[&str]) -> Object {
        let mut o = crate::light::test_object(ObjType::Antimatter, "am", None, &[]);
        o.sargs = sargs.iter().map(|s| s.to_string()).collect();
        o
    }

    fn names(name: &str) -> Option<ObjIndex> {
        match name {
            "red" => Some(3),
            "glass" => Some(1),
            "box" => Some(7),
            _ => None,
        }
    }

    #[test]
    fn lists_known_modifiers_sorted_once() {
        let a = Antimatter::decode(&am(&["box", "red", "nosuch", "void", "glass", "red"]), &names).unwrap();
        assert_eq!(a.mods, vec![1, 3, 7]);
        assert!(a.shades_face);
        assert_eq!(a.face, Some(7));
    }

    #[test]
    fn void_first_shades_no_face() {
        let a = Antimatter::decode(&am(&["void", "red"]), &names).unwrap();
        assert_eq!(a.mods, vec![3]);
        assert!(!a.shades_face && a.face.is_none());
        // An unknown first name still asks for the face, which has no
        // material: the ray then goes through.
        let b = Antimatter::decode(&am(&["later", "red"]), &names).unwrap();
        assert!(b.shades_face && b.face.is_none());
    }

    #[test]
    fn needs_one_to_maxset_names() {
        let e = Antimatter::decode(&am(&[]), &names).unwrap_err();
        assert!(e.message.ends_with("bad # arguments for antimatter \"am\""), "{}", e.message);
        // Names m0, m1, ... stand for modifiers 0, 1, ...
        let numbered = |n: &str| n.strip_prefix('m').and_then(|k| k.parse().ok());
        let many: Vec<String> = (0..=MAXSET).map(|k| format!("m{k}")).collect();
        let many: Vec<&str> = many.iter().map(String::as_str).collect();
        let e = Antimatter::decode(&am(&many), &numbered).unwrap_err();
        assert!(e.message.contains("bad # arguments"));
        assert_eq!(Antimatter::decode(&am(&many[..MAXSET]), &numbered).unwrap().mods.len(), MAXSET);
    }

    /// A scene of a grey polygon at z = 0 cut by an antimatter sphere
    /// (radius 1 at the origin) whose cut face is red; `-av` lights it.
    fn cut_scene() -> crate::render::scene::RenderScene {
        let text = "void plastic grey 0 0 5 .5 .5 .5 0 0\n\
                    void plastic red 0 0 5 .8 .1 .1 0 0\n\
                    void plastic other 0 0 5 .5 .5 .5 0 0\n\
                    grey polygon p 0 0 12 -3 -3 0 3 -3 0 3 3 0 -3 3 0\n\
                    other polygon q 0 0 12 -3 -3 -4 3 -3 -4 3 3 -4 -3 3 -4\n\
                    void antimatter cut 2 red grey 0 0\n\
                    cut sphere hole 0 0 4 0 0 0 1\n\
                    void light lamp 0 0 3 1 1 1\n\
                    lamp sphere bulb 0 0 4 0 2.5 8 .5\n";
        let mut reader = crate::scene::reader::SceneReader::new();
        reader.read_str(text, "test.rad").unwrap();
        let mut options = crate::render::RenderOptions::rtrace_defaults();
        options.ambient_value = crate::Color::splat(1.0);
        options.ambient_bounces = 0;
        let cube = (crate::Vec3::splat(-5.0), 10.0);
        crate::render::scene::RenderScene::new(reader.finish(), options, vec![], cube).unwrap()
    }

    #[test]
    fn the_scene_knows_what_may_be_clipped() {
        let rs = cut_scene();
        // grey (object 0) is listed; red too (mod1 is among the names).
        assert_eq!(rs.clippable, vec![0, 1]);
        assert_eq!(rs.antimods, vec![0, 1]);
        assert!(rs.may_be_clipped(3) && !rs.may_be_clipped(4));
        // The cut polygon and the antimatter are no certain blockers.
        assert!(!rs.blocks_shadows[3] && rs.blocks_shadows[4] && !rs.blocks_shadows[6]);
        let src = &rs.sources[0];
        assert!(!crate::render::shadow_cache::reliable_blocker(&rs, src, 3));
        assert!(crate::render::shadow_cache::reliable_blocker(&rs, src, 4));
    }

    #[test]
    fn rays_pass_what_they_entered_and_see_the_cut_face() {
        let rs = cut_scene();
        let mut t = Tracer::new(&rs, 1);
        let shoot = |t: &mut Tracer, org: crate::Vec3, dir: crate::Vec3| {
            let mut r = Ray::primary(org, dir, 0.0);
            t.rayvalue(&mut r);
            r
        };
        // Down through the sphere: in at its front (grey clipped), through
        // the polygon from its front (one crossing), out at its back: the
        // cut face, shaded red and flipped (lit by -av from the viewer).
        let r = shoot(&mut t, crate::Vec3::new(0.2, 0.0, 5.0), -crate::Vec3::Z);
        assert!(r.value.x > 4.0 * r.value.y && r.value.x > 0.1, "{:?}", r.value);
        // Sideways above the polygon: no crossing, so the back of the
        // sphere lets the ray go on to nothing.
        let r = shoot(&mut t, crate::Vec3::new(-5.0, 0.0, 0.5), crate::Vec3::X);
        assert_eq!(r.value, crate::Color::ZERO);
        // Beside the sphere the polygon is grey as ever.
        let r = shoot(&mut t, crate::Vec3::new(2.0, 0.0, 5.0), -crate::Vec3::Z);
        assert!((r.value.x - r.value.y).abs() < 1e-9 && r.value.x > 0.1, "{:?}", r.value);
        // Up from below: the ray enters the sphere at its bottom, meets the
        // polygon's back (clipped), and leaves: -1 crossing, so no face.
        let r = shoot(&mut t, crate::Vec3::new(0.2, 0.0, -2.0), crate::Vec3::Z);
        assert_eq!(r.value, crate::Color::ZERO);
    }
}

