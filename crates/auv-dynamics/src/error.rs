//! The one error type of this crate.

use std::borrow::Cow;
use std::path::PathBuf;
use std::sync::Arc;

use auv_core::{CoreError, InvalidValue};
use thiserror::Error;

/// What can go wrong when building or running the vehicle model.
#[derive(Debug, Clone, Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// A vehicle file that does not parse (missing or unknown field, wrong type); the cause
    /// is the TOML parser's error, shown in the message.
    #[error("vehicle file: {0}")]
    VehicleToml(toml::de::Error),
    /// A vehicle file that cannot be read from disk; the cause is shown in the message.
    #[error("vehicle file: cannot read {}: {cause}", path.display())]
    VehicleFileRead {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        cause: Arc<std::io::Error>,
    },
    /// A vehicle file read from disk whose contents are rejected (it does not parse, or a
    /// value breaks its rule); the cause is shown in the message.
    #[error("vehicle file: {}: {cause}", path.display())]
    InFile {
        /// The file.
        path: PathBuf,
        /// Why its contents are rejected.
        cause: Box<DynamicsError>,
    },
    /// A vehicle name that is not one of the embedded vehicles.
    #[error("unknown vehicle {name:?} (allowed names: {allowed})")]
    UnknownVehicle {
        /// The name given.
        name: String,
        /// The allowed names, comma-separated.
        allowed: String,
    },
    /// A value breaks a rule.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// The integrator refused its settings.
    #[error(transparent)]
    Core(#[from] CoreError),
    /// The mass matrix M_s of eq. (A.1) is not positive definite.
    #[error(
        "mass matrix M_s (eq. A.1) is not positive definite: check mass, inertias and added-mass coefficients"
    )]
    MassMatrixNotPositiveDefinite,
    /// The state became non-finite during a run.
    #[error("the state became non-finite at t = {t} s ({what})")]
    NonFinite {
        /// Time (s).
        t: f64,
        /// Which part.
        what: String,
    },
    /// The pitch angle reached the Euler-angle singularity (the paper's Assumption 1).
    #[error(
        "pitch |theta| = {theta_deg:.3} deg reached the Euler-angle envelope of {limit_deg:.3} deg at t = {t} s: the kinematics J(eta) is singular at +-90 deg (the paper's Assumption 1)"
    )]
    PitchSingularity {
        /// Time (s).
        t: f64,
        /// The pitch angle (degrees).
        theta_deg: f64,
        /// The envelope (degrees).
        limit_deg: f64,
    },
}

impl DynamicsError {
    /// A [`DynamicsError::Invalid`]: `field = value` breaks `rule`.
    pub fn invalid(
        field: impl Into<Cow<'static, str>>,
        value: f64,
        rule: impl Into<Cow<'static, str>>,
    ) -> Self {
        Self::Invalid(InvalidValue::new(field, value, rule))
    }

    /// The value error behind this error, if it is one (also inside a vehicle file).
    pub fn invalid_value(&self) -> Option<&InvalidValue> {
        match self {
            Self::Invalid(v) | Self::Core(CoreError::Invalid(v)) => Some(v),
            Self::InFile { cause, .. } => cause.invalid_value(),
            _ => None,
        }
    }
}

impl From<toml::de::Error> for DynamicsError {
    fn from(e: toml::de::Error) -> Self {
        Self::VehicleToml(e)
    }
}

/// The crate's error under the name every auvlab crate gives it.
pub type Error = DynamicsError;

/// `Result` with this crate's [`Error`] as the default error type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
