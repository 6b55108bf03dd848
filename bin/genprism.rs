//! `genprism material name { - | vfile | N x1 y1 .. xN yN } [-l lx ly lz]
//! [-r radius] [-c] [-e]` (see `radiance::generators::genprism`).

use radiance::error::set_progname;
use radiance::generators::{exit_with_text, genprism};

fn main() {
    let argv: Vec<String> = std::env::args_os().map(|a| a.to_string_lossy().into_owned()).collect();
    set_progname(argv.first().map_or("genprism", String::as_str));
    let (mut out, mut err) = (String::new(), String::new());
    let result = genprism::run(&argv, &mut out, &mut err);
    eprint!("{err}");
    exit_with_text(out.as_bytes(), result);
}
