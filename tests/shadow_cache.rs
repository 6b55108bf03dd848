//! The shadow cache and the untested-source statistics at rtrace's default
//! `-dt`/`-dc`, against real rtrace (tests/data/shadow_cache, golden made by
//! regenerate.sh there): luminaires of the three cache layouts over a floor
//! with an opaque slab and post and a trans veil in between, 225 rays in
//! raster order, one thread (a thread keeps its own cache and statistics
//! as each of rtrace -n's processes does, so only one thread is comparable
//! to one process value for value). Radiance's semantics are followed
//! exactly, so ours must give real rtrace's printed digits.

#[path = "oracle/common.rs"]
mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn case() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/shadow_cache")
}

fn values(text: &str) -> Vec<f64> {
    text.split_ascii_whitespace().map(|w| w.parse::<f64>().unwrap()).collect()
}

/// Our rtrace on real oconv's octree, one thread, with the case's options
/// and `extra`.
fn ours(extra: &[&str]) -> Vec<f64> {
    let opts = std::fs::read_to_string(case().join("opts")).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .args(["--threads", "1", "-h"])
        .args(opts.split_ascii_whitespace())
        .args(extra)
        .arg("real.oct")
        .current_dir(case())
        .env("RAYPATH", ".")
        .stdin(Stdio::from(std::fs::File::open(case().join("rays.txt")).unwrap()))
        .output()
        .unwrap();
    assert!(out.status.success(), "rtrace failed: {}", String::from_utf8_lossy(&out.stderr));
    values(&String::from_utf8_lossy(&out.stdout))
}

fn golden() -> Vec<f64> {
    values(&std::fs::read_to_string(case().join("golden.txt")).unwrap())
}

/// Rays (1-based) where `a` and `b` differ beyond real rtrace's 7 printed
/// digits.
fn differing(a: &[f64], b: &[f64]) -> Vec<usize> {
    assert_eq!(a.len(), b.len());
    let mut rays: Vec<usize> = a
        .iter()
        .zip(b)
        .enumerate()
        .filter(|(_, (x, y))| (*x - *y).abs() > 2e-6 * y.abs().max(1e-2))
        .map(|(k, _)| k / 3 + 1)
        .collect();
    rays.dedup();
    rays
}

#[test]
fn default_threshold_matches_real_rtrace() {
    let golden = golden();
    assert_eq!(golden.len(), 3 * 225);
    let bad = differing(&ours(&[]), &golden);
    assert!(bad.is_empty(), "rays differing from real rtrace: {bad:?}");
}

/// The case tests something: with every shadow tested (-dt 0) nearly every
/// ray's value is another, so the threshold, the statistics and the cache
/// decide the golden's digits.
#[test]
fn the_case_depends_on_untested_shadows() {
    let bad = differing(&ours(&["-dt", "0"]), &golden());
    assert!(bad.len() > 200, "only {} rays change with -dt 0", bad.len());
}

/// Our oconv makes real oconv's octree of the scene, so the case does not
/// rest on an octree we could not make.
#[test]
fn our_octree_is_real_oconvs() {
    let out = Command::new(env!("CARGO_BIN_EXE_oconv")).arg("scene.rad").current_dir(case()).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stdout == std::fs::read(case().join("real.oct")).unwrap(), "oconv scene.rad differs from real.oct");
}

/// The golden is what real rtrace gives today (skipped without the oracle).
#[test]
fn golden_is_current_with_the_oracle() {
    let Some(real) = common::oracle() else {
        eprintln!("notice: real Radiance not found; golden not re-checked");
        return;
    };
    let opts = std::fs::read_to_string(case().join("opts")).unwrap();
    let out = Command::new(&real.rtrace)
        .arg("-h")
        .args(opts.split_ascii_whitespace())
        .arg("real.oct")
        .current_dir(case())
        .envs(real.env.iter().map(|(k, v)| (k, v)))
        .stdin(Stdio::from(std::fs::File::open(case().join("rays.txt")).unwrap()))
        .output()
        .unwrap();
    let golden = std::fs::read_to_string(case().join("golden.txt")).unwrap();
    assert_eq!(String::from_utf8_lossy(&out.stdout), golden, "rerun tests/data/shadow_cache/regenerate.sh");
}
