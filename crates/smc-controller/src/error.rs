//! The one error type of this crate.

use std::borrow::Cow;

use auv_core::{InvalidValue, OutOfBounds, WrongLength};
use thiserror::Error;

/// What can go wrong when configuring the ANS controller.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum AnsError {
    /// A tunable parameter outside its bounds (or non-finite).
    #[error(transparent)]
    OutOfBounds(#[from] OutOfBounds),
    /// A setting outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// A vector of the wrong length.
    #[error(transparent)]
    Length(#[from] WrongLength),
    /// A parameter file that does not parse as TOML (`ParamError::Syntax`, with toml's error)
    /// or whose keys or values are wrong (an unknown parameter, a value of the wrong type;
    /// the message names the key).
    #[error("parameter file: {0}")]
    ParamsFile(auv_core::ParamError),
    /// The RBF network rejected its configuration.
    #[error("RBF network: {0}")]
    Rbf(rbf_network::Error),
}

impl AnsError {
    /// An [`AnsError::Invalid`]: `field = value` breaks `rule`.
    pub fn invalid(
        field: impl Into<Cow<'static, str>>,
        value: f64,
        rule: impl Into<Cow<'static, str>>,
    ) -> Self {
        Self::Invalid(InvalidValue::new(field, value, rule))
    }
}

impl From<rbf_network::Error> for AnsError {
    fn from(e: rbf_network::Error) -> Self {
        Self::Rbf(e)
    }
}

/// The crate's error under the name every auvlab crate gives it.
pub type Error = AnsError;

/// `Result` with this crate's [`Error`] as the default error type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
