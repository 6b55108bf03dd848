//! Shapes against real Radiance: every `tests/data/geometry/*.golden` holds
//! one object and rays traced by rtrace `-ab 0 -oLN` on a one-object octree
//! (see regenerate.sh / gen.py there). Each ray's distance must match within
//! 1e-6 relative and its geometric normal within 1e-6; misses must miss.

use std::path::Path;

use radiance::Vec3;
use radiance::accel::Bvh;
use radiance::geometry::Shape;
use radiance::scene::{Location, ObjType, Object};

/// `void type name 0 0 n args...`, parsed by hand.
fn parse_object(line: &str) -> Object {
    let w: Vec<&str> = line.split_whitespace().collect();
    assert_eq!(w[0], "void");
    assert_eq!((w[3], w[4]), ("0", "0"));
    let n: usize = w[5].parse().unwrap();
    let rargs: Vec<f64> = w[6..].iter().map(|x| x.parse().unwrap()).collect();
    assert_eq!(rargs.len(), n);
    Object {
        otype: ObjType::from_name(w[1]).unwrap(),
        name: w[2].into(),
        modifier: None,
        sargs: Box::default(),
        rargs,
        loc: Location::new("shapes.rad", 0),
    }
}

struct Case {
    obj: Object,
    rays: Vec<[f64; 10]>,
}

fn load() -> Vec<Case> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/geometry");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "golden"))
        .collect();
    names.sort();
    assert!(names.len() >= 20, "golden files missing in {}", dir.display());
    names
        .iter()
        .map(|p| {
            let text = std::fs::read_to_string(p).unwrap();
            let mut lines = text.lines();
            let obj = parse_object(lines.next().unwrap().strip_prefix("#obj ").unwrap());
            let rays = lines
                .map(|l| {
                    let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
                    v.try_into().unwrap()
                })
                .collect();
            Case { obj, rays }
        })
        .collect()
}

#[test]
fn shapes_match_rtrace() {
    let mut failures = vec![];
    let (mut nhit, mut nmiss) = (0, 0);
    for case in load() {
        let shape = Shape::from_object(&case.obj).unwrap().unwrap();
        for r in &case.rays {
            let org = Vec3::new(r[0], r[1], r[2]);
            let dir = Vec3::new(r[3], r[4], r[5]).normalize();
            let want_t = r[6];
            let want_n = Vec3::new(r[7], r[8], r[9]);
            let got = shape.intersect(org, dir, f64::INFINITY);
            match (got, want_t < 1e9) {
                (None, false) => nmiss += 1,
                (Some(t), true) => {
                    nhit += 1;
                    let n = shape.normal_at(org + dir * t);
                    let dt = (t - want_t).abs() / want_t.max(1.0);
                    if dt > 1e-6 || (n - want_n).length() > 1e-6 {
                        failures.push(format!("{}: ray {r:?}: t {t} normal {n}", case.obj.name));
                    }
                }
                (g, _) => failures.push(format!("{}: ray {r:?}: got {g:?}, rtrace {want_t}", case.obj.name)),
            }
        }
    }
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
    assert!(nhit > 1500 && nmiss > 800, "hits {nhit} misses {nmiss}");
}

/// The same rays through a BVH holding all the golden objects at once,
/// each shifted far apart so only its own object can be hit.
#[test]
fn bvh_matches_rtrace() {
    let cases = load();
    let mut shapes = vec![];
    let mut offsets = vec![];
    for (i, case) in cases.iter().enumerate() {
        let off = Vec3::new(100.0 * i as f64, -50.0 * i as f64, 25.0);
        let mut obj = case.obj.clone();
        shift(&mut obj, off);
        shapes.push((3 * i, Shape::from_object(&obj).unwrap().unwrap()));
        offsets.push(off);
    }
    let bvh = Bvh::build(shapes);
    for (i, case) in cases.iter().enumerate() {
        for r in &case.rays {
            let org = Vec3::new(r[0], r[1], r[2]) + offsets[i];
            let dir = Vec3::new(r[3], r[4], r[5]).normalize();
            // Rays that miss their object may go on to another one: cap the
            // distance to keep the comparison to this object.
            let h = bvh.closest_hit(org, dir, 60.0, &radiance::accel::bvh::PLAIN);
            if r[6] < 1e9 {
                let h = h.unwrap_or_else(|| panic!("{}: lost hit {r:?}", case.obj.name));
                assert_eq!(h.obj, 3 * i);
                assert!((h.t - r[6]).abs() <= 1e-6 * r[6].max(1.0), "{}: {} vs {}", case.obj.name, h.t, r[6]);
            } else {
                assert!(h.is_none(), "{}: spurious hit {h:?} for {r:?}", case.obj.name);
            }
        }
    }
}

/// Translate an object's points (not ring normals or radii).
fn shift(obj: &mut Object, off: Vec3) {
    let a = &mut obj.rargs;
    let points = match obj.otype {
        ObjType::Sphere | ObjType::Bubble | ObjType::Ring => 1,
        ObjType::Polygon => a.len() / 3,
        _ => 2,
    };
    for p in 0..points {
        for k in 0..3 {
            a[3 * p + k] += off[k];
        }
    }
}
