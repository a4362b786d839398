//! Membership functions: the shapes of a partition's sets.

/// The shape of every membership function of a partition.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// μ(x) = exp(−(x − c)²/(2w²)) with w the set's width (standard deviation).
    Gaussian,
    /// μ(x) = max(0, 1 − |x − c|/w) with w the half base; the first and last sets are
    /// shoulders (μ = 1 left of the first centre and right of the last).
    Triangular,
}

/// Gaussian membership exp(−(x − c)²/(2σ²)).
#[inline(always)]
pub fn gaussian(x: f64, centre: f64, sigma: f64) -> f64 {
    let d = (x - centre) / sigma;
    (-0.5 * d * d).exp()
}

/// Triangular membership max(0, 1 − |x − c|/w).
#[inline(always)]
pub fn triangle(x: f64, centre: f64, half_width: f64) -> f64 {
    (1.0 - (x - centre).abs() / half_width).max(0.0)
}
