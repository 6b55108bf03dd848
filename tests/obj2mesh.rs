//! obj2mesh against real Radiance 6.0's outputs recorded in
//! tests/data/obj2mesh/golden (remade by regenerate.sh there): the .rtm
//! bytes, the messages and the exit code of every case in cases.txt; the
//! output-file form; Radiance's cab.obj; and, when the oracle is installed,
//! real getinfo and rtrace reading our meshes.

#[path = "wavefront_common/mod.rs"]
mod common;

use std::path::Path;
use std::process::{Command, Stdio};

use common::{compare_cases, golden, oracle_bin, run, work_dir, INPUTS};

const SHARED: &str = "/work/shared/radiance-tests/renders";

fn ours() -> &'static str {
    env!("CARGO_BIN_EXE_obj2mesh")
}

#[test]
fn every_case_matches_real_obj2mesh() {
    let dir = work_dir("obj2mesh-cases", None);
    let failures = compare_cases(ours(), "obj2mesh", INPUTS, "rtm", &dir);
    std::fs::remove_dir_all(&dir).ok();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn output_file_has_the_same_bytes_as_standard_output() {
    let dir = work_dir("obj2mesh-outfile", None);
    let r = run(ours(), "obj2mesh", &dir, &["-a", "mats.mat", "mats.obj", "out.rtm"], None);
    assert_eq!(r.rc, 0, "{}", r.err);
    assert!(r.out.is_empty());
    assert_eq!(std::fs::read(dir.join("out.rtm")).unwrap(), golden(INPUTS, "mats", "rtm"));
    // A late error still leaves the header in the file, as real obj2mesh's.
    let r = run(ours(), "obj2mesh", &dir, &["-a", "mats.mat", "voidmix.obj", "void.rtm"], None);
    assert_eq!(r.rc, 1);
    assert_eq!(std::fs::read(dir.join("void.rtm")).unwrap(), golden(INPUTS, "voidmix", "rtm"));
    std::fs::remove_dir_all(&dir).ok();
}

/// Cut a mesh file around its scene section's type table.
fn around_type_table(b: &[u8]) -> (&[u8], &[u8]) {
    let start = b.windows(13).position(|w| w == b"polygon\0cone\0").unwrap();
    let end = start + b[start..].windows(2).position(|w| w == b"\0\0").unwrap() + 2;
    (&b[..start], &b[end..])
}

#[test]
fn cab_obj_matches_the_reference_mesh() {
    if !Path::new(SHARED).join("cab.obj").exists() {
        eprintln!("notice: {SHARED} absent; skipping cab.obj");
        return;
    }
    let dir = std::env::temp_dir().join(format!("obj2mesh-cab-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(Path::new(SHARED).join("cab.obj"), dir.join("cab.obj")).unwrap();
    let r = run(ours(), "obj2mesh", &dir, &["-w", "cab.obj"], None);
    assert_eq!(r.rc, 0, "{}", r.err);
    // The reference was written by a Radiance 5 obj2mesh, whose type table
    // lacks 6.0's WGMDfunc and spectral types; all else must be equal.
    let reference = std::fs::read(Path::new(SHARED).join("ref/cab.rtm")).unwrap();
    assert_eq!(around_type_table(&r.out), around_type_table(&reference));
    assert_ne!(r.out, reference, "the reference is expected to carry 5.x's type table");
    if let Some(bin) = oracle_bin("obj2mesh") {
        let real = run(bin.join("obj2mesh").to_str().unwrap(), "obj2mesh", &dir, &["-w", "cab.obj"], None);
        assert_eq!(r.out, real.out, "cab.obj: real obj2mesh 6.0 differs");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Real oconv and rtrace on a scene placing `rtm`; the rtrace output.
fn trace_mesh(bin: &Path, dir: &Path, rtm: &str) -> Vec<u8> {
    use std::io::Write;
    let lib = bin.parent().unwrap().join("lib");
    let scene = format!(
        "void plastic gray 0 0 5 .6 .6 .6 0 0\ngray mesh m 1 {rtm} 0 0\nvoid light l 0 0 3 50 50 50\nl sphere s 0 0 4 2 3 20 1\n"
    );
    std::fs::write(dir.join("scene.rad"), scene).unwrap();
    let oct = Command::new(bin.join("oconv")).arg("scene.rad").current_dir(dir).output().unwrap();
    assert!(oct.status.success(), "{}", String::from_utf8_lossy(&oct.stderr));
    std::fs::write(dir.join("scene.oct"), &oct.stdout).unwrap();
    let mut child = Command::new(bin.join("rtrace"))
        .args(["-h", "-ab", "0", "-ovnL", "scene.oct"])
        .current_dir(dir)
        .env("RAYPATH", format!(".:{}", lib.display()))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let rays = "1 1 30 0 0 -1\n2.5 0.3 30 0 0 -1\n0.5 3.5 30 0 0 -1\n3 0 0.3 -1 0 0\n0.3 0.2 30 0 0 -1\n";
    child.stdin.take().unwrap().write_all(rays.as_bytes()).unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success());
    o.stdout
}

#[test]
fn real_radiance_reads_our_meshes() {
    let Some(bin) = oracle_bin("obj2mesh") else { return };
    let dir = work_dir("obj2mesh-oracle", None);
    let cases: [(&str, &[&str]); 3] =
        [("smooth", &["smooth.obj"]), ("mats", &["-a", "mats.mat", "mats.obj"]), ("medium", &["-n", "3", "medium.obj"])];
    for (name, args) in cases {
        let r = run(ours(), "obj2mesh", &dir, args, None);
        assert_eq!(r.rc, 0, "{name}: {}", r.err);
        std::fs::write(dir.join(format!("{name}.rtm")), &r.out).unwrap();
        let info = Command::new(bin.join("getinfo")).arg("-d").arg(dir.join(format!("{name}.rtm"))).output().unwrap();
        assert!(info.status.success(), "{name}: getinfo -d: {}", String::from_utf8_lossy(&info.stderr));
        let real = run(bin.join("obj2mesh").to_str().unwrap(), "obj2mesh", &dir, args, None);
        std::fs::write(dir.join(format!("{name}_real.rtm")), &real.out).unwrap();
        let ours = trace_mesh(&bin, &dir, &format!("{name}.rtm"));
        let theirs = trace_mesh(&bin, &dir, &format!("{name}_real.rtm"));
        assert_eq!(ours, theirs, "{name}: rtrace differs");
        let hits = ours.split(|&b| b == b'\n').filter(|l| !l.ends_with(b"1.000000e+10\t")).count();
        assert!(hits > 1, "{name}: no ray hit the mesh:\n{}", String::from_utf8_lossy(&ours));
    }
    std::fs::remove_dir_all(&dir).ok();
}
