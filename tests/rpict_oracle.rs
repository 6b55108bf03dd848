//! Our rpict against real rpict on every oracle scene (radiance-scenes/*,
//! each with its view.vf) for each of the six view types, at -ab 0 -ps 1
//! -pj 0 -dj 0, and once with the default adaptive sampling at -pj 0; at
//! default settings with -ab 1 (every scene with a view.vf, and the Cornell
//! box of ../shared), in 16×16-pixel block luminances. Skips with a notice
//! when real Radiance is not installed.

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

/// Real oconv's frozen octree of `rad` (in `dir`), real Radiance first on
/// PATH for the scene's `!` commands.
fn real_octree(bin: &Path, raypath: &str, dir: &Path, rad: &str) -> Vec<u8> {
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default());
    let out = Command::new(bin.join("oconv")).args(["-f", rad]).current_dir(dir).env("RAYPATH", raypath).env("PATH", path).output().unwrap();
    assert!(out.status.success(), "oconv {}: {}", dir.join(rad).display(), String::from_utf8_lossy(&out.stderr));
    out.stdout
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
        std::fs::write(&oct, real_octree(&bin, &raypath, scene, "scene.rad")).unwrap();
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
    std::fs::write(&oct, real_octree(bin, raypath, &scene, "scene.rad")).unwrap();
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

/// The scene file of a radiance-scenes folder: scene.rad, or its one .rad.
fn scene_file(dir: &Path) -> Option<String> {
    if dir.join("scene.rad").exists() {
        return Some("scene.rad".into());
    }
    let mut rads: Vec<String> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".rad"))
        .collect();
    rads.sort();
    (rads.len() == 1).then(|| rads.remove(0))
}

/// At rpict's default settings with -ab 1 (adaptive sampling, jitter,
/// ambient cache), pixels are noise; what must agree is the picture. The
/// median relative difference of the 16×16 block luminances must be within
/// 3% on each of our scenes with a view and on the Cornell box (real rpict
/// against itself with a different random sequence differs by about 1%).
#[test]
fn ab1_default_pictures_match_real_rpict_in_block_averages() {
    let Some((bin, raypath)) = oracle() else { return };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let tmp = std::env::temp_dir().join(format!("rpict-ab1-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let ours = PathBuf::from(env!("CARGO_BIN_EXE_rpict"));
    let mut scenes: Vec<(String, PathBuf, String, PathBuf)> = std::fs::read_dir(root.join("radiance-scenes"))
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|d| d.join("view.vf").exists())
        .filter_map(|d| {
            let rad = scene_file(&d)?;
            let name = d.file_name()?.to_string_lossy().into_owned();
            Some((name, d.clone(), rad, d.join("view.vf")))
        })
        .collect();
    scenes.sort();
    let cornell = root.join("../shared/radiance-tests/cornell_box");
    if cornell.join("cornell.rad").exists() {
        scenes.push(("cornell".into(), cornell.clone(), "cornell.rad".into(), cornell.join("cornell.vf")));
    } else {
        eprintln!("notice: ../shared/radiance-tests/cornell_box is absent; the Cornell box is not rendered");
    }
    assert!(scenes.len() >= 5, "expected our scenes with views");
    // Real Radiance's generators for the scenes' `!` lines.
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default());
    let mut report = Vec::new();
    for (name, dir, rad, vf) in &scenes {
        let oct = tmp.join(format!("{name}.oct"));
        let out = Command::new(bin.join("oconv")).args(["-f", rad]).current_dir(dir).env("RAYPATH", &raypath).env("PATH", &path).output().unwrap();
        assert!(out.status.success(), "oconv {name}: {}", String::from_utf8_lossy(&out.stderr));
        std::fs::write(&oct, out.stdout).unwrap();
        let extra: Vec<String> = std::fs::read_to_string(dir.join("rtrace.opt"))
            .map(|t| t.split_whitespace().map(str::to_string).collect())
            .unwrap_or_default();
        let mut args: Vec<String> = vec!["-vf".into(), vf.display().to_string()];
        args.extend("-x 128 -y 128 -ab 1".split_whitespace().map(str::to_string));
        args.extend(extra);
        args.push(oct.display().to_string());
        let real = render(&bin.join("rpict"), dir, &raypath, &args);
        let mine = render(&ours, dir, &raypath, &args);
        assert_eq!((mine.width, mine.height), (real.width, real.height), "{name}: size");
        let median = block_median(&mine, &real);
        report.push(format!("{name:18} -ab 1 block median {median:.4}"));
        assert!(median <= 0.03, "{name}: block-luminance median difference {median:.4} above 3%");
    }
    eprintln!("{}", report.join("\n"));
    std::fs::remove_dir_all(&tmp).ok();
}

/// Light sources smaller than -ps pixels, which rpict draws in after
/// sampling (tests/data/srcdraw: lamps.rad, and sun.rad with gensky's
/// sun), made into octrees by real oconv here and rendered by both
/// programs over view types, sizes and -ps: every pixel within 1% at
/// -ab 0 -pj 0 -dj 0 -dt 0, drawn or not; and the same with -dv-.
#[test]
fn small_light_sources_match_real_rpict_over_views_sizes_and_sampling() {
    let Some((bin, raypath)) = oracle() else { return };
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/srcdraw");
    let tmp = std::env::temp_dir().join(format!("rpict-oracle-srcdraw-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let ours = PathBuf::from(env!("CARGO_BIN_EXE_rpict"));
    let lamps: &[&str] = &[
        "-vtv -vp 0 -10 0 -vd 0 1 0 -vu 0 0 1 -vh 20 -vv 20",
        "-vtv -vp 0.3 -6 0.2 -vd 0 1 0.05 -vu 0 0 1 -vh 30 -vv 20 -vs 0.1 -vl -0.05",
        "-vtl -vp 0 -10 0 -vd 0 1 0 -vu 0 0 1 -vh 4 -vv 4",
        "-vth -vp 0 -3 0 -vd 0 1 0 -vu 0 0 1 -vh 180 -vv 180",
        "-vta -vp 0 -3 0 -vd 0 1 0 -vu 0 0 1 -vh 180 -vv 180",
        "-vts -vp 0 -3 0 -vd 0 1 0 -vu 0 0 1 -vh 120 -vv 120",
        "-vtc -vp 0 -3 0 -vd 0 1 0 -vu 0 0 1 -vh 120 -vv 60",
    ];
    let sun: &[&str] = &[
        "-vth -vp 0 0 1 -vd 0 0 1 -vu 0 1 0 -vh 180 -vv 180",
        "-vta -vp 0 0 1 -vd 0 1 0 -vu 0 0 1 -vh 360 -vv 360",
        "-vtv -vp 0 0 1 -vd 0.281217 -0.256448 0.924744 -vu 0 0 1 -vh 45 -vv 45",
    ];
    let mut report = Vec::new();
    for (file, views) in [("lamps", lamps), ("sun", sun)] {
        let oct = tmp.join(format!("{file}.oct"));
        std::fs::write(&oct, real_octree(&bin, &raypath, &data, &format!("{file}.rad"))).unwrap();
        let (mut runs, mut drawn) = (0, 0);
        for view in views {
            for size in ["-x 41 -y 37", "-x 96 -y 80"] {
                for ps in ["1", "2", "5"] {
                    for dv in ["-dv+", "-dv-"] {
                        let text = format!("{view} {size} -ps {ps} {dv} -ab 0 -pj 0 -dj 0 -dt 0");
                        let mut args: Vec<String> = text.split_whitespace().map(str::to_string).collect();
                        args.push(oct.display().to_string());
                        let real = render(&bin.join("rpict"), &data, &raypath, &args);
                        let mine = render(&ours, &data, &raypath, &args);
                        assert_eq!((mine.width, mine.height), (real.width, real.height), "{file} {text}");
                        for y in 0..real.height {
                            for x in 0..real.width {
                                let (a, b) = (mine.value(x, y), real.value(x, y));
                                assert!(pixel_diff(a, b) <= 0.01, "{file} {text}: pixel {x},{y} (from the top) {a:?}, real rpict's {b:?}");
                                // Far brighter than the lit wall, the sky or the panel: a drawn source.
                                drawn += usize::from(dv == "-dv+" && b.iter().any(|&v| v > 500.0));
                            }
                        }
                        runs += 1;
                    }
                }
            }
        }
        report.push(format!("{file}: {runs} pictures, {drawn} source pixels, every pixel within 1%"));
        assert!(drawn > 0, "{file}: no source seen");
    }
    eprintln!("{}", report.join("\n"));
    std::fs::remove_dir_all(&tmp).ok();
}
