//! Text patterns in Radiance's own test scenes, and the errors of a text
//! object we cannot set up.
//!
//! `shared_text_scenes_match_real_rtrace`: the disks of patterns.rif (its
//! materials patterns.mat: colortext and brighttext, words and test.txt,
//! squeezed and proportional) and the labelled balls of ballcompare.rad
//! (used by trans.rif: mixtext of materials and void), from
//! ../shared/radiance-tests/renders, rendered by real rtrace and ours on
//! the same frozen octree (real oconv's) at `-ab 0 -dj 0`, on rays aimed
//! at the text. The scenes ask for helvet.fnt, which the oracle does not
//! ship and we may not copy: both programs find our own font
//! (tests/data/text/blocky.fnt) under that name on RAYPATH. trans.rif's
//! sunset sky is left out here (shared_renders.rs renders the whole rif).
//! Skipped, with a notice, without the shared scenes or the oracle.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn oracle_bin() -> PathBuf {
    std::env::var("RADIANCE_ORACLE_BIN").map(PathBuf::from).unwrap_or_else(|_| {
        Path::new(&std::env::var("HOME").unwrap_or_default()).join(".cache/radiance-oracle/1.3.1/pyradiance/bin")
    })
}

/// A scratch folder of our own under the system temp folder.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("radiance-rs-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Rays on an nx × ny grid over a rectangle of the plane through `origin`
/// spanned by `du` and `dv`, all in direction `dir`, set back from the
/// plane by `back` along −dir. Grid points are offset by a small amount so
/// that none falls on a symmetry axis of the scene.
fn grid(origin: [f64; 3], du: [f64; 3], dv: [f64; 3], n: (usize, usize), dir: [f64; 3], back: f64) -> Vec<[f64; 6]> {
    let mut rays = Vec::new();
    for j in 0..n.1 {
        for i in 0..n.0 {
            let (u, v) = ((i as f64 + 0.4137) / n.0 as f64, (j as f64 + 0.5871) / n.1 as f64);
            let p: Vec<f64> = (0..3).map(|k| origin[k] + u * du[k] + v * dv[k] - back * dir[k]).collect();
            rays.push([p[0], p[1], p[2], dir[0], dir[1], dir[2]]);
        }
    }
    rays
}

fn rtrace(program: &Path, cwd: &Path, raypath: &str, args: &[&str], octree: &Path, rays: &[[f64; 6]]) -> Vec<f64> {
    let input: String = rays.iter().map(|r| format!("{} {} {} {} {} {}\n", r[0], r[1], r[2], r[3], r[4], r[5])).collect();
    let mut child = Command::new(program)
        .args(args)
        .arg(octree)
        .current_dir(cwd)
        .env("RAYPATH", raypath)
        .env("PATH", format!("{}:{}", oracle_bin().display(), std::env::var("PATH").unwrap_or_default()))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let writer = std::thread::spawn(move || {
        use std::io::Write;
        stdin.write_all(input.as_bytes()).unwrap();
    });
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    assert!(out.status.success(), "{} failed: {}", program.display(), String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).split_ascii_whitespace().map(|w| w.parse().unwrap()).collect()
}

/// A region of text to aim rays at: name and rays.
struct Region {
    name: &'static str,
    rays: Vec<[f64; 6]>,
}

fn check_scene(renders: &Path, tmp: &Path, name: &str, inputs: &[&str], regions: &[Region]) -> Vec<String> {
    let bin = oracle_bin();
    let lib = bin.join("../lib");
    let raypath = format!("{}:.:{}", tmp.display(), lib.display());
    let octree = tmp.join(format!("{name}.oct"));
    let out = Command::new(bin.join("oconv"))
        .arg("-f")
        .args(inputs)
        .current_dir(renders)
        .env("RAYPATH", &raypath)
        .env("PATH", format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default()))
        .output()
        .unwrap();
    assert!(out.status.success(), "{name}: real oconv failed: {}", String::from_utf8_lossy(&out.stderr));
    std::fs::write(&octree, &out.stdout).unwrap();
    let rays: Vec<[f64; 6]> = regions.iter().flat_map(|r| r.rays.iter().copied()).collect();
    // An ambient value so that unlit parts of the text show too; one
    // thread, so that -dt's hit statistics run in real rtrace's order.
    let opts = ["-h", "-ab", "0", "-dj", "0", "-av", ".1", ".1", ".1"];
    let real = rtrace(&bin.join("rtrace"), renders, &raypath, &opts, &octree, &rays);
    let mut ours_opts = vec!["--threads", "1"];
    ours_opts.extend_from_slice(&opts);
    let ours = rtrace(Path::new(env!("CARGO_BIN_EXE_rtrace")), renders, &raypath, &ours_opts, &octree, &rays);
    let mut failures = Vec::new();
    if real.len() != 3 * rays.len() || ours.len() != real.len() {
        failures.push(format!("{name}: {} values from real rtrace, {} from ours, for {} rays", real.len(), ours.len(), rays.len()));
        return failures;
    }
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-3);
    let mut diffs: Vec<f64> = ours.iter().zip(&real).map(|(&a, &b)| rel(a, b)).collect();
    let within = diffs.iter().filter(|&&d| d <= 1e-4).count();
    let close = diffs.iter().filter(|&&d| d <= 1e-3).count();
    diffs.sort_by(f64::total_cmp);
    let median = diffs[diffs.len() / 2];
    println!(
        "{name}: {} rays, median relative difference {median:.2e}, {:.1}% of values within 1e-4, largest {:.2e}",
        rays.len(),
        100.0 * within as f64 / diffs.len() as f64,
        diffs[diffs.len() - 1]
    );
    if median > 0.01 {
        failures.push(format!("{name}: median relative difference {median:.3e} above 1%"));
    }
    // The text covers less than half of the rays, so the median alone
    // would not see it wrong: 99.5% of the values must agree too.
    if close * 1000 < diffs.len() * 995 {
        failures.push(format!("{name}: only {close} of {} values within 0.1%", diffs.len()));
    }
    // Every region must show its text: foreground and background differ.
    let mut k = 0;
    for r in regions {
        let bright: Vec<f64> = (k..k + r.rays.len()).map(|i| real[3 * i] + real[3 * i + 1] + real[3 * i + 2]).collect();
        k += r.rays.len();
        let (lo, hi) = bright.iter().fold((f64::MAX, 0.0f64), |(lo, hi), &b| (lo.min(b), hi.max(b)));
        if hi < 1.5 * lo || hi <= 0.0 {
            failures.push(format!("{name}: region {} shows no text (brightness {lo:.3e} to {hi:.3e})", r.name));
        }
    }
    failures
}

#[test]
fn shared_text_scenes_match_real_rtrace() {
    let renders = repo().join("../shared/radiance-tests/renders");
    if !renders.join("patterns.mat").exists() {
        eprintln!("notice: {} not found; text scenes not compared", renders.display());
        return;
    }
    if !oracle_bin().join("rtrace").exists() {
        eprintln!("notice: real Radiance not found in {}; text scenes not compared", oracle_bin().display());
        return;
    }
    let tmp = scratch("text-scenes");
    std::fs::copy(repo().join("tests/data/text/blocky.fnt"), tmp.join("helvet.fnt")).unwrap();
    let down = [0.0, 0.0, -1.0];
    // Over the disks (tops near z = 1.03), text in the xy plane.
    let disk = |name, x0: f64, y0: f64, w: f64, h: f64| Region {
        name,
        rays: grid([x0, y0, 1.0], [w, 0.0, 0.0], [0.0, h, 0.0], (24, 48), down, 1.8),
    };
    let patterns = [
        disk("disk1 colortext Color", -5.62, 0.72, 0.24, 0.58),
        disk("disk4 brighttext Black", -4.12, 0.72, 0.24, 0.58),
        disk("disk5 brighttext test.txt", -4.22, 2.28, 0.42, 0.47),
        disk("disk6 colortext test.txt", -4.22, 3.78, 0.42, 0.47),
        Region { name: "all disks", rays: grid([-6.3, 0.2, 1.0], [4.6, 0.0, 0.0], [0.0, 4.6, 0.0], (40, 40), down, 1.8) },
    ];
    let mut failures = check_scene(
        &renders,
        &tmp,
        "patterns",
        &["basic.mat", "patterns.mat", "diorama_walls.rad", "closed_end.rad", "front_cap.rad", "disks.rad", "rect_fixture.rad"],
        &patterns,
    );
    // The labels lie in the plane x = −4 under each ball; rays come from +x.
    let west = [-1.0, 0.0, 0.0];
    let label = |name, y0: f64, z0: f64| Region {
        name,
        rays: grid([-4.0, y0 - 0.02, z0 - 0.02], [0.0, 0.54, 0.0], [0.0, 0.0, 0.24], (60, 24), west, 3.0),
    };
    let balls = [
        label("plastic2 label (black on void)", 1.0, 1.9),
        label("plasfunc label (void on white)", 3.5, 1.9),
        label("metal2 label (white on black)", 1.0, 0.9),
        label("metfunc label (black on white)", 3.5, 0.9),
    ];
    failures.extend(check_scene(
        &renders,
        &tmp,
        "ballcompare",
        &[
            "basic.mat",
            "diorama_walls.rad",
            "rect_opening.rad",
            "front_cap.rad",
            "ballcompare.rad",
            "spotlights.rad",
            "rect_fixture.rad",
            "trans_pane.rad",
        ],
        &balls,
    ));
    let _ = std::fs::remove_dir_all(&tmp);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A missing font: one line naming the scene file, line and object.
#[test]
fn a_missing_font_is_one_line_naming_file_line_and_object() {
    let tmp = scratch("text-errors");
    let scene = "void light l 0 0 3 1 1 1\nl source s 0 0 4 0 0 1 10\n\nvoid brighttext label\n3 nosuch.fnt . Hi\n0\n11 0 0 0 .1 0 0 0 -.1 0 1 .1\nlabel plastic p 0 0 5 .5 .5 .5 0 0\np polygon f 0 0 12 0 0 0 1 0 0 1 1 0 0 1 0\n";
    std::fs::write(tmp.join("scene.rad"), scene).unwrap();
    let oconv = Command::new(env!("CARGO_BIN_EXE_oconv")).arg("scene.rad").current_dir(&tmp).output().unwrap();
    assert!(oconv.status.success(), "{}", String::from_utf8_lossy(&oconv.stderr));
    std::fs::write(tmp.join("scene.oct"), &oconv.stdout).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .args(["-h", "scene.oct"])
        .current_dir(&tmp)
        .env("RAYPATH", ".")
        .stdin(Stdio::null())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let _ = std::fs::remove_dir_all(&tmp);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("scene.rad:4: cannot find font file \"nosuch.fnt\" for brighttext \"label\""),
        "{stderr}"
    );
}
