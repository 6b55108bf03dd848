//! `genbox material name xsize ysize zsize [-i] [-b bevel | -r round]`.

use radiance::error::set_progname;
use radiance::generators::{exit_with_text, genbox};

fn main() {
    let argv: Vec<String> = std::env::args_os().map(|a| a.to_string_lossy().into_owned()).collect();
    set_progname(argv.first().map_or("genbox", String::as_str));
    let mut out = String::new();
    let result = genbox::run(&argv, &mut out);
    exit_with_text(out.as_bytes(), result);
}
