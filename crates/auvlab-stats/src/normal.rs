//! The standard normal distribution, through `libm`'s complementary error function.
//!
//! `libm::erfc` (a port of FreeBSD's msun, error below 1 ulp) rather than statrs 0.19's
//! `erfc`, whose interval constants are truncated to 10 digits (relative error ≈ 1e-10,
//! too coarse for the studentized-range quadrature).

use libm::erfc;
use std::f64::consts::FRAC_1_SQRT_2;

/// `Φ(x)`, the standard normal CDF (`scipy.special.ndtr`), accurate in both tails.
pub(crate) fn cdf(x: f64) -> f64 {
    0.5 * erfc(-x * FRAC_1_SQRT_2)
}

/// `1 − Φ(x)`, the standard normal survival function (`scipy.special.ndtr(-x)`).
pub(crate) fn sf(x: f64) -> f64 {
    0.5 * erfc(x * FRAC_1_SQRT_2)
}

/// `φ(x)`, the standard normal density.
pub(crate) fn pdf(x: f64) -> f64 {
    const INV_SQRT_2PI: f64 = 0.398_942_280_401_432_7;
    INV_SQRT_2PI * (-0.5 * x * x).exp()
}

/// Two-sided p-value `2·(1 − Φ(|z|))`, capped at 1.
pub(crate) fn two_sided(z: f64) -> f64 {
    (2.0 * sf(z.abs())).min(1.0)
}
