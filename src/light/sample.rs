//! The source samples a shaded point gets, and which distant source a
//! leaving ray hits (`scene-language.md` §3.10; Radiance's `srcskip`,
//! `nextssamp`, the sample filters of `srcray`, and `sourcehit`).

use std::f64::consts::PI;

use super::normalize;
use super::partition::{Cell, MAXSPART, partition};
use super::source::{LightSource, SourceFlags};
use crate::render::RenderOptions;
use crate::{FTINY, Vec3};

/// The distance Radiance gives samples of distant sources.
pub const FHUGE: f64 = 1e10;

/// One sample of one source for one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SourceSample {
    /// Index into the source list.
    pub source: usize,
    /// Unit direction from the point toward the sample position.
    pub dir: Vec3,
    /// Solid angle the sample stands for, after spot and focal adjustments.
    pub omega: f64,
    /// Distance to the sample position ([`FHUGE`] for distant sources).
    pub distance: f64,
    /// The source is not subdivided for this point: one cell (`si.np == 1`),
    /// the condition for `direct()` to try the shadow cache.
    pub whole: bool,
    /// The sample position is certainly inside the source polygon where
    /// the ray meets its plane ([`holds`](super::source::FrameInside::holds)): the ray hits the
    /// source iff it meets the plane.
    pub inside: bool,
}

/// Whether `src` is passed over for a point at `point`: flagged skip, or a
/// local glow farther than its reach plus its radius (Radiance's `srcskip`).
pub fn skip_source(src: &LightSource, point: Vec3) -> bool {
    if src.flags.contains(SourceFlags::SKIP) {
        return true;
    }
    if src.flags.contains(SourceFlags::PROX) && !src.flags.contains(SourceFlags::DISTANT) {
        // Both are single precision in Radiance, and so is their sum.
        let reach = src.max_radius as f32 + src.radius as f32;
        return point.distance_squared(src.center) > f64::from(reach * reach);
    }
    false
}

/// All samples for a point, in Radiance's order (sources in order, each
/// source's cells depth-first), pushed to `out` (cleared first). `weight`
/// is the ray weight; `rand` gives uniform numbers in [0,1) for `-dj`.
/// `cells` is scratch space, kept by the caller so the ray loop does not
/// allocate.
pub fn source_samples(
    sources: &[LightSource],
    point: Vec3,
    weight: f64,
    options: &RenderOptions,
    rand: &mut dyn FnMut() -> f64,
    cells: &mut Vec<Cell>,
    out: &mut Vec<SourceSample>,
) {
    out.clear();
    for sn in 0..sources.len() {
        samples_of(sources, sn, point, weight, options, rand, cells, out);
    }
}

/// The samples of source `sn` alone for a point (none when it is passed
/// over there), appended to `out`.
#[allow(clippy::too_many_arguments)]
pub fn samples_of(
    sources: &[LightSource],
    sn: usize,
    point: Vec3,
    weight: f64,
    options: &RenderOptions,
    rand: &mut dyn FnMut() -> f64,
    cells: &mut Vec<Cell>,
    out: &mut Vec<SourceSample>,
) {
    let src = &sources[sn];
    if skip_source(src, point) {
        return;
    }
    partition(src, point, weight, options.source_subdivision, cells);
    let whole = cells.len() == 1;
    for cell in cells.iter() {
        out.extend(sample_cell(src, sn, cell, whole, point, options.direct_jitter, rand));
    }
}

/// One sample of the whole of source `sn` (undivided, Radiance's
/// `nopart`) seen from `point`, jittered by `jitter` (`-dj`): what a mist
/// volume's single scattering aims at from each point along a ray. `None`
/// when the source is skipped for the point or the sample is dropped.
pub fn whole_source_sample(
    sources: &[LightSource],
    sn: usize,
    point: Vec3,
    jitter: f64,
    rand: &mut dyn FnMut() -> f64,
) -> Option<SourceSample> {
    let src = sources.get(sn)?;
    if skip_source(src, point) {
        return None;
    }
    sample_cell(src, sn, &Cell::WHOLE, true, point, jitter, rand)
}

/// The sample of one cell, or `None` if it is dropped: at the point,
/// behind or grazing (pre-scaled ω ≤ 1e-4), beyond a glow's reach, or
/// outside a spotlight's cone.
fn sample_cell(
    src: &LightSource,
    sn: usize,
    cell: &Cell,
    whole: bool,
    point: Vec3,
    jitter: f64,
    rand: &mut dyn FnMut() -> f64,
) -> Option<SourceSample> {
    let flags = src.flags;
    let inv = 1.0 / MAXSPART as f64;
    let mut pos = [0.0; 3];
    if jitter > FTINY {
        let xi = if flags.contains(SourceFlags::FLAT) {
            [rand(), rand(), 0.5]
        } else {
            [rand(), rand(), rand()]
        };
        for ((p, x), size) in pos.iter_mut().zip(xi).zip(cell.size) {
            *p = jitter * (1.0 - 2.0 * x) * f64::from(size) * inv;
        }
    }
    for (p, c) in pos.iter_mut().zip(cell.center) {
        *p += f64::from(c) * inv;
    }
    if flags.contains(SourceFlags::CIRCULAR) && (!whole || jitter > 0.7) {
        warp_into_disk(&mut pos, flags);
    }
    let [u, v, w] = src.axes;
    let mut dir = src.center + u * pos[0] + v * pos[1] + w * pos[2];
    let distant = flags.contains(SourceFlags::DISTANT);
    if !distant {
        dir -= point;
    }
    let (dir, d) = normalize(dir);
    if d == 0.0 {
        return None;
    }
    let [su, sv, sw] = cell.size.map(f64::from);
    let mut inside = false;
    let mut omega = if flags.contains(SourceFlags::FLAT) {
        let cos = -src.normal().dot(dir);
        // Only polygons have a frame to be inside (never distant sources).
        inside = src.frame_inside.is_some_and(|f| f.holds(pos, point, d, cos));
        cos * (su * sv * (inv * inv))
    } else if flags.contains(SourceFlags::CYLINDER) {
        let a = dir.dot(u);
        (1.0 - a * (a / u.dot(u))).sqrt() * (su * inv)
    } else {
        su * sv * sw * (inv * inv * inv)
    };
    let spot = src
        .spot
        .as_ref()
        .filter(|_| flags.contains(SourceFlags::SPOT));
    if distant {
        omega *= src.area;
        if spot.is_some_and(|s| s.outside(point, dir)) {
            return None;
        }
        return Some(SourceSample {
            source: sn,
            dir,
            omega,
            distance: FHUGE,
            whole,
            inside,
        });
    }
    if omega <= 1e-4 {
        return None;
    }
    omega *= src.area / (d * d);
    if flags.contains(SourceFlags::PROX) && d > src.max_radius {
        return None;
    }
    if let Some(s) = spot {
        if s.outside(point, dir) {
            return None;
        }
        let df = d + s.focal_length;
        omega = omega * (d * d) / (df * df);
    }
    Some(SourceSample {
        source: sn,
        dir,
        omega,
        distance: d,
        whole,
        inside,
    })
}

/// Scale a sample position so a square's cells cover a disk (flat and
/// distant sources) or a cube's cover a ball (spheres), undoing the
/// square and cube the source axes were fitted to.
fn warp_into_disk(pos: &mut [f64; 3], flags: SourceFlags) {
    let trim = if flags.intersects(SourceFlags::FLAT | SourceFlags::DISTANT) {
        // Radiance's truncated 2/√π, kept for identical sample positions.
        #[allow(clippy::approx_constant)]
        let d = 1.12837917;
        [
            d * (1.0 - 0.5 * pos[1] * pos[1]).sqrt(),
            d * (1.0 - 0.5 * pos[0] * pos[0]).sqrt(),
            0.0,
        ]
    } else {
        let sq = pos.map(|x| x * x);
        let max = sq[0].max(sq[1]).max(sq[2]);
        let sum = sq[0] + sq[1] + sq[2];
        let t = if sum > FTINY * FTINY {
            (1.0 / 0.7236) * (max / sum).sqrt()
        } else {
            0.0
        };
        [t; 3]
    };
    for (p, t) in pos.iter_mut().zip(trim) {
        *p *= t;
    }
}

/// The distant source a ray leaving in unit direction `dir` hits
/// (Radiance's `sourcehit`): only `aimed` if the ray was aimed at one,
/// else the first distant source whose disk holds `dir`, passing over
/// glows (and transparent illums) in favour of a later real source. A
/// transparent illum alone gives ambient and specular-sample rays
/// (`crtype_ambient_or_specular`) nothing, to avoid counting it twice;
/// a glow alone is returned.
pub fn distant_source_hit(
    sources: &[LightSource],
    dir: Vec3,
    aimed: Option<usize>,
    crtype_ambient_or_specular: bool,
) -> Option<usize> {
    let range = match aimed {
        Some(a) => a..(a + 1).min(sources.len()),
        None => 0..sources.len(),
    };
    let mut glow = None;
    let mut trans = None;
    for i in range {
        let s = &sources[i];
        if s.flags.0 & (SourceFlags::DISTANT | SourceFlags::VIRTUAL).0 != SourceFlags::DISTANT.0 {
            continue;
        }
        if 2.0 * PI * (1.0 - s.center.dot(dir)) > s.area {
            continue;
        }
        if aimed == Some(i) {
            return Some(i);
        }
        if s.flags.contains(SourceFlags::SKIP) {
            glow.get_or_insert(i);
        } else if s.transparent_illum {
            trans.get_or_insert(i);
        } else {
            return Some(i);
        }
    }
    if trans.is_some() && crtype_ambient_or_specular {
        return None;
    }
    glow
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::light::{test_object, test_sources as sources};
    use crate::scene::{ObjType, Object};

    fn mk(otype: ObjType, modifier: Option<usize>, rargs: &[f64]) -> Object {
        test_object(otype, "x", modifier, rargs)
    }

    fn light() -> Object {
        mk(ObjType::Light, None, &[100., 100., 100.])
    }

    fn opts(ds: f64, dj: f64) -> RenderOptions {
        RenderOptions {
            source_subdivision: ds,
            direct_jitter: dj,
            ..RenderOptions::rtrace_defaults()
        }
    }

    fn samples(s: &[LightSource], p: Vec3, o: &RenderOptions) -> Vec<SourceSample> {
        let mut out = vec![];
        source_samples(s, p, 1.0, o, &mut || 0.5, &mut Vec::new(), &mut out);
        out
    }

    const LAMP: [f64; 12] = [-0.5, -0.5, 2., -0.5, 0.5, 2., 0.5, 0.5, 2., 0.5, -0.5, 2.];

    #[test]
    fn ds0_gives_one_centre_sample_with_flat_omega() {
        let s = sources(vec![light(), mk(ObjType::Polygon, Some(0), &LAMP)]);
        let p = Vec3::new(0.5, 0.0, 0.0);
        let out = samples(&s, p, &opts(0.0, 0.0));
        assert_eq!(out.len(), 1);
        let d = 4.25f64.sqrt();
        assert!((out[0].dir - Vec3::new(-0.5, 0.0, 2.0) / d).length() < 1e-15);
        assert!((out[0].distance - d).abs() < 1e-15);
        assert!((out[0].omega - (2.0 / d) / 4.25).abs() < 1e-15);
    }

    #[test]
    fn subdivided_omegas_add_up_to_about_the_whole() {
        let s = sources(vec![light(), mk(ObjType::Polygon, Some(0), &LAMP)]);
        let out = samples(&s, Vec3::ZERO, &opts(0.2, 0.0));
        assert_eq!(out.len(), 16);
        let sum: f64 = out.iter().map(|x| x.omega).sum();
        // Exact solid angle of a 1×1 square at 2 m: 4·asin(1/17) = 0.235352.
        assert!((sum - 4.0 * (1.0f64 / 17.0).asin()).abs() < 2e-3, "{sum}");
    }

    #[test]
    fn behind_flat_source_and_at_source_give_nothing() {
        let s = sources(vec![light(), mk(ObjType::Polygon, Some(0), &LAMP)]);
        assert!(samples(&s, Vec3::new(0.0, 0.0, 3.0), &opts(0.0, 0.0)).is_empty());
        assert!(samples(&s, Vec3::new(0.0, 0.0, 3.0), &opts(0.2, 0.0)).is_empty());
        assert!(samples(&s, Vec3::new(0.0, 0.0, 2.0), &opts(0.0, 0.0)).is_empty());
    }

    #[test]
    fn grazing_samples_are_dropped() {
        // Nearly in the plane: -n·l ≈ 5e-5 ≤ 1e-4.
        let s = sources(vec![light(), mk(ObjType::Polygon, Some(0), &LAMP)]);
        assert!(samples(&s, Vec3::new(1000.0, 0.0, 1.95), &opts(0.0, 0.0)).is_empty());
        assert_eq!(
            samples(&s, Vec3::new(1000.0, 0.0, 1.8), &opts(0.0, 0.0)).len(),
            1
        );
    }

    #[test]
    fn glow_reach_skips_source_and_drops_far_samples() {
        let glow = mk(ObjType::Glow, None, &[1., 1., 1., 1.9]);
        let s = sources(vec![glow, mk(ObjType::Sphere, Some(0), &[0., 0., 2., 0.2])]);
        // Within reach + radius (2.1) but the centre sample is at 2 > 1.9.
        assert!(!skip_source(&s[0], Vec3::ZERO));
        assert!(samples(&s, Vec3::ZERO, &opts(0.0, 0.0)).is_empty());
        assert!(skip_source(&s[0], Vec3::new(0.0, 0.0, -0.2)));
        assert_eq!(
            samples(&s, Vec3::new(0.0, 0.0, 0.2), &opts(0.0, 0.0)).len(),
            1
        );
    }

    #[test]
    fn spotlight_cone_and_focal_factor() {
        let spot = mk(
            ObjType::Spotlight,
            None,
            &[100., 100., 100., 90., 0., 0., -1.],
        );
        let s = sources(vec![spot, mk(ObjType::Polygon, Some(0), &LAMP)]);
        let p = Vec3::new(0.5, 0.0, 0.0);
        let out = samples(&s, p, &opts(0.0, 0.0));
        let d = 4.25f64.sqrt();
        let plain = (2.0 / d) / 4.25;
        assert!((out[0].omega - plain * d * d / ((d + 1.0) * (d + 1.0))).abs() < 1e-15);
        // 3 m sideways is 56° off the aim: outside the 45° half-angle.
        assert!(samples(&s, Vec3::new(3.0, 0.0, 0.0), &opts(0.0, 0.0)).is_empty());
    }

    #[test]
    fn distant_source_samples_have_its_solid_angle() {
        let s = sources(vec![
            light(),
            mk(ObjType::Source, Some(0), &[0., 0., 1., 0.5]),
        ]);
        let out = samples(&s, Vec3::new(5.0, 5.0, 0.0), &opts(0.2, 0.0));
        assert_eq!(out.len(), 1);
        assert_eq!(out[0].dir, Vec3::Z);
        assert_eq!(out[0].distance, FHUGE);
        assert_eq!(out[0].omega, s[0].area);
        assert!((out[0].omega - 5.98114e-5).abs() < 1e-10);
    }

    #[test]
    fn jitter_moves_samples_within_their_cells() {
        let s = sources(vec![light(), mk(ObjType::Polygon, Some(0), &LAMP)]);
        let mut out = vec![];
        let mut zero = || 0.0;
        source_samples(&s, Vec3::ZERO, 1.0, &opts(0.0, 1.0), &mut zero, &mut Vec::new(), &mut out);
        // ξ = 0 moves the sample by +U +V: to the corner (0.5, 0.5, 2).
        assert!((out[0].dir - Vec3::new(0.5, 0.5, 2.0).normalize()).length() < 1e-12);
    }

    #[test]
    fn disk_warp_keeps_samples_inside_the_disk() {
        let mut pos = [1.0, 1.0, 0.0];
        warp_into_disk(&mut pos, SourceFlags::FLAT | SourceFlags::CIRCULAR);
        // in units of U (½√A = ½√π r): |pos|·½√π r ≤ r.
        let r = (pos[0] * pos[0] + pos[1] * pos[1]).sqrt() * 0.5 * PI.sqrt();
        assert!(r <= 1.0 + 1e-8, "{r}");
        let mut ball = [1.0, 1.0, 1.0];
        warp_into_disk(&mut ball, SourceFlags::CIRCULAR);
        let len = (ball.iter().map(|x| x * x).sum::<f64>()).sqrt() * 0.7236;
        assert!((len - 1.0).abs() < 1e-12, "{len}");
    }

    #[test]
    fn distant_hits_prefer_real_sources_over_glows_and_illums() {
        let glow = mk(ObjType::Glow, None, &[1., 1., 1., 0.]);
        let illum = mk(ObjType::Illum, None, &[1., 1., 1.]);
        let sky = |m| mk(ObjType::Source, Some(m), &[0., 0., 1., 180.]);
        let sun = |m| mk(ObjType::Source, Some(m), &[0., 0., 1., 0.5]);
        let s = sources(vec![glow, illum, light(), sky(0), sun(1), sun(2)]);
        assert_eq!(s.len(), 3);
        assert_eq!(distant_source_hit(&s, Vec3::Z, None, false), Some(2));
        assert_eq!(distant_source_hit(&s, Vec3::X, None, false), Some(0));
        assert_eq!(distant_source_hit(&s, Vec3::Z, Some(1), false), Some(1));
        assert_eq!(distant_source_hit(&s, Vec3::X, Some(1), false), None);
        assert_eq!(distant_source_hit(&s[..2], Vec3::Z, None, false), Some(0));
        assert_eq!(distant_source_hit(&s[..2], Vec3::Z, None, true), None);
        assert_eq!(distant_source_hit(&s, -Vec3::Z, None, false), None);
        assert_eq!(distant_source_hit(&s, Vec3::Z, Some(7), false), None);
    }

    /// A sample marked `inside` hits its polygon wherever its ray meets the
    /// polygon's plane: the inside test agrees on every one, for
    /// parallelograms far from the origin, skinny ones, quadrilaterals that
    /// are not quite parallelograms, jitter up to the cell edges and
    /// grazing rays.
    #[test]
    fn samples_marked_inside_are_inside_the_polygon() {
        let mut rnd = crate::geometry::testutil::uniform_sequence(11);
        let (mut marked, mut unmarked) = (0, 0);
        for case in 0..400 {
            let at = Vec3::new(rnd(), rnd(), rnd()) * if case % 3 == 0 { 2e4 } else { 10.0 };
            let u = Vec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * 4.0;
            let mut v = Vec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * 4.0;
            if case % 5 == 0 {
                v = v.normalize() * 1e-3; // a thin strip
            }
            let mut corners = [at, at + u, at + u + v, at + v];
            if case % 4 == 1 {
                // Not a parallelogram: the third corner moved (in or off the plane).
                corners[2] += Vec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * 10f64.powi(-(case % 9));
            }
            let args: Vec<f64> = corners.iter().flat_map(|c| c.to_array()).collect();
            let object = mk(ObjType::Polygon, Some(0), &args);
            let Ok(Some(crate::geometry::Shape::Polygon(poly))) = crate::geometry::Shape::from_object(&object) else { continue };
            let scene = crate::scene::Scene { objects: vec![light(), object] };
            let Ok(srcs) = crate::light::collect_sources(&scene, &|i| scene.objects[i].modifier) else { continue };
            let normal = poly.normal;
            for _ in 0..20 {
                // Points in front, some nearly in the plane (grazing rays).
                let lift = if rnd() < 0.3 { 1e-4 * rnd() } else { 3.0 * rnd() };
                let point = at + u * (3.0 * rnd() - 1.0) + v * (3.0 * rnd() - 1.0) + normal * lift * (1.0 + at.length() * 1e-3);
                for (ds, dj) in [(0.0, 0.0), (0.2, 0.0), (0.02, 1.0), (0.0, 1.0)] {
                    let mut out = vec![];
                    source_samples(&srcs, point, 1.0, &opts(ds, dj), &mut || rnd(), &mut Vec::new(), &mut out);
                    for sample in &out {
                        if !sample.inside {
                            unmarked += 1;
                            continue;
                        }
                        marked += 1;
                        if let Some(t) = crate::geometry::polygon::plane_distance(poly.normal, poly.offset, point, sample.dir, FHUGE) {
                            assert!(poly.contains(point + sample.dir * t), "case {case}: {sample:?} from {point} misses {corners:?}");
                        }
                    }
                }
            }
        }
        assert!(marked > 10_000 && unmarked > 1_000, "{marked} marked, {unmarked} not");
    }
}
