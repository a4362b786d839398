//! The one error type of the crate.

use thiserror::Error;

/// Why a statistic could not be computed from its arguments.
///
/// Every message names the offending argument and says what is allowed, so that a study
/// that passes bad data fails with a message that points at the data, never with a panic
/// or a `NaN` result.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StatsError {
    /// A sample has fewer values than the statistic needs.
    #[error("`{arg}` has {got} value(s); at least {min} required")]
    TooFew {
        /// The argument's name.
        arg: &'static str,
        /// How many values it has.
        got: usize,
        /// How many are needed.
        min: usize,
    },
    /// Two samples that must be paired have different lengths.
    #[error(
        "`{a}` has {len_a} values but `{b}` has {len_b}; paired samples must have equal lengths"
    )]
    LengthMismatch {
        /// The first argument's name.
        a: &'static str,
        /// The second argument's name.
        b: &'static str,
        /// The length of the first.
        len_a: usize,
        /// The length of the second.
        len_b: usize,
    },
    /// A value is NaN or infinite.
    #[error("`{arg}[{index}]` is {value}; only finite values are allowed")]
    NonFinite {
        /// The argument's name (for a matrix, e.g. `blocks[3]`, the row's name).
        arg: String,
        /// The position of the value.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A p-value (or other probability) lies outside `[0, 1]`.
    #[error("`{arg}[{index}]` is {value}; a probability must lie in [0, 1]")]
    NotProbability {
        /// The argument's name.
        arg: &'static str,
        /// The position of the value.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A confidence level is not strictly between 0 and 1.
    #[error("`level` is {level}; a confidence level must lie strictly between 0 and 1 (e.g. 0.95)")]
    LevelOutOfRange {
        /// The level passed.
        level: f64,
    },
    /// A Friedman design has fewer than two treatments.
    #[error("`blocks` rows have {k} treatment(s); the Friedman test needs k >= 2 columns")]
    TooFewTreatments {
        /// The number of columns.
        k: usize,
    },
    /// The rows of a Friedman design do not all have the same length.
    #[error(
        "`blocks[{block}]` has {len} values but `blocks[0]` has {expected}; every block must rank the same treatments"
    )]
    RaggedBlocks {
        /// The index of the offending row.
        block: usize,
        /// Its length.
        len: usize,
        /// The length of the first row.
        expected: usize,
    },
    /// The number of bootstrap resamples is zero.
    #[error("`resamples` is 0; at least 1 resample is required (10 000 is typical)")]
    NoResamples,
    /// A user statistic returned a non-finite value on the original data.
    #[error("`stat` returned {value} on the original data; the statistic must be finite")]
    NonFiniteEstimate {
        /// The value returned.
        value: f64,
    },
    /// A user statistic returned a non-finite value on a bootstrap resample.
    #[error(
        "`stat` returned {value} on bootstrap resample {resample}; the statistic must be finite on every resample"
    )]
    NonFiniteStatistic {
        /// The index of the resample (0-based).
        resample: usize,
        /// The value returned.
        value: f64,
    },
}

/// The crate's error under the name every auvlab crate gives it.
pub type Error = StatsError;

/// `Result` with this crate's [`Error`] as the default error type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Checks that `x` has at least `min` values, all finite.
pub(crate) fn check_sample(arg: &'static str, x: &[f64], min: usize) -> Result<(), StatsError> {
    if x.len() < min {
        return Err(StatsError::TooFew {
            arg,
            got: x.len(),
            min,
        });
    }
    check_finite(arg, x)
}

/// Checks that every value of `x` is finite.
pub(crate) fn check_finite(arg: &str, x: &[f64]) -> Result<(), StatsError> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(StatsError::NonFinite {
            arg: arg.to_owned(),
            index,
            value: x[index],
        }),
        None => Ok(()),
    }
}

/// Checks that two paired samples have equal lengths.
pub(crate) fn check_paired(
    a: &'static str,
    x: &[f64],
    b: &'static str,
    y: &[f64],
) -> Result<(), StatsError> {
    if x.len() != y.len() {
        return Err(StatsError::LengthMismatch {
            a,
            b,
            len_a: x.len(),
            len_b: y.len(),
        });
    }
    Ok(())
}

/// Checks a confidence level.
pub(crate) fn check_level(level: f64) -> Result<(), StatsError> {
    if level > 0.0 && level < 1.0 {
        Ok(())
    } else {
        Err(StatsError::LevelOutOfRange { level })
    }
}
