//! Two-sample rank tests: Wilcoxon signed-rank (paired) and Mann–Whitney U
//! (independent), two-sided, with scipy's default choice of exact or normal p-values.

use serde::Serialize;

use crate::error::{StatsError, check_finite, check_paired, check_sample};
use crate::normal;
use crate::rank::{average_ranks, tie_term};

/// How a [`TestResult`]'s p-value was computed, following scipy 1.17.1's
/// `method="auto"` rules.
///
/// Serialises as the lowercase strings `"exact"`, `"permutation"` and `"normal"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// The exact null distribution of the statistic (no ties, no zero differences).
    Exact,
    /// The exact permutation distribution conditional on the observed (tied) ranks,
    /// enumerated over all `2ⁿ` sign assignments: what `scipy.stats.wilcoxon` does for
    /// `n ≤ 13` when there are ties or zero differences.
    Permutation,
    /// The asymptotic normal approximation with tie-corrected variance.
    Normal,
}

/// The statistic and two-sided p-value of a test, and how the p-value was computed (the
/// fields of scipy's `WilcoxonResult` / `MannwhitneyuResult`, plus the method scipy's
/// `method="auto"` chose).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TestResult {
    /// The test statistic (defined by each test).
    pub statistic: f64,
    /// The two-sided p-value, in `[0, 1]`.
    pub p_value: f64,
    /// Exact, permutation or normal approximation.
    pub method: Method,
}

/// Largest sample (zeros included) for which the Wilcoxon test is exact
/// (scipy: `method="auto"` switches to the normal approximation above 50).
const WILCOXON_EXACT_MAX: usize = 50;
/// Largest sample for which scipy enumerates the sign-flip permutation distribution when
/// there are ties or zeros (`2¹³ = 8192` is below its default 9999 resamples).
const WILCOXON_PERMUTATION_MAX: usize = 13;
/// Mann–Whitney: exact when the smaller sample has at most this many values (and no ties).
const MWU_EXACT_MAX: usize = 8;

/// The Wilcoxon signed-rank test of `x` against `y` (paired, two-sided), exactly as
/// `scipy.stats.wilcoxon(x, y)` with its defaults (`zero_method="wilcox"`,
/// `correction=False`, `method="auto"`); checked against scipy 1.17.1.
///
/// On `d = x − y`, zero differences are dropped and the `n'` non-zero `|d|` are ranked
/// (ties averaged). `W⁺` and `W⁻` are the rank sums of the positive and negative
/// differences; the **statistic is `min(W⁺, W⁻)`**. The p-value is (Wilcoxon 1945;
/// scipy's `method="auto"`, with `n` the number of pairs *including* zero differences):
///
/// * [`Method::Exact`] when `n ≤ 50` and there are no ties and no zeros:
///   `p = 2·min(P(W ≤ W⁺), P(W ≥ W⁺))` (capped at 1) under the exact null distribution
///   of the rank sum, computed by dynamic programming over subset sums of `1..=n`;
/// * [`Method::Permutation`] when `n ≤ 13` and there are ties or zeros: the same formula
///   under the distribution of `W⁺` over all `2ⁿ` sign flips of the observed tied ranks
///   (scipy's deterministic `permutation_test`; enumerated here by dynamic programming
///   over doubled ranks, which gives the identical rational);
/// * [`Method::Normal`] otherwise: `z = (W⁺ − n'(n'+1)/4) / σ` with
///   `σ² = [n'(n'+1)(2n'+1) − Σ(t³ − t)/2] / 24` (tie groups of size `t`) and no
///   continuity correction, `p = 2·(1 − Φ(|z|))`.
///
/// If every difference is zero the test has no information: the result is statistic 0,
/// p-value 1 (scipy gives the same for `n ≤ 13`, and NaN above).
///
/// # Errors
/// [`StatsError::TooFew`] if `x` is empty, [`StatsError::LengthMismatch`] if the lengths
/// differ, [`StatsError::NonFinite`] if a value (or a difference) is not finite.
pub fn wilcoxon_signed_rank(x: &[f64], y: &[f64]) -> Result<TestResult, StatsError> {
    check_sample("x", x, 1)?;
    check_paired("x", x, "y", y)?;
    check_finite("y", y)?;
    let d: Vec<f64> = x.iter().zip(y).map(|(a, b)| a - b).collect();
    check_finite("(x - y)", &d)?;
    let n = d.len();
    let nonzero: Vec<f64> = d.into_iter().filter(|&v| v != 0.0).collect();
    let n_zero = n - nonzero.len();
    let count = nonzero.len();
    if count == 0 {
        let method = if n <= WILCOXON_PERMUTATION_MAX {
            Method::Permutation
        } else {
            Method::Normal
        };
        return Ok(TestResult {
            statistic: 0.0,
            p_value: 1.0,
            method,
        });
    }
    let abs: Vec<f64> = nonzero.iter().map(|v| v.abs()).collect();
    let (ranks, ties) = average_ranks(&abs);
    let r_plus: f64 = nonzero
        .iter()
        .zip(&ranks)
        .filter(|(v, _)| **v > 0.0)
        .map(|(_, r)| r)
        .sum();
    let r_minus: f64 = nonzero
        .iter()
        .zip(&ranks)
        .filter(|(v, _)| **v < 0.0)
        .map(|(_, r)| r)
        .sum();
    let has_ties = ties.iter().any(|&t| t > 1);
    let method = if n > WILCOXON_EXACT_MAX {
        Method::Normal
    } else if !has_ties && n_zero == 0 {
        Method::Exact
    } else if n <= WILCOXON_PERMUTATION_MAX {
        Method::Permutation
    } else {
        Method::Normal
    };
    let p_value = match method {
        Method::Exact => {
            // Ranks are 1..=n; W⁺ is an integer.
            let weights: Vec<usize> = (1..=count).collect();
            signed_rank_exact_p(&weights, r_plus as usize)
        }
        Method::Permutation => {
            // Ranks are multiples of 1/2: work with doubled ranks, exact integers.
            let weights: Vec<usize> = ranks.iter().map(|r| (2.0 * r) as usize).collect();
            signed_rank_exact_p(&weights, (2.0 * r_plus) as usize)
        }
        Method::Normal => {
            let c = count as f64;
            let mn = c * (c + 1.0) * 0.25;
            let se = c * (c + 1.0) * (2.0 * c + 1.0);
            let se = ((se - tie_term(&ties) / 2.0) / 24.0).sqrt();
            normal::two_sided((r_plus - mn) / se)
        }
    };
    Ok(TestResult {
        statistic: r_plus.min(r_minus),
        p_value,
        method,
    })
}

/// `2·min(P(S ≤ s), P(S ≥ s))` (capped at 1) for `S = Σ εᵢ wᵢ`, `εᵢ` independent fair
/// 0/1 signs: the exact signed-rank distribution by dynamic programming over subset sums.
///
/// Counts are exact integers (`u64`; at most `2⁵⁰` subsets here), so the p-value is the
/// exact rational `count / 2ⁿ`, which is what scipy's float recurrence also yields.
fn signed_rank_exact_p(weights: &[usize], s: usize) -> f64 {
    let total: usize = weights.iter().sum();
    let mut counts = vec![0u64; total + 1];
    counts[0] = 1;
    let mut reach = 0;
    for &w in weights {
        reach += w;
        for t in (w..=reach).rev() {
            counts[t] += counts[t - w];
        }
    }
    let s = s.min(total);
    let le: u64 = counts[..=s].iter().sum();
    let ge: u64 = counts[s..].iter().sum();
    let all = 2f64.powi(weights.len() as i32);
    (2.0 * le.min(ge) as f64 / all).min(1.0)
}

/// The Mann–Whitney U test of `x` against `y` (independent samples, two-sided), as
/// `scipy.stats.mannwhitneyu(x, y)` with its defaults (`use_continuity=True`,
/// `method="auto"`); checked against scipy 1.17.1.
///
/// The pooled sample is ranked (ties averaged); with `R₁` the rank sum of `x`, the
/// **statistic is `U₁ = R₁ − n₁(n₁+1)/2`, the U of `x`** (the number of pairs with
/// `x > y`, ties counting ½). With `U = max(U₁, n₁n₂ − U₁)` (Mann & Whitney 1947):
///
/// * [`Method::Exact`] when `min(n₁, n₂) ≤ 8` and there are no ties (scipy's rule: the
///   normal approximation is used only when *both* samples exceed 8, or with ties):
///   `p = 2·P(U' ≥ U)` (capped at 1) under the exact null distribution, the Gaussian
///   binomial coefficient `[n₁+n₂ choose n₁]_q` computed with exact integers;
/// * [`Method::Normal`] otherwise: `z = (U − n₁n₂/2 − ½) / σ`,
///   `σ² = n₁n₂/12 · [(n + 1) − Σ(t³ − t)/(n(n − 1))]`, `n = n₁ + n₂`,
///   `p = 2·(1 − Φ(z))` (capped at 1). If every value is tied (`σ = 0`), `p = 1`.
///
/// # Errors
/// [`StatsError::TooFew`] if a sample is empty, [`StatsError::NonFinite`] if a value is
/// not finite.
pub fn mann_whitney_u(x: &[f64], y: &[f64]) -> Result<TestResult, StatsError> {
    check_sample("x", x, 1)?;
    check_sample("y", y, 1)?;
    let (n1, n2) = (x.len(), y.len());
    let pooled: Vec<f64> = x.iter().chain(y).copied().collect();
    let (ranks, ties) = average_ranks(&pooled);
    let r1: f64 = ranks[..n1].iter().sum();
    let (f1, f2) = (n1 as f64, n2 as f64);
    let u1 = r1 - f1 * (f1 + 1.0) / 2.0;
    let u2 = f1 * f2 - u1;
    let u = u1.max(u2);
    let has_ties = ties.iter().any(|&t| t > 1);
    let method = if (n1 > MWU_EXACT_MAX && n2 > MWU_EXACT_MAX) || has_ties {
        Method::Normal
    } else {
        Method::Exact
    };
    let p_value = match method {
        Method::Exact => {
            // No ties: U is an integer in [n₁n₂/2, n₁n₂]; P(U' ≥ U) = P(U' ≤ n₁n₂ − U).
            let kc = n1 * n2 - u as usize;
            (2.0 * mwu_cdf(n1.min(n2), n1.max(n2), kc)).min(1.0)
        }
        _ => {
            let mu = f1 * f2 / 2.0;
            let n = f1 + f2;
            let s = (f1 * f2 / 12.0 * ((n + 1.0) - tie_term(&ties) / (n * (n - 1.0)))).sqrt();
            if s > 0.0 {
                (2.0 * normal::sf((u - mu - 0.5) / s)).min(1.0)
            } else {
                1.0
            }
        }
    };
    Ok(TestResult {
        statistic: u1,
        p_value,
        method,
    })
}

/// `P(U ≤ k)` for the Mann–Whitney statistic with sample sizes `m ≤ n` under the null.
///
/// The number of arrangements with `U = u` is the coefficient of `qᵘ` in the Gaussian
/// binomial `[m+n choose m]_q = Π_{i=1..m} (1 − q^{n+i}) / (1 − q^i)`, built factor by
/// factor (each partial product is again a Gaussian binomial with non-negative integer
/// coefficients) and truncated at degree `k`. Exact in `i128` while
/// `C(m+n, m) < 2¹²⁶` (always so for `m ≤ 8` and `n` up to about 2·10⁵); beyond that the
/// same recurrence runs in `f64`.
fn mwu_cdf(m: usize, n: usize, k: usize) -> f64 {
    match mwu_counts_exact(m, n, k) {
        Some((counts, total)) => counts.iter().sum::<i128>() as f64 / total as f64,
        None => {
            let counts = mwu_counts_f64(m, n, k);
            let mut total = 1.0;
            for i in 1..=m {
                total = total * (n + i) as f64 / i as f64;
            }
            counts.iter().sum::<f64>() / total
        }
    }
}

/// Coefficients `0..=k` of `[m+n choose m]_q` and `C(m+n, m)`, exactly; `None` on overflow.
fn mwu_counts_exact(m: usize, n: usize, k: usize) -> Option<(Vec<i128>, i128)> {
    const LIMIT: i128 = 1 << 126;
    let mut total: i128 = 1;
    for i in 1..=m {
        total = total.checked_mul((n + i) as i128)? / i as i128;
        if total >= LIMIT {
            return None;
        }
    }
    let mut c = vec![0i128; k + 1];
    c[0] = 1;
    for i in 1..=m {
        let up = n + i;
        for t in (up..=k).rev() {
            c[t] -= c[t - up];
        }
        for t in i..=k {
            c[t] += c[t - i];
        }
    }
    Some((c, total))
}

/// [`mwu_counts_exact`] in floating point, for sizes whose counts overflow `i128`.
fn mwu_counts_f64(m: usize, n: usize, k: usize) -> Vec<f64> {
    let mut c = vec![0.0; k + 1];
    c[0] = 1.0;
    for i in 1..=m {
        let up = n + i;
        for t in (up..=k).rev() {
            c[t] -= c[t - up];
        }
        for t in i..=k {
            c[t] += c[t - i];
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force: the number of m-subsets of 0..m+n whose U (pairs y < x) is u.
    fn brute_mwu(m: usize, n: usize) -> Vec<u64> {
        let mut counts = vec![0u64; m * n + 1];
        for mask in 0u32..(1 << (m + n)) {
            if mask.count_ones() as usize != m {
                continue;
            }
            let mut u = 0;
            let mut ys_below = 0;
            for bit in 0..m + n {
                if mask & (1 << bit) != 0 {
                    u += ys_below;
                } else {
                    ys_below += 1;
                }
            }
            counts[u] += 1;
        }
        counts
    }

    #[test]
    fn gaussian_binomial_matches_brute_force() {
        for m in 1..=5 {
            for n in m..=7 {
                let brute = brute_mwu(m, n);
                let (exact, total) = mwu_counts_exact(m, n, m * n).unwrap();
                let float = mwu_counts_f64(m, n, m * n);
                assert_eq!(total, brute.iter().sum::<u64>() as i128);
                for u in 0..=m * n {
                    assert_eq!(exact[u], brute[u] as i128, "m={m} n={n} u={u}");
                    assert_eq!(float[u], brute[u] as f64);
                }
            }
        }
    }

    #[test]
    fn float_counts_track_exact_counts_for_large_n() {
        let (m, n) = (8, 2000);
        let k = m * n / 2;
        let (exact, total) = mwu_counts_exact(m, n, k).unwrap();
        let float = mwu_counts_f64(m, n, k);
        let mut ce = 0i128;
        let mut cf = 0.0;
        for u in 0..=k {
            ce += exact[u];
            cf += float[u];
            let (pe, pf) = (ce as f64 / total as f64, cf / total as f64);
            assert!((pe - pf).abs() <= 1e-12 * pe.max(1e-300) + 1e-15, "u={u}");
        }
    }

    #[test]
    fn signed_rank_distribution_hand_worked() {
        // n = 3: sums of subsets of {1,2,3}: 0,1,2,3,3,4,5,6.
        assert_eq!(signed_rank_exact_p(&[1, 2, 3], 0), 2.0 / 8.0);
        assert_eq!(signed_rank_exact_p(&[1, 2, 3], 1), 4.0 / 8.0);
        assert_eq!(signed_rank_exact_p(&[1, 2, 3], 3), 1.0);
    }

    #[test]
    fn wilcoxon_degenerate_and_errors() {
        let r = wilcoxon_signed_rank(&[1.0, 2.0], &[1.0, 2.0]).unwrap();
        assert_eq!((r.statistic, r.p_value), (0.0, 1.0));
        let e = wilcoxon_signed_rank(&[1.0, 2.0], &[1.0]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "`x` has 2 values but `y` has 1; paired samples must have equal lengths"
        );
        assert!(wilcoxon_signed_rank(&[], &[]).is_err());
        assert!(wilcoxon_signed_rank(&[1.0], &[f64::INFINITY]).is_err());
        let e = wilcoxon_signed_rank(&[f64::MAX], &[-f64::MAX]).unwrap_err();
        assert!(e.to_string().starts_with("`(x - y)[0]` is inf"), "{e}");
    }

    #[test]
    fn mann_whitney_degenerate_and_errors() {
        let r = mann_whitney_u(&[1.0; 10], &[1.0; 12]).unwrap();
        assert_eq!(
            (r.statistic, r.p_value, r.method),
            (60.0, 1.0, Method::Normal)
        );
        assert!(mann_whitney_u(&[], &[1.0]).is_err());
        assert!(mann_whitney_u(&[1.0], &[f64::NAN]).is_err());
        // Complete separation, 3 vs 3: p = 2/20.
        let r = mann_whitney_u(&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0]).unwrap();
        assert_eq!((r.statistic, r.method), (0.0, Method::Exact));
        assert!((r.p_value - 0.1).abs() < 1e-15);
    }

    #[test]
    fn symmetries() {
        let x = [20.1, 20.7, 19.8, 20.4, 21.0, 20.2, 19.9, 20.6, 20.05, 20.3];
        let y = [
            20.3, 20.2, 20.0, 20.9, 20.8, 20.25, 20.5, 20.65, 20.15, 20.35,
        ];
        let (a, b) = (
            wilcoxon_signed_rank(&x, &y).unwrap(),
            wilcoxon_signed_rank(&y, &x).unwrap(),
        );
        assert_eq!((a.statistic, a.p_value), (b.statistic, b.p_value));
        for (xs, ys) in [(&x[..], &y[..]), (&x[..4], &y[..]), (&x[..], &y[..3])] {
            let (a, b) = (
                mann_whitney_u(xs, ys).unwrap(),
                mann_whitney_u(ys, xs).unwrap(),
            );
            assert_eq!(a.statistic + b.statistic, (xs.len() * ys.len()) as f64);
            assert_eq!((a.p_value, a.method), (b.p_value, b.method));
        }
    }

    #[test]
    fn method_serialises_lowercase() {
        let r = TestResult {
            statistic: 1.0,
            p_value: 0.5,
            method: Method::Exact,
        };
        let s = serde_json::to_string(&r).unwrap();
        assert_eq!(s, r#"{"statistic":1.0,"p_value":0.5,"method":"exact"}"#);
    }
}
