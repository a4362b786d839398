//! Seeded percentile-bootstrap confidence intervals, and the paired statistics a study
//! compares controllers by.
//!
//! Resampling is deterministic and portable: indices come from xoshiro256++ (Blackman &
//! Vigna 2021) seeded by `rand_xoshiro`'s SplitMix64 `seed_from_u64`, reduced to
//! `0..n` by Lemire's (2019) unbiased multiply-and-reject method in integer arithmetic
//! only, so the same seed gives bit-identical intervals on every machine.

use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::Serialize;

use crate::describe::{mean, quantile};
use crate::error::{StatsError, check_level, check_paired, check_sample};

/// A point estimate with a two-sided percentile-bootstrap confidence interval (Efron &
/// Tibshirani 1993, §13.3; `scipy.stats.bootstrap(..., method="percentile")`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Interval {
    /// The statistic on the original data.
    pub estimate: f64,
    /// Lower end: the `(1 − level)/2` quantile of the bootstrap distribution.
    pub low: f64,
    /// Upper end: the `(1 + level)/2` quantile of the bootstrap distribution.
    pub high: f64,
    /// The confidence level, e.g. 0.95.
    pub level: f64,
}

/// A uniform index in `0..n` (`n ≥ 1`): Lemire (2019), "Fast random integer generation
/// in an interval", ACM TOMACS 29(1) — unbiased, integer-only, hence portable.
fn below(rng: &mut Xoshiro256PlusPlus, n: u64) -> usize {
    let mut m = u128::from(rng.next_u64()) * u128::from(n);
    if (m as u64) < n {
        let threshold = n.wrapping_neg() % n;
        while (m as u64) < threshold {
            m = u128::from(rng.next_u64()) * u128::from(n);
        }
    }
    (m >> 64) as usize
}

/// The percentile interval from a bootstrap distribution (sorted in place): its type-7
/// quantiles at `α/2` and `1 − α/2`, `α = 1 − level`, as `scipy.stats.bootstrap`.
fn percentile_interval(estimate: f64, stats: &mut [f64], level: f64) -> Interval {
    stats.sort_by(f64::total_cmp);
    let alpha = (1.0 - level) / 2.0;
    Interval {
        estimate,
        low: quantile(stats, alpha),
        high: quantile(stats, 1.0 - alpha),
        level,
    }
}

/// A percentile-bootstrap confidence interval (Efron & Tibshirani 1993, §13.3) for any
/// statistic of one sample: `resamples` samples of size `n` are drawn from `x` with
/// replacement, `stat` is evaluated on each, and the interval is the `(1 − level)/2` and
/// `(1 + level)/2` type-7 quantiles of those values; compare
/// `scipy.stats.bootstrap((x,), stat, method="percentile", confidence_level=level)`.
///
/// Seeded and portable: resample indices come from xoshiro256++ (Blackman & Vigna
/// 2021) seeded by SplitMix64 (`rand_xoshiro`'s `seed_from_u64(seed)`), reduced to `0..n`
/// by Lemire's (2019) unbiased multiply-and-reject method in integer arithmetic, so the
/// same `seed` gives bit-identical intervals on every machine. The index stream is the
/// one [`bootstrap_paired_ci`] uses, so both give the same interval for the same data.
/// The percentile interval need not contain the estimate for a skewed statistic.
///
/// # Errors
/// [`StatsError::TooFew`] if `x` has fewer than 2 values, [`StatsError::NonFinite`],
/// [`StatsError::LevelOutOfRange`], [`StatsError::NoResamples`], and
/// [`StatsError::NonFiniteEstimate`] / [`StatsError::NonFiniteStatistic`] if `stat`
/// returns a non-finite value.
pub fn bootstrap_ci(
    x: &[f64],
    level: f64,
    resamples: usize,
    seed: u64,
    stat: impl Fn(&[f64]) -> f64,
) -> Result<Interval, StatsError> {
    check_sample("x", x, 2)?;
    check_level(level)?;
    if resamples == 0 {
        return Err(StatsError::NoResamples);
    }
    let estimate = stat(x);
    if !estimate.is_finite() {
        return Err(StatsError::NonFiniteEstimate { value: estimate });
    }
    let n = x.len();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut buf = vec![0.0; n];
    let mut stats = Vec::with_capacity(resamples);
    for resample in 0..resamples {
        for v in buf.iter_mut() {
            *v = x[below(&mut rng, n as u64)];
        }
        let s = stat(&buf);
        if !s.is_finite() {
            return Err(StatsError::NonFiniteStatistic { resample, value: s });
        }
        stats.push(s);
    }
    Ok(percentile_interval(estimate, &mut stats, level))
}

/// A percentile-bootstrap confidence interval for the mean of `x`: [`bootstrap_ci`] with
/// the arithmetic mean; compare `scipy.stats.bootstrap((x,), numpy.mean,
/// method="percentile")`.
///
/// # Errors
/// As [`bootstrap_ci`].
pub fn bootstrap_mean_ci(
    x: &[f64],
    level: f64,
    resamples: usize,
    seed: u64,
) -> Result<Interval, StatsError> {
    bootstrap_ci(x, level, resamples, seed, mean)
}

/// A percentile-bootstrap confidence interval for a statistic of paired samples `a`,
/// `b` (e.g. two controllers' costs on the same seeds): each resample draws `n` pair
/// indices with replacement and evaluates `stat` on `(a[idx], b[idx])` (the same indices
/// for both, preserving the pairing); compare `scipy.stats.bootstrap((a, b), stat,
/// paired=True, method="percentile")`. Typical statistics are [`mean_difference`] and
/// [`enhancement_percent`].
///
/// # Errors
/// [`StatsError::LengthMismatch`] if the lengths differ, otherwise as [`bootstrap_ci`].
pub fn bootstrap_paired_ci(
    a: &[f64],
    b: &[f64],
    level: f64,
    resamples: usize,
    seed: u64,
    stat: impl Fn(&[f64], &[f64]) -> f64,
) -> Result<Interval, StatsError> {
    check_sample("a", a, 2)?;
    check_paired("a", a, "b", b)?;
    check_sample("b", b, 2)?;
    check_level(level)?;
    if resamples == 0 {
        return Err(StatsError::NoResamples);
    }
    let estimate = stat(a, b);
    if !estimate.is_finite() {
        return Err(StatsError::NonFiniteEstimate { value: estimate });
    }
    let n = a.len();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let (mut ra, mut rb) = (vec![0.0; n], vec![0.0; n]);
    let mut stats = Vec::with_capacity(resamples);
    for resample in 0..resamples {
        for (va, vb) in ra.iter_mut().zip(rb.iter_mut()) {
            let i = below(&mut rng, n as u64);
            *va = a[i];
            *vb = b[i];
        }
        let s = stat(&ra, &rb);
        if !s.is_finite() {
            return Err(StatsError::NonFiniteStatistic { resample, value: s });
        }
        stats.push(s);
    }
    Ok(percentile_interval(estimate, &mut stats, level))
}

/// `mean(b) − mean(a)`: how much larger `b`'s mean is than `a`'s.
///
/// The sign matches [`enhancement_percent`]: for costs (lower is better) a positive
/// value means `a` is better than `b`. Returns NaN if either slice is empty.
pub fn mean_difference(a: &[f64], b: &[f64]) -> f64 {
    mean(b) - mean(a)
}

/// The enhancement percentage of `a` over `b`, `EP = (1 − mean(a)/mean(b)) × 100`: the
/// paper eq. (64), for costs where lower is better (positive: `a` improves on `b` by
/// that many percent of `b`'s mean cost).
///
/// Returns NaN if either slice is empty, and ±∞ or NaN if `mean(b) = 0`; costs are
/// positive, so neither happens in a study (and [`bootstrap_paired_ci`] reports it as an
/// error if it does).
pub fn enhancement_percent(a: &[f64], b: &[f64]) -> f64 {
    (1.0 - mean(a) / mean(b)) * 100.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_stream_is_pinned() {
        // Regression vector: any change to seeding or reduction changes every interval.
        // The same draws come from an independent pure-Python SplitMix64 → xoshiro256++ →
        // Lemire implementation in fixtures/make_fixtures.py (`index_stream`).
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(2024);
        let draws: Vec<usize> = (0..12).map(|_| below(&mut rng, 10)).collect();
        assert_eq!(draws, PINNED_DRAWS);
    }

    const PINNED_DRAWS: [usize; 12] = [5, 2, 2, 4, 7, 8, 9, 6, 0, 3, 5, 8];

    #[test]
    fn below_is_in_range_and_roughly_uniform() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
        let mut counts = [0usize; 7];
        for _ in 0..70_000 {
            counts[below(&mut rng, 7)] += 1;
        }
        assert!(
            counts.iter().all(|&c| (9_500..10_500).contains(&c)),
            "{counts:?}"
        );
        assert_eq!(below(&mut rng, 1), 0);
    }

    #[test]
    fn one_sample_and_paired_share_the_index_stream() {
        let x: Vec<f64> = (0..20).map(|i| 10.0 + (i * i % 7) as f64).collect();
        let one = bootstrap_mean_ci(&x, 0.9, 500, 3).unwrap();
        let two = bootstrap_paired_ci(&x, &x, 0.9, 500, 3, |a, _| mean(a)).unwrap();
        assert_eq!(one, two);
    }

    #[test]
    fn paired_helpers_and_errors() {
        let a = [9.0, 10.0, 11.0];
        let b = [11.0, 12.0, 13.0];
        assert_eq!(mean_difference(&a, &b), 2.0);
        assert!((enhancement_percent(&a, &b) - (1.0 - 10.0 / 12.0) * 100.0).abs() < 1e-12);
        let ci = bootstrap_paired_ci(&a, &b, 0.95, 200, 1, mean_difference).unwrap();
        // Every pair differs by exactly 2.
        assert_eq!((ci.estimate, ci.low, ci.high), (2.0, 2.0, 2.0));
        assert!(matches!(
            bootstrap_paired_ci(&a, &b[..2], 0.95, 10, 1, mean_difference),
            Err(StatsError::LengthMismatch { .. })
        ));
        assert!(matches!(
            bootstrap_mean_ci(&a, 1.0, 10, 1),
            Err(StatsError::LevelOutOfRange { .. })
        ));
        assert!(matches!(
            bootstrap_mean_ci(&a, f64::NAN, 10, 1),
            Err(StatsError::LevelOutOfRange { .. })
        ));
        assert_eq!(
            bootstrap_mean_ci(&a, 0.9, 0, 1),
            Err(StatsError::NoResamples)
        );
        assert!(matches!(
            bootstrap_mean_ci(&[1.0], 0.9, 10, 1),
            Err(StatsError::TooFew { .. })
        ));
        let zero = [0.0, 0.0, 0.0];
        assert!(matches!(
            bootstrap_paired_ci(&a, &zero, 0.9, 10, 1, enhancement_percent),
            Err(StatsError::NonFiniteEstimate { .. })
        ));
        // Finite on the data but not on some resample.
        let c = [1.0, 0.0, 0.0];
        assert!(matches!(
            bootstrap_paired_ci(&a, &c, 0.9, 100, 1, enhancement_percent),
            Err(StatsError::NonFiniteStatistic { .. })
        ));
    }
}
