//! `obj2rad [-o obj][-m mapping][-n][-f] [file.obj]`: convert a Wavefront
//! .OBJ file to Radiance scene text on standard output.

use std::io::{BufWriter, Read, Write};

use radiance::obj2rad::{command_line, obj2rad, read_mapping, Failure, Options};

fn run(argv: &[String]) -> Result<(), Failure> {
    let usage = || Failure(format!("Usage: {} [-o obj][-m mapping][-n][-f] [file.obj]", argv[0]));
    let mut opts = Options::default();
    let mut i = 1;
    while i < argv.len() && argv[i].starts_with('-') {
        match argv[i].as_bytes().get(1) {
            Some(b'o') => {
                i += 1;
                opts.object = argv.get(i).cloned();
            }
            Some(b'n') => opts.names = true,
            Some(b'm') => {
                i += 1;
                opts.mapping = Some(read_mapping(argv.get(i).ok_or_else(usage)?)?);
            }
            Some(b'f') => opts.flatten = true,
            _ => return Err(usage()),
        }
        i += 1;
    }
    if i > argv.len() || i + 1 < argv.len() {
        return Err(usage());
    }
    let (text, name) = match argv.get(i) {
        Some(f) => (std::fs::read(f).map_err(|_| Failure(format!("{f}: cannot open")))?, f.as_str()),
        None => {
            let mut buf = Vec::new();
            std::io::stdin().read_to_end(&mut buf).map_err(|e| Failure(format!("<stdin>: {e}")))?;
            (buf, "<stdin>")
        }
    };
    let mut out = BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
    let result = obj2rad(&text, name, &command_line(argv), &opts, &mut out);
    let flushed = out.flush();
    result?;
    flushed.map_err(|e| Failure(format!("write error: {e}")))
}

fn main() {
    let argv: Vec<String> = std::env::args().collect();
    if let Err(Failure(message)) = run(&argv) {
        if !message.contains("Broken pipe") {
            eprintln!("{message}");
        }
        std::process::exit(1);
    }
}
