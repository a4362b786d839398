//! Descriptive summaries: mean, sample standard deviation and type-7 quantiles.

use serde::Serialize;

use crate::error::{StatsError, check_sample};

/// A five-number summary with mean and sample standard deviation, as a study reports
/// for each algorithm's tuning costs.
///
/// The quantiles are numpy's default (`numpy.quantile(x, p)`, method `"linear"`,
/// Hyndman & Fan 1996 type 7); see [`quantile`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Describe {
    /// Number of values.
    pub n: usize,
    /// Arithmetic mean, `Σx/n` (`numpy.mean`).
    pub mean: f64,
    /// Sample standard deviation `sqrt(Σ(x − mean)²/(n − 1))` (`numpy.std(x, ddof=1)`);
    /// `0` for `n = 1`.
    pub sd: f64,
    /// Median, the type-7 quantile at `p = 0.5`.
    pub median: f64,
    /// First quartile, the type-7 quantile at `p = 0.25`.
    pub q1: f64,
    /// Third quartile, the type-7 quantile at `p = 0.75`.
    pub q3: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

/// Summarises a sample: `n`, mean, sample standard deviation, median, quartiles, min
/// and max (compare `numpy.mean`, `numpy.std(ddof=1)` and `numpy.quantile`).
///
/// # Errors
/// [`StatsError::TooFew`] if `x` is empty, [`StatsError::NonFinite`] if a value is NaN
/// or infinite.
pub fn describe(x: &[f64]) -> Result<Describe, StatsError> {
    check_sample("x", x, 1)?;
    let n = x.len();
    let m = mean(x);
    let sd = if n > 1 {
        let ss: f64 = x.iter().map(|v| (v - m) * (v - m)).sum();
        (ss / (n - 1) as f64).sqrt()
    } else {
        0.0
    };
    let mut sorted = x.to_vec();
    sorted.sort_by(f64::total_cmp);
    Ok(Describe {
        n,
        mean: m,
        sd,
        median: quantile(&sorted, 0.5),
        q1: quantile(&sorted, 0.25),
        q3: quantile(&sorted, 0.75),
        min: sorted[0],
        max: sorted[n - 1],
    })
}

/// The arithmetic mean `Σx/n`; NaN for an empty slice.
pub(crate) fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// The `p`-quantile of an ascending-sorted sample by linear interpolation between order
/// statistics: Hyndman & Fan (1996) type 7, the default (`method="linear"`) of
/// `numpy.quantile` and R's `quantile`.
///
/// With `h = (n − 1)·p`, `j = ⌊h⌋` and `g = h − j` (0-based), the result is
/// `x[j] + g·(x[j+1] − x[j])`, evaluated as numpy does (`x[j+1] − (1 − g)·(x[j+1] − x[j])`
/// when `g ≥ 0.5`) so that the result is bit-identical to numpy's.
///
/// `sorted` must be sorted ascending (this is not checked; an unsorted slice gives a
/// meaningless but finite result). Returns NaN if `sorted` is empty or `p` is not in
/// `[0, 1]`; [`describe`] is the checked entry point.
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    if n == 0 || !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    let h = (n - 1) as f64 * p;
    let lo = h.floor();
    let j = lo as usize;
    if j >= n - 1 {
        return sorted[n - 1];
    }
    let g = h - lo;
    let (a, b) = (sorted[j], sorted[j + 1]);
    let d = b - a;
    if g >= 0.5 {
        b - d * (1.0 - g)
    } else {
        a + d * g
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantile_type7_hand_worked() {
        let x = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile(&x, 0.0), 1.0);
        assert_eq!(quantile(&x, 1.0), 4.0);
        assert_eq!(quantile(&x, 0.5), 2.5);
        assert_eq!(quantile(&x, 0.25), 1.75);
        assert_eq!(quantile(&x, 0.75), 3.25);
        assert_eq!(quantile(&[7.0], 0.3), 7.0);
        assert!(quantile(&[], 0.5).is_nan());
        assert!(quantile(&x, 1.5).is_nan());
        assert!(quantile(&x, f64::NAN).is_nan());
    }

    #[test]
    fn describe_small_and_errors() {
        let d = describe(&[3.0, 1.0, 2.0]).unwrap();
        assert_eq!((d.n, d.mean, d.sd, d.median), (3, 2.0, 1.0, 2.0));
        assert_eq!((d.min, d.max, d.q1, d.q3), (1.0, 3.0, 1.5, 2.5));
        assert_eq!(describe(&[5.0]).unwrap().sd, 0.0);
        assert!(matches!(describe(&[]), Err(StatsError::TooFew { .. })));
        let e = describe(&[1.0, f64::NAN]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "`x[1]` is NaN; only finite values are allowed"
        );
    }
}
