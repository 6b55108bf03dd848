//! Patterns, textures, mixtures and data tables against real rtrace
//! (tests/data/pattern, goldens made by regenerate.sh there). Each case
//! folder holds scene.rad, rays.txt, opts, real oconv's real.oct and real
//! rtrace's golden.txt / golden.err; a folder with irradiance.rays also
//! holds golden_irradiance.txt, real rtrace's answers to them with `-I`.
//! Our rtrace runs on the same octree with RAYPATH=.:tests/data/text so
//! that our own library files (source.cal, skybright.cal, perezlum.cal)
//! are used and the text cases find our font. `tolerance` in a folder
//! switches from per-ray agreement to a median relative difference (whole
//! scenes with noise-driven sampling).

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

/// The runs of a case: rays, golden answers, extra rtrace option.
fn runs(case: &Path) -> Vec<(&'static str, &'static str, Option<&'static str>)> {
    let mut v = vec![("rays.txt", "golden.txt", None)];
    if case.join("irradiance.rays").exists() {
        v.push(("irradiance.rays", "golden_irradiance.txt", Some("-I")));
    }
    v
}

fn run_ours(case: &Path, rays: &str, extra: Option<&str>) -> (String, String) {
    let opts = std::fs::read_to_string(case.join("opts")).unwrap();
    let rays = std::fs::File::open(case.join(rays)).unwrap();
    // Scenes run `!gensky` and friends: ours, from beside our rtrace.
    let bin = Path::new(env!("CARGO_BIN_EXE_rtrace")).parent().unwrap().to_path_buf();
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default());
    let out = Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .env("PATH", path)
        .arg("-h")
        .args(opts.split_ascii_whitespace())
        .args(extra)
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
    for (case, (rays, golden, extra)) in cases.iter().flat_map(|c| runs(c).into_iter().map(move |r| (c, r))) {
        let name = format!("{}/{rays}", case.file_name().unwrap().to_string_lossy());
        let golden = values(&std::fs::read_to_string(case.join(golden)).unwrap());
        let (stdout, stderr) = run_ours(case, rays, extra);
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
        // The compute-error warnings Radiance prints, we print (golden.err
        // is the standard error of the rays.txt run).
        let real_err = if extra.is_none() { std::fs::read_to_string(case.join("golden.err")).unwrap() } else { String::new() };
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
    for (case, (rays, golden, extra)) in cases().iter().flat_map(|c| runs(c).into_iter().map(move |r| (c.clone(), r))) {
        let opts = std::fs::read_to_string(case.join("opts")).unwrap();
        let out = Command::new(bin.join("rtrace"))
            .arg("-h")
            .args(opts.split_ascii_whitespace())
            .args(extra)
            .arg("real.oct")
            .current_dir(&case)
            .env("RAYPATH", format!(".:{}:{}", text_dir().display(), lib.display()))
            .env("PATH", format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default()))
            .stdin(Stdio::from(std::fs::File::open(case.join(rays)).unwrap()))
            .output()
            .unwrap();
        let golden = std::fs::read_to_string(case.join(golden)).unwrap();
        if case.join("tolerance").exists() {
            continue; // sampled values: compared by median only
        }
        assert_eq!(String::from_utf8_lossy(&out.stdout), golden, "{}: rerun tests/data/pattern/regenerate.sh", case.display());
    }
}

/// Picture files colorpict cannot use fail with Radiance's messages
/// (measured: `cannot find picture file "nosuch.hdr"`, `bad picture file
/// "./x.hdr"` for an XYZE or truncated picture), naming the primitive.
#[test]
fn unusable_pictures_are_fatal() {
    let dir = std::env::temp_dir().join(format!("pattern-pict-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut xyze = b"#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 1 +X 2\n".to_vec();
    xyze.extend_from_slice(&[128, 128, 128, 129, 128, 128, 128, 129]);
    std::fs::write(dir.join("x.hdr"), xyze).unwrap();
    std::fs::write(dir.join("t.hdr"), b"#?RADIANCE\n\n-Y 2 +X 2\nabc").unwrap();
    for (picture, message) in [
        ("nosuch.hdr", "cannot find picture file \"nosuch.hdr\""),
        ("x.hdr", "bad picture file \"./x.hdr\""),
        ("t.hdr", "bad picture file \"./t.hdr\""),
    ] {
        let scene = format!(
            "void colorpict p 7 red green blue {picture} . Px Py\n0\n0\np glow g 0 0 4 1 1 1 0\n\
             g polygon f 0 0 12 -1 -1 0 3 -1 0 3 2 0 -1 2 0\n"
        );
        std::fs::write(dir.join("scene.rad"), scene).unwrap();
        let oct = Command::new(env!("CARGO_BIN_EXE_oconv")).arg("scene.rad").current_dir(&dir).output().unwrap();
        assert!(oct.status.success(), "{}", String::from_utf8_lossy(&oct.stderr));
        std::fs::write(dir.join("scene.oct"), oct.stdout).unwrap();
        std::fs::write(dir.join("rays.txt"), "1 1 1 0 0 -1\n").unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_rtrace"))
            .args(["-h", "scene.oct"])
            .current_dir(&dir)
            .env("RAYPATH", ".")
            .stdin(Stdio::from(std::fs::File::open(dir.join("rays.txt")).unwrap()))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{picture}: rtrace succeeded");
        assert!(err.contains(message) && err.contains("scene.rad:1"), "{picture}: {err}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
