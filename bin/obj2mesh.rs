//! `obj2mesh [-a matfile][-l matlib][-n objlim][-r maxres][-w][-v] [input.obj [output.rtm]]`:
//! compile a Wavefront .OBJ file into a Radiance triangle mesh.

use std::io::Write;

use radiance::error::{exit_with, set_progname, set_warnings, Error, Result};
use radiance::options::args::option_value;
use radiance::io::cformat::c_atoi;
use radiance::io::header::command_line;
use radiance::obj2mesh::{obj2mesh, Failure, Options};

fn run(argv: &[String]) -> Result<()> {
    let mut opts = Options::default();
    let mut i = 1;
    let value = |i: usize| option_value(argv, i);
    while i < argv.len() && argv[i].starts_with('-') {
        let a = &argv[i];
        match a.as_bytes().get(1) {
            Some(b'n') => opts.objlim = c_atoi(value(i + 1)?),
            Some(b'r') => opts.resolu = c_atoi(value(i + 1)?),
            Some(b'a') => opts.materials.push(value(i + 1)?.clone()),
            Some(b'l') => opts.materials.push(radiance::obj2mesh::find_library(value(i + 1)?)?),
            Some(b'w') => set_warnings(false),
            Some(b'v') => opts.verbose = true,
            _ => return Err(Error::user(format!("unknown option: '{a}'"))),
        }
        i += if matches!(a.as_bytes().get(1), Some(b'w' | b'v')) { 1 } else { 2 };
    }
    if i + 2 < argv.len() {
        return Err(Error::user("too many file arguments"));
    }
    opts.input = argv.get(i).cloned();
    let output = argv.get(i + 1);
    let shown = if i < argv.len() { i + 1 } else { argv.len() };
    let result = obj2mesh(&command_line(&argv[..shown]), &opts);
    let (bytes, error) = match result {
        Ok(bytes) => (bytes, None),
        Err(Failure { error, partial }) if partial.is_empty() => return Err(error),
        Err(Failure { error, partial }) => (partial, Some(error)),
    };
    let write = |out: &mut dyn Write| out.write_all(&bytes).and_then(|_| out.flush());
    match output {
        Some(f) => {
            let mut file = std::fs::File::create(f).map_err(|e| Error::io("cannot open output file", &e))?;
            write(&mut file)
        }
        None => write(&mut std::io::stdout().lock()),
    }
    .map_err(|e| Error::io("write error in writemesh", &e))?;
    error.map_or(Ok(()), Err)
}

fn main() {
    let argv: Vec<String> = std::env::args().collect();
    set_progname(argv.first().map_or("obj2mesh", String::as_str));
    exit_with(run(&argv));
}
