//! The vocabulary of tunable parameter vectors, shared by every controller an optimiser tunes
//! or a parameter file configures (ANS, ANFSGA, ANFSMC, the MPC settings): a bound per
//! parameter, the encoding in which an optimiser searches it, and one trait,
//! [`ParamVector`], that gives every controller's parameter type the same vector and
//! name→value forms.
//!
//! A parameter type lists its names, [`ParamBound`]s and values in one fixed order (its
//! *vector order*). Everything else is provided once here: the bound check naming the
//! parameter and its range, the encoded vector an optimiser searches
//! ([`ParamVector::encode`], [`ParamVector::decode`]) and a dependency-free name→value table
//! ([`ParamVector::from_values`], [`ParamVector::to_values`]). With the `toml` feature,
//! [`ParamToml`] reads and writes that table as TOML. This module does no I/O.

use crate::error::{InvalidValue, OutOfBounds, WrongLength};
use std::borrow::Cow;
use thiserror::Error;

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

/// What kind of value a parameter holds. Every kind is carried as an `f64` in the vector
/// form (exactly: counts stay far below 2⁵³).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamKind {
    /// A real number.
    Real,
    /// A non-negative integer (a horizon, a swarm size): an integral `f64` in the vector.
    Count,
    /// An on/off switch: 0 or 1 in the vector.
    Flag,
}

/// One value of a name→value parameter table, whatever format it was read from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamValue {
    /// A floating-point number.
    Real(f64),
    /// An integer (accepted for a real parameter too).
    Integer(i64),
    /// A boolean.
    Flag(bool),
    /// A value of another type, by its type's name (`string`, `table`, …); always an error.
    Other(&'static str),
}

impl ParamValue {
    /// The name of the value's type, as error messages print it.
    pub fn type_name(&self) -> &'static str {
        match self {
            Self::Real(_) => "float",
            Self::Integer(_) => "integer",
            Self::Flag(_) => "boolean",
            Self::Other(t) => t,
        }
    }
}

/// What can go wrong when a parameter vector or table is read. Each controller crate maps
/// it into its own error type (`ParamVector::Error: From<ParamError>`), keeping the message.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ParamError {
    /// A value outside its bounds (or non-finite).
    #[error(transparent)]
    OutOfBounds(#[from] OutOfBounds),
    /// A value that breaks its kind's rule (a negative or fractional count, a flag other
    /// than 0 or 1).
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// A vector of the wrong length.
    #[error(transparent)]
    Length(#[from] WrongLength),
    /// A table key that names no parameter.
    #[error("unknown parameter `{key}`; the {controller} parameters are {allowed}")]
    UnknownKey {
        /// The key.
        key: String,
        /// The controller, as [`ParamVector::CONTROLLER`].
        controller: &'static str,
        /// Every parameter name, comma-separated.
        allowed: String,
    },
    /// A table value of the wrong type.
    #[error("parameter `{name}` must be {expected}, got {got}")]
    WrongType {
        /// The parameter's name.
        name: String,
        /// What it must be (`a number`, `an integer`, `a boolean`).
        expected: &'static str,
        /// The type it has.
        got: &'static str,
    },
    /// Text that is not a TOML table (the parser's error, with its line and column).
    #[cfg(feature = "toml")]
    #[error(transparent)]
    Syntax(toml::de::Error),
}

/// `{stem}_{dof}` for parameter `i` of a DOF-major vector with `stems.len()` parameters per
/// DOF (`c_x, a_x, …, gamma_psi`; DOF suffixes from [`crate::DOF_NAMES`]).
pub fn dof_major_name(stems: &[&str], i: usize) -> String {
    format!(
        "{}_{}",
        stems[i % stems.len()],
        crate::DOF_NAMES[i / stems.len()]
    )
}

/// A controller's parameters as one named, bounded vector: the one abstraction behind the
/// optimisers' search space, parameter files and reports.
///
/// An implementation gives the names, bounds, kinds and the unchecked conversions to and
/// from the vector; every checked conversion is provided and agrees across controllers:
/// an out-of-bounds value is an error naming the parameter and its range, an unknown table
/// key an error naming the key and every allowed name.
///
/// ```
/// use auv_core::{ParamBound, ParamError, ParamValue, ParamVector};
///
/// #[derive(Debug, Clone, Copy, PartialEq, Default)]
/// struct Gains { kp: f64, kd: f64 }
///
/// impl ParamVector for Gains {
///     type Error = ParamError;
///     const CONTROLLER: &'static str = "PD";
///     const LEN: usize = 2;
///     fn name(i: usize) -> std::borrow::Cow<'static, str> { ["kp", "kd"][i].into() }
///     fn bound(i: usize) -> ParamBound {
///         [ParamBound::log10(0.1, 100.0), ParamBound::linear(0.0, 10.0)][i]
///     }
///     fn hand_set() -> Self { Gains { kp: 4.0, kd: 2.0 } }
///     fn to_vector(&self) -> Vec<f64> { vec![self.kp, self.kd] }
///     fn from_vector_unchecked(v: &[f64]) -> Self { Gains { kp: v[0], kd: v[1] } }
/// }
///
/// let g = Gains::from_values([("kd", ParamValue::Real(3.0))], &Gains::hand_set()).unwrap();
/// assert_eq!(g, Gains { kp: 4.0, kd: 3.0 });
/// assert_eq!(Gains::decode(&g.encode()).unwrap().kd, 3.0);
/// let e = Gains::from_vector(&[4.0, 11.0]).unwrap_err().to_string();
/// assert_eq!(e, "parameter kd = 11 is outside its bounds [0, 10]");
/// let e = Gains::from_values([("ki", ParamValue::Real(1.0))], &g).unwrap_err().to_string();
/// assert_eq!(e, "unknown parameter `ki`; the PD parameters are kp, kd");
/// ```
pub trait ParamVector: Sized + Clone + Default {
    /// The error of the checked conversions (the controller crate's own error type).
    type Error: From<ParamError>;
    /// The controller's name as error messages print it (`ANS`, `ANFSGA`, …).
    const CONTROLLER: &'static str;
    /// The number of parameters.
    const LEN: usize;

    /// The name of parameter `i` (< [`Self::LEN`]), as parameter files spell it.
    fn name(i: usize) -> Cow<'static, str>;
    /// The bounds and encoding of parameter `i`.
    fn bound(i: usize) -> ParamBound;
    /// The kind of parameter `i` (default: [`ParamKind::Real`]).
    fn kind(_i: usize) -> ParamKind {
        ParamKind::Real
    }
    /// The hand-set values (documented with the controller): an optimiser's warm start,
    /// fixed in code so that a recorded tuning command regenerates its result.
    fn hand_set() -> Self;
    /// The values in vector order ([`Self::LEN`] entries).
    fn to_vector(&self) -> Vec<f64>;
    /// The parameters of a vector of [`Self::LEN`] values, unchecked: callers use
    /// [`Self::from_vector`].
    fn from_vector_unchecked(v: &[f64]) -> Self;

    /// Checks every value against its bound, in vector order; the error names the first
    /// parameter outside and its range. Types with rules across parameters override it.
    fn validate(&self) -> Result<(), Self::Error> {
        for (i, x) in self.to_vector().into_iter().enumerate() {
            let b = Self::bound(i);
            if !b.contains(x) {
                return Err(
                    ParamError::from(OutOfBounds::new(Self::name(i), x, b.lower, b.upper)).into(),
                );
            }
        }
        Ok(())
    }

    /// The parameter names in vector order.
    fn names() -> Vec<String> {
        (0..Self::LEN).map(|i| Self::name(i).into_owned()).collect()
    }

    /// The bounds in vector order.
    fn bounds() -> Vec<ParamBound> {
        (0..Self::LEN).map(Self::bound).collect()
    }

    /// The parameters of a vector of values, checked: its length, each value's kind
    /// (integral counts, 0/1 flags) and [`Self::validate`].
    fn from_vector(v: &[f64]) -> Result<Self, Self::Error> {
        if v.len() != Self::LEN {
            return Err(ParamError::from(WrongLength::new("params", Self::LEN, v.len())).into());
        }
        for (i, &x) in v.iter().enumerate() {
            let rule = match Self::kind(i) {
                ParamKind::Real => None,
                ParamKind::Count => {
                    (!(x >= 0.0 && x.fract() == 0.0)).then_some("must be a non-negative integer")
                }
                ParamKind::Flag => (x != 0.0 && x != 1.0).then_some("must be 0 or 1 (a flag)"),
            };
            if let Some(rule) = rule {
                return Err(ParamError::from(InvalidValue::new(Self::name(i), x, rule)).into());
            }
        }
        let p = Self::from_vector_unchecked(v);
        p.validate()?;
        Ok(p)
    }

    /// Bounds of the encoded vector an optimiser searches (log₁₀ where
    /// [`Encoding::Log10`]).
    fn encoded_bounds() -> Vec<(f64, f64)> {
        (0..Self::LEN).map(|i| Self::bound(i).encoded()).collect()
    }

    /// The encoded vector.
    fn encode(&self) -> Vec<f64> {
        let v = self.to_vector();
        (0..Self::LEN)
            .map(|i| Self::bound(i).encode(v[i]))
            .collect()
    }

    /// Decodes an optimiser's vector ([`ParamBound::decode`]: round-off clamped at the
    /// bounds), then checks it ([`Self::from_vector`]).
    fn decode(x: &[f64]) -> Result<Self, Self::Error> {
        if x.len() != Self::LEN {
            return Err(ParamError::from(WrongLength::new("params", Self::LEN, x.len())).into());
        }
        let v: Vec<f64> = (0..Self::LEN)
            .map(|i| Self::bound(i).decode(x[i]))
            .collect();
        Self::from_vector(&v)
    }

    /// Reads a name→value table over `base`: every entry must name a parameter
    /// ([`ParamError::UnknownKey`] otherwise) and have its kind's type (a number for a real,
    /// an integer for a count, a boolean for a flag); absent names keep `base`'s value; the
    /// result is checked ([`Self::from_vector`]).
    fn from_values<'a, I>(entries: I, base: &Self) -> Result<Self, Self::Error>
    where
        I: IntoIterator<Item = (&'a str, ParamValue)>,
    {
        let names = Self::names();
        let mut v = base.to_vector();
        for (key, value) in entries {
            let Some(i) = names.iter().position(|n| n == key) else {
                return Err(ParamError::UnknownKey {
                    key: key.to_string(),
                    controller: Self::CONTROLLER,
                    allowed: names.join(", "),
                }
                .into());
            };
            let wrong = |expected| ParamError::WrongType {
                name: key.to_string(),
                expected,
                got: value.type_name(),
            };
            v[i] = match (Self::kind(i), value) {
                (ParamKind::Real, ParamValue::Real(f)) => f,
                (ParamKind::Real, ParamValue::Integer(n)) => n as f64,
                (ParamKind::Real, _) => return Err(wrong("a number").into()),
                (ParamKind::Count, ParamValue::Integer(n)) if n < 0 => {
                    return Err(ParamError::from(InvalidValue::new(
                        key.to_string(),
                        n as f64,
                        "must be a non-negative integer",
                    ))
                    .into());
                }
                (ParamKind::Count, ParamValue::Integer(n)) => n as f64,
                (ParamKind::Count, _) => return Err(wrong("an integer").into()),
                (ParamKind::Flag, ParamValue::Flag(b)) => f64::from(u8::from(b)),
                (ParamKind::Flag, _) => return Err(wrong("a boolean").into()),
            };
        }
        Self::from_vector(&v)
    }

    /// Every parameter as a name→value entry, vector order, each of its kind's type.
    fn to_values(&self) -> Vec<(String, ParamValue)> {
        self.to_vector()
            .into_iter()
            .enumerate()
            .map(|(i, x)| {
                let value = match Self::kind(i) {
                    ParamKind::Real => ParamValue::Real(x),
                    ParamKind::Count => ParamValue::Integer(x as i64),
                    ParamKind::Flag => ParamValue::Flag(x != 0.0),
                };
                (Self::name(i).into_owned(), value)
            })
            .collect()
    }
}

/// The TOML form of a [`ParamVector`]'s name→value table (feature `toml`): top-level keys
/// named as [`ParamVector::names`], numbers, integers or booleans by kind. Parsing text is
/// all it does (no I/O); reading a *file* with other keys (the metadata `auvlab tune`
/// writes) is the caller's business: strip them first, or use
/// [`ParamToml::from_tuned_file`], which reads only the parameters.
#[cfg(feature = "toml")]
pub trait ParamToml: ParamVector {
    /// Reads a TOML table over `base` ([`ParamVector::from_values`]: an unknown key, a
    /// value of the wrong type or out of bounds is an error naming it).
    fn from_table_over(table: &toml::Table, base: &Self) -> Result<Self, Self::Error> {
        Self::from_values(table.iter().map(|(k, v)| (k.as_str(), toml_value(v))), base)
    }

    /// As [`ParamToml::from_table_over`] over the defaults.
    fn from_table(table: &toml::Table) -> Result<Self, Self::Error> {
        Self::from_table_over(table, &Self::default())
    }

    /// As [`ParamToml::from_table`], from TOML text.
    fn from_toml_str(text: &str) -> Result<Self, Self::Error> {
        Self::from_table(&parse_toml(text)?)
    }

    /// Reads the parameters of a file written by `auvlab tune` (an embedded tuned default)
    /// over `base`: the keys that name a parameter, every other key (its metadata) left
    /// aside.
    fn from_tuned_file(text: &str, base: &Self) -> Result<Self, Self::Error> {
        let table = parse_toml(text)?;
        let names = Self::names();
        Self::from_values(
            names
                .iter()
                .filter_map(|n| table.get(n).map(|v| (n.as_str(), toml_value(v)))),
            base,
        )
    }

    /// Every parameter as a TOML table, vector order (floats, integers, booleans by kind).
    fn to_table(&self) -> toml::Table {
        self.to_values()
            .into_iter()
            .map(|(n, v)| {
                let v = match v {
                    ParamValue::Real(f) => toml::Value::Float(f),
                    ParamValue::Integer(n) => toml::Value::Integer(n),
                    ParamValue::Flag(b) => toml::Value::Boolean(b),
                    ParamValue::Other(_) => unreachable!("to_values writes no other type"),
                };
                (n, v)
            })
            .collect()
    }
}

#[cfg(feature = "toml")]
impl<P: ParamVector> ParamToml for P {}

#[cfg(feature = "toml")]
fn parse_toml(text: &str) -> Result<toml::Table, ParamError> {
    toml::from_str(text).map_err(ParamError::Syntax)
}

#[cfg(feature = "toml")]
fn toml_value(v: &toml::Value) -> ParamValue {
    match v {
        toml::Value::Float(f) => ParamValue::Real(*f),
        toml::Value::Integer(n) => ParamValue::Integer(*n),
        toml::Value::Boolean(b) => ParamValue::Flag(*b),
        other => ParamValue::Other(other.type_str()),
    }
}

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

    /// A mixed-kind vector: a real, a count, a flag.
    #[derive(Debug, Clone, Copy, PartialEq, Default)]
    struct Mixed {
        gain: f64,
        steps: usize,
        on: bool,
    }

    impl ParamVector for Mixed {
        type Error = ParamError;
        const CONTROLLER: &'static str = "mixed";
        const LEN: usize = 3;
        fn name(i: usize) -> Cow<'static, str> {
            ["gain", "steps", "on"][i].into()
        }
        fn bound(i: usize) -> ParamBound {
            [
                ParamBound::log10(0.1, 10.0),
                ParamBound::linear(1.0, 100.0),
                ParamBound::linear(0.0, 1.0),
            ][i]
        }
        fn kind(i: usize) -> ParamKind {
            [ParamKind::Real, ParamKind::Count, ParamKind::Flag][i]
        }
        fn hand_set() -> Self {
            Self {
                gain: 1.0,
                steps: 10,
                on: true,
            }
        }
        fn to_vector(&self) -> Vec<f64> {
            vec![self.gain, self.steps as f64, f64::from(u8::from(self.on))]
        }
        fn from_vector_unchecked(v: &[f64]) -> Self {
            Self {
                gain: v[0],
                steps: v[1] as usize,
                on: v[2] != 0.0,
            }
        }
    }

    #[test]
    fn kinds_are_checked_in_vectors_and_tables() {
        let h = Mixed::hand_set();
        assert_eq!(Mixed::from_vector(&h.to_vector()).unwrap(), h);
        for (v, field) in [
            ([1.0, 2.5, 1.0], "steps"),
            ([1.0, -1.0, 1.0], "steps"),
            ([1.0, 2.0, 0.5], "on"),
        ] {
            let e = Mixed::from_vector(&v).unwrap_err();
            assert!(
                matches!(&e, ParamError::Invalid(v) if v.field == field),
                "{e}"
            );
        }
        let e = Mixed::from_vector(&[1.0, 0.0, 1.0])
            .unwrap_err()
            .to_string();
        assert_eq!(e, "parameter steps = 0 is outside its bounds [1, 100]");
        assert_eq!(
            Mixed::from_vector(&[1.0]).unwrap_err(),
            ParamError::Length(WrongLength::new("params", 3, 1))
        );
        let p = Mixed::from_values(
            [
                ("steps", ParamValue::Integer(7)),
                ("on", ParamValue::Flag(false)),
                ("gain", ParamValue::Integer(2)),
            ],
            &h,
        )
        .unwrap();
        assert_eq!(
            p,
            Mixed {
                gain: 2.0,
                steps: 7,
                on: false
            }
        );
        let back: Vec<_> = p.to_values();
        assert_eq!(
            back,
            vec![
                ("gain".to_string(), ParamValue::Real(2.0)),
                ("steps".to_string(), ParamValue::Integer(7)),
                ("on".to_string(), ParamValue::Flag(false)),
            ]
        );
        for (entry, want) in [
            (
                ("steps", ParamValue::Real(2.0)),
                "must be an integer, got float",
            ),
            (
                ("on", ParamValue::Integer(1)),
                "must be a boolean, got integer",
            ),
            (
                ("gain", ParamValue::Other("string")),
                "must be a number, got string",
            ),
            (
                ("steps", ParamValue::Integer(-3)),
                "steps = -3: must be a non-negative",
            ),
            (
                ("gainz", ParamValue::Real(1.0)),
                "`gainz`; the mixed parameters are gain, steps, on",
            ),
        ] {
            let e = Mixed::from_values([entry], &h).unwrap_err().to_string();
            assert!(e.contains(want), "{e}");
        }
    }

    #[test]
    fn dof_major_names_run_over_the_dofs() {
        let stems = ["c", "gamma"];
        assert_eq!(dof_major_name(&stems, 0), "c_x");
        assert_eq!(dof_major_name(&stems, 3), "gamma_y");
        assert_eq!(dof_major_name(&stems, 11), "gamma_psi");
    }
}
