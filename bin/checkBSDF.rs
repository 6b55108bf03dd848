//! `checkBSDF bsdf.xml ..`: report on BSDF XML files (header, type,
//! components) and check their Helmholtz reciprocity.

use std::io::Write;

fn main() {
    let argv: Vec<String> = std::env::args().collect();
    let mut out = std::io::stdout().lock();
    let (messages, code) = radiance::checkbsdf::run(&argv, &mut out);
    let _ = out.flush();
    eprint!("{messages}");
    std::process::exit(code);
}
