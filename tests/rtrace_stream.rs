//! rtrace as a client sees it: one answer per ray as soon as the ray is
//! written, bad input after the good rows, a closed pipe ending quietly.

use std::io::{BufRead, BufReader, Read, Write};
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

/// The frozen one-sphere octree of octree-file.md §9.2 (red plastic ball of radius 1).
fn octree() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/octree/f.oct")
}

fn rtrace(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_rtrace"));
    c.args(args).arg(octree()).stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped());
    c
}

#[test]
fn each_ray_is_answered_before_the_next_is_written() {
    let mut child = rtrace(&["-h", "-ovL"]).spawn().unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let (tx, rx) = mpsc::channel();
    let stdout = child.stdout.take().unwrap();
    std::thread::spawn(move || {
        for line in BufReader::new(stdout).lines() {
            if tx.send(line.unwrap()).is_err() {
                return;
            }
        }
    });
    for (ray, distance) in [("0 0 5 0 0 -1", "4.000000e+00"), ("0 0 -3 0 0 1", "2.000000e+00"), ("5 5 5 0 0 1", "1.000000e+10")] {
        writeln!(stdin, "{ray}").unwrap();
        stdin.flush().unwrap();
        let answer = rx.recv_timeout(Duration::from_secs(20)).expect("no answer while the client waits");
        assert!(answer.ends_with(&format!("{distance}\t")), "{ray}: {answer}");
    }
    drop(stdin);
    assert!(child.wait().unwrap().success());
}

#[test]
fn bad_input_reports_its_line_after_the_good_rows() {
    let mut child = rtrace(&["-h", "-oL"]).spawn().unwrap();
    child.stdin.take().unwrap().write_all(b"0 0 5 0 0 -1\n0 0 -3 0 0 1\n0 0 7 foo 0 -1\n0 0 5 0 0 -1\n").unwrap();
    let out = child.wait_with_output().unwrap();
    assert_eq!(String::from_utf8_lossy(&out.stdout), "4.000000e+00\t\n2.000000e+00\t\n");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("line 3") && err.contains("\"foo\""), "{err}");
    assert_eq!(out.status.code(), Some(1));
}

#[test]
fn a_closed_output_pipe_ends_quietly() {
    let mut child = rtrace(&["-h"]).spawn().unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let writer = std::thread::spawn(move || {
        let ray = b"0 0 5 0 0 -1\n".repeat(1000);
        for _ in 0..200 {
            if stdin.write_all(&ray).is_err() {
                return;
            }
        }
    });
    let mut stdout = child.stdout.take().unwrap();
    let mut first = [0u8; 64];
    stdout.read_exact(&mut first).unwrap();
    drop(stdout);
    let status = child.wait().unwrap();
    writer.join().unwrap();
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    assert!(status.success(), "exit {status:?}: {err}");
    assert!(err.is_empty(), "{err}");
}

#[test]
fn an_error_while_tracing_comes_after_the_rows_before_it() {
    let dir = std::env::temp_dir().join(format!("rtrace-stream-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rad = dir.join("pe.rad");
    std::fs::write(
        &rad,
        "void brightfunc b 2 nosuch . 0 0\nb plastic p 0 0 5 .5 .5 .5 0 0\np sphere s 0 0 4 0 0 0 1\n\
         void plastic q 0 0 5 .5 .5 .5 0 0\nq sphere s2 0 0 4 5 0 0 1\n",
    )
    .unwrap();
    let oct = Command::new(env!("CARGO_BIN_EXE_oconv")).arg("-f").arg(&rad).output().unwrap();
    assert!(oct.status.success());
    let octree = dir.join("pe.oct");
    std::fs::write(&octree, oct.stdout).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .args(["-h", "-ov", "--threads", "1"])
        .arg(&octree)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(b"5 0 5 0 0 -1\n5 0 5 0 0 -1\n0 0 5 0 0 -1\n5 0 5 0 0 -1\n").unwrap();
    let out = child.wait_with_output().unwrap();
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 2, "the two rows before the bad pattern");
    let err = String::from_utf8_lossy(&out.stderr);
    // A frozen octree keeps no scene lines: the object is named with the octree.
    assert!(err.contains("pe.oct: ") && err.contains("nosuch") && err.contains("brightfunc \"b\""), "{err}");
    assert_eq!(out.status.code(), Some(1));
}
