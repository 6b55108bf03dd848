//! `lookamb [-d][-h][-r] [file]`: print the records of an ambient file as
//! text, or (`-r`) turn that text back into an ambient file
//! (ambient-file.md §4.1; lookamb.c in Radiance 6.0).

use std::io::{Read, Write};

use crate::error::{Error, Result};
use crate::io::ambient_file::{
    decode_records, encode_record, format_record, parse_header, parse_text_records, HeaderError, Layout,
    FORMAT, MAGIC,
};
use crate::io::header::{command_line, read_header, RADIANCE_ID};
use crate::io::portable::put_int;

/// How a run ended when it did not fail on I/O.
pub enum Status {
    Done,
    /// lookamb's own complaints: printed as they are, exit status 1.
    Failed(String),
}

fn write_out(bytes: &[u8]) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(bytes).and_then(|_| out.flush()).map_err(|e| Error::io("write error", &e))
}

/// Binary ambient file from lookamb text (`-r`).
fn reverse(argv: &[String], input: &[u8], data_only: bool, header: bool) -> Option<Vec<u8>> {
    let mut out = Vec::new();
    let mut rest = input;
    if header {
        let h = read_header(&mut rest).ok().flatten()?;
        if !h.format_is("ascii") {
            return None;
        }
        for line in &h.lines {
            out.extend_from_slice(line.as_bytes());
            out.push(b'\n');
        }
    } else {
        out.extend_from_slice(format!("{RADIANCE_ID}\n{}\n", command_line(argv)).as_bytes());
    }
    out.extend_from_slice(format!("NCOMP=3\nFORMAT={FORMAT}\n\n").as_bytes());
    put_int(&mut out, MAGIC, 2);
    for rec in parse_text_records(rest, data_only) {
        encode_record(&rec, Layout::V6, &mut out);
    }
    Some(out)
}

/// Text from a binary ambient file; printing stops at the first invalid record.
fn look(input: &[u8], data_only: bool, header: bool) -> std::result::Result<Vec<u8>, HeaderError> {
    let h = parse_header(input)?;
    let mut out = Vec::new();
    if header {
        for line in &h.lines {
            out.extend_from_slice(line.as_bytes());
            out.push(b'\n');
        }
        out.extend_from_slice(b"FORMAT=ascii\n\n");
    }
    let (records, _) = decode_records(&input[h.data_start..], &h);
    for rec in &records {
        out.extend_from_slice(format_record(rec, data_only).as_bytes());
    }
    Ok(out)
}

/// Run lookamb on its whole command line.
pub fn run(argv: &[String]) -> Result<Status> {
    let (mut data_only, mut reverse_mode, mut header) = (false, false, true);
    let mut i = 1;
    while i < argv.len() && argv[i].starts_with('-') {
        match argv[i].as_bytes().get(1) {
            Some(b'd') => data_only = true,
            Some(b'r') => reverse_mode = true,
            Some(b'h') => header = false,
            _ => return Ok(Status::Failed(format!("{}: unknown option '{}'", argv[0], argv[i]))),
        }
        i += 1;
    }
    let mut input = Vec::new();
    match argv.get(i) {
        None => std::io::stdin().lock().read_to_end(&mut input).map(|_| ()).map_err(|e| Error::io("stdin", &e))?,
        Some(name) => match std::fs::read(name) {
            Ok(d) => input = d,
            Err(_) => return Ok(Status::Failed(format!("{name}: file not found"))),
        },
    }
    let format_error = || Status::Failed(format!("{}: format error on input", argv[0]));
    let out = if reverse_mode {
        match reverse(argv, &input, data_only, header) {
            Some(out) => out,
            None => return Ok(format_error()),
        }
    } else {
        match look(&input, data_only, header) {
            Ok(out) => out,
            Err(HeaderError::Bad) => return Ok(format_error()),
            Err(HeaderError::Spectral(n)) => {
                return Err(Error::unsupported(format!("ambient files with NCOMP={n} are not supported")));
            }
        }
    };
    write_out(&out)?;
    Ok(Status::Done)
}
