//! Branch-free, lane-wise sine and 2^x for the per-step wave and uncertainty sums.
//!
//! The wave load of paper eqs. (4)–(5) needs one sine (and, with depth attenuation, one
//! exponential)
//! per spectral component at every RK4 stage, the lumped uncertainty one sine per axis. The
//! standard library's `sin`/`exp` are accurate but branch on the argument and are scalar
//! library calls; these kernels are straight-line IEEE arithmetic (no FMA, no table, no
//! branch), written one statement over all lanes of a fixed-size array so that LLVM packs
//! them into SIMD at the baseline x86-64 target (SSE2, two doubles per instruction).
//! The results depend only on the inputs, never on the CPU, the lane a value sits in or the
//! thread count: every operation is a correctly rounded IEEE operation in a fixed order.
//!
//! * [`sin_lanes`]: half-period reduction n = round(x/π) with a two-part π (x − nπ exact to
//!   ~1e-19 for |x| ≤ 6.5e6, the kernel's range; callers route larger arguments to
//!   `f64::sin`), sin x = (−1)ⁿ sin r, r ∈ [−π/2, π/2], and a degree-15 odd
//!   near-minimax polynomial (Chebyshev fit in r², |error| ≤ 4.5e-16 on [−π/2, π/2]).
//!   Both polynomials are evaluated by Estrin's scheme: the per-lane dependency chain, not
//!   the operation count, is what bounds the speed of the component loops.
//!   Measured against `f64::sin`: |error| < 1e-15 for |x| ≤ 6.5e6 (tests).
//! * [`exp2_neg_lanes`]: 2^u for u ∈ [−1020, 0] as 2ⁿ·2ᶠ, n = round(u), f ∈ [−½, ½], 2ᶠ by
//!   a degree-10 near-minimax polynomial with p(0) = 1 exactly (relative error ≤ 7.8e-16),
//!   2ⁿ added to the exponent bits. Used for e^{−kz} = 2^{−(k·log₂e)·z} with k·log₂e
//!   precomputed per component (relative error < 1e-15 + 1.1e-16·k z against `f64::exp`,
//!   tests).
//!
//! An angle-addition recurrence would be cheaper still, but `environment` is a pure
//! function of arbitrary (t, state) and RK4 evaluates it out of order; the kernels keep it so.

// Lane-wise index loops are deliberate: they are what the vectoriser packs.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::FRAC_1_PI;

/// 1.5 · 2⁵²: adding and subtracting it rounds a double of magnitude < 2⁵¹ to an integer,
/// which is then held in the low mantissa bits of the sum.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;
/// π to 32 significant bits (n·PI_HI exact for |n| < 2²¹) and the rest.
const PI_HI: f64 = 3.141_592_653_468_251_2;
const PI_LO: f64 = 1.215_420_101_301_238_4e-10;

/// sin r / r = Σ c_k r^{2k} on [−π/2, π/2], highest power first (Chebyshev fit, 8 terms).
const SIN_COEF: [f64; 8] = [
    -7.374_387_503_862_757e-13,
    1.604_816_831_816_564_3e-10,
    -2.505_188_194_671_259e-8,
    2.755_731_660_907_367_3e-6,
    -1.984_126_982_486_189_7e-4,
    8.333_333_333_282_756e-3,
    -1.666_666_666_666_607_2e-1,
    0.999_999_999_999_999_9,
];

/// 2ᶠ on [−½, ½], highest power first: 1 + f·(Chebyshev fit of (2ᶠ − 1)/f), so that
/// 2⁰ = 1 exactly; degree 10, relative error 7.8e-16.
const EXP2_COEF: [f64; 11] = [
    7.070_977_866_508_138e-9,
    1.020_590_541_376_559_5e-7,
    1.321_545_163_322_143_4e-6,
    1.525_267_292_485_073_7e-5,
    1.540_353_042_477_652_9e-4,
    1.333_355_820_079_459_2e-3,
    9.618_129_107_618_665e-3,
    5.550_410_866_465_167e-2,
    2.402_265_069_591_007_5e-1,
    6.931_471_805_599_462e-1,
    1.0,
];

/// Largest |x| for [`sin_lanes`]: 2²¹·π·0.99, so that n·PI_HI is exact and the reduction
/// adds no error (|n| < 2²¹). Callers bound their arguments once per call (|ϑ| ≤
/// max ω·|t| + max k·|ξ| + 2π: t up to ~1.2e6 s for the paper's sea) and use
/// [`sin_std_lanes`] beyond.
pub(crate) const SIN_ARG_MAX: f64 = 6.5e6;

/// sin x of N arguments, |x| ≤ [`SIN_ARG_MAX`] (see the module documentation for the method
/// and accuracy). No clamp: larger arguments are the caller's to route to [`sin_std_lanes`].
#[inline(always)]
pub(crate) fn sin_lanes<const N: usize>(x: [f64; N]) -> [f64; N] {
    let mut r = [0.0; N];
    let mut sign = [0u64; N];
    for j in 0..N {
        let t = x[j] * FRAC_1_PI + ROUND_MAGIC;
        let n = t - ROUND_MAGIC;
        // The parity of n (the low bit of t) is the sign flip of sin(x) = (−1)ⁿ sin(x − nπ).
        sign[j] = t.to_bits() << 63;
        r[j] = (x[j] - n * PI_HI) - n * PI_LO;
    }
    // q(w) = Σ c_k w^{7−k}, w = r², by Estrin's scheme: a chain of 3 multiply-adds instead of
    // Horner's 7 (the lanes' latency, not the operation count, bounds the speed).
    let c = &SIN_COEF;
    let mut out = [0.0; N];
    for j in 0..N {
        let w = r[j] * r[j];
        let w2 = w * w;
        let w4 = w2 * w2;
        let p01 = c[0] * w + c[1];
        let p23 = c[2] * w + c[3];
        let p45 = c[4] * w + c[5];
        let p67 = c[6] * w + c[7];
        let q = (p01 * w2 + p23) * w4 + (p45 * w2 + p67);
        out[j] = f64::from_bits((r[j] * q).to_bits() ^ sign[j]);
    }
    out
}

/// [`f64::sin`] of N arguments: the exact path for arguments beyond [`SIN_ARG_MAX`] (or NaN).
#[cold]
#[inline(never)]
pub(crate) fn sin_std_lanes<const N: usize>(x: [f64; N]) -> [f64; N] {
    x.map(f64::sin)
}

/// Smallest u for [`exp2_neg_lanes`] (2^u stays a normal number).
pub(crate) const EXP2_ARG_MIN: f64 = -1020.0;

/// 2^u of N arguments u ∈ [[`EXP2_ARG_MIN`], 0]; the caller guarantees the range (no NaN).
#[inline(always)]
pub(crate) fn exp2_neg_lanes<const N: usize>(u: [f64; N]) -> [f64; N] {
    let mut f = [0.0; N];
    let mut scale = [0u64; N];
    for j in 0..N {
        debug_assert!((EXP2_ARG_MIN..=0.0).contains(&u[j]), "2^u for u = {}", u[j]);
        let t = u[j] + ROUND_MAGIC;
        f[j] = u[j] - (t - ROUND_MAGIC); // exact, in [−½, ½]
        // n in two's complement in the low bits of t; shifted into the exponent field.
        scale[j] = t.to_bits() << 52;
    }
    // p(f) = Σ e_k f^{10−k} by Estrin's scheme (a chain of 4 multiply-adds instead of 10).
    let e = &EXP2_COEF;
    let mut out = [0.0; N];
    for j in 0..N {
        let f1 = f[j];
        let f2 = f1 * f1;
        let f4 = f2 * f2;
        let f8 = f4 * f4;
        let q0 = e[9] * f1 + e[10];
        let q1 = e[7] * f1 + e[8];
        let q2 = e[5] * f1 + e[6];
        let q3 = e[3] * f1 + e[4];
        let q4 = e[1] * f1 + e[2];
        let p = ((q1 * f2 + q0) + (q3 * f2 + q2) * f4) + (e[0] * f2 + q4) * f8;
        // p ∈ [0.7, 1.42] and n ≥ −1020: adding n to the exponent stays a normal number.
        out[j] = f64::from_bits(p.to_bits().wrapping_add(scale[j]));
    }
    out
}

/// One-lane sine as the callers use it: [`sin_lanes`] within [`SIN_ARG_MAX`], else `f64::sin`.
#[cfg(test)]
pub(crate) fn sin(x: f64) -> f64 {
    if x.abs() <= SIN_ARG_MAX {
        sin_lanes([x])[0]
    } else {
        sin_std_lanes([x])[0]
    }
}

/// e^x for x ≤ 0 through [`exp2_neg_lanes`] (as the depth attenuation uses it).
#[cfg(test)]
pub(crate) fn exp_neg(x: f64) -> f64 {
    exp2_neg_lanes([(x.min(0.0) * std::f64::consts::LOG2_E).max(EXP2_ARG_MIN)])[0]
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn split_pi_is_exact_enough() {
        assert_eq!(PI_HI.to_bits() & 0x1F_FFFF, 0, "PI_HI has at most 32 bits");
        assert_eq!(PI_HI + PI_LO, PI);
    }

    #[test]
    fn sin_matches_std() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut worst: f64 = 0.0;
        for i in 0..400_000 {
            let span = [1.0, 10.0, 1e3, 1e4][i % 4];
            let x: f64 = rng.random_range(-span..span);
            worst = worst.max((sin(x) - x.sin()).abs());
        }
        assert!(worst < 1e-15, "worst sin error {worst:e}");
        for x in [
            0.0, FRAC_PI_2, -FRAC_PI_2, PI, -PI, 1e-300, -1e-300, 5e6, -6.5e6,
        ] {
            assert!((sin(x) - x.sin()).abs() < 1e-15, "x = {x}");
        }
        assert_eq!(sin(0.0), 0.0);
        // Far arguments stay close, huge ones bounded and finite.
        assert!((sin(5e7) - 5e7f64.sin()).abs() < 1e-8);
        for x in [1e300, -1e300, 1e17, f64::MAX] {
            assert!(sin(x).is_finite() && sin(x).abs() <= 1.0 + 1e-15, "x = {x}");
        }
        assert!(sin(f64::NAN).is_nan());
        // Up to SIN_ARG_MAX the reduction is exact.
        assert!(SIN_ARG_MAX * FRAC_1_PI < (1u64 << 21) as f64);
        for i in 0..100_000 {
            let x: f64 = rng.random_range(-1.0..1.0) * [1e4, 1e5, 1e6, SIN_ARG_MAX][i % 4];
            let err = (sin_lanes([x])[0] - x.sin()).abs();
            assert!(err <= 1e-15, "x = {x}: {err:e}");
        }
        // Lane position does not matter.
        for k in 0..1000 {
            let x = [
                k as f64 * 0.731 - 300.0,
                k as f64 * 17.3,
                -(k as f64) * 3.1,
                k as f64 * 1e-3,
                k as f64 * -1234.5,
                k as f64 * PI,
            ];
            let v = sin_lanes(x);
            for j in 0..x.len() {
                assert_eq!(v[j].to_bits(), sin(x[j]).to_bits());
            }
        }
    }

    #[test]
    fn exp_matches_std() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let mut worst: f64 = 0.0;
        for i in 0..400_000 {
            let span = [1.0, 40.0, 700.0][i % 3];
            let x: f64 = rng.random_range(-span..0.0);
            let e = x.exp();
            // The rounding of x·log₂e contributes up to ~1.1e-16·|x| by itself.
            worst = worst.max(((exp_neg(x) - e) / e).abs() / (1.0 + 0.25 * x.abs()));
        }
        assert!(worst < 1e-15, "worst scaled exp relative error {worst:e}");
        for x in [0.0f64, -0.5, -1.0, -1e-300, -36.0] {
            let e = x.exp();
            assert!(((exp_neg(x) - e) / e).abs() < 5e-15, "x = {x}");
        }
        assert_eq!(exp_neg(0.0), 1.0);
        assert_eq!(exp_neg(3.0), 1.0);
        assert!(exp_neg(-1e9) > 0.0 && exp_neg(-1e9) < 1e-300);
        let u = [-0.3, -7.9, -1000.0, -0.0];
        let v = exp2_neg_lanes(u);
        for j in 0..u.len() {
            assert_eq!(v[j].to_bits(), exp2_neg_lanes([u[j]])[0].to_bits());
        }
    }
}
