//! plastic2, metal2, trans2, ashik2, plasfunc … transdata and BRTDfunc
//! against real rtrace (tests/data/material, goldens made by regenerate.sh
//! there, a link to tests/data/pattern/regenerate.sh, which works on the
//! folder it is run from). Each case folder holds scene.rad, rays.txt and
//! opts (deterministic settings: `-ab 0 -dj 0 -dt 0 -ds 0 -ss 0`, so the
//! specular sample is the mirror direction), real oconv's real.oct and real
//! rtrace's golden.txt. ashik2 samples its lobe even at `-ss 0`, so the ashik
//! cases' scene is one where every specular sample sees black (real rtrace
//! gives the same values with the rays in reverse order); its sampling is
//! checked against real rtrace's noise instead (tests/data/ashik_noise).
//! Ours runs with RAYPATH=. (our own rayinit.cal).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const RELATIVE: f64 = 1e-5;

fn case_dirs() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/material");
    let mut v: Vec<PathBuf> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).filter(|p| p.join("scene.rad").exists()).collect();
    v.sort();
    v
}

fn numbers(text: &str) -> Vec<f64> {
    text.split_ascii_whitespace().map(|w| w.parse::<f64>().unwrap()).collect()
}

/// Run an rtrace (ours or real) in a case folder on its real.oct.
fn rtrace(program: &Path, case: &Path, raypath: &str) -> (String, String) {
    let opts = std::fs::read_to_string(case.join("opts")).unwrap();
    let out = Command::new(program)
        .arg("-h")
        .args(opts.split_ascii_whitespace())
        .arg("real.oct")
        .current_dir(case)
        .env("RAYPATH", raypath)
        .stdin(Stdio::from(std::fs::File::open(case.join("rays.txt")).unwrap()))
        .output()
        .unwrap();
    (String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// Differences beyond RELATIVE (values printed to 7 digits; near zero the
/// difference is taken relative to 1e-3).
fn disagreements(name: &str, ours: &[f64], real: &[f64]) -> Vec<String> {
    if ours.len() != real.len() {
        return vec![format!("{name}: {} values, real rtrace gave {}", ours.len(), real.len())];
    }
    ours.iter()
        .zip(real)
        .enumerate()
        .filter(|(_, (a, b))| (*a - *b).abs() > RELATIVE * b.abs().max(1e-3))
        .map(|(k, (a, b))| format!("{name}: ray {} channel {}: ours {a:e}, real {b:e}", k / 3 + 1, k % 3))
        .collect()
}

#[test]
fn material_cases_match_real_rtrace() {
    let cases = case_dirs();
    assert!(cases.len() >= 6, "material cases are missing");
    let mut failures = Vec::new();
    for case in &cases {
        let name = case.file_name().unwrap().to_string_lossy().into_owned();
        let golden = numbers(&std::fs::read_to_string(case.join("golden.txt")).unwrap());
        assert!(golden.iter().any(|&v| v > 1.0), "{name}: a golden without highlights tests little");
        let (stdout, stderr) = rtrace(Path::new(env!("CARGO_BIN_EXE_rtrace")), case, ".");
        let found = disagreements(&name, &numbers(&stdout), &golden);
        if !found.is_empty() {
            failures.push(format!("{}\nstderr: {stderr}", found.join("\n")));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Live: real rtrace now, on the same octrees and rays, against ours
/// (skipped with a notice without the oracle).
#[test]
fn material_cases_match_live_oracle() {
    let bin = std::env::var("RADIANCE_ORACLE_BIN").map(PathBuf::from).unwrap_or_else(|_| {
        Path::new(&std::env::var("HOME").unwrap_or_default()).join(".cache/radiance-oracle/1.3.1/pyradiance/bin")
    });
    if !bin.join("rtrace").exists() {
        eprintln!("notice: real Radiance not found in {}; live material check skipped", bin.display());
        return;
    }
    let raypath = format!(".:{}", bin.join("../lib").display());
    let mut failures = Vec::new();
    for case in case_dirs() {
        let name = case.file_name().unwrap().to_string_lossy().into_owned();
        let (real, _) = rtrace(&bin.join("rtrace"), &case, &raypath);
        let golden = std::fs::read_to_string(case.join("golden.txt")).unwrap();
        if real != golden {
            failures.push(format!("{name}: golden is stale, rerun tests/data/material/regenerate.sh"));
        }
        let (ours, stderr) = rtrace(Path::new(env!("CARGO_BIN_EXE_rtrace")), &case, &raypath);
        let found = disagreements(&name, &numbers(&ours), &numbers(&real));
        if !found.is_empty() {
            failures.push(format!("{} (with the oracle's library)\nstderr: {stderr}", found.join("\n")));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Radiance refuses anisotropic roughness at or below 1e-6, too few
/// arguments for a BRDF type and other than 8 reals for ashik2.
#[test]
fn bad_material_arguments_are_fatal() {
    let dir = std::env::temp_dir().join(format!("material_args_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        ("void plastic2 m\n4 1 0 0 .\n0\n6 .5 .5 .5 .05 0 .1\n", "roughness too small"),
        ("void metdata m\n3 f x.dat .\n0\n4 .5 .5 .5 .1\n", "bad"),
        ("void ashik2 m\n4 1 0 0 .\n0\n7 .5 .5 .5 .1 .1 .1 10\n", "bad number of"),
    ];
    for (k, (mat, want)) in cases.iter().enumerate() {
        let scene = dir.join(format!("s{k}.rad"));
        std::fs::write(&scene, format!("{mat}\nm sphere s\n0\n0\n4 0 0 0 1\n")).unwrap();
        let oct = dir.join(format!("s{k}.oct"));
        let st = Command::new(env!("CARGO_BIN_EXE_oconv")).arg(&scene).stdout(std::fs::File::create(&oct).unwrap()).status().unwrap();
        assert!(st.success(), "case {k}: oconv refused the scene (it does not check material arguments)");
        let out = Command::new(env!("CARGO_BIN_EXE_rtrace"))
            .arg(&oct)
            .env("RAYPATH", &dir)
            .stdin(Stdio::piped())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains(want), "case {k}: status {:?}, stderr {err}", out.status);
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// How far one set of answers is from a converged reference: over the rays,
/// the median and mean of |v − ref| / max(ref, 1e-3) (mean of the three
/// channels), and the ratio of the sums (the bias).
#[derive(Debug, Clone, Copy)]
struct NoiseStats {
    median: f64,
    mean: f64,
    ratio: f64,
}

fn noise_stats(got: &[f64], reference: &[f64]) -> NoiseStats {
    assert_eq!(got.len(), reference.len(), "{} values against a reference of {}", got.len(), reference.len());
    let grey = |v: &[f64]| -> Vec<f64> { v.chunks(3).map(|c| c.iter().sum::<f64>() / 3.0).collect() };
    let (g, r) = (grey(got), grey(reference));
    let mut rel: Vec<f64> = g.iter().zip(&r).map(|(a, b)| (a - b).abs() / b.abs().max(1e-3)).collect();
    rel.sort_by(f64::total_cmp);
    NoiseStats {
        median: rel[rel.len() / 2],
        mean: rel.iter().sum::<f64>() / rel.len() as f64,
        ratio: g.iter().sum::<f64>() / r.iter().sum::<f64>(),
    }
}

/// What is wrong with `ours` against real rtrace's sessions at `factor`:
/// ours must be within factor × the median session's median and mean error
/// (with a floor of 1e-4 for rays every run answers alike) and its bias
/// within factor × the largest session's.
fn beyond_noise(ours: &NoiseStats, real: &[NoiseStats], factor: f64) -> Vec<String> {
    let median_of = |f: fn(&NoiseStats) -> f64| {
        let mut v: Vec<f64> = real.iter().map(f).collect();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (med, mean) = (median_of(|s| s.median), median_of(|s| s.mean));
    let bias = real.iter().map(|s| (s.ratio - 1.0).abs()).fold(0.0, f64::max);
    let mut bad = Vec::new();
    if ours.median > (factor * med).max(1e-4) {
        bad.push(format!("median error {:.4} above {factor} × real's {med:.4}", ours.median));
    }
    if ours.mean > (factor * mean).max(1e-4) {
        bad.push(format!("mean error {:.4} above {factor} × real's {mean:.4}", ours.mean));
    }
    if (ours.ratio - 1.0).abs() > factor * bias {
        bad.push(format!("sum ratio {:.4}, real's within 1 ± {bias:.4}", ours.ratio));
    }
    bad
}

/// ashik2's specular sampling (`-ss 16`) and one indirect bounce (`-ab 1`
/// with no cache) in a scene where its surfaces see each other
/// (tests/data/ashik_noise, made by regenerate.sh there): our error against
/// real rtrace's converged answer must be within the noise of real
/// rtrace's own sessions. Ours runs with one thread, so its answers (and
/// this test) are deterministic.
#[test]
fn ashik2_sampling_within_real_noise() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ashik_noise");
    let runs = std::fs::read_to_string(dir.join("runs.txt")).unwrap();
    let mut failures = Vec::new();
    let mut checked = 0;
    for line in runs.lines().map(str::trim).filter(|l| !l.is_empty() && !l.starts_with('#')) {
        let mut w = line.split_ascii_whitespace();
        let (tag, factor) = (w.next().unwrap(), w.next().unwrap().parse::<f64>().unwrap());
        let opts: Vec<&str> = w.collect();
        let reference = numbers(&std::fs::read_to_string(dir.join(format!("{tag}.ref"))).unwrap());
        let real = numbers(&std::fs::read_to_string(dir.join(format!("{tag}.real"))).unwrap());
        assert!(!reference.is_empty() && real.len() % reference.len() == 0, "{tag}: real sessions do not fit the reference");
        let sessions: Vec<NoiseStats> = real.chunks(reference.len()).map(|s| noise_stats(s, &reference)).collect();
        let out = Command::new(env!("CARGO_BIN_EXE_rtrace"))
            .args(["--threads", "1", "-h"])
            .args(&opts)
            .arg("real.oct")
            .current_dir(&dir)
            .env("RAYPATH", ".")
            .stdin(Stdio::from(std::fs::File::open(dir.join("rays.txt")).unwrap()))
            .output()
            .unwrap();
        let ours = numbers(&String::from_utf8_lossy(&out.stdout));
        if ours.len() != reference.len() {
            failures.push(format!("{tag}: {} values for {}; stderr {}", ours.len(), reference.len(), String::from_utf8_lossy(&out.stderr)));
            continue;
        }
        let s = noise_stats(&ours, &reference);
        println!("{tag}: ours {s:?}; real sessions {sessions:?}");
        failures.extend(beyond_noise(&s, &sessions, factor).into_iter().map(|b| format!("{tag}: {b}")));
        checked += 1;
    }
    assert!(checked >= 2, "runs.txt lists too few runs");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_noise_check_can_fail() {
    let reference = [1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 4.0, 4.0, 4.0];
    let scaled = |f: [f64; 3]| -> Vec<f64> { (0..9).map(|k| reference[k] * f[k / 3]).collect() };
    let s = noise_stats(&scaled([1.1, 0.95, 1.0]), &reference);
    assert!((s.median - 0.05).abs() < 1e-12 && (s.mean - 0.05).abs() < 1e-12, "{s:?}");
    assert!((s.ratio - (1.1 + 1.9 + 4.0) / 7.0).abs() < 1e-12);
    let real: Vec<NoiseStats> =
        [[1.1, 0.9, 1.0], [1.02, 1.0, 0.98], [1.06, 0.95, 1.03]].iter().map(|&f| noise_stats(&scaled(f), &reference)).collect();
    assert!(beyond_noise(&s, &real, 1.3).is_empty(), "{:?}", beyond_noise(&s, &real, 1.3));
    // Three times the error, or a 10% bias, is beyond it.
    assert!(!beyond_noise(&noise_stats(&scaled([1.3, 0.85, 1.0]), &reference), &real, 1.3).is_empty());
    assert!(!beyond_noise(&noise_stats(&scaled([1.1, 1.1, 1.1]), &reference), &real, 1.3).is_empty());
}
