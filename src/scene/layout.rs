//! How many string and real arguments each object type takes
//! (`scene-language.md` §2 tables), and the checks Radiance makes on them.
//!
//! Where the tables say a type takes no strings, Radiance never looks at
//! them and does not object to extra ones, so neither do we.

use crate::error::{Error, Result};

use super::object::Object;
use super::types::ObjType::{self, *};

/// An allowed number of arguments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Count {
    /// Not looked at.
    Any,
    Exactly(usize),
    AtLeast(usize),
    /// No more than this many.
    AtMost(usize),
    /// One of a few exact counts.
    OneOf(&'static [usize]),
    /// Polygon vertices: a multiple of 3, at least 9.
    Vertices,
}

impl Count {
    pub fn allows(self, n: usize) -> bool {
        match self {
            Count::Any => true,
            Count::Exactly(k) => n == k,
            Count::AtLeast(k) => n >= k,
            Count::AtMost(k) => n <= k,
            Count::OneOf(ks) => ks.contains(&n),
            Count::Vertices => n >= 9 && n.is_multiple_of(3),
        }
    }
}

/// The argument layout of one type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    pub strings: Count,
    pub reals: Count,
}

const fn lay(strings: Count, reals: Count) -> Layout {
    Layout { strings, reals }
}

use Count::{Any, AtLeast, AtMost, Exactly, OneOf};

/// The layout the §2 tables give for `t`. `alias` has no argument lists
/// (its target is one word), so nothing is checked for it.
pub fn layout(t: ObjType) -> Layout {
    match t {
        // Surfaces: oconv checks the reals only.
        Source | Sphere | Bubble => lay(Any, Exactly(4)),
        Polygon => lay(Any, Count::Vertices),
        Cone | Cup | Ring => lay(Any, Exactly(8)),
        Cylinder | Tube => lay(Any, Exactly(7)),
        Instance | Mesh => lay(AtLeast(1), Any),
        Alias => lay(Any, Any),
        // Materials.
        Light => lay(Any, Exactly(3)),
        Illum | Mirror => lay(OneOf(&[0, 1]), Exactly(3)),
        Glow => lay(Any, Exactly(4)),
        Spotlight => lay(Any, Exactly(7)),
        Prism1 => lay(AtLeast(5), Any),
        Prism2 => lay(AtLeast(9), Any),
        // m_mist reads what is there of [ext×3 [albedo×3 [g]]].
        Mist => lay(Any, AtMost(7)),
        Plastic | Metal => lay(Any, Exactly(5)),
        Trans => lay(Any, Exactly(7)),
        Plastic2 | Metal2 => lay(AtLeast(4), Exactly(6)),
        Trans2 => lay(AtLeast(4), Exactly(8)),
        Ashik2 => lay(AtLeast(4), Exactly(8)),
        WGMDfunc => lay(AtLeast(13), AtLeast(9)),
        Dielectric => lay(Any, Exactly(5)),
        Interface => lay(Any, Exactly(8)),
        Glass => lay(Any, OneOf(&[3, 4])),
        Plasfunc | Metfunc => lay(AtLeast(2), AtLeast(4)),
        Transfunc => lay(AtLeast(2), AtLeast(6)),
        BRTDfunc => lay(AtLeast(10), AtLeast(9)),
        Plasdata | Metdata => lay(AtLeast(4), AtLeast(4)),
        Transdata => lay(AtLeast(4), AtLeast(6)),
        BSDF => lay(AtLeast(6), OneOf(&[0, 3, 6, 9])),
        ABSDF => lay(AtLeast(5), OneOf(&[0, 3, 6, 9])),
        Antimatter => lay(AtLeast(1), Any),
        // Textures and patterns (text: font and file, or font, `.` and words).
        Texfunc => lay(AtLeast(4), Any),
        Texdata => lay(AtLeast(8), Any),
        Colorfunc => lay(AtLeast(4), Any),
        Brightfunc => lay(AtLeast(2), Any),
        Colordata => lay(AtLeast(8), Any),
        Brightdata => lay(AtLeast(4), Any),
        Colorpict => lay(AtLeast(7), Any),
        Colortext => lay(AtLeast(2), AtLeast(15)),
        Brighttext => lay(AtLeast(2), AtLeast(11)),
        Spectrum => lay(Any, AtLeast(5)),
        Specfile => lay(Exactly(1), Any),
        Specfunc => lay(AtLeast(2), AtLeast(2)),
        Specdata => lay(AtLeast(4), Any),
        Specpict => lay(AtLeast(5), Any),
        // Mixtures.
        Mixfunc => lay(AtLeast(4), Any),
        Mixdata => lay(AtLeast(6), Any),
        Mixpict => lay(AtLeast(7), Any),
        Mixtext => lay(AtLeast(4), AtLeast(9)),
    }
}

/// The words Radiance uses when an object's arguments do not fit.
fn complaint(t: ObjType) -> &'static str {
    match t {
        Sphere | Bubble | Mist => "bad arguments",
        Polygon | Cone | Cup | Cylinder | Tube | Ring | Antimatter | BSDF | ABSDF => "bad # arguments",
        Instance | Mesh => "bad # of arguments",
        _ => "bad number of arguments",
    }
}

/// Do `nstrings` strings and `nreals` reals fit type `t`?
pub fn fits(t: ObjType, nstrings: usize, nreals: usize) -> bool {
    let l = layout(t);
    l.strings.allows(nstrings) && l.reals.allows(nreals)
}

/// Check an object's argument counts against its type, with Radiance's
/// message (`bad # arguments for polygon "p"`).
pub fn check(obj: &Object) -> Result<()> {
    if fits(obj.otype, obj.sargs.len(), obj.rargs.len()) {
        Ok(())
    } else {
        Err(Error::user(format!("{} for {}", complaint(obj.otype), obj.describe())))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::object::Location;
    use crate::scene::types::TYPE_TABLE;

    fn obj(otype: ObjType, ns: usize, nr: usize) -> Object {
        Object {
            otype,
            name: "o".into(),
            modifier: None,
            sargs: vec!["s".into(); ns].into(),
            rargs: vec![0.0; nr],
            loc: Location::new("t", 1),
        }
    }

    #[test]
    fn surfaces() {
        assert!(fits(Sphere, 0, 4) && !fits(Sphere, 0, 3) && !fits(Sphere, 0, 5));
        assert!(fits(Polygon, 1, 9) && fits(Polygon, 0, 12));
        assert!(!fits(Polygon, 0, 6) && !fits(Polygon, 0, 10) && !fits(Polygon, 0, 0));
        assert!(fits(Ring, 0, 8) && !fits(Ring, 0, 7));
        assert!(fits(Cylinder, 0, 7) && !fits(Tube, 0, 8));
        assert!(fits(Cone, 0, 8) && !fits(Cup, 0, 9));
        assert!(fits(Instance, 1, 0) && !fits(Mesh, 0, 0));
        assert!(fits(Source, 0, 4) && !fits(Source, 0, 3));
    }

    #[test]
    fn materials_and_patterns() {
        assert!(fits(Plastic, 0, 5) && !fits(Plastic, 0, 4));
        assert!(fits(Light, 0, 3) && fits(Glow, 0, 4) && fits(Trans, 0, 7) && fits(Metal, 0, 5));
        assert!(fits(Mirror, 1, 3) && fits(Mirror, 0, 3) && !fits(Mirror, 2, 3));
        assert!(fits(Illum, 1, 3) && !fits(Illum, 0, 4));
        assert!(fits(Glass, 0, 3) && fits(Glass, 0, 4) && !fits(Glass, 0, 5));
        assert!(fits(Texfunc, 4, 0) && !fits(Texfunc, 3, 0));
        assert!(fits(Colortext, 2, 15) && fits(Colortext, 5, 15) && !fits(Colortext, 1, 15));
        assert!(fits(Mist, 2, 7) && fits(Mist, 0, 5) && !fits(Mist, 0, 8));
        assert!(fits(BSDF, 6, 9) && !fits(BSDF, 6, 2));
        assert!(fits(Specfile, 1, 0) && !fits(Specfile, 2, 0));
    }

    #[test]
    fn every_type_rejects_something_or_is_free() {
        // Each type either takes anything (alias) or has a count it refuses.
        for t in TYPE_TABLE {
            let refused = (0..20).any(|ns| (0..20).any(|nr| !fits(t, ns, nr)));
            assert_eq!(refused, t != Alias, "{}", t.name());
        }
    }

    #[test]
    fn messages_follow_radiance() {
        let e = check(&obj(Polygon, 0, 8)).unwrap_err();
        assert_eq!(e.message, "bad # arguments for polygon \"o\"");
        let e = check(&obj(Sphere, 0, 3)).unwrap_err();
        assert_eq!(e.message, "bad arguments for sphere \"o\"");
        let e = check(&obj(Plastic, 0, 4)).unwrap_err();
        assert_eq!(e.message, "bad number of arguments for plastic \"o\"");
        assert!(check(&obj(Plastic, 0, 5)).is_ok());
    }
}
