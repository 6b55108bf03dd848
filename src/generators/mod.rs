//! Scene generators: `xform`, `genbox`, `genprism`, `gensky`, `gendaylit`
//! (`scene-language.md` §5). Each takes its command line and writes the
//! scene text real Radiance prints.
//!
//! Their diagnostics are not the usual `prog: fatal - …` lines: each tool
//! words its own (`gensky: Use error - bad month`, then a usage text), so
//! an [`Error`] from here carries the whole text for standard error, and
//! [`exit_with_text`] prints it as it is.

use std::io::Write;

use crate::error::{Error, Result};

pub mod genbox;
pub mod genprism;
pub mod gendaylit;
pub mod gensky;
pub mod inline;
pub mod sun;
pub mod xform;

/// A word as Radiance's `fputword` writes it: quoted when it is empty,
/// holds white space, or holds a quote character that is neither first
/// nor last (then the other kind of quote is used).
pub fn fputword(s: &str) -> String {
    let mut out = Vec::new();
    fputword_bytes(s.as_bytes(), &mut out);
    String::from_utf8_lossy(&out).into_owned()
}

/// [`fputword`] for words that need not be UTF-8, appended to `out`.
pub fn fputword_bytes(b: &[u8], out: &mut Vec<u8>) {
    let mut has_space = false;
    let mut quote = None;
    for (i, &c) in b.iter().enumerate() {
        if crate::scene::words::is_space(c) {
            has_space = true;
        } else if i > 0 && c == b'"' && i + 1 < b.len() {
            quote = Some(b'\'');
        } else if i > 0 && c == b'\'' && i + 1 < b.len() {
            quote = Some(b'"');
        }
    }
    if b.is_empty() || has_space || quote.is_some() {
        let q = quote.unwrap_or(b'"');
        out.push(q);
        out.extend_from_slice(b);
        out.push(q);
    } else {
        out.extend_from_slice(b);
    }
}

/// The base name of `argv[0]`, as Radiance's `fixargv0` gives it.
pub fn base_name(argv0: &str) -> &str {
    argv0.rsplit('/').next().unwrap_or(argv0)
}

/// The command line as Radiance's `printargs` writes it into a header:
/// the program's base name, then each argument through [`fputword`].
pub fn printargs(argv: &[String]) -> String {
    let mut words = Vec::with_capacity(argv.len());
    if let Some(a0) = argv.first() {
        words.push(fputword(base_name(a0)));
    }
    words.extend(argv.iter().skip(1).map(|a| fputword(a)));
    words.join(" ")
}

/// C `atoi`: leading blanks, a sign, digits; the rest is ignored
/// (the digits are converted by [`crate::options::args::atoi`]).
pub fn atoi(s: &str) -> i32 {
    let t = s.trim_start_matches(crate::io::header::is_c_space);
    let sign = usize::from(t.starts_with(['+', '-']));
    let end = sign + t[sign..].bytes().take_while(u8::is_ascii_digit).count();
    if end == sign { 0 } else { crate::options::args::atoi(&t[..end]) }
}

/// C `atof` (the longest numeric prefix, else 0; `inf`, `nan` and
/// hexadecimal numbers too, as glibc reads them).
pub fn atof(s: &str) -> f64 {
    crate::io::cformat::c_strtod(s.as_bytes()).0
}

/// An error whose text is printed to standard error exactly as given
/// (it ends with its own newline), with exit status 1.
pub fn raw_error(text: impl Into<String>) -> Error {
    Error::user(text)
}

/// The argument after option `argv[*i]`, moving `*i` on to it. Radiance
/// reads past the end of `argv` here and crashes; we stop with a message.
pub fn next_arg<'a>(argv: &'a [String], i: &mut usize) -> Result<&'a str> {
    Ok(next_args(argv, i, 1)?[0].as_str())
}

/// The `n` arguments after option `argv[*i]`, moving `*i` on to the last
/// of them; as [`next_arg`], a message where Radiance would crash.
pub fn next_args<'a>(argv: &'a [String], i: &mut usize, n: usize) -> Result<&'a [String]> {
    let prog = argv.first().map_or("", |a| base_name(a));
    let opt = argv.get(*i).map_or("", String::as_str);
    let values = argv.get(*i + 1..*i + 1 + n);
    values.ok_or_else(|| raw_error(format!("{prog}: missing argument for '{opt}'\n"))).inspect(|_| *i += n)
}

/// End a generator: write what it printed, then its error text if it
/// failed, and exit with its status (a closed pipe ends quietly).
pub fn exit_with_text(out: &[u8], result: Result<()>) -> ! {
    let mut stdout = std::io::stdout().lock();
    let written = stdout.write_all(out).and_then(|_| stdout.flush());
    if written.is_err() {
        std::process::exit(0);
    }
    match result {
        Ok(()) => std::process::exit(0),
        Err(e) => {
            eprint!("{}", e.message);
            std::process::exit(e.exit_code())
        }
    }
}

/// A command line from words separated by blanks (for tests).
#[cfg(test)]
pub(crate) fn test_args(s: &str) -> Vec<String> {
    s.split_whitespace().map(String::from).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_are_quoted_as_radiance_quotes_them() {
        assert_eq!(fputword("abc"), "abc");
        assert_eq!(fputword(""), "\"\"");
        assert_eq!(fputword("a b"), "\"a b\"");
        assert_eq!(fputword("a\"b"), "'a\"b'");
        assert_eq!(fputword("it's"), "\"it's\"");
        assert_eq!(fputword("\"x"), "\"x");
        assert_eq!(fputword("x'"), "x'");
    }

    #[test]
    fn c_conversions() {
        assert_eq!(atoi(" -12x"), -12);
        assert_eq!(atoi("+7"), 7);
        assert_eq!(atoi("x"), 0);
        assert_eq!(atof("2.5e1x"), 25.0);
        assert_eq!(printargs(&["/usr/bin/genbox".into(), "a b".into()]), "genbox \"a b\"");
    }
}
