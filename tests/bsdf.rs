//! BSDF and aBSDF materials against real rtrace (tests/data/bsdf: our
//! scenes, BSDF files made by real bsdf2klems and wrapBSDF in
//! make_bsdfs.sh, rays from make_rays.py, octrees and goldens from real
//! oconv and rtrace in regenerate.sh there).
//!
//! * `klems`: a quarter-Klems glazing (peaked transmission and reflection,
//!   both sides) between a sun and sky and a room with a lamp;
//! * `redirect`: a half-Klems redirecting film whose up vector comes from a
//!   function file through a rotation;
//! * `diffuse_args`: a wrapBSDF diffusing glazing with the material's nine
//!   diffuse real arguments, under a brightfunc pattern;
//! * `proxy`: the glazing with a thickness, hiding bars behind it;
//! * `absdf`: the glazing as an aBSDF (a through component);
//! * `ttree3`, `absdf_t3`: the glazing as an isotropic tensor tree (made by
//!   real bsdf2ttree -t3), as BSDF and aBSDF;
//! * `ttree4`: the redirecting film as an anisotropic tensor tree (-t4).
//!
//! At `-ab 0 -dj 0 -ds 0 -dt 0 -ss 0 -u-` (where Radiance's BSDF direct
//! part is deterministic: its jitter is scaled by `-ss` and it takes one
//! sample at `-ss 0`; the specular sample's variable is then 0.5) our
//! values are real rtrace's to the printed digits, view rays and `-I`
//! points. At `-ab 1` and `-ab 2` our error against real rtrace is within
//! real's own (the same rays in reverse order: another random sequence).

#[path = "oracle/common.rs"]
mod common;
#[path = "oracle/golden_cases.rs"]
mod golden_cases;

use golden_cases::{relative_errors, Case};

use std::path::{Path, PathBuf};
use std::process::Command;

use proptest::prelude::*;
use radiance::Vec3;

/// Values are printed to 7 digits; near zero relative to 1e-3.
const RELATIVE: f64 = 1e-5;

const D: &str = "-ab 0 -dj 0 -ds 0 -dt 0 -ss 0 -u- -av .05 .05 .05";

fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bsdf")
}

fn cases() -> Vec<Case> {
    golden_cases::read_cases(&data().join("cases.txt"), D)
}

fn run(program: &Path, args: &[String], stdin: &[u8]) -> (String, String, Option<i32>) {
    golden_cases::run_in(&data(), program, args, stdin, ".")
}

fn rtrace() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_rtrace"))
}

fn oconv() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_oconv"))
}

fn our_rtrace(case: &Case) -> String {
    let mut args: Vec<String> = vec!["--threads".into(), "1".into(), "-h".into()];
    args.extend(case.options.iter().cloned());
    args.push(format!("{}.oct", case.scene));
    let rays = std::fs::read(data().join(format!("{}.rays", case.rays))).unwrap();
    let (out, err, code) = run(&rtrace(), &args, &rays);
    assert_eq!(code, Some(0), "{}: our rtrace failed: {err}", case.name);
    out
}

fn golden(name: &str) -> String {
    std::fs::read_to_string(data().join("expected").join(format!("{name}.txt"))).unwrap()
}

fn noisy(c: &Case) -> bool {
    c.name.ends_with("_ab1") || c.name.ends_with("_ab2")
}

#[test]
fn deterministic_cases_match_real_rtrace() {
    let mut failures = Vec::new();
    let mut checked = 0;
    for case in cases().iter().filter(|c| !noisy(c)) {
        let want = golden(&case.name);
        assert!(want.lines().count() >= 60, "{}: too few rays", case.name);
        let got = our_rtrace(case);
        failures.extend(golden_cases::disagreements(&case.name, &got, &want, RELATIVE).into_iter().take(5));
        checked += 1;
    }
    assert!(checked >= 16, "only {checked} cases");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// At `-ab 1` and `-ab 2` (ambient rays meeting the window, specular
/// samples of the BSDF at `-ss 16`, the through component of aBSDF) our
/// error against real rtrace is within real's own: median, p90 and p95 of
/// the per-ray errors, against the larger of real's two other runs' (the
/// rays reversed, and after a first pass of them) errors, with a 25%
/// allowance (and 0.002 absolute for medians near zero). One pair of real
/// runs alone is a poor measure of the spread: the sun seen in specular
/// samples gives heavy tails.
#[test]
fn indirect_is_within_real_rtrace_s_noise() {
    let mut failures = Vec::new();
    let mut checked = 0;
    for case in cases().iter().filter(|c| noisy(c)) {
        let real = golden(&case.name);
        let rev = golden(&format!("{}_rev", case.name));
        let alt = golden(&format!("{}_alt", case.name));
        let got = our_rtrace(case);
        let ours = relative_errors(&got, &real);
        let noise = [relative_errors(&rev, &real), relative_errors(&alt, &real)];
        for q in [0.5, 0.9, 0.95] {
            let o = common::percentile(&ours, q);
            let n = noise.iter().map(|e| common::percentile(e, q)).fold(0.0, f64::max);
            eprintln!("{}: q{q}: ours {o:.4}, real's own {n:.4}", case.name);
            if o > 1.25 * n + 0.002 {
                failures.push(format!("{}: quantile {q}: ours {o:.4}, real rtrace's own {n:.4}", case.name));
            }
        }
        checked += 1;
    }
    assert!(checked >= 12);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Our oconv makes the octrees real oconv made.
#[test]
fn our_oconv_makes_real_octrees() {
    for scene in ["klems", "redirect", "diffuse_args", "proxy", "absdf", "ttree3", "ttree4", "absdf_t3"] {
        let (out, err, code) = run(&oconv(), &["room.rad".into(), format!("{scene}.rad")], b"");
        assert_eq!(code, Some(0), "{scene}: {err}");
        let want = std::fs::read(data().join(format!("{scene}.oct"))).unwrap();
        assert!(out.as_bytes() == want.as_slice(), "{scene}: our octree differs from real oconv's");
    }
}

/// The goldens see the BSDF at work: the sun's transmitted peak through
/// the glazing is far brighter than the sky, and the aBSDF passes the sun
/// itself to view rays along it.
#[test]
fn the_goldens_see_the_bsdf_at_work() {
    let first = |name: &str| -> Vec<f64> {
        golden(name).lines().map(|l| l.split_ascii_whitespace().next().unwrap().parse().unwrap()).collect()
    };
    let klems = first("klems_view");
    assert!(klems.iter().take(25).any(|&v| v > 50.0), "no transmitted sun peak");
    let absdf = first("absdf_view");
    assert!(absdf.iter().take(25).any(|&v| v > 1e5), "no sun through the aBSDF");
    let tree = first("ttree3_view");
    assert!(tree.iter().take(25).any(|&v| v > 20.0), "no transmitted sun peak through the tree");
    let proxy = first("proxy_points");
    let klems_pts = first("klems_points");
    assert!(proxy.iter().zip(&klems_pts).any(|(p, k)| p > &(k + 1.0)), "the proxy passes no sun to the floor");
}

/// Real rtrace's messages for errors/: the same exit status, the words of
/// real's message, and ours name the scene file, line and object.
#[test]
fn errors_name_file_line_and_object() {
    let table = golden("errors");
    let mut seen = 0;
    for line in table.lines() {
        let mut f = line.splitn(3, '\t');
        let (name, status, msg) = (f.next().unwrap(), f.next().unwrap(), f.next().unwrap_or(""));
        let rad = format!("errors/{name}.rad");
        let oct = std::env::temp_dir().join(format!("bsdf-{}-{name}.oct", std::process::id()));
        let (octree, err, code) = run(&oconv(), &["room.rad".into(), rad.clone()], b"");
        assert_eq!(code, Some(0), "{name}: our oconv failed: {err}");
        std::fs::write(&oct, octree).unwrap();
        let (_, err, code) = run(&rtrace(), &["-h".into(), oct.display().to_string()], b"1 0 1.5 -1 0 0\n");
        std::fs::remove_file(&oct).unwrap();
        assert_eq!(code.map(|c| c.to_string()).as_deref(), Some(status), "{name}: exit status (real's {status}): {err}");
        let lines: Vec<&str> = err.lines().filter(|l| !l.contains("warning")).collect();
        assert_eq!(lines.len(), 1, "{name}: one line wanted: {err:?}");
        let l = lines[0];
        assert!(l.contains(&format!("{rad}:")) && l.contains("\"win\""), "{name}: no file, line or object: {l}");
        assert!(!l.contains("panicked"), "{name}: {l}");
        // The key words of real's message are in ours (for a file that is
        // not well-formed XML, the file's name: the parsers' words differ).
        let key = match name {
            "missing" => "cannot find BSDF file \"nosuch.xml\"",
            "unknown_basis" => "Undefined ColumnAngleBasis 'LBNL/Klems Eighth'",
            "truncated" => "truncated.xml",
            _ => "bad # arguments",
        };
        assert!(msg.contains(key) && l.contains(key), "{name}: real says {msg:?}, ours {l:?}");
        seen += 1;
    }
    assert_eq!(seen, 5);
}

/// A file named by several materials is read once.
#[test]
fn a_file_is_read_once() {
    let name = data().join("glaze_q.xml").display().to_string();
    let a = radiance::bsdf::load_cached(&name).unwrap();
    let b = radiance::bsdf::load_cached(&name).unwrap();
    assert!(std::sync::Arc::ptr_eq(&a, &b));
    assert!(a.rf.is_some() && a.rb.is_some() && a.tf.is_some() && a.tb.is_some());
}

fn valid_files() -> Vec<String> {
    ["glaze_q.xml", "diffusing_q.xml", "glaze_t3.xml", "redirect_t4.xml"].iter().map(|f| std::fs::read_to_string(data().join(f)).unwrap()).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Arbitrary bytes: an error, never a panic.
    #[test]
    fn arbitrary_bytes_give_an_error(bytes in proptest::collection::vec(any::<u8>(), 0..2000)) {
        let text = String::from_utf8_lossy(&bytes);
        prop_assert!(radiance::bsdf::parse_bsdf("fuzz", &text).is_err());
    }

    /// Valid files cut, with bytes changed or spliced: a BSDF or an error,
    /// never a panic.
    #[test]
    fn mutated_files_never_panic(which in 0usize..4, cut in 0.0f64..1.0, edits in proptest::collection::vec((0.0f64..1.0, any::<u8>()), 0..8), keep in any::<bool>()) {
        let files = valid_files();
        let mut bytes = files[which].clone().into_bytes();
        for (at, b) in edits {
            let i = (at * bytes.len() as f64) as usize % bytes.len();
            bytes[i] = b;
        }
        if !keep {
            bytes.truncate((cut * bytes.len() as f64) as usize);
        }
        let text = String::from_utf8_lossy(&bytes);
        let _ = radiance::bsdf::parse_bsdf("fuzz", &text);
    }
}

/// Radiance's own venetian-blind BSDF (../shared/radiance-tests/renders/
/// blinds20c.xml: half Klems, with MGF geometry) packaged by real pkgBSDF
/// as a proxy with its slats, at test time (nothing of it is committed),
/// between a sun and sky and a lamp: at `-ab 0` (deterministic) our values
/// are real rtrace's to the printed digits; at `-ab 1` within real's own
/// noise (the larger of two other real runs': the rays reversed, and after
/// a first pass of them). Skipped with a notice without the shared
/// files or real Radiance.
#[test]
fn radiance_s_blinds_match_real_rtrace() {
    let shared = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/radiance-tests/renders/blinds20c.xml");
    let Some(real) = common::oracle() else {
        eprintln!("notice: real Radiance not installed; the blinds are not compared");
        return;
    };
    if !shared.is_file() {
        eprintln!("notice: {} is absent; the blinds are not compared", shared.display());
        return;
    }
    let bin = real.rtrace.parent().unwrap().to_path_buf();
    let raypath = real.env.iter().find(|(k, _)| k == "RAYPATH").map(|(_, v)| v.clone()).unwrap();
    let dir = std::env::temp_dir().join(format!("bsdf-blinds-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(&shared, dir.join("blinds20c.xml")).unwrap();
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default());
    let pkg = Command::new(bin.join("pkgBSDF")).args(["-s", "blinds20c.xml"]).current_dir(&dir).env("PATH", &path).env("RAYPATH", &raypath).output().unwrap();
    assert!(pkg.status.success(), "pkgBSDF: {}", String::from_utf8_lossy(&pkg.stderr));
    std::fs::write(dir.join("blinds.rad"), &pkg.stdout).unwrap();
    std::fs::write(
        dir.join("sky.rad"),
        "void light sunlight 0 0 3 6e5 6e5 6e5\nsunlight source sun 0 0 4 0.3 0.45 -0.84 0.5\n\
         void glow skyglow 0 0 4 1.2 1.3 1.6 0\nskyglow source sky 0 0 4 0 0 -1 180\n\
         void plastic floormat 0 0 5 0.4 0.35 0.3 0 0\nfloormat polygon floor 0 0 12  -3 -2 4  3 -2 4  3 -2 0.01  -3 -2 0.01\n\
         void light lamp 0 0 3 40 38 35\nlamp sphere bulb 0 0 4 0.8 -0.5 2.0 0.08\n",
    )
    .unwrap();
    let oct = Command::new(&real.oconv).args(["sky.rad", "blinds.rad"]).current_dir(&dir).env("RAYPATH", &raypath).output().unwrap();
    assert!(oct.status.success());
    std::fs::write(dir.join("b.oct"), &oct.stdout).unwrap();
    // View rays at the blinds from the room (+z) and -I points: on the
    // floor facing the window's side, and facing the blinds.
    let mut view = String::new();
    let mut points = String::new();
    for k in 0..60 {
        let (a, b) = ((k % 10) as f64 / 10.0, (k / 10) as f64 / 6.0);
        let o = Vec3::new(-1.0 + 2.0 * a, -0.4 + 0.8 * b, 1.0 + 2.0 * ((k * 7) % 11) as f64 / 11.0);
        let t = Vec3::new(-1.4 + 2.8 * ((k * 3) % 10) as f64 / 10.0, -0.45 + 0.9 * ((k * 5) % 6) as f64 / 6.0, 0.0);
        let d = (t - o).normalize();
        view += &format!("{} {} {} {} {} {}\n", o.x, o.y, o.z, d.x, d.y, d.z);
    }
    for k in 0..30 {
        points += &format!("{} -1.999 {} 0 1 0\n", -2.5 + 5.0 * (k as f64 + 0.5) / 30.0, 0.2 + 3.6 * ((k * 7) % 30) as f64 / 30.0);
    }
    for k in 0..20 {
        points += &format!("{} {} 0.3 0 0 -1\n", -1.3 + 2.6 * (k as f64 + 0.5) / 20.0, -0.4 + 0.8 * ((k * 3) % 20) as f64 / 20.0);
    }
    let go = |program: &Path, args: &str, rays: &str, extra: &[&str]| -> String {
        let mut a: Vec<String> = extra.iter().map(|s| s.to_string()).collect();
        a.extend(args.split(' ').map(String::from));
        a.push("b.oct".into());
        let (out, err, code) = golden_cases::run_in(&dir, program, &a, rays.as_bytes(), &raypath);
        assert_eq!(code, Some(0), "{}: {err}", program.display());
        out
    };
    let reverse = |s: &str| s.lines().rev().map(|l| format!("{l}\n")).collect::<String>();
    let mut failures = Vec::new();
    for (name, rays, i) in [("view", &view, ""), ("points", &points, "-I ")] {
        let d = format!("{i}-h {D}");
        let want = go(&real.rtrace, &d, rays, &[]);
        let got = go(&rtrace(), &d, rays, &["--threads", "1"]);
        failures.extend(golden_cases::disagreements(name, &got, &want, RELATIVE).into_iter().take(5));
        let a1 = format!("{i}-h -ab 1 -ad 2048 -as 0 -aa 0 -ss 64 -u- -lw 1e-5");
        let want = go(&real.rtrace, &a1, rays, &[]);
        let again = reverse(&go(&real.rtrace, &a1, &reverse(rays), &[]));
        let twice = go(&real.rtrace, &a1, &format!("{rays}{rays}"), &[]);
        let n = rays.lines().count();
        let alt: String = twice.lines().skip(n).map(|l| format!("{l}\n")).collect();
        let got = go(&rtrace(), &a1, rays, &["--threads", "1"]);
        let ours = relative_errors(&got, &want);
        let noise = [relative_errors(&again, &want), relative_errors(&alt, &want)];
        for q in [0.5, 0.9] {
            let o = common::percentile(&ours, q);
            let n = noise.iter().map(|e| common::percentile(e, q)).fold(0.0, f64::max);
            eprintln!("blinds {name} -ab 1: q{q}: ours {o:.4}, real's own {n:.4}");
            if o > 1.25 * n + 0.002 {
                failures.push(format!("blinds {name}: quantile {q}: ours {o:.4}, real's own {n:.4}"));
            }
        }
    }
    std::fs::remove_dir_all(&dir).ok();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The full Klems basis (145 patches), with a file made at test time by
/// real bsdf2klems (too big to commit: 145² values a block) from the
/// glazing's function, in the room of tests/data/bsdf: at `-ab 0`
/// (deterministic) our values are real rtrace's to the printed digits.
/// Skipped with a notice without real Radiance.
#[test]
fn full_klems_basis_matches_real_rtrace() {
    let Some(real) = common::oracle() else {
        eprintln!("notice: real Radiance not installed; the full Klems basis is not compared");
        return;
    };
    let bin = real.rtrace.parent().unwrap().to_path_buf();
    let raypath = real.env.iter().find(|(k, _)| k == "RAYPATH").map(|(_, v)| v.clone()).unwrap();
    let dir = std::env::temp_dir().join(format!("bsdf-full-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default());
    let make = Command::new(bin.join("bsdf2klems"))
        .args([
            "-p0",
            "-n",
            "4",
            "+forward",
            "+backward",
            "-e",
            "lobe(ix,iy,iz,ox,oy,oz,s)=exp(-((ix+ox)^2+(iy+oy)^2)/s)/(PI*s)",
            "-e",
            "f(ix,iy,iz,ox,oy,oz)=if(iz*oz, 0.06/PI+0.25*lobe(ix,iy,iz,ox,oy,oz,0.02), 0.08/PI+0.55*lobe(ix,iy,iz,ox,oy,oz,0.01))",
            "f",
        ])
        .current_dir(&dir)
        .env("PATH", &path)
        .env("RAYPATH", &raypath)
        .output()
        .unwrap();
    assert!(make.status.success(), "bsdf2klems: {}", String::from_utf8_lossy(&make.stderr));
    let xml = String::from_utf8_lossy(&make.stdout).into_owned();
    assert!(xml.contains("LBNL/Klems Full"));
    std::fs::write(dir.join("glaze_f.xml"), xml).unwrap();
    let room = std::fs::read_to_string(data().join("room.rad")).unwrap();
    let window = std::fs::read_to_string(data().join("klems.rad")).unwrap().replace("glaze_q.xml", "glaze_f.xml");
    std::fs::write(dir.join("scene.rad"), room + &window).unwrap();
    let oct = Command::new(&real.oconv).arg("scene.rad").current_dir(&dir).output().unwrap();
    assert!(oct.status.success());
    std::fs::write(dir.join("f.oct"), &oct.stdout).unwrap();
    let mut failures = Vec::new();
    for (rays, i) in [("view", ""), ("points", "-I ")] {
        let input = std::fs::read(data().join(format!("{rays}.rays"))).unwrap();
        let mut args: Vec<String> = format!("{i}-h {D}").split(' ').map(String::from).collect();
        args.push("f.oct".into());
        let (want, err, code) = golden_cases::run_in(&dir, &real.rtrace, &args, &input, &raypath);
        assert_eq!(code, Some(0), "real rtrace: {err}");
        let mut ours = vec!["--threads".to_string(), "1".into()];
        ours.extend(args.iter().cloned());
        let (got, err, code) = golden_cases::run_in(&dir, &rtrace(), &ours, &input, &raypath);
        assert_eq!(code, Some(0), "our rtrace: {err}");
        failures.extend(golden_cases::disagreements(rays, &got, &want, RELATIVE).into_iter().take(5));
    }
    std::fs::remove_dir_all(&dir).ok();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
