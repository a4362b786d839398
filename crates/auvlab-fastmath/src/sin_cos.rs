//! Scalar sine and cosine together: fdlibm's kernels behind a one-step reduction.

use crate::round_to_int;

/// Largest |x| that [`sin_cos`] reduces itself; beyond it (and for NaN and ±∞) it returns
/// [`f64::sin_cos`].
pub const SIN_COS_ARG_MAX: f64 = 1.0e5;

/// (sin x, cos x) without a libm call for |x| ≤ [`SIN_COS_ARG_MAX`]; beyond it, and for
/// non-finite x, [`f64::sin_cos`].
///
/// Method (fdlibm's `__kernel_sin` and `__kernel_cos`, Sun Microsystems 1993): n = round(2x/π)
/// by the 1.5·2⁵² rounding; r = (x − n·π/2₁) − n·π/2₁ₜ with π/2₁ of 33 significant bits (n·π/2₁
/// exact for |n| < 2²⁰); the degree-13 odd sine and degree-14 even cosine polynomials on
/// |r| ≤ π/4 with fdlibm's Remez coefficients (and its 1 − r²/2 split for the cosine); the
/// quadrant n mod 4 swaps and negates. fdlibm's own `sin`/`cos` add the tail of the reduced
/// argument to the polynomials, which this one-step reduction does not have; the accuracy is
/// therefore stated in absolute terms.
///
/// Accuracy (the crate's accuracy table, asserted by `tests/accuracy.rs`): absolute error
/// ≤ 2.3e-16 against `f64::sin_cos` and against `libm` over |x| ≤ [`SIN_COS_ARG_MAX`],
/// about 1 ulp of a result near ±1.
///
/// Edge cases: sin_cos(±0) = (+0, 1) (the sine of −0 is +0, where `f64::sin` keeps −0);
/// subnormal x gives (x, 1) to within the bound; NaN and ±∞ give NaN (through
/// `f64::sin_cos`).
// fdlibm's constants are quoted with all the digits it prints.
#[allow(clippy::excessive_precision)]
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() > SIN_COS_ARG_MAX || x.is_nan() {
        return x.sin_cos();
    }
    const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;
    const PIO2_1: f64 = 1.570_796_326_734_125_614_17e0;
    const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11;
    const S1: f64 = -1.666_666_666_666_663_243_48e-1;
    const S2: f64 = 8.333_333_333_322_489_461_24e-3;
    const S3: f64 = -1.984_126_982_985_794_931_34e-4;
    const S4: f64 = 2.755_731_370_707_006_767_89e-6;
    const S5: f64 = -2.505_076_025_340_686_341_95e-8;
    const S6: f64 = 1.589_690_995_211_550_102_21e-10;
    const C1: f64 = 4.166_666_666_666_660_190_37e-2;
    const C2: f64 = -1.388_888_888_887_410_957_49e-3;
    const C3: f64 = 2.480_158_728_947_672_941_78e-5;
    const C4: f64 = -2.755_731_435_139_066_330_35e-7;
    const C5: f64 = 2.087_572_321_298_174_827_90e-9;
    const C6: f64 = -1.135_964_755_778_819_482_65e-11;
    let (n, bits) = round_to_int(x * TWO_OVER_PI);
    let quadrant = bits & 3;
    let r = (x - n * PIO2_1) - n * PIO2_1T;
    let z = r * r;
    let z2 = z * z;
    // sin r = r + r³(S1 + z(S2 + …)), split for a shorter dependency chain.
    let ps = (S2 + z * S3) + z2 * ((S4 + z * S5) + z2 * S6);
    let sin_r = r + (z * r) * (S1 + z * ps);
    // cos r = w + (((1 − w) − z/2) + z·z·C(z)) with w = 1 − z/2.
    let pc = (C1 + z * C2) + z2 * ((C3 + z * C4) + z2 * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let cos_r = w + (((1.0 - w) - hz) + z * (z * pc));
    let (s, c) = if quadrant & 1 == 0 {
        (sin_r, cos_r)
    } else {
        (cos_r, -sin_r)
    };
    if quadrant & 2 == 0 { (s, c) } else { (-s, -c) }
}
