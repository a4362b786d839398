//! The crate's error type: every message names the offending field and the accepted range.

use auv_dynamics::DynamicsError;
use thiserror::Error;

/// What can go wrong when configuring or realising disturbances.
///
/// Field names are the TOML paths of the scenario file (`disturbances.waves.hs`, …), so a
/// message points at the line to fix.
#[derive(Debug, Clone, Error)]
#[non_exhaustive]
pub enum DisturbanceError {
    /// A value is outside its accepted range.
    #[error("{field} must be {rule}, got {value}")]
    Invalid {
        /// The field's TOML path, e.g. `disturbances.waves.hs`.
        field: String,
        /// The offending value.
        value: f64,
        /// The accepted range, e.g. `>= 0`.
        rule: String,
    },
    /// Two values are in the wrong order (inverted bounds).
    #[error("{field} = {value} must be {relation} {other_field} = {other}")]
    Order {
        /// The field's TOML path.
        field: String,
        /// Its value.
        value: f64,
        /// The required relation, e.g. `<=`.
        relation: &'static str,
        /// The other field's TOML path.
        other_field: String,
        /// Its value.
        other: f64,
    },
    /// The nominal vehicle handed to [`crate::DisturbanceSpec::realise`] is invalid; the
    /// model's error is shown in the message.
    #[error("nominal vehicle: {0}")]
    Nominal(DynamicsError),
    /// The perturbed plant drawn by the parametric uncertainty is not a valid model
    /// (for example its mass matrix is not positive definite); the model's error is shown in
    /// the message.
    #[error("perturbed plant (disturbances.uncertainty, seed {seed}): {cause}")]
    Plant {
        /// The run seed.
        seed: u64,
        /// Why the model rejected it.
        cause: DynamicsError,
    },
}

impl DisturbanceError {
    /// A [`DisturbanceError::Invalid`] for `field`.
    pub fn invalid(field: impl Into<String>, value: f64, rule: impl Into<String>) -> Self {
        Self::Invalid {
            field: field.into(),
            value,
            rule: rule.into(),
        }
    }

    /// The TOML path of the field the error is about, if any.
    pub fn field(&self) -> Option<&str> {
        match self {
            Self::Invalid { field, .. } | Self::Order { field, .. } => Some(field),
            _ => None,
        }
    }
}

/// The crate's error under the name every auvlab crate gives it.
pub type Error = DisturbanceError;

/// `Result` with this crate's [`Error`] as the default error type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Checks helpers shared by the settings validators.
pub(crate) mod check {
    use super::DisturbanceError;

    type R = Result<(), DisturbanceError>;

    fn path(prefix: &str, name: &str) -> String {
        format!("{prefix}.{name}")
    }

    pub fn finite(prefix: &str, name: &str, v: f64) -> R {
        if v.is_finite() {
            Ok(())
        } else {
            Err(DisturbanceError::invalid(path(prefix, name), v, "finite"))
        }
    }

    pub fn non_negative(prefix: &str, name: &str, v: f64) -> R {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(DisturbanceError::invalid(
                path(prefix, name),
                v,
                ">= 0 and finite",
            ))
        }
    }

    pub fn positive(prefix: &str, name: &str, v: f64) -> R {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(DisturbanceError::invalid(
                path(prefix, name),
                v,
                "> 0 and finite",
            ))
        }
    }

    /// `lo <= v <= hi` (closed range).
    pub fn within(prefix: &str, name: &str, v: f64, lo: f64, hi: f64) -> R {
        if v.is_finite() && v >= lo && v <= hi {
            Ok(())
        } else {
            Err(DisturbanceError::invalid(
                path(prefix, name),
                v,
                format!("in [{lo}, {hi}]"),
            ))
        }
    }

    /// `lo <= v < hi` (half-open range).
    pub fn within_open(prefix: &str, name: &str, v: f64, lo: f64, hi: f64) -> R {
        if v.is_finite() && v >= lo && v < hi {
            Ok(())
        } else {
            Err(DisturbanceError::invalid(
                path(prefix, name),
                v,
                format!("in [{lo}, {hi})"),
            ))
        }
    }

    /// `a <= b` (a bound pair).
    pub fn ordered(prefix: &str, a_name: &str, a: f64, b_name: &str, b: f64, strict: bool) -> R {
        let ok = if strict { a < b } else { a <= b };
        if ok {
            Ok(())
        } else {
            Err(DisturbanceError::Order {
                field: path(prefix, a_name),
                value: a,
                relation: if strict { "<" } else { "<=" },
                other_field: path(prefix, b_name),
                other: b,
            })
        }
    }
}
