//! Radiance's portable binary primitives (portio.c; octree-file.md §1.1):
//! big-endian integers of any width 1..8, 5-byte reals, NUL-ended strings.
//!
//! Writing appends to a byte vector; reading walks a byte slice and answers
//! `None` at end of data, so callers turn that into their own
//! "truncated ..." error naming the file.

/// The mantissa scale of a portable real: 2^31 − 1.
const REAL_SCALE: f64 = 2147483647.0;

/// Append the low `n` bytes of `v`, most significant first.
pub fn put_int(out: &mut Vec<u8>, v: i64, n: usize) {
    for i in (0..n).rev() {
        out.push((v >> (8 * i)) as u8);
    }
}

/// Append `s` and its terminating NUL.
pub fn put_str(out: &mut Vec<u8>, s: &str) {
    out.extend_from_slice(s.as_bytes());
    out.push(0);
}

/// Split `f` as C `frexp`: `f = fr · 2^e` with `|fr|` in [0.5, 1).
pub fn frexp(f: f64) -> (f64, i32) {
    if f == 0.0 || !f.is_finite() {
        return (f, 0);
    }
    let bits = f.to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i32;
    if exp == 0 {
        // Subnormal: scale into the normal range first.
        let (fr, e) = frexp(f * 2f64.powi(64));
        return (fr, e - 64);
    }
    let e = exp - 1022;
    let fr = f64::from_bits((bits & !(0x7ffu64 << 52)) | (1022u64 << 52));
    (fr, e)
}

/// C `ldexp`: `f · 2^e`, exact while the result is representable.
pub fn ldexp(f: f64, e: i32) -> f64 {
    // Apply the power in steps that stay inside the normal range.
    let mut r = f;
    let mut e = e;
    while e > 1000 {
        r *= power_of_two(1000);
        e -= 1000;
    }
    while e < -1000 {
        r *= power_of_two(-1000);
        e += 1000;
    }
    r * power_of_two(e)
}

/// 2^e for e in the normal range (−1022..=1023), from its bits.
#[inline]
fn power_of_two(e: i32) -> f64 {
    debug_assert!((-1022..=1023).contains(&e));
    f64::from_bits(((e + 1023) as u64) << 52)
}

/// Append a 5-byte portable real (mantissa int(4), exponent int(1)).
pub fn put_real(out: &mut Vec<u8>, f: f64) {
    let (fr, mut e) = frexp(f);
    let mut m = (fr * REAL_SCALE) as i64;
    if e > 127 {
        m = if m > 0 { 2147483647 } else { -2147483647 };
        e = 127;
    } else if e < -128 {
        m = 0;
        e = 0;
    }
    put_int(out, m, 4);
    put_int(out, e as i64, 1);
}

/// Decode the mantissa/exponent pair of a portable real.
pub fn decode_real(m: i64, e: i64) -> f64 {
    if m == 0 {
        return 0.0;
    }
    let adj = if m < 0 { -0.5 } else { 0.5 };
    ldexp((m as f64 + adj) / REAL_SCALE, e as i32)
}

/// A big-endian integer, sign-extended from its first byte.
#[inline]
pub fn signed_int(bytes: &[u8]) -> i64 {
    let mut r: i64 = if bytes.first().is_some_and(|b| b & 0x80 != 0) { -1 } else { 0 };
    for &b in bytes {
        r = (r << 8) | b as i64;
    }
    r
}

/// A read position in a byte slice holding portable data.
pub struct ByteReader<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> ByteReader<'a> {
    pub fn new(data: &'a [u8]) -> ByteReader<'a> {
        ByteReader { data, pos: 0 }
    }

    /// Bytes consumed so far.
    pub fn position(&self) -> usize {
        self.pos
    }

    /// The next byte, or `None` at end of data.
    pub fn byte(&mut self) -> Option<u8> {
        let b = *self.data.get(self.pos)?;
        self.pos += 1;
        Some(b)
    }

    /// An `n`-byte big-endian integer, sign-extended from its first byte.
    pub fn int(&mut self, n: usize) -> Option<i64> {
        self.bytes(n).map(signed_int)
    }

    /// The next `n` bytes, or `None` if the data ends first.
    pub fn bytes(&mut self, n: usize) -> Option<&'a [u8]> {
        let bytes = self.data.get(self.pos..self.pos.checked_add(n)?)?;
        self.pos += n;
        Some(bytes)
    }

    /// A 5-byte portable real.
    pub fn real(&mut self) -> Option<f64> {
        let m = self.int(4)?;
        let e = self.int(1)?;
        Some(decode_real(m, e))
    }

    /// A NUL-terminated string (without its NUL); `None` if the data ends first.
    pub fn string(&mut self) -> Option<&'a [u8]> {
        let rest = self.data.get(self.pos..)?;
        let end = rest.iter().position(|&b| b == 0)?;
        self.pos += end + 1;
        Some(&rest[..end])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn real_bytes(f: f64) -> Vec<u8> {
        let mut v = Vec::new();
        put_real(&mut v, f);
        v
    }

    #[test]
    fn reals_match_the_spec_vectors() {
        assert_eq!(real_bytes(0.8), [0x66, 0x66, 0x66, 0x65, 0x00]);
        assert_eq!(real_bytes(1.0), [0x3f, 0xff, 0xff, 0xff, 0x01]);
        assert_eq!(real_bytes(0.1), [0x66, 0x66, 0x66, 0x65, 0xfd]);
        assert_eq!(real_bytes(0.0), [0, 0, 0, 0, 0]);
        let b = real_bytes(-3.25);
        let mut r = ByteReader::new(&b);
        assert_eq!(r.int(4), Some(-1744830463));
        let mut r = ByteReader::new(&b);
        let back = r.real().unwrap();
        assert!((back + 3.2500000006).abs() < 1e-9, "{back}");
        let mut r = ByteReader::new(&[0x66, 0x66, 0x66, 0x65, 0x00]);
        assert!((r.real().unwrap() - 0.79999999995).abs() < 1e-11);
    }

    #[test]
    fn huge_and_tiny_reals_clamp() {
        assert_eq!(real_bytes(1e300), [0x7f, 0xff, 0xff, 0xff, 0x7f]);
        assert_eq!(real_bytes(-1e300), [0x80, 0x00, 0x00, 0x01, 0x7f]);
        assert_eq!(real_bytes(1e-300), [0, 0, 0, 0, 0]);
    }

    #[test]
    fn ints_sign_extend_and_truncate() {
        let mut v = Vec::new();
        put_int(&mut v, 287, 2);
        put_int(&mut v, -1, 1);
        put_int(&mut v, 0x8000, 2);
        assert_eq!(v, [0x01, 0x1f, 0xff, 0x80, 0x00]);
        let mut r = ByteReader::new(&v);
        assert_eq!(r.int(2), Some(287));
        assert_eq!(r.int(1), Some(-1));
        assert_eq!(r.int(2), Some(-32768));
        assert_eq!(r.int(1), None);
    }

    #[test]
    fn strings_need_their_nul() {
        let mut v = Vec::new();
        put_str(&mut v, "scene.rad");
        put_str(&mut v, "");
        let mut r = ByteReader::new(&v);
        assert_eq!(r.string(), Some(&b"scene.rad"[..]));
        assert_eq!(r.string(), Some(&b""[..]));
        assert_eq!(r.string(), None);
        assert_eq!(ByteReader::new(b"abc").string(), None);
    }

    #[test]
    fn frexp_matches_c() {
        assert_eq!(frexp(1.0), (0.5, 1));
        assert_eq!(frexp(-3.25), (-0.8125, 2));
        assert_eq!(frexp(0.1).1, -3);
        let (fr, e) = frexp(5e-320);
        assert!((0.5..1.0).contains(&fr));
        assert_eq!(ldexp(fr, e), 5e-320);
    }

    #[test]
    fn powers_of_two_from_bits_are_powi_s() {
        for e in -1022..=1023 {
            assert_eq!(power_of_two(e), 2f64.powi(e), "2^{e}");
        }
    }
}
