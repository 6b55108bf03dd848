//! The colour-output options rtrace and rpict share (`rtrace-rpict-cli.md`
//! §2.1, §5.1): `-pRGB`, `-pXYZ`, `-pc` and the spectral `-cs/-cw/-co`.
//! Only standard RGB with three samples is built; the rest is refused.

use super::args::{atof, atoi, command_line_error, expect};
use crate::{Error, Result};

/// Radiance's standard primaries and white point (`stdprims`).
pub const STANDARD_PRIMARIES: [f64; 8] = [0.640, 0.330, 0.290, 0.600, 0.150, 0.060, 0.3333, 0.3333];

/// The refusal for any other colour output.
pub fn only_rgb() -> Error {
    Error::unsupported("only -pRGB colour output is supported")
}

/// `Ok(Some(n))`: the option at `words[at]` was one of these and took `n`
/// values; `Ok(None)`: not one of them.
pub fn parse_colour_option(words: &[String], at: usize) -> Result<Option<usize>> {
    let word = words[at].as_str();
    let b = word.as_bytes();
    match (b.get(1), b.get(2)) {
        (Some(b'p'), Some(b'R')) if &word[2..] == "RGB" => Ok(Some(0)),
        (Some(b'p'), Some(b'X')) if &word[2..] == "XYZ" => Err(only_rgb()),
        (Some(b'p'), Some(b'c')) => {
            expect(words, at, 3, "ffffffff")?;
            let standard = (0..8).all(|k| (atof(&words[at + 1 + k]) - STANDARD_PRIMARIES[k]).abs() <= 0.001);
            if standard { Ok(Some(8)) } else { Err(only_rgb()) }
        }
        (Some(b'c'), Some(b's')) => {
            expect(words, at, 3, "i")?;
            if atoi(&words[at + 1]) == 3 {
                Ok(Some(1))
            } else {
                Err(Error::unsupported("spectral sampling (-cs) is not supported"))
            }
        }
        (Some(b'c'), Some(b'w' | b'o')) => Err(Error::unsupported("spectral options are not supported")),
        (Some(b'c'), _) => Err(command_line_error(word)),
        _ => Ok(None),
    }
}

/// `--threads N` (N > 0) at `words[at]`.
pub fn parse_threads(words: &[String], at: usize) -> Result<usize> {
    words
        .get(at + 1)
        .and_then(|v| v.parse::<usize>().ok())
        .filter(|&n| n > 0)
        .ok_or_else(|| command_line_error("--threads"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(s: &str) -> Vec<String> {
        s.split_whitespace().map(str::to_string).collect()
    }

    #[test]
    fn standard_rgb_only() {
        assert_eq!(parse_colour_option(&words("-pRGB"), 0), Ok(Some(0)));
        assert_eq!(parse_colour_option(&words("-pc .64 .33 .29 .6 .15 .06 .3333 .3333"), 0), Ok(Some(8)));
        assert!(parse_colour_option(&words("-pc .7 .33 .29 .6 .15 .06 .3333 .3333"), 0).is_err());
        assert!(parse_colour_option(&words("-pXYZ"), 0).is_err());
        assert_eq!(parse_colour_option(&words("-cs 3"), 0), Ok(Some(1)));
        assert!(parse_colour_option(&words("-cs 4"), 0).is_err());
        assert_eq!(parse_colour_option(&words("-cx"), 0), Err(command_line_error("-cx")));
        assert_eq!(parse_colour_option(&words("-ps 3"), 0), Ok(None));
        assert_eq!(parse_threads(&words("--threads 2"), 0), Ok(2));
        assert!(parse_threads(&words("--threads 0"), 0).is_err());
    }
}
