//! Virtual light sources from mirrors (`-dr`, `-dp`) against real rtrace:
//! tests/data/virtual holds our own scenes (a lamp beside a mirror with a
//! blocker, a bulb between two facing mirrors, a mirror light shelf under
//! gensky's sun behind glass, a spotlight on a round floor mirror and a
//! wall mirror, a prism1 and a prism2 window of our own bend.cal), real
//! oconv's octrees and real rtrace's answers for view
//! rays and irradiance points at each option line of runs.txt, made by
//! regenerate.sh there. Deterministic settings (`-dj 0 -dt 0 -u-`) and the
//! default `-dt` at one thread (whose statistics are then real's) agree to
//! the printed digits.

#[path = "oracle/common.rs"]
#[allow(dead_code)]
mod common;
#[path = "oracle/golden_cases.rs"]
#[allow(dead_code)]
mod golden_cases;

use golden_cases::disagreements;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// Values printed to 7 digits; near zero the difference is taken relative to 1e-3.
const RELATIVE: f64 = 1e-5;

fn here() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/virtual")
}

fn numbers(text: &str) -> Vec<f64> {
    text.split_ascii_whitespace().map(|w| w.parse::<f64>().unwrap()).collect()
}

fn runs() -> Vec<String> {
    std::fs::read_to_string(here().join("runs.txt")).unwrap().lines().map(str::to_owned).collect()
}

/// Our rtrace (one thread) in a case folder on its real.oct.
fn rtrace(case: &Path, opts: &str, irradiance: bool, input: &str) -> (String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .args(["--threads", "1", "-h"])
        .args(irradiance.then_some("-I"))
        .args(opts.split_ascii_whitespace())
        .arg("real.oct")
        .current_dir(case)
        .env("RAYPATH", ".")
        // The shelf's octree names `!gensky`: ours is found first.
        .env("PATH", our_path())
        .stdin(Stdio::from(std::fs::File::open(case.join(input)).unwrap()))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}: {}", case.display(), String::from_utf8_lossy(&out.stderr));
    (String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// PATH with our binaries first.
fn our_path() -> std::ffi::OsString {
    let bin = Path::new(env!("CARGO_BIN_EXE_rtrace")).parent().unwrap().to_path_buf();
    let rest = std::env::var_os("PATH").unwrap_or_default();
    std::env::join_paths(std::iter::once(bin).chain(std::env::split_paths(&rest))).unwrap()
}

const CASES: [&str; 5] = ["lamp", "facing", "shelf", "spot", "prism"];

#[test]
fn virtual_sources_match_real_rtrace() {
    let mut failures = Vec::new();
    for case in CASES {
        let dir = here().join(case);
        for (k, opts) in runs().iter().enumerate() {
            for (irradiance, input, ext) in [(false, "rays.txt", "txt"), (true, "irradiance.rays", "irr")] {
                let golden = std::fs::read_to_string(dir.join(format!("golden/{}.{ext}", k + 1))).unwrap();
                let (stdout, _) = rtrace(&dir, opts, irradiance, input);
                let name = format!("{case} [{opts}]{}", if irradiance { " -I" } else { "" });
                failures.extend(disagreements(&name, &stdout, &golden, RELATIVE));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The goldens test something: each scene's mirrors add light at some
/// point with `-dr 1` over `-dr 0`, and the facing mirrors add more with
/// every relay.
#[test]
fn goldens_see_the_mirrors() {
    let total = |case: &str, k: usize| -> f64 {
        numbers(&std::fs::read_to_string(here().join(format!("{case}/golden/{k}.irr"))).unwrap()).iter().sum()
    };
    for case in CASES {
        assert!(total(case, 2) > 1.1 * total(case, 1), "{case}: -dr 1 adds little over -dr 0");
    }
    assert!(total("facing", 3) > total("facing", 2) && total("facing", 4) > total("facing", 3));
}

/// A mirror on a surface that cannot relay (a sphere) is warned about as
/// real rtrace warns, and lights nothing through images.
#[test]
fn mirrors_that_cannot_relay_are_warned_about() {
    let dir = std::env::temp_dir().join(format!("virtual-ball-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = "void light bright 0 0 3 100 100 100\nbright sphere bulb 0 0 4 0 0 1.5 0.1\n\
                 void mirror silver 0 0 3 .9 .9 .9\nsilver sphere ball 0 0 4 1 0 1 0.3\n";
    std::fs::write(dir.join("scene.rad"), scene).unwrap();
    let oct = Command::new(env!("CARGO_BIN_EXE_oconv")).arg("scene.rad").current_dir(&dir).output().unwrap();
    std::fs::write(dir.join("real.oct"), oct.stdout).unwrap();
    std::fs::write(dir.join("p.txt"), "0 0 0.001 0 0 1\n").unwrap();
    let (with, stderr) = rtrace(&dir, "-ab 0 -dr 2", true, "p.txt");
    let (without, _) = rtrace(&dir, "-ab 0 -dr 0", true, "p.txt");
    assert_eq!(stderr.trim(), "rtrace: warning - secondary sources not supported for sphere \"ball\"");
    assert_eq!(with, without);
    std::fs::remove_dir_all(&dir).ok();
}
