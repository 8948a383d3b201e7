//! The crate's one pseudo-random generator, SplitMix64 (Steele, Lea & Flood 2014), used
//! sequentially for graph generation and as a counter-based hash for faults.
//!
//! Fault draws are keyed by `(seed, stream, vehicle, period, channel)` through
//! [`SplitMix64::keyed`]: each draw is a pure function of its key, so results depend
//! neither on the order in which vehicles are evaluated nor on the thread count.

/// SplitMix64: a 64-bit state advanced by the golden-ratio increment, output through a
/// bijective finaliser. Deterministic, no `rand` dependency.
#[derive(Debug, Clone)]
pub(crate) struct SplitMix64(pub(crate) u64);

impl SplitMix64 {
    /// The next 64 random bits.
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (`n > 0`); the modulo bias is irrelevant for graph generation.
    pub(crate) fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % (n as u64)) as usize
    }

    /// A generator whose state is a hash of `words` (each absorbed through one SplitMix64
    /// round), for counter-based draws: the same key always gives the same sequence.
    pub(crate) fn keyed(words: &[u64]) -> Self {
        let mut h = SplitMix64(0x6A09_E667_F3BC_C908);
        for &w in words {
            h.0 ^= w;
            h.0 = h.next_u64();
        }
        h
    }

    /// Uniform in the open interval `(0, 1)` (53 random bits, never 0).
    pub(crate) fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    }

    /// Two independent standard normal draws (Box–Muller).
    pub(crate) fn normal_pair(&mut self) -> [f64; 2] {
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        let a = core::f64::consts::TAU * u2;
        [r * a.cos(), r * a.sin()]
    }
}
