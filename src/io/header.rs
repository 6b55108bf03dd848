//! Radiance information headers (header.c; octree-file.md §2.1): text lines
//! ended by an empty line, an optional `FORMAT=` line, and the command line
//! that made the file, quoted word by word as `fputword` does.

use std::io::BufRead;

/// Lines longer than this (without the newline) are split, as `fgets` with
/// Radiance's 2048-byte buffer does.
const MAXLINE: usize = 2046;

/// A header as read: its lines without the FORMAT line, and that format.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Header {
    /// Each line without its line terminator, in file order.
    pub lines: Vec<String>,
    /// The `FORMAT=` value, if the header had one (the last one wins).
    pub format: Option<String>,
}

impl Header {
    /// `checkheader`: a header without FORMAT passes; one with another
    /// format does not.
    pub fn format_is(&self, format: &str) -> bool {
        self.format.as_deref().is_none_or(|f| f == format)
    }
}

/// The value of a `FORMAT=` line: blanks skipped, up to the next blank.
pub fn format_value(line: &str) -> Option<&str> {
    let rest = line.strip_prefix("FORMAT=")?;
    let rest = rest.trim_start_matches(is_c_space);
    let end = rest.find(is_c_space).unwrap_or(rest.len());
    (end > 0).then(|| &rest[..end])
}

/// C `isspace` in the C locale.
pub fn is_c_space(c: char) -> bool {
    matches!(c, ' ' | '\t' | '\n' | '\x0b' | '\x0c' | '\r')
}

/// Read a header up to and including its empty line. `Ok(None)` if the
/// stream does not start with a printable character or ends before the
/// empty line (Radiance's "not a ..." cases); `Err` only for I/O failures.
pub fn read_header(r: &mut impl BufRead) -> std::io::Result<Option<Header>> {
    let first = r.fill_buf()?.first().copied();
    match first {
        Some(b) if (0x20..0x7f).contains(&b) => {}
        _ => return Ok(None),
    }
    let mut header = Header::default();
    let mut buf = Vec::new();
    loop {
        buf.clear();
        if r.read_until(b'\n', &mut buf)? == 0 || buf.last() != Some(&b'\n') {
            return Ok(None);
        }
        buf.pop();
        if buf.is_empty() || buf == b"\r" {
            return Ok(Some(header));
        }
        // Over-long lines become several lines; the tail keeps the newline.
        for chunk in buf.chunks(MAXLINE) {
            let line = String::from_utf8_lossy(chunk).into_owned();
            match format_value(&line) {
                Some(f) => header.format = Some(f.to_string()),
                None => header.lines.push(line),
            }
        }
    }
}

/// One command-line word as `fputword` writes it: quoted with `"` if it is
/// empty or has white space; an inner `"` (neither first nor last) asks for
/// `'…'`, an inner `'` for `"…"`, the last such character deciding.
pub fn quote_word(s: &str) -> String {
    let bytes = s.as_bytes();
    let mut space = false;
    let mut quote = None;
    for (i, &b) in bytes.iter().enumerate() {
        let inner = i > 0 && i + 1 < bytes.len();
        if is_c_space(b as char) {
            space = true;
        } else if inner && b == b'"' {
            quote = Some('\'');
        } else if inner && b == b'\'' {
            quote = Some('"');
        }
    }
    if s.is_empty() || space || quote.is_some() {
        let q = quote.unwrap_or('"');
        format!("{q}{s}{q}")
    } else {
        s.to_string()
    }
}

/// A program name as `fixargv0` reduces it: base name, lower case,
/// extension removed (`/usr/bin/OCONV.exe` → `oconv`).
pub fn program_name(argv0: &str) -> String {
    let base = argv0.rsplit(['/', '\\']).next().unwrap_or(argv0);
    let stem = match base.rfind('.') {
        Some(i) if i > 0 => &base[..i],
        _ => base,
    };
    stem.to_lowercase()
}

/// The header's command line (`printargs`): argv with argv[0] reduced,
/// each word quoted as needed, joined by single spaces.
pub fn command_line(argv: &[String]) -> String {
    let mut words = Vec::with_capacity(argv.len());
    for (i, a) in argv.iter().enumerate() {
        if i == 0 {
            words.push(quote_word(&program_name(a)));
        } else {
            words.push(quote_word(a));
        }
    }
    words.join(" ")
}

/// The identifying first line of a new header (`newheader("RADIANCE")`).
pub const RADIANCE_ID: &str = "#?RADIANCE";

/// Append a complete header: `lines` (each gets a newline), then the
/// FORMAT line and the empty line.
pub fn write_header(out: &mut Vec<u8>, lines: &[String], format: &str) {
    for l in lines {
        out.extend_from_slice(l.as_bytes());
        out.push(b'\n');
    }
    out.extend_from_slice(b"FORMAT=");
    out.extend_from_slice(format.as_bytes());
    out.extend_from_slice(b"\n\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting_follows_fputword() {
        // Measured with real oconv: oconv "a b" 'x"y' "xy" "it's" ""
        assert_eq!(quote_word("a b"), "\"a b\"");
        assert_eq!(quote_word("x\"y"), "'x\"y'");
        assert_eq!(quote_word("\"xy\""), "\"xy\"");
        assert_eq!(quote_word("it's"), "\"it's\"");
        assert_eq!(quote_word(""), "\"\"");
        assert_eq!(quote_word("plain"), "plain");
        assert_eq!(quote_word("!genbox gray box 1 1 1"), "\"!genbox gray box 1 1 1\"");
    }

    #[test]
    fn command_line_reduces_argv0() {
        let argv: Vec<String> = ["/usr/bin/oconv", "-f", "scene.rad"].map(String::from).into();
        assert_eq!(command_line(&argv), "oconv -f scene.rad");
        assert_eq!(program_name("C:\\bin\\OCONV.EXE"), "oconv");
    }

    #[test]
    fn reads_lines_to_the_blank_line() {
        let text = b"#?RADIANCE\noconv x.rad\nFORMAT= Radiance_octree  junk\n\nrest";
        let mut r = &text[..];
        let h = read_header(&mut r).unwrap().unwrap();
        assert_eq!(h.lines, ["#?RADIANCE", "oconv x.rad"]);
        assert_eq!(h.format.as_deref(), Some("Radiance_octree"));
        assert!(h.format_is("Radiance_octree"));
        assert!(!h.format_is("Radiance_tmesh"));
        assert_eq!(r, b"rest");
    }

    #[test]
    fn bad_headers_are_none() {
        assert_eq!(read_header(&mut &b"\x01abc\n\n"[..]).unwrap(), None);
        assert_eq!(read_header(&mut &b""[..]).unwrap(), None);
        assert_eq!(read_header(&mut &b"#?RADIANCE\nno end"[..]).unwrap(), None);
        let h = read_header(&mut &b"free text\r\n\r\n"[..]).unwrap().unwrap();
        assert_eq!(h.lines, ["free text\r"]);
        assert!(h.format_is("anything"));
    }

    #[test]
    fn writes_format_and_blank_line() {
        let mut v = Vec::new();
        write_header(&mut v, &[RADIANCE_ID.into(), "oconv scene.rad".into()], "Radiance_octree");
        assert_eq!(v, b"#?RADIANCE\noconv scene.rad\nFORMAT=Radiance_octree\n\n");
    }
}
