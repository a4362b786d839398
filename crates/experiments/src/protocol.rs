//! The protocol of a closed-loop case: the choices between auvlab's well-posed defaults and
//! the paper's literal case 1, in one options struct.
//!
//! | field | default (today's behaviour) | alternative |
//! |---|---|---|
//! | [`prefilter`](Protocol::prefilter) | 0.5 s critically damped prefilter on the steps | 0: the paper's literal steps from t = 0 |
//! | [`start`](Protocol::start) | [`StartMode::Origin`]: the trajectory's rest start | [`StartMode::OnReference`]: η(0) = η_d(0), ν(0) = J⁻¹(η_d(0)) η̇_d(0) |
//! | [`mp`](Protocol::mp) | [`MpMode::Offset`]: overshoot relative to the initial offset | [`MpMode::Literal`] (the paper's printed formula), [`MpMode::Textbook`] (step-response overshoot) |
//! | [`control_period`](Protocol::control_period) | `None`: the controller runs every step | a whole multiple of the step, output held in between |
//!
//! With [`Protocol::default`] every result is bit for bit the one of the code before the
//! protocol existed (tested). The struct is `#[non_exhaustive]`: it grows with further
//! options, each defaulting to the behaviour before it; build it from `Protocol::default()`
//! and set the fields. Definitions, reasons and measured effects: `docs/experiments.md`.

use crate::ExperimentError;
use crate::closed_loop::{ClosedLoopSettings, control_ratio};
use crate::reference::{DEFAULT_PREFILTER_TAU, Prefilter, Trajectory};
use auv_core::Reference;
use auv_dynamics::VehicleState;
use auv_dynamics::kinematics::j_inverse;
use serde::{Deserialize, Serialize};

/// Where the vehicle starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StartMode {
    /// The trajectory's default initial state ([`Trajectory::initial_state`]): at rest at the
    /// origin for `paper` (4 m from X_d(0) = 4 m) and `straight`, at rest on the path for
    /// `spiral`. Name `origin`.
    #[default]
    Origin,
    /// On the reference: η(0) = η_d(0), and the body velocity that moves the vehicle with the
    /// reference, ν(0) = J(η_d(0))⁻¹ η̇_d(0) (so η̇(0) = η̇_d(0): zero error and zero error
    /// rate at t = 0). Name `on-reference`.
    OnReference,
}

/// Which overshoot Mp enters the cost J of paper eq. (58) (all three are always reported).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MpMode {
    /// The robust overshoot of the initial offset (`crate::metrics`, the default since the
    /// first closed loop):
    /// Mp_j = 0 if |e_j(0)| < 1e-3, else 100·max(0, max_k(−sgn(e_j(0)) e_j,k))/|e_j(0)|.
    /// Name `offset`.
    #[default]
    Offset,
    /// The paper's printed formula Mp = (ζ_d − ζ)/ζ × 100 %, as far as it is defined:
    /// Mp_j = max(0, max over the samples with |ζ_j,k| ≥ [`MP_LITERAL_MIN_OUTPUT`] of
    /// 100·e_j,k/|ζ_j,k|), with ζ the measured η and e = η_d − η (angles wrapped); 0 when no
    /// sample qualifies. Name `literal`.
    ///
    /// [`MP_LITERAL_MIN_OUTPUT`]: crate::metrics::MP_LITERAL_MIN_OUTPUT
    Literal,
    /// Percent overshoot of a step response: for each DOF whose reference is a step from 0 to
    /// a final value F_j ≠ 0 ([`Trajectory::step_targets`]: z, φ, θ, ψ of `paper`; z, ψ of
    /// `straight`; z of `spiral`), Mp_j = 100·max(0, max_k (ζ_j,k − F_j)·sgn(F_j))/|F_j|
    /// (angle differences wrapped); 0 for the other DOFs. Name `textbook`.
    Textbook,
}

macro_rules! named_enum {
    ($t:ty, $what:literal, [$($v:path => $n:literal),+]) => {
        impl $t {
            /// The accepted names, in declaration order.
            pub const NAMES: &'static [&'static str] = &[$($n),+];

            /// The name (as on the command line and in serde).
            pub fn name(&self) -> &'static str {
                match self { $($v => $n),+ }
            }
        }

        impl std::str::FromStr for $t {
            type Err = ExperimentError;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                match s {
                    $($n => Ok($v),)+
                    _ => Err(ExperimentError::UnknownName {
                        what: $what,
                        name: s.to_string(),
                        allowed: Self::NAMES.join(", "),
                    }),
                }
            }
        }

        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

named_enum!(StartMode, "start mode", [
    StartMode::Origin => "origin",
    StartMode::OnReference => "on-reference"
]);
named_enum!(MpMode, "Mp mode", [
    MpMode::Offset => "offset",
    MpMode::Literal => "literal",
    MpMode::Textbook => "textbook"
]);

/// The options of a closed-loop case between the well-posed defaults and the paper's literal
/// case (module docs). Serialises as a flat table; missing fields take their defaults, unknown
/// fields are rejected.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[non_exhaustive]
pub struct Protocol {
    /// Time constant τ (s) of the critically damped prefilter 1/(τs + 1)² on the steps of the
    /// reference (case 1: the Z step and the attitude set-points); 0 = the paper's literal
    /// steps from t = 0. Finite and ≥ 0. Default [`DEFAULT_PREFILTER_TAU`] = 0.5 s.
    pub prefilter: f64,
    /// Where the vehicle starts. Default [`StartMode::Origin`].
    pub start: StartMode,
    /// The overshoot in the cost. Default [`MpMode::Offset`].
    pub mp: MpMode,
    /// The controller's period (s): it runs every `control_period / step` plant steps and its
    /// output is held (zero-order hold) in between; controllers are built with it as their
    /// sample time. A positive whole multiple of the step; `None` = the step.
    pub control_period: Option<f64>,
}

impl Default for Protocol {
    fn default() -> Self {
        Self {
            prefilter: DEFAULT_PREFILTER_TAU,
            start: StartMode::Origin,
            mp: MpMode::Offset,
            control_period: None,
        }
    }
}

impl Protocol {
    /// The prefilter of the references; an error naming `prefilter` if τ is negative or not
    /// finite.
    pub fn filter(&self) -> Result<Prefilter, ExperimentError> {
        if !(self.prefilter.is_finite() && self.prefilter >= 0.0) {
            return Err(ExperimentError::invalid(
                "prefilter",
                self.prefilter,
                "must be finite and >= 0 (s; 0 = the paper's literal steps)",
            ));
        }
        Prefilter::new(self.prefilter)
    }

    /// Checks every field for a loop of step `step` (s): the prefilter (`prefilter`) and the
    /// control period (`control_period`: a positive whole multiple of `step`).
    pub fn validate(&self, step: f64) -> Result<(), ExperimentError> {
        self.filter()?;
        control_ratio(self.control_period, step)?;
        Ok(())
    }

    /// The trajectory `name` with this protocol's prefilter.
    pub fn trajectory(&self, name: &str) -> Result<Trajectory, ExperimentError> {
        Trajectory::by_name_with(name, self.filter()?)
    }

    /// The initial state of `reference` under this protocol's start mode.
    pub fn initial_state(&self, reference: &Trajectory) -> VehicleState {
        match self.start {
            StartMode::Origin => reference.initial_state(),
            StartMode::OnReference => on_reference_state(reference),
        }
    }

    /// Applies the protocol: returns `reference` with the protocol's prefilter and sets the
    /// initial state, the Mp mode, the step targets and the control period of `settings`
    /// (step, duration, sampling and settling time are kept). Errors name the field.
    pub fn apply(
        &self,
        reference: Trajectory,
        settings: &mut ClosedLoopSettings,
    ) -> Result<Trajectory, ExperimentError> {
        self.validate(settings.step)?;
        let reference = reference.with_prefilter(self.filter()?);
        settings.initial = self.initial_state(&reference);
        settings.mp = self.mp;
        settings.step_targets = reference.step_targets();
        settings.control_period = self.control_period;
        Ok(reference)
    }
}

/// The state on `reference` at t = 0: η = η_d(0), ν = J(η_d(0))⁻¹ η̇_d(0) (Rᵀ for the
/// linear velocity, T(φ, θ)⁻¹ for the angular rates).
pub fn on_reference_state(reference: &dyn Reference) -> VehicleState {
    let p = reference.at(0.0);
    VehicleState::new(p.eta, j_inverse(&p.eta) * p.eta_dot)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_names_list_the_allowed_ones() {
        for &n in StartMode::NAMES {
            assert_eq!(n.parse::<StartMode>().unwrap().name(), n);
        }
        for &n in MpMode::NAMES {
            assert_eq!(n.parse::<MpMode>().unwrap().to_string(), n);
        }
        let e = "middle".parse::<StartMode>().unwrap_err().to_string();
        assert!(e.contains("origin") && e.contains("on-reference"), "{e}");
        let e = "peak".parse::<MpMode>().unwrap_err().to_string();
        assert!(MpMode::NAMES.iter().all(|n| e.contains(n)), "{e}");
    }

    #[test]
    fn serde_uses_the_names_and_the_defaults() {
        let p: Protocol = toml::from_str("start = \"on-reference\"\nmp = \"textbook\"").unwrap();
        assert_eq!(p.start, StartMode::OnReference);
        assert_eq!(p.mp, MpMode::Textbook);
        assert_eq!(p.prefilter, DEFAULT_PREFILTER_TAU);
        assert_eq!(p.control_period, None);
        let back: Protocol = toml::from_str(&toml::to_string(&p).unwrap()).unwrap();
        assert_eq!(back, p);
        assert!(toml::from_str::<Protocol>("prefiltre = 0.0").is_err());
        let d: Protocol = toml::from_str("").unwrap();
        assert_eq!(d, Protocol::default());
    }

    #[test]
    fn bad_fields_are_named() {
        let mut p = Protocol::default();
        for bad in [-0.1, f64::NAN, f64::INFINITY] {
            p.prefilter = bad;
            let e = p.validate(0.01).unwrap_err().to_string();
            assert!(e.contains("prefilter"), "{e}");
        }
        p.prefilter = 0.0;
        assert!(p.validate(0.01).is_ok());
        for bad in [0.015, 0.0, -0.05, 0.005, f64::NAN] {
            p.control_period = Some(bad);
            let e = p.validate(0.01).unwrap_err().to_string();
            assert!(
                e.contains("control_period") && e.contains("whole multiple"),
                "{e}"
            );
        }
        for good in [0.01, 0.02, 0.05, 0.1] {
            p.control_period = Some(good);
            assert!(p.validate(0.01).is_ok(), "{good}");
        }
    }
}
