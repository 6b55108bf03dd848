//! Source samples against real Radiance: for a ρ = .5 Lambertian floor lit
//! by one source and nothing else, rtrace with `-ab 0 -dt 0` returns
//! ρ/π · Σ L·cosθ·ω over the samples whose ray reaches the emitting
//! surface (a sample that misses it is worth nothing). The figures were
//! produced by the real rtrace 6 with
//!
//! ```text
//! oconv S.rad > S.oct
//! echo "x y 1 0 0 -1" | rtrace -h -w -u- -ab 0 -dt 0 -dj 0 -ds DS S.oct
//! ```
//!
//! where S.rad is the scene text below (each followed by FLOOR), and the ray
//! hits the floor at (x, y, 0).

use radiance::Vec3;
use radiance::light::{LightSource, SourceSample, collect_sources, source_samples};
use radiance::render::RenderOptions;
use radiance::scene::{Location, ObjIndex, ObjType, Object, Scene};

const FLOOR: &str = "void plastic gray 0 0 5 .5 .5 .5 0 0
gray polygon floor 0 0 12 -10 -10 0  10 -10 0  10 10 0  -10 10 0";

/// The scenes: name, text, and the emitting surface's shape for hit tests.
const POLY: &str = "void light lm 0 0 3 100 100 100
lm polygon lamp 0 0 12  -.5 -.5 2  -.5 .5 2  .5 .5 2  .5 -.5 2";
const SPOT: &str = "void spotlight lm 0 0 7 100 100 100 90 0 0 -1
lm polygon lamp 0 0 12  -.5 -.5 2  -.5 .5 2  .5 .5 2  .5 -.5 2";
const TRI: &str = "void light lm 0 0 3 100 100 100
lm polygon tri 0 0 9 -.6 -.4 2  .1 .8 2  .7 -.3 2";
const PENT: &str = "void light lm 0 0 3 100 100 100
lm polygon pent 0 0 15 -.5 -.5 2  -.5 .5 2  .3 .7 2  .6 0 2  .3 -.6 2";
const SPH: &str = "void light lm 0 0 3 100 100 100
lm sphere ball 0 0 4 0 0 2 .2";
const GLOW: &str = "void glow gm 0 0 4 100 100 100 2.1
gm sphere gb 0 0 4 0 0 2 .2";
const RING: &str = "void light lm 0 0 3 100 100 100
lm ring disk 0 0 8 0 0 2 0 0 -1 0 .3";
const CYL: &str = "void light lm 0 0 3 100 100 100
lm cylinder tubel 0 0 7 -.5 0 2 .5 0 2 .05";
const SUN: &str = "void light lm 0 0 3 1e6 1e6 1e6
lm source sun 0 0 4 .3 .2 1 .5";

/// rtrace's floor radiance at (x, y, 0) for -ds 0 and -ds .2.
const ORACLE: &[(&str, [f64; 2], [f64; 2])] = &[
    (POLY, [0.5, 0.0], [3.524539, 3.321313]),
    (SPOT, [0.5, 0.0], [1.598114, 1.518516]),
    (TRI, [0.0, 0.0], [2.956044, 2.864299]),
    (TRI, [0.5, 0.0], [2.702954, 2.632870]),
    (TRI, [1.0, 0.3], [1.941743, 1.920210]),
    (PENT, [0.0, 0.0], [4.432011, 3.607707]),
    (PENT, [0.5, 0.0], [4.001090, 3.223691]),
    (PENT, [1.0, 0.3], [2.839324, 2.326559]),
    (SPH, [0.0, 0.0], [0.5000001, 0.5000001]),
    (SPH, [0.5, 0.0], [0.4565377, 0.4565377]),
    (SPH, [1.0, 0.3], [0.3483239, 0.3483239]),
    (GLOW, [0.0, 0.0], [0.5000001, 0.5000001]),
    (GLOW, [0.5, 0.0], [0.4565377, 0.4565377]),
    (GLOW, [1.0, 0.3], [0.0, 0.0]),
    (RING, [0.0, 0.0], [1.125000, 1.103174]),
    (RING, [0.5, 0.0], [0.9965400, 0.9814742]),
    (RING, [1.0, 0.3], [0.6947635, 0.6908816]),
    (CYL, [0.0, 0.0], [0.3978873, 0.3830585]),
    (CYL, [0.5, 0.0], [0.3524539, 0.3441666]),
    (CYL, [1.0, 0.3], [0.2484713, 0.2495257]),
    (SUN, [0.0, 0.0], [8.954985, 8.954985]),
    (SUN, [1.0, 0.3], [8.954985, 8.954985]),
];

/// Read the one-line primitives used here: `mod type name nS s.. nI nR r..`.
fn parse(text: &str) -> Scene {
    let mut scene = Scene::default();
    let words: Vec<&str> = text.split_whitespace().collect();
    let mut w = words.into_iter();
    while let Some(modifier) = w.next() {
        let otype = ObjType::from_name(w.next().unwrap()).unwrap();
        let name = w.next().unwrap().to_string();
        let ns: usize = w.next().unwrap().parse().unwrap();
        let sargs: Vec<String> = (0..ns).map(|_| w.next().unwrap().to_string()).collect();
        assert_eq!(w.next(), Some("0"));
        let nr: usize = w.next().unwrap().parse().unwrap();
        let rargs = (0..nr)
            .map(|_| w.next().unwrap().parse().unwrap())
            .collect();
        let modifier = scene.objects.iter().rposition(|o| o.name == modifier);
        let loc = Location::new("test.rad", 1);
        scene.objects.push(Object {
            otype,
            name: name.into(),
            modifier,
            sargs: sargs.into(),
            rargs,
            loc,
        });
    }
    scene
}

/// A surface's material: follow modifiers (and pure aliases) to the first
/// material, as Radiance's findmaterial does for these scenes.
fn material_of(scene: &Scene, obj: ObjIndex) -> Option<ObjIndex> {
    let mut m = scene.objects[obj].modifier?;
    loop {
        let o = &scene.objects[m];
        if o.otype.is_emitter() || o.otype == ObjType::Plastic {
            return Some(m);
        }
        m = o.modifier?;
    }
}

/// Whether the ray from `p` along `dir` reaches the surface `o`.
fn reaches(o: &Object, p: Vec3, dir: Vec3) -> bool {
    let a = &o.rargs;
    match o.otype {
        ObjType::Source => true,
        ObjType::Sphere => {
            let oc = p - Vec3::new(a[0], a[1], a[2]);
            let b = oc.dot(dir);
            b * b - (oc.dot(oc) - a[3] * a[3]) >= 0.0
        }
        ObjType::Cylinder => {
            // Along x at y = 0, z = 2, x in [-.5, .5] (the scene above).
            let (oy, oz) = (p.y, p.z - 2.0);
            let qa = dir.y * dir.y + dir.z * dir.z;
            let qb = oy * dir.y + oz * dir.z;
            let disc = qb * qb - qa * (oy * oy + oz * oz - a[6] * a[6]);
            disc >= 0.0 && {
                let t = (-qb - disc.sqrt()) / qa;
                (p.x + t * dir.x).abs() <= 0.5
            }
        }
        // The flat lights all lie in the plane z = 2.
        ObjType::Ring => {
            let q = p + dir * ((2.0 - p.z) / dir.z);
            q.x.hypot(q.y) <= a[7]
        }
        ObjType::Polygon => {
            let q = p + dir * ((2.0 - p.z) / dir.z);
            let v: Vec<Vec3> = a.chunks(3).map(Vec3::from_slice).collect();
            let side = |i: usize| (v[(i + 1) % v.len()] - v[i]).cross(q - v[i]).z;
            (0..v.len()).all(|i| side(i) <= 0.0) || (0..v.len()).all(|i| side(i) >= 0.0)
        }
        _ => unreachable!("not a light in these scenes"),
    }
}

fn samples(srcs: &[LightSource], point: Vec3, ds: f64) -> Vec<SourceSample> {
    let options = RenderOptions {
        source_subdivision: ds,
        direct_jitter: 0.0,
        uncorrelated: false,
        ..RenderOptions::rtrace_defaults()
    };
    let mut out = Vec::new();
    source_samples(srcs, point, 1.0, &options, &mut || 0.5, &mut Vec::new(), &mut out);
    out
}

/// ρ/π Σ L cosθ ω over the samples that reach the emitter, and the count.
fn floor_radiance(text: &str, point: Vec3, ds: f64) -> (f64, usize) {
    let scene = parse(&format!("{text}\n{FLOOR}"));
    let srcs = collect_sources(&scene, &|i| material_of(&scene, i)).unwrap();
    assert_eq!(srcs.len(), 1);
    let src = &srcs[0];
    let lum = scene.objects[src.material].rargs[0];
    let out = samples(&srcs, point, ds);
    let sum: f64 = out
        .iter()
        .filter(|s| reaches(&scene.objects[src.obj], point, s.dir))
        .map(|s| lum * s.dir.z * s.omega)
        .sum();
    (0.5 / std::f64::consts::PI * sum, out.len())
}

#[test]
fn floor_radiance_matches_rtrace() {
    let mut failures = vec![];
    for (text, [x, y], expected) in ORACLE {
        for (ds, want) in [0.0, 0.2].into_iter().zip(expected) {
            let (got, _) = floor_radiance(text, Vec3::new(*x, *y, 0.0), ds);
            // rtrace prints 7 digits and accumulates in single precision.
            if (got - want).abs() > 1e-6 * want.max(1.0) {
                let name = text.lines().nth(1).unwrap();
                failures.push(format!("{name} at ({x},{y}) -ds {ds}: {got:.7} vs {want}"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn sample_counts_follow_the_partition_rules() {
    let p = Vec3::new(0.5, 0.0, 0.0);
    // -ds 0: one sample; -ds .2 at 2 m: 4 × 4 cells (§3.10 measured: 16).
    assert_eq!(floor_radiance(POLY, p, 0.0).1, 1);
    assert_eq!(floor_radiance(POLY, p, 0.2).1, 16);
    // Spheres and distant sources are never split.
    assert_eq!(floor_radiance(SPH, p, 0.2).1, 1);
    assert_eq!(floor_radiance(SUN, p, 0.2).1, 1);
    // Cylinders split along their axis only.
    assert_eq!(floor_radiance(CYL, Vec3::ZERO, 0.2).1, 4);
    // Beyond the glow's reach no sample survives.
    assert_eq!(floor_radiance(GLOW, Vec3::new(1.0, 0.3, 0.0), 0.0).1, 0);
}
