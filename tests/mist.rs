//! Mist and the participating medium against real rtrace (tests/data/mist;
//! goldens made by regenerate.sh there). Our oconv makes the octrees of
//! `octrees.txt`; our rtrace runs each case of `cases.txt` (one thread, so
//! the run does not depend on the machine).
//!
//! - `exact` cases (absorption, the ambient value scattered in, shadow rays
//!   through mist, global `-me/-ma/-mg`, `-I`, `-i`) have no random part:
//!   ours must give real rtrace's printed digits (one unit of the 7th
//!   digit). `near` cases (the global medium through a dielectric ball and
//!   an interface slab) must be within 1e-3: there ours and real differ by
//!   up to 5e-3 even without a medium, as they did before mist was built.
//! - `mc` cases (single scattering from a spotlight named by a box of
//!   mist, `-ms`, `-ab 1` in fog) are Monte Carlo: the mean over each group
//!   of rays (the view point outside the mist, the one inside it, all) must
//!   be within 5 σ of the mean of real's two runs, σ being the standard
//!   error of one run's mean, estimated from the two runs' per-ray
//!   differences (each ray's random numbers are its own: σ² = Σ d² / 2n²).
//!   Ours and the mean of real's two then differ by about 1.2 σ typically.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/mist")
}

fn lines(file: &str) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(data().join(file)).unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split_ascii_whitespace().map(str::to_string).collect())
        .collect()
}

struct Case {
    name: String,
    octree: String,
    rays: String,
    /// Relative tolerance per value for the deterministic kinds; None
    /// for Monte Carlo cases.
    tolerance: Option<f64>,
    opts: Vec<String>,
}

fn cases() -> Vec<Case> {
    lines("cases.txt")
        .into_iter()
        .map(|w| {
            let tolerance = match w[3].as_str() {
                "exact" => Some(2e-6),
                "near" => Some(1e-3),
                "mc" => None,
                k => panic!("cases.txt: unknown kind {k}"),
            };
            Case { name: w[0].clone(), octree: w[1].clone(), rays: w[2].clone(), tolerance, opts: w[4..].to_vec() }
        })
        .collect()
}

fn case(name: &str) -> Case {
    cases().into_iter().find(|c| c.name == name).unwrap()
}

/// Our oconv's octree of `files` (relative to the data folder), made once
/// per test under the target's temporary folder as `name.oct`.
fn octree_of(name: &str, files: &[String]) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("mist-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join(format!("{name}.oct"));
    let made = Command::new(env!("CARGO_BIN_EXE_oconv"))
        .args(files)
        .current_dir(data())
        .stdout(Stdio::from(std::fs::File::create(&out).unwrap()))
        .output()
        .unwrap();
    assert!(made.status.success(), "oconv {files:?}: {}", String::from_utf8_lossy(&made.stderr));
    out
}

fn octree(name: &str) -> PathBuf {
    let row = lines("octrees.txt").into_iter().find(|w| w[0] == name).unwrap();
    octree_of(name, &row[1..])
}

/// Our rtrace on `oct` with `opts`, rays from `rays`: (stdout, stderr, exit code).
fn run(oct: &Path, opts: &[String], rays: &str) -> (String, String, i32) {
    let out = Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .args(["--threads", "1", "-h"])
        .args(opts)
        .arg(oct)
        .current_dir(data())
        .env("RAYPATH", ".")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .and_then(|mut child| {
            use std::io::Write;
            child.stdin.take().unwrap().write_all(rays.as_bytes())?;
            child.wait_with_output()
        })
        .unwrap();
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (text(&out.stdout), text(&out.stderr), out.status.code().unwrap_or(-1))
}

fn values(text: &str) -> Vec<[f64; 3]> {
    let v: Vec<f64> = text.split_ascii_whitespace().map(|w| w.parse().unwrap()).collect();
    v.chunks(3).map(|c| [c[0], c[1], c[2]]).collect()
}

fn ours(c: &Case, oct: &Path) -> Vec<[f64; 3]> {
    let rays = std::fs::read_to_string(data().join(&c.rays)).unwrap();
    let (out, err, code) = run(oct, &c.opts, &rays);
    assert_eq!(code, 0, "{}: {err}", c.name);
    values(&out)
}

fn expected(file: &str) -> Vec<[f64; 3]> {
    values(&std::fs::read_to_string(data().join("expected").join(file)).unwrap())
}

#[test]
fn deterministic_cases_give_real_rtrace_s_digits() {
    let mut report = Vec::new();
    for c in cases().iter() {
        let Some(tolerance) = c.tolerance else { continue };
        let real = expected(&format!("{}.real", c.name));
        let ours = ours(c, &octree(&c.octree));
        assert_eq!(ours.len(), real.len(), "{}", c.name);
        let bad: Vec<usize> = (0..real.len())
            .filter(|&i| (0..3).any(|k| (ours[i][k] - real[i][k]).abs() > tolerance * real[i][k].abs().max(1e-3)))
            .collect();
        report.push(format!("{}: {} rays, {} differ", c.name, real.len(), bad.len()));
        assert!(bad.is_empty(), "{}: rays {:?} differ (first: ours {:?}, real {:?})", c.name, bad, ours[bad[0]], real[bad[0]]);
    }
    eprintln!("{}", report.join("\n"));
}

/// Group means of channel `k` and the standard error of one run's mean.
struct Means {
    ours: f64,
    real: f64,
    sigma: f64,
}

fn means(ours: &[[f64; 3]], real1: &[[f64; 3]], real2: &[[f64; 3]], k: usize) -> Means {
    let n = ours.len() as f64;
    let mean = |v: &[[f64; 3]]| v.iter().map(|x| x[k]).sum::<f64>() / n;
    let d2: f64 = real1.iter().zip(real2).map(|(a, b)| (a[k] - b[k]).powi(2)).sum();
    Means { ours: mean(ours), real: 0.5 * (mean(real1) + mean(real2)), sigma: (d2 / 2.0).sqrt() / n }
}

/// The groups of a case's rays: the room's view rays are 150 directions
/// from outside the box of mist, then 50 from inside it, each repeated
/// alike; every case's rays also make one group of all.
fn groups(n: usize) -> Vec<(&'static str, std::ops::Range<usize>)> {
    let split = n * 3 / 4;
    vec![("outside", 0..split), ("inside", split..n), ("all", 0..n)]
}

/// The largest |ours − real| / σ over a case's groups and channels.
fn worst_deviation(name: &str, ours: &[[f64; 3]], report: &mut Vec<String>) -> f64 {
    let real1 = expected(&format!("{name}.real1"));
    let real2 = expected(&format!("{name}.real2"));
    assert_eq!((ours.len(), real2.len()), (real1.len(), real1.len()), "{name}");
    let mut worst: f64 = 0.0;
    for (group, range) in groups(ours.len()) {
        for k in 0..3 {
            let m = means(&ours[range.clone()], &real1[range.clone()], &real2[range.clone()], k);
            let dev = (m.ours - m.real).abs() / m.sigma.max(1e-12);
            if k == 0 {
                report.push(format!(
                    "{name} {group}: ours {:.5} real {:.5} (σ {:.2}%), {:.2} σ",
                    m.ours,
                    m.real,
                    100.0 * m.sigma / m.real,
                    dev
                ));
            }
            worst = worst.max(dev);
        }
    }
    worst
}

#[test]
fn scattering_agrees_with_real_rtrace_within_its_noise() {
    let mut report = Vec::new();
    for c in cases().iter().filter(|c| c.tolerance.is_none()) {
        let ours = ours(c, &octree(&c.octree));
        let worst = worst_deviation(&c.name, &ours, &mut report);
        assert!(worst < 5.0, "{}: {worst:.1} σ from real rtrace\n{}", c.name, report.join("\n"));
    }
    eprintln!("{}", report.join("\n"));
}

/// The comparison can tell: without its source list the box of mist
/// scatters no spotlight, and the means are far outside real's noise.
#[test]
fn the_spotlight_s_scattering_is_what_is_measured() {
    let c = case("room_fog_ms");
    let fog = std::fs::read_to_string(data().join("fogbox.rad")).unwrap();
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("mist-nosrc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let nosrc = dir.join("fogbox_nosrc.rad");
    std::fs::write(&nosrc, fog.replacen("void mist fog\n1 spot\n", "void mist fog\n0\n", 1)).unwrap();
    let oct = octree_of("roomfog_nosrc", &["room.rad".to_string(), nosrc.display().to_string()]);
    let mut report = Vec::new();
    let worst = worst_deviation(&c.name, &ours(&c, &oct), &mut report);
    assert!(worst > 20.0, "only {worst:.1} σ without the source list:\n{}", report.join("\n"));
}

/// Faulty mists: real rtrace's messages, with the file and line in front of
/// fatal ones, and its exit codes.
#[test]
fn faulty_mists_are_refused_as_real_rtrace_refuses_them() {
    for name in ["bad_args", "many_sources", "unknown_source"] {
        let real = std::fs::read_to_string(data().join("expected").join(format!("{name}.err"))).unwrap();
        let (messages, status) = real.trim_end().rsplit_once('\n').unwrap();
        let status: i32 = status.strip_prefix("exit ").unwrap().parse().unwrap();
        let oct = octree_of(name, &["boxes.rad".to_string(), format!("{name}.rad")]);
        let (out, err, code) = run(&oct, &[], "0 0 3 0 0 -1\n");
        assert_eq!(code, status, "{name}: {err}");
        let expected: Vec<String> = messages
            .lines()
            .map(|l| match l.split_once(" - ") {
                // Fatal messages name where the mist was defined.
                Some((head, msg)) if !head.ends_with("warning") => format!("{head} - {name}.rad:3: {msg}"),
                _ => l.to_string(),
            })
            .collect();
        assert_eq!(err.lines().collect::<Vec<_>>(), expected, "{name}");
        assert_eq!(out.lines().count(), usize::from(status == 0), "{name}");
    }
}
