//! The words of Radiance scene text: white space, comments, command lines,
//! (quoted) words and the integer/real syntax of argument lists
//! (`scene-language.md` §1.1, §1.2, §1.5).
//!
//! Scene text is handled as bytes, since files need not be UTF-8. A
//! [`Cursor`] walks the text and keeps the line number of where it is; the
//! number syntax is checked with nom parsers.

use nom::branch::alt;
use nom::bytes::complete::take_while;
use nom::character::complete::{char, digit1, one_of};
use nom::combinator::{all_consuming, opt, recognize};
use nom::{IResult, Parser};

/// The longest word Radiance keeps (`MAXSTR` − 1); longer runs are split.
pub const MAX_WORD: usize = 511;

/// The longest comment or command line read at once (`fgets`/`fgetline`
/// with a 2048-byte buffer); the rest of a longer line is read as scene text.
pub const MAX_LINE: usize = 2047;

/// White space as C's `isspace` knows it in the C locale.
pub fn is_space(c: u8) -> bool {
    matches!(c, b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r')
}

fn is_quote(c: u8) -> bool {
    c == b'"' || c == b'\''
}

/// A position in scene text, with the line it is on (1-based).
#[derive(Clone, Debug)]
pub struct Cursor<'a> {
    text: &'a [u8],
    pos: usize,
    line: u32,
}

impl<'a> Cursor<'a> {
    pub fn new(text: &'a [u8]) -> Cursor<'a> {
        Cursor { text, pos: 0, line: 1 }
    }

    /// A cursor on a piece of a longer text whose first byte is on `line`.
    pub fn at_line(text: &'a [u8], line: u32) -> Cursor<'a> {
        Cursor { text, pos: 0, line }
    }

    /// Bytes read so far.
    pub fn pos(&self) -> usize {
        self.pos
    }

    /// Bytes not read yet.
    pub fn remaining(&self) -> usize {
        self.text.len() - self.pos
    }

    /// The line of the next unread byte.
    pub fn line(&self) -> u32 {
        self.line
    }

    pub fn peek(&self) -> Option<u8> {
        self.text.get(self.pos).copied()
    }

    /// Take one byte, counting line ends (`\n`, `\r\n`, or a bare `\r`).
    fn bump(&mut self) -> Option<u8> {
        let c = self.peek()?;
        self.pos += 1;
        let line_end = c == b'\n' || (c == b'\r' && self.peek() != Some(b'\n'));
        if line_end {
            self.line = self.line.saturating_add(1);
        }
        Some(c)
    }

    /// Skip white space; false at the end of the text.
    pub fn skip_space(&mut self) -> bool {
        while let Some(c) = self.peek() {
            if !is_space(c) {
                return true;
            }
            self.bump();
        }
        false
    }

    /// After a `#`: skip the comment through its newline, but no more than
    /// [`MAX_LINE`] bytes (as `fgets` would).
    pub fn skip_comment(&mut self) {
        let mut n = 0;
        while n < MAX_LINE {
            match self.bump() {
                None | Some(b'\n') => return,
                Some(_) => n += 1,
            }
        }
    }

    /// Take the bytes through the next newline (included), however many
    /// (`xform` copies comments this way); the flag is false when the text
    /// ended first.
    pub fn rest_of_line(&mut self) -> (&'a [u8], bool) {
        let start = self.pos;
        while let Some(c) = self.bump() {
            if c == b'\n' {
                return (&self.text[start..self.pos], true);
            }
        }
        (&self.text[start..], false)
    }

    /// Read a command line starting at the current byte (the `!`), as
    /// Radiance's `fgetline` does: a backslash before the newline keeps the
    /// line going (both are kept), CR-LF and bare CR end lines, the final
    /// newline is dropped, at most [`MAX_LINE`] bytes are read.
    pub fn command_line(&mut self) -> Vec<u8> {
        let mut out = Vec::new();
        let mut room = MAX_LINE;
        while room > 0 {
            let Some(mut c) = self.bump() else { break };
            room -= 1;
            if c == b'\r' {
                if self.peek() == Some(b'\n') {
                    self.bump();
                }
                c = b'\n';
            }
            if c == b'\n' && out.last() != Some(&b'\\') {
                break;
            }
            out.push(c);
        }
        out
    }

    /// Read one word as Radiance's `fgetword` does: skip white space, then
    /// take non-white bytes, with `"…"`/`'…'` sections (quotes removed)
    /// that may hold white space. A word is cut after [`MAX_WORD`] bytes;
    /// the byte at the cut is lost and the rest starts the next word.
    /// Gives the word and the line it starts on, or `None` at the end.
    pub fn word(&mut self) -> Option<(Vec<u8>, u32)> {
        self.word_limited(MAX_WORD)
    }

    /// [`Cursor::word`], borrowing the word from the text when it holds no
    /// quotes and is not cut (what nearly every word of a scene is), so
    /// that reading a million polygons allocates no word.
    pub fn word_ref(&mut self) -> Option<(std::borrow::Cow<'a, [u8]>, u32)> {
        self.skip_space();
        let start = self.pos;
        let line = self.line;
        let rest = &self.text[start..];
        let len = rest.iter().position(|&c| is_space(c) || is_quote(c)).unwrap_or(rest.len());
        if len == 0 || len > MAX_WORD || rest.get(len).is_some_and(|&c| is_quote(c)) {
            return self.word().map(|(w, l)| (std::borrow::Cow::Owned(w), l));
        }
        self.pos += len;
        // The white space ending the word is consumed with it (bump counts
        // the line it may end).
        self.bump();
        Some((std::borrow::Cow::Borrowed(&self.text[start..start + len]), line))
    }

    /// [`Cursor::word`] with another length limit (`fgetword` with a
    /// buffer of `max + 1` bytes): `xform` reads object types into 16.
    pub fn word_limited(&mut self, max: usize) -> Option<(Vec<u8>, u32)> {
        self.skip_space();
        let line = self.line;
        let mut c = self.bump()?;
        let mut quote = None;
        if is_quote(c) {
            quote = Some(c);
            c = self.bump()?;
        }
        let mut word = Vec::new();
        let mut room = max + 1;
        loop {
            if Some(c) == quote {
                quote = None;
            } else if quote.is_none() && is_quote(c) {
                quote = Some(c);
            } else {
                if quote.is_none() && is_space(c) {
                    // The white space ending a word is consumed with it;
                    // only line counting cares, and bump() did that.
                    break;
                }
                room -= 1;
                if room == 0 {
                    break;
                }
                word.push(c);
            }
            match self.bump() {
                Some(n) => c = n,
                // fgetword gives nothing for an empty word cut by the end.
                None if word.is_empty() => return None,
                None => break,
            }
        }
        Some((word, line))
    }
}

/// Skip leading C white space (as `atoi`/`atof` and Radiance's
/// `isint`/`isflt` do; trailing white space is not allowed).
fn leading_space(i: &str) -> IResult<&str, &str> {
    take_while(|c: char| c.is_ascii() && is_space(c as u8)).parse(i)
}

fn sign(i: &str) -> IResult<&str, Option<char>> {
    opt(one_of("+-")).parse(i)
}

/// Integer syntax: optional sign, at least one digit, nothing else.
fn integer(i: &str) -> IResult<&str, &str> {
    let (i, _) = leading_space(i)?;
    all_consuming(recognize((sign, digit1))).parse(i)
}

/// Real syntax: optional sign, digits with an optional fraction (at least
/// one digit in all), optional exponent with at least one digit.
fn real(i: &str) -> IResult<&str, &str> {
    let (i, _) = leading_space(i)?;
    // `opt(digit1)`, not `digit0`: nom 8.0.0's digit0 loses its match
    // inside recognize() at the end of the input ("2.25" gave "2.").
    let mantissa = alt((
        recognize((digit1, opt((char('.'), opt(digit1))))),
        recognize((char('.'), digit1)),
    ));
    let exponent = (one_of("eE"), sign, digit1);
    all_consuming(recognize((sign, mantissa, opt(exponent)))).parse(i)
}

/// An argument count: `None` unless the word has integer syntax. The value
/// is what C's `atoi` gives on 64-bit Linux (`strtol` saturating, then cut
/// to 32 bits), so `4294967296` is 0 and `4000000000` is negative.
pub fn parse_int(word: &[u8]) -> Option<i32> {
    let s = std::str::from_utf8(word).ok()?;
    let (_, digits) = integer(s).ok()?;
    let (neg, body) = match digits.as_bytes().first() {
        Some(b'-') => (true, &digits[1..]),
        Some(b'+') => (false, &digits[1..]),
        _ => (false, digits),
    };
    let mut v: i64 = 0;
    for d in body.bytes() {
        let digit = i64::from(d - b'0');
        v = v.saturating_mul(10);
        v = if neg { v.saturating_sub(digit) } else { v.saturating_add(digit) };
    }
    Some(v as i32)
}

/// A real argument: `None` unless the word has real syntax; the value is
/// as `atof` converts it (overflow gives ±infinity).
pub fn parse_real(word: &[u8]) -> Option<f64> {
    if let Some(v) = plain_real(word) {
        return Some(v);
    }
    let s = std::str::from_utf8(word).ok()?;
    let (_, text) = real(s).ok()?;
    text.parse::<f64>().ok()
}

/// The common case of [`parse_real`] without the parser combinators: no
/// leading space, `[+-]digits[.digits][e[+-]digits]` (or `.digits…`); None
/// for anything else, which the full syntax then decides.
fn plain_real(w: &[u8]) -> Option<f64> {
    let mut i = usize::from(matches!(w.first(), Some(b'+' | b'-')));
    let digits = |i: &mut usize| {
        let start = *i;
        while w.get(*i).is_some_and(u8::is_ascii_digit) {
            *i += 1;
        }
        *i - start
    };
    let mut n = digits(&mut i);
    if w.get(i) == Some(&b'.') {
        i += 1;
        n += digits(&mut i);
    }
    if n == 0 {
        return None;
    }
    if matches!(w.get(i), Some(b'e' | b'E')) {
        i += 1;
        if matches!(w.get(i), Some(b'+' | b'-')) {
            i += 1;
        }
        if digits(&mut i) == 0 {
            return None;
        }
    }
    if i != w.len() {
        return None;
    }
    // Only ASCII digits, signs, '.' and 'e' were accepted above.
    std::str::from_utf8(w).ok()?.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(text: &str) -> Vec<String> {
        let mut c = Cursor::new(text.as_bytes());
        let mut out = Vec::new();
        while let Some((w, _)) = c.word() {
            out.push(String::from_utf8(w).unwrap());
        }
        out
    }

    #[test]
    fn quotes_anywhere_in_a_word() {
        assert_eq!(words("s\"x y\"z 'a\"b' \"\" q"), ["sx yz", "a\"b", "", "q"]);
        assert_eq!(words("  a\tb\n\x0bc\r"), ["a", "b", "c"]);
        assert_eq!(words("\"open to the end"), ["open to the end"]);
        assert_eq!(words("a \"\""), ["a"]);
        assert_eq!(words("a \""), ["a"]);
    }

    #[test]
    fn long_words_are_split_losing_one_byte() {
        let long = "a".repeat(600);
        let w = words(&long);
        assert_eq!(w.len(), 2);
        assert_eq!(w[0].len(), MAX_WORD);
        assert_eq!(w[1].len(), 600 - MAX_WORD - 1);
    }

    #[test]
    fn lines_are_counted_through_words_and_line_ends() {
        let mut c = Cursor::new(b"a\nb\r\nc\rd \"x\ny\" e");
        let lines: Vec<u32> = std::iter::from_fn(|| c.word().map(|(_, l)| l)).collect();
        assert_eq!(lines, [1, 2, 3, 4, 4, 5]);
    }

    #[test]
    fn command_lines_continue_after_backslash() {
        let mut c = Cursor::new(b"!echo a \\\r\nb\r\nrest");
        assert_eq!(c.command_line(), b"!echo a \\\nb");
        assert_eq!(c.line(), 3);
        let mut c = Cursor::new(b"!x\ry");
        assert_eq!(c.command_line(), b"!x");
        assert_eq!(c.peek(), Some(b'y'));
    }

    #[test]
    fn long_comments_leave_their_tail() {
        let text = format!("{}\nz", "x".repeat(MAX_LINE + 3));
        let mut c = Cursor::new(text.as_bytes());
        c.skip_comment();
        assert_eq!(c.word().unwrap().0, b"xxx");
        assert_eq!(c.word().unwrap(), (b"z".to_vec(), 2));
    }

    #[test]
    fn integer_syntax() {
        for (w, v) in [("0", 0), ("00", 0), ("+4", 4), ("-0", 0), (" 7", 7), ("\t3", 3)] {
            assert_eq!(parse_int(w.as_bytes()), Some(v), "{w}");
        }
        for w in ["", "4.0", "0x0", "4 ", "+", "-", "1e2", "+-1", "٣"] {
            assert_eq!(parse_int(w.as_bytes()), None, "{w}");
        }
        assert_eq!(parse_int(b"4294967296"), Some(0));
        assert!(parse_int(b"4000000000").unwrap() < 0);
        assert!(parse_int(b"2147483648").unwrap() < 0);
        assert_eq!(parse_int(b"99999999999999999999999"), Some(-1));
        assert_eq!(parse_int(b"2147483647"), Some(i32::MAX));
    }

    #[test]
    fn real_syntax() {
        for (w, v) in [
            ("1", 1.0), ("5.", 5.0), (".5", 0.5), ("+3", 3.0), (".5e+1", 5.0), ("1.e5", 1e5),
            ("+.5", 0.5), ("1E5", 1e5), ("00.5e-0", 0.5), (" 1", 1.0), ("-2.25", -2.25),
        ] {
            assert_eq!(parse_real(w.as_bytes()), Some(v), "{w}");
        }
        for w in ["1x", "1e", ".", "0x10", "inf", "nan", "1 ", ".e5", "1e+", "-", "+", "+-1", "1.5.", ""] {
            assert_eq!(parse_real(w.as_bytes()), None, "{w}");
        }
        assert_eq!(parse_real(b"1e999"), Some(f64::INFINITY));
    }
}
