//! Portable, seeded random numbers.
//!
//! All algorithms draw from [`Rng`]: **eight interleaved xoshiro256++ streams**
//! (Blackman & Vigna 2021) whose 8 × 256-bit state is seeded from the first 32 outputs of
//! [`rand_chacha::ChaCha8Rng::seed_from_u64`]. 32 words are generated at a time (four
//! steps of each lane, the lane's state kept in registers) into a buffer that is read
//! out in order, or straight into the caller's array by [`Rng::fill_uniform`]; that
//! costs ≈ 13 instructions per uniform (generation + conversion), against ≈ 18 for a
//! `next_u64` call per draw on one stream and ≈ 3 ns per draw for ChaCha8. The output sequence is fully
//! specified (integer operations only), so every draw is defined bit-for-bit on every
//! platform and for any rayon thread count. ChaCha8 is kept for seeding, where the
//! independence of the lanes and of differently seeded runs matters.
//!
//! Floating-point conversions are done here, explicitly, so that they cannot change with
//! a `rand` upgrade: a uniform on `[0, 1)` is `1.m − 1` where the 52 mantissa bits `m`
//! are the top 52 bits of a word (every multiple of `2⁻⁵²` in `[0, 1)` equally likely).
//! Algorithms fill whole arrays at once with [`Rng::fill_uniform`] before they build their
//! candidates, which keeps the candidate loops free of generator calls (and vectorisable).

use rand::{Rng as _, SeedableRng};
use rand_chacha::ChaCha8Rng;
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

/// Number of interleaved xoshiro256++ streams (each lane's words appear in runs of four).
const LANES: usize = 8;
/// Words generated per refill (`LANES` × 4 rounds).
const BUF: usize = 32;

/// The random-number generator used by every algorithm (8 interleaved xoshiro256++
/// streams seeded by ChaCha8, read out through a 32-word buffer).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Rng {
    /// `s[w][lane]`: word `w` of the xoshiro256++ state of each lane.
    s: [[u64; LANES]; 4],
    buf: [u64; BUF],
    pos: usize,
}

/// `[0, 1)` from the top 52 bits of `u` (exact: `1.m − 1`).
#[inline(always)]
pub fn u64_to_unit(u: u64) -> f64 {
    f64::from_bits((u >> 12) | 0x3FF0_0000_0000_0000) - 1.0
}

/// `(0, 1]` from the top 52 bits of `u` (exact: `2 − 1.m`).
#[inline(always)]
pub fn u64_to_unit_open0(u: u64) -> f64 {
    2.0 - f64::from_bits((u >> 12) | 0x3FF0_0000_0000_0000)
}

/// A standard normal by Marsaglia's polar method from uniforms on `[0, 1)` drawn by
/// `uniform` (two per attempt; accepted when 0 < s < 1): one definition for the optimisers'
/// generator and the benchmark instances' own.
#[inline]
pub fn polar_normal(mut uniform: impl FnMut() -> f64) -> f64 {
    loop {
        let u = 2.0 * uniform() - 1.0;
        let v = 2.0 * uniform() - 1.0;
        let s = u * u + v * v;
        if s > 0.0 && s < 1.0 {
            return u * (-2.0 * s.ln() / s).sqrt();
        }
    }
}

/// A probability `p` as the integer threshold `⌈p·2⁵²⌉` on the 52 bits of a uniform, for
/// [`Rng::uniform_below`] (`u < p` exactly; `p ≤ 0` never, `p ≥ 1` always, NaN never).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnitThreshold(u64);

impl UnitThreshold {
    /// The threshold of probability `p`.
    pub fn new(p: f64) -> Self {
        const TWO52: f64 = 4_503_599_627_370_496.0;
        // p·2⁵² is exact (a power-of-two scaling) for every p in the normal range, and
        // m < x ⟺ m < ⌈x⌉ for an integer m; values beyond [0, 2⁵²] saturate.
        let x = (p * TWO52).ceil();
        Self(if x >= TWO52 {
            1 << 52
        } else if x > 0.0 {
            x as u64
        } else {
            0
        })
    }
}

impl Rng {
    /// A generator seeded from a 64-bit seed: lane `l`'s state words are outputs
    /// `4l .. 4l + 3` of `ChaCha8Rng::seed_from_u64(seed)`.
    pub fn seed_from_u64(seed: u64) -> Self {
        let mut c = ChaCha8Rng::seed_from_u64(seed);
        let mut s = [[0u64; LANES]; 4];
        for l in 0..LANES {
            for w in &mut s {
                w[l] = c.next_u64();
            }
            if (0..4).all(|w| s[w][l] == 0) {
                s[0][l] = 1; // the all-zero state is xoshiro's only fixed point
            }
        }
        Self {
            s,
            buf: [0; BUF],
            pos: BUF,
        }
    }

    crate::simd::avx2_dispatch! {
        /// Generates the next 32 words into the buffer: four steps of lane 0, then of lane
        /// 1, … (each lane's state stays in registers for its four steps); the AVX2 build
        /// when the CPU has it ([`crate::simd`]; the same words bit for bit).
        #[inline(never)]
        fn refill(&mut self) => refill_avx2, refill_portable;
    }

    #[inline(always)]
    fn refill_portable(&mut self) {
        let buf = &mut self.buf;
        Self::generate(&mut self.s, |i, w| buf[i] = w);
        self.pos = 0;
    }

    /// Four steps of each of the eight lanes; `emit(i, word)` for `i = 0..32`.
    #[inline(always)]
    fn generate(state: &mut [[u64; LANES]; 4], mut emit: impl FnMut(usize, u64)) {
        for l in 0..LANES {
            let (mut s0, mut s1, mut s2, mut s3) =
                (state[0][l], state[1][l], state[2][l], state[3][l]);
            for r in 0..BUF / LANES {
                emit(
                    l * (BUF / LANES) + r,
                    s0.wrapping_add(s3).rotate_left(23).wrapping_add(s0),
                );
                let t = s1 << 17;
                s2 ^= s0;
                s3 ^= s1;
                s1 ^= s2;
                s0 ^= s3;
                s2 ^= t;
                s3 = s3.rotate_left(45);
            }
            state[0][l] = s0;
            state[1][l] = s1;
            state[2][l] = s2;
            state[3][l] = s3;
        }
    }

    /// Next 64 random bits.
    #[inline(always)]
    pub fn next_u64(&mut self) -> u64 {
        if self.pos >= BUF {
            self.refill();
        }
        let v = self.buf[self.pos];
        self.pos += 1;
        v
    }

    /// Fills `out` with the next `out.len()` words of the stream (the same words
    /// `out.len()` calls of [`Rng::next_u64`] would give).
    pub fn fill_u64(&mut self, out: &mut [u64]) {
        let mut out = out;
        while !out.is_empty() {
            if self.pos >= BUF {
                self.refill();
            }
            let m = (BUF - self.pos).min(out.len());
            let (head, tail) = out.split_at_mut(m);
            head.copy_from_slice(&self.buf[self.pos..self.pos + m]);
            self.pos += m;
            out = tail;
        }
    }

    crate::simd::avx2_dispatch! {
        /// Fills `out` with uniforms on `[0, 1)` (the values `out.len()` calls of
        /// [`Rng::uniform`] would give).
        ///
        /// On x86-64 CPUs with AVX2 (detected at run time, [`crate::simd::avx2_available`])
        /// the same code runs compiled for AVX2: four 64-bit lanes per vector operation
        /// instead of two, the same words and values bit for bit.
        #[inline]
        pub fn fill_uniform(&mut self, out: &mut [f64]) => fill_uniform_avx2, fill_uniform_portable;
    }

    /// The bulk fill for any CPU (the reference the AVX2 build must equal).
    #[inline(always)]
    fn fill_uniform_portable(&mut self, out: &mut [f64]) {
        let mut out = out;
        // Drain the buffer first, then generate whole blocks straight into `out`.
        if self.pos < BUF {
            let m = (BUF - self.pos).min(out.len());
            let (head, tail) = out.split_at_mut(m);
            for (o, &u) in head.iter_mut().zip(&self.buf[self.pos..self.pos + m]) {
                *o = u64_to_unit(u);
            }
            self.pos += m;
            out = tail;
        }
        let mut blocks = out.chunks_exact_mut(BUF);
        let mut words = [0u64; BUF];
        for block in &mut blocks {
            Self::generate(&mut self.s, |i, w| words[i] = w);
            // A separate pass so the conversion is vectorised.
            for (o, &w) in block.iter_mut().zip(&words) {
                *o = u64_to_unit(w);
            }
        }
        let rest = blocks.into_remainder();
        if !rest.is_empty() {
            self.refill();
            let m = rest.len();
            for (o, &u) in rest.iter_mut().zip(&self.buf[..m]) {
                *o = u64_to_unit(u);
            }
            self.pos = m;
        }
    }

    /// Uniform on `[0, 1)` (52 random bits).
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        u64_to_unit(self.next_u64())
    }

    /// `self.uniform() < p`, decided on the integer bits without the conversion: the same
    /// draw and the same outcome for every `p` (`u = m·2⁻⁵²` with `m` the top 52 bits, so
    /// `u < p ⟺ m < ⌈p·2⁵²⌉`; [`UnitThreshold`] holds `⌈p·2⁵²⌉`).
    #[inline]
    pub fn uniform_below(&mut self, p: UnitThreshold) -> bool {
        (self.next_u64() >> 12) < p.0
    }

    /// Uniform on `(0, 1]` (never 0: safe inside `ln(1/u)`).
    #[inline]
    pub fn uniform_open0(&mut self) -> f64 {
        u64_to_unit_open0(self.next_u64())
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
        polar_normal(|| self.uniform())
    }

    /// Fisher–Yates shuffle of `perm` in place.
    pub fn shuffle(&mut self, perm: &mut [usize]) {
        for i in (1..perm.len()).rev() {
            let j = self.below(i + 1);
            perm.swap(i, j);
        }
    }
}

/// Index in `0..n` from a uniform `u ∈ [0, 1)`: `⌊u n⌋` (for `u` a multiple of `2⁻⁵²`
/// the bias is below `n · 2⁻⁵²`).
#[inline(always)]
pub fn unit_to_index(u: f64, n: usize) -> usize {
    ((u * n as f64) as usize).min(n - 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bulk_equals_scalar() {
        let mut a = Rng::seed_from_u64(5);
        let mut b = a.clone();
        let _ = a.next_u64();
        let _ = b.next_u64();
        let mut v = vec![0.0; 77];
        a.fill_uniform(&mut v);
        for x in &v {
            assert_eq!(*x, b.uniform());
        }
        let mut w = vec![0u64; 45];
        a.fill_u64(&mut w);
        for x in &w {
            assert_eq!(*x, b.next_u64());
        }
    }

    /// The AVX2 build of the generator (used when this CPU has AVX2) and the portable one
    /// give the same words and uniforms, in the bulk fill and in the refill.
    #[test]
    fn avx2_path_equals_portable() {
        if !crate::simd::avx2_available() {
            eprintln!(
                "note: avx2_path_equals_portable skipped: the AVX2 path is not active here \
                 (no AVX2, or AUVLAB_PORTABLE=1)"
            );
            return;
        }
        for seed in [0, 1, 77] {
            let mut a = Rng::seed_from_u64(seed);
            let mut b = a.clone();
            for len in [1usize, 31, 32, 33, 100, 4500] {
                let mut x = vec![0.0; len];
                let mut y = vec![0.0; len];
                a.fill_uniform(&mut x);
                b.fill_uniform_portable(&mut y);
                assert_eq!(x, y, "seed {seed} len {len}");
                a.refill();
                b.refill_portable();
                assert_eq!(a, b);
            }
        }
    }

    /// `uniform_below(UnitThreshold::new(p))` is `uniform() < p` for every draw.
    #[test]
    fn uniform_below_is_the_comparison() {
        let ps = [
            0.0,
            -0.5,
            1.0,
            1.5,
            0.5,
            1.0 / 30.0,
            0.9,
            1e-300,
            f64::MIN_POSITIVE / 4.0,
            1.0 - f64::EPSILON,
            f64::NAN,
        ];
        let mut a = Rng::seed_from_u64(3);
        let mut b = a.clone();
        // Two p in three are the next draw itself (u < u must be false).
        for i in 0..200_000 {
            let p = if i % 3 == 0 {
                ps[i % ps.len()]
            } else {
                b.clone().uniform()
            };
            assert_eq!(
                a.uniform_below(UnitThreshold::new(p)),
                b.uniform() < p,
                "p = {p}"
            );
        }
        assert_eq!(UnitThreshold::new(0.25).0, 1 << 50);
    }

    #[test]
    fn lane_zero_is_reference_xoshiro() {
        // Lane 0 must be the reference xoshiro256++ seeded with ChaCha8 outputs 0..3.
        let mut c = ChaCha8Rng::seed_from_u64(9);
        let mut bytes = [0u8; 32];
        for chunk in bytes.chunks_exact_mut(8) {
            chunk.copy_from_slice(&c.next_u64().to_le_bytes());
        }
        let mut x = rand_xoshiro::Xoshiro256PlusPlus::from_seed(bytes);
        let mut r = Rng::seed_from_u64(9);
        let mut w = vec![0u64; 64];
        r.fill_u64(&mut w);
        for r in 0..4 {
            assert_eq!(w[r], x.next_u64());
        }
        for r in 0..4 {
            assert_eq!(w[BUF + r], x.next_u64());
        }
    }

    #[test]
    fn uniform_ranges() {
        assert_eq!(u64_to_unit(0), 0.0);
        assert!(u64_to_unit(u64::MAX) < 1.0);
        assert_eq!(u64_to_unit_open0(u64::MAX), 2.0 - (2.0 - f64::EPSILON));
        assert_eq!(u64_to_unit_open0(0), 1.0);
        assert!(u64_to_unit_open0(u64::MAX) > 0.0);
        let mut r = Rng::seed_from_u64(1);
        let mut v = vec![0.0; 100_000];
        r.fill_uniform(&mut v);
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        assert!((mean - 0.5).abs() < 0.005, "{mean}");
        assert!(v.iter().all(|&x| (0.0..1.0).contains(&x)));
    }
}
