//! Making a photon map from stored photons (pmapdata.c `buildPhotonMap`,
//! pmapkdt.c `kdT_BuildPhotonMap`): scale each photon's flux, gather the
//! statistics the file's header holds (mean flux, bounds, centre of
//! gravity, mean squared distance to it) and balance the photons into a
//! kd-tree laid out as a heap, splitting each subtree at the median of its
//! widest axis so that only the last level is partly filled, from the left.

use super::file::PhotonMapFile;
use super::{Photon, PmapType};
use crate::io::picture::rgbe_f32;

/// Radiance's "huge" starting bounds (`FHUGE`).
const FHUGE: f32 = 1e10;

/// Build the map of `kind` from `photons`, multiplying each flux by `scale`
/// when given; `command` is the header's command line.
pub fn build_map(kind: PmapType, command: String, mut photons: Vec<Photon>, scale: Option<f64>) -> PhotonMapFile {
    let mut min_pos = [FHUGE; 3];
    let mut max_pos = [-FHUGE; 3];
    let mut cog = [0f64; 3];
    let mut avg = [0f64; 3];
    for p in &mut photons {
        for i in 0..3 {
            // Radiance updates the maximum only when the minimum did not move.
            if p.pos[i] < min_pos[i] {
                min_pos[i] = p.pos[i];
            } else if p.pos[i] > max_pos[i] {
                max_pos[i] = p.pos[i];
            }
            cog[i] += p.pos[i] as f64;
        }
        let mut flux = p.flux();
        if let Some(s) = scale {
            flux = flux.map(|f| (f as f64 * s) as f32);
            p.flux = rgbe_f32(flux);
        }
        for i in 0..3 {
            avg[i] += flux[i] as f64;
        }
    }
    let n = photons.len().max(1) as f64;
    let avg_flux = avg.map(|a| (a / n) as f32);
    let cog = cog.map(|c| c / n);
    let cog_dist = photons
        .iter()
        .map(|p| (0..3).map(|i| (p.pos[i] as f64 - cog[i]).powi(2)).sum::<f64>())
        .sum::<f64>()
        / n;
    let photons = balance(photons, min_pos, max_pos);
    PhotonMapFile {
        kind,
        command,
        avg_flux,
        min_pos,
        max_pos,
        cog,
        cog_dist: cog_dist as f32,
        primaries: Vec::new(),
        photons,
    }
}

/// Order along axis `d`, ties broken by the following axes in turn.
fn key_cmp(a: &Photon, b: &Photon, d: usize) -> std::cmp::Ordering {
    for k in 0..3 {
        let i = (d + k) % 3;
        match a.pos[i].total_cmp(&b.pos[i]) {
            std::cmp::Ordering::Equal => continue,
            o => return o,
        }
    }
    std::cmp::Ordering::Equal
}

/// The kd-tree in heap order (node n at index n − 1, children 2n, 2n + 1).
pub fn balance(mut photons: Vec<Photon>, min: [f32; 3], max: [f32; 3]) -> Vec<Photon> {
    let mut out = photons.clone();
    if !photons.is_empty() {
        build(&mut photons, &mut out, 1, min, max);
    }
    out
}

fn build(work: &mut [Photon], out: &mut [Photon], root: usize, min: [f32; 3], max: [f32; 3]) {
    let spread = [max[0] - min[0], max[1] - min[1], max[2] - min[2]];
    let dim = if spread[0] > spread[1] {
        if spread[0] > spread[2] { 0 } else { 2 }
    } else if spread[1] > spread[2] {
        1
    } else {
        2
    };
    let n = work.len();
    let median = if n == 1 {
        0
    } else {
        let n2 = 1usize << (usize::BITS - 1 - n.leading_zeros());
        if n - n2 > (n2 >> 1) - 1 { n2 - 1 } else { n - (n2 >> 1) }
    };
    if n > 1 {
        work.select_nth_unstable_by(median, |a, b| key_cmp(a, b, dim));
    }
    let mut node = work[median];
    node.flags = (node.flags & !3) | dim as u8;
    out[root - 1] = node;
    let (mut max_left, mut min_right) = (max, min);
    max_left[dim] = node.pos[dim];
    min_right[dim] = node.pos[dim];
    let (left, rest) = work.split_at_mut(median);
    let right = &mut rest[1..];
    if !left.is_empty() {
        build(left, out, root << 1, min, max_left);
    }
    if !right.is_empty() {
        build(right, out, (root << 1) + 1, min_right, max);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pmap::kdtree::{find_nearest, Query, SearchQueue};

    fn photons(n: usize) -> Vec<Photon> {
        let mut r = crate::pmap::random::Rand48::seeded([1, 2, 3], 7);
        (0..n)
            .map(|_| Photon {
                pos: [r.next() as f32 * 4.0, r.next() as f32 * 2.0, r.next() as f32],
                norm: [0, 0, 127],
                flags: 0,
                flux: [128, 128, 128, 129],
                primary: 0,
            })
            .collect()
    }

    #[test]
    fn every_size_balances_into_a_searchable_tree() {
        for n in [1, 2, 3, 4, 5, 7, 8, 9, 100, 257] {
            let m = build_map(PmapType::Global, String::new(), photons(n), Some(2.0));
            assert_eq!(m.photons.len(), n);
            // Each node splits its subtree on its axis.
            fn check(t: &[Photon], node: usize, lo: [f32; 3], hi: [f32; 3]) {
                if node > t.len() {
                    return;
                }
                let p = &t[node - 1];
                for i in 0..3 {
                    assert!(p.pos[i] >= lo[i] && p.pos[i] <= hi[i]);
                }
                let a = p.axis();
                let (mut hl, mut lr) = (hi, lo);
                hl[a] = p.pos[a];
                lr[a] = p.pos[a];
                check(t, node * 2, lo, hl);
                check(t, node * 2 + 1, lr, hi);
            }
            check(&m.photons, 1, [-1e9; 3], [1e9; 3]);
            // Lookups find what a brute-force search finds.
            let mut rnd = || 0.5;
            let at = [1.3f32, 0.7, 0.4];
            let k = 5.min(n);
            let mut q = Query { pos: at, norm: Some([0.0, 0.0, 1.0]), k, caustic_only: false, random: &mut rnd };
            let mut sq = SearchQueue::new(k);
            let mut md = 1e9;
            find_nearest(&m.photons, &mut q, &mut md, &mut sq);
            let mut got: Vec<f32> = sq.nodes[..sq.tail].iter().map(|f| f.dist2).collect();
            got.sort_by(f32::total_cmp);
            let d2 = |p: &Photon| (0..3).map(|i| (p.pos[i] - at[i]) * (p.pos[i] - at[i])).sum::<f32>();
            let mut want: Vec<f32> = m.photons.iter().map(d2).collect();
            want.sort_by(f32::total_cmp);
            want.truncate(k);
            assert_eq!(got.len(), want.len());
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() <= 1e-6 * w.max(1e-6), "{n}: {got:?} {want:?}");
            }
            assert!((m.avg_flux[0] - 2.0 * photons(1)[0].flux()[0]).abs() < 1e-3);
        }
    }

    #[test]
    fn a_real_maps_photons_rebalance_into_real_mkpmaps_tree() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/pmap/global.pm");
        let bytes = std::fs::read(path).unwrap();
        let real = crate::pmap::file::parse_photon_map(&bytes, "global.pm").unwrap();
        let mut mine = build_map(real.kind, real.command.clone(), real.photons.clone(), None);
        // Statistics over the same photons agree (their order differs).
        assert_eq!(mine.min_pos, real.min_pos);
        for i in 0..3 {
            assert!((mine.cog[i] - real.cog[i]).abs() < 1e-6 * real.cog[i].abs().max(1.0));
        }
        assert!((mine.cog_dist - real.cog_dist).abs() < 1e-5 * real.cog_dist);
        // The same tree: node for node (positions and axes).
        let same = mine.photons.iter().zip(&real.photons).filter(|(a, b)| a.pos == b.pos && a.axis() == b.axis()).count();
        mine.photons.clear();
        assert_eq!(same, real.photons.len(), "{same} of {} nodes as real's", real.photons.len());
    }
}
