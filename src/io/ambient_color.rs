//! Shared-exponent colour bytes (color.c `scolor2scolr`/`scolr2scolor`;
//! ambient-file.md §2.4): N channel bytes and one exponent byte, computed
//! in single precision as Radiance's float colours are.

/// Radiance's exponent bias (`COLXS`).
const EXCESS: i32 = 128;

/// Encode `channels` (N values) as N + 1 bytes appended to `out`.
pub fn encode_color(channels: &[f32], out: &mut Vec<u8>) {
    let peak = channels.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    if channels.is_empty() || !(peak as f64 > 1e-32) {
        out.extend(std::iter::repeat_n(0u8, channels.len() + 1));
        return;
    }
    let (mantissa, exp) = crate::io::portable::frexp(peak as f64);
    let scale = (mantissa * 256.0 / peak as f64) as f32;
    for &c in channels {
        // (int)(c·scale) stored in an unsigned char, as C does.
        out.push(if c > 0.0 { (c * scale) as i32 as u8 } else { 0 });
    }
    out.push((exp + EXCESS) as u8);
}

/// Decode N + 1 colour bytes (`bytes.len()` = N + 1) into N channels.
pub fn decode_color(bytes: &[u8]) -> Vec<f32> {
    let Some((&e, mantissas)) = bytes.split_last() else {
        return Vec::new();
    };
    // (byte + ½)·2^(E−136) is exact in single precision for every byte
    // pair; computing it in double avoids overflow in the power.
    let factor = if e == 0 { 0.0 } else { crate::io::portable::ldexp(1.0, e as i32 - (EXCESS + 8)) };
    mantissas.iter().map(|&b| ((b as f64 + 0.5) * factor) as f32).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn enc(c: &[f32]) -> Vec<u8> {
        let mut v = Vec::new();
        encode_color(c, &mut v);
        v
    }

    #[test]
    fn spec_example() {
        assert_eq!(enc(&[0.1, 0.2, 0.3]), [0x33, 0x66, 0x99, 0x7f]);
        let back = decode_color(&[0x33, 0x66, 0x99, 0x7f]);
        assert_eq!(back, [0.10058594, 0.20019531, 0.29980469]);
        // §8.1: fd c2 b6 7e.
        assert_eq!(decode_color(&[0xfd, 0xc2, 0xb6, 0x7e]), [0.24755859, 0.18994141, 0.17822266]);
    }

    #[test]
    fn black_negative_and_wide() {
        assert_eq!(enc(&[0.0, 0.0, 0.0]), [0, 0, 0, 0]);
        assert_eq!(enc(&[1e-33, 0.0, 0.0]), [0, 0, 0, 0]);
        assert_eq!(decode_color(&[7, 8, 9, 0]), [0.0, 0.0, 0.0]);
        let six = enc(&[1.0, 0.5, -1.0, 0.25, 0.0, 0.75]);
        assert_eq!(six, [128, 64, 0, 32, 0, 96, 129]);
        assert_eq!(decode_color(&six)[..2], [1.00390625, 0.50390625]);
        // Peaks at or below 1e-32 are black.
        assert_eq!(enc(&decode_color(&[255, 17, 128, 1])), [0, 0, 0, 0]);
        // Re-encoding a decoded colour gives back the same bytes.
        for e in [30u8, 100, 128, 200, 255] {
            let bytes = [255, 17, 128, e];
            assert_eq!(enc(&decode_color(&bytes)), bytes);
        }
    }
}
