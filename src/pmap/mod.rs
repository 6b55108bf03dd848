//! Radiance 6's photon maps (Schregle's pmap*.c): the map file
//! ([`file`]), its photons in a balanced kd-tree and their nearest-neighbour
//! lookups ([`kdtree`]), the density estimates rtrace and rpict make of
//! them ([`density`]), the set of maps a render loads with `-ap`
//! ([`maps`]), and making maps as mkpmap does: emission from the sources
//! ([`emit`]), tracing through the materials ([`scatter`]), the two-pass
//! distribution ([`distribute`]) and the kd-tree build ([`build`]).

pub mod build;
pub mod density;
pub mod distribute;
pub mod emit;
pub mod file;
pub mod kdtree;
pub mod maps;
pub mod random;
pub mod scatter;

pub use file::{read_photon_map, PhotonMapFile};

/// The six kinds of photon map, in Radiance's order (`PhotonMapType`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum PmapType {
    Global,
    PreComp,
    Caustic,
    Volume,
    Direct,
    Contrib,
}

impl PmapType {
    pub const ALL: [PmapType; 6] =
        [PmapType::Global, PmapType::PreComp, PmapType::Caustic, PmapType::Volume, PmapType::Direct, PmapType::Contrib];

    /// The header's FORMAT for the in-core kd-tree build (`pmapFormat`).
    pub fn format(self) -> &'static str {
        match self {
            PmapType::Global => "Radiance_Global_kdT_Photon_Map",
            PmapType::PreComp => "Radiance_PreComp_kdT_Photon_Map",
            PmapType::Caustic => "Radiance_Caustic_kdT_Photon_Map",
            PmapType::Volume => "Radiance_Volume_kdT_Photon_Map",
            PmapType::Direct => "Radiance_Direct_kdT_Photon_Map",
            PmapType::Contrib => "Radiance_Contrib_kdT_Photon_Map",
        }
    }

    /// The name messages use (`pmapName`).
    pub fn name(self) -> &'static str {
        match self {
            PmapType::Global => "global",
            PmapType::PreComp => "precomp",
            PmapType::Caustic => "caustic",
            PmapType::Volume => "volume",
            PmapType::Direct => "direct",
            PmapType::Contrib => "contrib",
        }
    }

    pub fn from_format(f: &str) -> Option<PmapType> {
        PmapType::ALL.into_iter().find(|t| t.format() == f)
    }
}

/// One stored photon as the kd-tree build holds it: position, the surface
/// normal (incident direction for volume photons) coded in −127..127, the
/// flags byte (bits 0–1 the kd-tree's splitting axis, bit 2 caustic, bits
/// 3–7 the emitting subprocess), its flux as RGBE and the index of its
/// primary ray (contribution maps).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Photon {
    pub pos: [f32; 3],
    pub norm: [i8; 3],
    pub flags: u8,
    pub flux: [u8; 4],
    pub primary: u32,
}

impl Photon {
    /// The kd-tree splitting axis of this node.
    #[inline]
    pub fn axis(&self) -> usize {
        (self.flags & 3) as usize
    }

    /// Was the photon specularly scattered before it was stored?
    #[inline]
    pub fn caustic(&self) -> bool {
        self.flags & 4 != 0
    }

    /// The flux as Radiance's `colr_color` decodes it.
    pub fn flux(&self) -> [f32; 3] {
        crate::io::picture::rgbe_decode(self.flux)
    }
}

/// Two unit axes completing a frame about unit `w`: u from the first of
/// x, y, z whose cross product with `w` does not vanish, then w × u
/// (Radiance's loop over unit vectors before `fcross`).
pub(crate) fn perpendicular(w: crate::Vec3) -> (crate::Vec3, crate::Vec3) {
    for i in 0..3 {
        let mut e = crate::Vec3::ZERO;
        e[i] = 1.0;
        let u = e.cross(w);
        let len = u.length();
        if len >= crate::FTINY {
            let u = u / len;
            return (u, w.cross(u));
        }
    }
    (crate::Vec3::X, crate::Vec3::Y)
}
