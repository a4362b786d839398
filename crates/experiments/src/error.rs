//! The one error type of the experiments crate.

use thiserror::Error;

/// What can go wrong when setting up or running an experiment. Every variant names the
/// offending field or name and what is allowed.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ExperimentError {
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
    /// The disturbance preset could not be realised.
    #[error("disturbances: {0}")]
    Disturbances(String),
    /// The optimiser refused its settings or failed.
    #[error("optimiser: {0}")]
    Optimiser(String),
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
}

/// A simulation error is the experiments error of the same kind (field, value and rule, or
/// the unknown name and the allowed ones), so messages and matches stay those of one type.
impl From<auv_sim::SimError> for ExperimentError {
    fn from(e: auv_sim::SimError) -> Self {
        match e {
            auv_sim::SimError::Invalid { field, value, rule } => {
                Self::Invalid { field, value, rule }
            }
            auv_sim::SimError::UnknownName {
                what,
                name,
                allowed,
            } => Self::UnknownName {
                what,
                name,
                allowed,
            },
            e => Self::Invalid {
                field: "simulation".into(),
                value: f64::NAN,
                rule: e.to_string(),
            },
        }
    }
}

impl ExperimentError {
    /// An [`ExperimentError::Invalid`] for `field`.
    pub fn invalid(field: impl Into<String>, value: f64, rule: impl Into<String>) -> Self {
        Self::Invalid {
            field: field.into(),
            value,
            rule: rule.into(),
        }
    }
}
