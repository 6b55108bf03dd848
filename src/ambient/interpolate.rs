//! Interpolation and extrapolation of cached values with their gradients
//! (`ambient-file.md` §6.2 and §6.4; Radiance's ambient.c `sumambient`,
//! `extambient`, `plugaleak`).

use crate::ambient::cache::{AmbientCache, Node, OCT_SCALE};
use crate::ambient::record::AmbientRecord;
use crate::{Color, Vec3, FTINY};

/// Smallest and largest extrapolation factor.
const MIN_FACTOR: f64 = 0.05;
const MAX_FACTOR: f64 = 20.0;
/// The direction test's base angle, 10°.
const MIN_ANGLE: f64 = 10.0 * std::f64::consts::PI / 180.0;

/// Where a value is wanted.
#[derive(Clone, Copy, Debug)]
pub struct Query {
    /// The ray's hit point.
    pub point: Vec3,
    /// The ray's (unperturbed, oriented) surface normal.
    pub ray_normal: Vec3,
    /// The shading normal the value is for (perturbed; reversed for the
    /// transmitted side).
    pub normal: Vec3,
    /// Current ambient depth (0 for the first diffuse bounce).
    pub level: u8,
    /// The weight of the ray that hit.
    pub weight: f64,
}

/// The value of record `rec` moved to point `pv` and normal `nv` with its
/// gradients (`extambient`): None when the factor falls to the 0.05 floor.
/// Without gradients the value is used as is.
pub fn extrapolate(rec: &AmbientRecord, pv: Vec3, nv: Vec3, gradients: bool) -> Option<Color> {
    if !gradients {
        return Some(rec.value);
    }
    let u = rec.u;
    let v = rec.v();
    let mut f = 1.0;
    f += (pv - rec.pos).dot(u * rec.pos_gradient[0] + v * rec.pos_gradient[1]);
    f += rec.normal.cross(nv).dot(u * rec.dir_gradient[0] + v * rec.dir_gradient[1]);
    let f = f.clamp(MIN_FACTOR, MAX_FACTOR);
    if f > MIN_FACTOR { Some(rec.value * f) } else { None }
}

/// A test ray for a possible light leak: is there an opaque surface
/// between `org` and `org + dir·dist`?
pub type LeakTest<'a> = dyn FnMut(Vec3, Vec3, f64) -> bool + 'a;

/// Should record `rec` be rejected because an occluder it saw may lie
/// between it and the query point (`plugaleak`)? `angle` is the query's
/// azimuth around the record, from u toward v.
fn leaks(q: &Query, rec: &AmbientRecord, angle: f64, occluded: &mut LeakTest) -> bool {
    const COS70_SQ: f64 = 0.1169778;
    let angle = if angle < 0.0 { angle + 2.0 * std::f64::consts::PI } else { angle };
    let bit = ((angle * (16.0 / std::f64::consts::PI)) as u32) & 31;
    if rec.corral >> bit & 1 == 0 {
        return false;
    }
    // Aim 20° above the query's tangent plane, along the record's normal.
    let vdif = rec.pos - q.point;
    let normdot = rec.normal.dot(q.ray_normal);
    let ndotd = vdif.dot(q.ray_normal);
    let nadotd = vdif.dot(rec.normal);
    let a = normdot * normdot - COS70_SQ;
    let b = 2.0 * (normdot * ndotd - nadotd * COS70_SQ);
    let c = ndotd * ndotd - vdif.dot(vdif) * COS70_SQ;
    let (t, n) = crate::geometry::quadratic(a, b, c);
    if n != 2 {
        return true;
    }
    if t[1] <= FTINY {
        return false;
    }
    let d = vdif + rec.normal * t[1];
    let len = d.length();
    occluded(q.point, d / len, len)
}

/// Weighted sum of the usable records around the query (`sumambient`):
/// adds Σ w·value to `acc` and returns Σ w.
pub fn sum_ambient(cache: &AmbientCache, q: &Query, acc: &mut Color, occluded: &mut LeakTest) -> f64 {
    sum_node(cache, &cache.root, cache.cube_origin, cache.cube_size, q, acc, occluded)
}

fn sum_node(
    cache: &AmbientCache,
    node: &Node,
    c0: Vec3,
    s: f64,
    q: &Query,
    acc: &mut Color,
    occluded: &mut LeakTest,
) -> f64 {
    let aa = cache.accuracy;
    let mut wsum = 0.0;
    if let Some(kids) = node.kids.get() {
        let s = s * 0.5;
        for (i, kid) in kids.iter().enumerate() {
            let mut ck0 = c0;
            let mut inside = true;
            for j in 0..3 {
                if i & (1 << j) != 0 {
                    ck0[j] += s;
                }
                if q.point[j] < ck0[j] - OCT_SCALE * s || q.point[j] > ck0[j] + (1.0 + OCT_SCALE) * s {
                    inside = false;
                    break;
                }
            }
            if inside {
                wsum += sum_node(cache, kid, ck0, s, q, acc, occluded);
            }
        }
        if wsum >= 0.05 && s * aa > cache.min_radius {
            return wsum;
        }
    }
    let list = node.records.load();
    let sgn = if q.ray_normal.dot(q.normal) < 0.0 { -1.0 } else { 1.0 };
    let mut max_angle = MIN_ANGLE + aa;
    if let Some(first) = list.first() {
        if first.level <= q.level && q.weight < 0.6 {
            max_angle = (max_angle - std::f64::consts::FRAC_PI_2) * q.weight.powf(0.13) + std::f64::consts::FRAC_PI_2;
        }
    }
    for rec in list.iter() {
        // Level test: the list is sorted, so stop at the first deeper value.
        if rec.level > q.level || (rec.level == q.level && rec.weight < 0.9 * q.weight) {
            break;
        }
        // Direction test with the unperturbed normal.
        let d = sgn * rec.normal.dot(q.ray_normal);
        if d <= 0.0 {
            continue;
        }
        // 2 − 2d, at least 0: a normal whose rounded self-dot is 1 + 2⁻⁵²
        // (e.g. (cos 15°, sin 15°, 0)) would make the hat weight NaN and
        // the whole sum with it. Radiance's records hold quantized normals
        // (encodedir), whose dot with the ray's stays below 1.
        let delta_r2 = (2.0 - 2.0 * d).max(0.0);
        if delta_r2 >= max_angle * max_angle {
            continue;
        }
        // Behind test.
        let ck0 = q.point - rec.pos;
        let t = ck0.dot(rec.normal);
        if t < -cache.min_radius * aa {
            continue;
        }
        let t = t / rec.radius[0];
        let mut delta_t2 = t * t;
        if delta_t2 >= aa * aa {
            continue;
        }
        // Elliptical radii.
        let u = ck0.dot(rec.u);
        let v = ck0.dot(rec.v());
        delta_t2 += (u / rec.radius[0]).powi(2) + (v / rec.radius[1]).powi(2);
        if delta_t2 >= aa * aa {
            continue;
        }
        if rec.corral != 0 && leaks(q, rec, v.atan2(u), occluded) {
            continue;
        }
        let Some(val) = extrapolate(rec, q.point, q.normal, !cache.no_gradients) else { continue };
        let w = (1.0 - delta_r2.sqrt() / max_angle) * (1.0 - delta_t2.sqrt() / aa);
        *acc += val * w;
        wsum += w;
    }
    wsum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Record A of ambient-file.md §8.3 (as rtrace read it back).
    fn record_a() -> AmbientRecord {
        AmbientRecord {
            pos: Vec3::new(1.0, 1.0, 0.0011),
            normal: Vec3::Z,
            u: Vec3::X,
            level: 0,
            weight: 1.0,
            radius: [0.5, 1.0],
            pos_gradient: [0.1, -0.2],
            dir_gradient: [0.3, 0.1],
            corral: 0,
            value: Color::splat(0.250977),
        }
    }

    fn cache() -> AmbientCache {
        AmbientCache::new(Vec3::new(-1e-5, -1e-5, -0.50001), 4.00002, 0.2, 32, false)
    }

    fn lookup(c: &AmbientCache, p: Vec3, n: Vec3) -> Option<f64> {
        let q = Query { point: p, ray_normal: n, normal: n, level: 0, weight: 1.0 };
        let mut acc = Color::ZERO;
        let w = sum_ambient(c, &q, &mut acc, &mut |_, _, _| false);
        (w > FTINY).then(|| acc.x / w)
    }

    #[test]
    fn single_record_matches_rtrace() {
        let c = cache();
        c.add_loaded(record_a());
        let z = 0.0011;
        let cases = [
            (Vec3::new(1.0, 1.0, z), Some(0.250977)),
            (Vec3::new(1.05, 1.0, z), Some(0.252231)),
            (Vec3::new(1.09, 1.0, z), Some(0.253235)),
            (Vec3::new(1.11, 1.0, z), None),
            (Vec3::new(1.0, 1.19, z), Some(0.241440)),
            (Vec3::new(1.0, 1.21, z), None),
            (Vec3::new(1.06, 1.12, z), Some(0.246459)),
            (Vec3::new(1.07, 1.15, z), None),
            (Vec3::new(1.0, 1.0, 0.1001), Some(0.250977)),
            (Vec3::new(1.0, 1.0, -0.0288), None),
        ];
        for (p, want) in cases {
            let got = lookup(&c, p, Vec3::Z);
            match (got, want) {
                (Some(g), Some(w)) => assert!((g - w).abs() < 2e-6, "{p}: {g} vs {w}"),
                (None, None) => {}
                _ => panic!("{p}: {got:?} vs {want:?}"),
            }
        }
        // Tilted query normals (input point (1,1,0.001): rtrace -I adds 1e-4 along n).
        let tilt = |x: f64, y: f64| Vec3::new(x, y, (1.0 - x * x - y * y).sqrt());
        let n = tilt(0.2f64.sin(), 0.0);
        assert!((lookup(&c, Vec3::new(1.0, 1.0, 0.001) + n * 1e-4, n).unwrap() - 0.255963).abs() < 2e-6);
        let n = tilt(0.0, 0.35f64.sin());
        assert!((lookup(&c, Vec3::new(1.0, 1.0, 0.001) + n * 1e-4, n).unwrap() - 0.225157).abs() < 2e-6);
        let n = tilt(0.0, 0.38f64.sin());
        assert!(lookup(&c, Vec3::new(1.0, 1.0, 0.001) + n * 1e-4, n).is_none());
    }

    #[test]
    fn three_records_match_rtrace() {
        let c = cache();
        // Values as rtrace read them back through the file's RGBE bytes.
        let a = AmbientRecord { radius: [1.0, 1.0], pos_gradient: [0.0; 2], dir_gradient: [0.0; 2], ..record_a() };
        let b = AmbientRecord {
            pos: Vec3::new(1.1, 1.0, 0.0011),
            normal: Vec3::new(0.1f64.sin(), 0.0, 0.1f64.cos()),
            u: Vec3::Y,
            radius: [1.0, 1.0],
            pos_gradient: [0.3, 0.0],
            dir_gradient: [0.0, 0.2],
            value: Color::splat(0.501953),
            ..record_a()
        };
        let cc = AmbientRecord {
            pos: Vec3::new(1.05, 1.05, 0.0011),
            weight: 0.8,
            radius: [0.8, 1.0],
            pos_gradient: [0.0; 2],
            dir_gradient: [0.0; 2],
            value: Color::splat(0.125488),
            ..record_a()
        };
        for r in [a, b, cc] {
            c.add_loaded(r);
        }
        let z = 0.0011;
        for (p, want) in [((1.03, 1.0), 0.341125), ((1.07, 1.0), 0.373808), ((1.05, 1.02), 0.358405)] {
            let got = lookup(&c, Vec3::new(p.0, p.1, z), Vec3::Z).unwrap();
            assert!((got - want).abs() < 1e-4 * want, "{p:?}: {got} vs {want}");
        }
    }

    /// A rotated normal whose dot with itself rounds to 1 + 2⁻⁵²: the record
    /// still serves a query at its own point and normal (it used to give a
    /// NaN weight, so every hit on such a wall computed a new record).
    #[test]
    fn a_normal_whose_self_dot_exceeds_one_is_still_usable() {
        let n = Vec3::new(0.9659258262826133, 0.2588190451266117, 0.0);
        assert!(n.dot(n) > 1.0);
        let c = cache();
        let u = Vec3::new(-n.y, n.x, 0.0);
        let p = Vec3::new(1.0, 1.0, 1.0);
        c.add_loaded(AmbientRecord { pos: p, normal: n, u, radius: [0.5, 0.5], ..record_a() });
        let got = lookup(&c, p, n).expect("the record covers its own point");
        assert!((got - 0.250977).abs() < 1e-12, "{got}");
    }

    #[test]
    fn no_gradients_uses_the_plain_value() {
        let c = AmbientCache::new(Vec3::new(-1e-5, -1e-5, -0.50001), 4.00002, 0.2, 32, true);
        c.add_loaded(record_a());
        let got = lookup(&c, Vec3::new(1.05, 1.0, 0.0011), Vec3::Z).unwrap();
        assert!((got - 0.250977).abs() < 1e-12);
    }

    #[test]
    fn corral_sector_triggers_leak_test() {
        let c = cache();
        c.add_loaded(AmbientRecord { corral: 1, ..record_a() }); // sector 0: toward +u
        let q = |p: Vec3| Query { point: p, ray_normal: Vec3::Z, normal: Vec3::Z, level: 0, weight: 1.0 };
        let mut acc = Color::ZERO;
        let mut tests = 0;
        // Query on the +u side: the leak test runs; an occluder rejects.
        let w = sum_ambient(&c, &q(Vec3::new(1.05, 1.001, 0.0011)), &mut acc, &mut |o, d, l| {
            tests += 1;
            assert!(d.z > 0.0 && l > 0.0 && (o.x - 1.05).abs() < 1e-12);
            true
        });
        assert_eq!((tests, w), (1, 0.0));
        // On the −u side the sector bit is clear: no test.
        let w = sum_ambient(&c, &q(Vec3::new(0.95, 1.0, 0.0011)), &mut acc, &mut |_, _, _| panic!("no test expected"));
        assert!(w > 0.0);
    }
}
