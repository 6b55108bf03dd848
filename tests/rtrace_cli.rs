//! rtrace's front end against golden output of real rtrace
//! (tests/data/rtrace, made by regenerate.sh there).

use std::io::Cursor;
use std::path::{Path, PathBuf};
use std::process::Command;

use radiance::render::{RayRecord, RayTracer, Request, TracedRay};
use radiance::rtrace::{Opened, run_with};
use radiance::scene::Scene;
use radiance::Vec3;

fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/rtrace")
}

/// Golden records: "### words", stdout, "--- stderr", stderr, "--- rc=N".
struct Case {
    words: String,
    stdout: String,
    stderr: String,
    rc: i32,
}

fn golden(name: &str) -> Vec<Case> {
    let text = std::fs::read_to_string(data().join(name)).unwrap();
    let mut cases = Vec::new();
    for block in text.split("### ").skip(1) {
        let (words, rest) = block.split_once('\n').unwrap();
        let (stdout, rest) = rest.split_once("--- stderr\n").unwrap();
        let (stderr, rc) = rest.rsplit_once("--- rc=").unwrap();
        cases.push(Case {
            words: words.to_string(),
            stdout: stdout.to_string(),
            stderr: stderr.to_string(),
            rc: rc.trim().parse().unwrap(),
        });
    }
    cases
}

fn our_rtrace(words: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .args(words)
        .current_dir(data())
        .env("RAYPATH", ".")
        .env("RTCLI_VAR", "-ab 4 -lr 2")
        .env("RTCLI_EMPTY", "")
        .env("RTCLI_NUM", "7")
        .env_remove("RTCLI_NOPE")
        .stdin(std::process::Stdio::null())
        .output()
        .unwrap()
}

/// Options we reject on purpose (features not built): photon maps.
const NOT_BUILT: &[&str] = &[];

#[test]
fn option_table_matches_real_rtrace() {
    let mut failures = Vec::new();
    for case in golden("cases.golden") {
        if NOT_BUILT.iter().any(|w| case.words.split(' ').any(|x| x == *w)) {
            continue;
        }
        let mut words: Vec<&str> = case.words.split(' ').collect();
        words.push("-defaults");
        let got = our_rtrace(&words);
        let (out, err) = (String::from_utf8_lossy(&got.stdout), String::from_utf8_lossy(&got.stderr));
        let rc = got.status.code().unwrap_or(-1);
        if out != case.stdout || err != case.stderr || rc != case.rc {
            failures.push(format!("{}\n  want rc={} {:?}\n  got  rc={rc} {:?}", case.words, case.rc, case.stderr, err));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn octree_argument_errors_match_real_rtrace() {
    let mut failures = Vec::new();
    for case in golden("octree_cases.golden") {
        let words: Vec<&str> = case.words.split(' ').filter(|w| !w.is_empty()).collect();
        let got = our_rtrace(&words);
        let err = String::from_utf8_lossy(&got.stderr).to_string();
        let rc = got.status.code().unwrap_or(-1);
        // Real rtrace fails to open the missing octree; so must we, with the
        // same warnings before it, the same message and exit code.
        if case.stderr.contains("cannot open octree file") {
            if err != case.stderr || rc != case.rc {
                failures.push(format!("{}: want rc={} {:?}, got rc={rc} {err:?}", case.words, case.rc, case.stderr));
            }
        } else if err != case.stderr || rc != case.rc || String::from_utf8_lossy(&got.stdout) != case.stdout {
            failures.push(format!("{}: want rc={} {:?}, got rc={rc} {err:?}", case.words, case.rc, case.stderr));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Test double: every ray misses (the golden scene's rays all miss), as
/// real rtrace reports a miss; trace mode reports the primary itself.
struct Miss(Scene);

impl RayTracer for Miss {
    fn trace(&self, origin: Vec3, direction: Vec3, request: &Request, _seed: u64) -> TracedRay {
        let primary = RayRecord::missed(origin, direction.normalize());
        let trace = if request.trace { vec![primary.clone()] } else { Vec::new() };
        TracedRay { primary, trace, error: None }
    }
    fn scene(&self) -> &Scene {
        &self.0
    }
    fn sources(&self) -> &[radiance::light::LightSource] {
        &[]
    }
    fn trace_to_source(&self, origin: Vec3, direction: Vec3, _rmax: f64, _source: usize, _seed: u64) -> TracedRay {
        TracedRay { primary: RayRecord::missed(origin, direction), trace: Vec::new(), error: None }
    }
}

fn run_stream(opts: &str, input: Vec<u8>, threads: &str) -> (Vec<u8>, Result<(), radiance::Error>) {
    let header: Vec<String> =
        std::fs::read_to_string(data().join("miss_header.txt")).unwrap().lines().map(str::to_string).collect();
    let mut args = vec!["rtrace".to_string()];
    args.extend(opts.split(' ').map(str::to_string));
    args.extend(["--threads".to_string(), threads.to_string(), "miss.oct".to_string()]);
    let mut out = Vec::new();
    let result = run_with(args, Box::new(Cursor::new(input)), &mut out, Some(0), |_| {
        Ok(Opened { tracer: Box::new(Miss(Scene::default())), octree_header: header })
    });
    (out, result)
}

/// Drop CAPDATE/GMT lines (they hold the time) and our `--threads N` words.
fn comparable(bytes: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut in_header = true;
    for line in bytes.split_inclusive(|&b| b == b'\n') {
        if in_header && (line.starts_with(b"CAPDATE=") || line.starts_with(b"GMT=")) {
            continue;
        }
        if in_header && line.starts_with(b"rtrace") {
            let text = String::from_utf8_lossy(line).replace(" --threads 1", "").replace(" --threads 3", "");
            out.extend_from_slice(text.as_bytes());
            continue;
        }
        if in_header && line.starts_with(b"FORMAT=") {
            // 6.0a pads this line to align binary data; our command line
            // (with --threads) has another length, so compare unpadded.
            out.extend_from_slice(String::from_utf8_lossy(line).trim_end().as_bytes());
            out.push(b'\n');
            continue;
        }
        if line == b"\n" {
            in_header = false;
        }
        out.extend_from_slice(line);
    }
    out
}

#[test]
fn streams_match_real_rtrace() {
    let mut specs = std::fs::read_to_string(data().join("streams.txt")).unwrap();
    specs += &std::fs::read_to_string(data().join("streams_binary.txt")).unwrap();
    let mut checked = 0;
    for line in specs.lines() {
        let mut parts = line.splitn(3, '|');
        let (name, opts, input) = (parts.next().unwrap(), parts.next().unwrap(), parts.next().unwrap());
        let dir = data().join("streams");
        let input = match input.strip_prefix('@') {
            Some(file) => std::fs::read(dir.join(file)).unwrap(),
            None => std::fs::read(dir.join(format!("{name}.in"))).unwrap(),
        };
        let want = std::fs::read(dir.join(format!("{name}.out"))).unwrap();
        let want_err = std::fs::read_to_string(dir.join(format!("{name}.err"))).unwrap();
        for threads in ["1", "3"] {
            let (got, result) = run_stream(opts, input.clone(), threads);
            let out_format = opts.split(' ').find(|w| w.starts_with("-f")).and_then(|w| w.bytes().last());
            let size = if out_format == Some(b'd') { 8 } else { 4 };
            if matches!(out_format, Some(b'f' | b'd')) {
                if let Some(end) = got.windows(2).position(|w| w == b"\n\n") {
                    assert_eq!((end + 2) % size, 0, "{name}: binary data not aligned");
                }
            }
            let bad_input = name.starts_with("bad_word");
            assert_eq!(result.is_err(), bad_input, "{name}: {result:?}");
            if bad_input {
                let msg = result.unwrap_err().message;
                assert!(msg.starts_with("bad input at line "), "{name}: {msg}");
            }
            assert_eq!(
                String::from_utf8_lossy(&comparable(&got)),
                String::from_utf8_lossy(&comparable(&want)),
                "{name} with {threads} threads (stderr of real rtrace: {want_err})"
            );
        }
        checked += 1;
    }
    assert!(checked >= 20);
}

#[test]
fn bad_input_names_line_and_word() {
    let (got, result) = run_stream("-h- -oo", b"1 2 3 0 0 1\n4 5 6 0 1 0\n7 8 foo 1 1 1\n".to_vec(), "2");
    assert_eq!(result.unwrap_err().message, "bad input at line 3: \"foo\"");
    assert_eq!(got.iter().filter(|&&b| b == b'\n').count(), 2);
}

#[test]
fn printf_e_matches_c() {
    let text = std::fs::read_to_string(data().join("printf_e.golden")).unwrap();
    for line in text.lines() {
        let w: Vec<&str> = line.split(' ').collect();
        let v: f64 = match w[0] {
            "nan" => f64::NAN,
            "-nan" => -f64::NAN,
            other => other.parse().unwrap(),
        };
        assert_eq!(radiance::options::defaults::c_exp(v, 6), w[1], "{}", w[0]);
        assert_eq!(radiance::options::defaults::c_exp(v, 2), w[2], "{}", w[0]);
    }
}

#[test]
fn many_rays_keep_input_order_across_threads() {
    let mut input = String::new();
    for k in 0..5000 {
        input += &format!("{k} 0 0 0 0 {}\n", if k % 97 == 0 { 0 } else { 1 });
    }
    let (got, result) = run_stream("-h- -oo", input.into_bytes(), "4");
    result.unwrap();
    let text = String::from_utf8(got).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 5000);
    let mut prev = 0.0;
    for (k, line) in lines.iter().enumerate() {
        let x: f64 = line.split('\t').next().unwrap().parse().unwrap();
        // bogus records repeat the previous ray's origin
        let want = if k % 97 == 0 { prev } else { k as f64 };
        assert_eq!(x, want, "line {k}");
        prev = x;
    }
}
