//! Radiance's 32-bit direction code (dircode.c; ambient-file.md §2.3): a
//! unit vector stored as the two smaller magnitudes in 13-bit fields, the
//! largest implied, plus three sign bits and two bits saying which
//! components the fields hold.

use crate::Vec3;

/// Scale of a field: (2^13 − ½)·√2, so the two smaller components of a unit
/// vector (each ≤ 1/√2) fit in 13 bits.
const SCALE: f64 = 11584.5;
/// Field 1 holds |x| (else |y|).
const F1X: i32 = 0o10;
/// Field 2 holds |z| (else the larger of |x|, |y|).
const F2Z: i32 = 0o20;
const F1_SHIFT: u32 = 5;
const F2_SHIFT: u32 = 18;
const FIELD_MASK: i32 = 0x1fff;

/// Encode a unit vector; 0 means "no direction" (the zero vector).
pub fn encode_dir(v: Vec3) -> i32 {
    let mut code = 0i32;
    let mut q = [0i32; 3];
    for (i, c) in v.to_array().into_iter().enumerate() {
        // Truncation of a non-negative value: C's (int)(x + .5).
        q[i] = (c.abs() * SCALE + 0.5) as i32;
        if c < 0.0 {
            code |= 1 << i;
        }
    }
    if q == [0, 0, 0] {
        return 0;
    }
    let largest_xy = if q[0] <= q[1] {
        code |= F1X | q[0].wrapping_shl(F1_SHIFT);
        q[1]
    } else {
        code |= q[1].wrapping_shl(F1_SHIFT);
        q[0]
    };
    if q[2] <= largest_xy {
        code |= F2Z | q[2].wrapping_shl(F2_SHIFT);
    } else {
        code |= largest_xy.wrapping_shl(F2_SHIFT);
    }
    if code == 0 { F1X } else { code }
}

/// Decode a direction code; code 0 gives the zero vector. Components whose
/// sign bit is set are negated by multiplying with −1, so a zero component
/// with its sign bit set comes back as −0 (lookamb prints `-0.000000`).
pub fn decode_dir(code: i32) -> Vec3 {
    if code == 0 {
        return Vec3::ZERO;
    }
    let d1 = ((code >> F1_SHIFT) & FIELD_MASK) as f64 * (1.0 / SCALE);
    let d2 = ((code >> F2_SHIFT) & FIELD_MASK) as f64 * (1.0 / SCALE);
    let d3 = (1.0 - d1 * d1 - d2 * d2).sqrt();
    let mut v = match (code & F2Z != 0, code & F1X != 0) {
        (false, false) => [d2, d1, d3],
        (false, true) => [d1, d2, d3],
        (true, false) => [d3, d1, d2],
        (true, true) => [d1, d3, d2],
    };
    for (i, c) in v.iter_mut().enumerate() {
        *c *= if code & (1 << i) != 0 { -1.0 } else { 1.0 };
    }
    Vec3::from_array(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(x: f64, y: f64, z: f64) -> Vec3 {
        Vec3::new(x, y, z).normalize()
    }

    #[test]
    fn spec_vectors() {
        // ambient-file.md §2.3, encoded by real lookamb -r.
        let cases = [
            (unit(0.0, 0.0, 1.0), 0x08, [0.0, 0.0, 1.0]),
            (unit(0.0, 0.0, -1.0), 0x0C, [0.0, 0.0, -1.0]),
            (unit(1.0, 0.0, 0.0), 0x10, [1.0, 0.0, 0.0]),
            (unit(0.0, -1.0, 0.0), 0x1A, [0.0, -1.0, 0.0]),
            (unit(0.6, -0.8, 0.0), 0x000364FA, [0.6000259, -0.7999806, 0.0]),
            (unit(0.8, 0.6, 0.0), 0x000364F0, [0.7999806, 0.6000259, 0.0]),
            (unit(1.0, 1.0, 1.0), 0x68834418, [0.5773231, 0.5774045, 0.5773231]),
            (unit(0.36, 0.48, 0.8), 0x56E60948, [0.3599637, 0.4800380, 0.7999935]),
            (unit(-1.0, 2.0, -3.0), 0x60C1830D, [-0.2672537, 0.5345073, -0.8017964]),
        ];
        for (v, code, back) in cases {
            assert_eq!(encode_dir(v), code, "{v}");
            let d = decode_dir(code);
            for (a, b) in d.to_array().iter().zip(back) {
                assert!((a - b).abs() < 5e-8, "{code:#x}: {d}");
            }
        }
    }

    #[test]
    fn zero_and_signed_zero() {
        assert_eq!(encode_dir(Vec3::ZERO), 0);
        assert_eq!(decode_dir(0), Vec3::ZERO);
        // A tiny negative x sets the sign bit although its field is 0.
        let d = decode_dir(encode_dir(Vec3::new(-1e-9, 0.0, 1.0)));
        assert!(d.x == 0.0 && d.x.is_sign_negative());
    }

    #[test]
    fn round_trip_error_is_small() {
        let mut worst: f64 = 0.0;
        for i in 0..2000 {
            let t = i as f64 * 0.7;
            let v = unit(t.sin() * (3.0 * t).cos(), t.cos(), (0.3 * t).sin() - 0.2);
            let code = encode_dir(v);
            assert!(code > 0);
            assert_eq!(encode_dir(decode_dir(code)), code);
            worst = worst.max(v.angle_between(decode_dir(code)));
        }
        assert!(worst < 0.0060f64.to_radians(), "{}", worst.to_degrees());
    }
}
