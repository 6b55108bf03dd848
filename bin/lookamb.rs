//! `lookamb [-d][-h][-r] [file]`: ambient files as text and back; the logic
//! is in `radiance::lookamb`.

use radiance::error::{exit_with, set_progname};
use radiance::lookamb::{run, Status};

fn main() {
    let argv: Vec<String> = std::env::args().collect();
    set_progname(argv.first().map_or("lookamb", String::as_str));
    match run(&argv) {
        Ok(Status::Done) => exit_with(Ok(())),
        Ok(Status::Failed(message)) => {
            eprintln!("{message}");
            std::process::exit(1);
        }
        Err(e) => exit_with(Err(e)),
    }
}
