//! The workspace's one pseudo-random generator, for the randomised steps of the library
//! (the Lanczos start vectors of the spectrum, Welzl's shuffle, surface sampling) and, through
//! `egregium-testkit`, for the tests. Fixed seeds make every result reproducible bit for bit,
//! on every platform.

/// splitmix64 (Steele, Lea & Flood 2014): one 64-bit state advanced by a constant and
/// mixed; full period 2⁶⁴, every seed good (0 included), fast, and the same sequence on every
/// platform. Good enough for shuffles, sample positions and random start vectors; not for
/// cryptography.
///
/// ```
/// use egregium_core::rng::SplitMix64;
///
/// let mut a = SplitMix64::new(7);
/// let mut b = SplitMix64::new(7);
/// assert_eq!(a.next_u64(), b.next_u64());
/// assert!((0.0..1.0).contains(&a.uniform()));
/// ```
#[derive(Clone, Debug)]
pub struct SplitMix64(
    /// The state: `SplitMix64(seed)` is the generator seeded with `seed`.
    pub u64,
);

impl SplitMix64 {
    /// The generator with state `seed` (the same as `SplitMix64(seed)`).
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)` with 53 random bits (every multiple of 2⁻⁵³ equally likely).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::SplitMix64;

    #[test]
    fn is_the_published_splitmix64() {
        // The first outputs for seed 1234567 of the reference C code (Vigna,
        // prng.di.unimi.it/splitmix64.c), so that the sequences the tests and the library's
        // fixed seeds rely on cannot change unnoticed.
        let mut g = SplitMix64::new(1234567);
        let first: Vec<u64> = (0..5).map(|_| g.next_u64()).collect();
        assert_eq!(
            first,
            [
                6457827717110365317,
                3203168211198807973,
                9817491932198370423,
                4593380528125082431,
                16408922859458223821
            ]
        );
    }
}
