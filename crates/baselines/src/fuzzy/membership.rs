//! Membership functions: the shapes of a partition's sets, over a lane type
//! (`auvlab_simd::Real`: `f64` for one value, four lanes for four controllers).

use auvlab_simd::Real;

/// The shape of every membership function of a partition.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// μ(x) = exp(−(x − c)²/(2w²)) with w the set's width (standard deviation).
    Gaussian,
    /// μ(x) = max(0, 1 − |x − c|/w) with w the half base; the first and last sets are
    /// shoulders (μ = 1 left of the first centre and right of the last).
    Triangular,
}

/// Gaussian membership exp(−(x − c)²/(2σ²)) of every lane of `x`. The exponential is
/// `f64::exp`, called lane by lane (`Real::map`), so every lane has the bits of the `f64`
/// call.
#[inline(always)]
pub fn gaussian<T: Real>(x: T, centre: f64, sigma: f64) -> T {
    let d = (x - T::splat(centre)) / T::splat(sigma);
    (T::splat(-0.5) * d * d).map(f64::exp)
}

/// Triangular membership max(0, 1 − |x − c|/w) of every lane of `x`.
#[inline(always)]
pub fn triangle<T: Real>(x: T, centre: f64, half_width: f64) -> T {
    (T::one() - (x - T::splat(centre)).abs() / T::splat(half_width)).max(T::zero())
}
