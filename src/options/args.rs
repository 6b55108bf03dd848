//! Radiance's option-word checks (`rtrace-rpict-cli.md` §1.2): value syntax
//! for integers, floats and strings, boolean toggles, and C `atoi`/`atof`.

use crate::{Error, Result};

/// `fatal - command line error at 'WORD'`.
pub fn command_line_error(word: &str) -> Error {
    Error::user(format!("command line error at '{word}'"))
}

/// Optional sign, then one or more digits.
pub fn is_int(s: &str) -> bool {
    let digits = s.strip_prefix(['+', '-']).unwrap_or(s);
    !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit())
}

/// Optional sign, digits with an optional `.` and fraction (or `.` and
/// digits), then an optional `e`/`E` exponent that is an integer.
pub fn is_float(s: &str) -> bool {
    let body = s.strip_prefix(['+', '-']).unwrap_or(s);
    let (mantissa, exponent) = match body.find(['e', 'E']) {
        Some(k) => (&body[..k], Some(&body[k + 1..])),
        None => (body, None),
    };
    let (whole, fraction) = match mantissa.split_once('.') {
        Some((w, f)) => (w, Some(f)),
        None => (mantissa, None),
    };
    let all_digits = |t: &str| t.bytes().all(|b| b.is_ascii_digit());
    let mantissa_ok = all_digits(whole)
        && fraction.is_none_or(all_digits)
        && (!whole.is_empty() || fraction.is_some_and(|f| !f.is_empty()));
    mantissa_ok && exponent.is_none_or(is_int)
}

/// A string value: non-empty and starting with a printable character.
pub fn is_string(s: &str) -> bool {
    s.chars().next().is_some_and(|c| !c.is_control())
}

/// Check the words after the option at `at` against `types`, one letter per
/// word: `i` integer, `f` float, `s` string. Radiance's `badarg`, inverted.
pub fn values_ok(words: &[String], at: usize, types: &str) -> bool {
    types.chars().enumerate().all(|(k, t)| {
        words.get(at + 1 + k).is_some_and(|w| match t {
            'i' => is_int(w),
            'f' => is_float(w),
            _ => is_string(w),
        })
    })
}

/// The option word at `at` must be exactly `name` and be followed by values
/// of `types`; otherwise it is a command line error.
pub fn expect(words: &[String], at: usize, name_len: usize, types: &str) -> Result<()> {
    let word = &words[at];
    if word.len() != name_len || !values_ok(words, at, types) {
        return Err(command_line_error(word));
    }
    Ok(())
}

/// C `atoi` on a word already checked by [`is_int`] (saturating on overflow).
pub fn atoi(s: &str) -> i32 {
    let digits = s.strip_prefix('+').unwrap_or(s);
    match digits.parse::<i64>() {
        Ok(v) => v.clamp(i32::MIN as i64, i32::MAX as i64) as i32,
        Err(_) if digits.starts_with('-') => i32::MIN,
        Err(_) => i32::MAX,
    }
}

/// C `atof` on a word already checked by [`is_float`].
pub fn atof(s: &str) -> f64 {
    if let Ok(v) = s.parse::<f64>() {
        return v; // every word `is_float` accepts
    }
    let t = s.strip_prefix('+').unwrap_or(s);
    let t = if t.starts_with('.') || t.starts_with("-.") {
        t.replacen('.', "0.", 1)
    } else {
        t.to_string()
    };
    let t = t.replace(".e", ".0e").replace(".E", ".0E");
    t.parse::<f64>().unwrap_or(0.0)
}

/// A boolean option: the bare word (`suffix` empty) toggles `current`;
/// `+`/`1` set it and `-`/`0` clear it, ignoring anything after that
/// character (6.0a). Anything else is a command line error at `word`.
pub fn toggle(word: &str, suffix: &str, current: bool) -> Result<bool> {
    match suffix.bytes().next() {
        None => Ok(!current),
        Some(b'+' | b'1') => Ok(true),
        Some(b'-' | b'0') => Ok(false),
        Some(_) => Err(command_line_error(word)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integers() {
        for ok in ["0", "+1", "-3", "0012"] {
            assert!(is_int(ok), "{ok}");
        }
        for bad in ["", "+", "1.5", "1e2", "x", "0x1", " 1"] {
            assert!(!is_int(bad), "{bad}");
        }
        assert_eq!(atoi("+12"), 12);
        assert_eq!(atoi("-7"), -7);
        assert_eq!(atoi("99999999999"), i32::MAX);
    }

    #[test]
    fn floats() {
        for ok in ["1.", ".5", "+.5e1", "-1e-3", "1E+2", "3", "0.0"] {
            assert!(is_float(ok), "{ok}");
        }
        for bad in ["1e", "inf", "nan", "0x1", ".", "e5", "1.5.", "5e+", "", "-", "1,0"] {
            assert!(!is_float(bad), "{bad}");
        }
        assert_eq!(atof("1."), 1.0);
        assert_eq!(atof(".5"), 0.5);
        assert_eq!(atof("-.5"), -0.5);
        assert_eq!(atof("+.5e1"), 5.0);
        assert_eq!(atof("2.e1"), 20.0);
    }

    #[test]
    fn toggles() {
        assert_eq!(toggle("-I", "", false), Ok(true));
        assert_eq!(toggle("-I", "", true), Ok(false));
        assert_eq!(toggle("-I+x", "+x", false), Ok(true));
        assert_eq!(toggle("-h--", "--", true), Ok(false));
        assert_eq!(toggle("-I1", "1", false), Ok(true));
        assert_eq!(toggle("-I0", "0", true), Ok(false));
        assert!(toggle("-Iy", "y", false).is_err());
    }

    #[test]
    fn value_lists() {
        let w: Vec<String> = ["-av", "1", "2", "x"].iter().map(|s| s.to_string()).collect();
        assert!(values_ok(&w, 0, "ff"));
        assert!(!values_ok(&w, 0, "fff"));
        assert!(!values_ok(&w, 0, "ffff"));
        assert!(expect(&w, 0, 3, "ff").is_ok());
        assert_eq!(expect(&w, 0, 2, "ff"), Err(command_line_error("-av")));
    }
}

/// The value word after option `argv[i - 1]`, or the error oconv-style
/// tools give when it is missing.
pub fn option_value(argv: &[String], i: usize) -> crate::Result<&String> {
    argv.get(i).ok_or_else(|| crate::Error::user(format!("missing argument for '{}'", argv[i - 1])))
}
