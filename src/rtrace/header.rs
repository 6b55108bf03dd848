//! The information header rtrace writes before its output
//! (`rtrace-rpict-cli.md` §4): octree lines, command line, software,
//! capture dates, NCOMP, byte order, FORMAT.

use std::time::{SystemTime, UNIX_EPOCH};

/// One argument as Radiance's printargs writes it: wrapped in `"` when it is
/// empty or holds whitespace or an inner `'`, in `'` when it holds an inner `"`.
pub fn quote_word(word: &str) -> String {
    let b = word.as_bytes();
    let mut has_space = false;
    let mut quote = None;
    for (k, &c) in b.iter().enumerate() {
        if c.is_ascii_whitespace() || c == 0x0b {
            has_space = true;
        } else if k > 0 && k + 1 < b.len() && c == b'"' {
            quote = Some('\'');
        } else if k > 0 && k + 1 < b.len() && c == b'\'' {
            quote = Some('"');
        }
    }
    if word.is_empty() || has_space || quote.is_some() {
        let q = quote.unwrap_or('"');
        format!("{q}{word}{q}")
    } else {
        word.to_string()
    }
}

/// The command-line header line (without newline).
pub fn command_line(words: &[String]) -> String {
    words.iter().map(|w| quote_word(w)).collect::<Vec<_>>().join(" ")
}

/// `YYYY:MM:DD hh:mm:ss` of a civil date-time.
fn civil(secs: i64) -> String {
    let days = secs.div_euclid(86400);
    let rem = secs.rem_euclid(86400);
    // Days since 1970-01-01 to a proleptic Gregorian date (Hinnant's method).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}:{month:02}:{day:02} {:02}:{:02}:{:02}",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// Offset of local time from UTC at `secs`, from the C library (TZ rules).
fn local_offset(secs: i64) -> i64 {
    let t = secs as libc::time_t;
    // SAFETY: localtime_r writes only into the tm we pass.
    unsafe {
        let mut tm: libc::tm = std::mem::zeroed();
        if libc::localtime_r(&t, &mut tm).is_null() {
            return 0;
        }
        tm.tm_gmtoff as i64
    }
}

/// `CAPDATE= ` (local) and `GMT= ` lines for a moment.
pub fn capture_dates(now: SystemTime) -> [String; 2] {
    let secs = match now.duration_since(UNIX_EPOCH) {
        Ok(d) => d.as_secs() as i64,
        Err(e) => -(e.duration().as_secs() as i64),
    };
    [
        format!("CAPDATE= {}", civil(secs + local_offset(secs))),
        format!("GMT= {}", civil(secs)),
    ]
}

/// What goes into an rtrace header.
pub struct HeaderInfo<'a> {
    /// The octree's own header lines (its `FORMAT=` line is dropped).
    pub octree_lines: &'a [String],
    /// argv[0]'s base name and every argument before the octree.
    pub command: &'a [String],
    pub ncomp: usize,
    /// `BigEndian=` line for binary output.
    pub binary: bool,
    pub format_name: &'a str,
    pub now: SystemTime,
    /// Output to a seekable file at this offset, binary values of this
    /// size: 6.0a pads the FORMAT line with spaces so the data is aligned.
    pub align: Option<(u64, usize)>,
}

/// The header text, ending with its empty line.
pub fn header_text(info: &HeaderInfo) -> String {
    let mut s = String::new();
    for line in info.octree_lines.iter().filter(|l| !l.starts_with("FORMAT=")) {
        s += line;
        s.push('\n');
    }
    s += &command_line(info.command);
    s.push('\n');
    s += &format!("SOFTWARE= {}\n", crate::VERSION);
    for line in capture_dates(info.now) {
        s += &line;
        s.push('\n');
    }
    if info.ncomp > 0 {
        s += &format!("NCOMP={}\n", info.ncomp);
    }
    if info.binary {
        s += &format!("BigEndian={}\n", i32::from(cfg!(target_endian = "big")));
    }
    let mut format_line = format!("FORMAT={}", info.format_name);
    if let Some((offset, size)) = info.align.filter(|&(_, size)| size > 1) {
        let end = offset as usize + s.len() + format_line.len() + 2;
        format_line.extend(std::iter::repeat_n(' ', (size - end % size) % size));
    }
    s += &format_line;
    s += "\n\n";
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn quoting_rule() {
        assert_eq!(quote_word("-ov"), "-ov");
        assert_eq!(quote_word("my err.log"), "\"my err.log\"");
        assert_eq!(quote_word("it's"), "\"it's\"");
        assert_eq!(quote_word("say \"hi\""), "'say \"hi\"'");
        assert_eq!(quote_word("'end"), "'end");
        assert_eq!(quote_word("a\""), "a\"");
        assert_eq!(quote_word(""), "\"\"");
    }

    #[test]
    fn civil_dates() {
        assert_eq!(civil(0), "1970:01:01 00:00:00");
        assert_eq!(civil(951_782_400), "2000:02:29 00:00:00");
        assert_eq!(civil(1_798_565_999), "2026:12:29 17:39:59");
        assert_eq!(civil(-1), "1969:12:31 23:59:59");
    }

    #[test]
    fn header_layout() {
        let lines = vec!["#?RADIANCE".to_string(), "oconv a.rad".to_string(), "FORMAT=Radiance_octree".to_string()];
        let cmd = vec!["rtrace".to_string(), "-faf".to_string()];
        let text = header_text(&HeaderInfo {
            octree_lines: &lines,
            command: &cmd,
            ncomp: 3,
            binary: true,
            format_name: "float",
            now: UNIX_EPOCH + Duration::from_secs(86400),
            align: None,
        });
        let got: Vec<&str> = text.split('\n').collect();
        assert_eq!(got[..4], ["#?RADIANCE", "oconv a.rad", "rtrace -faf", "SOFTWARE= RADIANCE 6.0a"]);
        assert!(got[4].starts_with("CAPDATE= 1970:01:0"));
        assert_eq!(got[5], "GMT= 1970:01:02 00:00:00");
        assert_eq!(got[6..], ["NCOMP=3", "BigEndian=0", "FORMAT=float", "", ""]);
        let aligned = header_text(&HeaderInfo {
            octree_lines: &lines,
            command: &cmd,
            ncomp: 3,
            binary: true,
            format_name: "double",
            now: UNIX_EPOCH,
            align: Some((3, 8)),
        });
        assert_eq!((aligned.len() + 3) % 8, 0);
        assert!(aligned.ends_with("FORMAT=double") || aligned.contains("FORMAT=double"));
    }
}
