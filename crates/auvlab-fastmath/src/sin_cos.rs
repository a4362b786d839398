//! Scalar sine and cosine together: fdlibm's kernels behind a one-step reduction.

use crate::real::Mask as _;
use crate::{ROUND, Real};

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
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    sin_cos_lanes(x)
}

/// [`sin_cos`] of every lane (`f64`, or four arguments in [`crate::F64x4`]): the same
/// kernel, one operation over the lanes at each step, the quadrant's swaps and negations as
/// selects; a lane beyond [`SIN_COS_ARG_MAX`] or NaN gets [`f64::sin_cos`]. Each lane has the
/// bits of the `f64` call.
// fdlibm's constants are quoted with all the digits it prints.
#[allow(clippy::excessive_precision)]
#[inline(always)]
pub fn sin_cos_lanes<T: Real>(x: T) -> (T, T) {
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
    let s = T::splat;
    let outside = x.abs().gt(s(SIN_COS_ARG_MAX)) | x.is_nan();
    if outside.any() {
        return outside_lanes(x);
    }
    // n = round(2x/π) by the 1.5·2⁵² rounding; the sum's low bits hold n mod 4.
    let sum = x * s(TWO_OVER_PI) + s(ROUND);
    let n = sum - s(ROUND);
    let r = (x - n * s(PIO2_1)) - n * s(PIO2_1T);
    let z = r * r;
    let z2 = z * z;
    // sin r = r + r³(S1 + z(S2 + …)), split for a shorter dependency chain.
    let ps = (s(S2) + z * s(S3)) + z2 * ((s(S4) + z * s(S5)) + z2 * s(S6));
    let sin_r = r + (z * r) * (s(S1) + z * ps);
    // cos r = w + (((1 − w) − z/2) + z·z·C(z)) with w = 1 − z/2.
    let pc = (s(C1) + z * s(C2)) + z2 * ((s(C3) + z * s(C4)) + z2 * (s(C5) + z * s(C6)));
    let hz = s(0.5) * z;
    let w = s(1.0) - hz;
    let cos_r = w + (((s(1.0) - w) - hz) + z * (z * pc));
    // Quadrant n mod 4: odd swaps (sin, cos) → (cos, −sin), 2 and 3 negate both.
    let odd = sum.bit_set(0);
    let (sn, cs) = (T::select(odd, cos_r, sin_r), T::select(odd, -sin_r, cos_r));
    let negate = sum.bit_set(1);
    (T::select(negate, -sn, sn), T::select(negate, -cs, cs))
}

/// [`sin_cos_lanes`] where some lane is beyond [`SIN_COS_ARG_MAX`] or NaN: lane by lane, the
/// kernel or [`f64::sin_cos`]. Out of line and cold, so that the fallback's libm calls are
/// never hoisted above the guard into the common path.
#[cold]
#[inline(never)]
fn outside_lanes<T: Real>(x: T) -> (T, T) {
    let mut out = (T::zero(), T::zero());
    for i in 0..T::LANES {
        let v = x.lane(i);
        let (sv, cv) = if v.abs() > SIN_COS_ARG_MAX || v.is_nan() {
            v.sin_cos()
        } else {
            sin_cos_lanes(v)
        };
        out.0.set_lane(i, sv);
        out.1.set_lane(i, cv);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::F64x4;

    /// Every lane of `sin_cos_lanes` is `sin_cos` of that lane, bit for bit, also where
    /// other lanes take the fallback.
    #[test]
    fn lanes_are_the_scalar_kernel_bit_for_bit() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let special = [
            0.0,
            -0.0,
            f64::MIN_POSITIVE / 4.0,
            std::f64::consts::FRAC_PI_4,
            -std::f64::consts::FRAC_PI_2,
            SIN_COS_ARG_MAX,
            -SIN_COS_ARG_MAX,
            SIN_COS_ARG_MAX * 1.5,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e300,
        ];
        let mut checked = 0;
        for k in 0..200_000 {
            let xs: [f64; 4] = std::array::from_fn(|i| {
                let u = (next() >> 11) as f64 / (1u64 << 53) as f64;
                match (k + i) % 97 {
                    0 => special[(next() % special.len() as u64) as usize],
                    1..=60 => 8.0 * (u - 0.5),
                    _ => 2.0 * SIN_COS_ARG_MAX * (u - 0.5),
                }
            });
            let (s, c) = sin_cos_lanes(F64x4::from_fn(|i| xs[i]));
            for (i, &x) in xs.iter().enumerate() {
                let (es, ec) = sin_cos(x);
                assert_eq!(s.lane(i).to_bits(), es.to_bits(), "sin {x:e}");
                assert_eq!(c.lane(i).to_bits(), ec.to_bits(), "cos {x:e}");
                checked += 1;
            }
        }
        assert_eq!(checked, 800_000);
        // The fallback is f64::sin_cos (bits), the kernel keeps sin(−0) = +0.
        let (s, c) = sin_cos(2e5);
        assert_eq!((s.to_bits(), c.to_bits()), {
            let (a, b) = 2e5_f64.sin_cos();
            (a.to_bits(), b.to_bits())
        });
        assert_eq!(sin_cos(-0.0).0.to_bits(), 0.0_f64.to_bits());
    }
}
