//! `oconv [-f] [-w] [-n N] [-r R] [-b x y z s] [-i old.oct] input ...`:
//! write an octree of the scene inputs to standard output.

use std::io::Write;

use radiance::error::{exit_with, set_progname, set_warnings, Error, Result};
use radiance::options::args::option_value;
use radiance::oconv::{oconv, Options};

fn run(argv: &[String]) -> Result<()> {
    let mut opts = Options::default();
    let mut i = 1;
    let value = |i: usize| option_value(argv, i);
    while i < argv.len() && argv[i].starts_with('-') {
        let a = &argv[i];
        match a.as_bytes().get(1) {
            None => break,
            Some(b'i') => {
                i += 1;
                opts.input = Some(value(i)?.clone());
            }
            Some(b'b') => {
                let mut b = [0.0; 4];
                for v in &mut b {
                    i += 1;
                    *v = radiance::io::octree::atof(value(i)?);
                }
                opts.bounds = Some(b);
            }
            Some(b'n') => {
                i += 1;
                opts.objlim = radiance::io::cformat::c_atoi(value(i)?);
            }
            Some(b'r') => {
                i += 1;
                opts.resolu = radiance::io::cformat::c_atoi(value(i)?);
            }
            Some(b'f') => opts.freeze = true,
            Some(b'w') => set_warnings(false),
            Some(_) => return Err(Error::user(format!("unknown option: '{a}'"))),
        }
        i += 1;
    }
    let bytes = oconv(argv, &opts, &argv[i..])?;
    let mut out = std::io::stdout().lock();
    out.write_all(&bytes)
        .and_then(|_| out.flush())
        .map_err(|e| Error::io("write error in writeoct", &e))
}

fn main() {
    let argv: Vec<String> = std::env::args().collect();
    set_progname(argv.first().map_or("oconv", String::as_str));
    exit_with(run(&argv));
}
