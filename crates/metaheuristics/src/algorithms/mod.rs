//! The algorithms, one parameter type (with the original papers' defaults) and one state
//! type each.

pub mod ga;
pub mod goa;
pub mod gwo;
pub mod igwo_dlh;
pub mod pso;
pub mod qpso;
pub mod random_search;
pub mod sma;

use crate::error::{Error, Result};

/// [`Error::Parameter`] naming `name` unless `v` is a finite number > 0.
pub(crate) fn check_positive(v: f64, name: &'static str) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::Parameter {
            name,
            value: v,
            allowed: "a finite number > 0",
        })
    }
}

/// [`Error::Parameter`] naming `name` unless `v` is a finite number >= 0.
pub(crate) fn check_nonnegative(v: f64, name: &'static str) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::Parameter {
            name,
            value: v,
            allowed: "a finite number >= 0",
        })
    }
}
