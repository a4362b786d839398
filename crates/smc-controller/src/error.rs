//! The one error type of this crate.

use thiserror::Error;

/// What can go wrong when configuring the ANS controller.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum AnsError {
    /// A tunable parameter outside its bounds (or non-finite).
    #[error("parameter {name} = {value} is outside its bounds [{lower}, {upper}]")]
    OutOfBounds {
        /// The parameter's name (`c_x`, …).
        name: String,
        /// The value.
        value: f64,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// A setting outside its allowed range.
    #[error("setting {field} = {value}: {rule}")]
    Setting {
        /// The setting's name.
        field: String,
        /// The value.
        value: f64,
        /// The rule it breaks.
        rule: String,
    },
    /// A vector of the wrong length.
    #[error("{field} has length {got}, expected {expected}")]
    Length {
        /// Which vector.
        field: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// A parameter file that cannot be read.
    #[error("parameter file: {0}")]
    ParamsFile(String),
    /// The RBF network rejected its configuration.
    #[error("RBF network: {0}")]
    Rbf(#[from] rbf_network::Error),
}
