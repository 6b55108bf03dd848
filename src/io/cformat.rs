//! C `printf("%.Pg")` for doubles, which Rust's formatter lacks: Radiance
//! writes octree cube bounds with `%.12g` (octree-file.md §2.3).

/// Format `v` exactly as C `printf("%.{prec}g", v)` does.
pub fn format_g(v: f64, prec: usize) -> String {
    let mut out = Vec::with_capacity(24);
    push_g(&mut out, v, 0, prec);
    String::from_utf8(out).unwrap_or_default()
}

/// C `printf("%{width}.{prec}g", v)`: right-justified in `width` columns.
pub fn format_gw(v: f64, width: usize, prec: usize) -> String {
    let mut out = Vec::with_capacity(width.max(24));
    push_g(&mut out, v, width, prec);
    String::from_utf8(out).unwrap_or_default()
}

/// Append C `printf("%{width}.{prec}g", v)` to `out` (no allocation for
/// precisions up to 40).
pub fn push_g(out: &mut Vec<u8>, v: f64, width: usize, prec: usize) {
    use std::io::Write;
    let p = prec.max(1);
    let mut res = [0u8; 400];
    let mut n = 0;
    let mut put = |bytes: &[u8], n: &mut usize| {
        let k = bytes.len().min(res.len() - *n);
        res[*n..*n + k].copy_from_slice(&bytes[..k]);
        *n += k;
    };
    if v.is_nan() {
        put(if v.is_sign_negative() { b"-nan" } else { b"nan" }, &mut n);
    } else if v.is_infinite() {
        put(if v < 0.0 { b"-inf" } else { b"inf" }, &mut n);
    } else if v == 0.0 {
        put(if v.is_sign_negative() { b"-0" } else { b"0" }, &mut n);
    } else if p > 40 {
        put(format_g_slow(v, p).as_bytes(), &mut n);
    } else {
        // The exponent after rounding to p significant digits decides the
        // style; both styles show those same p digits.
        let mut sci = [0u8; 64];
        let len = {
            let mut c = std::io::Cursor::new(&mut sci[..]);
            let _ = write!(c, "{:.*e}", p - 1, v);
            c.position() as usize
        };
        let sci = &sci[..len];
        let e = sci.iter().position(|&c| c == b'e').unwrap_or(len);
        let x: i64 = std::str::from_utf8(&sci[(e + 1).min(len)..]).ok().and_then(|t| t.parse().ok()).unwrap_or(0);
        let neg = sci.first() == Some(&b'-');
        let mant = &sci[usize::from(neg)..e];
        let mut digits = [0u8; 48];
        let mut nd = 0;
        for &c in mant.iter().filter(|&&c| c != b'.') {
            digits[nd] = c;
            nd += 1;
        }
        // Significant digits left once trailing zeros go.
        let mut keep = nd;
        while keep > 1 && digits[keep - 1] == b'0' {
            keep -= 1;
        }
        if neg {
            put(b"-", &mut n);
        }
        if x < -4 || x >= p as i64 {
            put(&digits[..1], &mut n);
            if keep > 1 {
                put(b".", &mut n);
                put(&digits[1..keep], &mut n);
            }
            put(if x < 0 { b"e-" } else { b"e+" }, &mut n);
            let ax = x.unsigned_abs();
            if ax < 10 {
                put(b"0", &mut n);
            }
            put(ax.to_string().as_bytes(), &mut n);
        } else if x >= 0 {
            let k = x as usize + 1;
            put(&digits[..k], &mut n);
            if keep > k {
                put(b".", &mut n);
                put(&digits[k..keep], &mut n);
            }
        } else {
            put(b"0.", &mut n);
            for _ in 0..(-x - 1) {
                put(b"0", &mut n);
            }
            put(&digits[..keep], &mut n);
        }
    }
    for _ in n..width {
        out.push(b' ');
    }
    out.extend_from_slice(&res[..n]);
}

/// `%.{p}g` for precisions too long for [`push_g`]'s buffers.
fn format_g_slow(v: f64, p: usize) -> String {
    let sci = format!("{:.*e}", p - 1, v);
    let (mant, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
    let x: i64 = exp.parse().unwrap_or(0);
    if x < -4 || x >= p as i64 {
        let mant = strip_zeros(mant);
        let sign = if x < 0 { '-' } else { '+' };
        format!("{mant}e{sign}{:02}", x.abs())
    } else {
        let decimals = (p as i64 - 1 - x) as usize;
        strip_zeros(&format!("{:.*}", decimals, v)).to_string()
    }
}

/// C `printf("%.{prec}e", v)`.
pub fn format_e(v: f64, prec: usize) -> String {
    crate::options::defaults::c_exp(v, prec)
}

/// C `printf("%.{prec}f", v)` (Rust rounds the exact binary value as
/// glibc does, ties to even).
pub fn format_f(v: f64, prec: usize) -> String {
    if v.is_nan() {
        return if v.is_sign_negative() { "-nan".into() } else { "nan".into() };
    }
    if v.is_infinite() {
        return if v < 0.0 { "-inf".into() } else { "inf".into() };
    }
    format!("{v:.prec$}")
}

/// `%g` drops trailing zeros of the fraction, and the point if nothing is left.
fn strip_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// C `atoi`: blanks, sign, digits; anything else ends the number.
pub fn c_atoi(s: &str) -> i64 {
    let t = s.trim_start_matches(crate::io::header::is_c_space);
    let (neg, digits) = match t.as_bytes().first() {
        Some(b'-') => (true, &t[1..]),
        Some(b'+') => (false, &t[1..]),
        _ => (false, t),
    };
    let n = digits
        .bytes()
        .take_while(u8::is_ascii_digit)
        .fold(0i64, |a, d| a.saturating_mul(10).saturating_add((d - b'0') as i64));
    if neg { -n } else { n }
}

/// C `strtod` on the start of `b`: blanks, then the longest prefix that is
/// a decimal number, a hexadecimal one (`0x1.8p3`), `inf`/`infinity` or
/// `nan`/`nan(chars)` (any case, with a sign). Gives the value and the
/// number of bytes used, (0, 0) when there is no number.
pub fn c_strtod(b: &[u8]) -> (f64, usize) {
    let at = |p: usize| b.get(p).copied().unwrap_or(0);
    let mut p = b.iter().take_while(|&&c| crate::io::header::is_c_space(c as char)).count();
    let negative = at(p) == b'-';
    if matches!(at(p), b'+' | b'-') {
        p += 1;
    }
    let signed = |v: f64| if negative { -v } else { v };
    let word = |p: usize, w: &str| b.len() >= p + w.len() && b[p..p + w.len()].eq_ignore_ascii_case(w.as_bytes());
    if word(p, "inf") {
        let used = if word(p, "infinity") { p + 8 } else { p + 3 };
        return (signed(f64::INFINITY), used);
    }
    if word(p, "nan") {
        let mut used = p + 3;
        if at(used) == b'(' {
            let inner = b[used + 1..].iter().take_while(|c| c.is_ascii_alphanumeric() || **c == b'_').count();
            if at(used + 1 + inner) == b')' {
                used += inner + 2;
            }
        }
        return (signed(f64::NAN), used);
    }
    if at(p) == b'0' && matches!(at(p + 1), b'x' | b'X') {
        if let Some((v, used)) = hex_float(b, p + 2) {
            return (signed(v), used);
        }
        return (signed(0.0), p + 1); // "0x" without digits is the number 0
    }
    let digits = |mut q: usize| {
        while at(q).is_ascii_digit() {
            q += 1;
        }
        q
    };
    let start = p;
    let int_end = digits(p);
    let mut end = int_end;
    if at(end) == b'.' {
        end = digits(end + 1);
    }
    if end - start == 0 || (end - start == 1 && at(start) == b'.') {
        return (0.0, 0);
    }
    if matches!(at(end), b'e' | b'E') {
        let q = end + 1 + usize::from(matches!(at(end + 1), b'+' | b'-'));
        let qe = digits(q);
        if qe > q {
            end = qe;
        }
    }
    let text = std::str::from_utf8(&b[start..end]).unwrap_or("0");
    (signed(text.parse().unwrap_or(0.0)), end)
}

/// The hexadecimal digits (with a point and a binary exponent `p±n`) from
/// `p` on, rounded to the nearest double; `None` without a digit.
fn hex_float(b: &[u8], mut p: usize) -> Option<(f64, usize)> {
    let at = |p: usize| b.get(p).copied().unwrap_or(0);
    // The first 15 significant digits (60 bits) are kept; later ones only
    // shift the exponent and mark the value inexact, for correct rounding.
    let (mut mant, mut exp, mut sticky, mut ndig) = (0u64, 0i64, false, 0);
    let mut point = false;
    loop {
        let c = at(p);
        if c == b'.' && !point {
            point = true;
        } else if let Some(d) = (c as char).to_digit(16) {
            ndig += 1;
            if mant < 1 << 56 {
                mant = mant << 4 | d as u64;
                exp -= if point { 4 } else { 0 };
            } else {
                sticky |= d != 0;
                exp += if point { 0 } else { 4 };
            }
        } else {
            break;
        }
        p += 1;
    }
    if ndig == 0 {
        return None;
    }
    if matches!(at(p), b'p' | b'P') {
        let q = p + 1 + usize::from(matches!(at(p + 1), b'+' | b'-'));
        let n = b[q..].iter().take_while(|c| c.is_ascii_digit()).count();
        if n > 0 {
            let e = c_atoi(std::str::from_utf8(&b[p + 1..q + n]).unwrap_or("0"));
            exp = exp.saturating_add(e);
            p = q + n;
        }
    }
    // Eight spare low bits hold the sticky bit, below the rounding point.
    let wide = ((mant as u128) << 8 | u128::from(sticky)) as f64;
    let scale = (exp - 8).clamp(-2200, 2200) as i32;
    // Two steps so that neither power of two overflows on its own.
    Some((wide * 2f64.powi(scale / 2) * 2f64.powi(scale - scale / 2), p))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// C's own `snprintf("%*.*g")`.
    fn libc_g(v: f64, width: usize, prec: usize) -> String {
        let mut buf = [0u8; 512];
        // SAFETY: the buffer is large enough for any %g of a double at
        // these precisions and snprintf writes at most its size.
        let n = unsafe {
            libc::snprintf(buf.as_mut_ptr().cast(), buf.len(), c"%*.*g".as_ptr(), width as i32, prec as i32, v)
        };
        String::from_utf8_lossy(&buf[..n as usize]).into_owned()
    }

    #[test]
    fn push_g_matches_libc_on_many_values() {
        let mut x: u64 = 0x9e3779b97f4a7c15;
        for i in 0..200_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let v = match i % 4 {
                0 => f64::from_bits(x),
                1 => (x >> 11) as f64 / (1u64 << 53) as f64 * 10f64.powi((x % 40) as i32 - 20),
                2 => ((x % 2_000_001) as f64 - 1e6) / 10f64.powi((x % 9) as i32),
                _ => (x % 1000) as f64 * 0.5 - 250.0 + 0.5e-12 * ((x >> 20) % 3) as f64,
            };
            let prec = 1 + (x >> 40) as usize % 17;
            let width = if i % 3 == 0 { 18 } else { 0 };
            if v.is_nan() {
                continue;
            }
            assert_eq!(format_gw(v, width, prec), libc_g(v, width, prec), "{v:e} prec {prec}");
        }
    }

    #[test]
    fn matches_c_printf() {
        assert_eq!(format_g(-1.00001, 12), "-1.00001");
        assert_eq!(format_g(2.00002, 12), "2.00002");
        assert_eq!(format_g(-1e-5, 12), "-1e-05");
        assert_eq!(format_g(-1.00000000001e-05, 12), "-1.00000000001e-05");
        assert_eq!(format_g(0.0, 12), "0");
        assert_eq!(format_g(-0.0, 12), "-0");
        assert_eq!(format_g(123456789012.0, 12), "123456789012");
        assert_eq!(format_g(1234567890123.0, 12), "1.23456789012e+12");
        assert_eq!(format_g(0.0001, 12), "0.0001");
        assert_eq!(format_g(0.00001234, 12), "1.234e-05");
        assert_eq!(format_g(9.9999999999996, 12), "10");
        assert_eq!(format_g(-0.00012345678901234, 12), "-0.000123456789012");
        assert_eq!(format_g(0.5, 3), "0.5");
        assert_eq!(format_g(99.95, 3), "100");
        assert_eq!(format_g(-3.197597, 12), "-3.197597");
        assert_eq!(format_g(1e300, 12), "1e+300");
        assert_eq!(format_g(-2.5e-300, 3), "-2.5e-300");
        assert_eq!(format_gw(-1.5, 8, 12), "    -1.5");
        assert_eq!(format_g(1.0 / 3.0, 50), format_g_slow(1.0 / 3.0, 50));
        assert_eq!(format_g(999999999999.5, 12), "1e+12");
        assert_eq!(format_g(1e100, 12), "1e+100");
        assert_eq!(format_g(0.1 + 0.2, 12), "0.3");
        assert_eq!(format_g(0.1 + 0.2, 17), "0.30000000000000004");
        assert_eq!(format_g(100.0, 3), "100");
        assert_eq!(format_g(1000.0, 3), "1e+03");
        assert_eq!(format_gw(-0.5, 18, 12), "              -0.5");
        assert_eq!(format_gw(1.0 / 3.0, 12, 6), "    0.333333");
        assert_eq!(format_e(6.92e6, 3), "6.920e+06");
        assert_eq!(format_f(0.125, 2), "0.12");
        assert_eq!(format_f(-0.0, 1), "-0.0");
    }

    #[test]
    fn strtod_as_glibc() {
        let t = |s: &str| c_strtod(s.as_bytes());
        assert_eq!(t("  -1.5e2x"), (-150.0, 8));
        assert_eq!(t("1e"), (1.0, 1));
        assert_eq!(t("1e+x"), (1.0, 1));
        assert_eq!(t(".5"), (0.5, 2));
        assert_eq!(t("5."), (5.0, 2));
        assert_eq!(t("."), (0.0, 0));
        assert_eq!(t("-"), (0.0, 0));
        assert_eq!(t("x"), (0.0, 0));
        assert_eq!(t("INFINITY"), (f64::INFINITY, 8));
        assert_eq!(t("-infin"), (f64::NEG_INFINITY, 4));
        let (v, n) = t("-nan(12)z");
        assert!(v.is_nan() && v.is_sign_negative() && n == 8);
        assert_eq!(t("nan(").1, 3);
        assert_eq!(t("0x1p3"), (8.0, 5));
        assert_eq!(t("0X.8"), (0.5, 4));
        assert_eq!(t("0x1.8P-1z"), (0.75, 8));
        assert_eq!(t("0xg"), (0.0, 1));
        assert_eq!(t("0x1p"), (1.0, 3));
        assert_eq!(t("0x123456789abcdef123"), (0x123456789abcdef123u128 as f64, 20));
        assert_eq!(t("0x1p-1074"), (f64::from_bits(1), 9));
        assert_eq!(t("0x1p1024"), (f64::INFINITY, 8));
        assert_eq!(t("1e400"), (f64::INFINITY, 5));
    }
}
