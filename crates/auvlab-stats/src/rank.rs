//! Average ranks with tie counts (`scipy.stats.rankdata(method="average")`).

/// Ranks of `x` (1 = smallest, ties get the average of the ranks they span) and the
/// sizes of the groups of tied values (one entry per distinct value, in ascending order
/// of value).
///
/// Values are compared with `==` after sorting by [`f64::total_cmp`] (so `-0.0` and `0.0`
/// tie, as in numpy); callers pass finite values.
pub(crate) fn average_ranks(x: &[f64]) -> (Vec<f64>, Vec<usize>) {
    let n = x.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut ranks = vec![0.0; n];
    let mut ties = Vec::new();
    let mut start = 0;
    while start < n {
        let mut end = start + 1;
        while end < n && x[order[end]] == x[order[start]] {
            end += 1;
        }
        let count = end - start;
        // 1-based ordinal rank of the group's first element plus (count − 1)/2.
        let r = (start + 1) as f64 + (count as f64 - 1.0) / 2.0;
        for &i in &order[start..end] {
            ranks[i] = r;
        }
        ties.push(count);
        start = end;
    }
    (ranks, ties)
}

/// `Σ (t³ − t)` over tie-group sizes `t`, the tie term of the rank tests' variances.
pub(crate) fn tie_term(ties: &[usize]) -> f64 {
    ties.iter()
        .map(|&t| {
            let t = t as f64;
            t * t * t - t
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranks_with_ties() {
        let (r, t) = average_ranks(&[3.0, 2.0, 1.0, 2.0, 2.0, 2.0, 1.0]);
        assert_eq!(r, vec![7.0, 4.5, 1.5, 4.5, 4.5, 4.5, 1.5]);
        assert_eq!(t, vec![2, 4, 1]);
        assert_eq!(tie_term(&t), 6.0 + 60.0);
        let (r, _) = average_ranks(&[0.0, -0.0]);
        assert_eq!(r, vec![1.5, 1.5]);
    }
}
