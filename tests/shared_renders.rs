//! Radiance's own test scenes (../shared/radiance-tests/renders, read
//! there, never copied here) rendered by our rtrace against real rtrace's
//! answers in tests/data/renders (regenerate.sh there). Each case folder
//! holds scene.txt (the scene files, oconv's arguments), the hash of real
//! oconv's frozen octree of them, rays.txt and runs.txt ("golden-file
//! tolerance options" lines). The octree is built at test time by our
//! oconv, with our generators first on PATH so that the scenes' `!genprism`
//! and `!xform` lines run ours, and must be byte-identical to real oconv's;
//! our rtrace then runs on it in the renders folder with RAYPATH=. so that
//! the scenes' pictures and function files are found there and our own
//! library files are used. Skipped, with a notice, when ../shared is
//! absent.
//!
//! trans: trans.rif without ballcompare.rad (which needs mixtext): the
//! sunset sky (colorpict with fisheye.cal on sunset.hdr) through a trans
//! pane cut by genprism's wall, spotlights and a brightdata luminaire.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn values(text: &str) -> Vec<f64> {
    text.split_ascii_whitespace().map(|w| w.parse::<f64>().unwrap()).collect()
}

fn renders_dir() -> Option<PathBuf> {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/radiance-tests/renders");
    d.join("trans.rif").is_file().then_some(d)
}

/// A file removed when this goes out of scope.
struct TempFile(PathBuf);

impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// Our oconv's frozen octree of the files the case's scene.txt lists, made
/// in the renders folder with our binaries first on PATH.
fn build_octree(renders: &Path, case: &Path) -> Vec<u8> {
    let list = std::fs::read_to_string(case.join("scene.txt")).unwrap();
    let files: Vec<&str> =
        list.lines().filter(|l| !l.starts_with('#')).flat_map(str::split_ascii_whitespace).collect();
    assert!(files.len() > 1, "scene.txt lists no files");
    let ours = Path::new(env!("CARGO_BIN_EXE_oconv")).parent().unwrap();
    let path = format!("{}:{}", ours.display(), std::env::var("PATH").unwrap_or_default());
    let out = Command::new(env!("CARGO_BIN_EXE_oconv"))
        .arg("-f")
        .args(&files)
        .current_dir(renders)
        .env("PATH", path)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && stderr.is_empty(), "our oconv -f {}: {stderr}", files.join(" "));
    out.stdout
}

/// The SHA-256 of `bytes` in hexadecimal, by coreutils' sha256sum (the
/// tool regenerate.sh hashed real oconv's octree with).
fn sha256(bytes: &[u8]) -> String {
    let mut child = Command::new("sha256sum")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("sha256sum is needed to check the octree against real oconv's");
    std::io::Write::write_all(&mut child.stdin.take().unwrap(), bytes).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "sha256sum failed");
    String::from_utf8_lossy(&out.stdout).split_whitespace().next().unwrap_or_default().to_string()
}

/// Our rtrace's answers on `octree` for a case's rays with these options.
fn run_ours(renders: &Path, case: &Path, octree: &Path, opts: &str) -> (Vec<f64>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .arg("-h")
        .args(opts.split_ascii_whitespace())
        .arg(octree)
        .current_dir(renders)
        .env("RAYPATH", ".")
        .stdin(Stdio::from(std::fs::File::open(case.join("rays.txt")).unwrap()))
        .output()
        .unwrap();
    (values(&String::from_utf8_lossy(&out.stdout)), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// What is wrong with `ours` against `golden` at this tolerance (see
/// runs.txt), if anything.
fn compare(ours: &[f64], golden: &[f64], tolerance: f64) -> Vec<String> {
    if ours.len() != golden.len() {
        return vec![format!("{} values, real rtrace gave {}", ours.len(), golden.len())];
    }
    if tolerance > 0.0 {
        let mut d: Vec<f64> = ours.iter().zip(golden).map(|(&a, &b)| (a - b).abs() / b.abs().max(1e-3)).collect();
        d.sort_by(f64::total_cmp);
        let median = d[d.len() / 2];
        if median > tolerance {
            return vec![format!("median relative difference {median:.3e} above {tolerance}")];
        }
        return Vec::new();
    }
    // Real rtrace prints 7 significant digits.
    ours.iter()
        .zip(golden)
        .enumerate()
        .filter(|&(_, (&a, &b))| (a - b).abs() > 2e-6 * b.abs().max(1e-2))
        .map(|(k, (a, b))| format!("ray {} channel {}: ours {a:e}, real {b:e}", k / 3 + 1, k % 3))
        .collect()
}

#[test]
fn trans_rif_matches_real_rtrace() {
    let Some(renders) = renders_dir() else {
        eprintln!("notice: ../shared/radiance-tests/renders is absent; trans.rif not rendered");
        return;
    };
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/renders/trans");
    let octree = build_octree(&renders, &case);
    let real = std::fs::read_to_string(case.join("real.oct.sha256")).unwrap();
    let real = real.split_whitespace().next().unwrap();
    assert_eq!(sha256(&octree), real, "our oconv's octree ({} bytes) differs from real oconv's", octree.len());
    let file = TempFile(std::env::temp_dir().join(format!("radiance-shared-trans-{}.oct", std::process::id())));
    std::fs::write(&file.0, &octree).unwrap();
    let runs = std::fs::read_to_string(case.join("runs.txt")).unwrap();
    let mut failures = Vec::new();
    let mut count = 0;
    for line in runs.lines().map(str::trim).filter(|l| !l.is_empty() && !l.starts_with('#')) {
        let mut w = line.splitn(3, char::is_whitespace);
        let (golden, tolerance, opts) = (w.next().unwrap(), w.next().unwrap(), w.next().unwrap_or(""));
        let tolerance: f64 = tolerance.parse().unwrap();
        let expected = values(&std::fs::read_to_string(case.join(golden)).unwrap());
        let (ours, stderr) = run_ours(&renders, &case, &file.0, opts);
        let bad = compare(&ours, &expected, tolerance);
        failures.extend(bad.iter().take(10).map(|b| format!("{golden} ({opts}): {b}; stderr: {stderr}")));
        count += 1;
    }
    assert!(count >= 2, "runs.txt lists no runs");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_comparison_can_fail() {
    let golden = [1.0, 2.0, 3.0];
    assert!(compare(&golden, &golden, 0.0).is_empty());
    assert!(!compare(&[1.0, 2.0, 3.0001], &golden, 0.0).is_empty());
    assert!(compare(&[1.0, 2.01, 3.0], &golden, 0.01).is_empty());
    assert!(!compare(&[1.1, 2.2, 3.0], &golden, 0.01).is_empty());
    assert!(!compare(&[1.0], &golden, 0.01).is_empty());
}
