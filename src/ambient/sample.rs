//! Stratified hemisphere sampling for one ambient value, with adaptive
//! super-sampling of the strata whose neighbours differ most
//! (`ambient-file.md` §7.1–7.4; Radiance's ambcomp.c `samp_hemi`,
//! `ambsample`, `getambdiffs`, `ambsupersamp`).
//!
//! The hemisphere is an n×n grid of cells on the unit square, mapped to the
//! disk by the Shirley–Chiu concentric map and lifted to the hemisphere, so
//! every cell has the same projected solid angle π/n² and the mean of the
//! cell radiances is E/π.

use crate::color::{bright, max_channel};
use crate::{Color, Vec3, FTINY};

/// Radiance's assumed average reflectance (ambient.h `AVGREFL`).
pub const AVG_REFL: f64 = 0.5;
/// Minimum number of divisions per axis when values are cached (`MINADIV`).
pub const MIN_DIVISIONS: usize = 7;
/// Minimum spacing of neighbouring samples, in cells (`MINSDIST`).
const MIN_SPACING: f64 = 0.2;
/// How far hit points are kept for missed rays: 10·cusize + 1000.
fn max_hit_distance(cube_size: f64) -> f64 {
    10.0 * cube_size + 1000.0
}

/// What an ambient sampler needs from the renderer: random numbers and a
/// way to trace one sample ray.
pub trait AmbientRays {
    /// Uniform in [0, 1).
    fn uniform(&mut self) -> f64;
    /// Trace a sample ray from the hemisphere's origin along the unit
    /// direction `dir`. `coef` is the coefficient the ray is spawned with
    /// (it sets the ray weight for the -lw/-lr limits). Returns the ray's
    /// radiance (not yet multiplied by anything) and its effective length,
    /// or None if the ray could not be spawned.
    fn trace(&mut self, dir: Vec3, coef: Color) -> Option<(Color, f64)>;
}

/// The settings sampling depends on.
#[derive(Clone, Copy, Debug)]
pub struct SampleSettings {
    /// `-ad`.
    pub divisions: i32,
    /// `-as`.
    pub super_samples: i32,
    /// `-aa` (0: no cache).
    pub accuracy: f64,
    /// `-lw`.
    pub min_weight: f64,
    /// Octree cube size (`cusize`).
    pub cube_size: f64,
}

impl SampleSettings {
    pub fn cached(&self) -> bool {
        self.accuracy > FTINY
    }
}

/// One cell of the hemisphere.
#[derive(Clone, Copy, Debug, Default)]
pub struct Sample {
    /// Hit point of the first sample in the cell.
    pub p: Vec3,
    /// Reciprocal distance (the largest over the cell's samples); 0 = empty.
    pub d: f64,
    /// The cell's value: mean sample radiance × the division coefficient.
    pub v: Color,
}

/// A sampled hemisphere.
#[derive(Clone, Debug)]
pub struct Hemisphere {
    /// Divisions per axis.
    pub ns: usize,
    /// Where it was sampled.
    pub origin: Vec3,
    /// Oriented unperturbed normal (the hemisphere's axis).
    pub normal: Vec3,
    /// Tangent axes: ux random ⟂ normal, uy = normal × ux.
    pub ux: Vec3,
    pub uy: Vec3,
    /// The coefficient of one cell: the caller's colour / n².
    pub acoef: Color,
    /// Sum of the cell values (= caller's colour × mean radiance).
    pub acol: Color,
    /// Cells in row order: index i·ns + j (i along uy, j along ux).
    pub samples: Vec<Sample>,
    /// Number of cells whose first sample succeeded.
    pub sampled: usize,
    /// The ray type of the samples is transmitted (back side).
    pub backside: bool,
    /// Spare jitters for colliding samples.
    lot: Vec<[f64; 2]>,
}

impl Hemisphere {
    pub fn index(&self, i: usize, j: usize) -> usize {
        i * self.ns + j
    }

    /// Every cell got its sample.
    pub fn complete(&self) -> bool {
        self.sampled == self.ns * self.ns
    }
}

/// The Shirley–Chiu concentric map of the unit square onto the unit disk
/// (disk2square.c `square2disk`), shrunk by 1e-13 to stay inside.
pub fn square_to_disk(x: f64, y: f64) -> [f64; 2] {
    use std::f64::consts::FRAC_PI_4;
    let a = 2.0 * x - 1.0;
    let b = 2.0 * y - 1.0;
    let (r, phi) = if a > -b {
        if a > b { (a, FRAC_PI_4 * (b / a)) } else { (b, FRAC_PI_4 * (2.0 - a / b)) }
    } else if a < b {
        (-a, FRAC_PI_4 * (4.0 + b / a))
    } else {
        (-b, if b != 0.0 { FRAC_PI_4 * (6.0 - a / b) } else { 0.0 })
    };
    let r = r * (1.0 - 1e-13);
    [r * phi.cos(), r * phi.sin()]
}

/// A random unit vector perpendicular to the unit vector `n`
/// (fvect.c `getperpendicular` with randomising).
pub fn random_perpendicular(n: Vec3, rays: &mut dyn AmbientRays) -> Vec3 {
    let v1 = Vec3::new(0.5 - rays.uniform(), 0.5 - rays.uniform(), 0.5 - rays.uniform());
    let orders = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];
    let ord = orders[((rays.uniform() * 6.0) as usize).min(5)];
    let mut v = v1.to_array();
    let na = n.to_array();
    let axis = (0..3).rev().map(|i| ord[i]).find(|&k| na[k] > -0.6 && na[k] < 0.6).unwrap_or(ord[0]);
    v[axis] = 1.0;
    let p = Vec3::from_array(v).cross(n);
    p.normalize()
}

/// Sample the hemisphere above `origin` around the ray normal `ron`
/// (`samp_hemi`). `rcol` is the caller's colour (the material coefficient,
/// or AVGREFL when caching), `rweight` the weight of the ray that hit,
/// `wt` the value's weight (negative: sample the back side). None when the
/// colour is insignificant or no sample succeeded.
pub fn sample_hemisphere(
    rcol: Color,
    rweight: f64,
    wt: f64,
    origin: Vec3,
    ron: Vec3,
    settings: &SampleSettings,
    rays: &mut dyn AmbientRays,
) -> Option<Hemisphere> {
    let mut d = max_channel(rcol);
    if d <= FTINY {
        return None;
    }
    let backside = wt < 0.0;
    let mut wt = wt.abs();
    if !settings.cached() {
        // Avoid ray termination by the weight limit.
        d *= 0.8 * rweight / (settings.divisions as f64 * settings.min_weight + 1e-20);
        if wt > d {
            wt = d;
        }
    }
    let mut n = ((settings.divisions as f64 * wt).sqrt() + 0.5) as i64;
    let min_n = if settings.cached() { MIN_DIVISIONS as i64 } else { 1 };
    if n < min_n {
        n = min_n;
    }
    let ns = n as usize;
    let normal = if backside { -ron } else { ron };
    let ux = random_perpendicular(normal, rays);
    let uy = normal.cross(ux);
    let mut h = Hemisphere {
        ns,
        origin,
        normal,
        ux,
        uy,
        acoef: rcol / (ns * ns) as f64,
        acol: Color::ZERO,
        samples: vec![Sample::default(); ns * ns],
        sampled: 0,
        backside,
        lot: Vec::new(),
    };
    for i in (0..ns).rev() {
        for j in (0..ns).rev() {
            if sample_cell(&mut h, i, j, 0, settings, rays) {
                h.sampled += 1;
            }
        }
    }
    if h.sampled == 0 {
        return None;
    }
    if !h.complete() || h.sampled <= MIN_DIVISIONS * MIN_DIVISIONS {
        return Some(h);
    }
    let count = (settings.super_samples as f64 * wt + 0.5) as i64;
    if count >= 4 * ns as i64 {
        super_sample(&mut h, count as usize, settings, rays);
    }
    Some(h)
}

/// Does the disk point `spt` of cell (i, j) lie too close to a neighbour's
/// sample direction (`ambcollision`)?
fn collides(h: &Hemisphere, i: usize, j: usize, spt: [f64; 2]) -> bool {
    let ns = h.ns as i64;
    for ii in (i as i64 - 1)..=(i as i64 + 1) {
        if ii < 0 || ii >= ns {
            continue;
        }
        for jj in (j as i64 - 1)..=(j as i64 + 1) {
            if jj < 0 || jj >= ns || (ii == i as i64 && jj == j as i64) {
                continue;
            }
            let s = &h.samples[(ii * ns + jj) as usize];
            if s.d <= 0.5 / crate::render::record::FHUGE {
                continue; // not sampled yet
            }
            let dir = (s.p - h.origin).normalize();
            let dx = dir.dot(h.ux) - spt[0];
            let dy = dir.dot(h.uy) - spt[1];
            if (dx * dx + dy * dy) * ((ns * ns) as f64) < std::f64::consts::PI * MIN_SPACING * MIN_SPACING {
                return true;
            }
        }
    }
    false
}

/// Size of the lot of spare jitters.
const LOT_SIZE: usize = 64;

/// Trade a colliding jitter for one from the hemisphere's lot of spares
/// (the "used car lot" of ambcomp.c, kept per hemisphere so that results
/// never depend on what a thread traced before): the rejected position is
/// parked for another cell instead of being dropped, so that the positions
/// used stay uniformly distributed over the cells.
fn trade_in(lot: &mut Vec<[f64; 2]>, ss: [f64; 2], rays: &mut dyn AmbientRays) -> [f64; 2] {
    while lot.len() < LOT_SIZE {
        lot.push([rays.uniform(), rays.uniform()]);
    }
    let x = ((rays.uniform() * LOT_SIZE as f64) as usize).min(LOT_SIZE - 1);
    std::mem::replace(&mut lot[x], ss)
}

/// Take sample number `n` (0 = the first) in cell (i, j) (`ambsample`).
fn sample_cell(h: &mut Hemisphere, i: usize, j: usize, n: usize, settings: &SampleSettings, rays: &mut dyn AmbientRays) -> bool {
    let ns = h.ns as f64;
    // The ray is spawned with AVGREFL when caching (the weight the value is
    // computed for), with the actual coefficient otherwise.
    let spawn_coef = if settings.cached() { Color::splat(AVG_REFL) } else { h.acoef };
    let mut ss = [rays.uniform(), rays.uniform()];
    let mut spt = square_to_disk((j as f64 + ss[1]) / ns, (i as f64 + ss[0]) / ns);
    // On the first pass, re-draw jitters that land next to a neighbour's
    // sample, up to 21 times; the last try stays away from the cell's edges.
    let mut tries = if n == 0 && h.ns >= 4 { 21 } else { 0 };
    while tries > 0 && collides(h, i, j, spt) {
        tries -= 1;
        if tries > 0 {
            ss = trade_in(&mut h.lot, ss, rays);
        } else {
            ss = [
                MIN_SPACING + (1.0 - 2.0 * MIN_SPACING) * rays.uniform(),
                MIN_SPACING + (1.0 - 2.0 * MIN_SPACING) * rays.uniform(),
            ];
        }
        spt = square_to_disk((j as f64 + ss[1]) / ns, (i as f64 + ss[0]) / ns);
    }
    let zd = (1.0 - spt[0] * spt[0] - spt[1] * spt[1]).max(0.0).sqrt();
    let dir = (h.ux * spt[0] + h.uy * spt[1] + h.normal * zd).normalize();
    let Some((value, dist)) = rays.trace(dir, spawn_coef) else { return false };
    if dist <= FTINY {
        return false;
    }
    let value = value * h.acoef;
    let idx = h.index(i, j);
    let s = &mut h.samples[idx];
    if dist * s.d < 1.0 {
        s.d = 1.0 / dist;
    }
    if n == 0 {
        s.p = h.origin + dir * dist.min(max_hit_distance(settings.cube_size));
        s.v = value;
    } else {
        h.acol -= s.v;
        let f = 1.0 / (n + 1) as f64;
        s.v = s.v * (f * n as f64) + value * f;
    }
    h.acol += s.v;
    true
}

/// Brightness differences between neighbouring cells, blurred, as a
/// per-cell variance estimate (`getambdiffs`).
pub fn cell_differences(h: &Hemisphere) -> Vec<f64> {
    let ns = h.ns;
    let normf = 1.0 / (bright(h.acoef) + FTINY);
    let mut raw = vec![0.0f64; ns * ns];
    let diff = |a: Color, b: Color| {
        let (b0, b1) = (bright(a), bright(b));
        let d = b0 - b1;
        d * d * normf / (b0 + b1 + FTINY)
    };
    for i in 0..ns {
        for j in 0..ns {
            let k = i * ns + j;
            let v = h.samples[k].v;
            if i > 0 {
                let d2 = diff(v, h.samples[k - ns].v);
                raw[k] += d2;
                raw[k - ns] += d2;
            }
            if j == 0 {
                continue;
            }
            let d2 = diff(v, h.samples[k - 1].v);
            raw[k] += d2;
            raw[k - 1] += d2;
            if i == 0 {
                continue;
            }
            let d2 = diff(v, h.samples[k - ns - 1].v);
            raw[k] += d2;
            raw[k - ns - 1] += d2;
        }
    }
    // Correct for the number of neighbours: corners have 3, edges 5, inside 6
    // (counting the diagonal pairs as Radiance does).
    for &k in &[0, ns - 1, (ns - 1) * ns, ns * ns - 1] {
        raw[k] *= 2.0;
    }
    for i in 1..ns - 1 {
        raw[i * ns] *= 1.2;
        raw[i * ns + ns - 1] *= 1.2;
        raw[i] *= 1.2;
        raw[(ns - 1) * ns + i] *= 1.2;
    }
    // Blur to reduce bias.
    let mut e = vec![0.0f64; ns * ns];
    for i in 0..ns - 1 {
        for j in 0..ns - 1 {
            let k = i * ns + j;
            e[k] += 0.5 * raw[k] + 0.125 * (raw[k + 1] + raw[k + ns]);
            e[k + 1] += 0.125 * raw[k];
            e[k + ns] += 0.125 * raw[k];
        }
    }
    e
}

/// Distribute `count` extra samples over the cells in proportion to their
/// estimated variance (`ambsupersamp`).
fn super_sample(h: &mut Hemisphere, mut count: usize, settings: &SampleSettings, rays: &mut dyn AmbientRays) {
    let e = cell_differences(h);
    let mut remaining: f64 = e.iter().sum();
    for i in 0..h.ns {
        for j in 0..h.ns {
            if remaining <= FTINY {
                return;
            }
            let k = i * h.ns + j;
            let extra = (e[k] / remaining * count as f64 + rays.uniform()) as usize;
            let mut n = 1;
            while n <= extra && sample_cell(h, i, j, n, settings, rays) {
                count -= 1;
                if count == 0 {
                    return;
                }
                n += 1;
            }
            remaining -= e[k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Uniform {
        rng: crate::render::random::Rng,
        value: fn(Vec3) -> Color,
        dirs: Vec<Vec3>,
    }

    impl AmbientRays for Uniform {
        fn uniform(&mut self) -> f64 {
            self.rng.uniform()
        }
        fn trace(&mut self, dir: Vec3, _coef: Color) -> Option<(Color, f64)> {
            self.dirs.push(dir);
            Some(((self.value)(dir), 1.0))
        }
    }

    fn settings(ad: i32, asamp: i32) -> SampleSettings {
        SampleSettings { divisions: ad, super_samples: asamp, accuracy: 0.1, min_weight: 1e-4, cube_size: 10.0 }
    }

    #[test]
    fn concentric_map_stays_in_disk_and_covers_quadrants() {
        for &(x, y) in &[(0.0, 0.0), (1.0, 1.0), (0.5, 0.5), (0.9, 0.1), (0.1, 0.9), (0.3, 0.0)] {
            let p = square_to_disk(x, y);
            assert!(p[0] * p[0] + p[1] * p[1] < 1.0);
        }
        let p = square_to_disk(1.0, 0.5);
        assert!((p[0] - 1.0).abs() < 1e-12 && p[1].abs() < 1e-12);
        let p = square_to_disk(0.5, 1.0);
        assert!(p[0].abs() < 1e-12 && (p[1] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn grid_size_follows_weight_and_minimum() {
        let mut src = Uniform { rng: crate::render::random::Rng::new(1), value: |_| Color::ONE, dirs: vec![] };
        let h = sample_hemisphere(Color::splat(0.5), 1.0, 1.0, Vec3::ZERO, Vec3::Z, &settings(1024, 0), &mut src).unwrap();
        assert_eq!(h.ns, 32);
        let h = sample_hemisphere(Color::splat(0.5), 0.5, 0.5, Vec3::ZERO, Vec3::Z, &settings(1024, 0), &mut src).unwrap();
        assert_eq!(h.ns, 23);
        let h = sample_hemisphere(Color::splat(0.5), 1.0, 1.0, Vec3::ZERO, Vec3::Z, &settings(16, 0), &mut src).unwrap();
        assert_eq!(h.ns, 7);
    }

    #[test]
    fn cosine_weighted_means_are_unbiased() {
        // L = cos θ gives E/π = 2/3; L = max(sin θ cos φ, 0) gives 2/(3π).
        // One 32×32 hemisphere errs by ~1e-3 (the steep edge cells); the mean
        // of 16 independent ones must be within 3σ ≈ 5e-4.
        let cases: [(fn(Vec3) -> Color, f64); 2] =
            [(|d| Color::splat(d.z), 2.0 / 3.0), (|d| Color::splat(d.x.max(0.0)), 2.0 / (3.0 * std::f64::consts::PI))];
        for (f, want) in cases {
            let mut sum = 0.0;
            for seed in 0..16 {
                let mut src = Uniform { rng: crate::render::random::Rng::new(seed), value: f, dirs: vec![] };
                let h = sample_hemisphere(Color::ONE, 1.0, 1.0, Vec3::ZERO, Vec3::Z, &settings(1024, 0), &mut src).unwrap();
                assert!(h.complete());
                assert!(src.dirs.iter().all(|d| d.z > 0.0 && (d.length() - 1.0).abs() < 1e-12));
                sum += h.acol.x;
            }
            assert!((sum / 16.0 - want).abs() < 5e-4, "{} vs {want}", sum / 16.0);
        }
    }

    #[test]
    fn back_side_samples_below() {
        let mut src = Uniform { rng: crate::render::random::Rng::new(4), value: |_| Color::ONE, dirs: vec![] };
        let h = sample_hemisphere(Color::ONE, 1.0, -1.0, Vec3::ZERO, Vec3::Z, &settings(64, 0), &mut src).unwrap();
        assert!(h.backside && h.normal == -Vec3::Z);
        assert!(src.dirs.iter().all(|d| d.z < 0.0));
    }

    #[test]
    fn super_samples_go_where_cells_differ() {
        // A sharp boundary at x = 0.3: only cells near it should get extra samples.
        let mut src =
            Uniform { rng: crate::render::random::Rng::new(5), value: |d| Color::splat(if d.x > 0.3 { 1.0 } else { 0.0 }), dirs: vec![] };
        let h = sample_hemisphere(Color::ONE, 1.0, 1.0, Vec3::ZERO, Vec3::Z, &settings(256, 256), &mut src).unwrap();
        assert_eq!(h.ns, 16);
        let extra = &src.dirs[256..];
        assert!(extra.len() > 128, "{}", extra.len());
        // Extra samples fall in cells that straddle or neighbour the
        // boundary (the blur spreads the estimate one cell): most are close
        // to it, none far from it.
        let near = extra.iter().filter(|d| (d.x - 0.3).abs() < 0.15).count();
        assert!(near as f64 > 0.8 * extra.len() as f64, "{near} of {}", extra.len());
        assert!(extra.iter().all(|d| (d.x - 0.3).abs() < 0.6));
    }
}
