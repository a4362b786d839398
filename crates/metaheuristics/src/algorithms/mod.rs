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
