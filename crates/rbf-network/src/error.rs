//! The crate's single error type.

use std::fmt;

/// Everything that can go wrong when building or using a network.
///
/// Every variant names the offending field (as `axes[1].width`, `x[0]`, `gamma`, ...) and,
/// for value errors, the allowed range, so a configuration mistake can be fixed from the
/// message alone. Nothing in this crate panics on bad input: it returns one of these.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RbfError {
    /// A slice or list has the wrong length.
    #[error("`{field}` has length {actual}, expected {expected}")]
    Length {
        /// Name of the argument or field.
        field: &'static str,
        /// Length required.
        expected: usize,
        /// Length given.
        actual: usize,
    },
    /// A list that must not be empty is empty (no axes, no centres, no inputs).
    #[error("`{field}` is empty: at least one entry is required")]
    Empty {
        /// Name of the argument or field.
        field: &'static str,
    },
    /// A scalar parameter or input value is outside its allowed range (this includes NaN and
    /// infinities where only finite values make sense).
    #[error("invalid {} = {value}: allowed {allowed}", FieldName(.field, .index))]
    OutOfRange {
        /// Name of the argument or field (for indexed fields, the name of the list).
        field: &'static str,
        /// Position in the list, for indexed fields (an axis, a centre, an input component).
        index: Option<usize>,
        /// The rejected value.
        value: f64,
        /// Human-readable allowed range.
        allowed: &'static str,
    },
    /// `adapt` was called after an `evaluate` that failed, so there are no activations that
    /// belong to the current input; the weights are left unchanged.
    #[error("no valid activations to adapt with: the last `evaluate` failed")]
    NoActivations,
}

/// Formats `field`, `field[i]` or `field[i].sub` (for `axes[i].width` style names, the
/// sub-field is written after a `.` in `field`, as `"axes.width"`).
struct FieldName<'a>(&'a &'static str, &'a Option<usize>);

impl fmt::Display for FieldName<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.0.split_once('.'), self.1) {
            (Some((list, sub)), Some(i)) => write!(f, "`{list}[{i}].{sub}`"),
            (None, Some(i)) => write!(f, "`{}[{i}]`", self.0),
            _ => write!(f, "`{}`", self.0),
        }
    }
}

impl RbfError {
    pub(crate) fn range(field: &'static str, value: f64, allowed: &'static str) -> Self {
        RbfError::OutOfRange {
            field,
            index: None,
            value,
            allowed,
        }
    }

    pub(crate) fn range_at(
        field: &'static str,
        index: usize,
        value: f64,
        allowed: &'static str,
    ) -> Self {
        RbfError::OutOfRange {
            field,
            index: Some(index),
            value,
            allowed,
        }
    }

    /// The name of the offending field as written in the message (`axes[1].width`, `gamma`).
    pub fn field(&self) -> String {
        match self {
            RbfError::Length { field, .. } | RbfError::Empty { field } => (*field).to_string(),
            RbfError::OutOfRange { field, index, .. } => FieldName(field, index)
                .to_string()
                .trim_matches('`')
                .to_string(),
            RbfError::NoActivations => "activations".to_string(),
        }
    }
}

/// The crate's error under the name every auvlab crate gives it.
pub type Error = RbfError;

/// `Result` with this crate's [`Error`] as the default error type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Checks that `x` has `expected` entries, all finite.
#[inline]
pub(crate) fn check_input(x: &[f64], expected: usize) -> Result<(), Error> {
    if x.len() != expected {
        return Err(RbfError::Length {
            field: "x",
            expected,
            actual: x.len(),
        });
    }
    // Branch-free accumulation: the sum of finite values times zero is zero; any NaN/inf
    // makes it NaN. Only on that (cold) path do we look for the culprit.
    let probe: f64 = x.iter().map(|v| v * 0.0).sum();
    if probe != 0.0
        && let Some((i, &v)) = x.iter().enumerate().find(|(_, v)| !v.is_finite())
    {
        return Err(RbfError::range_at("x", i, v, "finite values"));
    }
    Ok(())
}

/// Checks an output buffer length.
#[inline]
pub(crate) fn check_len(field: &'static str, len: usize, expected: usize) -> Result<(), Error> {
    if len == expected {
        Ok(())
    } else {
        Err(RbfError::Length {
            field,
            expected,
            actual: len,
        })
    }
}
