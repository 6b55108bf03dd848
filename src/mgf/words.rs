//! Word tests and conversions of the MGF library (`isflt`, `isint`,
//! `isname`, `atof`, `atoi`).

/// Real-number syntax.
pub fn is_flt(s: &str) -> bool {
    crate::scene::words::parse_real(s.as_bytes()).is_some()
}

/// Integer syntax.
pub fn is_int(s: &str) -> bool {
    crate::scene::words::parse_int(s.as_bytes()).is_some()
}

/// A legal identifier: leading underscores, a letter, then visible
/// characters.
pub fn is_name(s: &str) -> bool {
    let b = s.trim_start_matches('_').as_bytes();
    match b.split_first() {
        Some((first, rest)) => first.is_ascii_alphabetic() && rest.iter().all(u8::is_ascii_graphic),
        None => false,
    }
}

pub fn atof(s: &str) -> f64 {
    crate::io::octree::atof(s)
}

pub fn atoi(s: &str) -> i64 {
    crate::io::cformat::c_atoi(s)
}

/// C's `%.12g`, the precision the library writes the entities it makes.
pub fn g12(v: f64) -> String {
    crate::io::cformat::format_g(v, 12)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_start_with_a_letter() {
        assert!(is_name("_a1.b"));
        assert!(!is_name("1a"));
        assert!(!is_name("__"));
        assert!(is_flt("-1e3") && !is_flt("x"));
        assert!(is_int("12") && !is_int("1.5"));
    }
}
