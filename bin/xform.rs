//! `xform [-c|-e] [-I] [-n name] [-m mod] [-f argfile] [-a n] transforms…
//! [files…]`: transform Radiance scene text.

use std::io::Write;

use radiance::error::set_progname;
use radiance::generators::{exit_with_text, xform};

fn main() {
    let argv: Vec<String> = std::env::args_os().map(|a| a.to_string_lossy().into_owned()).collect();
    set_progname(argv.first().map_or("xform", String::as_str));
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    let result = xform::run(&argv, &mut out);
    let flushed = out.flush();
    drop(out);
    if flushed.is_err() {
        std::process::exit(0);
    }
    exit_with_text(&[], result);
}
