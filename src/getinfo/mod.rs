//! getinfo: print the information header of Radiance files, or their
//! dimensions (`rtrace-rpict-cli.md` §7); with `-`, `-a`, `-r` and `-c`,
//! copy or edit the header of standard input.

use std::io::{self, BufRead, Write};


use crate::io::picture::Resolution;

/// Header lines are read as `fgets` with Radiance's 2048-byte buffer.
const MAXLINE: usize = 2048;

/// One header line with its LF (if it had one).
type Line = Vec<u8>;

/// Read a header (Radiance's getheader): `None` if the first byte is not
/// printable or the stream ends before the empty line. The empty line is
/// consumed, not returned. Each line goes to `each` as it is read.
fn read_header(r: &mut impl BufRead, each: &mut dyn FnMut(&[u8])) -> io::Result<Option<Vec<Line>>> {
    let first = r.fill_buf()?.first().copied();
    if !first.is_some_and(|b| (0x20..0x7f).contains(&b)) {
        return Ok(None);
    }
    let mut lines = Vec::new();
    loop {
        let mut line = Vec::new();
        // Up to MAXLINE-1 bytes or through LF, as fgets.
        while line.len() < MAXLINE - 1 {
            let buf = r.fill_buf()?;
            if buf.is_empty() {
                break;
            }
            let room = MAXLINE - 1 - line.len();
            let take = buf.iter().take(room).position(|&b| b == b'\n').map(|k| k + 1);
            match take {
                Some(n) => {
                    line.extend_from_slice(&buf[..n]);
                    r.consume(n);
                    break;
                }
                None => {
                    let n = buf.len().min(room);
                    line.extend_from_slice(&buf[..n]);
                    r.consume(n);
                }
            }
        }
        if line.is_empty() {
            return Ok(None);
        }
        if line == b"\n" || line == b"\r\n" {
            return Ok(Some(lines));
        }
        each(&line);
        lines.push(line);
    }
}

/// `FORMAT=` lines (Radiance's formatval).
fn is_format(line: &[u8]) -> bool {
    line.starts_with(b"FORMAT=")
}

/// Dimensions of what follows a header (Radiance's getdim).
fn dimensions(r: &mut impl BufRead, out: &mut Vec<u8>) -> io::Result<()> {
    let mut first = [0u8; 1];
    if r.read(&mut first)? == 0 {
        out.extend_from_slice(b"unknown file type\n");
        return Ok(());
    }
    match first[0] {
        b'+' | b'-' => {
            out.push(first[0]);
            let mut rest = Vec::new();
            r.read_until(b'\n', &mut rest)?;
            out.extend_from_slice(&rest);
        }
        1 => {
            // Octree: skip the magic's second byte, print the cube's four strings.
            let mut skip = [0u8; 1];
            r.read(&mut skip)?;
            let mut nul = 0;
            let mut byte = [0u8; 1];
            while r.read(&mut byte)? == 1 {
                if byte[0] == 0 {
                    nul += 1;
                    if nul >= 4 {
                        break;
                    }
                    out.push(b' ');
                } else {
                    out.push(byte[0]);
                }
            }
            out.push(b'\n');
        }
        _ => out.extend_from_slice(b"unknown file type\n"),
    }
    Ok(())
}

/// Does header line `s` match a `-r` argument (the variable before `=`,
/// or the first word)? As getinfo's adjheadline.
fn matches_removal(s: &[u8], arg: &[u8]) -> bool {
    let space = |b: u8| b.is_ascii_whitespace() || b == 0x0b;
    let (mut i, mut j) = (0usize, 0usize);
    if arg.first().is_some_and(|&b| space(b)) {
        if !s.first().is_some_and(|&b| space(b)) {
            return false;
        }
        while s.get(i).is_some_and(|&b| space(b)) {
            i += 1;
        }
        while arg.get(j).is_some_and(|&b| space(b)) {
            j += 1;
        }
    }
    let start = i;
    while j < arg.len() && s.get(i) == arg.get(j) {
        if s[i] == b'=' && i > 0 {
            return true;
        }
        if space(arg[j]) {
            break;
        }
        i += 1;
        j += 1;
    }
    if i == start {
        return false;
    }
    let si = s.get(i).copied().unwrap_or(0);
    let aj = arg.get(j).copied().unwrap_or(0);
    (si == b'=' && j >= arg.len()) || (space(si) && space(aj))
}

/// Run getinfo on its whole command line; the exit status, or an I/O error
/// (a closed pipe included, which the caller ends quietly on).
pub fn run(args: &[String]) -> io::Result<i32> {
    let mut args: Vec<String> = args.to_vec();
    let mut dim = 0i32;
    if args.len() > 1 && (args[1].starts_with("-d") || args[1].starts_with("+d")) {
        dim = if args[1].starts_with('-') { -1 } else { 1 };
        args.remove(1);
    }
    let stdout = io::stdout();
    let mut out = stdout.lock();
    let stdin = io::stdin();
    let mut input = io::BufReader::new(stdin.lock());
    let bad_header = |out: &mut dyn Write| -> io::Result<i32> {
        out.flush()?;
        eprintln!("Bad header!");
        Ok(1)
    };
    let argc = args.len();
    if argc > 2 && (args[1] == "-c" || args[1] == "-a" || args[1] == "-r") {
        let mode = args[1].clone();
        let extra = &args[2..];
        let mut buf = Vec::new();
        let mut format = None;
        let header = read_header(&mut input, &mut |line| {
            if is_format(line) {
                format = Some(line.to_vec());
            } else if mode != "-r" || !extra.iter().any(|a| matches_removal(line, a.as_bytes())) {
                buf.extend_from_slice(line);
            }
        })?;
        if header.is_none() {
            return bad_header(&mut out);
        }
        match mode.as_str() {
            "-c" => {
                let words: Vec<String> = extra.iter().map(|w| crate::io::header::quote_word(w)).collect();
                buf.extend_from_slice(words.join(" ").as_bytes());
                buf.push(b'\n');
            }
            "-a" => {
                for a in extra.iter().filter(|a| !a.is_empty()) {
                    buf.extend_from_slice(a.as_bytes());
                    if !a.ends_with('\n') {
                        buf.push(b'\n');
                    }
                }
            }
            _ => {
                for a in extra {
                    let t = a.trim_matches(|c: char| c.is_ascii_whitespace());
                    let b = t.as_bytes();
                    if b.len() > 2 && b[1..b.len() - 1].iter().any(|&c| c == b'=' || c.is_ascii_whitespace()) {
                        // The argument from its first non-blank, trailing blanks dropped.
                        let lead = a.len() - a.trim_start().len();
                        buf.extend_from_slice(&a.as_bytes()[..lead]);
                        buf.extend_from_slice(b);
                        buf.push(b'\n');
                    }
                }
            }
        }
        if let Some(f) = format {
            buf.extend_from_slice(&f);
            if !f.ends_with(b"\n") {
                buf.push(b'\n');
            }
        }
        buf.push(b'\n');
        if mode == "-c" {
            if dim != 0 {
                let mut line = Vec::new();
                input.read_until(b'\n', &mut line)?;
                if Resolution::parse(&String::from_utf8_lossy(&line)).is_none() {
                    out.write_all(&buf)?;
                    out.flush()?;
                    eprintln!("No resolution string!");
                    return Ok(1);
                }
                if dim > 0 {
                    buf.extend_from_slice(&line);
                }
            }
            out.write_all(&buf)?;
            out.flush()?;
            return run_command(&extra[0], &extra[1..], input);
        }
        out.write_all(&buf)?;
        io::copy(&mut input, &mut out)?;
        out.flush()?;
        return Ok(0);
    }
    if argc == 2 && args[1] == "-" {
        if read_header(&mut input, &mut |_| {})?.is_none() {
            return bad_header(&mut out);
        }
        if dim < 0 {
            let mut line = Vec::new();
            input.read_until(b'\n', &mut line)?;
            if Resolution::parse(&String::from_utf8_lossy(&line)).is_none() {
                out.flush()?;
                eprintln!("No resolution string!");
                return Ok(1);
            }
        }
        io::copy(&mut input, &mut out)?;
        out.flush()?;
        return Ok(0);
    }
    for name in &args[1..] {
        let mut text = name.as_bytes().to_vec();
        let file = match std::fs::File::open(name) {
            Ok(f) => f,
            Err(_) => {
                text.extend_from_slice(b": cannot open\n");
                out.write_all(&text)?;
                continue;
            }
        };
        let mut r = io::BufReader::new(file);
        if dim < 0 {
            if read_header(&mut r, &mut |_| {})?.is_none() {
                text.extend_from_slice(b": bad header!\n");
                out.write_all(&text)?;
                continue;
            }
            text.extend_from_slice(b": ");
            dimensions(&mut r, &mut text)?;
            out.write_all(&text)?;
            continue;
        }
        text.extend_from_slice(b":\n\t");
        let header = read_header(&mut r, &mut |line| {
            text.extend_from_slice(line);
            if line.ends_with(b"\n") {
                text.push(b'\t');
            }
        })?;
        if header.is_none() {
            // C getinfo's stdout is still in its buffer when it complains.
            eprintln!("{name}: bad header!");
            out.write_all(&text)?;
            out.flush()?;
            return Ok(1);
        }
        out.write_all(&text)?;
        let mut tail = b"\n".to_vec();
        if dim > 0 {
            tail.push(b'\t');
            dimensions(&mut r, &mut tail)?;
        }
        out.write_all(&tail)?;
    }
    if argc == 1 {
        let mut text = Vec::new();
        let header = read_header(&mut input, &mut |line| {
            if dim >= 0 {
                text.extend_from_slice(line);
            }
        })?;
        if header.is_none() {
            eprintln!("Bad header!");
            out.write_all(&text)?;
            out.flush()?;
            return Ok(1);
        }
        out.write_all(&text)?;
        let mut tail = Vec::new();
        if dim >= 0 {
            tail.push(b'\n');
        }
        if dim != 0 {
            dimensions(&mut input, &mut tail)?;
        }
        out.write_all(&tail)?;
    }
    out.flush()?;
    Ok(0)
}

/// `-c`: run the command on the rest of standard input; its status is ours.
fn run_command(cmd: &str, args: &[String], mut input: impl BufRead) -> io::Result<i32> {
    let mut child = match std::process::Command::new(cmd).args(args).stdin(std::process::Stdio::piped()).spawn() {
        Ok(c) => c,
        Err(e) => {
            eprintln!("{cmd}: {}", crate::error::strerror(&e));
            return Ok(1);
        }
    };
    if let Some(mut stdin) = child.stdin.take() {
        let mut buf = Vec::new();
        let pending = input.fill_buf()?.len();
        buf.extend_from_slice(&input.fill_buf()?[..pending]);
        input.consume(pending);
        let _ = stdin.write_all(&buf);
        let _ = io::copy(&mut input, &mut stdin);
    }
    let status = child.wait()?;
    Ok(status.code().unwrap_or(1))
}
