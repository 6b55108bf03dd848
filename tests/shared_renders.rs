//! Whole scenes rendered by our rtrace against real rtrace's answers in
//! tests/data/renders (regenerate.sh there records them): Radiance's own
//! trans.rif and patterns.rif (in ../shared/radiance-tests/renders, read
//! there, never copied here; skipped with a notice when absent) and our
//! daylit courtyard radiance-scenes/daylight/daylight.rad (a `!gensky`
//! sky) and office with a mirror light shelf radiance-scenes/lightshelf
//! (virtual sources of the sun) and office behind a quarter-Klems BSDF
//! window radiance-scenes/bsdf_klems. Each case folder holds scene.txt (the scene files, oconv's
//! arguments), the hash of real oconv's frozen octree of them, the rays
//! (rays.txt: real vwrays of the views; points.rays: irradiance points;
//! sparse.rays: every fourth view ray), runs.txt and noise.txt. The octree
//! is built at test time by our oconv, with our generators first on PATH so
//! that the scenes' `!genprism`, `!genbox`, `!xform` and `!gensky` lines
//! run ours, and must be byte-identical to real oconv's. Our rtrace then
//! runs in the scene's folder with RAYPATH=<scratch>:. so that the scenes'
//! pictures and function files are found there and our own library files
//! are used; <scratch> holds our font tests/data/text/blocky.fnt as
//! helvet.fnt, the name the rifs' text patterns ask for (Radiance's
//! helvet.fnt is not ours; real rtrace had the same font the same way).
//!
//! runs.txt (`-ab 0`): `-dj 0` must agree with real rtrace to a median
//! relative difference of 1% over all values (what differs: specular
//! samples and `-dt`'s source-test statistics, whose random and ordering
//! details are not Radiance's), and `-dj 0 -dt 0 -ss 0 -u-` to real's
//! printed digits on every value, for the view rays and the irradiance
//! points (`-I`).
//!
//! noise.txt (`-ab 2`): the sparse view rays, then the points with `-I`, in
//! one session sharing an ambient file (as rad shares one between views),
//! at the rif's own settings (rad's for QUAL/VAR/DET/PEN/ZONE/EXP with -ab
//! 2, and render.opt) or, for daylight, rtrace's defaults. Per ray, the
//! error is |v − ref| / ref for the mean of the three channels, against a
//! converged reference (real rtrace with no cache, -ad 1024, 64 passes
//! averaged). Real rtrace's own error is, per statistic, the median over
//! five recorded sessions of the median and of the mean of those errors;
//! ours, run live, must have both within the factor noise.txt gives (1.3)
//! of real's. Why 1.3: real rtrace's sessions differ (-u+ seeds it from the
//! clock) and at these ray counts one session's statistic lies up to 1.25×
//! the median of five (its median errors run 2–3.5% on the rifs, most of it
//! the penumbra jitter of -dj .9 and the cache's interpolation; 0.1–0.4% on
//! the courtyard, whose light is mostly the sun's and the sky's, both
//! direct), so 1.3 passes an implementation as good as Radiance's. It fails
//! gross errors: at -ab 1 instead of 2 ours is 5× off; it does not see
//! subtler ones such as dropping the gradients (same errors), which
//! ambient_gradients.rs and the `-ab 0` goldens test instead. Ours runs
//! with one thread, which makes its answers deterministic (random numbers
//! seeded per ray, the cache filled in one order), so the test does not
//! flicker. Runtime: the three `-ab 2` sessions take about 20, 20 and 8 s
//! of one core in release, and run in parallel with each other; in debug
//! builds they are skipped with a notice (.ci/run runs this file in
//! release).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn values(text: &str) -> Vec<f64> {
    text.split_ascii_whitespace().map(|w| w.parse::<f64>().unwrap()).collect()
}

/// A case: its folder of goldens and the scene's folder.
struct Case {
    name: &'static str,
    data: PathBuf,
    scene: PathBuf,
}

/// The case, or None (with a notice) when its scene folder is absent.
fn case(name: &'static str) -> Option<Case> {
    let scene = match name {
        "daylight" => repo().join("radiance-scenes/daylight"),
        "lightshelf" => repo().join("radiance-scenes/lightshelf"),
        "bsdf_klems" => repo().join("radiance-scenes/bsdf_klems"),
        _ => repo().join("../shared/radiance-tests/renders"),
    };
    if !scene.is_dir() {
        eprintln!("notice: {} is absent; {name} not rendered", scene.display());
        return None;
    }
    Some(Case { name, data: repo().join("tests/data/renders").join(name), scene })
}

/// A folder of our own under the system temp folder, removed when this goes
/// out of scope; it holds our font as helvet.fnt, the octree and any
/// ambient file.
struct Scratch(PathBuf);

impl Scratch {
    fn new(tag: &str) -> Scratch {
        let d = std::env::temp_dir().join(format!("radiance-rs-renders-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        std::fs::copy(repo().join("tests/data/text/blocky.fnt"), d.join("helvet.fnt")).unwrap();
        Scratch(d)
    }

    fn raypath(&self) -> String {
        format!("{}:.", self.0.display())
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Our oconv's frozen octree of the files the case's scene.txt lists, made
/// in the scene's folder with our binaries first on PATH.
fn build_octree(c: &Case) -> Vec<u8> {
    let list = std::fs::read_to_string(c.data.join("scene.txt")).unwrap();
    let files: Vec<&str> =
        list.lines().filter(|l| !l.starts_with('#')).flat_map(str::split_ascii_whitespace).collect();
    assert!(!files.is_empty(), "scene.txt lists no files");
    let ours = Path::new(env!("CARGO_BIN_EXE_oconv")).parent().unwrap();
    let path = format!("{}:{}", ours.display(), std::env::var("PATH").unwrap_or_default());
    let out = Command::new(env!("CARGO_BIN_EXE_oconv"))
        .arg("-f")
        .args(&files)
        .current_dir(&c.scene)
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

/// Our octree of the case in the scratch folder, checked against the hash
/// of real oconv's.
fn octree(c: &Case, scratch: &Scratch) -> PathBuf {
    let octree = build_octree(c);
    let real = std::fs::read_to_string(c.data.join("real.oct.sha256")).unwrap();
    let real = real.split_whitespace().next().unwrap();
    assert_eq!(sha256(&octree), real, "{}: our oconv's octree ({} bytes) differs from real oconv's", c.name, octree.len());
    let file = scratch.0.join("scene.oct");
    std::fs::write(&file, &octree).unwrap();
    file
}

/// Lines of a case's run file that are not comments, split in `n` words and
/// the rest (the rtrace options).
fn run_lines(c: &Case, file: &str, n: usize) -> Vec<(Vec<String>, String)> {
    let text = std::fs::read_to_string(c.data.join(file)).unwrap();
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(|l| {
            let mut w = l.splitn(n + 1, char::is_whitespace);
            let head = (0..n).map(|_| w.next().unwrap().to_string()).collect();
            (head, w.next().unwrap_or("").to_string())
        })
        .collect()
}

/// Our rtrace's answers on `octree` for a case's rays file.
fn run_ours(c: &Case, scratch: &Scratch, octree: &Path, rays: &str, args: &[&str], opts: &str) -> (Vec<f64>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .arg("-h")
        .args(args)
        .args(opts.split_ascii_whitespace())
        .arg(octree)
        .current_dir(&c.scene)
        .env("RAYPATH", scratch.raypath())
        .stdin(Stdio::from(std::fs::File::open(c.data.join(rays)).unwrap()))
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
        println!("median relative difference {median:.2e}, largest {:.2e}", d[d.len() - 1]);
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

/// The `-ab 0` runs of runs.txt.
fn check_runs(name: &'static str) {
    let Some(c) = case(name) else { return };
    let scratch = Scratch::new(&format!("{name}-ab0"));
    let octree = octree(&c, &scratch);
    let mut failures = Vec::new();
    let lines = run_lines(&c, "runs.txt", 3);
    assert!(lines.len() >= 2, "runs.txt lists no runs");
    for (head, opts) in lines {
        let (golden, tolerance, rays) = (&head[0], head[1].parse::<f64>().unwrap(), &head[2]);
        let expected = values(&std::fs::read_to_string(c.data.join(golden)).unwrap());
        let (ours, stderr) = run_ours(&c, &scratch, &octree, rays, &[], &opts);
        print!("{name}/{golden} ({rays}, {opts}): ");
        let bad = compare(&ours, &expected, tolerance);
        if bad.is_empty() && tolerance == 0.0 {
            println!("all {} values to the printed digits", ours.len());
        }
        failures.extend(bad.iter().take(10).map(|b| format!("{name}/{golden} ({opts}): {b}; stderr: {stderr}")));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Errors of one set of answers against the reference.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Errors {
    /// Median and mean over the rays of |v − ref| / ref (mean channel).
    median: f64,
    mean: f64,
    /// RMS of v − ref over the mean of ref (reported, not checked: a few
    /// bright rays rule it).
    rms: f64,
}

fn mean_channels(v: &[f64]) -> Vec<f64> {
    v.chunks(3).map(|c| c.iter().sum::<f64>() / 3.0).collect()
}

/// The errors of `got` against `reference` (3 values per ray each).
fn errors(got: &[f64], reference: &[f64]) -> Errors {
    assert_eq!(got.len(), reference.len(), "{} values against a reference of {}", got.len(), reference.len());
    let (g, r) = (mean_channels(got), mean_channels(reference));
    let n = r.len() as f64;
    let mean_ref = r.iter().map(|v| v.abs()).sum::<f64>() / n;
    let floor = 1e-3 * mean_ref.max(1e-30);
    let mut rel: Vec<f64> = g.iter().zip(&r).map(|(a, b)| (a - b).abs() / b.abs().max(floor)).collect();
    rel.sort_by(f64::total_cmp);
    let rms = (g.iter().zip(&r).map(|(a, b)| (a - b) * (a - b)).sum::<f64>() / n).sqrt() / mean_ref;
    Errors { median: rel[rel.len() / 2], mean: rel.iter().sum::<f64>() / n, rms }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Real rtrace's error: per statistic, the median over its sessions
/// (`real` holds them one after the other).
fn real_errors(real: &[f64], reference: &[f64]) -> (Errors, usize) {
    let n = reference.len();
    assert!(n > 0 && real.len() % n == 0 && !real.is_empty(), "{} real values for a reference of {n}", real.len());
    let runs: Vec<Errors> = real.chunks(n).map(|r| errors(r, reference)).collect();
    let pick = |f: fn(&Errors) -> f64| median(runs.iter().map(f).collect());
    (Errors { median: pick(|e| e.median), mean: pick(|e| e.mean), rms: pick(|e| e.rms) }, runs.len())
}

/// What is wrong with our errors against real's at this factor, if anything.
fn within_noise(ours: &Errors, real: &Errors, factor: f64) -> Vec<String> {
    let mut bad = Vec::new();
    if ours.median > factor * real.median {
        bad.push(format!("median error {:.4} above {factor} × real's {:.4}", ours.median, real.median));
    }
    if ours.mean > factor * real.mean {
        bad.push(format!("mean error {:.4} above {factor} × real's {:.4}", ours.mean, real.mean));
    }
    bad
}

/// The `-ab 2` session of noise.txt. Release builds only: unoptimised, our
/// rtrace is about 7× slower and the three sessions would take minutes
/// (.ci/run runs this file with --release).
fn check_noise(name: &'static str) {
    if cfg!(debug_assertions) {
        eprintln!("notice: {name}'s -ab 2 session runs in release builds only (cargo test --release --test shared_renders)");
        return;
    }
    let Some(c) = case(name) else { return };
    let scratch = Scratch::new(&format!("{name}-ab2"));
    let octree = octree(&c, &scratch);
    let ambient = scratch.0.join("session.amb");
    let ambient = ambient.to_str().unwrap();
    let lines = run_lines(&c, "noise.txt", 3);
    assert!(!lines.is_empty(), "noise.txt lists no runs");
    let mut failures = Vec::new();
    for (head, opts) in lines {
        let (tag, rays, factor) = (&head[0], &head[1], head[2].parse::<f64>().unwrap());
        let reference = values(&std::fs::read_to_string(c.data.join(format!("{tag}.ref"))).unwrap());
        let real = values(&std::fs::read_to_string(c.data.join(format!("{tag}.real"))).unwrap());
        let t0 = std::time::Instant::now();
        let (ours, stderr) = run_ours(&c, &scratch, &octree, rays, &["--threads", "1", "-af", ambient], &opts);
        if ours.len() != reference.len() {
            failures.push(format!("{name}/{tag}: {} values for a reference of {}; stderr: {stderr}", ours.len(), reference.len()));
            continue;
        }
        let (real_e, sessions) = real_errors(&real, &reference);
        let ours_e = errors(&ours, &reference);
        println!(
            "{name}/{tag} ({} rays, {:.1} s): error median {:.4} mean {:.4} rms {:.4}; real's (median of {sessions} sessions) median {:.4} mean {:.4} rms {:.4}",
            reference.len() / 3,
            t0.elapsed().as_secs_f64(),
            ours_e.median,
            ours_e.mean,
            ours_e.rms,
            real_e.median,
            real_e.mean,
            real_e.rms
        );
        failures.extend(within_noise(&ours_e, &real_e, factor).into_iter().map(|b| format!("{name}/{tag} ({opts}): {b}")));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn trans_rif_matches_real_rtrace() {
    check_runs("trans");
}

#[test]
fn patterns_rif_matches_real_rtrace() {
    check_runs("patterns");
}

#[test]
fn daylight_matches_real_rtrace() {
    check_runs("daylight");
}

/// Our office with a mirror light shelf: the sun's images in the shelf's
/// mirrors at rtrace's default `-dr 2`.
#[test]
fn lightshelf_matches_real_rtrace() {
    check_runs("lightshelf");
}

#[test]
fn lightshelf_ab2_within_real_noise() {
    check_noise("lightshelf");
}

/// Our office behind a quarter-Klems BSDF window.
#[test]
fn bsdf_klems_matches_real_rtrace() {
    check_runs("bsdf_klems");
}

#[test]
fn bsdf_klems_ab2_within_real_noise() {
    check_noise("bsdf_klems");
}

#[test]
fn trans_rif_ab2_within_real_noise() {
    check_noise("trans");
}

#[test]
fn patterns_rif_ab2_within_real_noise() {
    check_noise("patterns");
}

#[test]
fn daylight_ab2_within_real_noise() {
    check_noise("daylight");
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

#[test]
fn the_noise_check_can_fail() {
    let reference = [1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 4.0, 4.0, 4.0];
    let scaled = |f: [f64; 3]| -> Vec<f64> { (0..9).map(|k| reference[k] * f[k / 3]).collect() };
    let e = errors(&scaled([1.1, 0.95, 1.0]), &reference);
    assert!((e.median - 0.05).abs() < 1e-12 && (e.mean - 0.05).abs() < 1e-12, "{e:?}");
    // Real: three sessions, the median of each statistic.
    let real: Vec<f64> = [[1.1, 0.9, 1.0], [1.02, 1.0, 0.98], [1.5, 1.0, 1.3]].iter().flat_map(|&f| scaled(f)).collect();
    let (r, n) = real_errors(&real, &reference);
    assert_eq!(n, 3);
    assert!((r.median - 0.1).abs() < 1e-12 && (r.mean - 0.2 / 3.0).abs() < 1e-12, "{r:?}");
    assert!(within_noise(&e, &r, 1.0).is_empty());
    let worse = errors(&scaled([1.2, 0.8, 1.0]), &reference);
    assert_eq!(within_noise(&worse, &r, 1.25).len(), 2);
    // A bias on a minority of rays: the median holds, the mean catches it.
    let biased = errors(&scaled([1.0, 1.0, 1.5]), &reference);
    assert_eq!(within_noise(&biased, &r, 1.25).len(), 1);
}
