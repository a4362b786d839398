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
    /// An algorithm's parameter object does not deserialise into its parameter struct
    /// ([`crate::study::Algorithm::configure`]).
    #[error("params for {algorithm}: {cause}")]
    AlgorithmParams {
        /// The algorithm's name.
        algorithm: &'static str,
        /// The deserialiser's error (an unknown field, a wrong type), shown in the message.
        cause: Source,
    },
    /// The thread pool could not be built (rayon's error, shown in the message).
    #[error("thread pool: {0}")]
    ThreadPool(Source),
}

/// A cause kept whole behind an [`Arc`](std::sync::Arc), so that [`Error`] stays `Clone` and
/// `PartialEq` (two causes are equal when their messages are). The variant that holds one
/// shows it in its message and does not return it from `source()` again (`docs/errors.md`).
#[derive(Debug, Clone)]
pub struct Source(std::sync::Arc<dyn std::error::Error + Send + Sync>);

impl Source {
    /// Wraps `e`.
    pub fn new(e: impl std::error::Error + Send + Sync + 'static) -> Self {
        Self(std::sync::Arc::new(e))
    }

    /// The wrapped error.
    pub fn get(&self) -> &(dyn std::error::Error + Send + Sync + 'static) {
        &*self.0
    }
}

impl PartialEq for Source {
    fn eq(&self, other: &Self) -> bool {
        std::sync::Arc::ptr_eq(&self.0, &other.0) || self.0.to_string() == other.0.to_string()
    }
}

impl std::fmt::Display for Source {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

impl std::error::Error for Source {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.0.source()
    }
}

/// Shorthand for `Result<T, metaheuristics::Error>`.
pub type Result<T> = std::result::Result<T, Error>;
