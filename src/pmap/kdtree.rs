//! Photons in a balanced kd-tree held as an implicit heap (pmapkdt.c):
//! node n (1-based) has children 2n and 2n+1, and each node's flags name
//! the axis it splits. Lookups find the k nearest photons whose normal
//! faces the query's (`kdT_FindPhotons`) or the single nearest
//! (`kdT_Find1Photon`), visiting nodes and filling the search queue in
//! Radiance's order, so a density estimate sums the same photons in the
//! same order as real rtrace.

use super::Photon;

/// Photons whose normal is within this of perpendicular to the query's may
/// be rejected (`PMAP_NORM_TOL`; photon normals are coded ×127).
pub const NORM_TOLERANCE: f64 = 0.02;

/// One found photon: its index in the tree and squared distance.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Found {
    pub idx: u32,
    pub dist2: f32,
}

/// The k-nearest search queue: a max-heap on distance (the furthest found
/// photon first) of at most `len` entries, `tail` of them in use. Its
/// buffer is kept between lookups, as Radiance's is: a density estimate
/// reads the second and third entries even when only two were found.
#[derive(Clone, Debug, Default)]
pub struct SearchQueue {
    pub nodes: Vec<Found>,
    pub tail: usize,
}

impl SearchQueue {
    pub fn new(len: usize) -> SearchQueue {
        SearchQueue { nodes: vec![Found::default(); len.max(3)], tail: 0 }
    }

    fn len(&self, k: usize) -> usize {
        k.min(self.nodes.len())
    }
}

/// A query: position, facing normal (None for volume photons) and which
/// photons may be taken.
pub struct Query<'q> {
    pub pos: [f32; 3],
    pub norm: Option<[f32; 3]>,
    /// Entries the queue may hold (Radiance's `squeue.len`).
    pub k: usize,
    /// Only caustic photons (caustic lookups in contribution maps).
    pub caustic_only: bool,
    /// Uniform random numbers in [0, 1) for the normal test's tolerance.
    pub random: &'q mut dyn FnMut() -> f64,
}

/// Does photon `p` face the query normal (with Radiance's random tolerance)?
#[inline]
fn faces(norm: &[f32; 3], p: &Photon, random: &mut dyn FnMut() -> f64) -> bool {
    let d = norm[0] * p.norm[0] as f32 + norm[1] * p.norm[1] as f32 + norm[2] * p.norm[2] as f32;
    d as f64 > NORM_TOLERANCE * 127.0 * random()
}

#[inline]
fn dist2(a: &[f32; 3], b: &[f32; 3]) -> f32 {
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
}

/// Visit the nodes whose subtree may hold a photon within `max_dist2` of
/// `pos`, as Radiance does: the nearer child's subtree first, the other if
/// its splitting plane is within the (current) radius, then the node.
fn walk(photons: &[Photon], pos: &[f32; 3], max_dist2: &mut f32, node: usize, visit: &mut dyn FnMut(usize, &mut f32)) {
    let n = photons.len();
    let p = &photons[node - 1];
    let axis = p.axis();
    let d = pos[axis] - p.pos[axis];
    let d2 = d * d;
    let (left, right) = (node << 1, (node << 1) + 1);
    if d < 0.0 {
        if left <= n {
            walk(photons, pos, max_dist2, left, visit);
        }
        if d2 < *max_dist2 && left < n {
            walk(photons, pos, max_dist2, right, visit);
        }
    } else {
        if left < n {
            walk(photons, pos, max_dist2, right, visit);
        }
        if d2 < *max_dist2 && left <= n {
            walk(photons, pos, max_dist2, left, visit);
        }
    }
    visit(node - 1, max_dist2);
}

/// Find up to `q.k` nearest photons within `max_dist2` (squared; lowered
/// as the queue fills) into `queue` (`kdT_FindNearest` from the root).
pub fn find_nearest(photons: &[Photon], q: &mut Query, max_dist2: &mut f32, sq: &mut SearchQueue) {
    sq.tail = 0;
    if photons.is_empty() {
        return;
    }
    let pos = q.pos;
    walk(photons, &pos, max_dist2, 1, &mut |i, max_dist2| {
        let p = &photons[i];
        if let Some(norm) = &q.norm {
            if !faces(norm, p, q.random) {
                return;
            }
        }
        if q.caustic_only && !p.caustic() {
            return;
        }
        let d2 = dist2(&q.pos, &p.pos);
        if d2 >= *max_dist2 {
            return;
        }
        let size = sq.len(q.k);
        let found = Found { idx: i as u32, dist2: d2 };
        let heap = &mut sq.nodes;
        if sq.tail < size {
            // Not full: append and sift up.
            sq.tail += 1;
            let mut i = sq.tail;
            while i > 1 && heap[(i >> 1) - 1].dist2 <= d2 {
                heap[i - 1] = heap[(i >> 1) - 1];
                i >>= 1;
            }
            heap[i - 1] = found;
            if sq.tail >= size {
                *max_dist2 = heap[0].dist2;
            }
        } else {
            // Full: replace the furthest and sift down.
            let mut i = 1;
            while i <= size >> 1 {
                let mut j = i << 1;
                if j < size && heap[j - 1].dist2 < heap[j].dist2 {
                    j += 1;
                }
                if d2 >= heap[j - 1].dist2 {
                    break;
                }
                heap[i - 1] = heap[j - 1];
                i = j;
            }
            heap[i - 1] = found;
            *max_dist2 = heap[0].dist2;
        }
    });
}

/// The single nearest photon facing the query within `max_dist2`
/// (`kdT_Find1Nearest`), or None.
pub fn find_one(photons: &[Photon], q: &mut Query, max_dist2: &mut f32) -> Option<usize> {
    let mut best = None;
    if photons.is_empty() {
        return best;
    }
    let pos = q.pos;
    walk(photons, &pos, max_dist2, 1, &mut |i, max_dist2| {
        let p = &photons[i];
        let d2 = dist2(&q.pos, &p.pos);
        if d2 < *max_dist2 && q.norm.as_ref().is_none_or(|norm| faces(norm, p, q.random)) {
            *max_dist2 = d2;
            best = Some(i);
        }
    });
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn photon(x: f32, y: f32, axis: u8) -> Photon {
        Photon { pos: [x, y, 0.0], norm: [0, 0, 127], flags: axis, flux: [128, 128, 128, 129], primary: 0 }
    }

    /// A 7-photon tree on a line (x = 0..6), split on x everywhere.
    fn line() -> Vec<Photon> {
        [3.0, 1.0, 5.0, 0.0, 2.0, 4.0, 6.0].iter().map(|&x| photon(x, 0.0, 0)).collect()
    }

    fn brute(photons: &[Photon], at: [f32; 3], k: usize) -> Vec<f32> {
        let mut d: Vec<f32> = photons.iter().map(|p| dist2(&at, &p.pos)).collect();
        d.sort_by(f32::total_cmp);
        d.truncate(k);
        d
    }

    #[test]
    fn k_nearest_are_the_closest_with_the_furthest_first() {
        let photons = line();
        let mut rnd = || 0.5;
        let mut q = Query { pos: [2.2, 0.0, 0.0], norm: Some([0.0, 0.0, 1.0]), k: 3, caustic_only: false, random: &mut rnd };
        let mut sq = SearchQueue::new(3);
        let mut md = 100.0;
        find_nearest(&photons, &mut q, &mut md, &mut sq);
        assert_eq!(sq.tail, 3);
        let mut got: Vec<f32> = sq.nodes[..3].iter().map(|f| f.dist2).collect();
        assert_eq!(got[0], md);
        assert!(got[0] >= got[1] && got[0] >= got[2]);
        got.sort_by(f32::total_cmp);
        assert_eq!(got, brute(&photons, [2.2, 0.0, 0.0], 3));
    }

    #[test]
    fn photons_facing_away_or_too_far_are_not_found() {
        let mut photons = line();
        photons[4].norm = [0, 0, -127]; // x = 2 faces away
        let mut rnd = || 0.5;
        let mut q = Query { pos: [2.0, 0.0, 0.0], norm: Some([0.0, 0.0, 1.0]), k: 5, caustic_only: false, random: &mut rnd };
        let mut sq = SearchQueue::new(5);
        let mut md = 1.5; // within 1.22: x = 1 and 3 only
        find_nearest(&photons, &mut q, &mut md, &mut sq);
        assert_eq!(sq.tail, 2);
        let one = find_one(&photons, &mut q, &mut 100.0).unwrap();
        assert!(photons[one].pos[0] == 1.0 || photons[one].pos[0] == 3.0);
    }
}
