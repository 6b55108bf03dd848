//! getinfo: print the information header of Radiance files, or their
//! dimensions; the logic is in `radiance::getinfo`.

use std::io;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let code = match radiance::getinfo::run(&args) {
        Ok(c) => c,
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => 0,
        Err(e) => {
            eprintln!("getinfo: {}", radiance::error::strerror(&e));
            2
        }
    };
    std::process::exit(code);
}
