//! The Friedman test of `k` treatments over `N` blocks and its post-hoc comparisons of
//! mean ranks (Demšar 2006).

use serde::Serialize;
use statrs::distribution::{ChiSquared, ContinuousCDF};

use crate::error::{StatsError, check_finite};
use crate::multiple::holm;
use crate::normal;
use crate::range::nemenyi_critical_difference;
use crate::rank::average_ranks;

/// The result of [`friedman`]: the Friedman (1937) test as
/// `scipy.stats.friedmanchisquare`, plus the mean ranks Demšar (2006) compares.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Friedman {
    /// The tie-corrected Friedman chi-square statistic.
    pub statistic: f64,
    /// `P(χ²_{k−1} ≥ statistic)`.
    pub p_value: f64,
    /// The mean rank of each treatment over the blocks (1 = smallest value in a block),
    /// in column order. They sum to `k(k+1)/2`.
    pub mean_ranks: Vec<f64>,
    /// `N`, the number of blocks (rows).
    pub blocks: usize,
    /// `k`, the number of treatments (columns).
    pub treatments: usize,
}

/// The Friedman test (Friedman 1937) of `k` treatments measured in `N` blocks, as
/// `scipy.stats.friedmanchisquare(*columns)`; checked against scipy 1.17.1.
///
/// `blocks[b][j]` is the value of treatment `j` in block `b` (e.g. rows = replicate
/// seeds, columns = algorithms; lower is better for costs, and rank 1 goes to the
/// smallest value). Values are ranked within each block, ties averaged. With `R_j` the
/// rank sum of treatment `j`:
///
/// `χ²_F = [12/(N k (k+1)) · Σ R_j² − 3N(k+1)] / C`,
/// `C = 1 − Σ(t³ − t) / (N k (k² − 1))`
///
/// (`t` the sizes of the tie groups within blocks), and `p = P(χ²_{k−1} ≥ χ²_F)`.
///
/// scipy refuses `k = 2`; here `k = 2` is allowed and uses the same formula (the
/// statistic is then the square of the sign test's normal score, with 1 degree of
/// freedom). If every block is entirely tied (`C = 0`, where scipy returns NaN) the
/// result is statistic 0, p-value 1.
///
/// # Errors
/// [`StatsError::TooFew`] if there are no blocks, [`StatsError::TooFewTreatments`] if
/// `k < 2`, [`StatsError::RaggedBlocks`] if the rows have different lengths,
/// [`StatsError::NonFinite`] if a value is not finite.
pub fn friedman(blocks: &[Vec<f64>]) -> Result<Friedman, StatsError> {
    if blocks.is_empty() {
        return Err(StatsError::TooFew {
            arg: "blocks",
            got: 0,
            min: 1,
        });
    }
    let k = blocks[0].len();
    if k < 2 {
        return Err(StatsError::TooFewTreatments { k });
    }
    for (b, row) in blocks.iter().enumerate() {
        if row.len() != k {
            return Err(StatsError::RaggedBlocks {
                block: b,
                len: row.len(),
                expected: k,
            });
        }
        check_finite(&format!("blocks[{b}]"), row)?;
    }
    let n = blocks.len();
    let mut rank_sums = vec![0.0; k];
    let mut ties = 0.0;
    for row in blocks {
        let (ranks, groups) = average_ranks(row);
        for (s, r) in rank_sums.iter_mut().zip(&ranks) {
            *s += r;
        }
        ties += groups
            .iter()
            .map(|&t| {
                let t = t as f64;
                t * (t * t - 1.0)
            })
            .sum::<f64>();
    }
    let c = 1.0 - ties / (k * (k * k - 1) * n) as f64;
    let ssbn: f64 = rank_sums.iter().map(|r| r * r).sum();
    let (statistic, p_value) = if c > 0.0 {
        let s = (12.0 / (k * n * (k + 1)) as f64 * ssbn - (3 * n * (k + 1)) as f64) / c;
        (s, chi2_sf(s, k - 1))
    } else {
        (0.0, 1.0)
    };
    Ok(Friedman {
        statistic,
        p_value,
        mean_ranks: rank_sums.iter().map(|r| r / n as f64).collect(),
        blocks: n,
        treatments: k,
    })
}

/// `P(χ²_df ≥ x)` (`scipy.special.chdtrc`), through `statrs`' regularised upper
/// incomplete gamma function.
fn chi2_sf(x: f64, df: usize) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    match ChiSquared::new(df as f64) {
        Ok(d) => d.sf(x),
        Err(_) => f64::NAN,
    }
}

/// One pairwise comparison of treatments `i < j` after a Friedman test (Demšar 2006,
/// §3.2.2), produced by [`friedman_pairwise`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Pairwise {
    /// The first treatment (column index).
    pub i: usize,
    /// The second treatment (column index), `j > i`.
    pub j: usize,
    /// `z = (R̄_i − R̄_j) / sqrt(k(k+1)/(6N))`; negative when `i` ranks better (lower).
    pub z: f64,
    /// The unadjusted two-sided normal p-value `2·(1 − Φ(|z|))`.
    pub p_value: f64,
    /// The Holm (1979) step-down adjusted p-value over all `k(k−1)/2` pairs.
    pub p_holm: f64,
    /// Whether `|R̄_i − R̄_j|` exceeds the Nemenyi critical difference at `α = 0.05`.
    pub nemenyi_significant_05: bool,
}

/// All `k(k−1)/2` post-hoc comparisons of mean ranks after [`friedman`] (Demšar 2006,
/// J. Mach. Learn. Res. 7:1–30, §3.2.2), in the order `(0,1), (0,2), …, (k−2,k−1)`.
///
/// For each pair, `z = (R̄_i − R̄_j) / sqrt(k(k+1)/(6N))` with two-sided normal p-value,
/// its Holm step-down adjustment over all pairs ([`holm`]), and the Nemenyi test
/// `|R̄_i − R̄_j| > CD` at `α = 0.05` ([`nemenyi_critical_difference`]).
pub fn friedman_pairwise(f: &Friedman) -> Vec<Pairwise> {
    let k = f.treatments.min(f.mean_ranks.len());
    let n = f.blocks;
    let se = ((k * (k + 1)) as f64 / (6 * n) as f64).sqrt();
    let cd = nemenyi_critical_difference(k, n, 0.05);
    let mut pairs = Vec::with_capacity(k * k.saturating_sub(1) / 2);
    for i in 0..k {
        for j in i + 1..k {
            let diff = f.mean_ranks[i] - f.mean_ranks[j];
            let z = diff / se;
            pairs.push(Pairwise {
                i,
                j,
                z,
                p_value: normal::two_sided(z),
                p_holm: 0.0,
                nemenyi_significant_05: diff.abs() > cd,
            });
        }
    }
    let p: Vec<f64> = pairs.iter().map(|q| q.p_value).collect();
    for (q, adj) in pairs.iter_mut().zip(holm(&p)) {
        q.p_holm = adj;
    }
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_worked_no_ties() {
        // Three blocks, three treatments, treatment 0 always best.
        let b = vec![
            vec![1.0, 2.0, 3.0],
            vec![1.0, 3.0, 2.0],
            vec![1.0, 2.0, 3.0],
        ];
        let f = friedman(&b).unwrap();
        // R = (3, 7, 8): 12/(3·3·4)·(9+49+64) − 3·3·4 = 122/3 − 36 = 14/3.
        assert!((f.statistic - 14.0 / 3.0).abs() < 1e-12);
        assert!((f.p_value - (-7.0f64 / 3.0).exp()).abs() < 1e-12);
        assert_eq!(f.mean_ranks, vec![1.0, 7.0 / 3.0, 8.0 / 3.0]);
        let pw = friedman_pairwise(&f);
        assert_eq!(pw.len(), 3);
        assert_eq!((pw[0].i, pw[0].j, pw[2].i, pw[2].j), (0, 1, 1, 2));
        assert!(pw[0].z < 0.0);
        assert!(pw.iter().all(|p| p.p_holm >= p.p_value));
    }

    #[test]
    fn degenerate_and_errors() {
        let f = friedman(&[vec![2.0, 2.0, 2.0], vec![5.0, 5.0, 5.0]]).unwrap();
        assert_eq!((f.statistic, f.p_value), (0.0, 1.0));
        assert_eq!(f.mean_ranks, vec![2.0; 3]);
        assert!(matches!(friedman(&[]), Err(StatsError::TooFew { .. })));
        assert_eq!(
            friedman(&[vec![1.0]]).unwrap_err().to_string(),
            "`blocks` rows have 1 treatment(s); the Friedman test needs k >= 2 columns"
        );
        assert!(matches!(
            friedman(&[vec![1.0, 2.0], vec![1.0]]),
            Err(StatsError::RaggedBlocks { block: 1, .. })
        ));
        assert_eq!(
            friedman(&[vec![1.0, 2.0], vec![1.0, f64::NAN]])
                .unwrap_err()
                .to_string(),
            "`blocks[1][1]` is NaN; only finite values are allowed"
        );
        // k = 2 is allowed: equivalent to a sign test, χ² = (wins − losses)²/N.
        let f = friedman(&[vec![1.0, 2.0], vec![1.0, 2.0], vec![2.0, 1.0]]).unwrap();
        assert!((f.statistic - 1.0 / 3.0).abs() < 1e-12);
    }
}
