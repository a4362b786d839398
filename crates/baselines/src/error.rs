//! The one error type of this crate.

use std::borrow::Cow;
use std::sync::Arc;

use auv_core::{InvalidValue, OutOfBounds, WrongLength};
use clarabel::solver::{DefaultSettingsBuilderError, SolverError, SolverStatus};
use thiserror::Error;

/// What can go wrong when configuring or running a baseline controller.
#[derive(Debug, Clone, Error)]
#[non_exhaustive]
pub enum BaselineError {
    /// A tunable parameter outside its bounds (or non-finite).
    #[error(transparent)]
    OutOfBounds(#[from] OutOfBounds),
    /// A setting outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// A vector of the wrong length.
    #[error(transparent)]
    Length(#[from] WrongLength),
    /// A fuzzy system that cannot work: an empty rule base, membership functions that leave
    /// part of the input range uncovered, a rule naming a set that does not exist.
    #[error("fuzzy system {field}: {message}")]
    Fuzzy {
        /// The part at fault (`rule_base`, `membership[2]`, …).
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A parameter file that does not parse as TOML (`ParamError::Syntax`, with toml's error)
    /// or whose keys or values are wrong (an unknown parameter, a value of the wrong type;
    /// the message names the key).
    #[error("parameter file: {0}")]
    ParamsFile(auv_core::ParamError),
    /// The QPSO optimiser behind the MPC refused its problem or settings; its error is shown
    /// in the message.
    #[error("QP solver: {0}")]
    Optimiser(metaheuristics::Error),
    /// The Gauss–Newton linearisation of the MPC's horizon is not finite (`what` says which
    /// part).
    #[error("QP solver: {what}")]
    Linearisation {
        /// Which prediction was not finite.
        what: &'static str,
    },
    /// clarabel refused the linear MPC's QP; its error is shown in the message.
    #[error("QP solver: {0}")]
    Clarabel(Arc<SolverError>),
    /// clarabel refused its settings; its error is shown in the message.
    #[error("QP solver: {0}")]
    ClarabelSettings(Arc<DefaultSettingsBuilderError>),
    /// clarabel ended without a solution.
    #[error("QP solver: clarabel status {0:?}")]
    ClarabelStatus(SolverStatus),
}

impl BaselineError {
    /// A [`BaselineError::Invalid`]: `field = value` breaks `rule`.
    pub fn invalid(
        field: impl Into<Cow<'static, str>>,
        value: f64,
        rule: impl Into<Cow<'static, str>>,
    ) -> Self {
        Self::Invalid(InvalidValue::new(field, value, rule))
    }
}

impl From<metaheuristics::Error> for BaselineError {
    fn from(e: metaheuristics::Error) -> Self {
        Self::Optimiser(e)
    }
}

impl From<SolverError> for BaselineError {
    fn from(e: SolverError) -> Self {
        Self::Clarabel(Arc::new(e))
    }
}

impl From<DefaultSettingsBuilderError> for BaselineError {
    fn from(e: DefaultSettingsBuilderError) -> Self {
        Self::ClarabelSettings(Arc::new(e))
    }
}

/// The crate's error under the name every auvlab crate gives it.
pub type Error = BaselineError;

/// `Result` with this crate's [`Error`] as the default error type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
