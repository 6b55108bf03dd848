//! `mist`: the boundary of a volume of participating medium (Radiance's
//! m_mist.c; `scene-language.md` §3.15). A ray that enters the volume
//! (meets a boundary from its front) goes on with the mist's extinction
//! added to its medium's, the mist's albedo and eccentricity if it gives
//! them, and its light sources added to those the ray scatters; a ray that
//! leaves goes on with them taken away again.
//!
//! Arguments: the string arguments name the light sources whose light the
//! mist scatters; up to seven reals: `[ext_r ext_g ext_b [albedo_r
//! albedo_g albedo_b [g]]]`. A pattern above the mist scales its
//! extinction.

use crate::light::LightSource;
use crate::render::medium::{single, SourceLists, MAX_SOURCE_LIST};
use crate::render::ray::{rtype, Ray};
use crate::render::trace::Tracer;
use crate::scene::{ObjIndex, Object, Scene};
use crate::{Color, Result};

#[derive(Clone, Debug, PartialEq)]
pub struct Mist {
    /// Extinction per unit length added inside (three reals or more).
    pub extinction: Option<Color>,
    /// Scattering albedo inside (six reals or more).
    pub albedo: Option<Color>,
    /// Henyey–Greenstein eccentricity inside (seven reals).
    pub eccentricity: Option<f32>,
    /// The sources named, as indices of the source list (set by
    /// [`Mist::find_sources`] once the sources are known).
    pub sources: Vec<u32>,
}

impl Mist {
    /// Decode mist `o`'s arguments: at most seven reals, at most 32
    /// sources (Radiance's limits and messages).
    pub fn decode(o: &Object) -> Result<Mist> {
        let a = &o.rargs;
        if a.len() > 7 {
            return Err(o.error("bad arguments"));
        }
        if o.sargs.len() > MAX_SOURCE_LIST {
            return Err(crate::Error { kind: crate::error::Kind::Internal, ..o.error("too many sources in list") });
        }
        Ok(Mist {
            extinction: (a.len() > 2).then(|| single(Color::new(a[0], a[1], a[2]))),
            albedo: (a.len() > 5).then(|| single(Color::new(a[3], a[4], a[5]))),
            eccentricity: (a.len() > 6).then(|| a[6] as f32),
            sources: Vec::new(),
        })
    }

    /// Find the sources mist `o` names: for each name the last source it
    /// matches ([`source_matches`]). An unknown or repeated name is warned
    /// about and left out.
    pub fn find_sources(&mut self, o: &Object, scene: &Scene, sources: &[LightSource]) {
        self.sources.clear();
        for name in o.sargs.iter() {
            let found = (0..sources.len()).rev().find(|&i| source_matches(scene, sources, i, name));
            match found {
                None => crate::error::warning(format!("unknown source \"{name}\" for {}", o.describe())),
                Some(i) if self.sources.contains(&(i as u32)) => {
                    crate::error::warning(format!("duplicate source \"{name}\" for {}", o.describe()))
                }
                Some(i) => self.sources.push(i as u32),
            }
        }
    }

    /// Shade a ray meeting the boundary (`m_mist`): continue it with the
    /// medium changed.
    pub fn shade(&self, tracer: &mut Tracer, r: &mut Ray, omod: Option<ObjIndex>) -> bool {
        let mext = match self.extinction {
            Some(e) => {
                tracer.raytexture(r, omod);
                single(e * single(r.pcol))
            }
            None => Color::ZERO,
        };
        let Some(mut p) = tracer.child(r, rtype::TRANS, None) else { return true };
        p.aim(r.dir);
        let changed = if r.rod > 0.0 {
            self.enter(&mut p, mext, &mut tracer.media)
        } else {
            let global = tracer.options();
            let (ext, alb, g) = (global.mist_extinction, global.mist_albedo, global.mist_eccentricity as f32);
            self.leave(r, &mut p, mext, (ext, alb, g), &mut tracer.media)
        };
        if let Err(e) = changed {
            if tracer.fatal.is_none() {
                tracer.fatal = Some(e);
            }
            return true;
        }
        tracer.rayvalue(&mut p);
        r.value = p.value;
        r.mirrored = p.mirrored;
        r.mirrored_length = r.t + p.mirrored_length;
        r.unmirrored_length = r.t + p.unmirrored_length;
        true
    }

    /// The medium of ray `p` entering the mist: its extinction added,
    /// albedo and eccentricity overridden, sources added.
    fn enter(&self, p: &mut Ray, mext: Color, lists: &mut SourceLists) -> Result<()> {
        p.extinction = single(p.extinction + mext);
        self.override_scattering(p);
        p.lights = lists.union(p.lights, &self.sources)?;
        Ok(())
    }

    fn override_scattering(&self, r: &mut Ray) {
        if let Some(a) = self.albedo {
            r.albedo = a;
        }
        if let Some(g) = self.eccentricity {
            r.eccentricity = g;
        }
    }

    /// The medium of ray `p` leaving the mist that ray `r` travelled in:
    /// the mist's extinction taken away (never below the global `-me`), the
    /// global albedo and eccentricity back where the mist set them, its
    /// sources taken off the list. A ray leaving a mist it never entered
    /// (it started inside) and whose list lacks some of the mist's sources
    /// is given the mist's medium for its own length first, as Radiance
    /// does.
    fn leave(&self, r: &mut Ray, p: &mut Ray, mext: Color, global: (Color, Color, f32), lists: &mut SourceLists) -> Result<()> {
        let (gext, galb, gecc) = global;
        if !self.sources.is_empty() {
            let (rest, found) = lists.remove(p.lights, &self.sources);
            if found < self.sources.len() {
                r.extinction = single(r.extinction + mext);
                self.override_scattering(r);
                r.lights = lists.union(r.lights, &self.sources)?;
            }
            p.lights = rest;
        }
        p.extinction = single(r.extinction - mext).max(single(gext));
        if self.albedo.is_some() {
            p.albedo = single(galb);
        }
        if self.eccentricity.is_some() {
            p.eccentricity = gecc;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use crate::light::virtual_source::VirtualLink;
    use crate::light::{test_object, test_sources};

    /// Relayed names follow the chain of images down to a real source; a
    /// plain name never matches an image (whose surface is its relay).
    #[test]
    fn relayed_source_names_follow_the_images() {
        let light = test_object(ObjType::Light, "l", None, &[1.0, 1.0, 1.0]);
        let lamp = test_object(ObjType::Sphere, "lamp", Some(0), &[0.0, 0.0, 1.0, 0.1]);
        let mirror = test_object(ObjType::Polygon, "wall", None, &[2., 0., 0., 2., 1., 0., 2., 1., 1.]);
        let scene = Scene { objects: vec![light, lamp, mirror] };
        let mut sources = test_sources(scene.objects.clone());
        let mut image = sources[0].clone();
        image.obj = 2;
        image.virtual_of = Some(VirtualLink { parent: 0, normal: -crate::Vec3::X, offset: -2.0, projection: 0 });
        sources.push(image);
        let mut image2 = sources[1].clone();
        image2.virtual_of = Some(VirtualLink { parent: 1, normal: -crate::Vec3::X, offset: -2.0, projection: 0 });
        sources.push(image2);
        assert!(source_matches(&scene, &sources, 0, "lamp"));
        assert!(!source_matches(&scene, &sources, 1, "wall"));
        assert!(source_matches(&scene, &sources, 1, "wall>lamp"));
        assert!(!source_matches(&scene, &sources, 1, "wall>wall"));
        assert!(source_matches(&scene, &sources, 2, "wall>wall>lamp"));
        assert!(!source_matches(&scene, &sources, 0, "wall>lamp"));
    }

    use super::*;
    use crate::scene::object::Location;
    use crate::scene::ObjType;

    fn mist(sargs: &[&str], rargs: &[f64]) -> Object {
        Object {
            otype: ObjType::Mist,
            name: "fog".into(),
            modifier: None,
            sargs: sargs.iter().map(|s| s.to_string()).collect(),
            rargs: rargs.to_vec(),
            loc: Location::new("fog.rad", 3),
        }
    }

    #[test]
    fn arguments_as_m_mist_reads_them() {
        let m = Mist::decode(&mist(&[], &[])).unwrap();
        assert_eq!((m.extinction, m.albedo, m.eccentricity), (None, None, None));
        // One or two reals are no extinction; four or five only extinction.
        assert_eq!(Mist::decode(&mist(&[], &[0.1, 0.2])).unwrap().extinction, None);
        // Held in single precision, as Radiance's COLOR and float gecc.
        let m = Mist::decode(&mist(&[], &[0.1, 0.2, 0.3, 0.9, 0.8])).unwrap();
        assert_eq!((m.extinction, m.albedo), (Some(single(Color::new(0.1, 0.2, 0.3))), None));
        let m = Mist::decode(&mist(&[], &[0.1, 0.2, 0.3, 0.9, 0.8, 0.7, 0.5])).unwrap();
        assert_eq!((m.albedo, m.eccentricity), (Some(single(Color::new(0.9, 0.8, 0.7))), Some(0.5)));
        let e = Mist::decode(&mist(&[], &[0.0; 8])).unwrap_err();
        assert_eq!(e.message, "fog.rad:3: bad arguments for mist \"fog\"");
        let names: Vec<String> = (0..33).map(|i| format!("s{i}")).collect();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        let e = Mist::decode(&mist(&names, &[])).unwrap_err();
        assert_eq!((e.kind, e.exit_code()), (crate::error::Kind::Internal, 3));
        assert!(e.message.ends_with("too many sources in list for mist \"fog\""), "{}", e.message);
    }

    #[test]
    fn entering_and_leaving_restore_the_medium() {
        let mut lists = SourceLists::default();
        let mut m = Mist::decode(&mist(&[], &[0.1, 0.2, 0.3, 0.9, 0.8, 0.7, 0.5])).unwrap();
        m.sources = vec![2, 0];
        let global = (Color::splat(0.01), Color::splat(0.25), 0.1);
        let mut r = Ray::primary(crate::Vec3::ZERO, crate::Vec3::X, 0.0);
        (r.extinction, r.albedo, r.eccentricity) = global;
        let mut inside = r.clone();
        m.enter(&mut inside, Color::new(0.1, 0.2, 0.3), &mut lists).unwrap();
        let close = |a: Color, b: Color| (a - b).abs().max_element() < 1e-7;
        assert!(close(inside.extinction, Color::new(0.11, 0.21, 0.31)), "{:?}", inside.extinction);
        assert!(close(inside.albedo, Color::new(0.9, 0.8, 0.7)) && inside.eccentricity == 0.5);
        assert_eq!(lists.get(inside.lights), &[0, 2]);
        let mut out = inside.clone();
        m.leave(&mut inside, &mut out, Color::new(0.1, 0.2, 0.3), global, &mut lists).unwrap();
        assert!(close(out.extinction, global.0) && close(out.albedo, global.1));
        assert!((out.eccentricity - global.2).abs() < 1e-7 && out.lights == 0);
        // The arriving ray was inside all along: it keeps its medium.
        assert!(close(inside.extinction, Color::new(0.11, 0.21, 0.31)));
    }

    #[test]
    fn leaving_a_mist_never_entered_gives_the_ray_its_medium() {
        let mut lists = SourceLists::default();
        let mut m = Mist::decode(&mist(&["lamp"], &[0.5, 0.5, 0.5])).unwrap();
        m.sources = vec![4];
        let mut r = Ray::primary(crate::Vec3::ZERO, crate::Vec3::X, 0.0);
        let mut p = r.clone();
        m.leave(&mut r, &mut p, Color::splat(0.5), (Color::ZERO, Color::ZERO, 0.0), &mut lists).unwrap();
        assert_eq!((r.extinction, lists.get(r.lights)), (Color::splat(0.5), &[4][..]));
        assert_eq!((p.extinction, p.lights), (Color::ZERO, 0));
        // Without sources there is no such repair: the ray keeps its medium
        // and the one leaving never goes below the global extinction.
        let m = Mist::decode(&mist(&[], &[0.5, 0.5, 0.5])).unwrap();
        let mut r = Ray::primary(crate::Vec3::ZERO, crate::Vec3::X, 0.0);
        let mut p = r.clone();
        m.leave(&mut r, &mut p, Color::splat(0.5), (Color::splat(0.02), Color::ZERO, 0.0), &mut lists).unwrap();
        assert_eq!((r.extinction, p.extinction), (Color::ZERO, single(Color::splat(0.02))));
    }
}

/// Does source `sn` answer to `id` (`srcmatch`)? A plain name is a real
/// source's surface; `relay>name` a virtual source of that relay surface
/// imaging what `name` answers to, and so on down the chain.
pub fn source_matches(scene: &Scene, sources: &[LightSource], sn: usize, id: &str) -> bool {
    let name_of = |s: &LightSource| scene.objects.get(s.obj).map(|o| o.name.as_str());
    let mut src = &sources[sn];
    let mut id = id;
    while let Some((relay, rest)) = id.split_once('>') {
        let Some(link) = src.virtual_of else { return false };
        if name_of(src) != Some(relay) {
            return false;
        }
        id = rest;
        src = &sources[link.parent];
    }
    src.virtual_of.is_none() && name_of(src) == Some(id)
}
