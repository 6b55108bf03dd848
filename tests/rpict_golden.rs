//! Our rpict against pictures real rpict made (tests/data/picture, see
//! regenerate.sh): one per view type at -ab 0 -ps 1 -pj 0 -dj 0, one with
//! the default adaptive sampling; the header, -defaults, and errors.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use radiance::io::picture::{read_picture, Picture};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/picture").join(name)
}

fn rpict(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rpict"))
        .args(args)
        .current_dir(data(""))
        .output()
        .unwrap()
}

fn views() -> Vec<(String, Vec<String>)> {
    std::fs::read_to_string(data("views.txt"))
        .unwrap()
        .lines()
        .map(|l| {
            let mut w = l.split_whitespace().map(str::to_string);
            let t = w.next().unwrap();
            (t, w.collect())
        })
        .collect()
}

/// Relative difference of two pixels: largest channel difference over the
/// largest channel value.
fn pixel_diff(a: [f32; 3], b: [f32; 3]) -> f64 {
    let m = a.iter().chain(&b).fold(0f32, |m, &v| m.max(v)) as f64;
    let d = (0..3).map(|i| (a[i] - b[i]).abs() as f64).fold(0.0, f64::max);
    if m <= 1e-30 { 0.0 } else { d / m }
}

/// Same size; the median pixel within 1% and `share` of pixels within 1%.
pub fn assert_pictures_agree(ours: &Picture, real: &Picture, share: f64, what: &str) {
    assert_eq!((ours.width, ours.height), (real.width, real.height), "{what}: size");
    let mut diffs: Vec<f64> = (0..real.height)
        .flat_map(|y| (0..real.width).map(move |x| (x, y)))
        .map(|(x, y)| pixel_diff(ours.value(x, y), real.value(x, y)))
        .collect();
    diffs.sort_by(f64::total_cmp);
    let median = diffs[diffs.len() / 2];
    let close = diffs.iter().filter(|&&d| d <= 0.01).count() as f64 / diffs.len() as f64;
    assert!(median <= 0.01, "{what}: median difference {median}");
    assert!(close >= share, "{what}: only {:.1}% of pixels within 1%", 100.0 * close);
}

#[test]
fn every_view_type_matches_real_rpict() {
    for (t, view) in views() {
        let mut args: Vec<&str> = view.iter().map(String::as_str).collect();
        args.extend(["-x", "32", "-y", "32", "-ab", "0", "-ps", "1", "-pj", "0", "-dj", "0", "scene.oct"]);
        let out = rpict(&args);
        assert!(out.status.success(), "{t}: {}", String::from_utf8_lossy(&out.stderr));
        let ours = read_picture(&mut &out.stdout[..]).unwrap();
        let real = read_picture(&mut &std::fs::read(data(&format!("view_{t}.hdr"))).unwrap()[..]).unwrap();
        assert_pictures_agree(&ours, &real, 0.97, &format!("-vt{t}"));
        // The header: same VIEW= line, same order of lines as real rpict.
        let view_line = |p: &Picture| p.info.lines.iter().find(|l| l.starts_with("VIEW=")).cloned();
        assert_eq!(view_line(&ours), view_line(&real), "-vt{t}");
        let names = |p: &Picture| -> Vec<String> {
            p.info.lines.iter().map(|l| l.split(['=', ' ']).next().unwrap_or("").to_string()).collect()
        };
        assert_eq!(names(&ours), names(&real), "-vt{t}");
        assert_eq!(ours.info.lines[..2], real.info.lines[..2]);
        assert_eq!(ours.info.lines[2], real.info.lines[2], "command line");
    }
}

#[test]
fn adaptive_sampling_matches_real_rpict() {
    let (_, view) = views().into_iter().find(|(t, _)| t == "v").unwrap();
    let mut args: Vec<&str> = view.iter().map(String::as_str).collect();
    args.extend(["-x", "32", "-y", "32", "-pj", "0", "scene.oct"]);
    let out = rpict(&args);
    assert!(out.status.success());
    let ours = read_picture(&mut &out.stdout[..]).unwrap();
    let real = read_picture(&mut &std::fs::read(data("adaptive_v.hdr")).unwrap()[..]).unwrap();
    assert_pictures_agree(&ours, &real, 0.95, "-ps 4");
}

#[test]
fn defaults_tables_are_real_rpicts() {
    let out = rpict(&["-defaults"]);
    assert_eq!(String::from_utf8(out.stdout).unwrap(), std::fs::read_to_string(data("rpict.defaults")).unwrap());
    let out = rpict(&["-vth", "-x", "100", "-ps", "2", "-pj", "0", "-i", "-w-", "-defaults", "-x", "5"]);
    assert_eq!(
        String::from_utf8(out.stdout).unwrap(),
        std::fs::read_to_string(data("rpict-options.defaults")).unwrap()
    );
    assert_eq!(rpict(&["-version"]).stdout, b"RADIANCE 6.0a\n");
}

#[test]
fn resolution_fit_pixel_aspect_and_empty_pictures() {
    let res = |args: &[&str]| {
        let out = rpict(args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let p = read_picture(&mut &out.stdout[..]).unwrap();
        (p.width, p.height, p.info.pixaspect)
    };
    assert_eq!(res(&["-vh", "60", "-vv", "40", "-x", "16", "-y", "8", "-ps", "1", "scene.oct"]), (13, 8, 1.0));
    assert_eq!(res(&["-pa", "2", "-x", "4", "-y", "4", "scene.oct"]), (4, 2, 2.0));
    let (w, h, pa) = res(&["-pa", "0", "-vh", "60", "-vv", "40", "-x", "10", "-y", "10", "scene.oct"]);
    assert_eq!((w, h), (10, 10));
    assert!((pa - 0.6303).abs() < 1e-3, "{pa}");
    let out = rpict(&["-x", "0", "scene.oct"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("warning - empty output picture"));
    assert!(out.stdout.ends_with(b"FORMAT=32-bit_rle_rgbe\n\n-Y        0 +X        0\n"));
}

#[test]
fn octree_from_standard_input_and_output_files() {
    let dir = std::env::temp_dir().join(format!("rpict-golden-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let pic = dir.join("a.hdr");
    let z = dir.join("a.z");
    let oct = std::fs::File::open(data("scene.oct")).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_rpict"))
        .args(["-x", "8", "-y", "8", "-ps", "1", "-o"])
        .arg(&pic)
        .arg("-z")
        .arg(&z)
        .stdin(oct)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stdout.is_empty());
    let p = read_picture(&mut &std::fs::read(&pic).unwrap()[..]).unwrap();
    assert_eq!((p.width, p.height), (8, 8));
    assert_eq!(std::fs::metadata(&z).unwrap().len(), 8 * 8 * 4);
    // The output file is created exclusively.
    let again = rpict(&["-x", "8", "-y", "8", "-o", pic.to_str().unwrap(), "scene.oct"]);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains(&format!("cannot open output file \"{}\": File exists", pic.display())));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn view_files_and_errors() {
    // A picture is a view file: its rpict line and VIEW= apply.
    let out = rpict(&["-vf", "view_h.hdr", "-x", "16", "-y", "16", "-ps", "1", "scene.oct"]);
    assert!(out.status.success());
    let p = read_picture(&mut &out.stdout[..]).unwrap();
    assert!(p.info.lines.iter().any(|l| l.starts_with("VIEW= -vth -vp 0 -3 1.5")));
    // A failure gives the message, then (as real rpict's quit) a progress
    // report line.
    let err = |args: &[&str]| {
        let out = rpict(args);
        let text = String::from_utf8_lossy(&out.stderr).into_owned();
        if out.status.success() {
            return (out.status.code(), text);
        }
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 2, "{args:?}: {text}");
        assert!(is_report(lines[1], "0.00"), "{args:?}: {text}");
        (out.status.code(), format!("{}\n", lines[0]))
    };
    assert_eq!(err(&["-vtq", "scene.oct"]), (Some(1), "rpict: fatal - unknown view type\n".into()));
    assert_eq!(err(&["-vh", "190", "scene.oct"]), (Some(1), "rpict: fatal - illegal horizontal view size\n".into()));
    assert_eq!(err(&["-vf", "views.txt", "scene.oct"]), (Some(1), "rpict: fatal - bad view file \"views.txt\"\n".into()));
    assert_eq!(err(&["-vf", "nope.vf", "scene.oct"]).0, Some(2));
    assert_eq!(err(&["-vp", "1", "scene.oct"]), (Some(1), "rpict: fatal - command line error at '-vp'\n".into()));
    let (code, msg) = err(&["-ps", "20", "-x", "4", "-y", "4", "scene.oct"]);
    assert_eq!(code, Some(0));
    assert!(msg.contains("rpict: warning - pixel sampling reduced from 20 to 16"));
}

#[test]
fn exr_and_png_beside_hdr() {
    let dir = std::env::temp_dir().join(format!("rpict-formats-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (_, view) = views().into_iter().find(|(t, _)| t == "v").unwrap();
    let render = |extra: &[&str]| {
        let mut args: Vec<&str> = view.iter().map(String::as_str).collect();
        args.extend(["-x", "24", "-y", "24", "-ps", "1", "--threads", "1"]);
        args.extend(extra);
        args.push("scene.oct");
        let out = rpict(&args);
        assert!(out.status.success(), "{extra:?}: {}", String::from_utf8_lossy(&out.stderr));
        out.stdout
    };
    let exr_path = dir.join("a.exr");
    let png_path = dir.join("a.png");
    render(&["-o", exr_path.to_str().unwrap()]);
    render(&["-o", png_path.to_str().unwrap(), "--exposure", "2"]);
    let png_stdout = render(&["--format", "png", "--exposure", "2"]);
    assert_eq!(png_stdout, std::fs::read(&png_path).unwrap());
    let hdr = read_picture(&mut &render(&[])[..]).unwrap();

    // EXR: float RGB of the same pixels (the .hdr holds them in RGBE), the view kept.
    let image = exr::prelude::read_first_flat_layer_from_file(&exr_path).unwrap();
    let layer = &image.layer_data;
    assert_eq!((layer.size.0, layer.size.1), (hdr.width, hdr.height));
    let view_attr = layer.attributes.other.get(&exr::prelude::Text::from("radiance_view")).unwrap();
    let hdr_view = hdr.info.views[0].trim().to_string();
    assert_eq!(format!("{view_attr:?}"), format!("Text(exr::Text(\"{hdr_view}\"))"));
    let channel = |name: &str| -> Vec<f32> {
        let c = layer.channel_data.list.iter().find(|c| c.name == exr::prelude::Text::from(name)).unwrap();
        (0..hdr.width * hdr.height).map(|i| c.sample_data.value_by_flat_index(i).to_f32()).collect()
    };
    let (r, g, b) = (channel("R"), channel("G"), channel("B"));
    let mut floats = Vec::new();
    for y in 0..hdr.height {
        for x in 0..hdr.width {
            let i = y * hdr.width + x;
            let f = [r[i], g[i], b[i]];
            assert_eq!(radiance::io::picture::rgbe_f32(f), hdr.pixels[i], "pixel {x},{y}");
            floats.push(f);
        }
    }

    // PNG: 8-bit sRGB of value × exposure.
    let png = image::load_from_memory(&png_stdout).unwrap().to_rgb8();
    assert_eq!((png.width() as usize, png.height() as usize), (hdr.width, hdr.height));
    for (i, p) in png.pixels().enumerate() {
        let want = floats[i].map(|c| radiance::rpict::output::srgb(c as f64 * 2.0));
        assert_eq!(p.0, want, "pixel {i}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Is `line` rpict's report line (`rpict: N rays, P% after Uu Ss Rr hours
/// on HOST (PID n)`) with P = `pct`?
fn is_report(line: &str, pct: &str) -> bool {
    line.strip_prefix("rpict: ")
        .and_then(|l| l.split_once(" rays, "))
        .is_some_and(|(n, rest)| n.parse::<u64>().is_ok() && rest.starts_with(&format!("{pct}% after ")) && rest.ends_with(')'))
}

/// The report counts rays cast, shadow rays and all, as rpict's `nrays`
/// does, not pixels: at -ps 1 at least one shadow ray per pixel that sees
/// a lit surface.
#[test]
fn reports_count_rays_not_pixels() {
    let out = rpict(&["-x", "16", "-y", "16", "-ps", "1", "-t", "1", "scene.oct"]);
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    let last = err.lines().last().unwrap_or_default();
    assert!(is_report(last, "100.00"), "{err}");
    let rays: u64 = last["rpict: ".len()..].split_once(' ').and_then(|(n, _)| n.parse().ok()).unwrap();
    assert!(rays > 2 * 16 * 16, "{rays} rays for 256 pixels: {err}");
}

#[test]
fn sequences_and_progress_reports() {
    use std::io::Write;
    let views = "VIEW= -vtv -vp 0 -4 2 -vd 0 1 -0.3\njunk line\nrpict -vth -vh 180 -vv 180\nVIEW= -vtl -vh 6 -vv 6\n";
    let mut child = Command::new(env!("CARGO_BIN_EXE_rpict"))
        .args(["-S", "2", "-x", "8", "-y", "8", "-ps", "1", "-t", "1", "scene.oct"])
        .current_dir(data(""))
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(views.as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    // As real rpict: the first frame has the full header, later ones start at FRAME=.
    let mut rest = &out.stdout[..];
    let mut frames = Vec::new();
    while !rest.is_empty() {
        let p = read_picture(&mut rest).unwrap();
        frames.push(p);
    }
    assert_eq!(frames.len(), 3);
    assert_eq!(frames[0].info.lines[0], "#?RADIANCE");
    assert_eq!(frames[0].info.lines[4], "FRAME=2");
    assert_eq!(frames[1].info.lines[0], "FRAME=3");
    assert_eq!(frames[2].info.lines[0], "FRAME=4");
    assert_eq!(frames[2].info.views[0], " -vtl -vp 0 -4 2 -vd 0 1 -0.3 -vu 0 0 1 -vh 6 -vv 6 -vo 0 -va 0 -vs 0 -vl 0");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.lines().any(|l| l.starts_with("rpict: ") && l.contains(" rays, 100.00% after ")), "{err}");
}

#[test]
fn recovery_finishes_a_partial_picture() {
    let dir = std::env::temp_dir().join(format!("rpict-recover-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Real rpict's -ps 1 picture, cut off after a few scanlines.
    let full = std::fs::read(data("view_v.hdr")).unwrap();
    let part = dir.join("part.hdr");
    std::fs::write(&part, &full[..1500]).unwrap();
    // -ro: view and size come from the file; -x/-y here are overridden.
    let out = rpict(&["-x", "10", "-y", "10", "-ab", "0", "-ps", "1", "-pj", "0", "-dj", "0", "-ro", part.to_str().unwrap(), "scene.oct"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let done = read_picture(&mut &std::fs::read(&part).unwrap()[..]).unwrap();
    let real = read_picture(&mut &full[..]).unwrap();
    assert_eq!(view_of(&done), view_of(&real));
    assert_pictures_agree(&done, &real, 0.97, "recovered");
    // The salvaged scanlines are copied as they were.
    let old = read_picture(&mut &full[..]).unwrap();
    let body = |bytes: &[u8]| {
        let h = bytes.windows(2).position(|w| w == b"\n\n").unwrap() + 2;
        bytes[h..].to_vec()
    };
    let salvaged = body(&full[..1500]);
    assert!(body(&std::fs::read(&part).unwrap()).starts_with(&salvaged[..salvaged.len() - 200]));
    assert_eq!((old.width, old.height), (done.width, done.height));
    // Only part.hdr is left: the renamed old file was removed.
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left, ["part.hdr"]);
    std::fs::remove_dir_all(&dir).ok();
}

fn view_of(p: &Picture) -> Option<String> {
    p.info.lines.iter().find(|l| l.starts_with("VIEW=")).cloned()
}

/// Without -t and with stderr a pipe, a run prints nothing on stderr (no
/// bar, no percentage), as real rpict; with -t it prints Radiance's report
/// lines only (no bar characters, no carriage returns).
#[test]
fn stderr_is_silent_in_pipes_without_t() {
    for ps in ["1", "4"] {
        let out = rpict(&["-x", "40", "-y", "40", "-ps", ps, "scene.oct"]);
        assert!(out.status.success());
        assert!(out.stderr.is_empty(), "-ps {ps}: {:?}", String::from_utf8_lossy(&out.stderr));
    }
    let out = rpict(&["-x", "16", "-y", "16", "-t", "100", "scene.oct"]);
    assert!(out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    let lines: Vec<&str> = err.lines().collect();
    // A report at the start and one at the end, nothing else.
    assert_eq!(lines.len(), 2, "{err:?}");
    assert!(lines[0].starts_with("rpict: 0 rays, 0.00% after ") && lines[1].contains(" rays, 100.00% after "), "{err:?}");
    for l in &lines {
        assert!(l.ends_with(')') && l.contains(" hours on ") && l.contains(" (PID "), "{l:?}");
    }
    assert!(!err.contains('\r'), "{err:?}");
}

/// -pd is built: 0 is the pinhole picture (the same pixels as without it),
/// a positive diameter blurs what is not at the focal distance.
#[test]
fn depth_of_field_is_rendered() {
    let (_, view) = views().into_iter().find(|(t, _)| t == "v").unwrap();
    let run = |extra: &[&str]| {
        let mut args: Vec<&str> = view.iter().map(String::as_str).collect();
        args.extend(["-x", "32", "-y", "32", "-ab", "0", "-ps", "1", "-pj", "0", "-dj", "0", "--threads", "1"]);
        args.extend(extra);
        args.push("scene.oct");
        let out = rpict(&args);
        assert!(out.status.success(), "{extra:?}: {}", String::from_utf8_lossy(&out.stderr));
        read_picture(&mut &out.stdout[..]).unwrap()
    };
    let pinhole = run(&[]);
    assert_eq!(run(&["-pd", "0"]).pixels, pinhole.pixels);
    let real = read_picture(&mut &std::fs::read(data("view_v.hdr")).unwrap()[..]).unwrap();
    assert_pictures_agree(&run(&["-pd", "0"]), &real, 0.97, "-pd 0");
    let blurred = run(&["-pd", "0.4"]);
    let changed = (0..pinhole.pixels.len()).filter(|&i| blurred.pixels[i] != pinhole.pixels[i]).count();
    assert!(changed > pinhole.pixels.len() / 2, "only {changed} pixels changed");
    // The same picture again: the lens points are a function of the pixel.
    assert_eq!(run(&["-pd", "0.4"]).pixels, blurred.pixels);
}

/// tests/data/srcdraw (see regenerate.sh there): real rpict's pictures of
/// light sources smaller than a pixel, which it draws in after sampling
/// (drawsources), and the same with -dv-, which draws nothing.
fn srcdraw(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/srcdraw").join(name)
}

/// Each case's name, octree, whether it writes a depth file, and options.
fn srcdraw_cases() -> Vec<(String, String, bool, Vec<String>)> {
    std::fs::read_to_string(srcdraw("cases.txt"))
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split('|').collect();
            let mut opts: Vec<String> = "-ab 0 -pj 0 -dj 0 -dt 0".split(' ').map(str::to_string).collect();
            opts.extend(f[3].split_whitespace().map(str::to_string));
            (f[0].to_string(), f[1].to_string(), f[2] == "z", opts)
        })
        .collect()
}

fn read_floats(bytes: &[u8]) -> Vec<f32> {
    bytes.chunks_exact(4).map(|c| f32::from_ne_bytes([c[0], c[1], c[2], c[3]])).collect()
}

/// Every pixel within 1% of real rpict's, on the sources drawn and around
/// them; with -dv- every pixel within 1% of real rpict's -dv- picture and
/// none of the drawn ones drawn; depth files (drawn sources give their
/// distance where they are nearer than the surface) within 1e-5.
#[test]
fn small_light_sources_are_drawn_as_real_rpict_draws_them() {
    let dir = std::env::temp_dir().join(format!("rpict-srcdraw-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut report = Vec::new();
    for (name, oct, with_z, opts) in srcdraw_cases() {
        let run = |extra: &[&str], z: Option<&Path>| {
            let mut cmd = Command::new(env!("CARGO_BIN_EXE_rpict"));
            cmd.args(&opts).args(extra).current_dir(srcdraw(""));
            if let Some(z) = z {
                cmd.arg("-z").arg(z);
            }
            let out = cmd.arg(&oct).output().unwrap();
            assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
            read_picture(&mut &out.stdout[..]).unwrap()
        };
        let golden = |f: String| read_picture(&mut &std::fs::read(srcdraw(&f)).unwrap()[..]).unwrap();
        let (real, real_off) = (golden(format!("{name}.hdr")), golden(format!("{name}.dv-.hdr")));
        let z = dir.join(format!("{name}.z"));
        let ours = run(&[], with_z.then_some(z.as_path()));
        let ours_off = run(&["-dv-"], None);
        assert_eq!((ours.width, ours.height), (real.width, real.height), "{name}: size");
        let (mut drawn, mut worst) = (0, 0.0f64);
        for y in 0..real.height {
            for x in 0..real.width {
                let d = pixel_diff(ours.value(x, y), real.value(x, y));
                assert!(d <= 0.01, "{name}: pixel {x},{y} (from the top) is {:?}, real rpict's {:?}", ours.value(x, y), real.value(x, y));
                let off = pixel_diff(ours_off.value(x, y), real_off.value(x, y));
                assert!(off <= 0.01, "{name} -dv-: pixel {x},{y} is {:?}, real rpict's {:?}", ours_off.value(x, y), real_off.value(x, y));
                if pixel_diff(real.value(x, y), real_off.value(x, y)) > 0.01 {
                    drawn += 1;
                    worst = worst.max(d);
                }
            }
        }
        assert!(drawn > 0, "{name}: real rpict drew nothing; the case tests nothing");
        if with_z {
            let (mine, theirs) = (read_floats(&std::fs::read(&z).unwrap()), read_floats(&std::fs::read(srcdraw(&format!("{name}.z"))).unwrap()));
            assert_eq!(mine.len(), theirs.len(), "{name}: depth file size");
            for (i, (a, b)) in mine.iter().zip(&theirs).enumerate() {
                assert!((a - b).abs() as f64 <= 1e-5 * b.abs().max(1.0) as f64, "{name}: depth {i}: {a}, real rpict's {b}");
            }
        }
        report.push(format!("{name:10} {drawn:3} pixels drawn, largest difference there {worst:.2e}"));
    }
    eprintln!("{}", report.join("\n"));
    std::fs::remove_dir_all(&dir).ok();
}

/// A pattern that names an undefined variable stops rpict as it stops real
/// rpict ("rpict: foo: undefined variable", exit 1): one error naming the
/// file, line and object, a non-zero exit, and the scanlines above the
/// band that met it written, at -ps 4 and at -ps 1.
#[test]
fn a_fatal_error_in_a_pattern_stops_the_picture() {
    let dir = std::env::temp_dir().join(format!("rpict-fatal-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = "void light lamp\n0\n0\n3 100 100 100\n\nlamp sphere bulb\n0\n0\n4 0 0 5 0.5\n\n\
                 void brightfunc bad\n2 foo .\n0\n0\n\nbad plastic p\n0\n0\n5 .5 .5 .5 0 0\n\n\
                 p sphere ball\n0\n0\n4 0 0 0 1\n";
    std::fs::write(dir.join("bad.rad"), scene).unwrap();
    let oct = Command::new(env!("CARGO_BIN_EXE_oconv")).arg("bad.rad").current_dir(&dir).output().unwrap();
    assert!(oct.status.success(), "{}", String::from_utf8_lossy(&oct.stderr));
    std::fs::write(dir.join("bad.oct"), &oct.stdout).unwrap();
    for ps in ["4", "1"] {
        let out = Command::new(env!("CARGO_BIN_EXE_rpict"))
            .args(["-ps", ps, "-vp", "0", "-5", "0", "-vd", "0", "1", "0", "-vu", "0", "0", "1", "-x", "64", "-y", "64", "bad.oct"])
            .current_dir(&dir)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "-ps {ps}: {err}");
        // The error, then rpict's report line.
        let lines: Vec<&str> = err.lines().collect();
        assert_eq!(lines.len(), 2, "-ps {ps}: {err}");
        assert!(lines[0].contains("bad.rad:11") && lines[0].contains("foo: undefined variable") && lines[0].contains("brightfunc \"bad\""), "-ps {ps}: {err}");
        assert!(lines[1].starts_with("rpict: ") && lines[1].contains(" rays, ") && !lines[1].contains(" 100.00% "), "-ps {ps}: {err}");
        // The ball is in the middle: the scanlines above it are written,
        // not the whole picture.
        let n = out.stdout.len();
        assert!(n > 100 && n < 64 * 64 * 4 / 2, "-ps {ps}: {n} bytes written");
    }
    std::fs::remove_dir_all(&dir).ok();
}
