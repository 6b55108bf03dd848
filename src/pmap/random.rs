//! The 48-bit linear congruential generator photon distribution draws
//! from (`erand48`, as pmaprand.h uses on Unix): one state per purpose,
//! each seeded by adding the seed to all three 16-bit words.

/// One generator state (the three 16-bit words, least significant first).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rand48 {
    x: [u16; 3],
}

const A: u64 = 0x5_DEEC_E66D;
const C: u64 = 0xB;
const MASK: u64 = (1 << 48) - 1;

impl Rand48 {
    /// A state from its words with `seed` added to each (`pmapSeed`).
    pub fn seeded(words: [u16; 3], seed: u16) -> Rand48 {
        Rand48 { x: words.map(|w| w.wrapping_add(seed)) }
    }

    /// The next number in [0, 1).
    pub fn next(&mut self) -> f64 {
        let x = self.x[0] as u64 | (self.x[1] as u64) << 16 | (self.x[2] as u64) << 32;
        let x = (A.wrapping_mul(x).wrapping_add(C)) & MASK;
        self.x = [x as u16, (x >> 16) as u16, (x >> 32) as u16];
        x as f64 / (1u64 << 48) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sequence_is_erand48s() {
        // erand48 from state {0x330e, 0x1234, 0xabcd} (srand48(0xabcd1234)):
        // x1 = (a·x0 + c) mod 2^48.
        let mut r = Rand48::seeded([0x330e, 0x1234, 0xabcd], 0);
        let x0: u64 = 0xabcd_1234_330e;
        let x1 = (A.wrapping_mul(x0).wrapping_add(C)) & MASK;
        assert_eq!(r.next(), x1 as f64 / 2f64.powi(48));
        let x2 = (A.wrapping_mul(x1).wrapping_add(C)) & MASK;
        assert_eq!(r.next(), x2 as f64 / 2f64.powi(48));
        // glibc's erand48 from the same state gives these, in this order.
        let mut r = Rand48::seeded([0x330e, 0x1234, 0xabcd], 0);
        assert_eq!(format!("{:.17}", r.next()), "0.43882530935025343");
        assert_eq!(format!("{:.17}", r.next()), "0.61444204053574936");
    }
}
