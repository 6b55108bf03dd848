//! The character scanner of the function language (scene-language.md §4.1).
//!
//! Radiance's scanner keeps one look-ahead character that is never white
//! space or a comment; tokens (names, numbers) are maximal runs of raw
//! characters starting at it. The token recognisers below are nom parsers
//! run on the raw text from the look-ahead position; white space and
//! `{ }` comments (nestable) between tokens are skipped by another.
//!
//! A syntax error is reported as Radiance's `esyntax` does: the source
//! name (and `line N` for files), the offending line, and a caret under
//! the look-ahead character (under the last character at end of input).

use nom::IResult;
use nom::Parser;
use nom::bytes::complete::take_while;
use nom::character::complete::{digit0, digit1, one_of};
use nom::combinator::opt;

use crate::{Error, Result};

/// Significant characters of a name (`RMAXWORD`).
pub const MAX_NAME: usize = 127;

/// C's `isspace` in the "C" locale.
pub fn is_space(c: u8) -> bool {
    matches!(c, b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r')
}

/// A character that may continue a name (`isid`).
pub fn is_id(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_' || c == b'.' || c == b'`'
}

/// Where the text comes from, for messages.
#[derive(Clone, Debug)]
pub enum Origin {
    /// A file: messages give `file, line N:`.
    File(String),
    /// A string with a description (a primitive's name): `desc:`.
    Named(String),
    /// A bare string (`rcalc -e`): no heading line.
    Bare,
}

/// The scanner: the text, the look-ahead character and its position.
pub struct Scanner<'a> {
    text: &'a [u8],
    origin: Origin,
    /// Position of the look-ahead character (`text.len()` at the end).
    pos: usize,
}

/// nom: one run of white space or one (nested) comment.
fn gap(i: &[u8]) -> IResult<&[u8], (), GapError> {
    let (r, spaces) = take_while(is_space)(i)?;
    if !spaces.is_empty() {
        return Ok((r, ()));
    }
    match r.first() {
        Some(b'{') => comment(&r[1..]),
        _ => Err(nom::Err::Error(GapError::NoGap)),
    }
}

/// nom: the rest of a comment after its `{`, with nested comments.
fn comment(mut i: &[u8]) -> IResult<&[u8], (), GapError> {
    loop {
        match i.first() {
            None => return Err(nom::Err::Failure(GapError::Unclosed)),
            Some(b'}') => return Ok((&i[1..], ())),
            Some(b'{') => {
                let (r, ()) = comment(&i[1..])?;
                i = r;
            }
            Some(_) => i = &i[1..],
        }
    }
}

/// Why [`gap`] stopped.
#[derive(Debug)]
enum GapError {
    NoGap,
    Unclosed,
}

impl<I> nom::error::ParseError<I> for GapError {
    fn from_error_kind(_: I, _: nom::error::ErrorKind) -> Self {
        GapError::NoGap
    }
    fn append(_: I, _: nom::error::ErrorKind, other: Self) -> Self {
        other
    }
}

/// How a number token ended badly, and where (offset into the token).
pub enum NumError {
    BadlyFormed(usize),
    MissingExponent(usize),
}

/// nom-based recogniser of a number token: digits [`.` digits]
/// [`e|E` [±] digits]. Returns its length, or where it went wrong.
fn number_len(i: &[u8]) -> std::result::Result<usize, NumError> {
    let start = i.len();
    let digits = |r: &[u8]| -> (usize, usize) {
        let res: IResult<&[u8], &[u8]> = digit0(r);
        match res {
            Ok((rest, d)) => (start - rest.len(), d.len()),
            Err(_) => (start - r.len(), 0),
        }
    };
    let (mut at, int_len) = digits(i);
    if i.get(at) == Some(&b'.') {
        at += 1;
        let (next, frac_len) = digits(&i[at..]);
        if int_len == 0 && frac_len == 0 {
            return Err(NumError::BadlyFormed(at));
        }
        at = next;
    }
    if matches!(i.get(at), Some(b'e' | b'E')) {
        at += 1;
        let sign: IResult<&[u8], Option<char>> = opt(one_of("+-")).parse(&i[at..]);
        if let Ok((rest, _)) = sign {
            at = start - rest.len();
        }
        let exp: IResult<&[u8], &[u8]> = digit1(&i[at..]);
        match exp {
            Ok((rest, _)) => at = start - rest.len(),
            Err(_) => return Err(NumError::MissingExponent(at)),
        }
    }
    Ok(at)
}

impl<'a> Scanner<'a> {
    /// Start scanning: the look-ahead is the first non-space character.
    pub fn new(text: &'a str, origin: Origin) -> Result<Scanner<'a>> {
        let mut s = Scanner { text: text.as_bytes(), origin, pos: 0 };
        s.skip_gaps()?;
        Ok(s)
    }

    /// The look-ahead character, `None` at the end.
    pub fn peek(&self) -> Option<u8> {
        self.text.get(self.pos).copied()
    }

    pub fn at_end(&self) -> bool {
        self.pos >= self.text.len()
    }

    /// Move past the look-ahead character and any gap after it.
    pub fn advance(&mut self) -> Result<()> {
        if self.pos < self.text.len() {
            self.pos += 1;
        }
        self.skip_gaps()
    }

    fn skip_gaps(&mut self) -> Result<()> {
        loop {
            match gap(&self.text[self.pos..]) {
                Ok((rest, ())) => self.pos = self.text.len() - rest.len(),
                Err(nom::Err::Failure(GapError::Unclosed)) => {
                    self.pos = self.text.len();
                    return Err(self.error("'}' expected"));
                }
                Err(_) => return Ok(()),
            }
        }
    }

    /// A name starting at the look-ahead (which must be a letter or a
    /// back-quote); only the first [`MAX_NAME`] characters count.
    pub fn name(&mut self) -> Result<String> {
        let run: IResult<&[u8], &[u8]> = take_while(is_id)(&self.text[self.pos..]);
        let len = match run {
            Ok((_, run)) => run.len(),
            Err(_) => 0,
        };
        let word = &self.text[self.pos..self.pos + len];
        let kept = &word[..len.min(MAX_NAME)];
        let name = String::from_utf8_lossy(kept).into_owned();
        self.pos += len;
        self.skip_gaps()?;
        Ok(name)
    }

    /// A non-negative integer (`$N`); no digits gives 0.
    pub fn integer(&mut self) -> Result<u32> {
        let mut n: u32 = 0;
        while let Some(c) = self.peek_raw() {
            if !c.is_ascii_digit() {
                break;
            }
            n = n.wrapping_mul(10).wrapping_add(u32::from(c - b'0'));
            self.pos += 1;
        }
        self.skip_gaps()?;
        Ok(n)
    }

    fn peek_raw(&self) -> Option<u8> {
        self.text.get(self.pos).copied()
    }

    /// A number token at the look-ahead (a digit or `.`).
    pub fn number(&mut self) -> Result<f64> {
        match number_len(&self.text[self.pos..]) {
            Ok(len) => {
                let word = &self.text[self.pos..self.pos + len];
                let text = std::str::from_utf8(word).unwrap_or("0");
                let value = parse_c_number(text);
                self.pos += len;
                self.skip_gaps()?;
                Ok(value)
            }
            Err(NumError::BadlyFormed(at)) => {
                self.pos += at;
                Err(self.error("badly formed number"))
            }
            Err(NumError::MissingExponent(at)) => {
                self.pos += at;
                Err(self.error("missing exponent"))
            }
        }
    }

    /// A syntax error at the look-ahead, formatted as Radiance does.
    pub fn error(&self, what: &str) -> Error {
        let len = self.text.len();
        // Radiance puts the caret under the look-ahead character, or under
        // the last character read when the input has ended.
        let caret = if self.pos < len { self.pos } else { len.saturating_sub(1) };
        let (line_start, line_end, lineno) = match self.origin {
            Origin::File(_) => {
                let start = self.text[..caret].iter().rposition(|&c| c == b'\n').map_or(0, |k| k + 1);
                let end = self.text[caret..].iter().position(|&c| c == b'\n').map_or(len, |k| caret + k + 1);
                let lineno = self.text[..start].iter().filter(|&&c| c == b'\n').count() + 1;
                (start, end, lineno)
            }
            _ => (0, len, 0),
        };
        let mut msg = String::new();
        match &self.origin {
            Origin::File(f) => msg.push_str(&format!("{f}, line {lineno}:\n")),
            Origin::Named(d) => msg.push_str(&format!("{d}:\n")),
            Origin::Bare => {}
        }
        let line = &self.text[line_start..line_end];
        msg.push_str(&String::from_utf8_lossy(line));
        if line.last() != Some(&b'\n') {
            msg.push('\n');
        }
        for &c in &self.text[line_start..caret.max(line_start)] {
            msg.push(if c == b'\t' { '\t' } else { ' ' });
        }
        msg.push_str("^ ");
        msg.push_str(what);
        Error::user(msg)
    }
}

/// `atof` of a well-formed number token (Rust's parser is correctly
/// rounded, as glibc's is; a leading or trailing `.` needs care).
fn parse_c_number(text: &str) -> f64 {
    if let Ok(v) = text.parse::<f64>() {
        return v;
    }
    // "1.e5" style: put a zero after the point.
    let fixed = text.replacen(".", ".0", 1);
    fixed.parse::<f64>().unwrap_or(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_errors() {
        let mut s = Scanner::new("1.5e2 .5 1. 1.e3", Origin::Bare).unwrap();
        assert_eq!(s.number().unwrap(), 150.0);
        assert_eq!(s.number().unwrap(), 0.5);
        assert_eq!(s.number().unwrap(), 1.0);
        assert_eq!(s.number().unwrap(), 1000.0);
        assert!(s.at_end());
        let mut s = Scanner::new("$1=1e", Origin::Bare).unwrap();
        s.advance().unwrap();
        s.advance().unwrap();
        s.advance().unwrap();
        let e = s.number().unwrap_err();
        assert_eq!(e.message, "$1=1e\n    ^ missing exponent");
    }

    #[test]
    fn nested_comments_are_gaps() {
        let mut s = Scanner::new("{a{b}c} x {d}y", Origin::Bare).unwrap();
        assert_eq!(s.name().unwrap(), "x");
        assert_eq!(s.name().unwrap(), "y");
        assert!(s.at_end());
        assert!(Scanner::new("{ {}", Origin::Bare).is_err());
    }
}
