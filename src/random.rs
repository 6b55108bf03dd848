//! Radiance's `frandom()` on Linux: glibc's `drand48`, which tools call
//! unseeded (random.h maps `frandom` to `drand48`), so their "random"
//! sequences are the same from run to run and can be matched exactly.

/// `drand48`, starting (by default) in glibc's unseeded state: all 48
/// bits zero.
#[derive(Clone, Debug, Default)]
pub struct Rand48(u64);

impl Rand48 {
    pub fn next_f64(&mut self) -> f64 {
        self.0 = (self.0.wrapping_mul(0x5_DEEC_E66D).wrapping_add(0xB)) & ((1 << 48) - 1);
        self.0 as f64 / (1u64 << 48) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drand48_starts_where_c_does() {
        // drand48() of an unseeded glibc program: 3.9e-14, 0.000985394674650, 0.041631001594613
        let mut r = Rand48::default();
        assert_eq!(r.next_f64(), 11.0 / (1u64 << 48) as f64);
        assert!((r.next_f64() - 0.000985394674650).abs() < 1e-15);
        assert!((r.next_f64() - 0.041631001594613).abs() < 1e-15);
    }
}
