//! The one error type of the simulation crate.

use thiserror::Error;

/// What can go wrong when setting up a reference or a closed-loop run. Every variant names
/// the offending field or name and what is allowed; a run that diverges is not an error (it
/// is a [`crate::RunResult`] with `diverged = true`).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SimError {
    /// A numeric setting breaks its rule.
    #[error("invalid {field} = {value}: {rule}")]
    Invalid {
        /// The setting's name.
        field: String,
        /// The offending value.
        value: f64,
        /// The rule it breaks (the allowed range).
        rule: String,
    },
    /// A name (trajectory, Mp mode) that is not one of the allowed ones.
    #[error("unknown {what} {name:?} (allowed: {allowed})")]
    UnknownName {
        /// What was being named (`trajectory`, `Mp mode`).
        what: &'static str,
        /// The name given.
        name: String,
        /// The allowed names, comma-separated.
        allowed: String,
    },
}

impl SimError {
    /// A [`SimError::Invalid`] for `field`.
    pub fn invalid(field: impl Into<String>, value: f64, rule: impl Into<String>) -> Self {
        Self::Invalid {
            field: field.into(),
            value,
            rule: rule.into(),
        }
    }
}
