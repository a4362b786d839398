//! Lane-wise sine and 2^u: one statement over all lanes of a fixed-size array, so that LLVM
//! packs the loops into SIMD at the baseline x86-64 target (SSE2, two doubles per
//! instruction). Both polynomials are evaluated by Estrin's scheme: the per-lane dependency
//! chain, not the operation count, bounds the speed of the callers' component loops.

// Lane-wise index loops are deliberate: they are what the vectoriser packs.
#![allow(clippy::needless_range_loop)]

use crate::round_to_int;
use std::f64::consts::FRAC_1_PI;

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

/// Largest |x| for [`sin_lanes`]: 2²¹·π·0.99, so that n·π_hi is exact and the reduction adds
/// no error (|n| < 2²¹). Callers bound their arguments once per call and use
/// [`sin_std_lanes`] beyond.
pub const SIN_LANES_ARG_MAX: f64 = 6.5e6;

/// sin x of N arguments, |x| ≤ [`SIN_LANES_ARG_MAX`].
///
/// Method: half-period reduction n = round(x/π) by the 1.5·2⁵² rounding, with a two-part π
/// (x − nπ exact to about 1e-19 in the kernel's range); sin x = (−1)ⁿ sin r with
/// r ∈ [−π/2, π/2], and sin r = r·q(r²), q a degree-7 near-minimax polynomial (a Chebyshev
/// fit made for this kernel, |error| ≤ 4.5e-16 on [−π/2, π/2]), evaluated by Estrin's scheme.
/// Straight-line IEEE arithmetic (no FMA, no table, no branch): the result depends only on
/// the argument, never on the CPU or the lane it sits in.
///
/// Accuracy (the crate's accuracy table, asserted by `tests/accuracy.rs`): absolute error
/// ≤ 1e-15 against `f64::sin` and against `libm` for |x| ≤ [`SIN_LANES_ARG_MAX`].
///
/// Edge cases: ±0 gives ±0 and a subnormal x gives x; larger arguments are not clamped (the
/// result stays in [−1, 1] but loses accuracy, route them to [`sin_std_lanes`]); NaN and ±∞
/// give NaN.
#[inline(always)]
pub fn sin_lanes<const N: usize>(x: [f64; N]) -> [f64; N] {
    let mut r = [0.0; N];
    let mut sign = [0u64; N];
    for j in 0..N {
        let (n, bits) = round_to_int(x[j] * FRAC_1_PI);
        // The parity of n (the low bit of the rounding sum) is the sign flip of
        // sin(x) = (−1)ⁿ sin(x − nπ).
        sign[j] = bits << 63;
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

/// [`f64::sin`] of N arguments: the exact path for arguments beyond [`SIN_LANES_ARG_MAX`] (or
/// NaN), kept out of line so that the callers' fast loop stays small.
#[cold]
#[inline(never)]
pub fn sin_std_lanes<const N: usize>(x: [f64; N]) -> [f64; N] {
    x.map(f64::sin)
}

/// Smallest u for [`exp2_neg_lanes`] (2^u stays a normal number).
pub const EXP2_ARG_MIN: f64 = -1020.0;

/// 2^u of N arguments u ∈ [[`EXP2_ARG_MIN`], 0]; the caller guarantees the range (no NaN;
/// checked by a debug assertion only).
///
/// Method: 2^u = 2ⁿ·2ᶠ with n = round(u) by the 1.5·2⁵² rounding and f = u − n ∈ [−½, ½]
/// (exact); 2ᶠ by a degree-10 near-minimax polynomial with p(0) = 1 exactly (a Chebyshev fit
/// made for this kernel, relative error ≤ 7.8e-16), evaluated by Estrin's scheme; n is
/// added to the exponent bits. For e^{−kz} a caller passes u = −(k·log₂e)·z with k·log₂e
/// computed once, whose own rounding adds about 1.1e-16·|u| of relative error.
///
/// Accuracy (the crate's accuracy table, asserted by `tests/accuracy.rs`): relative error
/// ≤ 1e-15 against `f64::exp2` and against `libm` on [[`EXP2_ARG_MIN`], 0].
///
/// Edge cases: ±0 and a subnormal u give exactly 1; outside the range the result is not
/// meaningful (wrong exponent), which a debug build reports by panicking.
#[inline(always)]
pub fn exp2_neg_lanes<const N: usize>(u: [f64; N]) -> [f64; N] {
    let mut f = [0.0; N];
    let mut scale = [0u64; N];
    for j in 0..N {
        debug_assert!((EXP2_ARG_MIN..=0.0).contains(&u[j]), "2^u for u = {}", u[j]);
        let (n, bits) = round_to_int(u[j]);
        f[j] = u[j] - n; // exact, in [−½, ½]
        // n in two's complement in the low bits of the rounding sum; shifted into the
        // exponent field.
        scale[j] = bits << 52;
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn split_pi_is_exact_enough() {
        assert_eq!(PI_HI.to_bits() & 0x1F_FFFF, 0, "PI_HI has at most 32 bits");
        assert_eq!(PI_HI + PI_LO, PI);
        // Up to SIN_LANES_ARG_MAX the reduction is exact: |n| < 2²¹.
        assert!(SIN_LANES_ARG_MAX * FRAC_1_PI < (1u64 << 21) as f64);
    }
}
