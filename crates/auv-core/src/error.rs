//! Errors of the core crate, and the three value errors every auvlab crate shares.
//!
//! The convention (docs/errors.md): each crate has one error enum named for the crate
//! (`CoreError`, `DynamicsError`, …) with the aliases `Error` and `Result`. A value that
//! breaks a rule is an [`InvalidValue`], a tunable parameter outside its box an
//! [`OutOfBounds`], a vector of the wrong length a [`WrongLength`]; each crate's enum carries
//! them through `#[from]` and `#[error(transparent)]`, so the message is written once and a
//! caller can match the same type whichever crate reported it.

use std::borrow::Cow;

use thiserror::Error;

/// A value that breaks a rule: `invalid {field} = {value}: {rule}`.
///
/// `field` names the setting as the user wrote it (`step`, `tau_max[2]`, `control_period`),
/// and `rule` says what is allowed, so the message alone tells the user what to fix.
///
/// ```
/// use auv_core::InvalidValue;
///
/// let e = InvalidValue::new("step", -0.1, "must be finite and > 0");
/// assert_eq!(e.to_string(), "invalid step = -0.1: must be finite and > 0");
/// assert_eq!(e.field, "step");
/// ```
#[derive(Debug, Clone, PartialEq, Error)]
#[error("invalid {field} = {value}: {rule}")]
#[non_exhaustive]
pub struct InvalidValue {
    /// The setting's name.
    pub field: Cow<'static, str>,
    /// The offending value.
    pub value: f64,
    /// The rule it breaks (the allowed range).
    pub rule: Cow<'static, str>,
}

impl InvalidValue {
    /// `field = value` breaks `rule`.
    pub fn new(
        field: impl Into<Cow<'static, str>>,
        value: f64,
        rule: impl Into<Cow<'static, str>>,
    ) -> Self {
        Self {
            field: field.into(),
            value,
            rule: rule.into(),
        }
    }
}

/// A tunable parameter outside its bounds (or non-finite):
/// `parameter {name} = {value} is outside its bounds [{lower}, {upper}]`.
///
/// ```
/// use auv_core::OutOfBounds;
///
/// let e = OutOfBounds::new("c_x", 9.0, 0.1, 5.0);
/// assert_eq!(e.to_string(), "parameter c_x = 9 is outside its bounds [0.1, 5]");
/// ```
#[derive(Debug, Clone, PartialEq, Error)]
#[error("parameter {name} = {value} is outside its bounds [{lower}, {upper}]")]
#[non_exhaustive]
pub struct OutOfBounds {
    /// The parameter's name (`c_x`, `lambda_x`, …).
    pub name: Cow<'static, str>,
    /// The value.
    pub value: f64,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
}

impl OutOfBounds {
    /// `name = value` lies outside `[lower, upper]`.
    pub fn new(name: impl Into<Cow<'static, str>>, value: f64, lower: f64, upper: f64) -> Self {
        Self {
            name: name.into(),
            value,
            lower,
            upper,
        }
    }
}

/// A vector of the wrong length: `{field} has length {got}, expected {expected}`.
///
/// ```
/// use auv_core::WrongLength;
///
/// let e = WrongLength::new("params", 17, 16);
/// assert_eq!(e.to_string(), "params has length 16, expected 17");
/// ```
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{field} has length {got}, expected {expected}")]
#[non_exhaustive]
pub struct WrongLength {
    /// Which vector.
    pub field: Cow<'static, str>,
    /// Expected length.
    pub expected: usize,
    /// Actual length.
    pub got: usize,
}

impl WrongLength {
    /// `field` has `got` entries where `expected` are needed.
    pub fn new(field: impl Into<Cow<'static, str>>, expected: usize, got: usize) -> Self {
        Self {
            field: field.into(),
            expected,
            got,
        }
    }
}

/// What can go wrong in an integrator.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum CoreError {
    /// A setting is outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// The adaptive step size fell below its minimum (stiff or blowing-up system).
    #[error("step size underflow at t = {t}: h = {h:e} is below the minimum {h_min:e}")]
    StepSizeUnderflow {
        /// Time at which it happened.
        t: f64,
        /// The step size that was rejected.
        h: f64,
        /// The minimum allowed step.
        h_min: f64,
    },
    /// The state became non-finite.
    #[error("state became non-finite at t = {t}")]
    NonFinite {
        /// Time at which it happened.
        t: f64,
    },
    /// The adaptive integrator used up its step budget.
    #[error("too many steps ({steps}) before reaching t = {t_end}")]
    TooManySteps {
        /// Steps taken.
        steps: usize,
        /// Target time.
        t_end: f64,
    },
}

impl CoreError {
    /// A [`CoreError::Invalid`]: `field = value` breaks `rule`.
    pub fn invalid(
        field: impl Into<Cow<'static, str>>,
        value: f64,
        rule: impl Into<Cow<'static, str>>,
    ) -> Self {
        Self::Invalid(InvalidValue::new(field, value, rule))
    }
}

/// The crate's error under the name every auvlab crate gives it.
pub type Error = CoreError;

/// `Result` with this crate's [`Error`] as the default error type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
