//! `pkgBSDF [-i][-s] bsdf.xml ..`: package BSDF XML files as Radiance
//! scenes (a BSDF rectangle and the file's MGF geometry via mgf2rad).

use std::io::Write;

fn main() {
    let argv: Vec<String> = std::env::args().collect();
    let mut out = std::io::stdout().lock();
    let (messages, code) = radiance::pkgbsdf::run(&argv, &mut out);
    let _ = out.flush();
    eprint!("{messages}");
    std::process::exit(code);
}
