//! ANFSGA: adaptive neuro-fuzzy sliding-mode control whose gains a genetic algorithm tunes
//! offline, after Javadi-Moghaddam & Bagheri (2010, *Expert Systems with Applications* 37(1),
//! 647–660; the seed paper's ref. [17]). Their text was not available: this is a
//! reconstruction in the standard form of adaptive fuzzy sliding-mode control (the family of
//! Wang 1993; `docs/baselines.md#anfsga-baselinesanfsga`), **extended from their 4-DOF ROV to
//! 6 DOF**.
//!
//! Per DOF j, at each control step (in the order of `docs/controllers.md#the-law-step-by-step`):
//!
//! ```text
//! s_j   = ė_j + λ_j e_j                                        sliding variable
//! f̂     = lumped-dynamics estimate by adaptive fuzzy systems   (θᵀξ, see ApproximatorInputs)
//! u_fs  = K_j · FLC(s_j / φ_j)                                 fuzzy switching (= K sat(s/φ))
//! a_j   = η̈_d,j + λ_j ė_j − f̂_j + u_fs,j
//! τ     = M₀ J⁻¹(η) a                                           then direction-preserving saturation
//! θ̇_j   = −γ_j (σ̃_j ξ_j + σ θ_j),  |θ_j,r| ≤ θ_max            only on unsaturated steps
//! ```
//!
//! With M = M₀, η̈ = f + a gives ṡ_j = (f̂_j − f_j) − u_fs,j: the switching output has the
//! sign of s, and V = ½sᵀs + Σⱼ θ̃ⱼᵀθ̃ⱼ/(2γⱼ) gives the gradient law above (σ̃ = s for earth-frame
//! approximators, the body-frame projection Jᵀs for body-frame ones), with σ-modification and
//! clipping for boundedness (`docs/controllers.md#weight-adaptation`).
//!
//! **Model knowledge: M₀ and the kinematics only**, like the ANS controller
//! (`docs/baselines.md#model-knowledge-and-fairness`).

use crate::BaselineError;
use crate::fuzzy::{Firing, MAX_RULES, RuleBase, gaussian_grid, switching_rule_base};
use crate::params_table::{self, DofParams};
use auv_core::{
    Attitude, ControlInput, ControlOutput, Controller, Encoding, Mat6, Measurement, NominalModel,
    ParamBound, ParamToml, ParamVector, Reference, SlidingFrame, Tau, body_state_inputs,
    saturate_demand,
};

/// One DOF's tunable parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnfsgaDof {
    /// Sliding-surface slope λ_j (1/s).
    pub lambda: f64,
    /// Switching gain K_j (m/s² or rad/s²): u_fs = K·FLC(s/φ).
    pub k: f64,
    /// Boundary-layer width φ_j (units of s).
    pub phi: f64,
    /// Adaptation rate γ_j of the fuzzy approximator.
    pub gamma: f64,
}

impl AnfsgaDof {
    /// Parameter stems in vector order.
    pub const STEMS: [&'static str; 4] = ["lambda", "k", "phi", "gamma"];
    /// Bounds and encodings of [λ, K, φ, γ]: the standard form's, except γ's upper bound, raised
    /// from 500 to 1.5e4 because the fuzzy basis is normalised (Σξ = 1, ‖ξ‖² ≈ 0.11 on the
    /// 5 × 5 grid at σ_mf = 0.35, against ‖h‖² ≈ 3.2 for the ANS controller's RBF grid): the
    /// same effective learning rate γ‖ξ‖² needs a γ about 30 times larger, so 1.5e4 gives
    /// the GA the effective range ANS's IGWO has (γ ≤ 500). A first bound of 1e5 let the GA
    /// park roll's γ at the bound, where one held-out seed in eight rolled the vehicle over
    /// (docs/baselines.md).
    pub const BOUNDS: [ParamBound; 4] = [
        ParamBound {
            lower: 0.2,
            upper: 5.0,
            encoding: Encoding::Linear,
        },
        ParamBound::log10(0.1, 100.0),
        ParamBound::log10(0.01, 2.0),
        ParamBound::log10(0.1, 1.5e4),
    ];
}

impl DofParams<4> for AnfsgaDof {
    const STEMS: [&'static str; 4] = Self::STEMS;
    const BOUNDS: [ParamBound; 4] = Self::BOUNDS;

    fn to_array(self) -> [f64; 4] {
        [self.lambda, self.k, self.phi, self.gamma]
    }

    fn from_array(v: [f64; 4]) -> Self {
        Self {
            lambda: v[0],
            k: v[1],
            phi: v[2],
            gamma: v[3],
        }
    }
}

/// The 24-parameter tunable vector of ANFSGA, DOF-major:
/// `lambda_x, k_x, phi_x, gamma_x, lambda_y, …, gamma_psi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnfsgaParams {
    /// Per DOF, in the order x, y, z, φ, θ, ψ.
    pub dof: [AnfsgaDof; 6],
}

impl AnfsgaParams {
    /// Parameters per DOF.
    pub const PER_DOF: usize = 4;
    /// Length of the tunable vector (6 DOF × [`Self::PER_DOF`]).
    pub const N_PARAMS: usize = 6 * Self::PER_DOF;
}

impl ParamVector for AnfsgaParams {
    type Error = BaselineError;
    const CONTROLLER: &'static str = "ANFSGA";
    const LEN: usize = Self::N_PARAMS;

    /// `{stem}_{dof}` (`lambda_x, k_x, …, gamma_psi`), stems [`AnfsgaDof::STEMS`].
    fn name(i: usize) -> std::borrow::Cow<'static, str> {
        params_table::name::<AnfsgaDof, 4>(i)
    }

    /// [`AnfsgaDof::BOUNDS`] of the parameter's stem.
    fn bound(i: usize) -> ParamBound {
        params_table::bound::<AnfsgaDof, 4>(i)
    }

    /// [`AnfsgaParams::hand_set`].
    fn hand_set() -> Self {
        AnfsgaParams::hand_set()
    }

    fn to_vector(&self) -> Vec<f64> {
        params_table::to_vector(&self.dof)
    }

    fn from_vector_unchecked(v: &[f64]) -> Self {
        Self {
            dof: params_table::from_vector(v),
        }
    }
}

/// The embedded default parameters: the ANFS controller tuned by the GA (ANFSGA), the file
/// `data/anfsga-ga.toml` exactly as `auvlab tune` wrote it, with the command that produced it
/// (`command`) and its closed-loop cost on the tuning case (`cost`, `[settings]`).
pub const TUNED_TOML: &str = include_str!("../data/anfsga-ga.toml");

impl Default for AnfsgaParams {
    /// The embedded GA-tuned parameters ([`TUNED_TOML`]); [`AnfsgaParams::hand_set`] gives the
    /// hand-set ones the GA starts from.
    fn default() -> Self {
        static TUNED: std::sync::LazyLock<AnfsgaParams> = std::sync::LazyLock::new(|| {
            // The embedded file is checked by this crate's tests; it cannot fail at run time.
            let hand = AnfsgaParams::hand_set();
            AnfsgaParams::from_tuned_file(TUNED_TOML, &hand).unwrap_or(hand)
        });
        *TUNED
    }
}

impl AnfsgaParams {
    /// Hand-set values that track the paper's case on the default vehicle (the GA's warm
    /// start; `docs/baselines.md#anfsga-baselinesanfsga` says how they depart from the
    /// standard-form table and why).
    pub fn hand_set() -> Self {
        let trans = AnfsgaDof {
            lambda: 1.5,
            k: 10.0,
            phi: 0.2,
            gamma: 1e4,
        };
        let rot = AnfsgaDof {
            lambda: 2.0,
            k: 20.0,
            phi: 0.4,
            gamma: 1e4,
        };
        Self {
            dof: [trans, trans, trans, rot, rot, rot],
        }
    }

    /// The standard-form table of the reconstruction (translation λ 1.5, K 5, φ 0.2, γ 20;
    /// rotation λ 2, K 20 (roll 40), φ 0.1, γ 20), for comparison.
    pub fn spec_table() -> Self {
        let trans = AnfsgaDof {
            lambda: 1.5,
            k: 5.0,
            phi: 0.2,
            gamma: 20.0,
        };
        let rot = AnfsgaDof {
            lambda: 2.0,
            k: 20.0,
            phi: 0.1,
            gamma: 20.0,
        };
        let roll = AnfsgaDof { k: 40.0, ..rot };
        Self {
            dof: [trans, trans, trans, roll, rot, rot],
        }
    }
}

/// What the fuzzy approximators see and estimate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ApproximatorInputs {
    /// Six body-frame approximators â_j of the acceleration of every non-control force, each
    /// on the two body states that dominate it (u̇ ← (u, w), v̇ ← (v, u), ẇ ← (w, u),
    /// ṗ ← (φ, p), q̇ ← (θ, q), ṙ ← (r, v)); f̂ = J̇ν + J â (J̇ν is kinematics, no model) and
    /// approximator j adapts on (Jᵀs)_j. Wang's adaptive fuzzy control approximates
    /// f(x | θ) on the *state* x; this is that choice, the same as the ANS controller's
    /// default RBF inputs.
    BodyState,
    /// Per earth-frame DOF, the errors (e_j/E_j, ė_j/Ė_j): the standard form.
    Errors,
}

/// Everything about ANFSGA that the GA does not tune.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct AnfsgaSettings {
    /// Control period (s); θ is integrated by explicit Euler at this period.
    pub period: f64,
    /// Per-axis limit of the body force τ (N, N·m): direction-preserving saturation.
    pub tau_max: Tau,
    /// What the approximators see.
    pub inputs: ApproximatorInputs,
    /// Width σ_mf of the 5 × 5 Gaussian membership functions (normalised input units; the
    /// centres are {−1, −0.5, 0, 0.5, 1}, inputs clamped to [−1, 1]).
    pub sigma_mf: f64,
    /// σ-modification (leakage) of the adaptation law.
    pub sigma: f64,
    /// Bound on every consequent, |θ_j,r| ≤ θ_max (m/s² or rad/s²).
    pub theta_max: f64,
    /// Normalising scales of approximator j's two inputs (an input equal to its scale sits
    /// on the grid's edge). See [`AnfsgaSettings::default_scales`].
    pub input_scale: [[f64; 2]; 6],
    /// The switching rule base on σ̄ = s/φ (default: [`switching_rule_base`], = sat).
    pub switching: RuleBase<1>,
}

impl AnfsgaSettings {
    /// Defaults for control period `period` (s) and force limits `tau_max`: body-state
    /// approximators, σ_mf = 0.35, σ = 1e-5 (leakage rate γσ = 0.1 /s at the default
    /// γ = 1e4; the standard form's 1e-3 with this γ would forget in 0.1 s), θ_max = 200 (its
    /// 30 cannot hold the ≈ 45 m/s² of sway cross-flow drag), the standard switching rule base.
    pub fn new(period: f64, tau_max: Tau) -> Self {
        let inputs = ApproximatorInputs::BodyState;
        Self {
            period,
            tau_max,
            inputs,
            sigma_mf: 0.35,
            sigma: 1e-5,
            theta_max: 200.0,
            input_scale: Self::default_scales(inputs),
            switching: switching_rule_base(),
        }
    }

    /// Default input scales: body speeds ±2.5 m/s, rates ±1.5 rad/s, roll and pitch ±π/2
    /// (BodyState, as the ANS controller); E = Ė = [1, 1, 1, 0.5, 0.5, 0.5] (Errors: m, m/s
    /// for translation, rad, rad/s for rotation).
    pub fn default_scales(inputs: ApproximatorInputs) -> [[f64; 2]; 6] {
        use std::f64::consts::FRAC_PI_2;
        match inputs {
            ApproximatorInputs::BodyState => [
                [2.5, 2.5],
                [2.5, 2.5],
                [2.5, 2.5],
                [FRAC_PI_2, 1.5],
                [FRAC_PI_2, 1.5],
                [1.5, 2.5],
            ],
            ApproximatorInputs::Errors => [
                [1.0, 1.0],
                [1.0, 1.0],
                [1.0, 1.0],
                [0.5, 0.5],
                [0.5, 0.5],
                [0.5, 0.5],
            ],
        }
    }

    /// The same settings with other approximator inputs and their default scales.
    pub fn with_inputs(mut self, inputs: ApproximatorInputs) -> Self {
        self.inputs = inputs;
        self.input_scale = Self::default_scales(inputs);
        self
    }

    fn validate(&self) -> Result<(), BaselineError> {
        validate_common(self.period, &self.tau_max)?;
        positive("sigma_mf", self.sigma_mf)?;
        positive("theta_max", self.theta_max)?;
        non_negative("sigma", self.sigma)?;
        for (j, pair) in self.input_scale.iter().enumerate() {
            for (i, &v) in pair.iter().enumerate() {
                positive(&format!("input_scale[{j}][{i}]"), v)?;
            }
        }
        Ok(())
    }
}

fn setting_err(field: &str, value: f64, rule: &'static str) -> BaselineError {
    BaselineError::invalid(field.to_owned(), value, rule)
}

pub(crate) fn positive(field: &str, v: f64) -> Result<(), BaselineError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(setting_err(field, v, "must be finite and > 0"))
    }
}

pub(crate) fn non_negative(field: &str, v: f64) -> Result<(), BaselineError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(setting_err(field, v, "must be finite and >= 0"))
    }
}

/// Period finite > 0; every τ_max,i > 0 (∞ allowed: unlimited axis).
pub(crate) fn validate_common(period: f64, tau_max: &Tau) -> Result<(), BaselineError> {
    positive("period", period)?;
    auv_core::TauLimits::new(*tau_max)?;
    Ok(())
}

/// What the last ANFSGA step computed, for logs and tests.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AnfsgaDiagnostics {
    /// Sliding variables s_j.
    pub s: [f64; 6],
    /// Lumped-dynamics estimates f̂_j (earth frame).
    pub f_hat: [f64; 6],
    /// Fuzzy switching terms u_fs,j.
    pub u_fs: [f64; 6],
    /// Saturation ratio ρ = max |τ_raw,i|/τ_max,i (> 1: saturated).
    pub rho: f64,
}

/// The ANFSGA controller (module docs).
#[derive(Debug, Clone)]
pub struct AnfsgaController {
    params: AnfsgaParams,
    settings: AnfsgaSettings,
    m0: Mat6,
    approximator: RuleBase<2>,
    theta: [[f64; MAX_RULES]; 6],
    last: AnfsgaDiagnostics,
}

impl AnfsgaController {
    /// A controller with parameters `params` (checked against their bounds), settings
    /// (checked), and the nominal model whose mass matrix M₀ it uses — its only model
    /// knowledge (any [`NominalModel`]; `auv_dynamics::Remus` for the REMUS 100).
    pub fn new<N: NominalModel + ?Sized>(
        params: AnfsgaParams,
        settings: AnfsgaSettings,
        nominal: &N,
    ) -> Result<Self, BaselineError> {
        AnfsgaParams::from_vector(&params.to_vector())?;
        settings.validate()?;
        let names = match settings.inputs {
            ApproximatorInputs::BodyState => ["state_a", "state_b"],
            ApproximatorInputs::Errors => ["e", "e_dot"],
        };
        let approximator = gaussian_grid(names, settings.sigma_mf, 1.0, |_| 0.0)?;
        Ok(Self {
            params,
            settings,
            m0: *nominal.mass_matrix(),
            theta: [*approximator.consequents(); 6],
            approximator,
            last: AnfsgaDiagnostics::default(),
        })
    }

    /// The parameters.
    pub fn params(&self) -> &AnfsgaParams {
        &self.params
    }

    /// The settings.
    pub fn settings(&self) -> &AnfsgaSettings {
        &self.settings
    }

    /// What the last step computed.
    pub fn diagnostics(&self) -> &AnfsgaDiagnostics {
        &self.last
    }

    /// The consequents θ_j of approximator `j` (the first 25 entries are used).
    pub fn consequents(&self, j: usize) -> &[f64; MAX_RULES] {
        &self.theta[j]
    }
}

impl Controller for AnfsgaController {
    fn name(&self) -> &str {
        "anfsga"
    }

    fn period(&self) -> f64 {
        self.settings.period
    }

    fn reset(&mut self) {
        self.theta = [*self.approximator.consequents(); 6];
        self.last = AnfsgaDiagnostics::default();
    }

    // The law is written per DOF j over parallel arrays, as the equations are.
    #[allow(clippy::needless_range_loop)]
    fn control(&mut self, t: f64, m: &Measurement, reference: &dyn Reference) -> ControlOutput {
        let st = &self.settings;
        let dt = st.period;
        // 1.–3. Kinematics at the measured attitude, errors, sliding variables s = ė + λe.
        let lambda = std::array::from_fn(|j| self.params.dof[j].lambda);
        let att = Attitude::new_fast(m.eta[3], m.eta[4], m.eta[5]);
        let frame = SlidingFrame::new(att, m, reference.at(t), lambda);
        let s = *frame.s();
        // 4. Fuzzy approximators: ξ_j and f̂ (centre-average defuzzification, θᵀξ).
        let mut firing = [Firing {
            xi: [0.0; MAX_RULES],
            len: 0,
        }; 6];
        let mut f_hat = [0.0; 6];
        match st.inputs {
            ApproximatorInputs::BodyState => {
                let raw = body_state_inputs(m);
                let mut a_hat = [0.0; 6];
                for j in 0..6 {
                    let sc = st.input_scale[j];
                    firing[j] = self
                        .approximator
                        .firing([raw[j][0] / sc[0], raw[j][1] / sc[1]]);
                    a_hat[j] = firing[j].weighted(&self.theta[j]);
                }
                // f̂ = J̇ν + J â (kinematics only).
                f_hat = frame.lumped_estimate(&a_hat);
            }
            ApproximatorInputs::Errors => {
                let (e, e_dot) = (frame.e(), frame.e_dot());
                for j in 0..6 {
                    let sc = st.input_scale[j];
                    firing[j] = self.approximator.firing([e[j] / sc[0], e_dot[j] / sc[1]]);
                    f_hat[j] = firing[j].weighted(&self.theta[j]);
                }
            }
        }
        // 5.–6. Fuzzy switching term and desired earth-frame acceleration.
        let mut u_fs = [0.0; 6];
        let mut a = frame.reaching_acceleration();
        for j in 0..6 {
            let d = self.params.dof[j];
            u_fs[j] = d.k * st.switching.output([s[j] / d.phi]);
            a[j] = a[j] - f_hat[j] + u_fs[j];
        }
        // 7. τ = M₀ J⁻¹ a.
        let tau_raw = frame.demand(&self.m0, &a);
        // 8. Direction-preserving saturation (a non-finite demand becomes zero, flagged).
        let (tau, rho, saturated) = saturate_demand(&tau_raw, &st.tau_max);
        // 9. Conditional integration: θ adapts only on unsaturated steps.
        if !saturated {
            let drive = match st.inputs {
                ApproximatorInputs::BodyState => frame.adaptation_drive(),
                ApproximatorInputs::Errors => s,
            };
            let (sigma, bound) = (st.sigma, st.theta_max);
            for j in 0..6 {
                let g = self.params.dof[j].gamma;
                let th = &mut self.theta[j];
                for (rr, xi) in firing[j].as_slice().iter().enumerate() {
                    let next = th[rr] - dt * g * (drive[j] * xi + sigma * th[rr]);
                    th[rr] = next.clamp(-bound, bound);
                }
            }
        }
        self.last = AnfsgaDiagnostics {
            s,
            f_hat,
            u_fs,
            rho,
        };
        ControlOutput {
            input: ControlInput::Generalized(tau),
            saturated,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use auv_dynamics::Remus;

    #[test]
    fn the_embedded_tuned_file_is_valid_and_records_its_command() {
        let t: toml::Table = toml::from_str(TUNED_TOML).unwrap();
        for n in AnfsgaParams::names() {
            assert!(t.contains_key(&n), "the embedded file lacks {n}");
        }
        let p = AnfsgaParams::from_tuned_file(TUNED_TOML, &AnfsgaParams::hand_set()).unwrap();
        assert_eq!(AnfsgaParams::default(), p);
        assert_ne!(p, AnfsgaParams::hand_set());
        assert_eq!(t["controller"].as_str(), Some("anfsga"));
        assert!(
            t["command"]
                .as_str()
                .unwrap()
                .starts_with("auvlab tune --controller anfsga --algorithm ga")
        );
        assert!(t["cost"].as_float().unwrap().is_finite());
    }

    #[test]
    fn names_bounds_and_defaults() {
        let names = AnfsgaParams::names();
        assert_eq!(names.len(), 24);
        assert_eq!(&names[..4], &["lambda_x", "k_x", "phi_x", "gamma_x"]);
        assert_eq!(names[23], "gamma_psi");
        let b = AnfsgaParams::bounds();
        assert_eq!(b.len(), 24);
        assert_eq!(b[1], ParamBound::log10(0.1, 100.0));
        for p in [AnfsgaParams::default(), AnfsgaParams::spec_table()] {
            assert_eq!(AnfsgaParams::from_vector(&p.to_vector()).unwrap(), p);
        }
    }

    #[test]
    fn parameter_errors_name_the_parameter() {
        let mut v = AnfsgaParams::default().to_vector();
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            v[6] = bad; // phi_y
            let e = AnfsgaParams::from_vector(&v).unwrap_err().to_string();
            assert!(
                e.contains("phi_y") && e.contains("0.01") && e.contains('2'),
                "{e}"
            );
        }
        let e = AnfsgaParams::from_vector(&[1.0; 3])
            .unwrap_err()
            .to_string();
        assert!(e.contains("24"), "{e}");
        let e = AnfsgaParams::from_toml_str("k_theta = 1000")
            .unwrap_err()
            .to_string();
        assert!(e.contains("k_theta") && e.contains("100"), "{e}");
        let e = AnfsgaParams::from_toml_str("c_x = 1")
            .unwrap_err()
            .to_string();
        assert!(e.contains("`c_x`") && e.contains("lambda_x"), "{e}");
        let e = AnfsgaParams::from_toml_str("k_x = true")
            .unwrap_err()
            .to_string();
        assert!(e.contains("k_x") && e.contains("number"), "{e}");
        let e = AnfsgaParams::from_toml_str("cost = 3.0")
            .unwrap_err()
            .to_string();
        assert!(e.contains("`cost`") && e.contains("lambda_x"), "{e}");
        let p = AnfsgaParams::from_toml_str("k_x = 7\ngamma_psi = 50.0\n").unwrap();
        assert_eq!(p.dof[0].k, 7.0);
        assert_eq!(p.dof[5].gamma, 50.0);
        assert_eq!(p.dof[1], AnfsgaParams::default().dof[1]);
        let text = toml::to_string(&p.to_table()).unwrap();
        assert_eq!(AnfsgaParams::from_toml_str(&text).unwrap(), p);
    }

    #[test]
    fn bad_settings_are_rejected() {
        let m = Remus::prestero();
        let ok = AnfsgaSettings::new(0.01, Tau::repeat(100.0));
        let p = AnfsgaParams::default();
        assert!(AnfsgaController::new(p, ok.clone(), &m).is_ok());
        let cases: Vec<(AnfsgaSettings, &str)> = vec![
            (
                AnfsgaSettings {
                    period: 0.0,
                    ..ok.clone()
                },
                "period",
            ),
            (
                AnfsgaSettings {
                    sigma_mf: f64::NAN,
                    ..ok.clone()
                },
                "sigma_mf",
            ),
            (
                AnfsgaSettings {
                    sigma: -1.0,
                    ..ok.clone()
                },
                "sigma",
            ),
            (
                AnfsgaSettings {
                    theta_max: 0.0,
                    ..ok.clone()
                },
                "theta_max",
            ),
            (
                AnfsgaSettings {
                    tau_max: Tau::new(1.0, 1.0, -1.0, 1.0, 1.0, 1.0),
                    ..ok.clone()
                },
                "tau_max[2]",
            ),
            (
                AnfsgaSettings {
                    input_scale: [[1.0, 0.0]; 6],
                    ..ok.clone()
                },
                "input_scale[0][1]",
            ),
            // Gaussians too narrow to cover the approximator's input range.
            (
                AnfsgaSettings {
                    sigma_mf: 0.05,
                    ..ok.clone()
                },
                "range",
            ),
        ];
        for (s, field) in cases {
            let e = AnfsgaController::new(p, s, &m).unwrap_err().to_string();
            assert!(e.contains(field), "{field}: {e}");
        }
    }
}
