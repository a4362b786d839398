//! The one error type of this crate.

use thiserror::Error;

/// What can go wrong when building or running the vehicle model.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// A vehicle file could not be read or parsed (missing or unknown field, wrong type).
    #[error("vehicle file: {0}")]
    VehicleFile(String),
    /// A vehicle name that is not one of the embedded vehicles.
    #[error("unknown vehicle {name:?} (allowed names: {allowed})")]
    UnknownVehicle {
        /// The name given.
        name: String,
        /// The allowed names, comma-separated.
        allowed: String,
    },
    /// A value breaks a rule.
    #[error("invalid {field} = {value}: {rule}")]
    Invalid {
        /// The field's name.
        field: String,
        /// The offending value.
        value: f64,
        /// The rule it breaks.
        rule: String,
    },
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
    /// An [`DynamicsError::Invalid`] for `field`.
    pub fn invalid(field: impl Into<String>, value: f64, rule: impl Into<String>) -> Self {
        Self::Invalid {
            field: field.into(),
            value,
            rule: rule.into(),
        }
    }
}
