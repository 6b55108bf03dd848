//! plastic2, metal2, trans2, plasfunc … transdata and BRTDfunc against real
//! rtrace (tests/data/material, goldens made by regenerate.sh there, a link to
//! tests/data/pattern/regenerate.sh, which works on the folder it is run from). Each
//! case folder holds scene.rad, rays.txt and opts (deterministic settings:
//! `-ab 0 -dj 0 -dt 0 -ds 0 -ss 0`, so the specular sample is the mirror
//! direction), real oconv's real.oct and real rtrace's golden.txt. Ours runs
//! with RAYPATH=. (our own rayinit.cal).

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

/// Radiance refuses anisotropic roughness at or below 1e-6, and too few
/// arguments for a BRDF type.
#[test]
fn bad_material_arguments_are_fatal() {
    let dir = std::env::temp_dir().join(format!("material_args_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        ("void plastic2 m\n4 1 0 0 .\n0\n6 .5 .5 .5 .05 0 .1\n", "roughness too small"),
        ("void metdata m\n3 f x.dat .\n0\n4 .5 .5 .5 .1\n", "bad"),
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
