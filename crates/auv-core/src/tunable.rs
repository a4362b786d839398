//! The vocabulary of tunable parameter vectors, shared by every controller an optimiser tunes
//! (ANS, ANFSGA, ANFSMC, the MPC weights): a bound per parameter and the encoding in which an
//! optimiser searches it.
//!
//! A controller's parameter type lists its names, [`ParamBound`]s and values in one fixed
//! order (its *vector order*); `experiments::tuning` maps an optimiser's encoded vector to a
//! parameter table through [`ParamBound::decode`].

/// How a parameter is searched by an optimiser.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    /// The optimiser sees the value itself.
    Linear,
    /// The optimiser sees log₁₀ of the value (for scale parameters spanning decades).
    Log10,
}

/// Bounds and encoding of one parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamBound {
    /// Lower bound (value, not encoded).
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Encoding.
    pub encoding: Encoding,
}

impl ParamBound {
    /// A linearly searched bound.
    pub const fn linear(lower: f64, upper: f64) -> Self {
        Self {
            lower,
            upper,
            encoding: Encoding::Linear,
        }
    }

    /// A bound searched in log₁₀ (both ends must be > 0).
    pub const fn log10(lower: f64, upper: f64) -> Self {
        Self {
            lower,
            upper,
            encoding: Encoding::Log10,
        }
    }

    /// `true` when `x` is finite and inside [lower, upper].
    pub fn contains(&self, x: f64) -> bool {
        x.is_finite() && x >= self.lower && x <= self.upper
    }

    /// The bounds of the encoded coordinate.
    pub fn encoded(&self) -> (f64, f64) {
        match self.encoding {
            Encoding::Linear => (self.lower, self.upper),
            Encoding::Log10 => (self.lower.log10(), self.upper.log10()),
        }
    }

    /// Encodes a value.
    pub fn encode(&self, value: f64) -> f64 {
        match self.encoding {
            Encoding::Linear => value,
            Encoding::Log10 => value.log10(),
        }
    }

    /// Decodes an optimiser's coordinate, clamping round-off at the bounds (a non-finite
    /// coordinate stays non-finite so that the caller's bound check rejects it).
    pub fn decode(&self, x: f64) -> f64 {
        let raw = match self.encoding {
            Encoding::Linear => x,
            Encoding::Log10 => 10f64.powf(x),
        };
        if raw.is_finite() {
            raw.clamp(self.lower, self.upper)
        } else {
            raw
        }
    }
}

/// Top-level keys of a parameter file that are metadata, not parameters: written by
/// `auvlab tune` (`cost`, `controller`, `command`, tables `settings`, `tuning`, `history`,
/// `provenance`) and ignored by every controller's parameter reader.
pub const PARAMS_FILE_METADATA_KEYS: [&str; 7] = [
    "cost",
    "controller",
    "command",
    "settings",
    "tuning",
    "history",
    "provenance",
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn encode_decode_round_trip_and_clamp() {
        let b = ParamBound::log10(0.1, 500.0);
        assert_eq!(b.encoded(), (-1.0, 500f64.log10()));
        assert!((b.decode(b.encode(20.0)) - 20.0).abs() < 1e-12);
        assert_eq!(b.decode(3.0), 500.0);
        assert!(b.decode(f64::NAN).is_nan());
        let l = ParamBound::linear(0.2, 5.0);
        assert_eq!(l.decode(5.0 + 1e-15), 5.0);
        assert!(l.contains(0.2) && !l.contains(5.1) && !l.contains(f64::INFINITY));
    }
}
