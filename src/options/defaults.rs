//! `-defaults` tables (`rtrace-rpict-cli.md` §2.4, §5.6) and the C printf
//! conversions they and rtrace's ascii output use (`%e`, `%.2e`, `%f`).

use crate::render::RenderOptions;

/// C `%.{prec}e`: mantissa correctly rounded, exponent with sign and at
/// least two digits; `inf`, `-inf`, `nan`, `-nan` as glibc prints them.
pub fn c_exp(x: f64, prec: usize) -> String {
    let mut out = Vec::with_capacity(16);
    write_c_exp(&mut out, x, prec);
    String::from_utf8(out).unwrap_or_default()
}

/// Append C `%.{prec}e` of `x` to `out` without allocating (the ray loop's
/// output path).
///
/// Scales `x` to `prec + 1` integer digits with one correctly rounded
/// division or multiplication by an exact power of ten, so the scaled value
/// is within 1e-9 of exact; only when its fraction is that close to ½ (a
/// possible tie) is the exact decimal expansion formatted instead.
pub fn write_c_exp(out: &mut Vec<u8>, x: f64, prec: usize) {
    use std::io::Write;
    if let Some(s) = non_finite(x) {
        out.extend_from_slice(s.as_bytes());
        return;
    }
    let a = x.abs();
    let Some((digits, exp)) = scaled_digits(a, prec) else {
        write_c_exp_exact(out, x, prec);
        return;
    };
    if x.is_sign_negative() {
        out.push(b'-');
    }
    let mut buf = [b'0'; 20];
    let mut d = digits;
    for i in (0..=prec).rev() {
        buf[i] = b'0' + (d % 10) as u8;
        d /= 10;
    }
    out.push(buf[0]);
    if prec > 0 {
        out.push(b'.');
        out.extend_from_slice(&buf[1..=prec]);
    }
    let _ = write!(out, "e{}{:02}", if exp < 0 { '-' } else { '+' }, exp.unsigned_abs());
}

/// Powers of ten that are exact in f64.
const EXACT_POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// `a` ≥ 0 as `prec + 1` rounded digits and a decimal exponent, when that
/// can be done exactly with one scaling; `None` to take the exact path.
fn scaled_digits(a: f64, prec: usize) -> Option<(u64, i32)> {
    if a == 0.0 {
        return Some((0, 0));
    }
    if prec > 15 || a < f64::MIN_POSITIVE {
        return None;
    }
    let lo = EXACT_POW10[prec];
    let mut e10 = a.log10().floor() as i32;
    for _ in 0..2 {
        let k = prec as i32 - e10; // m = a · 10^k
        let m = if k >= 0 {
            a * *EXACT_POW10.get(k as usize)?
        } else {
            a / *EXACT_POW10.get((-k) as usize)?
        };
        if m < lo {
            e10 -= 1;
            continue;
        }
        if m >= lo * 10.0 {
            e10 += 1;
            continue;
        }
        let fraction = m - m.floor();
        if (fraction - 0.5).abs() < 1e-6 {
            return None; // too close to a tie to trust
        }
        let mut digits = m.round() as u64;
        if digits as f64 >= lo * 10.0 {
            digits /= 10;
            e10 += 1;
        }
        return Some((digits, e10));
    }
    None
}

/// C `%.{prec}e` from the exact decimal value of `x` (finite `x`).
fn write_c_exp_exact(out: &mut Vec<u8>, x: f64, prec: usize) {
    use std::io::Write;
    let start = out.len();
    let _ = write!(out, "{x:.prec$e}");
    // Rust writes `7.0e-1`; C wants a signed exponent of at least 2 digits.
    let Some(e) = out[start..].iter().position(|&b| b == b'e') else { return };
    let e = start + e;
    let negative = out.get(e + 1) == Some(&b'-');
    let digits_at = if negative { e + 2 } else { e + 1 };
    let ndigits = out.len() - digits_at;
    let mut exp = [0u8; 4];
    let n = ndigits.min(4);
    exp[..n].copy_from_slice(&out[digits_at..digits_at + n]);
    out.truncate(e + 1);
    out.push(if negative { b'-' } else { b'+' });
    if n < 2 {
        out.push(b'0');
    }
    out.extend_from_slice(&exp[..n]);
}

#[cfg(test)]
mod c_exp_tests {
    use super::*;

    /// The fast path must agree with the exact one everywhere.
    #[test]
    fn fast_path_agrees_with_exact_formatting() {
        let mut state = 0x2545f4914f6cdd1du64;
        let check = |x: f64| {
            for prec in [0usize, 2, 6] {
                let (mut a, mut b) = (Vec::new(), Vec::new());
                write_c_exp(&mut a, x, prec);
                write_c_exp_exact(&mut b, x, prec);
                assert_eq!(String::from_utf8(a).unwrap(), String::from_utf8(b).unwrap(), "{x:e} prec {prec}");
            }
        };
        for x in [0.0, -0.0, 1.0, 9.9999995e-01, 9.9999994e-01, 0.5, 1e-300, 1e300, 5e-324, 1.2345675, 99999995.0, 0.7f32 as f64] {
            check(x);
            check(-x);
        }
        for _ in 0..200_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let x = f64::from_bits(state);
            if x.is_finite() {
                check(x);
                check(x as f32 as f64);
            }
        }
    }
}

/// C `%.{prec}f`.
pub fn c_fixed(x: f64, prec: usize) -> String {
    non_finite(x).unwrap_or_else(|| format!("{x:.prec$}"))
}

fn non_finite(x: f64) -> Option<String> {
    let sign = if x.is_sign_negative() { "-" } else { "" };
    if x.is_nan() {
        Some(format!("{sign}nan"))
    } else if x.is_infinite() {
        Some(format!("{sign}inf"))
    } else {
        None
    }
}

/// Colour values are single precision in Radiance; print them as such.
fn f32_of(x: f64) -> f64 {
    x as f32 as f64
}

/// A boolean line: `-X+` or `-X-`, four TABs, `# on_text` or `# off_text`.
pub fn bool_line(name: &str, on: bool, on_text: &str, off_text: &str) -> String {
    if on {
        format!("{name}+\t\t\t\t# {on_text}\n")
    } else {
        format!("{name}-\t\t\t\t# {off_text}\n")
    }
}

/// An integer line: `-X %-9d`, three TABs.
pub fn int_line(name: &str, value: i32, text: &str) -> String {
    format!("{name} {value:<9}\t\t\t# {text}\n")
}

/// A float line: `-X %f`, three TABs.
pub fn float_line(name: &str, value: f64, text: &str) -> String {
    format!("{name} {}\t\t\t# {text}\n", c_fixed(value, 6))
}

/// The rendering options' part of the table, as Radiance's print_rdefaults
/// (plus the photon-map search radius line).
pub fn render_defaults(o: &RenderOptions) -> String {
    let triple = |c: crate::Color, f: &dyn Fn(f64) -> String| {
        format!("{} {} {}", f(f32_of(c.x)), f(f32_of(c.y)), f(f32_of(c.z)))
    };
    let fixed = |x: f64| c_fixed(x, 6);
    let exp2 = |x: f64| c_exp(x, 2);
    let mut s = String::new();
    s += &bool_line("-i", o.irradiance, "irradiance calculation on", "irradiance calculation off");
    s += &bool_line(
        "-u",
        o.uncorrelated,
        "uncorrelated Monte Carlo sampling",
        "correlated quasi-Monte Carlo sampling",
    );
    s += &bool_line("-bv", o.backface_visible, "back face visibility on", "back face visibility off");
    s += &float_line("-dt", o.direct_threshold, "direct threshold");
    s += &float_line("-dc", o.direct_certainty, "direct certainty");
    s += &float_line("-dj", o.direct_jitter, "direct jitter");
    s += &float_line("-ds", o.source_subdivision, "direct sampling");
    s += &int_line("-dr", o.direct_relays, "direct relays");
    s += &int_line("-dp", o.virtual_pretest_density, "direct pretest density");
    s += &bool_line("-dv", o.direct_visibility, "direct visibility on", "direct visibility off");
    s += &float_line("-ss", o.specular_sampling, "specular sampling");
    s += &float_line("-st", o.specular_threshold, "specular threshold");
    s += &format!("-av {}\t# ambient value\n", triple(o.ambient_value, &fixed));
    s += &int_line("-aw", o.ambient_value_weight, "ambient value weight");
    s += &int_line("-ab", o.ambient_bounces, "ambient bounces");
    s += &float_line("-aa", o.ambient_accuracy, "ambient accuracy");
    s += &int_line("-ar", o.ambient_resolution, "ambient resolution");
    s += &int_line("-ad", o.ambient_divisions, "ambient divisions");
    s += &int_line("-as", o.ambient_super_samples, "ambient super-samples");
    s += &format!("-me {}\t# mist extinction coefficient\n", triple(o.mist_extinction, &exp2));
    s += &format!("-ma {}\t# mist scattering albedo\n", triple(o.mist_albedo, &fixed));
    s += &float_line("-mg", o.mist_eccentricity, "mist scattering eccentricity");
    s += &float_line("-ms", o.mist_sampling_distance, "mist sampling distance");
    let roulette = if o.limit_reflection <= 0 { " (Russian roulette)" } else { "" };
    s += &int_line("-lr", o.limit_reflection, &format!("limit reflection{roulette}"));
    s += &format!("-lw {}\t\t\t# limit weight\n", c_exp(o.limit_weight, 2));
    s += &format!("-am {}\t\t\t\t# max photon search radius\n", c_fixed(f32_of(o.photon_max_radius), 1));
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn c_exponent_format() {
        assert_eq!(c_exp(0.7, 6), "7.000000e-01");
        assert_eq!(c_exp(-0.0, 6), "-0.000000e+00");
        assert_eq!(c_exp(1e10, 6), "1.000000e+10");
        assert_eq!(c_exp(1e-300, 6), "1.000000e-300");
        assert_eq!(c_exp(1e-4, 2), "1.00e-04");
        assert_eq!(c_exp(f64::NAN, 6), "nan");
        assert_eq!(c_exp(f64::NEG_INFINITY, 6), "-inf");
    }

    #[test]
    fn rpict_table_matches_the_spec() {
        let text = render_defaults(&RenderOptions::rpict_defaults());
        assert!(text.starts_with("-i-\t\t\t\t# irradiance calculation off\n-u-\t\t\t\t# correlated"));
        assert!(text.contains("-lr 7        \t\t\t# limit reflection\n"));
        assert!(text.contains("-ar 64       \t\t\t# ambient resolution\n"));
        assert!(text.ends_with("-lw 1.00e-04\t\t\t# limit weight\n-am 0.0\t\t\t\t# max photon search radius\n"));
    }
}
