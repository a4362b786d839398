//! The one error type of the experiments crate.

use std::borrow::Cow;
use std::sync::Arc;

use auv_core::InvalidValue;
use thiserror::Error;

/// What can go wrong when setting up or running an experiment. Every variant names the
/// offending field or name and what is allowed.
#[derive(Debug, Clone, Error)]
#[non_exhaustive]
pub enum ExperimentError {
    /// A numeric setting breaks its rule.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// A name (trajectory, controller, …) that is not one of the allowed ones.
    #[error("unknown {what} {name:?} (allowed: {allowed})")]
    UnknownName {
        /// What was being named (`trajectory`, `controller`).
        what: &'static str,
        /// The name given.
        name: String,
        /// The allowed names, comma-separated.
        allowed: String,
    },
    /// Controller parameters that could not be read (unknown key, wrong type).
    #[error("{controller} parameters: {message}")]
    Parameters {
        /// The controller whose parameters were read.
        controller: String,
        /// What was wrong.
        message: String,
    },
    /// The vehicle model refused a setting.
    #[error(transparent)]
    Dynamics(#[from] auv_dynamics::DynamicsError),
    /// The disturbance preset could not be realised; its error (which names the scenario
    /// field) is shown in the message.
    #[error("disturbances: {0}")]
    Disturbances(disturbances::DisturbanceError),
    /// The optimiser refused its settings or failed; its error is shown in the message.
    #[error("optimiser: {0}")]
    Optimiser(metaheuristics::Error),
    /// An optimiser checkpoint that does not parse; the JSON error is shown in the message.
    #[error("optimiser: the checkpoint cannot be read: {0}")]
    Checkpoint(Arc<serde_json::Error>),
    /// A study's settings or folders do not fit (another configuration in the output
    /// folder, shards that do not cover the study, a repeated name…).
    #[error("{field}: {message}")]
    Study {
        /// The setting or folder at fault (the CLI flag's name).
        field: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A result could not be read or written.
    #[error("{path}: {message}")]
    Output {
        /// The file or folder.
        path: String,
        /// The cause.
        message: String,
    },
    /// A statistic could not be computed.
    #[error(transparent)]
    Stats(#[from] auvlab_stats::StatsError),
    /// The simulation crate refused a setting in a way that has no variant here.
    #[error(transparent)]
    Simulation(auv_sim::SimError),
}

/// A simulation error is the experiments error of the same kind (field, value and rule, or
/// the unknown name and the allowed ones), so messages and matches stay those of one type.
impl From<auv_sim::SimError> for ExperimentError {
    fn from(e: auv_sim::SimError) -> Self {
        match e {
            auv_sim::SimError::Invalid(v) => Self::Invalid(v),
            auv_sim::SimError::UnknownName {
                what,
                name,
                allowed,
            } => Self::UnknownName {
                what,
                name,
                allowed,
            },
            e => Self::Simulation(e),
        }
    }
}

impl ExperimentError {
    /// An [`ExperimentError::Invalid`]: `field = value` breaks `rule`.
    pub fn invalid(
        field: impl Into<Cow<'static, str>>,
        value: f64,
        rule: impl Into<Cow<'static, str>>,
    ) -> Self {
        Self::Invalid(InvalidValue::new(field, value, rule))
    }
}

impl From<disturbances::DisturbanceError> for ExperimentError {
    fn from(e: disturbances::DisturbanceError) -> Self {
        Self::Disturbances(e)
    }
}

impl From<metaheuristics::Error> for ExperimentError {
    fn from(e: metaheuristics::Error) -> Self {
        Self::Optimiser(e)
    }
}

/// The crate's error under the name every auvlab crate gives it.
pub type Error = ExperimentError;

/// `Result` with this crate's [`Error`] as the default error type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
