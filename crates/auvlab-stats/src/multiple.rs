//! Multiple-comparison adjustment of p-values.

use crate::error::{StatsError, check_finite};

/// Holm's step-down adjusted p-values (Holm 1979, Scand. J. Statist. 6:65–70), as
/// `statsmodels.stats.multitest.multipletests(p, method="holm")[1]`; checked against
/// statsmodels 0.15.0.
///
/// With the `m` p-values sorted ascending, `p_(1) ≤ … ≤ p_(m)`, the adjusted value of
/// the `i`-th smallest is `max_{j ≤ i} min(1, (m − j + 1)·p_(j))`; results are returned
/// in the input order. Rejecting every hypothesis whose adjusted p-value is `≤ α`
/// controls the family-wise error rate at `α`. The adjusted values are monotone in the
/// raw ones, never below them and never above 1.
///
/// Inputs are expected in `[0, 1]` (results are clamped to `[0, 1]`). A NaN input is
/// sorted last, still counts towards `m`, and gives NaN at its own position only (as in
/// statsmodels); [`holm_checked`] rejects such input instead. An empty slice gives an
/// empty vector.
pub fn holm(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut order: Vec<usize> = (0..m).collect();
    // total_cmp sorts NaN (positive) last, −NaN first: move all NaN to the end.
    order.sort_by(|&a, &b| match (p[a].is_nan(), p[b].is_nan()) {
        (false, false) => p[a].total_cmp(&p[b]),
        (x, y) => x.cmp(&y),
    });
    let mut adjusted = vec![f64::NAN; m];
    let mut running: f64 = 0.0;
    for (rank, &i) in order.iter().enumerate() {
        if p[i].is_nan() {
            continue;
        }
        let a = ((m - rank) as f64 * p[i]).clamp(0.0, 1.0);
        running = running.max(a);
        adjusted[i] = running;
    }
    adjusted
}

/// [`holm`] after checking that every p-value is finite and in `[0, 1]`.
///
/// # Errors
/// [`StatsError::NonFinite`] for a NaN or infinite p-value, [`StatsError::NotProbability`]
/// for a finite value outside `[0, 1]`.
pub fn holm_checked(p: &[f64]) -> Result<Vec<f64>, StatsError> {
    check_finite("p", p)?;
    if let Some(index) = p.iter().position(|v| !(0.0..=1.0).contains(v)) {
        return Err(StatsError::NotProbability {
            arg: "p",
            index,
            value: p[index],
        });
    }
    Ok(holm(p))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_worked() {
        // Sorted: 0.01·4 = 0.04, 0.02·3 = 0.06, 0.03·2 = 0.06, 0.5·1 = 0.5.
        let adj = holm(&[0.03, 0.5, 0.01, 0.02]);
        let expect = [0.06, 0.5, 0.04, 0.06];
        for (a, e) in adj.iter().zip(expect) {
            assert!((a - e).abs() < 1e-15, "{adj:?}");
        }
        // Monotonicity enforced: 0.04·3 = 0.12 > 0.05·2 = 0.10 → both 0.12.
        let adj = holm(&[0.04, 0.05, 0.9]);
        assert!((adj[0] - 0.12).abs() < 1e-15 && (adj[1] - 0.12).abs() < 1e-15);
        assert_eq!(adj[2], 0.9);
        // Capped at 1.
        assert_eq!(holm(&[0.6, 0.7]), vec![1.0, 1.0]);
        assert!(holm(&[]).is_empty());
    }

    #[test]
    fn nan_stays_local() {
        let adj = holm(&[0.01, f64::NAN, 0.02]);
        assert!((adj[0] - 0.03).abs() < 1e-15);
        assert!(adj[1].is_nan());
        assert!((adj[2] - 0.04).abs() < 1e-15);
        assert!(holm_checked(&[0.01, f64::NAN]).is_err());
        assert_eq!(
            holm_checked(&[0.5, 1.5]).unwrap_err().to_string(),
            "`p[1]` is 1.5; a probability must lie in [0, 1]"
        );
        assert_eq!(holm_checked(&[0.5]).unwrap(), vec![0.5]);
    }
}
