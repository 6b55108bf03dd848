//! Turning one random variable into two (`SDmultiSamp`): the variable's
//! 62 leading bits are a position along a Hilbert curve filling the unit
//! square, so that stratified values of it stay stratified in the square.

/// Bits per coordinate of the curve (63 bits of a 64-bit word split in two).
const BITS: u32 = 31;

/// The mask of every pair's low bit over `2 * bits` bits.
fn pairs_low(bits: u32) -> u64 {
    if 2 * bits >= 64 { u64::MAX / 3 } else { ((1u64 << (2 * bits)) - 1) / 3 }
}

/// The cell of the 2-D Hilbert curve of order [`BITS`] at `index`
/// (Moore's `hilbert_i2c` orientation: the curve starts at (0, 0) and its
/// first step is along the first coordinate).
pub fn hilbert_cell(index: u64) -> [u64; 2] {
    hilbert_cell_bits(index, BITS)
}

/// The cell at `index` on the curve of `bits` bits per coordinate (≤ 32).
pub fn hilbert_cell_bits(index: u64, bits: u32) -> [u64; 2] {
    // Gray code of the index, with every pair's low bit inverted first.
    let g = index ^ ((index ^ pairs_low(bits)) >> 1);
    let mut rotated = 0u64;
    let mut rotation = 0u32;
    let mut flip = 0u64;
    for level in (0..bits).rev() {
        let digit = (g >> (2 * level)) & 3;
        let turned = if rotation == 1 { ((digit << 1) | (digit >> 1)) & 3 } else { digit };
        rotated = (rotated << 2) | (turned ^ flip);
        flip = 1 << rotation;
        if digit & 1 == 0 {
            rotation ^= 1;
        }
    }
    let mut shift = 2;
    while shift < 2 * bits {
        rotated ^= rotated >> shift;
        shift *= 2;
    }
    let mut c = [0u64; 2];
    for level in 0..bits {
        let pair = (rotated >> (2 * level)) & 3;
        c[0] |= (pair & 1) << level;
        c[1] |= (pair >> 1) << level;
    }
    c
}

/// The index of a cell on the curve of `bits` bits per coordinate: the
/// inverse of [`hilbert_cell_bits`] (Moore's `hilbert_c2i`).
pub fn hilbert_index_bits(c: [u64; 2], bits: u32) -> u64 {
    let mut digits = vec![0u64; bits as usize];
    for level in 0..bits {
        digits[level as usize] = ((c[0] >> level) & 1) | (((c[1] >> level) & 1) << 1);
    }
    let mut g = 0u64;
    let mut rotation = 0u32;
    let mut flip = 0u64;
    for level in (0..bits as usize).rev() {
        // Undo the running XOR of the digits above.
        let above = if level + 1 < bits as usize { digits[level + 1] } else { 0 };
        let out = digits[level] ^ above;
        let turned = out ^ flip;
        let digit = if rotation == 1 { ((turned << 1) | (turned >> 1)) & 3 } else { turned };
        g = (g << 2) | digit;
        flip = 1 << rotation;
        if digit & 1 == 0 {
            rotation ^= 1;
        }
    }
    // g = i ^ ((i ^ P) >> 1): with y = i ^ P, g ^ P is y's Gray code.
    let p = pairs_low(bits);
    let mut y = g ^ p;
    let mut shift = 1;
    while shift < 64 {
        y ^= y >> shift;
        shift *= 2;
    }
    let mask = if 2 * bits >= 64 { u64::MAX } else { (1u64 << (2 * bits)) - 1 };
    (y ^ p) & mask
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

    /// Radiance's hilbert_c2i(2, 16, ...) and hilbert_i2c(2, 32, ...).
    #[test]
    fn other_orders_are_radiance_s() {
        for (c, i) in [([0, 0], 0u64), ([1, 0], 3), ([1, 1], 2), ([0, 1], 1), ([12345, 54321], 4128246504), ([65535, 0], 1431655765), ([40000, 40000], 2191532032)] {
            assert_eq!(hilbert_index_bits(c, 16), i, "{c:?}");
            assert_eq!(hilbert_cell_bits(i, 16), c, "{i}");
        }
        assert_eq!(hilbert_cell_bits(0x0123_4567_89ab_cdef, 32), [91926420, 348241455]);
        for i in [0u64, 1, 77, 123456789, 1 << 40, u64::MAX] {
            assert_eq!(hilbert_index_bits(hilbert_cell_bits(i, 32), 32), i);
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
