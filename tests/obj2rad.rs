//! obj2rad against real Radiance 6.0's outputs recorded in
//! tests/data/obj2rad/golden (remade by regenerate.sh there) for the OBJ
//! inputs of tests/data/obj2mesh and the mapping files of obj2rad's folder.

#[path = "wavefront_common/mod.rs"]
mod common;

use common::{compare_cases, oracle_bin, run, work_dir};

const FOLDER: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/obj2rad");

fn ours() -> &'static str {
    env!("CARGO_BIN_EXE_obj2rad")
}

#[test]
fn every_case_matches_real_obj2rad() {
    let dir = work_dir("obj2rad-cases", Some((FOLDER, &[".txt"])));
    let failures = compare_cases(ours(), "obj2rad", FOLDER, "rad", &dir);
    std::fs::remove_dir_all(&dir).ok();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn big_mesh_and_cab_match_live() {
    let Some(bin) = oracle_bin("obj2rad") else { return };
    let dir = work_dir("obj2rad-live", None);
    let cab = std::path::Path::new("/work/shared/radiance-tests/renders/cab.obj");
    if cab.exists() {
        std::fs::copy(cab, dir.join("cab.obj")).unwrap();
    }
    let real_bin = bin.join("obj2rad");
    for args in [&["big.obj"][..], &["-f", "big.obj"], &["cab.obj"], &["-n", "cab.obj"]] {
        if !dir.join(args[args.len() - 1]).exists() {
            continue;
        }
        let a = run(ours(), "obj2rad", &dir, args, None);
        let b = run(real_bin.to_str().unwrap(), "obj2rad", &dir, args, None);
        assert!(a.out == b.out && a.err == b.err && a.rc == b.rc, "{args:?} differs from real obj2rad");
    }
    std::fs::remove_dir_all(&dir).ok();
}
