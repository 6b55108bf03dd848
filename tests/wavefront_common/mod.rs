//! Helpers shared by the obj2mesh and obj2rad golden tests: a scratch
//! directory with the OBJ inputs (gzipped ones unpacked), running a tool
//! there, reading cases.txt and goldens.

#![allow(dead_code)]

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

pub const INPUTS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/obj2mesh");

pub fn gunzip(path: &Path) -> Vec<u8> {
    let f = std::fs::File::open(path).unwrap();
    let mut out = Vec::new();
    flate2::read::GzDecoder::new(f).read_to_end(&mut out).unwrap();
    out
}

/// A scratch directory with the OBJ and material inputs, the .gz ones
/// unpacked, and the files of `extra` (a folder) whose names end in one of
/// `exts`.
pub fn work_dir(tag: &str, extra: Option<(&str, &[&str])>) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wavefront-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for e in std::fs::read_dir(INPUTS).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        if name.ends_with(".obj") || name.ends_with(".mat") {
            std::fs::copy(&p, dir.join(&name)).unwrap();
        } else if let Some(stem) = name.strip_suffix(".obj.gz") {
            std::fs::write(dir.join(format!("{stem}.obj")), gunzip(&p)).unwrap();
        }
    }
    if let Some((folder, exts)) = extra {
        for e in std::fs::read_dir(folder).unwrap() {
            let p = e.unwrap().path();
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            if p.is_file() && exts.iter().any(|x| name.ends_with(x)) {
                std::fs::copy(&p, dir.join(&name)).unwrap();
            }
        }
    }
    dir
}

pub struct Run {
    pub out: Vec<u8>,
    pub err: String,
    pub rc: i32,
}

/// Run `bin` (as `arg0`) in `dir` with RAYPATH=. and `stdin` (a file there).
pub fn run(bin: &str, arg0: &str, dir: &Path, args: &[&str], stdin: Option<&str>) -> Run {
    use std::os::unix::process::CommandExt;
    let input = match stdin {
        Some(f) => Stdio::from(std::fs::File::open(dir.join(f)).unwrap()),
        None => Stdio::null(),
    };
    let o = Command::new(bin)
        .arg0(arg0)
        .args(args)
        .current_dir(dir)
        .env("RAYPATH", ".")
        .stdin(input)
        .output()
        .unwrap();
    Run { out: o.stdout, err: String::from_utf8_lossy(&o.stderr).into_owned(), rc: o.status.code().unwrap_or(-1) }
}

pub struct Case {
    pub name: String,
    pub stdin: Option<String>,
    pub args: Vec<String>,
}

/// The cases of `folder/cases.txt`: `name | stdin or - | arguments`.
pub fn cases(folder: &str) -> Vec<Case> {
    let text = std::fs::read_to_string(format!("{folder}/cases.txt")).unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split('|').map(str::trim).collect();
            Case {
                name: f[0].to_string(),
                stdin: (f[1] != "-").then(|| f[1].to_string()),
                args: f[2].split_whitespace().map(String::from).collect(),
            }
        })
        .collect()
}

/// A golden output `folder/golden/name.ext`, or its `.gz`.
pub fn golden(folder: &str, name: &str, ext: &str) -> Vec<u8> {
    let gz = PathBuf::from(format!("{folder}/golden/{name}.{ext}.gz"));
    if gz.exists() {
        gunzip(&gz)
    } else {
        std::fs::read(format!("{folder}/golden/{name}.{ext}")).unwrap()
    }
}

/// Run every case of `folder` with `bin` and compare output, messages and
/// exit code with the goldens; the differences, one line each.
pub fn compare_cases(bin: &str, arg0: &str, folder: &str, ext: &str, dir: &Path) -> Vec<String> {
    let mut failures = Vec::new();
    for c in cases(folder) {
        let args: Vec<&str> = c.args.iter().map(String::as_str).collect();
        let r = run(bin, arg0, dir, &args, c.stdin.as_deref());
        let err = std::fs::read_to_string(format!("{folder}/golden/{}.err", c.name)).unwrap();
        let rc: i32 = std::fs::read_to_string(format!("{folder}/golden/{}.rc", c.name)).unwrap().trim().parse().unwrap();
        if r.out != golden(folder, &c.name, ext) {
            failures.push(format!("{}: .{ext} bytes differ", c.name));
        }
        if r.err != err {
            failures.push(format!("{}: messages differ:\nours:\n{}real:\n{}", c.name, r.err, err));
        }
        if r.rc != rc {
            failures.push(format!("{}: exit code {} (real {rc})", c.name, r.rc));
        }
    }
    failures
}

pub fn oracle_bin(tool: &str) -> Option<PathBuf> {
    let dir = std::env::var_os("RADIANCE_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/root/.cache/radiance-oracle/1.3.1/pyradiance/bin"));
    if dir.join(tool).exists() {
        Some(dir)
    } else {
        eprintln!("notice: real Radiance not installed; skipping the live {tool} checks");
        None
    }
}
