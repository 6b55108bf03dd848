//! `gendaylit`: print a sky description (see `radiance::generators::gendaylit`).

use radiance::error::set_progname;
use radiance::generators::{exit_with_text, gendaylit};

fn main() {
    let argv: Vec<String> = std::env::args_os().map(|a| a.to_string_lossy().into_owned()).collect();
    set_progname(argv.first().map_or("gendaylit", String::as_str));
    let (mut out, mut err) = (String::new(), String::new());
    let result = gendaylit::run(&argv, &mut out, &mut err);
    eprint!("{err}");
    exit_with_text(out.as_bytes(), result);
}
