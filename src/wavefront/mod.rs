//! Wavefront `.OBJ` text as Radiance's converters read it (obj2mesh's
//! wfconv.c and obj2rad.c share the rules): statements are lines (a
//! backslash before the newline continues one), words are separated by
//! white space and backslashes, a line longer than the reading buffer is cut
//! into several statements, and only so many words count per statement.
//!
//! The reader works on the bytes of the whole input and never allocates per
//! word: a statement is a list of byte ranges into one reused line buffer.

use crate::scene::words::is_space;

/// How a converter reads statements.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    /// Size of the line buffer; a line gets at most `bufsize - 1` bytes.
    pub bufsize: usize,
    /// Words past `maxarg - 1` in one statement are dropped.
    pub maxarg: usize,
    /// obj2rad turns quote characters in words into `^`.
    pub caret_quotes: bool,
}

/// obj2mesh's reading limits (wfconv.c).
pub const OBJ2MESH_LIMITS: Limits = Limits { bufsize: 512 * 16, maxarg: 512, caret_quotes: false };
/// obj2rad's reading limits.
pub const OBJ2RAD_LIMITS: Limits = Limits { bufsize: 8192 * 32, maxarg: 8192, caret_quotes: true };

/// Bytes skipped between words: C white space and backslashes.
static SKIP: [bool; 256] = {
    let mut t = [false; 256];
    let mut i = 0;
    while i < 256 {
        let c = i as u8;
        t[i] = matches!(c, b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r' | b'\\');
        i += 1;
    }
    t
};

/// Bytes that end a word: C white space and NUL.
static ENDS_WORD: [bool; 256] = {
    let mut t = [false; 256];
    let mut i = 0;
    while i < 256 {
        let c = i as u8;
        t[i] = matches!(c, b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r' | 0);
        i += 1;
    }
    t
};

/// Statements of an OBJ text, one at a time.
pub struct Statements<'a> {
    data: &'a [u8],
    pos: usize,
    /// No line is begun at or after this position (the end of a chunk).
    limit: usize,
    limits: Limits,
    line: Vec<u8>,
    words: Vec<(usize, usize)>,
    /// Lines read so far (the number of the current statement's last line).
    pub lineno: usize,
    /// Set when the current statement had more words than the limit.
    pub truncated: bool,
}

impl<'a> Statements<'a> {
    pub fn new(data: &'a [u8], limits: Limits) -> Statements<'a> {
        Statements::span(data, 0, data.len(), limits)
    }

    /// Statements whose first line begins in `start..limit` (counting
    /// lines from 0 at `start`); a statement begun there is read to its
    /// end even past `limit`.
    pub fn span(data: &'a [u8], start: usize, limit: usize, limits: Limits) -> Statements<'a> {
        Statements { data, pos: start, limit, limits, line: Vec::new(), words: Vec::new(), lineno: 0, truncated: false }
    }

    /// Where the next line would begin.
    pub fn pos(&self) -> usize {
        self.pos
    }

    /// Read one physical line as `fgetline` does: `\r\n` and a lone `\r`
    /// are newlines, a newline after a backslash is kept in the line, at
    /// most `bufsize - 1` bytes (the ending newline counts). False at end
    /// of input.
    fn read_line(&mut self) -> bool {
        self.line.clear();
        if self.pos >= self.limit {
            return false;
        }
        let room = self.limits.bufsize.saturating_sub(1);
        // Fast path: a plain line ending in a newline within the room.
        let chunk = &self.data[self.pos..self.data.len().min(self.pos + room)];
        if let Some(k) = chunk.iter().position(|&c| c == b'\n' || c == b'\r') {
            if chunk[k] == b'\n' && (k == 0 || chunk[k - 1] != b'\\') {
                self.line.extend_from_slice(&chunk[..k]);
                self.pos += k + 1;
                return true;
            }
        }
        let mut room = room;
        let mut hit_eof = false;
        while room > 0 {
            room -= 1;
            let Some(&b) = self.data.get(self.pos) else {
                hit_eof = true;
                break;
            };
            self.pos += 1;
            let mut c = b;
            if c == b'\r' {
                if self.data.get(self.pos) == Some(&b'\n') {
                    self.pos += 1;
                }
                c = b'\n';
            }
            if c == b'\n' && self.line.last() != Some(&b'\\') {
                break;
            }
            self.line.push(c);
        }
        !(self.line.is_empty() && hit_eof)
    }

    /// Advance to the next statement with at least one word; false at the
    /// end of the input.
    pub fn next_statement(&mut self) -> bool {
        loop {
            if !self.read_line() {
                return false;
            }
            self.words.clear();
            self.truncated = false;
            let line = &mut self.line;
            let n = line.len();
            let mut p = 0;
            loop {
                while p < n && SKIP[line[p] as usize] {
                    if line[p] == b'\n' {
                        self.lineno += 1;
                    }
                    p += 1;
                }
                if p >= n || line[p] == 0 {
                    break;
                }
                if self.words.len() >= self.limits.maxarg - 1 {
                    self.truncated = true;
                    break;
                }
                let start = p;
                if self.limits.caret_quotes {
                    while p < n && !ENDS_WORD[line[p] as usize] {
                        if line[p] == b'"' || line[p] == b'\'' {
                            line[p] = b'^';
                        }
                        p += 1;
                    }
                } else {
                    while p < n && !ENDS_WORD[line[p] as usize] {
                        p += 1;
                    }
                }
                self.words.push((start, p));
            }
            self.lineno += 1;
            if !self.words.is_empty() {
                return true;
            }
        }
    }

    /// Number of words in the current statement.
    pub fn len(&self) -> usize {
        self.words.len()
    }

    pub fn is_empty(&self) -> bool {
        self.words.is_empty()
    }

    /// Word `i` of the current statement (empty past the end).
    pub fn word(&self, i: usize) -> &[u8] {
        self.words.get(i).map_or(&[][..], |&(a, b)| &self.line[a..b])
    }
}

/// C `atoi` as glibc has it: blanks, sign, digits, the value clamped to a
/// 64-bit long and then cut to an int.
pub fn c_atoi(s: &[u8]) -> i32 {
    let mut p = s.iter().take_while(|&&c| is_space(c)).count();
    let neg = s.get(p) == Some(&b'-');
    if matches!(s.get(p), Some(b'-' | b'+')) {
        p += 1;
    }
    let mut v: i64 = 0;
    let mut overflow = false;
    while let Some(&d) = s.get(p).filter(|d| d.is_ascii_digit()) {
        let digit = (d - b'0') as i64;
        match v.checked_mul(10).and_then(|x| if neg { x.checked_sub(digit) } else { x.checked_add(digit) }) {
            Some(x) => v = x,
            None => overflow = true,
        }
        p += 1;
    }
    if overflow {
        v = if neg { i64::MIN } else { i64::MAX };
    }
    v as i32
}

/// Radiance's `fskip` on a word: where the number ends, or `None`.
fn float_end(s: &[u8]) -> Option<usize> {
    let at = |p: usize| s.get(p).copied().unwrap_or(0);
    let mut p = s.iter().take_while(|&&c| is_space(c)).count();
    if matches!(at(p), b'-' | b'+') {
        p += 1;
    }
    let mut start = p;
    let mut q = p;
    while at(q).is_ascii_digit() {
        q += 1;
    }
    if at(q) == b'.' {
        q += 1;
        start += 1;
        while at(q).is_ascii_digit() {
            q += 1;
        }
    }
    if q == start {
        return None;
    }
    if matches!(at(q), b'e' | b'E') {
        q += 1;
        if is_space(at(q)) {
            return None;
        }
        if matches!(at(q), b'-' | b'+') {
            q += 1;
        }
        if !at(q).is_ascii_digit() {
            return None;
        }
        while at(q).is_ascii_digit() {
            q += 1;
        }
    }
    Some(q)
}

/// A word that `badarg`'s `f` accepts: a decimal number and nothing after.
pub fn is_float(w: &[u8]) -> bool {
    float_end(w).is_some_and(|e| e == w.len() || matches!(w[e], b' ' | b'\t' | b'\r' | b'\n'))
}

/// Exact powers of ten as doubles.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18,
    1e19, 1e20, 1e21, 1e22,
];

/// The value of a word `is_float` accepts, `None` if it is no such word.
/// Plain decimals of up to 15 digits and small exponents are converted
/// directly (exactly, as one correctly rounded operation on exact
/// operands); others go through the full decimal conversion.
pub fn parse_float(w: &[u8]) -> Option<f64> {
    let mut p = 0;
    let neg = w.first() == Some(&b'-');
    if matches!(w.first(), Some(b'-' | b'+')) {
        p = 1;
    }
    let mut mant: u64 = 0;
    let mut ndigits = 0usize;
    let mut frac = 0i32;
    while let Some(&d) = w.get(p).filter(|d| d.is_ascii_digit()) {
        mant = mant.wrapping_mul(10).wrapping_add((d - b'0') as u64);
        ndigits += 1;
        p += 1;
    }
    if w.get(p) == Some(&b'.') {
        p += 1;
        while let Some(&d) = w.get(p).filter(|d| d.is_ascii_digit()) {
            mant = mant.wrapping_mul(10).wrapping_add((d - b'0') as u64);
            ndigits += 1;
            frac += 1;
            p += 1;
        }
    }
    if p == w.len() && ndigits > 0 && ndigits <= 15 && frac <= 22 {
        let v = mant as f64 / POW10[frac as usize];
        return Some(if neg { -v } else { v });
    }
    if !is_float(w) {
        return None;
    }
    Some(float_value(w))
}

/// The value of a word `is_float` accepts (C `atof`).
pub fn float_value(w: &[u8]) -> f64 {
    let end = float_end(w).unwrap_or(0);
    let text = std::str::from_utf8(&w[..end]).unwrap_or("").trim_start_matches(|c: char| c.is_ascii_whitespace());
    match text.parse::<f64>() {
        Ok(v) => v,
        Err(_) => crate::io::cformat::c_strtod(w).0,
    }
}

/// `badarg(ac, av, "ff…")` and `atof` for `N` floats in words `1..=N` of
/// a statement: `None` if one is missing or malformed.
pub fn floats<const N: usize>(st: &Statements) -> Option<[f64; N]> {
    if st.len() <= N {
        return None;
    }
    let mut out = [0.0; N];
    for (i, o) in out.iter_mut().enumerate() {
        *o = parse_float(st.word(i + 1))?;
    }
    Some(out)
}

/// A face corner's vertex, texture and normal indices (0-based; texture
/// and normal `None` when absent).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Corner {
    pub v: u32,
    pub vt: Option<u32>,
    pub vn: Option<u32>,
}

/// Resolve one OBJ index (1-based, or negative counting back from the end)
/// against a list of `n` items: `Err` when out of range, `Ok(None)` for 0.
fn resolve(i: i32, n: usize) -> Result<Option<u32>, ()> {
    match i {
        0 => Ok(None),
        i if i > 0 => {
            if i as usize > n {
                Err(())
            } else {
                Ok(Some(i as u32 - 1))
            }
        }
        i => {
            let k = n as i64 + i as i64;
            if k < 0 { Err(()) } else { Ok(Some(k as u32)) }
        }
    }
}

/// `cvtndx`: a corner word `v`, `v/vt`, `v/vt/vn` or `v//vn` against the
/// list sizes; `None` when an index is out of range (or the vertex is 0).
pub fn corner(word: &[u8], nv: usize, nvt: usize, nvn: usize) -> Option<Corner> {
    resolve_corner(corner_numbers(word), nv, nvt, nvn)
}

/// The vertex, texture and normal numbers of a corner word as written
/// (`atoi` of each part; 0 for a missing part).
pub fn corner_numbers(word: &[u8]) -> [i32; 3] {
    let after_slash = |s: &[u8]| -> usize {
        match s.iter().position(|&c| c == b'/') {
            Some(k) => k + 1,
            None => s.len(),
        }
    };
    let rest = &word[after_slash(word)..];
    let rest2 = &rest[after_slash(rest)..];
    [c_atoi(word), c_atoi(rest), c_atoi(rest2)]
}

/// [`corner`] on the numbers [`corner_numbers`] gives.
pub fn resolve_corner(n: [i32; 3], nv: usize, nvt: usize, nvn: usize) -> Option<Corner> {
    let v = resolve(n[0], nv).ok()??;
    let vt = resolve(n[1], nvt).ok()?;
    let vn = resolve(n[2], nvn).ok()?;
    Some(Corner { v, vt, vn })
}

/// The vertex, normal and texture lists read so far.
#[derive(Clone, Debug, Default)]
pub struct Vertices {
    pub v: Vec<[f64; 3]>,
    pub vn: Vec<[f64; 3]>,
    pub vt: Vec<[f64; 2]>,
}

impl Vertices {
    pub fn corner(&self, word: &[u8]) -> Option<Corner> {
        corner(word, self.v.len(), self.vt.len(), self.vn.len())
    }

    pub fn pos(&self, c: Corner) -> crate::Vec3 {
        crate::Vec3::from_array(self.v[c.v as usize])
    }
}

/// How a triangle's given normals sit against its own (`flat_tri`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flatness {
    /// The normals agree with the face: no smoothing needed.
    Flat,
    /// They differ: smooth with them.
    Bent,
    /// All point the other way, but agree: reverse the triangle.
    ReversedFlat,
    /// All point the other way and differ: reverse and smooth.
    ReversedBent,
    /// The triangle has no area.
    Degenerate,
}

/// Cosine of the angle below which a normal counts as bent.
const COSTOL: f64 = 0.999995;

/// Radiance's `normalize` (scale to unit length, with the first-order
/// shortcut near 1; gives the old length, 0 for the zero vector) computed
/// as the Radiance 6.0 binaries we compare with compute it: their build
/// (GCC 8 with reassociation) sums the squares as x² + (z² + y²), which
/// differs from the source's order in the last bit now and then (seen in
/// obj2rad's Phong coefficients).
pub fn normalize_as_built(v: &mut crate::Vec3) -> f64 {
    let d = v.x * v.x + (v.z * v.z + v.y * v.y);
    if d == 0.0 {
        return 0.0;
    }
    let (len, f) = if d <= 1.0 + crate::FTINY && d >= 1.0 - crate::FTINY {
        let len = (d + 1.0) * 0.5;
        (len, 2.0 - len)
    } else {
        let len = d.sqrt();
        (len, 1.0 / len)
    };
    *v *= f;
    len
}

/// Compare the unit normals `n` at the corners `v` with the face normal
/// (`flat_tri`; the second and third dot products in the reference
/// build's order, (z + x) + y).
pub fn flat_tri(v: [crate::Vec3; 3], n: [crate::Vec3; 3]) -> Flatness {
    use crate::oconv::overlap::{cross, dot};
    let mut vn = cross(v[1] - v[0], v[2] - v[1]);
    if normalize_as_built(&mut vn) == 0.0 {
        return Flatness::Degenerate;
    }
    let dot_zxy = |a: crate::Vec3| (a.z * vn.z + a.x * vn.x) + a.y * vn.y;
    let d = [dot(vn, n[0]), dot_zxy(n[1]), dot_zxy(n[2])];
    if d.iter().all(|&x| x < 0.0) {
        if d.iter().any(|&x| x > -COSTOL) {
            return Flatness::ReversedBent;
        }
        return Flatness::ReversedFlat;
    }
    if d.iter().any(|&x| x < COSTOL) {
        return Flatness::Bent;
    }
    Flatness::Flat
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stmts(text: &str, limits: Limits) -> Vec<(usize, Vec<String>)> {
        let mut st = Statements::new(text.as_bytes(), limits);
        let mut out = Vec::new();
        while st.next_statement() {
            let words = (0..st.len()).map(|i| String::from_utf8_lossy(st.word(i)).into_owned()).collect();
            out.push((st.lineno, words));
        }
        out
    }

    #[test]
    fn lines_continue_after_backslash_and_count() {
        let s = stmts("v 1 2 \\\n 3\n\n# c\r\nf 1\\2 3\r", OBJ2MESH_LIMITS);
        assert_eq!(s[0], (2, vec!["v".into(), "1".into(), "2".into(), "3".into()]));
        assert_eq!(s[1], (4, vec!["#".into(), "c".into()]));
        assert_eq!(s[2], (5, vec!["f".into(), "1\\2".into(), "3".into()]));
        assert_eq!(s.len(), 3);
    }

    #[test]
    fn long_lines_split_and_words_are_limited() {
        let lim = Limits { bufsize: 8, maxarg: 3, caret_quotes: true };
        let s = stmts("abc def ghi\na 'b' c d\n", lim);
        assert_eq!(s[0].1, vec!["abc", "def"]);
        assert_eq!(s[1].1, vec!["ghi"]);
        assert_eq!(s[2].1, vec!["a", "^b^"]);
    }

    #[test]
    fn atoi_and_floats_as_c() {
        assert_eq!(c_atoi(b"12/3"), 12);
        assert_eq!(c_atoi(b"-4"), -4);
        assert_eq!(c_atoi(b"x"), 0);
        assert_eq!(c_atoi(b"99999999999999999999"), -1);
        assert_eq!(c_atoi(b"-99999999999999999999"), 0);
        assert_eq!(c_atoi(b"4294967297"), 1);
        for ok in ["1", "-1.5", "5.", ".5", "1e5", "1.e-3", "+2E+2"] {
            assert!(is_float(ok.as_bytes()), "{ok}");
        }
        for bad in [".", "1e", "e5", "nan", "inf", "0x10", "1.0abc", "", "-"] {
            assert!(!is_float(bad.as_bytes()), "{bad}");
        }
        assert_eq!(float_value(b"1.e-3"), 1e-3);
        assert_eq!(float_value(b"5."), 5.0);
        for w in ["0.1", "-3.197597", "123456789012345", "1234567890123456789", ".000000000000000000001", "5.", "1e5", "-0"] {
            assert_eq!(parse_float(w.as_bytes()).map(f64::to_bits), Some(float_value(w.as_bytes()).to_bits()), "{w}");
        }
        assert_eq!(parse_float(b"1.0abc"), None);
        assert_eq!(parse_float(b"-"), None);
    }

    #[test]
    fn corners_resolve_like_cvtndx() {
        assert_eq!(corner(b"2", 3, 0, 0), Some(Corner { v: 1, vt: None, vn: None }));
        assert_eq!(corner(b"-1/2/-2", 3, 2, 2), Some(Corner { v: 2, vt: Some(1), vn: Some(0) }));
        assert_eq!(corner(b"1//2", 3, 0, 2), Some(Corner { v: 0, vt: None, vn: Some(1) }));
        assert_eq!(corner(b"4", 3, 0, 0), None);
        assert_eq!(corner(b"0", 3, 0, 0), None);
        assert_eq!(corner(b"-4", 3, 0, 0), None);
        assert_eq!(corner(b"1/3", 3, 2, 0), None);
    }
}
