//! getinfo against real getinfo's answers (tests/data/picture/getinfo*.out,
//! made by regenerate.sh), and live against real getinfo when installed.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/picture").join(name)
}

/// Run a getinfo binary in the data folder with `args` and stdin from `input`.
fn run(bin: &Path, args: &[&str], input: Option<&str>) -> (Vec<u8>, Vec<u8>, Option<i32>) {
    let stdin = match input {
        Some(f) => Stdio::from(std::fs::File::open(data(f)).unwrap()),
        None => Stdio::null(),
    };
    let out = Command::new(bin).args(args).current_dir(data("")).stdin(stdin).output().unwrap();
    (out.stdout, out.stderr, out.status.code())
}

fn ours() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_getinfo"))
}

/// The cases regenerate.sh recorded: arguments, stdin, answer file.
const CASES: &[(&[&str], Option<&str>, &str)] = &[
    (&["view_v.hdr", "scene.oct", "ambient.amb", "missing.hdr"], None, "getinfo.out"),
    (&["-d", "view_v.hdr", "rot.hdr", "flip_h.hdr", "scene.oct", "ambient.amb", "views.txt", "missing.hdr"], None, "getinfo-d.out"),
    (&["+d", "view_v.hdr", "scene.oct"], None, "getinfo+d.out"),
    (&[], Some("view_v.hdr"), "getinfo-stdin.out"),
    (&["-d"], Some("scene.oct"), "getinfo-d-stdin.out"),
    (&["-"], Some("view_v.hdr"), "getinfo-dash.out"),
    (&["-d", "-"], Some("view_v.hdr"), "getinfo-d-dash.out"),
    (&["-a", "EXTRA= line", "SECOND=2"], Some("view_v.hdr"), "getinfo-a.out"),
    (&["-r", "CAPDATE", "GMT", "NEW= value"], Some("view_v.hdr"), "getinfo-r.out"),
];

#[test]
fn answers_as_real_getinfo() {
    for (args, input, answer) in CASES {
        let (out, _, code) = run(&ours(), args, *input);
        assert_eq!(code, Some(0), "{args:?}");
        assert!(out == std::fs::read(data(answer)).unwrap(), "getinfo {args:?}: {}", String::from_utf8_lossy(&out));
    }
}

#[test]
fn bad_headers() {
    let (out, err, code) = run(&ours(), &["views.txt", "view_v.hdr"], None);
    assert_eq!(code, Some(1));
    assert!(out.starts_with(b"views.txt:\n\t"));
    assert_eq!(err, b"views.txt: bad header!\n");
    let (_, err, code) = run(&ours(), &[], Some("views.txt"));
    assert_eq!((err.as_slice(), code), (&b"Bad header!\n"[..], Some(1)));
    let (_, err, code) = run(&ours(), &["-d", "-"], Some("ambient.amb"));
    assert_eq!((err.as_slice(), code), (&b"No resolution string!\n"[..], Some(1)));
}

#[test]
fn command_mode_runs_the_command_on_the_rest() {
    let (out, _, code) = run(&ours(), &["+d", "-c", "wc", "-c"], Some("view_v.hdr"));
    assert_eq!(code, Some(0));
    let text = String::from_utf8(out).unwrap();
    assert!(text.contains("\nwc -c\nFORMAT=32-bit_rle_rgbe\n\n-Y       23 +X       32\n"), "{text}");
    let body = std::fs::read(data("view_v.hdr")).unwrap();
    let res_end = body.windows(2).position(|w| w == b"\n\n").unwrap() + 2;
    let data_len = body.len() - res_end - b"-Y       23 +X       32\n".len();
    assert!(text.trim_end().ends_with(&data_len.to_string()), "{text}");
}

#[test]
fn live_against_real_getinfo() {
    let real = std::env::var_os("RADIANCE_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/root/.cache/radiance-oracle/1.3.1/pyradiance/bin"))
        .join("getinfo");
    if !real.exists() {
        eprintln!("notice: real getinfo not installed; skipping the live comparison");
        return;
    }
    let mut cases: Vec<(Vec<&str>, Option<&str>)> = CASES.iter().map(|(a, i, _)| (a.to_vec(), *i)).collect();
    cases.extend([
        (vec!["views.txt", "view_v.hdr"], None),
        (vec!["+d", "ambient.amb", "flat.hdr", "xyz.hdr"], None),
        (vec!["-d", "-"], Some("ambient.amb")),
        (vec!["+d"], Some("rot.hdr")),
        (vec!["-r", "VIEW", " SOFTWARE", "PRIMARIES="], Some("view_s.hdr")),
        (vec!["-a", "", "no newline"], Some("scene.oct")),
        (vec!["-c", "cat"], Some("flip_v.hdr")),
        (vec!["-d", "-c", "cat"], Some("flip_v.hdr")),
    ]);
    for (args, input) in cases {
        assert_eq!(run(&ours(), &args, input), run(&real, &args, input), "getinfo {args:?}");
    }
}
