//! Branch-free sine and exponential for the per-step wave sums.
//!
//! The wave load of eq. (4)–(5) needs one sine (and, with depth attenuation, one exponential)
//! per spectral component at every RK4 stage. The standard library's `sin` is accurate but
//! branches on the argument's size and does not vectorise; these kernels do a Cody–Waite
//! range reduction and a fixed polynomial, so a loop over components compiles to straight-line
//! (SIMD) code. Accuracy against `f64::sin` / `f64::exp` is checked by the tests (absolute
//! error below 1e-14 for |x| ≤ 1e4 rad; relative error of `exp` below 1e-14).

// Lane-wise index loops are deliberate: they are what the vectoriser packs.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::{FRAC_PI_2, LOG2_E, PI};

/// 1.5 · 2⁵²: adding and subtracting it rounds a double of magnitude < 2⁵¹ to an integer.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;
const INV_TWO_PI: f64 = 1.0 / std::f64::consts::TAU;
// 2π split in three parts (30 + 30 significant bits + remainder): n·C1 and n·C2 are exact
// for |n| < 2²³, i.e. arguments up to about 5e7 rad.
const TWO_PI_C1: f64 = 6.283185303211212;
const TWO_PI_C2: f64 = 3.968_374_316_654_088_6e-9;
const TWO_PI_C3: f64 = 2.068073192717642e-18;
// fdlibm's split of ln 2 (n·LN2_HI exact for |n| < 2²⁰).
const LN2_HI: f64 = 0.693_147_180_369_123_8;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;

/// sin x. Absolute error ≲ 2e-16 + |x|·1e-20 for |x| < 5e7; beyond that it degrades
/// gracefully (the result stays in [−1, 1]) and is never NaN for finite x.
#[cfg(test)]
#[inline(always)]
pub(crate) fn sin(x: f64) -> f64 {
    let n = (x * INV_TWO_PI + ROUND_MAGIC) - ROUND_MAGIC;
    let r = ((x - n * TWO_PI_C1) - n * TWO_PI_C2) - n * TWO_PI_C3; // r ∈ [−π, π]
    // sin r = sin(π − r) = sin(−π − r): fold onto [−π/2, π/2].
    let y = if r > FRAC_PI_2 {
        PI - r
    } else if r < -FRAC_PI_2 {
        -PI - r
    } else {
        r
    };
    // Only beyond |x| ≈ 1.4e16 (where the rounding trick fails) is y outside [−π/2, π/2];
    // the clamp keeps the result bounded and finite there.
    let y = y.clamp(-FRAC_PI_2, FRAC_PI_2);
    let y2 = y * y;
    // Taylor series to y²¹ (Horner in −y²): the remainder y²³/23! < 2e-18 on [−π/2, π/2].
    let mut q = 1.0 / 51_090_942_171_709_440_000.0;
    q = -(q * y2) + 1.0 / 121_645_100_408_832_000.0;
    q = -(q * y2) + 1.0 / 355_687_428_096_000.0;
    q = -(q * y2) + 1.0 / 1_307_674_368_000.0;
    q = -(q * y2) + 1.0 / 6_227_020_800.0;
    q = -(q * y2) + 1.0 / 39_916_800.0;
    q = -(q * y2) + 1.0 / 362_880.0;
    q = -(q * y2) + 1.0 / 5_040.0;
    q = -(q * y2) + 1.0 / 120.0;
    q = -(q * y2) + 1.0 / 6.0;
    q = -(q * y2) + 1.0;
    y * q
}

/// [`sin`] of N arguments, written lane-wise (every statement over all lanes) so that it
/// compiles to packed SIMD arithmetic; bit-identical to N calls of [`sin`].
#[inline(always)]
pub(crate) fn sin4<const N: usize>(x: [f64; N]) -> [f64; N] {
    let mut y = [0.0; N];
    for j in 0..N {
        let n = (x[j] * INV_TWO_PI + ROUND_MAGIC) - ROUND_MAGIC;
        let r = ((x[j] - n * TWO_PI_C1) - n * TWO_PI_C2) - n * TWO_PI_C3;
        let f = if r > FRAC_PI_2 {
            PI - r
        } else if r < -FRAC_PI_2 {
            -PI - r
        } else {
            r
        };
        y[j] = f.clamp(-FRAC_PI_2, FRAC_PI_2);
    }
    let mut y2 = [0.0; N];
    for j in 0..N {
        y2[j] = y[j] * y[j];
    }
    let mut q = [SIN_COEF[0]; N];
    for &c in &SIN_COEF[1..] {
        for j in 0..N {
            q[j] = -(q[j] * y2[j]) + c;
        }
    }
    let mut out = [0.0; N];
    for j in 0..N {
        out[j] = y[j] * q[j];
    }
    out
}

/// 1/(2k+1)! for k = 10 … 0: sin y = y Σ (−y²)ᵏ/(2k+1)!.
const SIN_COEF: [f64; 11] = [
    1.0 / 51_090_942_171_709_440_000.0,
    1.0 / 121_645_100_408_832_000.0,
    1.0 / 355_687_428_096_000.0,
    1.0 / 1_307_674_368_000.0,
    1.0 / 6_227_020_800.0,
    1.0 / 39_916_800.0,
    1.0 / 362_880.0,
    1.0 / 5_040.0,
    1.0 / 120.0,
    1.0 / 6.0,
    1.0,
];

/// eˣ for x ≤ 0 (the depth attenuation e^{−kz}); x below −700 is treated as −700
/// (e⁻⁷⁰⁰ ≈ 1e-304). Relative error ≲ 3e-16.
#[inline(always)]
pub(crate) fn exp_neg(x: f64) -> f64 {
    let x = x.clamp(-700.0, 0.0);
    let t = x * LOG2_E + ROUND_MAGIC;
    let n = t - ROUND_MAGIC;
    let r = (x - n * LN2_HI) - n * LN2_LO; // |r| ≤ ln2/2
    // Taylor series to r¹³: the remainder r¹⁴/14! < 5e-18.
    let mut p = 1.0 / 6_227_020_800.0; // 1/13!
    p = p * r + 1.0 / 479_001_600.0;
    p = p * r + 1.0 / 39_916_800.0;
    p = p * r + 1.0 / 3_628_800.0;
    p = p * r + 1.0 / 362_880.0;
    p = p * r + 1.0 / 40_320.0;
    p = p * r + 1.0 / 5_040.0;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    p = p * r + 1.0;
    p = p * r + 1.0;
    // 2ⁿ from the integer held in the low mantissa bits of t (n ∈ [−1010, 0]).
    let n_int = (t.to_bits() as i64).wrapping_sub(ROUND_MAGIC.to_bits() as i64);
    let scale = f64::from_bits(((n_int + 1023) as u64) << 52);
    p * scale
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    #[test]
    fn sin_matches_std() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut worst: f64 = 0.0;
        for i in 0..200_000 {
            let span = [1.0, 10.0, 1e3, 1e4][i % 4];
            let x: f64 = rng.random_range(-span..span);
            worst = worst.max((sin(x) - x.sin()).abs());
        }
        assert!(worst < 1e-14, "worst sin error {worst:e}");
        for x in [0.0, FRAC_PI_2, -FRAC_PI_2, PI, -PI, 1e-300, 5e7] {
            assert!((sin(x) - x.sin()).abs() < 1e-9, "x = {x}");
        }
        for k in 0..1000 {
            let x = [
                k as f64 * 0.731 - 300.0,
                k as f64 * 17.3,
                -(k as f64) * 3.1,
                k as f64 * 1e-3,
            ];
            let v = sin4(x);
            for j in 0..4 {
                assert_eq!(v[j].to_bits(), sin(x[j]).to_bits());
            }
        }
        assert!(sin(1e300).is_finite() && sin(1e300).abs() <= 1.0 + 1e-15);
    }

    #[test]
    fn exp_matches_std() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let mut worst: f64 = 0.0;
        for _ in 0..200_000 {
            let x: f64 = rng.random_range(-700.0..0.0);
            let e = x.exp();
            worst = worst.max(((exp_neg(x) - e) / e).abs());
        }
        assert!(worst < 1e-14, "worst exp relative error {worst:e}");
        assert_eq!(exp_neg(0.0), 1.0);
        assert!(exp_neg(-1e9) > 0.0 && exp_neg(-1e9) < 1e-300);
        assert_eq!(exp_neg(3.0), 1.0);
    }
}
