//! The figures, by study.

pub(crate) mod compare;
pub(crate) mod tracking;
pub(crate) mod tuning;
