//! Offline comparison of our oconv + rtrace with outputs that real Radiance
//! made earlier (tests/golden/, rebuilt by tests/golden/regenerate.sh). Needs
//! no Radiance: it passes on a fresh clone once our binaries exist. The
//! Cornell box goldens are used only when ../shared/radiance-tests is there.
//! Same tolerances as the live suite (tests/oracle_rtrace.rs); see
//! docs/oracle.md.
//!
//! ORACLE_SELF_TEST=1 (with real Radiance installed) runs real Radiance in
//! place of ours: a check that the goldens match what the harness runs;
//! ORACLE_OURS_BIN=DIR tests DIR/oconv and DIR/rtrace instead (see ours()).

#[path = "oracle/common.rs"]
mod common;

use common::*;
use std::path::{Path, PathBuf};

fn golden_dir(scene: &Scene) -> PathBuf {
    repo_root().join("tests/golden").join(&scene.name)
}

fn read_golden(path: &Path) -> Vec<[f64; 3]> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| {
        panic!(
            "golden file {} is missing ({e}); run tests/golden/regenerate.sh",
            path.display()
        )
    });
    parse_values(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn ray_count(path: &Path) -> usize {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.trim().is_empty())
        .count()
}

fn tools_under_test() -> Tools {
    ours().unwrap_or_else(|e| panic!("{e}"))
}

/// Every case of every scene has a golden with one value per ray, and every
/// scene has real oconv's octree: the goldens are in step with the scenes,
/// the ray files and tests/oracle/settings.txt.
#[test]
fn goldens_cover_every_case() {
    for scene in scenes() {
        let g = golden_dir(&scene);
        assert!(
            g.join("real.oct").is_file(),
            "{}: no real.oct in {}",
            scene.name,
            g.display()
        );
        for case in cases(&scene) {
            let values = read_golden(&g.join(format!("{}.txt", case.label)));
            let n = ray_count(case.kind.rays(&scene));
            assert_eq!(
                values.len(),
                n,
                "{} {}: golden has {} values for {n} rays",
                scene.name,
                case.label,
                values.len()
            );
            assert!(
                values.iter().flatten().any(|v| *v > 0.0),
                "{} {}: golden is all zero — a scene that is black tests nothing",
                scene.name,
                case.label
            );
        }
    }
}

/// Our oconv + our rtrace against real Radiance's values; our rtrace on
/// real oconv's octree against the same values and against itself on ours.
#[test]
fn our_rtrace_matches_goldens() {
    let ours = tools_under_test();
    let tmp = scratch("golden_rtrace");
    let mut failures = Vec::new();
    for scene in scenes() {
        let mut table = Table::default();
        let sn = scene.name.as_str();
        let g = golden_dir(&scene);
        let real_oct = g.join("real.oct");
        let our_oct = tmp.join(format!("{sn}.ours.oct"));
        let our_oct_ok = match oconv(&ours, &scene, &our_oct) {
            Ok(()) => true,
            Err(e) => {
                table.error(sn, "oconv", "our oconv", &e);
                false
            }
        };
        for case in cases(&scene) {
            let c = case.label.as_str();
            let reference = read_golden(&g.join(format!("{c}.txt")));
            let (fwd, _) = ray_bytes(case.kind.rays(&scene));
            let mut on_ours = None;
            if our_oct_ok {
                match rtrace(&ours, &scene, &case, &our_oct, &fwd) {
                    Ok(v) => {
                        table.add(
                            sn,
                            c,
                            "ours (our oct) vs golden",
                            &reference,
                            &v,
                            Criterion::Accept,
                        );
                        on_ours = Some(v);
                    }
                    Err(e) => table.error(sn, c, "our rtrace (our oct)", &e),
                }
            }
            match rtrace(&ours, &scene, &case, &real_oct, &fwd) {
                Ok(v) => {
                    table.add(
                        sn,
                        c,
                        "ours (real oct) vs golden",
                        &reference,
                        &v,
                        Criterion::Accept,
                    );
                    if let Some(o) = &on_ours {
                        table.add(
                            sn,
                            c,
                            "our rtrace: real oct = our oct",
                            o,
                            &v,
                            Criterion::Identical,
                        );
                    }
                }
                Err(e) => table.error(sn, c, "our rtrace (real oct)", &e),
            }
        }
        table.print(sn);
        failures.extend(table.failures);
    }
    let _ = std::fs::remove_dir_all(&tmp);
    assert!(
        failures.is_empty(),
        "{} comparison(s) failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// Our oconv writes the same bytes as real oconv for every scene (the
/// octree spec, /work/shared/specs/octree-file.md, was written from a
/// byte-for-byte reproduction).
#[test]
fn our_octrees_equal_real_octrees() {
    let ours = tools_under_test();
    let tmp = scratch("golden_octree");
    let mut bad = Vec::new();
    for scene in scenes() {
        let real = std::fs::read(golden_dir(&scene).join("real.oct")).unwrap();
        let out = tmp.join(format!("{}.oct", scene.name));
        match oconv(&ours, &scene, &out) {
            Ok(()) => {
                let mine = std::fs::read(&out).unwrap();
                if mine != real {
                    let at = mine
                        .iter()
                        .zip(&real)
                        .position(|(a, b)| a != b)
                        .unwrap_or(mine.len().min(real.len()));
                    bad.push(format!(
                        "{}: octrees differ from byte {at} (ours {} bytes, real {} bytes)",
                        scene.name,
                        mine.len(),
                        real.len()
                    ));
                }
            }
            Err(e) => bad.push(format!("{}: {e}", scene.name)),
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

// The statistics themselves.

#[test]
fn relative_error_uses_the_floor_near_zero() {
    // Median positive reference component is 1.0, so the floor is 0.01.
    let reference = [[1.0, 1.0, 1.0], [0.0, 0.0, 0.0], [2.0, 1.0, 0.5]];
    let test = [[1.01, 1.0, 1.0], [0.001, 0.0, 0.0], [2.0, 1.0, 0.4]];
    let (e, floor) = rel_errors(&reference, &test).unwrap();
    assert_eq!(floor, 0.01);
    assert!((e[0] - 0.01).abs() < 1e-12, "{}", e[0]);
    assert!(
        (e[1] - 0.1).abs() < 1e-12,
        "0.001 above zero is 10 % of the floor: {}",
        e[1]
    );
    assert!(
        (e[2] - 0.2).abs() < 1e-12,
        "worst component counts: {}",
        e[2]
    );
    assert!(
        rel_errors(&reference, &test[..2]).is_err(),
        "ray counts must match"
    );
    let nan = [[f64::NAN, 0.0, 0.0]; 3];
    assert!(
        rel_errors(&reference, &nan)
            .unwrap()
            .0
            .iter()
            .all(|e| e.is_infinite())
    );
}

#[test]
fn percentiles_and_criteria() {
    let sorted: Vec<f64> = (1..=100).map(|i| i as f64).collect();
    assert_eq!(percentile(&sorted, 0.5), 50.0);
    assert_eq!(percentile(&sorted, 0.95), 95.0);
    assert_eq!(percentile(&sorted, 1.0), 100.0);
    // 94 exact rays and 6 off by 10 %: p95 is 10 %, so not accepted.
    let reference = vec![[1.0; 3]; 100];
    let mut test = reference.clone();
    for t in test.iter_mut().take(6) {
        *t = [1.1; 3];
    }
    let s = stats(&reference, &test).unwrap();
    assert_eq!(s.median, 0.0);
    assert!((s.p95 - 0.1).abs() < 1e-12);
    assert_eq!(s.over5, 6);
    assert!(!Criterion::Accept.passes(&s));
    assert!(!Criterion::Identical.passes(&s));
    // 5 off by 10 %: p95 is 0, accepted, but not identical.
    test[5] = [1.0; 3];
    let s = stats(&reference, &test).unwrap();
    assert!(Criterion::Accept.passes(&s));
    assert!(!Criterion::Identical.passes(&s));
    // A last-digit difference of rtrace's %e output is identical.
    let a = parse_values("6.382601e-02\t6.038757e-02\t5.909181e-02\t\n").unwrap();
    let b = parse_values("6.382602e-02\t6.038757e-02\t5.909181e-02\t\n").unwrap();
    assert!(Criterion::Identical.passes(&stats(&a, &b).unwrap()));
    assert!(parse_values("1 2\n").is_err());
    assert!(parse_values("1 2 x\n").is_err());
}
