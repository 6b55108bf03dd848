//! `pkgBSDF [-i][-s] bsdf.xml ..`: package BSDF XML files as Radiance
//! scenes, as Radiance's pkgBSDF does: a `BSDF` material and a rectangle
//! of the file's width and height (just in front of the origin, facing +Z,
//! at the system's thickness when there is detail geometry, with a second
//! one behind it when a back reflection distribution remains), and the
//! detail geometry converted by running `mgf2rad -s` on it.
//!
//! Like real pkgBSDF, the MGF goes to a temporary file `/tmp/rtXXXXXX` and
//! `mgf2rad` is the one found on PATH, so mgf2rad's header names that
//! temporary file (`## mgf2rad /tmp/rt… ####…`): the name differs from run
//! to run, in real pkgBSDF's output as in ours. With `-i` the geometry goes
//! through `oconv -f -` into `<name>.oct` and an instance of it is written.

pub mod xml;

use std::io::Write;
use std::process::{Command, Stdio};

use crate::io::cformat::{format_e, format_g};

/// The rectangle and material for one side (`zval`: its offset along Z).
fn face(out: &mut Vec<u8>, b: &xml::Bsdf, zval: f64) {
    let sfx = if zval > crate::FTINY {
        "_f"
    } else if zval < -crate::FTINY {
        "_b"
    } else {
        ""
    };
    let name = &b.name;
    let mut s = format!("void BSDF m_{name}{sfx}\n6 {} {name}.xml 0 1 0 .\n0\n0\n\n", format_g(zval * 1.00004, 6));
    let z = zval * (f64::from(u8::from(zval < 0.0)) + 0.00002);
    s.push_str(&format!("m_{name}{sfx} polygon {name}{sfx}\n0\n0\n12\n"));
    let (w, h) = (0.5 * b.dim[0], 0.5 * b.dim[1]);
    for (x, y) in [(-w, -h), (w, -h), (w, h), (-w, h)] {
        s.push_str(&format!("\t{}\t{}\t{}\n", format_e(x, 6), format_e(y, 6), format_e(z, 6)));
    }
    s.push('\n');
    out.extend_from_slice(s.as_bytes());
}

/// A temporary file named as Radiance's `mktemp("/tmp/rtXXXXXX")` names
/// them, created exclusively and holding `text`.
fn temp_file(text: &str) -> Option<String> {
    const CHARS: &[u8] = b"abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
    let mut seed = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64)
        ^ u64::from(std::process::id()) << 32;
    for _ in 0..100 {
        let mut name = String::from("/tmp/rt");
        for _ in 0..6 {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            name.push(CHARS[(seed >> 33) as usize % CHARS.len()] as char);
        }
        let file = std::fs::OpenOptions::new().write(true).create_new(true).open(&name);
        if let Ok(mut f) = file {
            use std::os::unix::fs::PermissionsExt;
            let _ = f.set_permissions(std::fs::Permissions::from_mode(0o600));
            return f.write_all(text.as_bytes()).is_ok().then_some(name);
        }
    }
    None
}

/// Convert the geometry by mgf2rad (found on PATH), its output added to
/// `out` (or, with `instance`, compiled by oconv into `<name>.oct`).
fn geometry(out: &mut Vec<u8>, err: &mut String, b: &xml::Bsdf, mgf: &str, instance: bool) -> bool {
    let Some(tmp) = temp_file(mgf) else {
        err.push_str("Cannot open temp file '/tmp/rtXXXXXX'\n");
        return false;
    };
    let command = if instance {
        format!("mgf2rad -s {tmp} | oconv -f - > {}.oct", b.name)
    } else {
        format!("mgf2rad -s {tmp}")
    };
    let result = Command::new("/bin/sh").arg("-c").arg(&command).stdin(Stdio::inherit()).stderr(Stdio::inherit()).output();
    let _ = std::fs::remove_file(&tmp);
    match result {
        Ok(r) if r.status.success() => {
            out.extend_from_slice(&r.stdout);
            if instance {
                out.extend_from_slice(format!("void instance {0}_g\n1 {0}.oct\n0\n0\n\n", b.name).as_bytes());
            }
            true
        }
        Ok(r) => {
            out.extend_from_slice(&r.stdout);
            err.push_str(&format!("Error running: {command}\n"));
            false
        }
        Err(_) => {
            err.push_str(&format!("Error running: {command}\n"));
            false
        }
    }
}

/// Where a BSDF file is: as given when it starts with `.` or `/`, else the
/// first RAYPATH directory holding it.
fn find(fname: &str) -> Option<String> {
    if fname.starts_with('/') || fname.starts_with('.') {
        return std::path::Path::new(fname).exists().then(|| fname.to_string());
    }
    let raypath = std::env::var("RAYPATH").unwrap_or_else(|_| ".:/usr/local/lib/ray".to_string());
    raypath.split(':').map(|d| if d.is_empty() { fname.to_string() } else { format!("{d}/{fname}") }).find(|p| {
        std::fs::metadata(p).is_ok_and(|m| m.is_file())
    })
}

/// One XML file to scene text (`stdout` when `-s`, else `<name>.rad`).
fn convert(
    prog: &str,
    fname: &str,
    to_stdout: bool,
    instance: bool,
    stdout: &mut dyn Write,
    err: &mut String,
) -> bool {
    let n = fname.len();
    if n < 5 || !fname.is_char_boundary(n - 4) || !fname[n - 4..].eq_ignore_ascii_case(".xml") {
        err.push_str(&format!("{fname}: input does not end in '.xml'\n"));
        return false;
    }
    let Some(path) = find(fname) else {
        err.push_str(&format!("{fname}: cannot find BSDF file\n"));
        return false;
    };
    let base = fname.rsplit('/').next().unwrap_or(fname);
    let bsdf = match xml::load(&path, &xml::clip_name(base)) {
        Ok(b) => b,
        Err(e) => {
            err.push_str(&e.report());
            return false;
        }
    };
    if !(bsdf.dim[0] > crate::FTINY && bsdf.dim[1] > crate::FTINY) {
        err.push_str(&format!("{base}: zero width or height\n"));
        return false;
    }
    let mut text = format!("# Produced by: {prog} {base}\n").into_bytes();
    if !bsdf.material.is_empty() && !bsdf.maker.is_empty() {
        text.extend_from_slice(format!("# Material '{}' by '{}'\n\n", bsdf.material, bsdf.maker).as_bytes());
    }
    let mut ok = true;
    match &bsdf.mgf {
        None => face(&mut text, &bsdf, 0.0),
        Some(mgf) => {
            face(&mut text, &bsdf, bsdf.dim[2]);
            if bsdf.back_reflection {
                face(&mut text, &bsdf, -bsdf.dim[2]);
            }
            ok = geometry(&mut text, err, &bsdf, mgf, instance);
        }
    }
    let written = if to_stdout {
        stdout.write_all(&text).and_then(|_| stdout.flush())
    } else {
        std::fs::write(format!("{}.rad", bsdf.name), &text)
    };
    if let Err(e) = written {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            err.push_str(&format!("{}.rad: {e}\n", bsdf.name));
        }
        return false;
    }
    ok
}

/// Run pkgBSDF with `argv`; gives the text for standard error and the
/// exit status.
pub fn run(argv: &[String], stdout: &mut dyn Write) -> (String, i32) {
    let prog0 = argv.first().map_or("pkgBSDF", String::as_str);
    let prog = prog0.rsplit('/').next().unwrap_or(prog0);
    let usage = format!("Usage: {prog0} [-i][-s] input.xml ..\n");
    let (mut instance, mut to_stdout) = (false, false);
    let mut i = 1;
    while i < argv.len() && argv[i].starts_with('-') {
        match argv[i].as_bytes().get(1) {
            Some(b'i') => instance = true,
            Some(b's') => to_stdout = true,
            _ => return (usage, 1),
        }
        i += 1;
    }
    if i >= argv.len() {
        return (format!("{prog0}: missing XML input\n{usage}"), 1);
    }
    if i < argv.len() - 1 && to_stdout {
        return (format!("{prog0}: cannot send multiple BSDFs to stdout\n"), 1);
    }
    let mut err = String::new();
    let mut status = 0;
    for f in &argv[i..] {
        if !convert(prog, f, to_stdout, instance, stdout, &mut err) {
            err.push_str(&format!("{prog0}: conversion of '{f}' failed\n"));
            status = 1;
        }
    }
    (err, status)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_face_is_a_material_and_a_rectangle() {
        let b = xml::Bsdf { name: "pane".into(), dim: [2.0, 1.0, 0.0], ..xml::Bsdf::default() };
        let mut out = Vec::new();
        face(&mut out, &b, 0.0);
        let text = String::from_utf8(out).unwrap();
        assert!(text.starts_with("void BSDF m_pane\n6 0 pane.xml 0 1 0 .\n0\n0\n\nm_pane polygon pane\n0\n0\n12\n"));
        assert!(text.contains("\t-1.000000e+00\t-5.000000e-01\t0.000000e+00\n"));
    }

    #[test]
    fn bad_command_lines_are_refused() {
        let argv = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let mut out = Vec::new();
        assert_eq!(run(&argv(&["pkgBSDF"]), &mut out).1, 1);
        let (msg, code) = run(&argv(&["pkgBSDF", "-s", "a.xml", "b.xml"]), &mut out);
        assert_eq!((msg.as_str(), code), ("pkgBSDF: cannot send multiple BSDFs to stdout\n", 1));
        let (msg, _) = run(&argv(&["pkgBSDF", "-s", "a.txt"]), &mut out);
        assert!(msg.starts_with("a.txt: input does not end in '.xml'\n"));
    }
}
