//! Errors of the core crate.

use thiserror::Error;

/// What can go wrong in an integrator.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum CoreError {
    /// A setting is outside its allowed range.
    #[error("invalid {field}: {value} ({rule})")]
    InvalidSetting {
        /// The setting's name.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// The rule it breaks.
        rule: &'static str,
    },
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
