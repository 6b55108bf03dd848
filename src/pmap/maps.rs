//! The photon maps a render loads with `-ap` (pmutil.c `loadPmaps`), and
//! what they change in the calculation (pmapamb.c, pmapmat.h, raytrace.c):
//! global (or precomputed global) irradiance replaces the ambient
//! calculation one bounce down (or at once with `-ab` < 0), caustic
//! irradiance is added at primary hits.

use super::density::LoadedMap;
use super::file::read_photon_map;
use super::PmapType;
use crate::error::warning;
use crate::{Error, Result};

/// One `-ap file [bwidth1 [bwidth2]]` as given.
#[derive(Clone, Debug, PartialEq)]
pub struct PmapParam {
    pub file: String,
    pub min_gather: usize,
    pub max_gather: usize,
}

/// Radiance's default bandwidth when `-ap` names only a file.
pub const DEFAULT_GATHER: usize = 40;

/// The loaded maps, one of each type at most.
#[derive(Default)]
pub struct PhotonMaps {
    pub global: Option<LoadedMap>,
    pub precomp: Option<LoadedMap>,
    pub caustic: Option<LoadedMap>,
    /// Direct photons replace the direct calculation (for validation).
    pub direct: Option<LoadedMap>,
    /// A contribution map: rtrace and rpict use it as a global map (and
    /// its caustic photons as a caustic map).
    pub contrib: Option<LoadedMap>,
    /// `-ab` < 0: global irradiance straight at primary hits.
    pub preview: bool,
}

impl PhotonMaps {
    /// Photon mapping is on (`photonMapping` for the types built).
    pub fn enabled(&self) -> bool {
        self.global.is_some() || self.precomp.is_some() || self.caustic.is_some() || self.contrib.is_some()
    }

    /// Do the maps carry the light that reaches sources through
    /// transmitting surfaces (`srcRayInPmap`: a global map at `-ab` < 0,
    /// or a caustic map)?
    pub fn holds_transmitted_source_rays(&self) -> bool {
        (self.global.is_some() && self.preview) || self.caustic.is_some() || self.contrib.is_some()
    }

    /// The map caustic lookups use: a contribution map before a caustic
    /// one (`ambPmapCaustic`).
    pub fn caustic_map(&self) -> Option<&LoadedMap> {
        self.contrib.as_ref().or(self.caustic.as_ref())
    }

    /// The map ambient lookups use: contribution, then precomputed, then
    /// global (`ambPmap`).
    pub fn ambient_map(&self) -> Option<&LoadedMap> {
        self.contrib.as_ref().or(self.precomp.as_ref()).or(self.global.as_ref())
    }

    /// Load every map `-ap` named, in order, as `loadPmaps`; `octree` is
    /// the octree path, for the staleness check.
    pub fn load(params: &[PmapParam], octree: Option<&str>, max_dist_fix: f64, ambient_bounces: i32) -> Result<PhotonMaps> {
        let mut maps = PhotonMaps { preview: ambient_bounces < 0, ..Default::default() };
        for p in params {
            if let Some(oct) = octree {
                let mtime = |f: &str| std::fs::metadata(f).and_then(|m| m.modified()).ok();
                if let (Some(pm), Some(om)) = (mtime(&p.file), mtime(oct)) {
                    if om > pm {
                        return Err(Error::user(format!("photon map in file {} may be stale", p.file)));
                    }
                }
            }
            let file = read_photon_map(&p.file)?;
            let kind = file.kind;
            let (mut min, mut max) = (p.min_gather, p.max_gather);
            let refuse = |what: &str| Err(Error::unsupported(format!("photon map file {}: {what} are not built yet", p.file)));
            match kind {
                PmapType::Volume => return refuse("volume photon maps (participating media)"),
                _ => {}
            }
            if kind == PmapType::PreComp && (min > 1 || max > 1) {
                warning("ignoring bandwidth for precomp photon map");
                min = 1;
                max = 1;
            }
            let n = file.photons.len();
            if max > n {
                warning(format!("clamping density estimate bandwidth to {n}"));
                min = n - 1;
                max = n - 1;
            }
            if max > min && kind == PmapType::Volume {
                return Err(Error::user("bias compensation is not available with volume photon maps"));
            }
            let slot = match kind {
                PmapType::Global => &mut maps.global,
                PmapType::PreComp => &mut maps.precomp,
                PmapType::Direct => &mut maps.direct,
                PmapType::Contrib => &mut maps.contrib,
                _ => &mut maps.caustic,
            };
            if slot.is_some() {
                warning(format!("multiple {} photon maps, dropping previous", kind.name()));
            }
            *slot = Some(LoadedMap::with_bias_compensation(file, p.file.clone(), min, max, max_dist_fix));
        }
        Ok(maps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_map_is_named() {
        let p = PmapParam { file: "/nonexistent/x.pm".into(), min_gather: 40, max_gather: 40 };
        let e = PhotonMaps::load(&[p], None, 0.0, 1).err().unwrap();
        assert_eq!(e.message, "can't open photon map file /nonexistent/x.pm: No such file or directory");
    }
}
