//! Turning one random variable into two (`SDmultiSamp`): the variable's
//! 62 leading bits are a position along a Hilbert curve filling the unit
//! square, so that stratified values of it stay stratified in the square.

/// Bits per coordinate of the curve (63 bits of a 64-bit word split in two).
const BITS: u32 = 31;

/// The cell of the 2-D Hilbert curve of order [`BITS`] at `index`
/// (Moore's `hilbert_i2c` orientation: the curve starts at (0, 0) and its
/// first step is along the first coordinate).
pub fn hilbert_cell(index: u64) -> [u64; 2] {
    // Gray code of the index, with every pair's low bit inverted first.
    let pairs_low = ((1u64 << (2 * BITS)) - 1) / 3;
    let g = index ^ ((index ^ pairs_low) >> 1);
    let mut rotated = 0u64;
    let mut rotation = 0u32;
    let mut flip = 0u64;
    for level in (0..BITS).rev() {
        let bits = (g >> (2 * level)) & 3;
        let turned = if rotation == 1 { ((bits << 1) | (bits >> 1)) & 3 } else { bits };
        rotated = (rotated << 2) | (turned ^ flip);
        flip = 1 << rotation;
        if bits & 1 == 0 {
            rotation ^= 1;
        }
    }
    let mut shift = 2;
    while shift < 2 * BITS {
        rotated ^= rotated >> shift;
        shift *= 2;
    }
    let mut c = [0u64; 2];
    for level in 0..BITS {
        let pair = (rotated >> (2 * level)) & 3;
        c[0] |= (pair & 1) << level;
        c[1] |= (pair >> 1) << level;
    }
    c
}

/// Two coordinates in [0, 1) from one variable in [0, 1). Radiance adds a
/// random offset below one cell (2⁻³¹); the cell's centre is used here.
pub fn multi_sample(x: f64) -> [f64; 2] {
    let x = if x < 0.0 { 0.0 } else if x >= 1.0 { 0.999999999999999 } else { x };
    let index = (x * (1u64 << (2 * BITS)) as f64) as u64;
    let c = hilbert_cell(index);
    let scale = 1.0 / (1u64 << BITS) as f64;
    [scale * (c[0] as f64 + 0.5), scale * (c[1] as f64 + 0.5)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn consecutive_cells_are_neighbours() {
        let mut last = hilbert_cell(0);
        assert_eq!(last, [0, 0]);
        for i in 1..5000u64 {
            let c = hilbert_cell(i);
            let d = c[0].abs_diff(last[0]) + c[1].abs_diff(last[1]);
            assert_eq!(d, 1, "step {i}: {last:?} -> {c:?}");
            last = c;
        }
    }

    /// Cells of Radiance's hilbert_i2c(2, 31, index) for a few indices.
    #[test]
    fn cells_are_radiance_s() {
        let want: [(u64, [u64; 2]); 8] = [
            (0, [0, 0]),
            (1, [1, 0]),
            (2, [1, 1]),
            (4, [0, 2]),
            (123456789, [4560, 11367]),
            ((1 << 61) + 12345, [1073741947, 1073741886]),
            (0x2aaaaaaaaaaaaaa, [536870911, 536870911]),
            ((1 << 62) - 1, [0, 2147483647]),
        ];
        for (i, c) in want {
            assert_eq!(hilbert_cell(i), c, "index {i}");
        }
    }

    #[test]
    fn the_curve_fills_the_square() {
        // The four quarters of the index range are the square's quadrants.
        let q = 1u64 << (2 * BITS - 2);
        let half = 1u64 << (BITS - 1);
        let quad = |i: u64| {
            let c = hilbert_cell(i);
            (c[0] >= half, c[1] >= half)
        };
        let qs: Vec<_> = (0..4).map(|k| quad(k * q + q / 2)).collect();
        let mut sorted = qs.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), 4, "{qs:?}");
        assert_eq!(qs[0], (false, false));
    }

    #[test]
    fn samples_stay_in_the_unit_square() {
        for x in [0.0, 1e-12, 0.25, 0.5, 0.999, 1.0, 2.0, -1.0] {
            let t = multi_sample(x);
            assert!(t.iter().all(|v| (0.0..1.0).contains(v)), "{x} {t:?}");
        }
    }
}
