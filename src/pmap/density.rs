//! Density estimates of a loaded photon map (pmutil.c `photonDensity`,
//! `photonPreCompDensity`; pmapdata.c `findPhotons`, `find1Photon`), with
//! Radiance's adaptive search radius: the first radius comes from the
//! photons' spread about their centre of gravity (or `-am`), grows ×4 after
//! a short lookup and shrinks ×0.9 every 1000 full ones. That state, and
//! the search queue, carry from one lookup to the next as in real rtrace,
//! so one thread's answers follow the same sequence as real's.

use super::file::PhotonMapFile;
use super::kdtree::{find_nearest, find_one, Query, SearchQueue};
use super::random::Rand48;
use super::PmapType;

/// The initial state of a map's own generator (pmapdata.c `initPhotonMap`).
pub(crate) const MAP_STATE: [u16; 3] = [10243, 39829, 9433];
use std::sync::Mutex;

/// Fraction of the bandwidth below which a lookup is short (`gatherTolerance`).
const GATHER_TOLERANCE: f32 = 0.5;
/// Search radius growth after a short lookup, shrinking after many full ones.
const MAXDIST_INC: f32 = 4.0;
const MAXDIST_DEC: f32 = 0.9;
const MAXDIST_COUNT: u32 = 1000;
/// Lookups finding this many photons or fewer do not grow the radius.
const SHORT_LOOKUP_THRESHOLD: usize = 1;
/// Coefficient of the initial squared radius.
const MAXDIST_COEFF: f32 = 100.0;

/// What carries between lookups.
struct LookupState {
    started: bool,
    max_dist0: f32,
    max_dist2_limit: f32,
    num_lookups: u32,
    queue: SearchQueue,
    /// The map's own generator (`randState`): bias compensation's draws.
    rng: Rand48,
}

/// A photon map loaded for rendering, with its bandwidth.
pub struct LoadedMap {
    pub file: PhotonMapFile,
    pub name: String,
    /// Photons per density estimate (`-ap file N`; with bias compensation,
    /// `-ap file N M`, the most, `min_gather` the least).
    pub gather: usize,
    pub min_gather: usize,
    /// `-am`: fixed maximum search radius (0: adaptive).
    pub max_dist_fix: f64,
    state: Mutex<LookupState>,
}

impl LoadedMap {
    pub fn new(file: PhotonMapFile, name: String, gather: usize, max_dist_fix: f64) -> LoadedMap {
        LoadedMap::with_bias_compensation(file, name, gather, gather, max_dist_fix)
    }

    /// A map whose estimates take between `min_gather` and `max_gather`
    /// photons, as many as keep the estimate within its noise (pmapbias.c).
    pub fn with_bias_compensation(file: PhotonMapFile, name: String, min_gather: usize, max_gather: usize, max_dist_fix: f64) -> LoadedMap {
        let state = LookupState {
            started: false,
            max_dist0: 0.0,
            max_dist2_limit: 0.0,
            num_lookups: 0,
            queue: SearchQueue::new(max_gather + 1),
            rng: Rand48::seeded(MAP_STATE, 0),
        };
        LoadedMap { file, name, gather: max_gather, min_gather, max_dist_fix, state: Mutex::new(state) }
    }

    pub fn kind(&self) -> PmapType {
        self.file.kind
    }

    /// Irradiance (divided by π, as the ambient calculation wants it) at a
    /// surface point with facing normal `normal`: the plain density
    /// estimate of the `gather` nearest photons, or for a precomputed map
    /// the nearest photon's value. `caustic_only` takes caustic photons
    /// alone (caustic lookups in contribution maps).
    pub fn irradiance(&self, pos: [f64; 3], normal: [f64; 3], caustic_only: bool, random: &mut dyn FnMut() -> f64) -> [f32; 3] {
        if self.gather == 0 {
            return [0.0; 3];
        }
        let posf = pos.map(|v| v as f32);
        let normf = normal.map(|v| v as f32);
        if self.kind() == PmapType::PreComp {
            let mut q = Query { pos: posf, norm: Some(normf), k: 1, caustic_only: false, random };
            let mut md = self.file.cog_dist;
            return match find_one(&self.file.photons, &mut q, &mut md) {
                Some(i) => self.file.photons[i].flux(),
                None => [0.0; 3],
            };
        }
        let mut guard = match self.state.lock() {
            Ok(g) => g,
            Err(poisoned) => poisoned.into_inner(),
        };
        let st = &mut *guard;
        let k = self.gather + 1;
        if !st.started {
            st.started = true;
            st.max_dist0 = if self.max_dist_fix > 0.0 {
                (self.max_dist_fix * self.max_dist_fix) as f32
            } else {
                (MAXDIST_COEFF * k as f32) * self.file.cog_dist / self.file.photons.len() as f32
            };
            st.max_dist2_limit = st.max_dist0;
        }
        let mut max_dist2 = st.max_dist0;
        let mut q = Query { pos: posf, norm: Some(normf), k, caustic_only, random };
        find_nearest(&self.file.photons, &mut q, &mut max_dist2, &mut st.queue);
        let found = st.queue.tail;
        if self.max_dist_fix <= 0.0 {
            if (found as f32) < k as f32 * GATHER_TOLERANCE {
                if found > SHORT_LOOKUP_THRESHOLD && st.max_dist0 < st.max_dist2_limit {
                    st.max_dist0 *= MAXDIST_INC;
                }
                st.num_lookups = 0;
            } else {
                st.num_lookups = (st.num_lookups + 1) % MAXDIST_COUNT;
                if st.num_lookups == 0 {
                    st.max_dist0 *= MAXDIST_DEC;
                }
            }
        }
        if found < 2 {
            return [0.0; 3];
        }
        if self.min_gather < self.gather {
            return self.bias_compensated(st);
        }
        let sq = &st.queue.nodes;
        // The radius: between the furthest photon (the extra one, not
        // summed) and the further of the next two.
        let r2 = sq[1].dist2.max(sq[2].dist2) as f64;
        let md = max_dist2 as f64;
        let r2 = (0.25 * (md + r2 + 2.0 * (md * r2).sqrt())) as f32;
        let mut irr = [0f32; 3];
        for f in &sq[1..found] {
            let flux = self.file.photons[f.idx as usize].flux();
            for c in 0..3 {
                irr[c] += flux[c];
            }
        }
        let s = 1.0 / (std::f64::consts::PI * std::f64::consts::PI * r2 as f64);
        irr.map(|v| (v as f64 * s) as f32)
    }
}

impl LoadedMap {
    /// The bias-compensated estimate (`biasComp`): estimates from the
    /// nearest 1..min photons make a weighted history (weights n²); a
    /// binary search between min and max then takes more photons while the
    /// larger estimate's deviation from the history's mean is likely noise
    /// (drawn against its Gaussian probability), and the last estimate kept
    /// is the answer.
    fn bias_compensated(&self, st: &mut LookupState) -> [f32; 3] {
        let tail = st.queue.tail;
        let mut near: Vec<super::kdtree::Found> = st.queue.nodes[..tail].to_vec();
        near.sort_by(|a, b| a.dist2.total_cmp(&b.dist2));
        let flux = |i: usize| self.file.photons[near[i - 1].idx as usize].flux();
        // Squared radius between the n-th and (n+1)-th nearest (1-based).
        let radius2 = |n: usize| {
            let (a, b) = (near[n - 1].dist2, near[n].dist2);
            0.25 * (a + b + 2.0 * (a * b).sqrt())
        };
        let num_lo0 = self.min_gather.min(tail - 1);
        let mut num_hi = self.gather.min(tail - 1);
        let mut hist: Vec<([f32; 3], f32)> = Vec::new();
        let mut flux_lo = [0f32; 3];
        let mut total = 0f32;
        for i in 1..=num_lo0 {
            let f = flux(i);
            for c in 0..3 {
                flux_lo[c] += f[c];
            }
            let r = radius2(i);
            let w = (i as f32) * (i as f32);
            hist.push((flux_lo.map(|v| v / r), w));
            total += w;
        }
        let stats = |hist: &[([f32; 3], f32)], total: f32| {
            let (mut avg, mut var) = ([0f32; 3], [0f32; 3]);
            for (irr, w) in hist {
                for c in 0..3 {
                    let r = w * irr[c];
                    avg[c] += r;
                    var[c] += r * irr[c];
                }
            }
            for c in 0..3 {
                avg[c] /= total;
                var[c] = var[c] / total - avg[c] * avg[c];
            }
            (avg, var)
        };
        let (mut avg, mut var) = stats(&hist, total);
        let mut num_lo = num_lo0;
        while num_hi - num_lo > 1 {
            let mid = (num_lo + num_hi) >> 1;
            let mut flux_mid = flux_lo;
            for i in num_lo + 1..=mid {
                let f = flux(i);
                for c in 0..3 {
                    flux_mid[c] += f[c];
                }
            }
            let r = radius2(mid);
            let irr = flux_mid.map(|v| v / r);
            let mut p = [0f32; 3];
            for c in 0..3 {
                let d = avg[c] - irr[c];
                p[c] = (-0.5 * d * d / var[c]).exp();
            }
            if st.rng.next() < ((p[0] + p[1] + p[2]) / 3.0) as f64 {
                let w = (mid as f32) * (mid as f32);
                hist.push((irr, w));
                total += w;
                (avg, var) = stats(&hist, total);
                num_lo = mid;
                flux_lo = flux_mid;
            } else {
                num_hi = mid;
            }
        }
        let last = hist.last().map_or([0.0; 3], |h| h.0);
        let pi2 = (std::f64::consts::PI * std::f64::consts::PI) as f32;
        last.map(|v| v / pi2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pmap::Photon;

    /// A 3×3 grid of equal photons (flux 1 each) on z = 0, as a kd-tree.
    fn grid_map() -> PhotonMapFile {
        let at = |x: f32, y: f32, axis: u8| Photon {
            pos: [x, y, 0.0],
            norm: [0, 0, 127],
            flags: axis,
            flux: [128, 128, 128, 129], // 0.5 + 0.5/256 ≈ 0.502
            primary: 0,
        };
        // Root x = 1 (split x); left subtree x = 0, right x = 2, each split y.
        let photons = vec![
            at(1.0, 1.0, 0),
            at(0.0, 1.0, 1),
            at(2.0, 1.0, 1),
            at(0.0, 0.0, 0),
            at(0.0, 2.0, 0),
            at(2.0, 0.0, 0),
            at(2.0, 2.0, 0),
            at(1.0, 0.0, 0),
            at(1.0, 2.0, 0),
        ];
        PhotonMapFile {
            kind: PmapType::Global,
            command: String::new(),
            avg_flux: [0.5; 3],
            min_pos: [0.0; 3],
            max_pos: [2.0, 2.0, 0.0],
            cog: [1.0, 1.0, 0.0],
            cog_dist: 1.333,
            primaries: vec![],
            photons,
        }
    }

    #[test]
    fn the_estimate_sums_all_but_the_furthest_over_the_mean_radius() {
        let m = LoadedMap::new(grid_map(), "g.pm".into(), 4, 0.0);
        let mut rnd = || 0.5;
        // At the centre: 5 nearest are the centre (0) and four at distance
        // 1; the furthest of them (dist² 1) is the extra one, so 4 are
        // summed and r² = 1.
        let e = m.irradiance([1.0, 1.0, 0.0], [0.0, 0.0, 1.0], false, &mut rnd);
        let flux = Photon { pos: [0.0; 3], norm: [0; 3], flags: 0, flux: [128, 128, 128, 129], primary: 0 }.flux()[0];
        let want = (4.0 * flux) as f64 / (std::f64::consts::PI * std::f64::consts::PI);
        assert!((e[0] as f64 - want).abs() < 1e-6 * want, "{e:?} {want}");
        // Facing away: nothing.
        let e = m.irradiance([1.0, 1.0, 0.0], [0.0, 0.0, -1.0], false, &mut rnd);
        assert_eq!(e, [0.0; 3]);
    }
}
