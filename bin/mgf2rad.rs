//! `mgf2rad [-s][-g dist][-e mult][-m matf] [file.mgf] ..`: convert MGF to
//! Radiance scene text on standard output.

use std::io::{Read, Write};

fn main() {
    let argv: Vec<String> = std::env::args().collect();
    let stdin = || {
        let mut buf = Vec::new();
        // A read error leaves what was read, as a C stream would.
        let _ = std::io::stdin().read_to_end(&mut buf);
        buf
    };
    let mut out = std::io::stdout().lock();
    let (messages, code) = radiance::mgf2rad::run(&argv, stdin, &mut out);
    let _ = out.flush();
    eprint!("{messages}");
    std::process::exit(code);
}
