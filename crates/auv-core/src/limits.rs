//! Per-axis limits of the generalised force τ, validated once.
//!
//! Every controller and the vehicle model bound the body-frame force τ = [X, Y, Z, K, M, N]
//! (paper eq. (1)) axis by axis. [`TauLimits`] is the one place where such limits are checked:
//! a value of this type has six entries, each > 0, where +∞ marks an unlimited axis
//! ([`TauLimits::new`]); [`TauLimits::finite`] additionally refuses +∞ (an optimiser's box
//! needs finite bounds).
//!
//! ```
//! use auv_core::{Tau, TauLimits};
//!
//! let lim = TauLimits::new(Tau::new(300.0, 8000.0, 1000.0, 10.0, 200.0, f64::INFINITY))?;
//! assert_eq!(lim.as_tau()[0], 300.0);
//! assert!(TauLimits::finite(*lim.as_tau()).is_err());
//! let e = TauLimits::new(Tau::new(1.0, 1.0, -1.0, 1.0, 1.0, 1.0)).unwrap_err();
//! assert_eq!(e.field, "tau_max[2]");
//! # Ok::<(), auv_core::InvalidValue>(())
//! ```

use crate::error::InvalidValue;
use crate::types::Tau;

/// The names of the six entries, as errors report them.
const FIELDS: [&str; 6] = [
    "tau_max[0]",
    "tau_max[1]",
    "tau_max[2]",
    "tau_max[3]",
    "tau_max[4]",
    "tau_max[5]",
];

/// The rule of [`TauLimits::new`].
const RULE_POSITIVE: &str = "must be > 0 (N or N m; infinite for no limit)";
/// The rule of [`TauLimits::finite`].
const RULE_FINITE: &str = "must be finite and > 0 (N or N m)";

/// Six validated per-axis limits of the generalised force τ (N for X, Y, Z; N·m for K, M, N).
///
/// Built only through [`TauLimits::new`] (each entry > 0, +∞ allowed) or
/// [`TauLimits::finite`] (each entry finite and > 0); NaN, zero and negative entries are
/// refused with an [`InvalidValue`] naming the first offending entry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TauLimits(Tau);

impl TauLimits {
    /// No limit on any axis (every entry +∞).
    pub const UNLIMITED: Self = Self(Tau::new(
        f64::INFINITY,
        f64::INFINITY,
        f64::INFINITY,
        f64::INFINITY,
        f64::INFINITY,
        f64::INFINITY,
    ));

    /// Limits with every entry > 0; +∞ leaves that axis unlimited.
    pub fn new(tau_max: Tau) -> Result<Self, InvalidValue> {
        Self::check(tau_max, |t| t > 0.0, RULE_POSITIVE)
    }

    /// Limits with every entry finite and > 0 (for a box that must be bounded).
    pub fn finite(tau_max: Tau) -> Result<Self, InvalidValue> {
        Self::check(tau_max, |t| t.is_finite() && t > 0.0, RULE_FINITE)
    }

    fn check(
        tau_max: Tau,
        ok: impl Fn(f64) -> bool,
        rule: &'static str,
    ) -> Result<Self, InvalidValue> {
        // `t > 0.0` is false for NaN, so NaN is refused by both rules.
        match tau_max.iter().position(|&t| !ok(t)) {
            None => Ok(Self(tau_max)),
            Some(i) => Err(InvalidValue::new(FIELDS[i], tau_max[i], rule)),
        }
    }

    /// The limits as a force vector.
    #[inline]
    pub fn as_tau(&self) -> &Tau {
        &self.0
    }

    /// Whether every axis has a finite limit.
    pub fn is_bounded(&self) -> bool {
        self.0.iter().all(|t| t.is_finite())
    }
}

impl From<TauLimits> for Tau {
    fn from(limits: TauLimits) -> Self {
        limits.0
    }
}

impl TryFrom<Tau> for TauLimits {
    type Error = InvalidValue;
    fn try_from(tau_max: Tau) -> Result<Self, InvalidValue> {
        Self::new(tau_max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positive_entries_and_infinity_are_accepted() {
        let t = Tau::new(1.0, 2.0, 3.0, 4.0, 5.0, f64::INFINITY);
        let l = TauLimits::new(t).unwrap();
        assert_eq!(*l.as_tau(), t);
        assert!(!l.is_bounded());
        assert_eq!(Tau::from(l), t);
        assert_eq!(TauLimits::try_from(t), Ok(l));
        assert!(
            TauLimits::UNLIMITED
                .as_tau()
                .iter()
                .all(|v| *v == f64::INFINITY)
        );
        assert!(TauLimits::finite(Tau::repeat(1e-300)).unwrap().is_bounded());
    }

    #[test]
    fn each_bad_entry_is_named_with_the_rule() {
        for i in 0..6 {
            for bad in [0.0, -1.0, f64::NAN, f64::NEG_INFINITY] {
                let mut t = Tau::repeat(10.0);
                t[i] = bad;
                for e in [
                    TauLimits::new(t).unwrap_err(),
                    TauLimits::finite(t).unwrap_err(),
                ] {
                    assert_eq!(e.field, format!("tau_max[{i}]"));
                    assert!(e.value.is_nan() || e.value == bad);
                    let s = e.to_string();
                    assert!(
                        s.contains(&format!("tau_max[{i}]")) && s.contains("> 0"),
                        "{s}"
                    );
                }
            }
            let mut t = Tau::repeat(10.0);
            t[i] = f64::INFINITY;
            assert!(TauLimits::new(t).is_ok());
            let e = TauLimits::finite(t).unwrap_err();
            assert_eq!((&*e.field, &*e.rule), (FIELDS[i], RULE_FINITE));
        }
        // The first offending entry is the one reported.
        let e = TauLimits::new(Tau::new(1.0, -1.0, 0.0, 1.0, 1.0, 1.0)).unwrap_err();
        assert_eq!(e.field, "tau_max[1]");
    }
}
