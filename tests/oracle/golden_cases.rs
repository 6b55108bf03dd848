//! What the tests of real rtrace's goldens over our own scenes share
//! (tests/antimatter.rs, tests/bsdf.rs): a folder's cases.txt, running a
//! tool there, comparing outputs token by token, and per-ray errors.
//! Include with `#[path = "oracle/golden_cases.rs"] mod golden_cases;`
//! beside `mod common;`.

#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Stdio};

/// One line of cases.txt: name, scene (its octree), rays file, options.
pub struct Case {
    pub name: String,
    pub scene: String,
    pub rays: String,
    pub options: Vec<String>,
}

/// The cases of `file`; an option word `D` stands for the words of `d`.
pub fn read_cases(file: &Path, d: &str) -> Vec<Case> {
    let text = std::fs::read_to_string(file).unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let w: Vec<&str> = l.split_ascii_whitespace().collect();
            let options = w[3..]
                .iter()
                .flat_map(|&o| if o == "D" { d.split(' ').collect() } else { vec![o] })
                .map(String::from)
                .collect();
            Case { name: w[0].into(), scene: w[1].into(), rays: w[2].into(), options }
        })
        .collect()
}

/// Run `program` in `dir` with `args` and RAYPATH, `stdin` as input:
/// stdout, stderr and the exit code.
pub fn run_in(dir: &Path, program: &Path, args: &[String], stdin: &[u8], raypath: &str) -> (String, String, Option<i32>) {
    use std::io::Write;
    let mut child = Command::new(program)
        .args(args)
        .current_dir(dir)
        .env("RAYPATH", raypath)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut input = child.stdin.take().unwrap();
    let stdin = stdin.to_vec();
    let writer = std::thread::spawn(move || input.write_all(&stdin));
    let out = child.wait_with_output().unwrap();
    // A tool that stops early may not read all its input.
    let _ = writer.join().unwrap();
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        out.status.code(),
    )
}

/// Token by token: numbers within `relative` (near zero relative to 1e-3),
/// words equal; lines keep their leading tabs (the depth of a traced ray).
pub fn disagreements(what: &str, ours: &str, real: &str, relative: f64) -> Vec<String> {
    let (ol, rl): (Vec<&str>, Vec<&str>) = (ours.lines().collect(), real.lines().collect());
    if ol.len() != rl.len() {
        return vec![format!("{what}: {} lines, real rtrace gave {}", ol.len(), rl.len())];
    }
    let mut bad = Vec::new();
    for (n, (a, b)) in ol.iter().zip(&rl).enumerate() {
        let depth = |l: &str| l.len() - l.trim_start_matches('\t').len();
        let (x, y): (Vec<&str>, Vec<&str>) = (a.split_ascii_whitespace().collect(), b.split_ascii_whitespace().collect());
        let same = depth(a) == depth(b)
            && x.len() == y.len()
            && x.iter().zip(&y).all(|(p, q)| match (p.parse::<f64>(), q.parse::<f64>()) {
                (Ok(p), Ok(q)) => (p - q).abs() <= relative * q.abs().max(1e-3),
                _ => p == q,
            });
        if !same {
            bad.push(format!("{what}: line {}: ours {a:?}, real {b:?}", n + 1));
        }
    }
    bad
}

/// Per-ray relative errors of `test` against `reference` (the shared
/// oracle statistics: relative to the reference, or to 1% of the median
/// positive value near zero), sorted.
pub fn relative_errors(test: &str, reference: &str) -> Vec<f64> {
    let values = |s: &str| crate::common::parse_values(s).unwrap();
    let (mut e, _) = crate::common::rel_errors(&values(reference), &values(test)).unwrap();
    e.sort_by(f64::total_cmp);
    e
}
