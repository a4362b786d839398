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
use crate::fuzzy::{MAX_RULES, RuleBase, gaussian_grid, switching_rule_base, weighted};
use crate::params_table::{self, DofParams};
use auv_core::{
    Attitude, ControlInput, ControlOutput, Controller, Encoding, Mat6Of, Measurement, NominalModel,
    ParamBound, ParamToml, ParamVector, Reference, ReferencePoint, SlidingFrame, Tau, Vec6Of,
    body_state_inputs_lanes, saturate_demand,
};
use auvlab_simd::{Mask as _, Real};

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

/// What the law needs per lane: the tuned constants (λ_j, K_j, φ_j, γ_j), M₀ and the
/// adaptive consequents θ_j. `T = f64` is one controller ([`AnfsgaController`]); a wider
/// `T` is one controller per lane ([`AnfsgaLanes`]).
#[derive(Debug, Clone)]
struct LawState<T: Real> {
    lambda: [T; 6],
    k: [T; 6],
    phi: [T; 6],
    gamma: [T; 6],
    m0: Mat6Of<T>,
    /// θ_j of approximator j (the first [`RuleBase::len`] entries are used).
    theta: [[T; MAX_RULES]; 6],
    /// Scratch: the normalised firing strengths ξ_j of the step under way.
    xi: [[T; MAX_RULES]; 6],
}

/// One step's results per lane.
struct StepOut<T: Real> {
    tau: Vec6Of<T>,
    rho: T,
    saturated: T::Mask,
    s: [T; 6],
    f_hat: [T; 6],
    u_fs: [T; 6],
}

impl<T: Real> LawState<T> {
    /// One control step of every lane (the module docs' law, in the numbered order of
    /// `docs/controllers.md#the-law-step-by-step`) at the measured `eta`, `nu` against the
    /// reference point `rp`. Updates θ in the lanes that did not saturate.
    // The law is written per DOF j over parallel arrays, as the equations are.
    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    fn step(
        &mut self,
        st: &AnfsgaSettings,
        approximator: &RuleBase<2>,
        eta: &Vec6Of<T>,
        nu: &Vec6Of<T>,
        rp: ReferencePoint,
    ) -> StepOut<T> {
        let dt = st.period;
        // 1.–3. Kinematics at the measured attitude, errors, sliding variables s = ė + λe.
        let att = Attitude::new_fast_lanes(eta[3], eta[4], eta[5]);
        let frame = SlidingFrame::new_lanes(att, eta, nu, rp, self.lambda);
        let s = *frame.s();
        // 4. Fuzzy approximators: ξ_j and f̂ (centre-average defuzzification, θᵀξ).
        let scaled = |j: usize, a: T, b: T| {
            let sc = st.input_scale[j];
            [a / T::splat(sc[0]), b / T::splat(sc[1])]
        };
        let n = approximator.len();
        let mut f_hat = [T::zero(); 6];
        match st.inputs {
            ApproximatorInputs::BodyState => {
                let raw = body_state_inputs_lanes(eta, nu);
                let mut a_hat = [T::zero(); 6];
                for j in 0..6 {
                    approximator.firing_into(scaled(j, raw[j][0], raw[j][1]), &mut self.xi[j]);
                    a_hat[j] = weighted(&self.theta[j][..n], &self.xi[j][..n]);
                }
                // f̂ = J̇ν + J â (kinematics only).
                f_hat = frame.lumped_estimate(&a_hat);
            }
            ApproximatorInputs::Errors => {
                let (e, e_dot) = (frame.e(), frame.e_dot());
                for j in 0..6 {
                    approximator.firing_into(scaled(j, e[j], e_dot[j]), &mut self.xi[j]);
                    f_hat[j] = weighted(&self.theta[j][..n], &self.xi[j][..n]);
                }
            }
        }
        // 5.–6. Fuzzy switching term and desired earth-frame acceleration.
        let mut u_fs = [T::zero(); 6];
        let mut a = frame.reaching_acceleration();
        for j in 0..6 {
            u_fs[j] = self.k[j] * st.switching.output([s[j] / self.phi[j]]);
            a[j] = a[j] - f_hat[j] + u_fs[j];
        }
        // 7. τ = M₀ J⁻¹ a.
        let tau_raw = frame.demand(&self.m0, &a);
        // 8. Direction-preserving saturation (a non-finite demand becomes zero, flagged).
        let (tau, rho, saturated) = saturate_demand(&tau_raw, &st.tau_max);
        // 9. Conditional integration: θ adapts only on unsaturated steps, lane by lane.
        let live = !saturated;
        if live.any() {
            let drive = match st.inputs {
                ApproximatorInputs::BodyState => frame.adaptation_drive(),
                ApproximatorInputs::Errors => s,
            };
            let (sigma, bound) = (T::splat(st.sigma), st.theta_max);
            for j in 0..6 {
                let step = T::splat(dt) * self.gamma[j];
                let th = &mut self.theta[j];
                for (rr, &xi) in self.xi[j][..n].iter().enumerate() {
                    let next = th[rr] - step * (drive[j] * xi + sigma * th[rr]);
                    th[rr] = T::select(live, next.clamp(-bound, bound), th[rr]);
                }
            }
        }
        StepOut {
            tau,
            rho,
            saturated,
            s,
            f_hat,
            u_fs,
        }
    }
}

/// The ANFSGA controller (module docs).
#[derive(Debug, Clone)]
pub struct AnfsgaController {
    params: AnfsgaParams,
    settings: AnfsgaSettings,
    approximator: RuleBase<2>,
    law: LawState<f64>,
    last: AnfsgaDiagnostics,
}

/// The 5 × 5 approximator rule base of `settings` (initial consequents 0). It depends only
/// on the inputs and σ_mf; each thread keeps the last one built, because building it
/// validates its coverage (thousands of memberships) and a tuning run builds a controller
/// per candidate and case.
fn approximator_of(settings: &AnfsgaSettings) -> Result<RuleBase<2>, BaselineError> {
    type Key = (ApproximatorInputs, u64);
    thread_local! {
        static LAST: std::cell::RefCell<Option<(Key, RuleBase<2>)>> =
            const { std::cell::RefCell::new(None) };
    }
    let key = (settings.inputs, settings.sigma_mf.to_bits());
    if let Some(hit) = LAST.with_borrow(|last| {
        last.as_ref()
            .filter(|(k, _)| *k == key)
            .map(|(_, rb)| rb.clone())
    }) {
        return Ok(hit);
    }
    let names = match settings.inputs {
        ApproximatorInputs::BodyState => ["state_a", "state_b"],
        ApproximatorInputs::Errors => ["e", "e_dot"],
    };
    let rb = gaussian_grid(names, settings.sigma_mf, 1.0, |_| 0.0)?;
    LAST.set(Some((key, rb.clone())));
    Ok(rb)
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
        let approximator = approximator_of(&settings)?;
        let law = LawState {
            lambda: params.dof.map(|d| d.lambda),
            k: params.dof.map(|d| d.k),
            phi: params.dof.map(|d| d.phi),
            gamma: params.dof.map(|d| d.gamma),
            m0: *nominal.mass_matrix(),
            theta: [*approximator.consequents(); 6],
            xi: [[0.0; MAX_RULES]; 6],
        };
        Ok(Self {
            params,
            settings,
            approximator,
            law,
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
        &self.law.theta[j]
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
        self.law.theta = [*self.approximator.consequents(); 6];
        self.last = AnfsgaDiagnostics::default();
    }

    fn control(&mut self, t: f64, m: &Measurement, reference: &dyn Reference) -> ControlOutput {
        let out = self.law.step(
            &self.settings,
            &self.approximator,
            &m.eta,
            &m.nu,
            reference.at(t),
        );
        self.last = AnfsgaDiagnostics {
            s: out.s,
            f_hat: out.f_hat,
            u_fs: out.u_fs,
            rho: out.rho,
        };
        ControlOutput {
            input: ControlInput::Generalized(out.tau),
            saturated: out.saturated,
        }
    }
}

/// `T::LANES` ANFSGA controllers in the lanes of one: each lane has its own parameters
/// (λ_j, K_j, φ_j, γ_j), its own M₀ and its own consequents θ; the settings (and so the rule
/// bases) are shared. One [`AnfsgaLanes::control`] is one control step of every lane, and
/// lane i computes, bit for bit, what [`AnfsgaController::control`] of the controller it was
/// packed from computes on lane i's measurement (the step is the same generic code; the
/// Gaussians' `f64::exp` is called lane by lane).
///
/// ```
/// use auv_core::{Eta, ReferencePoint, Tau};
/// use auvlab_simd::{F64x4, Mask as _, Real as _};
/// use baselines::anfsga::{AnfsgaController, AnfsgaLanes, AnfsgaParams, AnfsgaSettings};
///
/// let nominal = auv_dynamics::Remus::prestero();
/// let settings = AnfsgaSettings::new(0.01, Tau::repeat(1e5));
/// let one = AnfsgaController::new(AnfsgaParams::default(), settings, &nominal)?;
/// let mut lanes = AnfsgaLanes::<F64x4>::new(&[&one, &one, &one, &one])?;
/// let rp = ReferencePoint {
///     eta: Eta::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0),
///     eta_dot: Eta::zeros(),
///     eta_ddot: Eta::zeros(),
/// };
/// let zero = auv_core::Vec6Of::<F64x4>::zeros();
/// let (tau, saturated) = lanes.control(0.0, &zero, &zero, &rp);
/// assert!(tau[0].lane(3) > 0.0 && !saturated.any());
/// # Ok::<(), baselines::BaselineError>(())
/// ```
#[derive(Debug, Clone)]
pub struct AnfsgaLanes<T: Real> {
    settings: AnfsgaSettings,
    approximator: RuleBase<2>,
    law: LawState<T>,
}

impl<T: Real> AnfsgaLanes<T> {
    /// Packs `T::LANES` controllers, lane i from `controllers[i]` with its parameters and
    /// its current consequents θ.
    ///
    /// # Errors
    /// [`BaselineError::Invalid`] naming `controllers` unless there are `T::LANES`
    /// controllers, or the first setting (`controllers[i].settings.<field>`) in which a
    /// controller differs from `controllers[0]` (the lanes share their settings).
    pub fn new(controllers: &[&AnfsgaController]) -> Result<Self, BaselineError> {
        if controllers.len() != T::LANES {
            return Err(BaselineError::invalid(
                "controllers",
                controllers.len() as f64,
                "must hold one controller per lane",
            ));
        }
        let first = controllers[0];
        for (i, c) in controllers.iter().enumerate().skip(1) {
            if let Some((field, value)) = settings_difference(&first.settings, &c.settings) {
                return Err(BaselineError::invalid(
                    format!("controllers[{i}].settings.{field}"),
                    value,
                    "must equal controllers[0]'s (the lanes share their settings)",
                ));
            }
        }
        let pack6 = |f: &dyn Fn(&LawState<f64>) -> [f64; 6]| -> [T; 6] {
            std::array::from_fn(|j| T::from_fn(|i| f(&controllers[i].law)[j]))
        };
        let law = LawState {
            lambda: pack6(&|l| l.lambda),
            k: pack6(&|l| l.k),
            phi: pack6(&|l| l.phi),
            gamma: pack6(&|l| l.gamma),
            m0: Mat6Of::<T>::from_fn(|r, c| T::from_fn(|i| controllers[i].law.m0[(r, c)])),
            theta: std::array::from_fn(|j| {
                std::array::from_fn(|rr| T::from_fn(|i| controllers[i].law.theta[j][rr]))
            }),
            xi: [[T::zero(); MAX_RULES]; 6],
        };
        Ok(Self {
            settings: first.settings.clone(),
            approximator: first.approximator.clone(),
            law,
        })
    }

    /// One control step of every lane at time `t`, with lane i's measured pose `eta` and
    /// velocity `nu`, against the reference point `reference` shared by all lanes (the law
    /// does not read `t`). Returns τ (saturated) and the mask of the lanes that saturated:
    /// lane i is, bit for bit, [`AnfsgaController::control`] of controller i on lane i's
    /// measurement. Allocates nothing.
    #[inline(always)]
    pub fn control(
        &mut self,
        t: f64,
        eta: &Vec6Of<T>,
        nu: &Vec6Of<T>,
        reference: &ReferencePoint,
    ) -> (Vec6Of<T>, T::Mask) {
        let _ = t;
        let out = self
            .law
            .step(&self.settings, &self.approximator, eta, nu, *reference);
        (out.tau, out.saturated)
    }

    /// The control period (s), the same for every lane.
    pub fn period(&self) -> f64 {
        self.settings.period
    }

    /// Every lane's consequents back to their initial values (as [`Controller::reset`]).
    pub fn reset(&mut self) {
        self.law.theta = [self.approximator.consequents().map(T::splat); 6];
    }

    /// The shared settings.
    pub fn settings(&self) -> &AnfsgaSettings {
        &self.settings
    }

    /// The consequents θ_j of approximator `j`, one per lane (the first 25 entries are used).
    pub fn consequents(&self, j: usize) -> &[T; MAX_RULES] {
        &self.law.theta[j]
    }
}

impl<T: Real> auv_core::LaneController<T> for AnfsgaLanes<T> {
    fn period(&self) -> f64 {
        self.settings.period
    }

    #[inline(always)]
    fn control_lanes(
        &mut self,
        t: f64,
        eta: &Vec6Of<T>,
        nu: &Vec6Of<T>,
        reference: &ReferencePoint,
    ) -> (Vec6Of<T>, T::Mask) {
        self.control(t, eta, nu, reference)
    }
}

/// The first field in which `b` differs from `a` and `b`'s value there (NaN for a field
/// that is not a number), or `None` when they are equal.
fn settings_difference(a: &AnfsgaSettings, b: &AnfsgaSettings) -> Option<(String, f64)> {
    if a.period.to_bits() != b.period.to_bits() {
        return Some(("period".into(), b.period));
    }
    if let Some(i) = (0..6).find(|&i| a.tau_max[i].to_bits() != b.tau_max[i].to_bits()) {
        return Some((format!("tau_max[{i}]"), b.tau_max[i]));
    }
    if a.inputs != b.inputs {
        return Some(("inputs".into(), f64::NAN));
    }
    for (field, x, y) in [
        ("sigma_mf", a.sigma_mf, b.sigma_mf),
        ("sigma", a.sigma, b.sigma),
        ("theta_max", a.theta_max, b.theta_max),
    ] {
        if x.to_bits() != y.to_bits() {
            return Some((field.into(), y));
        }
    }
    for j in 0..6 {
        for k in 0..2 {
            if a.input_scale[j][k].to_bits() != b.input_scale[j][k].to_bits() {
                return Some((format!("input_scale[{j}][{k}]"), b.input_scale[j][k]));
            }
        }
    }
    if a.switching != b.switching {
        return Some(("switching".into(), f64::NAN));
    }
    // A field this list does not know yet.
    (a != b).then(|| ("(a setting)".into(), f64::NAN))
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
