//! The statistics auvlab's studies report, checked against scipy 1.17.1 on fixed data.
//!
//! * [`describe`] and [`quantile`]: mean, sample SD, type-7 quantiles (`numpy`).
//! * [`wilcoxon_signed_rank`] (paired) and [`mann_whitney_u`] (independent): two-sided
//!   rank tests with scipy's default choice of exact or normal p-values ([`TestResult`]).
//! * [`friedman`]: `k` algorithms over `N` seeds, with the post-hoc comparisons of mean
//!   ranks of Demšar (2006) in [`friedman_pairwise`] (normal `z`, [`holm`]-adjusted
//!   p-values, and the [`nemenyi_critical_difference`] from the
//!   [`studentized_range_quantile`]).
//! * [`bootstrap_mean_ci`], [`bootstrap_ci`] and [`bootstrap_paired_ci`]: seeded,
//!   portable percentile-bootstrap intervals, e.g. of [`enhancement_percent`] (the
//!   paper eq. (64)) or [`mean_difference`].
//!
//! Every function validates its input and returns a [`StatsError`] that names the
//! argument instead of panicking or returning NaN (the few that return a bare `f64` say
//! when they return NaN). The formulas, references and the fixture check are described
//! in `docs/statistics.md`.
//!
//! # Example
//!
//! Compare two controllers' tuning costs over the same eight seeds, and three
//! optimisers over five seeds:
//!
//! ```
//! use auvlab_stats::{
//!     Method, bootstrap_paired_ci, enhancement_percent, friedman, friedman_pairwise,
//!     wilcoxon_signed_rank,
//! };
//!
//! let smc = [12.1, 11.8, 12.6, 12.0, 11.9, 12.3, 12.2, 11.7];
//! let pid = [13.0, 12.95, 12.4, 13.35, 12.75, 13.5, 13.65, 12.3];
//!
//! // Paired, two-sided; 8 pairs with no ties: exact p-value, W = min(W+, W-).
//! let w = wilcoxon_signed_rank(&smc, &pid)?;
//! assert_eq!(w.method, Method::Exact);
//! assert_eq!(w.statistic, 1.0);
//! assert!((w.p_value - 4.0 / 256.0).abs() < 1e-15);
//!
//! // How much lower SMC's mean cost is, in percent of PID's, with a 95 % interval.
//! let ep = bootstrap_paired_ci(&smc, &pid, 0.95, 2_000, 42, enhancement_percent)?;
//! assert!(ep.low < ep.estimate && ep.estimate < ep.high && ep.low > 0.0);
//!
//! // Rows = seeds, columns = optimisers.
//! let costs = vec![
//!     vec![10.2, 10.9, 11.5],
//!     vec![10.4, 10.3, 11.9],
//!     vec![10.1, 11.0, 11.2],
//!     vec![10.6, 11.1, 11.0],
//!     vec![10.3, 10.8, 11.4],
//! ];
//! let f = friedman(&costs)?;
//! assert_eq!(f.mean_ranks, vec![1.2, 2.0, 2.8]);
//! assert!(f.p_value < 0.05);
//! let pairs = friedman_pairwise(&f);
//! assert!(pairs.iter().any(|p| p.i == 0 && p.j == 2 && p.nemenyi_significant_05));
//! # Ok::<(), auvlab_stats::StatsError>(())
//! ```

mod bootstrap;
mod describe;
mod error;
mod friedman;
mod multiple;
mod normal;
mod range;
mod rank;
mod rank_tests;

pub use bootstrap::{
    Interval, bootstrap_ci, bootstrap_mean_ci, bootstrap_paired_ci, enhancement_percent,
    mean_difference,
};
pub use describe::{Describe, describe, quantile};
pub use error::{Error, Result, StatsError};
pub use friedman::{Friedman, Pairwise, friedman, friedman_pairwise};
pub use multiple::{holm, holm_checked};
pub use range::{nemenyi_critical_difference, studentized_range_cdf, studentized_range_quantile};
pub use rank_tests::{Method, TestResult, mann_whitney_u, wilcoxon_signed_rank};
