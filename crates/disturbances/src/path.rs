//! Pre-sampled stochastic processes, interpolated piecewise-linearly in time.
//!
//! [`auv_core::Disturbance::environment`] takes `&self` and is evaluated at RK4's stage times,
//! so a stochastic process must be a fixed function of t once the run starts. The processes
//! of this crate are therefore realised at construction on a uniform grid t_j = j·h,
//! j = 0 … n, and read back by linear interpolation: the value is continuous in t, its
//! derivative (the segment's slope) is well defined and is what the model receives as
//! `current_rate`, and the result does not depend on the integration step or on the stage
//! times. Before t = 0 the first value is held; past the last grid point (the horizon given
//! at construction) the last value is held and the rate is zero.

// Lane-wise index loops are deliberate: they are what the vectoriser packs.
#![allow(clippy::needless_range_loop)]

use crate::DisturbanceError;
use std::sync::Arc;

/// Largest number of grid points a realisation may allocate (per process).
pub const MAX_GRID_POINTS: usize = 20_000_000;

/// A vector-valued path sampled on a uniform grid.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledPath<const N: usize> {
    step: f64,
    inv_step: f64,
    /// (values.len() − 1) as f64, precomputed (the conversion costs more than the lookup).
    last: f64,
    values: Arc<[[f64; N]]>,
}

impl<const N: usize> SampledPath<N> {
    /// Wraps grid values `values[j]` at t_j = j·`step` (at least one value).
    pub(crate) fn new(step: f64, values: Vec<[f64; N]>) -> Self {
        debug_assert!(!values.is_empty() && step > 0.0);
        debug_assert!(values.len() <= MAX_GRID_POINTS);
        Self {
            step,
            inv_step: 1.0 / step,
            last: (values.len() - 1) as f64,
            values: values.into(),
        }
    }

    /// Grid step h (s).
    pub fn step(&self) -> f64 {
        self.step
    }

    /// The grid values, `values()[j]` at t = j·h.
    pub fn values(&self) -> &[[f64; N]] {
        &self.values
    }

    /// Time of the last grid point (s); the path is held constant after it.
    pub fn end_time(&self) -> f64 {
        (self.values.len() - 1) as f64 * self.step
    }

    /// Value and time derivative at t (piecewise-linear interpolation; at a grid point the
    /// derivative is the following segment's slope).
    #[inline(always)]
    pub fn eval(&self, t: f64) -> ([f64; N], [f64; N]) {
        self.eval_prefix::<N>(t)
    }

    /// The first M components of the value and of the time derivative at t (as
    /// [`SampledPath::eval`], without computing the rest).
    #[inline(always)]
    pub(crate) fn eval_prefix<const M: usize>(&self, t: f64) -> ([f64; M], [f64; M]) {
        const { assert!(M <= N) };
        let (j, f) = match self.locate(t) {
            Ok(seg) => seg,
            Err(held) => {
                let mut v = [0.0; M];
                v.copy_from_slice(&self.values[held][..M]);
                return (v, [0.0; M]);
            }
        };
        let (a, b) = (&self.values[j], &self.values[j + 1]);
        let mut v = [0.0; M];
        let mut d = [0.0; M];
        for i in 0..M {
            let diff = b[i] - a[i];
            v[i] = a[i] + diff * f;
            d[i] = diff * self.inv_step;
        }
        (v, d)
    }

    /// The value at t only (as [`SampledPath::eval`], without the derivative).
    #[inline(always)]
    pub(crate) fn value(&self, t: f64) -> [f64; N] {
        let (j, f) = match self.locate(t) {
            Ok(seg) => seg,
            Err(held) => return self.values[held],
        };
        let (a, b) = (&self.values[j], &self.values[j + 1]);
        let mut v = [0.0; N];
        for i in 0..N {
            v[i] = a[i] + (b[i] - a[i]) * f;
        }
        v
    }

    /// Direct index of t's segment: `Ok((j, fraction))` inside the grid (then j + 1 is a
    /// valid index), `Err(j)` for a held end value (before 0, NaN, or past the end).
    #[inline(always)]
    fn locate(&self, t: f64) -> Result<(usize, f64), usize> {
        let s = t * self.inv_step;
        // `!(s > 0)` also catches NaN: hold the first value.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        if !(s > 0.0) {
            return Err(0);
        }
        if s >= self.last {
            return Err(self.values.len() - 1);
        }
        // 0 < s < last < MAX_GRID_POINTS < 2³²: the u32 conversion is exact truncation (and
        // cheaper than the saturating f64 → usize one).
        let j = s as u32;
        Ok((j as usize, s - f64::from(j)))
    }
}

/// Number of grid intervals needed to cover [0, horizon] with step h; checks the size.
pub(crate) fn grid_len(
    horizon: f64,
    step: f64,
    step_field: &str,
) -> Result<usize, DisturbanceError> {
    if !(horizon.is_finite() && horizon >= 0.0) {
        return Err(DisturbanceError::invalid(
            "horizon_s",
            horizon,
            ">= 0 and finite",
        ));
    }
    let n = (horizon / step).ceil() + 1.0;
    if n > MAX_GRID_POINTS as f64 {
        return Err(DisturbanceError::invalid(
            step_field,
            step,
            format!(
                "large enough that horizon_s / step stays below {MAX_GRID_POINTS} grid points (horizon_s = {horizon})"
            ),
        ));
    }
    Ok(n as usize)
}

/// Exact one-step transition of the mean-reverting first-order Gauss–Markov
/// (Ornstein–Uhlenbeck) process ẋ = −μ (x − x̄) + σ w, w unit white noise
/// (Fossen 2011, §8.3.1): x_{j+1} = x̄ + (x_j − x̄) a + s ξ_j with a = e^{−μh},
/// s = σ √((1 − a²)/(2μ)), ξ_j ~ N(0, 1). For μ = 0 it is the random walk s = σ √h.
///
/// Unlike Euler–Maruyama, the exact transition has the process's stationary variance
/// σ²/(2μ) and autocorrelation e^{−μτ} for every grid step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GaussMarkovStep {
    a: f64,
    s: f64,
}

impl GaussMarkovStep {
    pub(crate) fn new(mu: f64, sigma: f64, h: f64) -> Self {
        if mu > 0.0 {
            let a = (-mu * h).exp();
            Self {
                a,
                s: sigma * ((1.0 - a * a) / (2.0 * mu)).sqrt(),
            }
        } else {
            Self {
                a: 1.0,
                s: sigma * h.sqrt(),
            }
        }
    }

    #[inline]
    pub(crate) fn next(&self, x: f64, mean: f64, xi: f64) -> f64 {
        mean + (x - mean) * self.a + self.s * xi
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_and_holds() {
        let p = SampledPath::new(0.5, vec![[0.0], [1.0], [3.0]]);
        assert_eq!(p.eval(0.25), ([0.5], [2.0]));
        assert_eq!(p.eval(0.75), ([2.0], [4.0]));
        assert_eq!(p.eval(-1.0), ([0.0], [0.0]));
        assert_eq!(p.eval(f64::NAN), ([0.0], [0.0]));
        assert_eq!(p.eval(1.0), ([3.0], [0.0]));
        assert_eq!(p.eval(1e9), ([3.0], [0.0]));
        assert_eq!(p.end_time(), 1.0);
    }

    #[test]
    fn grid_size_is_checked() {
        assert_eq!(grid_len(1.0, 0.1, "x").unwrap(), 11);
        assert!(grid_len(-1.0, 0.1, "x").is_err());
        assert!(grid_len(f64::INFINITY, 0.1, "x").is_err());
        let e = grid_len(1e9, 1e-3, "disturbances.current.grid_step").unwrap_err();
        assert_eq!(e.field(), Some("disturbances.current.grid_step"));
    }
}
