//! obj2mesh against real Radiance 6.0's outputs recorded in
//! tests/data/obj2mesh/golden (remade by regenerate.sh there): the .rtm
//! bytes, the messages and the exit code of every case in cases.txt; the
//! output-file form; Radiance's cab.obj; and, when the oracle is installed,
//! real getinfo and rtrace reading our meshes.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/obj2mesh");
const SHARED: &str = "/work/shared/radiance-tests/renders";

fn ours() -> &'static str {
    env!("CARGO_BIN_EXE_obj2mesh")
}

fn gunzip(path: &Path) -> Vec<u8> {
    let f = std::fs::File::open(path).unwrap();
    let mut out = Vec::new();
    flate2::read::GzDecoder::new(f).read_to_end(&mut out).unwrap();
    out
}

/// A scratch directory with the inputs, the .gz ones unpacked.
fn work_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("obj2mesh-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for e in std::fs::read_dir(DATA).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        if name.ends_with(".obj") || name.ends_with(".mat") {
            std::fs::copy(&p, dir.join(&name)).unwrap();
        } else if let Some(stem) = name.strip_suffix(".obj.gz") {
            std::fs::write(dir.join(format!("{stem}.obj")), gunzip(&p)).unwrap();
        }
    }
    dir
}

struct Run {
    out: Vec<u8>,
    err: String,
    rc: i32,
}

fn run(bin: &str, dir: &Path, args: &[&str], stdin: Option<&str>) -> Run {
    let input = match stdin {
        Some(f) => Stdio::from(std::fs::File::open(dir.join(f)).unwrap()),
        None => Stdio::null(),
    };
    let o = Command::new(bin).args(args).current_dir(dir).env("RAYPATH", ".").stdin(input).output().unwrap();
    Run { out: o.stdout, err: String::from_utf8_lossy(&o.stderr).into_owned(), rc: o.status.code().unwrap_or(-1) }
}

struct Case {
    name: String,
    stdin: Option<String>,
    args: Vec<String>,
}

fn cases() -> Vec<Case> {
    let text = std::fs::read_to_string(format!("{DATA}/cases.txt")).unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split('|').map(str::trim).collect();
            Case {
                name: f[0].to_string(),
                stdin: (f[1] != "-").then(|| f[1].to_string()),
                args: f[2].split_whitespace().map(String::from).collect(),
            }
        })
        .collect()
}

fn golden_rtm(name: &str) -> Vec<u8> {
    let gz = PathBuf::from(format!("{DATA}/golden/{name}.rtm.gz"));
    if gz.exists() {
        gunzip(&gz)
    } else {
        std::fs::read(format!("{DATA}/golden/{name}.rtm")).unwrap()
    }
}

#[test]
fn every_case_matches_real_obj2mesh() {
    let dir = work_dir("cases");
    let mut failures = Vec::new();
    for c in cases() {
        let args: Vec<&str> = c.args.iter().map(String::as_str).collect();
        let r = run(ours(), &dir, &args, c.stdin.as_deref());
        let err = std::fs::read_to_string(format!("{DATA}/golden/{}.err", c.name)).unwrap();
        let rc: i32 = std::fs::read_to_string(format!("{DATA}/golden/{}.rc", c.name)).unwrap().trim().parse().unwrap();
        if r.out != golden_rtm(&c.name) {
            failures.push(format!("{}: .rtm bytes differ", c.name));
        }
        if r.err != err {
            failures.push(format!("{}: messages differ:\nours:\n{}real:\n{}", c.name, r.err, err));
        }
        if r.rc != rc {
            failures.push(format!("{}: exit code {} (real {rc})", c.name, r.rc));
        }
    }
    std::fs::remove_dir_all(&dir).ok();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn output_file_has_the_same_bytes_as_standard_output() {
    let dir = work_dir("outfile");
    let r = run(ours(), &dir, &["-a", "mats.mat", "mats.obj", "out.rtm"], None);
    assert_eq!(r.rc, 0, "{}", r.err);
    assert!(r.out.is_empty());
    assert_eq!(std::fs::read(dir.join("out.rtm")).unwrap(), golden_rtm("mats"));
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
    let r = run(ours(), &dir, &["-w", "cab.obj"], None);
    assert_eq!(r.rc, 0, "{}", r.err);
    // The reference was written by a Radiance 5 obj2mesh, whose type table
    // lacks 6.0's WGMDfunc and spectral types; all else must be equal.
    let reference = std::fs::read(Path::new(SHARED).join("ref/cab.rtm")).unwrap();
    assert_eq!(around_type_table(&r.out), around_type_table(&reference));
    if let Some(bin) = oracle_bin() {
        let real = run(bin.join("obj2mesh").to_str().unwrap(), &dir, &["-w", "cab.obj"], None);
        assert_eq!(r.out, real.out, "cab.obj: real obj2mesh 6.0 differs");
    }
    std::fs::remove_dir_all(&dir).ok();
}

fn oracle_bin() -> Option<PathBuf> {
    let dir = std::env::var_os("RADIANCE_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/root/.cache/radiance-oracle/1.3.1/pyradiance/bin"));
    if dir.join("obj2mesh").exists() {
        Some(dir)
    } else {
        eprintln!("notice: real Radiance not installed; skipping the live obj2mesh checks");
        None
    }
}

#[test]
fn real_radiance_reads_our_meshes() {
    let Some(bin) = oracle_bin() else { return };
    let dir = work_dir("oracle");
    let lib = bin.parent().unwrap().join("lib");
    for (name, args) in [("smooth", vec!["smooth.obj"]), ("mats", vec!["-a", "mats.mat", "mats.obj"]), ("medium", vec!["-n", "3", "medium.obj"])] {
        let r = run(ours(), &dir, &args, None);
        assert_eq!(r.rc, 0, "{name}: {}", r.err);
        let rtm = dir.join(format!("{name}.rtm"));
        std::fs::write(&rtm, &r.out).unwrap();
        let info = Command::new(bin.join("getinfo")).arg("-d").arg(&rtm).output().unwrap();
        assert!(info.status.success(), "{name}: getinfo -d: {}", String::from_utf8_lossy(&info.stderr));
        // A real octree of the mesh, traced by real rtrace; the same with
        // real obj2mesh's file gives the same numbers.
        let real = run(bin.join("obj2mesh").to_str().unwrap(), &dir, &args, None);
        std::fs::write(dir.join(format!("{name}_real.rtm")), &real.out).unwrap();
        let mut answers = Vec::new();
        for f in [format!("{name}.rtm"), format!("{name}_real.rtm")] {
            let scene = format!(
                "void plastic gray 0 0 5 .6 .6 .6 0 0\ngray mesh m 1 {f} 0 0\nvoid light l 0 0 3 50 50 50\nl sphere s 0 0 4 2 3 20 1\n"
            );
            std::fs::write(dir.join("scene.rad"), scene).unwrap();
            let oct = Command::new(bin.join("oconv")).arg("scene.rad").current_dir(&dir).output().unwrap();
            assert!(oct.status.success(), "{}", String::from_utf8_lossy(&oct.stderr));
            std::fs::write(dir.join("scene.oct"), &oct.stdout).unwrap();
            let mut child = Command::new(bin.join("rtrace"))
                .args(["-h", "-ab", "0", "-ovnL", "scene.oct"])
                .current_dir(&dir)
                .env("RAYPATH", format!(".:{}", lib.display()))
                .stdin(Stdio::piped())
                .stdout(Stdio::piped())
                .spawn()
                .unwrap();
            use std::io::Write;
            let rays = "1 1 30 0 0 -1\n2.5 0.3 30 0 0 -1\n0.5 3.5 30 0 0 -1\n3 0 0.3 -1 0 0\n";
            child.stdin.take().unwrap().write_all(rays.as_bytes()).unwrap();
            let o = child.wait_with_output().unwrap();
            assert!(o.status.success());
            answers.push(o.stdout);
        }
        assert_eq!(answers[0], answers[1], "{name}: rtrace differs");
        assert!(answers[0].split(|&b| b == b'\n').any(|l| !l.is_empty() && !l.starts_with(b"0.000000e+00\t0.000000e+00\t0.000000e+00\t0")), "{name}: no ray hit");
    }
    std::fs::remove_dir_all(&dir).ok();
}
