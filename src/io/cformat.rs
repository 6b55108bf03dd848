//! C `printf("%.Pg")` for doubles, which Rust's formatter lacks: Radiance
//! writes octree cube bounds with `%.12g` (octree-file.md §2.3).

/// Format `v` exactly as C `printf("%.{prec}g", v)` does.
pub fn format_g(v: f64, prec: usize) -> String {
    let p = prec.max(1);
    if v.is_nan() {
        return if v.is_sign_negative() { "-nan".into() } else { "nan".into() };
    }
    if v.is_infinite() {
        return if v < 0.0 { "-inf".into() } else { "inf".into() };
    }
    if v == 0.0 {
        return if v.is_sign_negative() { "-0".into() } else { "0".into() };
    }
    // The exponent after rounding to p significant digits decides the style.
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

/// C `printf("%{width}.{prec}g", v)`: right-justified in `width` columns.
pub fn format_gw(v: f64, width: usize, prec: usize) -> String {
    format!("{:>width$}", format_g(v, prec))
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
