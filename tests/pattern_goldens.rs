//! Patterns, textures, mixtures and data tables against real rtrace
//! (tests/data/pattern, goldens made by regenerate.sh there). Each case
//! folder holds scene.rad, rays.txt, opts, real oconv's real.oct and real
//! rtrace's golden.txt / golden.err; our rtrace runs on the same octree
//! with RAYPATH=.:tests/data/text so that our own library files
//! (source.cal, skybright.cal) are used, and the text cases find our font. `tolerance` in a folder switches from per-ray agreement to a
//! median relative difference (whole scenes with noise-driven sampling).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn cases() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/pattern");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("scene.rad").exists())
        .collect();
    v.sort();
    v
}

/// tests/data/text: our font, blocky.fnt, for the text cases.
fn text_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/text")
}

fn values(text: &str) -> Vec<f64> {
    text.split_ascii_whitespace().map(|w| w.parse::<f64>().unwrap()).collect()
}

fn run_ours(case: &Path) -> (String, String) {
    let opts = std::fs::read_to_string(case.join("opts")).unwrap();
    let rays = std::fs::File::open(case.join("rays.txt")).unwrap();
    // Scenes run `!gensky` and friends: ours, from beside our rtrace.
    let bin = Path::new(env!("CARGO_BIN_EXE_rtrace")).parent().unwrap().to_path_buf();
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default());
    let out = Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .env("PATH", path)
        .arg("-h")
        .args(opts.split_ascii_whitespace())
        .arg("real.oct")
        .current_dir(case)
        .env("RAYPATH", format!(".:{}", text_dir().display()))
        .stdin(Stdio::from(rays))
        .output()
        .unwrap();
    (String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn pattern_cases_match_real_rtrace() {
    let cases = cases();
    assert!(cases.len() >= 5, "pattern cases are missing");
    let mut failures = Vec::new();
    for case in &cases {
        let name = case.file_name().unwrap().to_string_lossy().into_owned();
        let golden = values(&std::fs::read_to_string(case.join("golden.txt")).unwrap());
        let (stdout, stderr) = run_ours(case);
        let ours = values(&stdout);
        if ours.len() != golden.len() {
            failures.push(format!("{name}: {} values, real rtrace gave {}; stderr: {stderr}", ours.len(), golden.len()));
            continue;
        }
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-3);
        match std::fs::read_to_string(case.join("tolerance")) {
            Ok(t) => {
                let tol: f64 = t.trim().parse().unwrap();
                let mut d: Vec<f64> = ours.iter().zip(&golden).map(|(&a, &b)| rel(a, b)).collect();
                d.sort_by(f64::total_cmp);
                let median = d[d.len() / 2];
                if median > tol {
                    failures.push(format!("{name}: median relative difference {median:.3e} above {tol}"));
                }
            }
            Err(_) => {
                for (k, (&a, &b)) in ours.iter().zip(&golden).enumerate() {
                    // Real rtrace prints 7 significant digits.
                    if (a - b).abs() > 2e-6 * b.abs().max(1e-2) {
                        failures.push(format!("{name}: ray {} channel {}: ours {a:e}, real {b:e}", k / 3 + 1, k % 3));
                    }
                }
            }
        }
        // The compute-error warnings Radiance prints, we print.
        let real_err = std::fs::read_to_string(case.join("golden.err")).unwrap();
        for line in real_err.lines().filter(|l| l.contains("compute error")) {
            if !stderr.contains(line) {
                failures.push(format!("{name}: missing warning {line:?}; ours: {stderr}"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The goldens are what real rtrace gives today (skipped without the oracle).
#[test]
fn goldens_are_current_with_the_oracle() {
    let bin = std::env::var("RADIANCE_ORACLE_BIN").map(PathBuf::from).unwrap_or_else(|_| {
        Path::new(&std::env::var("HOME").unwrap_or_default()).join(".cache/radiance-oracle/1.3.1/pyradiance/bin")
    });
    if !bin.join("rtrace").exists() {
        eprintln!("notice: real Radiance not found in {}; goldens not re-checked", bin.display());
        return;
    }
    let lib = bin.join("../lib");
    for case in cases() {
        let opts = std::fs::read_to_string(case.join("opts")).unwrap();
        let out = Command::new(bin.join("rtrace"))
            .arg("-h")
            .args(opts.split_ascii_whitespace())
            .arg("real.oct")
            .current_dir(&case)
            .env("RAYPATH", format!(".:{}:{}", text_dir().display(), lib.display()))
            .env("PATH", format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default()))
            .stdin(Stdio::from(std::fs::File::open(case.join("rays.txt")).unwrap()))
            .output()
            .unwrap();
        let golden = std::fs::read_to_string(case.join("golden.txt")).unwrap();
        if case.join("tolerance").exists() {
            continue; // sampled values: compared by median only
        }
        assert_eq!(String::from_utf8_lossy(&out.stdout), golden, "{}: rerun tests/data/pattern/regenerate.sh", case.display());
    }
}
