//! Portable, seeded random numbers.
//!
//! All algorithms draw from [`Rng`]: a xoshiro256++ generator (Blackman & Vigna 2021;
//! the `rand_xoshiro` crate's `Xoshiro256PlusPlus`) whose 256-bit state is seeded from the
//! first four outputs of [`rand_chacha::ChaCha8Rng::seed_from_u64`]. Both are fully specified integer
//! algorithms, so every draw is defined bit-for-bit, on every platform and for any rayon
//! thread count. ChaCha8 alone cost ≈ 3 ns per 64-bit draw here — 60 % of a whole GWO run
//! on 30-D Rastrigin (GWO draws 6 numbers per wolf and dimension) — while xoshiro256++
//! costs under 1 ns; ChaCha8 is kept for seeding, where its stream independence matters.
//! Floating-point conversions are done here, explicitly, so that they cannot change with
//! a `rand` upgrade.

use rand::{Rng as _, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

/// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mixer.
#[inline]
pub fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of run `run` of a study with master seed `master`.
///
/// `splitmix64(master ^ splitmix64(run))`: distinct runs get unrelated seeds, and the seed
/// of a run depends only on `(master, run)` (never on scheduling), so a multi-run study
/// is reproducible whatever the number of threads.
#[inline]
pub fn derive_seed(master: u64, run: u64) -> u64 {
    splitmix64(master ^ splitmix64(run.wrapping_add(0x5EED)))
}

/// The random-number generator used by every algorithm (xoshiro256++ seeded by ChaCha8).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Rng {
    inner: Xoshiro256PlusPlus,
}

const TWO_POW_M53: f64 = 1.0 / (1u64 << 53) as f64;

impl Rng {
    /// A generator seeded from a 64-bit seed: the state is the first four 64-bit outputs of
    /// `ChaCha8Rng::seed_from_u64(seed)` (little-endian words).
    pub fn seed_from_u64(seed: u64) -> Self {
        let mut c = ChaCha8Rng::seed_from_u64(seed);
        let mut bytes = [0u8; 32];
        for chunk in bytes.chunks_exact_mut(8) {
            chunk.copy_from_slice(&c.next_u64().to_le_bytes());
        }
        Self {
            inner: Xoshiro256PlusPlus::from_seed(bytes),
        }
    }

    /// Next 64 random bits (xoshiro256++).
    #[inline(always)]
    pub fn next_u64(&mut self) -> u64 {
        self.inner.next_u64()
    }

    /// Uniform on `[0, 1)` with 53 random bits.
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * TWO_POW_M53
    }

    /// Uniform on `(0, 1]` (never 0: safe inside `ln(1/u)`).
    #[inline]
    pub fn uniform_open0(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 * TWO_POW_M53
    }

    /// Uniform on `[lo, hi)`.
    #[inline]
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Uniform integer in `0..n` (Lemire's multiply-shift; bias below 2^-32 for small `n`).
    ///
    /// # Panics
    /// Debug-asserts `n > 0`.
    #[inline]
    pub fn below(&mut self, n: usize) -> usize {
        debug_assert!(n > 0);
        ((self.next_u64() as u128 * n as u128) >> 64) as usize
    }

    /// `true` with probability `p`.
    #[inline]
    pub fn bernoulli(&mut self, p: f64) -> bool {
        self.uniform() < p
    }

    /// Standard normal draw (Marsaglia polar method, explicit so it is portable).
    #[inline]
    pub fn normal(&mut self) -> f64 {
        loop {
            let u = 2.0 * self.uniform() - 1.0;
            let v = 2.0 * self.uniform() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                return u * (-2.0 * s.ln() / s).sqrt();
            }
        }
    }

    /// Fisher–Yates shuffle of `perm` in place.
    pub fn shuffle(&mut self, perm: &mut [usize]) {
        for i in (1..perm.len()).rev() {
            let j = self.below(i + 1);
            perm.swap(i, j);
        }
    }
}
