//! Radiance's object types: names, argument classes, and the order of the
//! 6.0a frozen-octree type table (`octree-file.md` §4).

/// Every object type a Radiance 6.0a scene may name, in the order of the
/// 6.0a type table that `oconv -f` writes.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum ObjType {
    Polygon, Cone, Sphere, Texfunc, Ring, Cylinder, Instance, Cup, Bubble, Tube, Mesh,
    Alias, Plastic, Metal, Glass, Trans, Dielectric, Plastic2, Metal2, Trans2, Interface,
    Plasfunc, Metfunc, Brightfunc, Brightdata, Brighttext, Colorpict, Glow, Source, Light,
    Illum, Spotlight, Mist, Mirror, Transfunc, BRTDfunc, BSDF, ABSDF, WGMDfunc, Plasdata,
    Metdata, Transdata, Colorfunc, Antimatter, Colordata, Colortext, Texdata, Mixfunc,
    Mixdata, Mixtext, Mixpict, Prism1, Prism2, Ashik2, Spectrum, Specfile, Specfunc,
    Specdata, Specpict,
}

use ObjType::*;

/// The 6.0a type table, index = type code in a frozen octree.
pub const TYPE_TABLE: [ObjType; 59] = [
    Polygon, Cone, Sphere, Texfunc, Ring, Cylinder, Instance, Cup, Bubble, Tube, Mesh,
    Alias, Plastic, Metal, Glass, Trans, Dielectric, Plastic2, Metal2, Trans2, Interface,
    Plasfunc, Metfunc, Brightfunc, Brightdata, Brighttext, Colorpict, Glow, Source, Light,
    Illum, Spotlight, Mist, Mirror, Transfunc, BRTDfunc, BSDF, ABSDF, WGMDfunc, Plasdata,
    Metdata, Transdata, Colorfunc, Antimatter, Colordata, Colortext, Texdata, Mixfunc,
    Mixdata, Mixtext, Mixpict, Prism1, Prism2, Ashik2, Spectrum, Specfile, Specfunc,
    Specdata, Specpict,
];

const NAMES: [&str; 59] = [
    "polygon", "cone", "sphere", "texfunc", "ring", "cylinder", "instance", "cup", "bubble",
    "tube", "mesh", "alias", "plastic", "metal", "glass", "trans", "dielectric", "plastic2",
    "metal2", "trans2", "interface", "plasfunc", "metfunc", "brightfunc", "brightdata",
    "brighttext", "colorpict", "glow", "source", "light", "illum", "spotlight", "mist",
    "mirror", "transfunc", "BRTDfunc", "BSDF", "aBSDF", "WGMDfunc", "plasdata", "metdata",
    "transdata", "colorfunc", "antimatter", "colordata", "colortext", "texdata", "mixfunc",
    "mixdata", "mixtext", "mixpict", "prism1", "prism2", "ashik2", "spectrum", "specfile",
    "specfunc", "specdata", "specpict",
];

/// What part an object plays when a ray meets it.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Class {
    /// Geometry placed in the octree (and `source`, which is not).
    Surface,
    /// `instance` and `mesh`: other octrees or meshes placed in this one.
    Volume,
    Material,
    Pattern,
    Texture,
    Mixture,
    Alias,
}

impl ObjType {
    /// The type code in the 6.0a frozen-octree type table.
    pub fn code(self) -> usize {
        self as usize
    }

    pub fn name(self) -> &'static str {
        NAMES[self as usize]
    }

    /// The type named exactly (case matters) as in a scene file.
    pub fn from_name(name: &str) -> Option<ObjType> {
        NAMES.iter().position(|n| *n == name).map(|i| TYPE_TABLE[i])
    }

    pub fn class(self) -> Class {
        match self {
            Polygon | Cone | Sphere | Ring | Cylinder | Cup | Bubble | Tube | Source => Class::Surface,
            Instance | Mesh => Class::Volume,
            Alias => Class::Alias,
            Texfunc | Texdata => Class::Texture,
            Brightfunc | Brightdata | Brighttext | Colorpict | Colorfunc | Colordata
            | Colortext | Spectrum | Specfile | Specfunc | Specdata | Specpict => Class::Pattern,
            Mixfunc | Mixdata | Mixtext | Mixpict => Class::Mixture,
            _ => Class::Material,
        }
    }

    /// Surfaces and volumes: what the octree holds (`source` excepted).
    pub fn is_geometry(self) -> bool {
        matches!(self.class(), Class::Surface | Class::Volume) && self != Source
    }

    /// Anything that can be named as a modifier.
    pub fn is_modifier(self) -> bool {
        !matches!(self.class(), Class::Surface | Class::Volume)
    }

    /// Materials that let light through (they lose coincident-hit ties, §2.1).
    pub fn is_transparent(self) -> bool {
        matches!(self, Trans | Trans2 | Glass | Dielectric | Interface | Mist | ABSDF)
    }

    /// Emitting materials.
    pub fn is_emitter(self) -> bool {
        matches!(self, Light | Illum | Glow | Spotlight)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_in_table_order() {
        for (i, t) in TYPE_TABLE.iter().enumerate() {
            assert_eq!(t.code(), i);
            assert_eq!(ObjType::from_name(t.name()), Some(*t));
        }
        assert_eq!(ObjType::from_name("WGMDfunc").unwrap().code(), 38);
        assert_eq!(ObjType::from_name("light").unwrap().code(), 29);
        assert_eq!(ObjType::from_name("Plastic"), None);
    }
}
