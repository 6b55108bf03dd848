//! Photon maps: real mkpmap's files read and written back byte for byte,
//! and our rtrace's `-ap` answers against real rtrace's on the same maps
//! (tests/data/pmap, made by regenerate.sh there with real Radiance 6).
//! At `-ab -1` a fixed map's lookups are deterministic in real rtrace, so
//! the comparison is to the printed digits (relative 2e-6, the last digit
//! of `%e`).

use radiance::pmap::file::{encode_photon_map, parse_photon_map};
use std::path::{Path, PathBuf};
use std::process::Command;

fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/pmap")
}

const MAPS: &[&str] = &["global.pm", "global2.pm", "caustic.pm", "precomp.pm", "direct.pm", "contrib.pm"];

#[test]
fn real_maps_read_and_write_back_byte_for_byte() {
    for name in MAPS {
        let bytes = std::fs::read(data().join(name)).unwrap();
        let map = parse_photon_map(&bytes, name).unwrap();
        assert!(map.photons.len() > 500, "{name}: {} photons", map.photons.len());
        assert!(map.command.starts_with("mkpmap "), "{name}: {}", map.command);
        assert!(encode_photon_map(&map) == bytes, "{name}: rewritten bytes differ");
    }
}

/// A fresh folder with the octree and then the maps (so the maps are newer,
/// as real rtrace requires).
fn workdir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pmap-test-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(data().join("room.oct"), dir.join("room.oct")).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(20));
    for f in MAPS.iter().chain(&["points.txt"]) {
        std::fs::copy(data().join(f), dir.join(f)).unwrap();
    }
    dir
}

fn rtrace(dir: &Path, args: &[&str]) -> std::process::Output {
    let input = std::fs::File::open(dir.join("points.txt")).unwrap();
    Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .args(args)
        .arg("room.oct")
        .current_dir(dir)
        .env("RAYPATH", ".")
        .stdin(input)
        .output()
        .unwrap()
}

fn numbers(text: &str) -> Vec<f64> {
    text.split_whitespace().map(|w| w.parse().unwrap()).collect()
}

/// The cases of a `while read name opts ... CASES` block of regenerate.sh:
/// `which` is "det" or "noise".
fn cases(which: &str) -> Vec<(String, String)> {
    let script = std::fs::read_to_string(data().join("regenerate.sh")).unwrap();
    let marker = format!("run \"{which}_");
    let at = script.find(&marker).unwrap();
    let block = &script[at..];
    let start = block.find("<<'CASES'\n").unwrap() + "<<'CASES'\n".len();
    let end = block[start..].find("CASES\n").unwrap();
    block[start..start + end]
        .lines()
        .map(|l| {
            let (name, opts) = l.split_once(' ').unwrap();
            (name.to_string(), opts.to_string())
        })
        .collect()
}

fn ours(dir: &Path, opts: &str, threads: &str) -> Vec<f64> {
    let mut args: Vec<&str> = vec!["-h", "--threads", threads];
    args.extend(opts.split(' '));
    let out = rtrace(dir, &args);
    assert!(out.status.success(), "{opts}: {}", String::from_utf8_lossy(&out.stderr));
    numbers(&String::from_utf8_lossy(&out.stdout))
}

#[test]
fn rtrace_with_real_maps_gives_real_rtraces_numbers() {
    let dir = workdir("rtrace");
    let mut failures = Vec::new();
    let det = cases("det");
    assert!(det.len() >= 10);
    let seq = cases("seq");
    assert!(seq.len() >= 2);
    let all = det.iter().map(|c| ("det", c)).chain(seq.iter().map(|c| ("seq", c)));
    for (which, (name, opts)) in all {
        let want = numbers(&std::fs::read_to_string(data().join(format!("{which}_{name}.txt"))).unwrap());
        // One thread follows real's sequence of adaptive search radii; two
        // share it in another order, which these maps' lookups never feel.
        // Bias compensation's draws follow the lookups: one thread only.
        let threads: &[&str] = if which == "det" { &["1", "2"] } else { &["1"] };
        for &threads in threads {
            let got = ours(&dir, opts, threads);
            assert_eq!(got.len(), want.len(), "{opts}");
            for (i, (g, w)) in got.iter().zip(&want).enumerate() {
                if (g - w).abs() > 2e-6 * w.abs().max(1e-30) {
                    failures.push(format!("{opts} --threads {threads}: value {i}: ours {g:e}, real {w:e}"));
                }
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Mean relative difference of two runs' values.
fn mean_rel(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len()) as f64;
    a.iter().zip(b).map(|(x, y)| (x - y).abs() / y.abs().max(1e-9)).sum::<f64>() / n
}

#[test]
fn final_gathering_is_within_real_rtraces_own_noise() {
    let dir = workdir("noise");
    let mut report = Vec::new();
    let mut failures = Vec::new();
    for (name, opts) in cases("noise") {
        let r1 = numbers(&std::fs::read_to_string(data().join(format!("noise_{name}_r1.txt"))).unwrap());
        let r2 = numbers(&std::fs::read_to_string(data().join(format!("noise_{name}_r2.txt"))).unwrap());
        let got = ours(&dir, &opts, "2");
        assert_eq!(got.len(), r1.len(), "{opts}");
        let real_noise = mean_rel(&r2, &r1);
        let ours_1 = mean_rel(&got, &r1);
        let ours_2 = mean_rel(&got, &r2);
        report.push(format!("{name}: real vs real {real_noise:.4}, ours vs real {ours_1:.4} / {ours_2:.4}"));
        // Ours against either real run may differ by both runs' noise.
        if ours_1.min(ours_2) > 2.0 * real_noise + 0.002 {
            failures.push(report.last().unwrap().clone());
        }
    }
    println!("{}", report.join("\n"));
    let _ = std::fs::remove_dir_all(&dir);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn bad_maps_and_options_fail_with_one_line_naming_the_file() {
    let dir = workdir("errors");
    let global = std::fs::read(dir.join("global.pm")).unwrap();
    std::fs::write(dir.join("cut.pm"), &global[..global.len() / 2]).unwrap();
    std::fs::write(dir.join("empty.pm"), b"").unwrap();
    std::fs::copy(dir.join("room.oct"), dir.join("octree.pm")).unwrap();
    // A volume map's header on a global map's photons.
    let mut volume = global.clone();
    let at = volume.windows(19).position(|w| w == b"Radiance_Global_kdT").unwrap();
    volume[at..at + 19].copy_from_slice(b"Radiance_Volume_kdT");
    std::fs::write(dir.join("volume.pm"), volume).unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["-ap", "missing.pm", "10"], "can't open photon map file missing.pm: No such file or directory"),
        (&["-ap", "cut.pm", "10"], "error reading photon map file cut.pm: truncated"),
        (&["-ap", "empty.pm", "10"], "photon map file empty.pm has no header"),
        (&["-ap", "octree.pm", "10"], "photon map file octree.pm has unknown format Radiance_octree"),
        (&["-ap", "volume.pm", "10"], "photon map file volume.pm: volume photon maps (participating media) are not built yet"),
        (&["-ap", "global.pm", "0"], "command line error at '-ap'"),
        (&["-am", "0", "-ap", "global.pm", "10"], "invalid max photon search radius"),
    ];
    for (args, want) in cases {
        let out = rtrace(&dir, args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(err.contains(want), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    // A map older than the octree is stale, as real rtrace says.
    std::thread::sleep(std::time::Duration::from_millis(20));
    std::fs::copy(dir.join("room.oct"), dir.join("new.oct")).unwrap();
    let input = std::fs::File::open(dir.join("points.txt")).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .args(["-ap", "global.pm", "10", "new.oct"])
        .current_dir(&dir)
        .stdin(input)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("photon map in file global.pm may be stale"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Real Radiance's bin folder, when installed (live comparisons skip
/// with a notice otherwise).
fn oracle() -> Option<PathBuf> {
    let bin = std::env::var_os("RADIANCE_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/root/.cache/radiance-oracle/1.3.1/pyradiance/bin"));
    bin.join("mkpmap").exists().then_some(bin)
}

fn run_ok(cmd: &mut Command) -> Vec<u8> {
    let out = cmd.output().unwrap();
    assert!(out.status.success(), "{cmd:?}: {}", String::from_utf8_lossy(&out.stderr));
    out.stdout
}

/// The light pipe (radiance-scenes/lightpipe): real mkpmap's global and
/// caustic maps, read by our rtrace and rpict and by real ones, at -ab -1
/// (deterministic but for real's random test of nearly perpendicular
/// photon normals): rtrace's numbers to the printed digits, rpict's picture
/// byte for byte, but for a ray or pixel in a corner; and our mkpmap's
/// maps read by real rtrace give what ours gives.
#[test]
fn lightpipe_with_real_mkpmap_maps_matches_real_rtrace_and_rpict() {
    let Some(bin) = oracle() else {
        eprintln!("lightpipe_with_real_mkpmap_maps: real Radiance not installed, skipped");
        return;
    };
    let lib = std::env::var_os("RADIANCE_LIB").map(PathBuf::from).unwrap_or_else(|| bin.join("../lib"));
    let raypath = format!(".:{}", lib.display());
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("radiance-scenes/lightpipe");
    let dir = std::env::temp_dir().join(format!("pmap-lightpipe-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let oct = run_ok(Command::new(bin.join("oconv")).arg(scene.join("lightpipe.rad")));
    std::fs::write(dir.join("lp.oct"), oct).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(20));
    run_ok(Command::new(bin.join("mkpmap")).env("RAYPATH", &raypath).args(["-apg", "g.pm", "20000", "-apc", "c.pm", "10000", "lp.oct"]).current_dir(&dir));
    let rays = std::fs::read(scene.join("points.rays")).unwrap();
    let with_input = |mut c: Command| {
        use std::io::Write;
        let mut child = c
            .current_dir(&dir)
            .env("RAYPATH", &raypath)
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        child.stdin.take().unwrap().write_all(&rays).unwrap();
        let out = child.wait_with_output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        numbers(&String::from_utf8_lossy(&out.stdout))
    };
    // Real's and our rtrace with `opts`: all values to the printed digits
    // but (as for the pictures below) up to three rays in corners, within 2%.
    let compare = |opts: &str| {
        let words: Vec<&str> = opts.split(' ').collect();
        let mut real = Command::new(bin.join("rtrace"));
        real.arg("-h").args(&words).arg("lp.oct");
        let mut ours = Command::new(env!("CARGO_BIN_EXE_rtrace"));
        ours.arg("-h").args(&words).arg("lp.oct");
        let (want, got) = (with_input(real), with_input(ours));
        assert_eq!(want.len(), got.len(), "{opts}");
        let mut off = 0;
        for (i, (g, w)) in got.iter().zip(&want).enumerate() {
            if (g - w).abs() > 2e-6 * w.abs().max(1e-30) {
                off += 1;
                assert!((g - w).abs() <= 0.02 * w.abs(), "{opts}: value {i}: ours {g:e}, real {w:e}");
            }
        }
        assert!(off <= 3, "{opts}: {off} values differ");
    };
    for opts in ["-ab -1 -lr 6 -ap g.pm 50", "-ab -1 -lr 6 -ap g.pm 40 -ap c.pm 30", "-ab -1 -lr 6 -ap g.pm 50 -am 0.1"] {
        compare(opts);
    }
    // Our mkpmap's maps (two threads) read by real rtrace and by ours.
    let ours_mk = Command::new(env!("CARGO_BIN_EXE_mkpmap"))
        .args(["-n", "2", "-apg", "og.pm", "20000", "-apc", "oc.pm", "10000", "lp.oct"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(ours_mk.status.success(), "{}", String::from_utf8_lossy(&ours_mk.stderr));
    for opts in ["-ab -1 -lr 6 -ap og.pm 50", "-ab -1 -lr 6 -ap og.pm 40 -ap oc.pm 30"] {
        compare(opts);
    }
    let view = "-vp 0.3 0.3 1.6 -vd 1 1 -0.2 -vu 0 0 1 -vh 70 -vv 55 -x 48 -y 36 -ps 1 -pj 0 -ab -1 -lr 6 -ap g.pm 40 -ap c.pm 30 lp.oct";
    let words: Vec<&str> = view.split(' ').collect();
    let real = run_ok(Command::new(bin.join("rpict")).env("RAYPATH", &raypath).args(&words).current_dir(&dir));
    let ours = run_ok(Command::new(env!("CARGO_BIN_EXE_rpict")).env("RAYPATH", &raypath).args(&words).current_dir(&dir));
    // Real's lookups draw random numbers to reject photons whose normal is
    // nearly perpendicular to the query's (room corners): a rare pixel may
    // differ there; all others are the same bytes.
    let (rp, op) = (pixels(&real), pixels(&ours));
    assert_eq!(rp.len(), op.len());
    let differ: Vec<usize> = (0..rp.len()).filter(|&i| rp[i] != op[i]).collect();
    assert!(differ.len() * 100 <= rp.len(), "{} of {} pixels differ", differ.len(), rp.len());
    for i in differ {
        let (a, b) = (radiance::io::picture::rgbe_decode(rp[i]), radiance::io::picture::rgbe_decode(op[i]));
        assert!((a[1] - b[1]).abs() <= 0.02 * a[1].abs().max(1e-6), "pixel {i}: real {a:?}, ours {b:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Total stored flux of a map: photons × mean of the average flux.
fn total_flux(count: f64, avg: [f64; 3]) -> f64 {
    count * (avg[0] + avg[1] + avg[2]) / 3.0
}

/// (photons, total flux) of the global and caustic maps a header file of
/// regenerate.sh lists (getinfo's NumPhotons and AvgFlux lines).
fn header_totals(text: &str) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut count = 0.0;
    for line in text.lines() {
        let l = line.trim();
        if let Some(v) = l.strip_prefix("NumPhotons\t= ") {
            count = v.trim().parse().unwrap();
        } else if let Some(v) = l.strip_prefix("AvgFlux\t\t= ") {
            let nums: Vec<f64> = v.trim_matches(['[', ']']).split(", ").map(|x| x.parse().unwrap()).collect();
            out.push((count, total_flux(count, [nums[0], nums[1], nums[2]])));
        }
    }
    out
}

/// Our mkpmap's maps of the test room (the command lines of
/// regenerate.sh) read by our rtrace, against real mkpmap's maps of two
/// seeds read by real rtrace: the stored flux agrees within 3% (real's
/// seeds differ by about 1%), and at the 300 points (global, caustic and a
/// precomputed global map made by two threads) the mean relative
/// difference from either real map is within 1.25 times the two real maps'
/// own difference, with a mean bias within 4% (real's own: under 1%).
#[test]
fn our_mkpmap_maps_are_within_real_mkpmaps_own_noise() {
    let dir = workdir("mkpmap");
    std::fs::copy(data().join("many_points.txt"), dir.join("many_points.txt")).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_mkpmap"))
        .args(["-apg", "g.pm", "20000", "-apc", "c.pm", "10000", "-apr", "1", "room.oct"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = Command::new(env!("CARGO_BIN_EXE_mkpmap"))
        .args(["-n", "2", "-app", "p.pm", "20000", "40", "-apr", "1", "room.oct"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let real1 = header_totals(&std::fs::read_to_string(data().join("mk_header_seed1.txt")).unwrap());
    let real2 = header_totals(&std::fs::read_to_string(data().join("mk_header_seed2.txt")).unwrap());
    for (k, name) in ["g.pm", "c.pm"].iter().enumerate() {
        let m = parse_photon_map(&std::fs::read(dir.join(name)).unwrap(), name).unwrap();
        let ours = total_flux(m.photons.len() as f64, m.avg_flux.map(|v| v as f64));
        let real = 0.5 * (real1[k].1 + real2[k].1);
        println!("{name}: {} photons, flux {ours:.4}; real {} / {} photons, flux {:.4} / {:.4}", m.photons.len(), real1[k].0, real2[k].0, real1[k].1, real2[k].1);
        assert!((ours - real).abs() < 0.03 * real, "{name}: stored flux {ours} against real {real}");
    }
    let run = |map: &str| -> Vec<f64> {
        let input = std::fs::File::open(dir.join("many_points.txt")).unwrap();
        let mut args = vec!["-h", "-ab", "-1", "-lr", "6", "-ap", map];
        if map != "p.pm" {
            args.push("50");
        }
        args.push("room.oct");
        let out = Command::new(env!("CARGO_BIN_EXE_rtrace"))
            .args(&args)
            .current_dir(&dir)
            .env("RAYPATH", ".")
            .stdin(input)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        numbers(&String::from_utf8_lossy(&out.stdout))
    };
    let grey = |v: Vec<f64>| -> Vec<f64> { v.chunks(3).map(|c| (c[0] + c[1] + c[2]) / 3.0).collect() };
    for (map, golden) in [("g.pm", "mk_global"), ("c.pm", "mk_caustic"), ("p.pm", "mk_precomp")] {
        let ours = grey(run(map));
        let r1 = grey(numbers(&std::fs::read_to_string(data().join(format!("{golden}_seed1.txt"))).unwrap()));
        let r2 = grey(numbers(&std::fs::read_to_string(data().join(format!("{golden}_seed2.txt"))).unwrap()));
        let stats = noise_stats;
        let (real_noise, real_bias) = stats(&r2, &r1);
        let (o1, b1) = stats(&ours, &r1);
        let (o2, b2) = stats(&ours, &r2);
        println!("{map}: real seed 2 vs 1: {real_noise:.4} (bias {real_bias:+.4}); ours vs real 1: {o1:.4} ({b1:+.4}), vs real 2: {o2:.4} ({b2:+.4})");
        assert!(o1 <= 1.25 * real_noise && o2 <= 1.25 * real_noise, "{map}: ours {o1:.4}/{o2:.4} against real's own {real_noise:.4}");
        assert!(b1.abs() < 0.04 && b2.abs() < 0.04, "{map}: bias {b1:+.4}/{b2:+.4}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The RGBE pixels of a picture, in file order.
fn pixels(picture: &[u8]) -> Vec<[u8; 4]> {
    use std::io::BufRead;
    let mut r = std::io::Cursor::new(picture);
    let mut line = Vec::new();
    loop {
        line.clear();
        r.read_until(b'\n', &mut line).unwrap();
        if line == b"\n" {
            break;
        }
    }
    let (res, _) = radiance::io::picture::read_resolution(&mut r).unwrap().unwrap();
    let (w, h) = (res.scan_length(), res.scan_count());
    let mut out = vec![[0u8; 4]; w * h];
    for row in out.chunks_mut(w) {
        radiance::io::picture::read_scanline(&mut r, row).unwrap();
    }
    out
}

/// mkpmap's failures: one fatal line (after real's warning), exit 1,
/// nothing written; a material photons cannot meet yet is named.
#[test]
fn mkpmap_fails_loudly_naming_what_is_missing() {
    let dir = std::env::temp_dir().join(format!("pmap-mkfail-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scenes = [
        ("nolight", "void plastic w 0 0 5 .5 .5 .5 0 0\nw sphere s 0 0 4 0 0 0 1\n", "fatal - no light sources in distribPhotons"),
        (
            "ashik2",
            "void ashik2 a2 4 1 0 0 . 0 8 .5 .5 .5 .1 .1 .1 10 10\nvoid light l 0 0 3 10 10 10\nl sphere lamp 0 0 4 0 0 3 .2\n\
             a2 sphere s 0 0 4 0 0 0 1\nvoid plastic w 0 0 5 .5 .5 .5 0 0\nw polygon f 0 0 12 -5 -5 -1 5 -5 -1 5 5 -1 -5 5 -1\n",
            "fatal - mkpmap: ashik2 \"a2\" (the material of \"s\"): photon scattering by ashik2 is not built yet",
        ),
    ];
    for (name, text, want) in scenes {
        std::fs::write(dir.join(format!("{name}.rad")), text).unwrap();
        let oct = run_ok(Command::new(env!("CARGO_BIN_EXE_oconv")).arg(format!("{name}.rad")).current_dir(&dir));
        std::fs::write(dir.join(format!("{name}.oct")), oct).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_mkpmap"))
            .args(["-apg", "x.pm", "1k", &format!("{name}.oct")])
            .current_dir(&dir)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{name}: {err}");
        assert_eq!(err.lines().last(), Some(want), "{name}: {err}");
        assert!(!dir.join("x.pm").exists(), "{name}: a map was written");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Photon ports: our mkpmap through the window of tests/data/pmap/window.rad
/// (sky and sun, `-apo winglass`), read by our rtrace, against real
/// mkpmap's maps of two seeds read by real rtrace: stored flux within 3%
/// (real's seeds differ by 1.5%), the mean relative difference at 200
/// points within 1.25 times real's own (16%), the mean bias within 4%
/// beyond real's own.
#[test]
fn photon_ports_are_within_real_mkpmaps_own_noise() {
    let dir = workdir("ports");
    for f in ["window.oct", "window_points.txt"] {
        std::fs::copy(data().join(f), dir.join(f)).unwrap();
    }
    let out = Command::new(env!("CARGO_BIN_EXE_mkpmap"))
        .args(["-n", "2", "-ds", "0.05", "-apg", "w.pm", "20000", "-apo", "winglass", "-apr", "1", "window.oct"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let m = parse_photon_map(&std::fs::read(dir.join("w.pm")).unwrap(), "w.pm").unwrap();
    let ours = total_flux(m.photons.len() as f64, m.avg_flux.map(|v| v as f64));
    let r1 = header_totals(&std::fs::read_to_string(data().join("win_header_seed1.txt")).unwrap())[0].1;
    let r2 = header_totals(&std::fs::read_to_string(data().join("win_header_seed2.txt")).unwrap())[0].1;
    println!("w.pm: flux {ours:.1}, real {r1:.1} / {r2:.1}");
    assert!((ours - 0.5 * (r1 + r2)).abs() < 0.03 * r1, "stored flux {ours} against real {r1}/{r2}");
    let input = std::fs::File::open(dir.join("window_points.txt")).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .args(["-h", "-ab", "-1", "-lr", "6", "-ap", "w.pm", "50", "window.oct"])
        .current_dir(&dir)
        .stdin(input)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let grey = |v: Vec<f64>| -> Vec<f64> { v.chunks(3).map(|c| (c[0] + c[1] + c[2]) / 3.0).collect() };
    let got = grey(numbers(&String::from_utf8_lossy(&out.stdout)));
    let real1 = grey(numbers(&std::fs::read_to_string(data().join("win_global_seed1.txt")).unwrap()));
    let real2 = grey(numbers(&std::fs::read_to_string(data().join("win_global_seed2.txt")).unwrap()));
    let (noise, real_bias) = noise_stats(&real2, &real1);
    let (o1, b1) = noise_stats(&got, &real1);
    let (o2, b2) = noise_stats(&got, &real2);
    println!("w.pm: real seed 2 vs 1: {noise:.4} (bias {real_bias:+.4}); ours vs real 1: {o1:.4} ({b1:+.4}), vs real 2: {o2:.4} ({b2:+.4})");
    assert!(o1 <= 1.25 * noise && o2 <= 1.25 * noise, "ours {o1:.4}/{o2:.4} against real's own {noise:.4}");
    assert!(b1.abs().min(b2.abs()) < real_bias.abs() + 0.04, "bias {b1:+.4}/{b2:+.4} against real's own {real_bias:+.4}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Mean relative difference and mean signed relative difference of `a`
/// from `b`, over the points where `b` is not black.
fn noise_stats(a: &[f64], b: &[f64]) -> (f64, f64) {
    let pairs: Vec<(f64, f64)> = a.iter().zip(b).filter(|(_, y)| **y > 1e-3).map(|(x, y)| (*x, *y)).collect();
    let n = pairs.len() as f64;
    let mean_abs = pairs.iter().map(|(x, y)| ((x - y) / y).abs()).sum::<f64>() / n;
    let bias = pairs.iter().map(|(x, y)| (x - y) / y).sum::<f64>() / n;
    (mean_abs, bias)
}

/// Dielectric: our caustic map of tests/data/pmap/dielectric.rad (light
/// refracted through a coloured ball, absorbed inside it) stores real
/// mkpmap's flux per channel within 5% of the mean of real's two seeds
/// (which differ by 2.6%), so the colour the ball gives matches too.
#[test]
fn dielectric_caustics_hold_real_mkpmaps_flux() {
    let dir = workdir("dielectric");
    std::fs::copy(data().join("dielectric.oct"), dir.join("dielectric.oct")).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_mkpmap"))
        .args(["-apc", "c.pm", "5000", "-apr", "1", "dielectric.oct"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let m = parse_photon_map(&std::fs::read(dir.join("c.pm")).unwrap(), "c.pm").unwrap();
    let channels = |text: &str| -> Vec<f64> {
        let mut count = 0.0;
        let mut out = Vec::new();
        for l in text.lines().map(str::trim) {
            if let Some(v) = l.strip_prefix("NumPhotons\t= ") {
                count = v.trim().parse().unwrap();
            } else if let Some(v) = l.strip_prefix("AvgFlux\t\t= ") {
                out = v.trim_matches(['[', ']']).split(", ").map(|x| count * x.parse::<f64>().unwrap()).collect();
            }
        }
        out
    };
    let r1 = channels(&std::fs::read_to_string(data().join("diel_header_seed1.txt")).unwrap());
    let r2 = channels(&std::fs::read_to_string(data().join("diel_header_seed2.txt")).unwrap());
    for c in 0..3 {
        let ours = m.photons.len() as f64 * m.avg_flux[c] as f64;
        let real = 0.5 * (r1[c] + r2[c]);
        println!("channel {c}: ours {ours:.4}, real {:.4} / {:.4}", r1[c], r2[c]);
        assert!((ours - real).abs() < 0.05 * real, "channel {c}: ours {ours}, real {}/{}", r1[c], r2[c]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Antimatter (tests/data/pmap/clip.rad: a sphere cutting a hole in a
/// floor, its face inside the cut shaded as floor) and an antimatter photon
/// sensor (`-aps`): our direct, global and sensor maps store real
/// mkpmap's flux within 6% of the mean of real's two seeds (which differ
/// by 2.7% direct, 4.7% global).
#[test]
fn antimatter_and_sensors_hold_real_mkpmaps_flux() {
    let runs: [&[&str]; 2] = [&["-apd", "d.pm", "5000", "-apg", "g.pm", "5000", "-apr", "1", "clip.oct"], &["-apd", "s.pm", "5000", "-aps", "am", "-apr", "1", "clip.oct"]];
    check_stored_flux("clip", &runs, &["g.pm", "d.pm", "s.pm"], 0.06);
}

/// A cylinder source (tests/data/pmap/tube.rad): our global and direct
/// maps store real mkpmap's flux within 5% of the mean of real's two seeds
/// (real's own three seeds spread over 2.4%).
#[test]
fn cylinder_sources_hold_real_mkpmaps_flux() {
    let runs: [&[&str]; 1] = [&["-apd", "d.pm", "5000", "-apg", "g.pm", "5000", "-apr", "1", "tube.oct"]];
    check_stored_flux("tube", &runs, &["g.pm", "d.pm"], 0.05);
}

/// Run our mkpmap with each of `runs` on `{scene}.oct` and check that each
/// map of `names` stores, within `tolerance`, the mean flux of real
/// mkpmap's maps listed in `{scene}_header_seed{1,2}.txt` (in that order).
fn check_stored_flux(scene: &str, runs: &[&[&str]], names: &[&str], tolerance: f64) {
    let dir = workdir(scene);
    std::fs::copy(data().join(format!("{scene}.oct")), dir.join(format!("{scene}.oct"))).unwrap();
    for args in runs {
        let out = Command::new(env!("CARGO_BIN_EXE_mkpmap")).args(*args).current_dir(&dir).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
    let real = |seed: u32| header_totals(&std::fs::read_to_string(data().join(format!("{scene}_header_seed{seed}.txt"))).unwrap());
    let (r1, r2) = (real(1), real(2));
    for (k, name) in names.iter().enumerate() {
        let m = parse_photon_map(&std::fs::read(dir.join(name)).unwrap(), name).unwrap();
        let ours = total_flux(m.photons.len() as f64, m.avg_flux.map(|v| v as f64));
        let real = 0.5 * (r1[k].1 + r2[k].1);
        println!("{scene} {name}: flux {ours:.3}, real {:.3} / {:.3}", r1[k].1, r2[k].1);
        assert!((ours - real).abs() < tolerance * real, "{scene} {name}: ours {ours}, real {}/{}", r1[k].1, r2[k].1);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A mixture (tests/data/pmap/mixture.rad: a floor half bright, half dark
/// by a mixfunc): photons pick a material by the mixture's coefficient, and
/// the global map stores real mkpmap's flux within 5%.
#[test]
fn mixtures_hold_real_mkpmaps_flux() {
    let runs: [&[&str]; 1] = [&["-apg", "g.pm", "5000", "-apr", "1", "mixture.oct"]];
    check_stored_flux("mixture", &runs, &["g.pm"], 0.05);
}

/// Anisotropic metal (tests/data/pmap/aniso.rad: a brushed metal2 plate):
/// our global and caustic maps store real mkpmap's flux within 5%.
#[test]
fn anisotropic_caustics_hold_real_mkpmaps_flux() {
    let runs: [&[&str]; 1] = [&["-apc", "c.pm", "5000", "-apg", "g.pm", "5000", "-apr", "1", "aniso.oct"]];
    check_stored_flux("aniso", &runs, &["g.pm", "c.pm"], 0.05);
}
