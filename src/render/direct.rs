//! Direct lighting: sample every source, sort the potential contributions,
//! and test shadows until what is left cannot matter (`scene-language.md`
//! §3.11; Radiance's source.c `direct`).

use crate::color::{bright, mean};
use crate::light::{source_samples, Cell, HitStats, SourceFlags, SourceSample};
use crate::render::ray::{rtype, Ray, Target};
use crate::render::trace::{DirectCoefficient, Hit, Tracer};
use crate::{Color, FTINY};

/// Test at least this many shadows (MINSHADCNT).
const MIN_SHADOW_TESTS: usize = 2;

/// One potential contribution (source.c's CONTRIB).
#[derive(Clone, Copy, Debug)]
struct Contribution {
    source: usize,
    dir: crate::Vec3,
    coef: Color,
    value: Color,
    /// Photopic brightness of `value`; after sorting, the sum of it and all
    /// smaller ones.
    brightness: f64,
    /// Distance to the source surface along `dir` (FHUGE for distant ones).
    distance: f64,
}

/// A thread's buffers reused across rays: direct lighting's, one level per
/// recursion depth so a reflected ray's direct() does not clobber its
/// parent's, and the pattern evaluator's state.
#[derive(Default)]
pub struct DirectBuffers {
    levels: Vec<(Vec<SourceSample>, Vec<Contribution>)>,
    depth: usize,
    /// This thread's shadow-test statistics, one per source.
    stats: Vec<HitStats>,
    /// Scratch for source partitions.
    cells: Vec<Cell>,
    /// The function evaluator's state between rays.
    pub(crate) eval_state: crate::cal::EvalState,
    /// Per source and direction cell, the surface that last blocked a
    /// shadow ray (`NO_BLOCKER` if none yet).
    blockers: Vec<u32>,
    /// round(n^dc) for small n, and the `-dc` it was made for.
    checks: Vec<usize>,
    checks_for: f64,
}

/// Direction cells per source in the shadow cache: 6 cube faces of 8 × 8.
const BLOCKER_CELLS: usize = 6 * 64;
const NO_BLOCKER: u32 = u32::MAX;

/// The cube-map cell of a unit direction.
fn direction_cell(d: crate::Vec3) -> usize {
    let a = d.abs();
    let (face, u, v, m) = if a.x >= a.y && a.x >= a.z {
        (usize::from(d.x < 0.0), d.y, d.z, a.x)
    } else if a.y >= a.z {
        (2 + usize::from(d.y < 0.0), d.z, d.x, a.y)
    } else {
        (4 + usize::from(d.z < 0.0), d.x, d.y, a.z)
    };
    let cell = |w: f64| (((w / m + 1.0) * 4.0) as usize).min(7);
    face * 64 + cell(u) * 8 + cell(v)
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

    /// Does the cached blocker of `slot` stop this shadow ray strictly before
    /// its source (the test `local_hit_or_blocked` applies)?
    fn blocks_again(&mut self, rs: &crate::render::scene::RenderScene, slot: usize, source_obj: usize, sr: &Ray, until: f64) -> bool {
        let need = rs.sources.len() * BLOCKER_CELLS;
        if self.blockers.len() != need {
            self.blockers = vec![NO_BLOCKER; need];
        }
        let cached = self.blockers[slot];
        if cached == NO_BLOCKER || cached as usize == source_obj {
            return false;
        }
        let Some(shape) = rs.bvh.shape(cached as usize) else { return false };
        let limit = if sr.rmax > FTINY { sr.rmax.min(until - FTINY) } else { until - FTINY };
        shape.intersect(sr.org, sr.dir, limit).is_some()
    }
}

impl Tracer<'_> {
    /// Add the direct contribution of all light sources to `r`, weighting
    /// each sample by the material's coefficient function.
    pub fn direct(&mut self, r: &mut Ray, material: &dyn DirectCoefficient) {
        let depth = self.buffers.depth;
        if self.buffers.levels.len() <= depth {
            self.buffers.levels.push(Default::default());
        }
        let (mut samples, mut contribs) = std::mem::take(&mut self.buffers.levels[depth]);
        self.buffers.depth += 1;
        self.direct_with(r, material, &mut samples, &mut contribs);
        self.buffers.depth -= 1;
        self.buffers.levels[depth] = (samples, contribs);
    }

    fn direct_with(
        &mut self,
        r: &mut Ray,
        material: &dyn DirectCoefficient,
        samples: &mut Vec<SourceSample>,
        contribs: &mut Vec<Contribution>,
    ) {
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
        if self.buffers.stats.len() != rs.sources.len() {
            self.buffers.stats = vec![HitStats::new(); rs.sources.len()];
        }
        // 1. Potential contributions, unoccluded.
        for s in samples.iter() {
            let coef = material.coefficient(s.dir, s.omega);
            if crate::color::max_channel(coef) <= 0.0 {
                continue;
            }
            let Some(mut sr) = r.spawn(rtype::RSHADOW, None) else { return };
            sr.aim(s.dir);
            sr.source = Some(s.source);
            sr.coef = coef;
            self.source_value(&mut sr);
            let value = sr.value * coef;
            let b = bright(value);
            if b <= 0.0 {
                continue;
            }
            contribs.push(Contribution { source: s.source, dir: s.dir, coef, value, brightness: b, distance: sr.t });
        }
        if contribs.is_empty() {
            return;
        }
        // 2. Brightest first, then suffix sums.
        contribs.sort_by(|a, b| b.brightness.total_cmp(&a.brightness));
        for k in (1..contribs.len()).rev() {
            contribs[k - 1].brightness += contribs[k].brightness;
        }
        let ncnts = contribs.len();
        let nshadcheck = self.buffers.shadow_checks(ncnts, rs.options.direct_certainty);
        let threshold = rs.options.direct_threshold / r.weight;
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
            if sn >= MIN_SHADOW_TESTS && rest < threshold * bright(r.value) {
                break;
            }
            let c = contribs[sn];
            self.buffers.stats[c.source].record_test();
            let rt = if r.through(c.dir) { rtype::TSHADOW } else { rtype::RSHADOW };
            if let Some(mut sr) = r.spawn(rt, None) {
                sr.aim(c.dir);
                sr.source = Some(c.source);
                sr.coef = c.coef;
                let src = &rs.sources[c.source];
                // With -oT every source is followed, so its shadow rays are traced.
                let follow = src.flags.contains(SourceFlags::FOLLOW) || self.follow_sources;
                // Without refracting surfaces a shadow ray goes straight, so
                // any certain blocker before the source ends the test.
                let early = !rs.has_refractors && self.trace_log.is_none();
                // Radiance's shadow cache: the surface that last blocked this
                // source in about this direction is tried first.
                let slot = c.source * BLOCKER_CELLS + direction_cell(c.dir);
                if early && self.buffers.blocks_again(rs, slot, src.obj, &sr, c.distance) {
                    hwt += self.buffers.stats[c.source].hit_ratio();
                    sn += 1;
                    continue;
                }
                let found = self.local_hit_or_blocked(&mut sr, early.then_some((src.obj, c.distance)));
                if let Hit::Blocked(by) = found {
                    self.buffers.blockers[slot] = by as u32;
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
                        hwt += self.buffers.stats[c.source].hit_ratio();
                        sn += 1;
                        continue; // blocked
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

    /// The value a shadow ray would bring from its source if nothing were in
    /// the way (`srcvalue`): intersect the source alone and shade it.
    fn source_value(&mut self, sr: &mut Ray) {
        let rs = self.rs;
        let Some(s) = sr.source else { return };
        let src = &rs.sources[s];
        if src.flags.contains(SourceFlags::DISTANT) {
            if !self.source_hit(sr) {
                return;
            }
        } else {
            let Some(shape) = rs.bvh.shape(src.obj) else { return };
            let Some(t) = shape.intersect(sr.org, sr.dir, crate::render::record::FHUGE) else { return };
            sr.target = Target::Surface(src.obj);
            sr.t = t;
            sr.point = sr.org + sr.dir * t;
            sr.normal = shape.normal_at(sr.point);
            sr.rod = -sr.dir.dot(sr.normal);
        }
        let m = rs.scene.objects[src.obj].modifier;
        self.rayshade(sr, m);
        crate::render::trace::participate(sr);
    }
}
