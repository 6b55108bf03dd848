//! The in-memory irradiance cache shared by all rendering threads
//! (`ambient-file.md` §6.4): an octree over the scene cube whose nodes
//! each hold a list of records, ordered by increasing level then decreasing
//! weight. A record lives in the first node, going down from the root, whose
//! size s has s/2 ≤ aa·rad1.
//!
//! Concurrency: each node's list is an immutable vector behind an
//! `ArcSwap` and a node's children are created once (`OnceLock`), so
//! lookups read without locks or shared-counter writes (an `RwLock` read
//! bumps a counter every thread shares, which stalled two cores on the tree's
//! top nodes), and an insertion copies one list with the record added. A hemisphere is computed outside any lock;
//! two threads may compute values near the same point at the same time, and
//! both records are kept, as with several Radiance processes sharing a file.

use std::sync::{Arc, Mutex, OnceLock};

use arc_swap::ArcSwap;

use crate::ambient::record::AmbientRecord;
use crate::color::bright;
use crate::{Vec3, FTINY};

/// Scale of a node's reach: records in a node may serve points up to one
/// node size outside it (`OCTSCALE`).
pub const OCT_SCALE: f64 = 1.0;

/// The scene-size radius limits set by `-ar` and the cube size (`setambres`).
pub fn radius_limits(resolution: i32, cube_size: f64) -> (f64, f64) {
    let (mut min_r, mut max_r);
    if resolution <= 0 {
        min_r = 0.0;
        max_r = cube_size * 0.2;
    } else {
        min_r = cube_size / resolution as f64;
        max_r = 64.0 * min_r;
        if max_r > cube_size * 0.2 {
            max_r = cube_size * 0.2;
        }
    }
    if min_r <= FTINY {
        min_r = 10.0 * FTINY;
    }
    if max_r <= min_r {
        max_r = 64.0 * min_r;
    }
    (min_r, max_r)
}

#[derive(Default)]
pub(crate) struct Node {
    pub(crate) records: ArcSwap<Vec<AmbientRecord>>,
    pub(crate) kids: OnceLock<Box<[Node; 8]>>,
}

impl Node {
    fn kids_or_make(&self) -> &[Node; 8] {
        self.kids.get_or_init(|| Box::new(std::array::from_fn(|_| Node::default())))
    }
}

/// Running sum of ln(brightness) over stored records, for `-aw`.
#[derive(Clone, Copy, Debug, Default)]
struct LogSum {
    sum: f64,
    count: u32,
}

/// The shared cache.
pub struct AmbientCache {
    /// Scene cube (octree origin and size).
    pub cube_origin: Vec3,
    pub cube_size: f64,
    /// `-aa`.
    pub accuracy: f64,
    /// Radius limits from `-ar` (`minarad`, `maxarad`).
    pub min_radius: f64,
    pub max_radius: f64,
    /// Interpolate with the values only, without the gradient terms.
    pub no_gradients: bool,
    pub(crate) root: Node,
    /// Records computed in this run, in creation order, not yet handed out.
    new_records: Mutex<Vec<AmbientRecord>>,
    /// How many records `new_records` holds, readable without its lock.
    new_count: std::sync::atomic::AtomicUsize,
    log_sum: Mutex<LogSum>,
    count: std::sync::atomic::AtomicUsize,
}

impl AmbientCache {
    pub fn new(cube_origin: Vec3, cube_size: f64, accuracy: f64, resolution: i32, no_gradients: bool) -> AmbientCache {
        let (min_radius, max_radius) = radius_limits(resolution, cube_size);
        AmbientCache {
            cube_origin,
            cube_size,
            accuracy,
            min_radius,
            max_radius,
            no_gradients,
            root: Node::default(),
            new_records: Mutex::new(Vec::new()),
            new_count: Default::default(),
            log_sum: Mutex::new(LogSum::default()),
            count: Default::default(),
        }
    }

    /// Values are stored and interpolated (`-aa` > 0).
    pub fn enabled(&self) -> bool {
        self.accuracy > FTINY
    }

    /// Number of records held.
    pub fn len(&self) -> usize {
        self.count.load(std::sync::atomic::Ordering::Relaxed)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Add a record read from an ambient file: it is used like a computed
    /// one but is not handed out again by [`drain_new`](Self::drain_new).
    /// Records with rad[0] ≤ 1e-6 are refused (Radiance stops on them).
    pub fn add_loaded(&self, rec: AmbientRecord) -> bool {
        if rec.radius[0] <= FTINY {
            return false;
        }
        self.store(rec);
        true
    }

    /// Add a newly computed record (`avsave`).
    pub fn add_new(&self, rec: AmbientRecord) {
        if rec.radius[0] <= FTINY {
            return;
        }
        self.store(rec);
        let mut new = self.new_records.lock().unwrap_or_else(|p| p.into_inner());
        new.push(rec);
        self.new_count.store(new.len(), std::sync::atomic::Ordering::Relaxed);
    }

    /// New records computed and not yet drained.
    pub fn new_count(&self) -> usize {
        self.new_count.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// The records computed since the last call, in creation order, for
    /// appending to an ambient file.
    pub fn drain_new(&self) -> Vec<AmbientRecord> {
        let mut new = self.new_records.lock().unwrap_or_else(|p| p.into_inner());
        self.new_count.store(0, std::sync::atomic::Ordering::Relaxed);
        std::mem::take(&mut *new)
    }

    fn store(&self, rec: AmbientRecord) {
        let b = bright(rec.value);
        if b > FTINY {
            let mut ls = self.log_sum.lock().unwrap_or_else(|p| p.into_inner());
            ls.sum += b.ln();
            ls.count += 1;
        }
        self.insert(rec);
        self.count.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }

    /// Put a record in its tree node (`avinsert`).
    fn insert(&self, rec: AmbientRecord) {
        let mut node = &self.root;
        let mut corner = self.cube_origin;
        let mut s = self.cube_size;
        while s * (OCT_SCALE / 2.0) > rec.radius[1] * self.accuracy {
            let kids = node.kids_or_make();
            s *= 0.5;
            let mut branch = 0;
            for k in 0..3 {
                if rec.pos[k] > corner[k] + s {
                    corner[k] += s;
                    branch |= 1 << k;
                }
            }
            node = &kids[branch];
        }
        // Writers take turns (`rcu` retries if another thread swapped first).
        node.records.rcu(|list| {
            let at = list
                .iter()
                .position(|r| r.level > rec.level || (r.level == rec.level && r.weight <= rec.weight))
                .unwrap_or(list.len());
            let mut new = Vec::with_capacity(list.len() + 1);
            new.extend_from_slice(&list[..at]);
            new.push(rec);
            new.extend_from_slice(&list[at..]);
            Arc::new(new)
        });
    }

    /// ln-brightness sum and count of the stored records (for `-aw`).
    pub fn log_brightness_sum(&self) -> (f64, u32) {
        let ls = *self.log_sum.lock().unwrap_or_else(|p| p.into_inner());
        (ls.sum, ls.count)
    }

    /// Every record held, in tree order (for tests and diagnostics).
    pub fn records(&self) -> Vec<AmbientRecord> {
        fn walk(n: &Node, out: &mut Vec<AmbientRecord>) {
            out.extend(n.records.load().iter().copied());
            if let Some(k) = n.kids.get() {
                k.iter().for_each(|c| walk(c, out));
            }
        }
        let mut out = Vec::new();
        walk(&self.root, &mut out);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Color;

    fn rec(pos: Vec3, level: u8, weight: f64, r: f64) -> AmbientRecord {
        AmbientRecord {
            pos,
            normal: Vec3::Z,
            u: Vec3::X,
            level,
            weight,
            radius: [r, r],
            pos_gradient: [0.0; 2],
            dir_gradient: [0.0; 2],
            corral: 0,
            value: Color::splat(0.1),
        }
    }

    #[test]
    fn radius_limits_follow_setambres() {
        let (a, b) = radius_limits(32, 4.00002);
        assert!((a - 0.125000625).abs() < 1e-12 && (b - 0.800004).abs() < 1e-9);
        let (a, b) = radius_limits(0, 10.0);
        assert!((a - 1e-5).abs() < 1e-18 && b == 2.0);
        let (a, b) = radius_limits(256, 1.0);
        assert!((a - 1.0 / 256.0).abs() < 1e-15 && (b - 0.2).abs() < 1e-15);
    }

    #[test]
    fn records_go_to_the_node_their_radius_fits_and_lists_are_ordered() {
        let c = AmbientCache::new(Vec3::ZERO, 8.0, 0.5, 64, false);
        c.add_new(rec(Vec3::splat(1.0), 1, 0.5, 1.0)); // s/2 ≤ 0.5 → s = 1
        c.add_new(rec(Vec3::splat(1.0), 0, 1.0, 1.0));
        c.add_new(rec(Vec3::splat(1.0), 0, 0.8, 1.0));
        c.add_new(rec(Vec3::splat(7.0), 0, 1.0, 100.0)); // stays at the root
        assert_eq!(c.len(), 4);
        assert_eq!(c.root.records.load().len(), 1);
        let mut node = &c.root;
        for _ in 0..3 {
            node = &node.kids.get().unwrap()[0];
        }
        let list = node.records.load();
        let order: Vec<_> = list.iter().map(|r| (r.level, r.weight)).collect();
        assert_eq!(order, vec![(0, 1.0), (0, 0.8), (1, 0.5)]);
        assert_eq!(c.drain_new().len(), 4);
        assert!(c.drain_new().is_empty());
    }

    #[test]
    fn loaded_records_are_used_but_not_handed_out() {
        let c = AmbientCache::new(Vec3::ZERO, 8.0, 0.1, 64, false);
        assert!(c.add_loaded(rec(Vec3::ONE, 0, 1.0, 0.5)));
        assert!(!c.add_loaded(rec(Vec3::ONE, 0, 1.0, 0.0)));
        assert_eq!(c.len(), 1);
        assert!(c.drain_new().is_empty());
        let (s, n) = c.log_brightness_sum();
        assert_eq!(n, 1);
        assert!((s - 0.1f64.ln()).abs() < 1e-12);
    }

    #[test]
    fn concurrent_inserts_keep_every_record() {
        let c = AmbientCache::new(Vec3::ZERO, 8.0, 0.1, 64, false);
        std::thread::scope(|sc| {
            for t in 0..4 {
                let c = &c;
                sc.spawn(move || {
                    for i in 0..250 {
                        let p = Vec3::new((i % 16) as f64 * 0.5, (t * 2) as f64, (i / 16) as f64 * 0.5);
                        c.add_new(rec(p, 0, 1.0, 0.3));
                    }
                });
            }
        });
        assert_eq!(c.len(), 1000);
        assert_eq!(c.records().len(), 1000);
        assert_eq!(c.drain_new().len(), 1000);
    }
}
