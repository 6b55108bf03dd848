//! Direct lighting: sample every source, sort the potential contributions,
//! and test shadows until what is left cannot matter (`scene-language.md`
//! §3.11; Radiance's source.c `direct`).

use crate::color::{bright, mean};
use crate::light::{source_samples, Cell, HitStats, SourceFlags, SourceSample};
use crate::render::ray::{rtype, Ray, Target};
use crate::render::scene::RenderScene;
use crate::render::shadow_cache::{blocked_by, reliable_blocker, NO_BLOCKER};
use crate::render::trace::{DirectCoefficient, Hit, Tracer};
use crate::{Color, FTINY};

/// Test at least this many shadows (MINSHADCNT).
const MIN_SHADOW_TESTS: usize = 2;

/// One potential contribution (source.c's CONTRIB and CNTPTR).
#[derive(Clone, Copy, Debug)]
struct Contribution {
    source: usize,
    /// Its place in the list of samples (`srccnt`), for the shadow cache's
    /// neighbour test.
    sample: usize,
    dir: crate::Vec3,
    coef: Color,
    value: Color,
    /// Photopic brightness of `value`; after sorting, the sum of it and all
    /// smaller ones. Single precision, as Radiance's `CNTPTR.brt`, so the
    /// order of near ties and the threshold test come out as its do.
    brightness: f32,
    /// Distance to the source surface along `dir` (FHUGE for distant ones).
    distance: f64,
    /// Its shadow-cache slot, when its source is undivided and cached.
    slot: Option<usize>,
}

/// One recursion depth's buffers of direct lighting: the samples, each
/// sample's shadow-cache slot and cached blocker, the contributions.
#[derive(Default)]
struct Level {
    samples: Vec<SourceSample>,
    contribs: Vec<Contribution>,
    cached: Vec<Option<(usize, u32)>>,
}

/// A thread's buffers reused across rays: direct lighting's, one level per
/// recursion depth so a reflected ray's direct() does not clobber its
/// parent's, and the pattern evaluator's state.
#[derive(Default)]
pub struct DirectBuffers {
    levels: Vec<Level>,
    depth: usize,
    /// The scene (`RenderScene::id`) the statistics and shadow cache are
    /// for; 0 before the first.
    scene: u64,
    /// This thread's shadow-test statistics, one per source.
    stats: Vec<HitStats>,
    /// This thread's aiming statistics, one per source (`sa.success`).
    aims: Vec<i64>,
    /// This thread's shadow cache: the blockers cast at setup, then those
    /// its own shadow tests found (a thread is one of rtrace -n's
    /// processes, each of which has its own copy of the cache).
    blockers: Vec<u32>,
    /// Scratch for source partitions.
    cells: Vec<Cell>,
    /// The function evaluator's state between rays.
    pub(crate) eval_state: crate::cal::EvalState,
    /// Scratch for sorting contributions.
    order: Vec<u64>,
    sorted: Vec<Contribution>,
    /// round(n^dc) for small n, and the `-dc` it was made for.
    checks: Vec<usize>,
    checks_for: f64,
}

impl DirectBuffers {
    /// How many of `n` sorted contributions to test at least before the
    /// threshold may stop the tests: round(n^dc) (`-dc`), from a table.
    fn shadow_checks(&mut self, n: usize, certainty: f64) -> usize {
        let count = |k: usize| ((k as f64).powf(certainty) + 0.5) as usize;
        if self.checks_for != certainty {
            self.checks = (0..256).map(count).collect();
            self.checks_for = certainty;
        }
        self.checks.get(n).copied().unwrap_or_else(|| count(n))
    }

    /// Start this thread's statistics and shadow cache for `rs` (once per
    /// thread and scene).
    fn start(&mut self, rs: &RenderScene) {
        if self.scene == rs.id {
            return;
        }
        self.scene = rs.id;
        self.stats = vec![HitStats::new(); rs.sources.len()];
        self.aims = rs.sources.iter().map(|s| s.aim_stats.start()).collect();
        self.blockers = rs.shadow_cache().initial().to_vec();
    }

    /// Sort `contribs` brightest first, keeping the order of ties (a stable
    /// sort by [`f32::total_cmp`], descending), by sorting 8-byte keys.
    fn sort_brightest_first(&mut self, contribs: &mut Vec<Contribution>) {
        // f32's total order as an unsigned key, then reversed.
        let key = |b: f32| {
            let bits = b.to_bits();
            !(if bits >> 31 == 1 { !bits } else { bits | 1 << 31 })
        };
        self.order.clear();
        self.order.extend(contribs.iter().enumerate().map(|(i, c)| u64::from(key(c.brightness)) << 32 | i as u64));
        self.order.sort_unstable();
        self.sorted.clear();
        self.sorted.extend(self.order.iter().map(|&k| contribs[k as u32 as usize]));
        std::mem::swap(contribs, &mut self.sorted);
    }

    /// Each sample's shadow-cache slot and the blocker cached there, in
    /// `cached`: the slots, then the blockers in a loop of their own, with
    /// nothing but the loads, so that the loads of the cache's scattered
    /// cells overlap.
    fn look_up_blockers(&self, rs: &RenderScene, samples: &[SourceSample], org: crate::Vec3, cached: &mut Vec<Option<(usize, u32)>>) {
        let cache = rs.shadow_cache();
        cached.clear();
        cached.extend(samples.iter().map(|s| {
            let slot = if s.whole { cache.slot(s.source, org, s.dir) } else { None };
            slot.map(|k| (k, NO_BLOCKER))
        }));
        for (k, b) in cached.iter_mut().flatten() {
            *b = self.blockers[*k];
        }
    }
}

/// Would a blocked shadow test of sample `i` be cached? Only when it is
/// its source's only contribution, judged as source.c judges it: neither
/// neighbour in the sample list is of the same source, where a sample at
/// or past place `ncnts − 1` (the number of contributions, not of samples)
/// counts as having no right neighbour.
fn alone(samples: &[SourceSample], i: usize, ncnts: usize) -> bool {
    let s = samples[i].source;
    (i == 0 || samples[i - 1].source != s) && (i + 1 >= ncnts || samples[i + 1].source != s)
}

impl Tracer<'_> {
    /// Add the direct contribution of all light sources to `r`, weighting
    /// each sample by the material's coefficient function.
    pub fn direct(&mut self, r: &mut Ray, material: &dyn DirectCoefficient) {
        if let Some(m) = &self.rs.photon_maps.direct {
            // A direct photon map replaces the calculation: the material's
            // coefficient toward its normal over the hemisphere, times the
            // photons' irradiance (source.c `multDirectPmap`). As in
            // Radiance, this replaces what the ray had gathered so far.
            let coef = material.coefficient(r.normal, std::f64::consts::PI);
            let (p, n) = (r.point, r.normal);
            let mut random = || self.uniform();
            let e = m.irradiance([p.x, p.y, p.z], [n.x, n.y, n.z], false, &mut random);
            r.value = coef * crate::Color::new(e[0] as f64, e[1] as f64, e[2] as f64);
            return;
        }
        let depth = self.buffers.depth;
        if self.buffers.levels.len() <= depth {
            self.buffers.levels.push(Default::default());
        }
        let mut level = std::mem::take(&mut self.buffers.levels[depth]);
        self.buffers.depth += 1;
        self.direct_with(r, material, &mut level);
        self.buffers.depth -= 1;
        self.buffers.levels[depth] = level;
    }

    fn direct_with(&mut self, r: &mut Ray, material: &dyn DirectCoefficient, level: &mut Level) {
        let Level { samples, contribs, cached } = level;
        let rs = self.rs;
        if rs.sources.is_empty() {
            return;
        }
        {
            let mut cells = std::mem::take(&mut self.buffers.cells);
            let mut rand = || self.uniform();
            source_samples(&rs.sources, r.point, r.weight, &rs.options, &mut rand, &mut cells, samples);
            self.buffers.cells = cells;
        }
        contribs.clear();
        self.buffers.start(rs);
        let cache = rs.shadow_cache();
        self.buffers.look_up_blockers(rs, samples, r.point, cached);
        // Every shadow ray of this point starts as the same spawned ray, so
        // it is made once per type and copied.
        let reflected = r.spawn(rtype::RSHADOW, None);
        // 1. Potential contributions, unoccluded. A sample of an undivided
        // source whose cached blocker is in the way is dropped before its
        // value is computed, and counts as a test that found no source.
        for (i, s) in samples.iter().enumerate() {
            let slot = cached[i].map(|(k, _)| k);
            if cached[i].is_some_and(|(_, b)| b != NO_BLOCKER && blocked_by(rs, s.source, b, r.point, s.dir, s.inside)) {
                self.buffers.stats[s.source].record_test();
                continue;
            }
            let coef = material.coefficient(s.dir, s.omega);
            if crate::color::max_channel(coef) as f32 <= 0.0 {
                continue;
            }
            let Some(base) = reflected.as_ref() else { return };
            let (value, distance) = match self.plain_source_value(base, s) {
                Some(found) => found,
                None => {
                    let mut sr = base.clone();
                    sr.aim(s.dir);
                    sr.source = Some(s.source);
                    sr.coef = coef;
                    self.source_value(&mut sr);
                    (sr.value, sr.t)
                }
            };
            let value = value * coef;
            let b = bright(value) as f32;
            if b <= 0.0 {
                continue;
            }
            contribs.push(Contribution {
                source: s.source,
                sample: i,
                dir: s.dir,
                coef,
                value,
                brightness: b,
                distance,
                slot,
            });
        }
        if contribs.is_empty() {
            return;
        }
        // 2. Brightest first, then suffix sums.
        self.buffers.sort_brightest_first(contribs);
        for k in (1..contribs.len()).rev() {
            contribs[k - 1].brightness += contribs[k].brightness;
        }
        let ncnts = contribs.len();
        let nshadcheck = self.buffers.shadow_checks(ncnts, rs.options.direct_certainty);
        let threshold = rs.options.direct_threshold / r.weight;
        let mut transmitted = None;
        // 3. Shadow tests while the rest could still matter.
        let mut nhits = 0usize;
        let mut hwt = 0.0;
        let mut sn = 0;
        while sn < ncnts {
            let rest = if sn + nshadcheck >= ncnts {
                contribs[sn].brightness
            } else {
                contribs[sn].brightness - contribs[sn + nshadcheck].brightness
            };
            if sn >= MIN_SHADOW_TESTS && f64::from(rest) < threshold * bright(r.value) {
                break;
            }
            let c = contribs[sn];
            self.buffers.stats[c.source].record_test();
            let spawned = if r.through(c.dir) {
                transmitted.get_or_insert_with(|| r.spawn(rtype::TSHADOW, None)).clone()
            } else {
                reflected.clone()
            };
            if let Some(mut sr) = spawned {
                sr.aim(c.dir);
                sr.source = Some(c.source);
                sr.coef = c.coef;
                let src = &rs.sources[c.source];
                // With -oT every source is followed, so its shadow rays are traced.
                let follow = src.flags.contains(SourceFlags::FOLLOW) || self.follow_sources;
                // Without refracting surfaces a shadow ray goes straight, so
                // any certain blocker before the source ends the test...
                let early = !rs.has_refractors && self.trace_log.is_none();
                // ... unless what blocks it may be cached: then the nearest
                // surface is the one to know.
                let slot = match alone(samples, c.sample, ncnts) {
                    false => None,
                    true if samples[c.sample].whole => c.slot,
                    true => cache.slot(c.source, sr.org, sr.dir),
                };
                // Either way the nearest surface is no farther than the
                // source, met at `c.distance` from the same origin: the
                // search is cut there.
                let found = self.local_hit_or_blocked(&mut sr, Some((src.obj, c.distance)), early && slot.is_none());
                if let Hit::Blocked(_) = found {
                    hwt += self.buffers.stats[c.source].hit_ratio();
                    sn += 1;
                    continue;
                }
                let hit_other = found == Hit::Surface && (sr.target != Target::Surface(src.obj) || follow);
                let mut value = c.value;
                if !hit_other && follow && self.trace_log.is_some() && src.flags.contains(SourceFlags::DISTANT) {
                    // A distant source reached: trace its shadow ray too.
                    if self.source_hit(&mut sr) {
                        let m = sr.target.object().and_then(|o| rs.scene.objects[o].modifier);
                        if self.rayshade(&mut sr, m) {
                            let rec = self.record_of(&sr);
                            if let Some(log) = self.trace_log.as_mut() {
                                log.push(rec);
                            }
                        }
                    }
                }
                if hit_other {
                    self.raycont(&mut sr);
                    if self.trace_log.is_some() {
                        let rec = self.record_of(&sr);
                        if let Some(log) = self.trace_log.as_mut() {
                            log.push(rec);
                        }
                    }
                    if mean(sr.value) <= FTINY {
                        // Blocked: the first surface hit is cached if it
                        // is a reliable blocker (`srcblocker`).
                        if let (Some(slot), Target::Surface(o)) = (slot, sr.target)
                            && reliable_blocker(rs, src, o)
                        {
                            self.buffers.blockers[slot] = o as u32;
                        }
                        hwt += self.buffers.stats[c.source].hit_ratio();
                        sn += 1;
                        continue;
                    }
                    crate::render::trace::participate(&mut sr);
                    value = sr.value * sr.coef;
                }
                r.value += value;
                nhits += 1;
                self.buffers.stats[c.source].record_hit();
            }
            hwt += self.buffers.stats[c.source].hit_ratio();
            sn += 1;
        }
        // 4. The untested rest, scaled by the sources' hit rates.
        let hwt = if hwt > FTINY { nhits as f64 / hwt } else { 0.5 };
        for c in &contribs[sn..] {
            let prob = hwt * self.buffers.stats[c.source].hit_ratio();
            r.value += if prob < 1.0 { c.value * prob } else { c.value };
        }
    }

    /// [`source_value`](Self::source_value) without making the ray, where
    /// that is only the colour of a light or glow seen from the front: a
    /// local source with a plain emitter and no medium on the way. Gives
    /// (value, distance), or None when the full path is needed.
    fn plain_source_value(&self, base: &Ray, sample: &SourceSample) -> Option<(crate::Color, f64)> {
        let rs = self.rs;
        let (s, dir) = (sample.source, sample.dir);
        let src = &rs.sources[s];
        if rs.plain_emitters[s].is_none()
            || src.flags.contains(SourceFlags::DISTANT)
            || crate::color::max_channel(base.extinction) > 0.0
        {
            return None;
        }
        let far = crate::render::record::FHUGE;
        // A sample certainly inside its polygon hits it where the ray meets
        // the plane: the inside test would only say yes.
        if let (true, Some((normal, offset))) = (sample.inside, rs.source_planes[s]) {
            let Some(t) = crate::geometry::polygon::plane_distance(normal, offset, base.org, dir, far) else {
                return Some((crate::Color::ZERO, far));
            };
            return rs.plain_emission(s, -dir.dot(normal)).map(|color| (color, t));
        }
        let shape = rs.bvh.shape(src.obj)?;
        let Some(t) = shape.intersect(base.org, dir, far) else {
            return Some((crate::Color::ZERO, far));
        };
        let rod = -dir.dot(shape.normal_at(base.org + dir * t));
        rs.plain_emission(s, rod).map(|color| (color, t))
    }

    /// Intersect surface `obj` alone, setting the ray's hit (the object
    /// functions Radiance calls on a source's surface).
    pub(crate) fn meet_alone(&self, sr: &mut Ray, obj: crate::scene::ObjIndex) -> bool {
        let Some(shape) = self.rs.bvh.shape(obj) else { return false };
        let Some(t) = shape.intersect(sr.org, sr.dir, crate::render::record::FHUGE) else { return false };
        sr.target = Target::Surface(obj);
        sr.t = t;
        sr.point = sr.org + sr.dir * t;
        sr.normal = shape.normal_at(sr.point);
        sr.rod = -sr.dir.dot(sr.normal);
        true
    }

    /// The value a shadow ray would bring from its source if nothing were in
    /// the way (`srcvalue`): intersect the source alone and shade it.
    pub(crate) fn source_value(&mut self, sr: &mut Ray) {
        let rs = self.rs;
        let Some(s) = sr.source else { return };
        let src = &rs.sources[s];
        if src.virtual_of.is_some() {
            // Meet the relay alone; its material relays the ray on toward
            // the source imaged, also as a source value (`eval_source`).
            if !self.meet_alone(sr, src.obj) {
                return;
            }
            sr.eval_source = true;
            let m = rs.scene.objects[src.obj].modifier;
            self.rayshade(sr, m);
            sr.eval_source = false;
            crate::render::trace::participate(sr);
            return;
        }
        let hit = if src.flags.contains(SourceFlags::DISTANT) { self.source_hit(sr) } else { self.meet_alone(sr, src.obj) };
        self.buffers.start(rs);
        if src.aim_stats.record(&mut self.buffers.aims[s], hit) {
            crate::error::warning(format!("aiming failure for light source \"{}\"", rs.scene.objects[src.obj].name));
        }
        if !hit {
            return;
        }
        match rs.plain_emission(s, sr.rod) {
            // What rayshade gives for a light or glow seen from the front.
            Some(color) => {
                sr.unmirrored_length = sr.t;
                sr.value = color * sr.pcol;
            }
            _ => {
                let m = rs.scene.objects[src.obj].modifier;
                self.rayshade(sr, m);
            }
        }
        crate::render::trace::participate(sr);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn of(sources: &[usize]) -> Vec<SourceSample> {
        sources
            .iter()
            .map(|&source| SourceSample { source, dir: crate::Vec3::Z, omega: 1.0, distance: 1.0, whole: true, inside: false })
            .collect()
    }

    /// The key sort is the stable descending sort by `total_cmp`: ties
    /// keep their order, signed zeros, infinities and NaNs included.
    #[test]
    fn contributions_sort_as_a_stable_sort_by_total_cmp() {
        let of = |b: f32, i: usize| Contribution {
            source: i,
            sample: i,
            dir: crate::Vec3::Z,
            coef: Color::ZERO,
            value: Color::ZERO,
            brightness: b,
            distance: 1.0,
            slot: None,
        };
        let values = [1.0, 0.5, 1.0, f32::INFINITY, 0.0, -0.0, 2.5e-8, f32::NAN, -f32::NAN, 0.5, f32::MIN_POSITIVE, 3.0, 1.0];
        let mut seed = 7u32;
        let mut buffers = DirectBuffers::default();
        for n in [0, 1, 2, 13, 40, 300] {
            let mut contribs: Vec<Contribution> = (0..n)
                .map(|i| {
                    seed = seed.wrapping_mul(1664525).wrapping_add(1013904223);
                    of(values[(seed >> 16) as usize % values.len()], i)
                })
                .collect();
            let mut expected = contribs.clone();
            expected.sort_by(|a, b| b.brightness.total_cmp(&a.brightness));
            buffers.sort_brightest_first(&mut contribs);
            let ids = |v: &[Contribution]| v.iter().map(|c| c.source).collect::<Vec<_>>();
            assert_eq!(ids(&contribs), ids(&expected));
        }
    }

    #[test]
    fn alone_is_source_c_s_neighbour_test() {
        let s = of(&[0, 1, 1, 2, 3, 3]);
        // All six are contributions: a source's single sample is alone.
        assert!(alone(&s, 0, 6));
        assert!(!alone(&s, 1, 6) && !alone(&s, 2, 6));
        assert!(alone(&s, 3, 6));
        assert!(!alone(&s, 4, 6) && !alone(&s, 5, 6));
        // Four contributions (two samples dropped): from place 3 on, the
        // right neighbour is not looked at, so the first of source 3's two
        // samples counts as alone.
        assert!(alone(&s, 4, 4));
        assert!(!alone(&s, 5, 4));
        assert!(!alone(&s, 2, 4));
        assert!(alone(&s, 1, 2));
    }
}
