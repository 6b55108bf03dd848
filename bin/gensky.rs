//! `gensky`: print a sky description (see `radiance::generators::gensky`).

use radiance::error::set_progname;
use radiance::generators::{exit_with_text, gensky};

fn main() {
    let argv: Vec<String> = std::env::args_os().map(|a| a.to_string_lossy().into_owned()).collect();
    set_progname(argv.first().map_or("gensky", String::as_str));
    let (mut out, mut err) = (String::new(), String::new());
    let result = gensky::run(&argv, &mut out, &mut err);
    eprint!("{err}");
    exit_with_text(out.as_bytes(), result);
}
