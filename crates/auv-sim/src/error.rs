//! The one error type of the simulation crate.

use std::borrow::Cow;

use auv_core::InvalidValue;
use thiserror::Error;

/// What can go wrong when setting up a reference or a closed-loop run. Every variant names
/// the offending field or name and what is allowed; a run that diverges is not an error (it
/// is a [`crate::RunResult`] with `diverged = true`).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SimError {
    /// A numeric setting breaks its rule.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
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
    pub fn invalid(
        field: impl Into<Cow<'static, str>>,
        value: f64,
        rule: impl Into<Cow<'static, str>>,
    ) -> Self {
        Self::Invalid(InvalidValue::new(field, value, rule))
    }
}

/// The crate's error type under its conventional name.
pub type Error = SimError;

/// A result with the crate's error.
pub type Result<T, E = Error> = std::result::Result<T, E>;
