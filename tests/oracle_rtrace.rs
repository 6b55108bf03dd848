//! Live comparison of our oconv + rtrace with real Radiance 6 (the oracle).
//!
//! Runs only when real Radiance is installed (RADIANCE_ORACLE_BIN, or the
//! cache folder ../shared/tools/radiance-oracle installs into); otherwise it
//! prints "skipping: real Radiance not installed" and passes. For each scene
//! of radiance-scenes/ and for Radiance's Cornell box (../shared), and for
//! each deterministic setting of tests/oracle/settings.txt, with camera rays
//! (-ov) and irradiance points (-I), it checks:
//!   * real rtrace gives identical values with the rays in reverse order
//!     (so the setting does not depend on the random-number stream and a
//!     tight comparison is meaningful);
//!   * our rtrace on our octree, and on real oconv's, against real rtrace on
//!     real oconv's octree: median ≤ 1 %, p95 ≤ 5 % per-ray relative error;
//!   * crossing octrees: real rtrace on our octree = real rtrace on real
//!     octree, our rtrace on real octree = our rtrace on our octree.
//! It prints a table per scene. See docs/oracle.md.
//!
//! ORACLE_SELF_TEST=1 puts real Radiance in place of ours, ORACLE_OURS_BIN=DIR
//! the oconv and rtrace of DIR: checks of the harness itself (see ours()).
//!
//!   cargo test --release --test oracle_rtrace -- --nocapture

#[path = "oracle/common.rs"]
mod common;

use common::*;

#[test]
fn rtrace_matches_real_radiance() {
    let Some(real) = oracle() else {
        println!("skipping: real Radiance not installed");
        return;
    };
    let ours = match ours() {
        Ok(t) => t,
        Err(e) => panic!("real Radiance is installed but {e}"),
    };
    println!(
        "oracle: {}\nours:   {}\nrelative error per ray = max over RGB of |x-ref|/max(|ref|, floor), \
         floor = {FLOOR_FRACTION} x median positive reference value; accept median <= {MEDIAN_LIMIT}, \
         p95 <= {P95_LIMIT}; identical = max <= {IDENTICAL_LIMIT:e}",
        real.rtrace.display(),
        ours.rtrace.display()
    );
    let tmp = scratch("oracle_rtrace");
    let mut failures = Vec::new();
    for scene in scenes() {
        let mut table = Table::default();
        let sn = scene.name.as_str();
        let real_oct = tmp.join(format!("{sn}.real.oct"));
        let our_oct = tmp.join(format!("{sn}.ours.oct"));
        if let Err(e) = oconv(&real, &scene, &real_oct) {
            table.error(sn, "oconv", "real oconv", &e);
            table.print(sn);
            failures.extend(table.failures);
            continue;
        }
        let our_oct_ok = match oconv(&ours, &scene, &our_oct) {
            Ok(()) => true,
            Err(e) => {
                table.error(sn, "oconv", "our oconv", &e);
                false
            }
        };
        for case in cases(&scene) {
            let c = case.label.as_str();
            let (fwd, rev) = ray_bytes(case.kind.rays(&scene));
            let reference = match rtrace(&real, &scene, &case, &real_oct, &fwd) {
                Ok(v) => v,
                Err(e) => {
                    table.error(sn, c, "real rtrace", &e);
                    continue;
                }
            };
            match rtrace(&real, &scene, &case, &real_oct, &rev) {
                Ok(mut v) => {
                    v.reverse();
                    table.add(
                        sn,
                        c,
                        "real: reversed ray order",
                        &reference,
                        &v,
                        Criterion::Identical,
                    );
                }
                Err(e) => table.error(sn, c, "real rtrace, reversed", &e),
            }
            let mut ours_on_ours = None;
            if our_oct_ok {
                match rtrace(&ours, &scene, &case, &our_oct, &fwd) {
                    Ok(v) => {
                        table.add(
                            sn,
                            c,
                            "ours (our oct) vs real",
                            &reference,
                            &v,
                            Criterion::Accept,
                        );
                        ours_on_ours = Some(v);
                    }
                    Err(e) => table.error(sn, c, "our rtrace (our oct)", &e),
                }
                match rtrace(&real, &scene, &case, &our_oct, &fwd) {
                    Ok(v) => table.add(
                        sn,
                        c,
                        "real rtrace: our oct = real oct",
                        &reference,
                        &v,
                        Criterion::Identical,
                    ),
                    Err(e) => table.error(sn, c, "real rtrace on our octree", &e),
                }
            }
            match rtrace(&ours, &scene, &case, &real_oct, &fwd) {
                Ok(v) => {
                    table.add(
                        sn,
                        c,
                        "ours (real oct) vs real",
                        &reference,
                        &v,
                        Criterion::Accept,
                    );
                    if let Some(o) = &ours_on_ours {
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
