//! e^x for x ≤ 0, scalar and branch-free: fdlibm's `__ieee754_exp` without its branches.

use crate::{ROUND, Real};

/// Below this argument [`exp_nonpositive`] returns 0 (e^−708 ≈ 3.3e-308, the last value
/// before the result would become subnormal).
pub const EXP_ARG_MIN: f64 = -708.0;

// fdlibm's constants are quoted with all the digits it prints.
#[allow(clippy::excessive_precision)]
const LN2_HI: f64 = 6.931_471_803_691_238_164_90e-1;
#[allow(clippy::excessive_precision)]
const LN2_LO: f64 = 1.908_214_929_270_587_700_02e-10;
const INV_LN2: f64 = std::f64::consts::LOG2_E;
#[allow(clippy::excessive_precision)]
const P1: f64 = 1.666_666_666_666_660_190_37e-1;
#[allow(clippy::excessive_precision)]
const P2: f64 = -2.777_777_777_701_559_338_42e-3;
#[allow(clippy::excessive_precision)]
const P3: f64 = 6.613_756_321_437_934_361_17e-5;
#[allow(clippy::excessive_precision)]
const P4: f64 = -1.653_390_220_546_525_153_90e-6;
#[allow(clippy::excessive_precision)]
const P5: f64 = 4.138_136_797_057_238_460_39e-8;

/// e^x for x ≤ 0 without a call, a table or a data-dependent branch, so that a loop over an
/// array of arguments compiles to packed SSE2 code at the baseline x86-64 target.
///
/// Method (fdlibm's `__ieee754_exp`, Sun Microsystems 1993, with its Remez coefficients):
/// k = round(x/ln 2) by the 1.5·2⁵² rounding; r = hi − lo with hi = x − k·ln2_hi (exact:
/// ln2_hi has 32 significant bits) and lo = k·ln2_lo; e^r = 1 − ((lo − r·c/(2 − c)) − hi) with
/// c = r − r²(P1 + r²(P2 + … + r²P5)), |r| ≤ ½ ln 2; the result is scaled by 2ᵏ built in the
/// exponent bits. fdlibm states an error below 1 ulp for this kernel.
///
/// Accuracy (the crate's accuracy table, asserted by `tests/accuracy.rs`): relative error
/// ≤ 2.3e-16 (1 ulp) against `f64::exp` and against `libm` on [[`EXP_ARG_MIN`], 0].
///
/// Edge cases: ±0 and subnormal x give exactly 1; x < [`EXP_ARG_MIN`] (−∞ included) gives
/// exactly 0 (the true value is below 3.3e-308); positive x is clamped to 0 and gives 1;
/// NaN gives NaN.
///
/// Generic over the lane type ([`Real`]: `f64`, or four arguments in [`crate::F64x4`], each
/// lane the bits of the `f64` call): one kernel, whose every step is one operation over the
/// lanes (the scaling step [`Real::pow2_of_rounding_sum`] included), so that four lanes run
/// as four-wide instructions where the CPU has them.
#[inline(always)]
pub fn exp_nonpositive<T: Real>(x: T) -> T {
    let s = T::splat;
    let xc = x.clamp(EXP_ARG_MIN, 0.0);
    // round_to_int, over the lanes.
    let sum = xc * s(INV_LN2) + s(ROUND);
    let k = sum - s(ROUND);
    let hi = xc - k * s(LN2_HI);
    let lo = k * s(LN2_LO);
    let r = hi - lo;
    let t = r * r;
    // The degree-5 polynomial in t split in two halves: a shorter dependency chain.
    let t2 = t * t;
    let p = (s(P1) + t * s(P2)) + t2 * ((s(P3) + t * s(P4)) + t2 * s(P5));
    let c = r - t * p;
    let y = s(1.0) - ((lo - (r * c) / (s(2.0) - c)) - hi);
    // 2^k from the low bits of the rounding sum (k ∈ [−1022, 0]): (k << 52) + bias.
    let v = y * T::pow2_of_rounding_sum(sum);
    T::select(x.lt(s(EXP_ARG_MIN)), T::zero(), v)
}
