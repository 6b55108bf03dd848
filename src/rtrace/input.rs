//! rtrace's ray input: six numbers per ray in ascii words, float32 or
//! float64 (`rtrace-rpict-cli.md` §3.1).

use std::io::{self, BufRead, Read};

use crate::options::args::{atof, is_float};
use crate::{Error, Vec3};

/// Input number format (`-f i?`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputFormat {
    Ascii,
    Float,
    Double,
}

/// What the next input record is.
#[derive(Clone, Debug, PartialEq)]
pub enum Input {
    /// A ray with its direction as given (not zero).
    Ray { origin: Vec3, direction: Vec3 },
    /// A zero direction: print a bogus record and flush.
    Flush,
    /// End of input (a short final record is dropped).
    End,
}

/// A buffered ray source that can tell how much it holds unread, so the
/// streamer knows when the next read would wait for the client.
pub trait RayInput: BufRead + Send {
    fn buffered(&self) -> usize;
}

impl<R: Read + Send> RayInput for io::BufReader<R> {
    fn buffered(&self) -> usize {
        self.buffer().len()
    }
}

impl<T: AsRef<[u8]> + Send> RayInput for io::Cursor<T> {
    fn buffered(&self) -> usize {
        let len = self.get_ref().as_ref().len() as u64;
        len.saturating_sub(self.position()) as usize
    }
}

impl<R: RayInput + ?Sized> RayInput for Box<R> {
    fn buffered(&self) -> usize {
        (**self).buffered()
    }
}

/// Longest ascii word (Radiance reads words into 32-byte buffers).
const MAX_WORD: usize = 31;

/// Reads rays from a byte stream.
pub struct RayReader<R> {
    inner: R,
    format: InputFormat,
    /// Current line (1-based) for error messages.
    line: usize,
    /// The word being read (reused between words).
    word: Vec<u8>,
}

impl<R: BufRead> RayReader<R> {
    pub fn new(inner: R, format: InputFormat) -> RayReader<R> {
        RayReader { inner, format, line: 1, word: Vec::with_capacity(MAX_WORD + 1) }
    }

    pub fn get_ref(&self) -> &R {
        &self.inner
    }

    /// The next record; a malformed ascii word is `bad input at line N: "word"`.
    pub fn next_input(&mut self) -> Result<Input, Error> {
        let mut v = [0.0f64; 6];
        for slot in v.iter_mut() {
            match self.next_value().map_err(|e| Error::io("read error on input", &e))? {
                Value::Number(x) => *slot = x,
                Value::End => return Ok(Input::End),
                Value::Bad(word, line) => {
                    return Err(Error::user(format!("bad input at line {line}: \"{word}\"")));
                }
            }
        }
        let origin = Vec3::new(v[0], v[1], v[2]);
        let direction = Vec3::new(v[3], v[4], v[5]);
        if direction.length() > 0.0 || direction.length().is_nan() {
            Ok(Input::Ray { origin, direction })
        } else {
            Ok(Input::Flush)
        }
    }

    fn next_value(&mut self) -> io::Result<Value> {
        match self.format {
            InputFormat::Ascii => {
                let Some(line) = self.read_word()? else { return Ok(Value::End) };
                let w = std::str::from_utf8(&self.word).unwrap_or("");
                Ok(if !w.is_empty() && is_float(w) {
                    Value::Number(atof(w))
                } else {
                    Value::Bad(String::from_utf8_lossy(&self.word).into_owned(), line)
                })
            }
            InputFormat::Float => {
                let mut b = [0u8; 4];
                Ok(if read_full(&mut self.inner, &mut b)? {
                    Value::Number(f32::from_ne_bytes(b) as f64)
                } else {
                    Value::End
                })
            }
            InputFormat::Double => {
                let mut b = [0u8; 8];
                Ok(if read_full(&mut self.inner, &mut b)? {
                    Value::Number(f64::from_ne_bytes(b))
                } else {
                    Value::End
                })
            }
        }
    }

    /// A word as Radiance's fgetword reads it: quotes group and are dropped,
    /// at most 31 characters (the character past the limit is lost).
    /// Returns the word and the line it started on.
    #[cfg(test)]
    fn next_word(&mut self) -> io::Result<Option<(String, usize)>> {
        let line = self.read_word()?;
        Ok(line.map(|l| (String::from_utf8_lossy(&self.word).into_owned(), l)))
    }

    /// Read the next word into `self.word`; the line it started on, or
    /// `None` at end of input. Scans the buffer in place (the hot path of
    /// reading millions of rays).
    fn read_word(&mut self) -> io::Result<Option<usize>> {
        let mut word = std::mem::take(&mut self.word);
        word.clear();
        let (mut line, mut word_line) = (self.line, self.line);
        let (mut started, mut finished) = (false, false);
        let mut quote = None;
        while !finished {
            let buf = self.inner.fill_buf()?;
            if buf.is_empty() {
                break;
            }
            let mut used = 0;
            for &b in buf {
                used += 1;
                let space = b.is_ascii_whitespace() || b == 0x0b;
                if !started {
                    if space {
                        line += (b == b'\n') as usize;
                        continue;
                    }
                    started = true;
                    word_line = line;
                }
                line += (b == b'\n') as usize;
                if Some(b) == quote {
                    quote = None;
                } else if quote.is_none() && (b == b'"' || b == b'\'') {
                    quote = Some(b);
                } else if (quote.is_none() && space) || word.len() >= MAX_WORD {
                    finished = true; // the terminating character is consumed (lost)
                    break;
                } else {
                    word.push(b);
                }
            }
            self.inner.consume(used);
        }
        self.line = line;
        let end = !finished && word.is_empty();
        self.word = word;
        Ok(if end { None } else { Some(word_line) })
    }
}

enum Value {
    Number(f64),
    End,
    Bad(String, usize),
}

/// Fill `buf` completely; `false` on end of input (a partial read is dropped).
fn read_full(r: &mut impl Read, buf: &mut [u8]) -> io::Result<bool> {
    let mut got = 0;
    while got < buf.len() {
        match r.read(&mut buf[got..]) {
            Ok(0) => return Ok(false),
            Ok(n) => got += n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all(text: &[u8], format: InputFormat) -> (Vec<Input>, Option<Error>) {
        let mut r = RayReader::new(text, format);
        let mut got = Vec::new();
        loop {
            match r.next_input() {
                Ok(Input::End) => return (got, None),
                Ok(i) => got.push(i),
                Err(e) => return (got, Some(e)),
            }
        }
    }

    #[test]
    fn ascii_rays_span_lines_and_quotes() {
        let (got, err) = all(b"1\n2 3\n0 0 -1 \"4\" '5' 6 0 0 0 7 8", InputFormat::Ascii);
        assert!(err.is_none());
        assert_eq!(
            got,
            vec![
                Input::Ray { origin: Vec3::new(1.0, 2.0, 3.0), direction: Vec3::new(0.0, 0.0, -1.0) },
                Input::Flush,
            ]
        );
    }

    #[test]
    fn bad_word_names_its_line() {
        let (got, err) = all(b"1 2 3 0 0 1\n4 5\n foo 1 1 1\n", InputFormat::Ascii);
        assert_eq!(got.len(), 1);
        assert_eq!(err.unwrap().message, "bad input at line 3: \"foo\"");
        let (_, err) = all(b"1 2 3 0 0 1e", InputFormat::Ascii);
        assert_eq!(err.unwrap().message, "bad input at line 1: \"1e\"");
    }

    #[test]
    fn long_words_are_split() {
        let mut r = RayReader::new(&b"12345678901234567890123456789012345"[..], InputFormat::Ascii);
        assert_eq!(r.next_word().unwrap().unwrap().0, "1234567890123456789012345678901");
        assert_eq!(r.next_word().unwrap().unwrap().0, "345");
    }

    #[test]
    fn binary_records() {
        let mut bytes = Vec::new();
        for v in [1.0f32, 2.0, 3.0, 0.0, 0.0, 1.0, 9.0] {
            bytes.extend_from_slice(&v.to_ne_bytes());
        }
        let (got, err) = all(&bytes, InputFormat::Float);
        assert!(err.is_none());
        assert_eq!(got.len(), 1);
        let mut bytes = Vec::new();
        for v in [0.5f64, 0.0, 0.0, 0.0, 0.0, 0.0] {
            bytes.extend_from_slice(&v.to_ne_bytes());
        }
        assert_eq!(all(&bytes, InputFormat::Double).0, vec![Input::Flush]);
    }
}
