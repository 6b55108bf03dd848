//! Our rpict against real rpict on every oracle scene (radiance-scenes/*
//! with a scene.rad and a view.vf; office.rad is a benchmark's) for each
//! of the six view types, at -ab 0 -ps 1 -pj 0 -dj 0, and once with the
//! default adaptive sampling at -pj 0.
//! Skips with a notice when real Radiance is not installed.

use std::path::{Path, PathBuf};
use std::process::Command;

use radiance::io::picture::{read_picture, Picture};

fn oracle() -> Option<(PathBuf, String)> {
    let bin = std::env::var_os("RADIANCE_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/root/.cache/radiance-oracle/1.3.1/pyradiance/bin"));
    let lib = std::env::var("RADIANCE_LIB")
        .unwrap_or_else(|_| "/root/.cache/radiance-oracle/1.3.1/pyradiance/lib".to_string());
    if bin.join("rpict").exists() && bin.join("oconv").exists() {
        Some((bin, format!(".:{lib}")))
    } else {
        eprintln!("notice: real Radiance not installed; skipping the rpict oracle comparison");
        None
    }
}

const VIEWS: &[&str] = &[
    "-vtv",
    "-vtl -vh 4 -vv 3",
    "-vtc -vh 180 -vv 60",
    "-vth -vh 180 -vv 180",
    "-vta -vh 180 -vv 180",
    "-vts -vh 180 -vv 180",
];

fn render(program: &Path, dir: &Path, raypath: &str, args: &[String]) -> Picture {
    let out = Command::new(program).args(args).current_dir(dir).env("RAYPATH", raypath).output().unwrap();
    assert!(out.status.success(), "{} {args:?}: {}", program.display(), String::from_utf8_lossy(&out.stderr));
    read_picture(&mut &out.stdout[..]).unwrap()
}

fn pixel_diff(a: [f32; 3], b: [f32; 3]) -> f64 {
    let m = a.iter().chain(&b).fold(0f32, |m, &v| m.max(v)) as f64;
    let d = (0..3).map(|i| (a[i] - b[i]).abs() as f64).fold(0.0, f64::max);
    if m <= 1e-30 { 0.0 } else { d / m }
}

/// (median relative difference, share of pixels within 1%).
fn compare(ours: &Picture, real: &Picture) -> (f64, f64) {
    let mut d: Vec<f64> = (0..real.height)
        .flat_map(|y| (0..real.width).map(move |x| (x, y)))
        .map(|(x, y)| pixel_diff(ours.value(x, y), real.value(x, y)))
        .collect();
    d.sort_by(f64::total_cmp);
    (d[d.len() / 2], d.iter().filter(|&&v| v <= 0.01).count() as f64 / d.len() as f64)
}

#[test]
fn every_scene_and_view_type_matches_real_rpict() {
    let Some((bin, raypath)) = oracle() else { return };
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("radiance-scenes");
    let tmp = std::env::temp_dir().join(format!("rpict-oracle-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let ours = PathBuf::from(env!("CARGO_BIN_EXE_rpict"));
    let mut scenes: Vec<_> = std::fs::read_dir(&root).unwrap().filter_map(|e| e.ok()).map(|e| e.path()).collect();
    scenes.sort();
    let mut report = Vec::new();
    for scene in scenes.iter().filter(|s| s.join("view.vf").exists() && s.join("scene.rad").exists()) {
        let name = scene.file_name().unwrap().to_string_lossy().to_string();
        let oct = tmp.join(format!("{name}.oct"));
        let out = Command::new(bin.join("oconv")).args(["-f", "scene.rad"]).current_dir(scene).env("RAYPATH", &raypath).output().unwrap();
        assert!(out.status.success(), "oconv {name}");
        std::fs::write(&oct, out.stdout).unwrap();
        // The scene's own rendering options (mirror_seam: -dr 0).
        let extra: Vec<String> = std::fs::read_to_string(scene.join("rtrace.opt"))
            .map(|t| t.split_whitespace().map(str::to_string).collect())
            .unwrap_or_default();
        let mut runs: Vec<(String, Vec<String>)> = VIEWS
            .iter()
            .map(|v| (v.to_string(), format!("{v} -x 48 -y 48 -ab 0 -ps 1 -pj 0 -dj 0")))
            .map(|(v, a)| (v, a.split_whitespace().map(str::to_string).collect()))
            .collect();
        runs.push(("-ps 4".into(), "-x 64 -y 64 -pj 0".split_whitespace().map(str::to_string).collect()));
        for (label, view_args) in runs {
            let mut args = vec!["-vf".to_string(), scene.join("view.vf").display().to_string()];
            args.extend(view_args);
            args.extend(extra.iter().cloned());
            args.push(oct.display().to_string());
            let real = render(&bin.join("rpict"), scene, &raypath, &args);
            let mine = render(&ours, scene, &raypath, &args);
            assert_eq!((mine.width, mine.height), (real.width, real.height), "{name} {label}: size");
            let (median, share) = compare(&mine, &real);
            report.push(format!("{name:18} {label:22} median {median:.5} within 1%: {:.1}%", 100.0 * share));
            assert!(median <= 0.01, "{name} {label}: median difference {median}");
            // Random specular sampling (metal, trans) differs from Radiance's
            // sequence; everything else is the same ray.
            assert!(share >= 0.90, "{name} {label}: only {:.1}% of pixels within 1%", 100.0 * share);
        }
    }
    eprintln!("{}", report.join("\n"));
    std::fs::remove_dir_all(&tmp).ok();
}

/// radiance-scenes/curved_backfaces (no random sampling) and its octree
/// made by real oconv in a fresh folder: (scene, folder, octree).
fn curved_backfaces(bin: &Path, raypath: &str, tag: &str) -> (PathBuf, PathBuf, PathBuf) {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("radiance-scenes/curved_backfaces");
    let tmp = std::env::temp_dir().join(format!("rpict-oracle-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let oct = tmp.join("scene.oct");
    let out = Command::new(bin.join("oconv")).args(["-f", "scene.rad"]).current_dir(&scene).env("RAYPATH", raypath).output().unwrap();
    assert!(out.status.success(), "oconv curved_backfaces");
    std::fs::write(&oct, out.stdout).unwrap();
    (scene, tmp, oct)
}

/// -i, clipping planes, shift and lift, -pa 0, -dv-: every pixel within 1%
/// on a scene without random sampling.
#[test]
fn view_and_irradiance_options_match_real_rpict() {
    let Some((bin, raypath)) = oracle() else { return };
    let (scene, tmp, oct) = curved_backfaces(&bin, &raypath, "opts");
    let ours = PathBuf::from(env!("CARGO_BIN_EXE_rpict"));
    for extra in ["-i", "-vo 1 -va 6", "-vs 0.2 -vl -0.1", "-pa 0 -x 40 -y 30", "-dv-", "-vth -vh 180 -vv 180 -vo 0.5"] {
        let mut args = vec!["-vf".to_string(), scene.join("view.vf").display().to_string()];
        args.extend("-x 48 -y 48 -ps 1 -pj 0".split_whitespace().map(str::to_string));
        args.extend(extra.split_whitespace().map(str::to_string));
        args.push(oct.display().to_string());
        let real = render(&bin.join("rpict"), &scene, &raypath, &args);
        let mine = render(&ours, &scene, &raypath, &args);
        assert_eq!((mine.width, mine.height), (real.width, real.height), "{extra}");
        assert_eq!(mine.info.views, real.info.views, "{extra}");
        assert_eq!(mine.info.pixaspect, real.info.pixaspect, "{extra}");
        let (median, share) = compare(&mine, &real);
        assert!(median == 0.0 && share == 1.0, "{extra}: median {median}, {:.1}% within 1%", 100.0 * share);
    }
    std::fs::remove_dir_all(&tmp).ok();
}

/// Mean luminance (Radiance's 0.265 R + 0.670 G + 0.065 B) of each n×n
/// block, left to right, top to bottom (the last blocks may be smaller).
fn block_luminance(p: &Picture, n: usize) -> Vec<f64> {
    let mut out = Vec::new();
    for by in (0..p.height).step_by(n) {
        for bx in (0..p.width).step_by(n) {
            let (mut sum, mut count) = (0.0, 0);
            for y in by..(by + n).min(p.height) {
                for x in bx..(bx + n).min(p.width) {
                    let c = p.value(x, y);
                    sum += 0.265 * c[0] as f64 + 0.670 * c[1] as f64 + 0.065 * c[2] as f64;
                    count += 1;
                }
            }
            out.push(sum / count as f64);
        }
    }
    out
}

/// Median relative difference of the 16×16 block luminances.
fn block_median(ours: &Picture, real: &Picture) -> f64 {
    let (a, b) = (block_luminance(ours, 16), block_luminance(real, 16));
    let mut d: Vec<f64> = a.iter().zip(&b).map(|(x, y)| (x - y).abs() / y.max(1e-30)).collect();
    d.sort_by(f64::total_cmp);
    d[d.len() / 2]
}

/// -pd: an aperture of 0.5 focused 1.04 m ahead (the length of -vd). Each
/// pixel is one ray through a random lens point, so pixels are noise; the
/// 16×16 block averages agree with real rpict's (median within 3%; real
/// rpict against itself at another resolution differs by about 1.2%),
/// while the pinhole picture is clearly outside that (about 7%), so the
/// comparison sees the blur. Also for a fisheye (the other lens rule).
#[test]
fn depth_of_field_matches_real_rpict_in_block_averages() {
    let Some((bin, raypath)) = oracle() else { return };
    let (scene, tmp, oct) = curved_backfaces(&bin, &raypath, "pd");
    let ours = PathBuf::from(env!("CARGO_BIN_EXE_rpict"));
    let args = |extra: &str| -> Vec<String> {
        let mut a = vec!["-vf".to_string(), scene.join("view.vf").display().to_string()];
        a.extend(format!("-vd 0 1 -0.3 -x 128 -y 128 -ps 1 -ab 0 {extra}").split_whitespace().map(str::to_string));
        a.push(oct.display().to_string());
        a
    };
    let mut report = Vec::new();
    for (view, sees_blur) in [("-vtv", true), ("-vth -vh 180 -vv 180", false)] {
        let blurred = args(&format!("{view} -pd 0.5"));
        let real = render(&bin.join("rpict"), &scene, &raypath, &blurred);
        let mine = render(&ours, &scene, &raypath, &blurred);
        assert_eq!((mine.width, mine.height), (real.width, real.height), "{view}");
        assert_eq!(mine.info.views, real.info.views, "{view}");
        let median = block_median(&mine, &real);
        let pinhole = block_median(&render(&ours, &scene, &raypath, &args(view)), &real);
        report.push(format!("-pd 0.5 {view:22} block median {median:.4} (pinhole {pinhole:.4})"));
        assert!(median <= 0.03, "{view}: 16x16 block luminances differ by a median {median}");
        if sees_blur {
            assert!(pinhole > 0.03, "{view}: the pinhole picture is as close ({pinhole}): the test cannot see -pd");
        }
    }
    eprintln!("{}", report.join("\n"));
    std::fs::remove_dir_all(&tmp).ok();
}
