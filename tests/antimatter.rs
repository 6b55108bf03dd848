//! antimatter against real rtrace (tests/data/antimatter: our scenes from
//! make_scenes.py, -I points from make_points.py, view rays, octrees and
//! goldens from real vwrays, oconv and rtrace in regenerate.sh there).
//!
//! * `hole`: a box with two spherical holes, one with void mod1 (the box's
//!   inside shows), one shading its cut face red; views from outside, and
//!   from a point inside an antimatter sphere; `-oMmLn` fields, `-otvM`
//!   traces (the rays that pass clipped surfaces, shadow rays among them).
//! * `plate`, `area`: a drilled plate between lights (a sphere, a distant
//!   source, a big polygon at `-ds .2`) and the floor: shadow rays through
//!   antimatter, the shadow cache (default `-dt`), the early blocker test.
//! * `overlap`: two overlapping antimatters listing one common modifier.
//! * `coincident`: antimatter faces coincident with a box's faces.
//! * `names`: modifier names resolved as Radiance resolves them.
//! * `instance`: an instance with a modifier that is cut, and one with its
//!   own materials (never cut).
//!
//! Every case of cases.txt at deterministic settings: our rtrace on the
//! octree gives real rtrace's values to the printed digits. At `-ab 1` our
//! error against real rtrace is within real rtrace's own (the same rays in
//! reverse order: another random sequence). Our oconv makes real oconv's
//! octrees byte for byte, so the values hold for both.

#[path = "oracle/common.rs"]
mod common;
#[path = "oracle/golden_cases.rs"]
mod golden_cases;

use golden_cases::Case;

use std::path::{Path, PathBuf};
use std::process::Command;

/// Values are printed to 7 digits; near zero the difference is taken
/// relative to 1e-3.
const RELATIVE: f64 = 1e-5;

/// The deterministic settings `D` of cases.txt.
const D: &str = "-ab 0 -dj 0 -ds 0 -dt 0 -ss 0 -u- -av .05 .05 .05";

fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/antimatter")
}

fn cases() -> Vec<Case> {
    golden_cases::read_cases(&data().join("cases.txt"), D)
}

/// Run `program` in the data folder with `args`, `stdin` as input.
fn run(program: &Path, args: &[String], stdin: &[u8], raypath: &str) -> (String, String, bool) {
    let (out, err, code) = golden_cases::run_in(&data(), program, args, stdin, raypath);
    (out, err, code == Some(0))
}

fn ours(tool: &str) -> PathBuf {
    match tool {
        "oconv" => PathBuf::from(env!("CARGO_BIN_EXE_oconv")),
        _ => PathBuf::from(env!("CARGO_BIN_EXE_rtrace")),
    }
}

/// Our rtrace on a case (one thread: the shadow-test statistics and cache
/// of `-dt` > 0 are then those of real rtrace's one process).
fn our_rtrace(case: &Case, rays: &[u8]) -> String {
    let mut args: Vec<String> = vec!["--threads".into(), "1".into(), "-h".into()];
    args.extend(case.options.iter().cloned());
    args.push(format!("{}.oct", case.scene));
    let (out, err, ok) = run(&ours("rtrace"), &args, rays, ".");
    assert!(ok, "{}: our rtrace failed: {err}", case.name);
    out
}

fn rays_of(case: &Case) -> Vec<u8> {
    std::fs::read(data().join("rays").join(format!("{}.txt", case.rays))).unwrap()
}

fn golden(name: &str) -> String {
    std::fs::read_to_string(data().join("expected").join(format!("{name}.txt"))).unwrap()
}

fn disagreements(what: &str, ours: &str, real: &str) -> Vec<String> {
    golden_cases::disagreements(what, ours, real, RELATIVE)
}

#[test]
fn deterministic_cases_match_real_rtrace() {
    let mut failures = Vec::new();
    let mut checked = 0;
    for case in cases().iter().filter(|c| !c.name.ends_with("_ab1")) {
        let want = golden(&case.name);
        assert!(want.lines().count() >= 100, "{}: too few rays", case.name);
        let got = our_rtrace(case, &rays_of(case));
        failures.extend(disagreements(&case.name, &got, &want).into_iter().take(5));
        checked += 1;
    }
    assert!(checked >= 16, "only {checked} cases");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

use golden_cases::relative_errors;

/// At `-ab 1` (an ambient cache, the leak test, ambient rays through
/// antimatter) our error against real rtrace is no more than real rtrace's
/// own with the rays in reverse order, median, p90 and p95, with a 25%
/// allowance (and 0.002 absolute, for medians near zero).
#[test]
fn one_bounce_is_within_real_rtrace_s_noise() {
    let mut failures = Vec::new();
    for case in cases().iter().filter(|c| c.name.ends_with("_ab1")) {
        let real = golden(&case.name);
        let real_again = golden(&format!("{}_rev", case.name));
        let got = our_rtrace(case, &rays_of(case));
        let ours = relative_errors(&got, &real);
        let noise = relative_errors(&real_again, &real);
        for q in [0.5, 0.9, 0.95] {
            let (o, n) = (common::percentile(&ours, q), common::percentile(&noise, q));
            eprintln!("{}: q{q}: ours {o:.4}, real's own {n:.4}", case.name);
            if o > 1.25 * n + 0.002 {
                failures.push(format!("{}: quantile {q}: ours {o:.4}, real rtrace's own {n:.4}", case.name));
            }
        }
        // The noise is real: the second run differs.
        assert!(common::percentile(&noise, 0.9) > 1e-3, "{}: real's two runs agree", case.name);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Our oconv makes the octrees real oconv made (so our rtrace's values on
/// them hold for octrees of either), the frozen instanced one included.
#[test]
fn our_oconv_makes_real_octrees() {
    for scene in ["hole", "plate", "area", "overlap", "coincident", "names", "instance", "thing"] {
        let mut args = vec![format!("{scene}.rad")];
        if scene == "thing" {
            args.insert(0, "-f".into());
        }
        let out = Command::new(ours("oconv")).args(&args).current_dir(data()).output().unwrap();
        assert!(out.status.success(), "{scene}: {}", String::from_utf8_lossy(&out.stderr));
        let want = std::fs::read(data().join(format!("{scene}.oct"))).unwrap();
        assert!(out.stdout == want, "{scene}: our octree differs from real oconv's");
    }
}

/// A message without the "FILE:LINE: " ours put before the words.
fn without_location(line: &str, file: &str) -> String {
    let prefix = format!("{file}:");
    let Some(at) = line.find(&prefix) else { return line.to_string() };
    let rest = &line[at + prefix.len()..];
    let digits = rest.len() - rest.trim_start_matches(|c: char| c.is_ascii_digit()).len();
    match rest[digits..].strip_prefix(": ") {
        Some(words) if digits > 0 => format!("{}{words}", &line[..at]),
        _ => line.to_string(),
    }
}

/// Real rtrace's messages for the scenes in errors/: the same words (ours
/// name the scene file and line too), the same exit status.
#[test]
fn messages_are_real_rtrace_s() {
    let table = golden("errors");
    let mut seen = 0;
    for line in table.lines() {
        let mut f = line.splitn(3, '\t');
        let (name, status, msgs) = (f.next().unwrap(), f.next().unwrap(), f.next().unwrap_or(""));
        let rad = format!("errors/{name}.rad");
        let oct = std::env::temp_dir().join(format!("antimatter-{}-{name}.oct", std::process::id()));
        let (octree, err, ok) = run(&ours("oconv"), &[rad.clone()], b"", ".");
        assert!(ok, "{name}: our oconv failed: {err}");
        std::fs::write(&oct, octree).unwrap();
        let args = vec!["-h".to_string(), oct.display().to_string()];
        let (_, err, ok) = run(&ours("rtrace"), &args, b"0 0 5 0 0 -1\n", ".");
        std::fs::remove_file(&oct).unwrap();
        assert_eq!(ok, status == "0", "{name}: exit status (real's {status}): {err}");
        let want: Vec<&str> = msgs.split('|').filter(|m| !m.is_empty()).collect();
        let got: Vec<String> = err
            .lines()
            .filter(|l| !l.contains("no light sources"))
            .map(|l| without_location(l, &rad))
            .collect();
        assert_eq!(got, want, "{name}: our messages {err:?}");
        if status != "0" {
            assert!(err.contains(&format!("{rad}:")), "{name}: the fatal message names no file and line: {err}");
        }
        seen += 1;
    }
    assert_eq!(seen, 3);
}

/// What the goldens test: rays meet both antimatters, the red cut face and
/// the inside of the box; traced shadow rays pass clipped surfaces.
#[test]
fn the_goldens_see_antimatter_at_work() {
    let fields = golden("hole_fields");
    for m in ["hole", "cut", "boxmat", "floor"] {
        assert!(fields.split_ascii_whitespace().any(|w| w == m), "hole rays never hit {m}");
    }
    let trace = golden("hole_trace");
    // A shadow ray that passes the clipped box on its way to the lamp:
    // the lamp's full 60 seen through boxmat and the cut sphere.
    assert!(trace.lines().any(|l| l.contains("6.000000e+01") && l.ends_with("boxmat\t")));
    // Red cut faces: red well above green.
    let red = golden("hole_a")
        .lines()
        .filter(|l| {
            let v: Vec<f64> = l.split_ascii_whitespace().map(|w| w.parse().unwrap()).collect();
            v[0] > 4.0 * v[1] && v[0] > 0.01
        })
        .count();
    assert!(red > 30, "only {red} rays see the red cut face");
}

/// Live: the goldens are what real rtrace gives now.
#[test]
fn goldens_are_real_rtrace_s_now() {
    let Some(real) = common::oracle() else {
        eprintln!("notice: real Radiance not installed; live antimatter checks skipped");
        return;
    };
    let raypath = &real.env.iter().find(|(k, _)| k == "RAYPATH").unwrap().1;
    for case in cases().iter().filter(|c| !c.name.ends_with("_ab1")) {
        let mut args: Vec<String> = vec!["-h".into()];
        args.extend(case.options.iter().cloned());
        args.push(format!("{}.oct", case.scene));
        let (out, err, ok) = run(&real.rtrace, &args, &rays_of(case), raypath);
        assert!(ok, "{}: real rtrace failed: {err}", case.name);
        assert!(out == golden(&case.name), "{}: real rtrace now differs from its golden (run regenerate.sh)", case.name);
    }
}
