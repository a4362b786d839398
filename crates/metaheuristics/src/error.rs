//! The crate's error type.

/// Everything that can go wrong when configuring or running an optimiser.
///
/// Every variant names the offending field and, where there is one, the allowed range,
/// so that a command line can show it to the user verbatim.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// The bounds have no dimensions.
    #[error("bounds: the dimension must be at least 1 (got 0)")]
    EmptyBounds,
    /// The lower and upper bound vectors differ in length.
    #[error("bounds: lower has {lower} components but upper has {upper}")]
    BoundsLengthMismatch {
        /// Length of the lower bound vector.
        lower: usize,
        /// Length of the upper bound vector.
        upper: usize,
    },
    /// A bound is NaN or infinite.
    #[error(
        "bounds: component {index} is not finite (lower = {lower}, upper = {upper}); bounds must be finite numbers"
    )]
    NonFiniteBound {
        /// Component index.
        index: usize,
        /// Lower bound of that component.
        lower: f64,
        /// Upper bound of that component.
        upper: f64,
    },
    /// A lower bound is not strictly below its upper bound.
    #[error("bounds: component {index} has lower = {lower} >= upper = {upper}; need lower < upper")]
    InvertedBound {
        /// Component index.
        index: usize,
        /// Lower bound of that component.
        lower: f64,
        /// Upper bound of that component.
        upper: f64,
    },
    /// The population is smaller than the algorithm needs.
    #[error("population: {algorithm} needs at least {min} agents (got {got})")]
    PopulationTooSmall {
        /// Algorithm name.
        algorithm: &'static str,
        /// Minimum population size.
        min: usize,
        /// Requested population size.
        got: usize,
    },
    /// The budget allows no iteration at all.
    #[error("budget: {0}")]
    Budget(String),
    /// An algorithm parameter is outside its allowed range.
    #[error("parameter `{name}` = {value} is out of range: {allowed}")]
    Parameter {
        /// Parameter name (`Struct.field`).
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Human-readable allowed range.
        allowed: &'static str,
    },
    /// A warm-start position has the wrong dimension, is not finite or lies outside the box.
    #[error("initial population: {0}")]
    InitialPopulation(String),
    /// An unknown algorithm or benchmark-function name.
    #[error("unknown {kind} `{name}`; allowed: {allowed}")]
    UnknownName {
        /// What was being looked up ("algorithm", "function").
        kind: &'static str,
        /// The name given.
        name: String,
        /// Comma-separated list of the allowed names.
        allowed: String,
    },
    /// A study setting is out of range.
    #[error("study: {0}")]
    Study(String),
    /// The thread pool could not be built.
    #[error("thread pool: {0}")]
    ThreadPool(String),
}

/// Shorthand for `Result<T, metaheuristics::Error>`.
pub type Result<T> = std::result::Result<T, Error>;
