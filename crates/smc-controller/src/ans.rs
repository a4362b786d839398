//! The ANS controller: one control step of paper eqs. (9)–(20) in the order of
//! `docs/controllers.md#the-law-step-by-step`, on the shared sliding-mode skeleton
//! ([`auv_core::SlidingFrame`]).

use crate::gains::{GainFormula, N2_COEFFICIENT_PROOF, StGains, n1, n2, st_gains};
use crate::{AnsError, AnsParams};
use auv_core::ParamVector as _;
use auv_core::{
    Attitude, ControlInput, ControlOutput, Controller, Mat6, Measurement, NominalModel, Reference,
    SlidingFrame, Tau, body_state_inputs, saturate_demand,
};
use rbf_network::{AdaptationLaw, Grid2Network};
use std::sync::Arc;

/// Gaussian nodes per network input: each network is a `RBF_NODES` × `RBF_NODES` grid.
pub const RBF_NODES: usize = 5;

/// The robust term Q of paper eq. (13).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RobustTerm {
    /// The paper's super-twisting-like term Q = −k₁N₁(s) + β, β̇ = −k₂N₂(s) (paper eqs. (13)–(14)).
    SuperTwisting,
    /// A plain boundary-layer SMC for ablation: Q = −k₁ (sat(s/φ) + s), no integral state.
    BoundaryLayer {
        /// Boundary-layer thickness φ (units of s).
        thickness: f64,
    },
}

/// What the RBF networks see, and what they estimate (docs/controllers.md, "network inputs").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RbfInputs {
    /// Default. The lumped term of paper eq. (8) is G(ζ) = J̇ν + J(η) a(ν, Θ) (+ disturbance),
    /// where
    /// J̇ν is pure kinematics and a is the body-frame acceleration of every non-control force.
    /// Six networks estimate â_j, each from the two body states that dominate it in
    /// Prestero's sums: u̇ ← (u, w), v̇ ← (v, u), ẇ ← (w, u), ṗ ← (φ, p), q̇ ← (θ, q),
    /// ṙ ← (r, v). Then Ĝ = J̇ν + J â, and network j adapts on (Jᵀs)_j.
    BodyState,
    /// Per earth-frame DOF, the inputs (s_j, η̇_j): the sliding variable and the DOF's rate.
    SlidingRate,
    /// Per earth-frame DOF, the errors (e_j, ė_j): the paper's "e_i is the input vector" and
    /// the obvious reading (`docs/controllers.md#the-networks-inputs`). It cannot represent a
    /// state-dependent G.
    Errors,
}

impl RbfInputs {
    /// All variants, for ablations.
    pub const ALL: [RbfInputs; 3] = [
        RbfInputs::BodyState,
        RbfInputs::SlidingRate,
        RbfInputs::Errors,
    ];

    /// A short name.
    pub fn name(&self) -> &'static str {
        match self {
            RbfInputs::BodyState => "body-state",
            RbfInputs::SlidingRate => "sliding-rate",
            RbfInputs::Errors => "errors",
        }
    }
}

/// Everything about the controller that an optimiser does not tune.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct AnsSettings {
    /// Control period (s); β and Ŵ are integrated by explicit Euler at this period.
    pub period: f64,
    /// Per-axis limit of the body force τ (N, N·m): direction-preserving saturation.
    pub tau_max: Tau,
    /// `false` switches the RBF estimator off (f̂ ≡ 0): the ablation of the network.
    pub rbf: bool,
    /// What the networks see and estimate.
    pub rbf_inputs: RbfInputs,
    /// Width of the Gaussians in normalised input units (the grid spans [−1, 1]).
    pub rbf_width: f64,
    /// Normalising scales of network j's two inputs (an input equal to its scale sits on
    /// the grid's edge). Defaults depend on [`RbfInputs`]; see [`AnsSettings::new`].
    pub input_scale: [[f64; 2]; 6],
    /// σ-modification (leakage) of the adaptation law.
    pub sigma: f64,
    /// Projection radius ‖Ŵ_j‖ ≤ W_max.
    pub w_max: f64,
    /// κ in N₂ (1.5 makes N₂ = N₁′N₁; the paper prints 1/3).
    pub n2_coefficient: f64,
    /// Form of paper eq. (17).
    pub gain_formula: GainFormula,
    /// The robust term.
    pub robust: RobustTerm,
    /// Add −G₀(ζ) from the nominal model to v (not the paper; off by default).
    pub nominal_feedforward: bool,
}

impl AnsSettings {
    /// Defaults (docs/controllers.md) for control period `period` and force limits `tau_max`.
    pub fn new(period: f64, tau_max: Tau) -> Self {
        Self {
            period,
            tau_max,
            rbf: true,
            rbf_inputs: RbfInputs::BodyState,
            rbf_width: 0.5,
            input_scale: Self::default_scales(RbfInputs::BodyState),
            sigma: 1e-3,
            w_max: 500.0,
            n2_coefficient: N2_COEFFICIENT_PROOF,
            gain_formula: GainFormula::Paper,
            robust: RobustTerm::SuperTwisting,
            nominal_feedforward: false,
        }
    }

    /// Default input scales for a choice of inputs: body speeds ±2.5 m/s, body rates
    /// ±1.5 rad/s, roll and pitch ±π/2 (BodyState); s ±1 and rates ±2.5 m/s, ±1.5 rad/s
    /// (SlidingRate); errors ±1 m or rad and their rates ±1 (Errors).
    pub fn default_scales(inputs: RbfInputs) -> [[f64; 2]; 6] {
        use std::f64::consts::FRAC_PI_2;
        match inputs {
            RbfInputs::BodyState => [
                [2.5, 2.5],
                [2.5, 2.5],
                [2.5, 2.5],
                [FRAC_PI_2, 1.5],
                [FRAC_PI_2, 1.5],
                [1.5, 2.5],
            ],
            RbfInputs::SlidingRate => [
                [1.0, 2.5],
                [1.0, 2.5],
                [1.0, 2.5],
                [1.0, 1.5],
                [1.0, 1.5],
                [1.0, 1.5],
            ],
            RbfInputs::Errors => [[1.0, 1.0]; 6],
        }
    }

    /// The same settings with other network inputs and their default scales.
    pub fn with_rbf_inputs(mut self, inputs: RbfInputs) -> Self {
        self.rbf_inputs = inputs;
        self.input_scale = Self::default_scales(inputs);
        self
    }

    fn validate(&self) -> Result<(), AnsError> {
        let bad = |field: &str, value: f64, rule: &'static str| {
            AnsError::invalid(field.to_owned(), value, rule)
        };
        if !(self.period.is_finite() && self.period > 0.0) {
            return Err(bad("period", self.period, "must be finite and > 0"));
        }
        auv_core::TauLimits::new(self.tau_max)?;
        for (field, v) in [("rbf_width", self.rbf_width), ("w_max", self.w_max)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(field, v, "must be finite and > 0"));
            }
        }
        if !(self.sigma.is_finite() && self.sigma >= 0.0) {
            return Err(bad("sigma", self.sigma, "must be finite and >= 0"));
        }
        for (j, pair) in self.input_scale.iter().enumerate() {
            for (i, &v) in pair.iter().enumerate() {
                if !(v.is_finite() && v > 0.0) {
                    return Err(bad(
                        &format!("input_scale[{j}][{i}]"),
                        v,
                        "must be finite and > 0",
                    ));
                }
            }
        }
        if !(self.n2_coefficient.is_finite() && self.n2_coefficient >= 0.0) {
            return Err(bad(
                "n2_coefficient",
                self.n2_coefficient,
                "must be finite and >= 0",
            ));
        }
        if let RobustTerm::BoundaryLayer { thickness } = self.robust
            && !(thickness.is_finite() && thickness > 0.0)
        {
            return Err(bad("robust.thickness", thickness, "must be finite and > 0"));
        }
        Ok(())
    }
}

/// What the last control step computed, for logs and tests.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AnsDiagnostics {
    /// Sliding variables s_j.
    pub s: [f64; 6],
    /// RBF estimates f̂_j.
    pub f_hat: [f64; 6],
    /// Super-twisting integral states β_j.
    pub beta: [f64; 6],
    /// Saturation ratio ρ = max |τ_raw,i|/τ_max,i (> 1 means saturated).
    pub rho: f64,
}

/// The adaptive neural sliding-mode controller.
#[derive(Debug, Clone)]
pub struct AnsController {
    params: AnsParams,
    settings: AnsSettings,
    gains: [StGains; 6],
    laws: [AdaptationLaw; 6],
    m0: Mat6,
    nominal: Arc<dyn NominalModel>,
    nets: [Grid2Network<RBF_NODES>; 6],
    /// 1 / `settings.input_scale` (a product per input instead of a division).
    inv_scale: [[f64; 2]; 6],
    beta: [f64; 6],
    last: AnsDiagnostics,
}

impl AnsController {
    /// A controller with parameters `params`, settings, and the nominal model whose mass
    /// matrix M₀ (paper eq. (1)) it uses — the only model knowledge of the paper's law
    /// (with [`AnsSettings::nominal_feedforward`], also its G₀ of paper eq. (8)). Any
    /// [`NominalModel`] will do (`auv_dynamics::Remus` for the REMUS 100); it is cloned.
    pub fn new<N: NominalModel + Clone + 'static>(
        params: AnsParams,
        settings: AnsSettings,
        nominal: &N,
    ) -> Result<Self, AnsError> {
        settings.validate()?;
        AnsParams::from_vector(&params.to_vector())?;
        let gains = std::array::from_fn(|j| {
            let d = params.dof[j];
            st_gains(d.a, d.h, d.k, d.b, settings.gain_formula)
        });
        let mut laws = [AdaptationLaw::default(); 6];
        for (j, law) in laws.iter_mut().enumerate() {
            *law = AdaptationLaw::new(params.dof[j].gamma, settings.sigma, settings.w_max)?;
        }
        let net = Grid2Network::<RBF_NODES>::uniform(-1.0, 1.0, settings.rbf_width)?;
        Ok(Self {
            params,
            gains,
            laws,
            m0: *nominal.mass_matrix(),
            nominal: Arc::new(nominal.clone()),
            nets: std::array::from_fn(|_| net.clone()),
            inv_scale: settings.input_scale.map(|sc| sc.map(|v| 1.0 / v)),
            beta: [0.0; 6],
            last: AnsDiagnostics::default(),
            settings,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &AnsParams {
        &self.params
    }

    /// The settings.
    pub fn settings(&self) -> &AnsSettings {
        &self.settings
    }

    /// The super-twisting gains k₁, k₂ per DOF (paper eqs. (17)–(18)).
    pub fn gains(&self) -> &[StGains; 6] {
        &self.gains
    }

    /// What the last step computed.
    pub fn diagnostics(&self) -> &AnsDiagnostics {
        &self.last
    }

    /// The RBF network of DOF `j`.
    pub fn network(&self, j: usize) -> &Grid2Network<RBF_NODES> {
        &self.nets[j]
    }
}

impl Controller for AnsController {
    fn name(&self) -> &str {
        "ans"
    }

    fn period(&self) -> f64 {
        self.settings.period
    }

    fn reset(&mut self) {
        self.beta = [0.0; 6];
        for n in &mut self.nets {
            n.reset();
        }
        self.last = AnsDiagnostics::default();
    }

    // The law is written per DOF j, indexing several parallel arrays as the equations do.
    #[allow(clippy::needless_range_loop)]
    fn control(&mut self, t: f64, m: &Measurement, reference: &dyn Reference) -> ControlOutput {
        let st = &self.settings;
        let dt = st.period;
        // 1.–3. Kinematics at the measured attitude, errors and s = ė + Ce (paper eq. (9)).
        let lambda = std::array::from_fn(|j| self.params.dof[j].c);
        let att = Attitude::new_fast(m.eta[3], m.eta[4], m.eta[5]);
        let frame = SlidingFrame::new(att, m, reference.at(t), lambda);
        let s = *frame.s();
        // 4. RBF estimate of the lumped term (paper eqs. (11)–(12)).
        let mut f_hat = [0.0; 6];
        let mut body_acc = [0.0; 6];
        if st.rbf {
            match st.rbf_inputs {
                RbfInputs::BodyState => {
                    let inputs = body_state_inputs(m);
                    for j in 0..6 {
                        let sc = self.inv_scale[j];
                        let x = [inputs[j][0] * sc[0], inputs[j][1] * sc[1]];
                        body_acc[j] = self.nets[j].evaluate(x[0], x[1]);
                    }
                    // Ĝ = J̇ν + J â (kinematics only; â from the networks).
                    f_hat = frame.lumped_estimate(&body_acc);
                }
                RbfInputs::SlidingRate | RbfInputs::Errors => {
                    let (e, e_dot, eta_dot) = (frame.e(), frame.e_dot(), &frame.rates().eta_dot);
                    for j in 0..6 {
                        let sc = self.inv_scale[j];
                        let raw = if st.rbf_inputs == RbfInputs::SlidingRate {
                            [s[j], eta_dot[j]]
                        } else {
                            [e[j], e_dot[j]]
                        };
                        let x = [raw[0] * sc[0], raw[1] * sc[1]];
                        f_hat[j] = self.nets[j].evaluate(x[0], x[1]);
                    }
                }
            }
        }
        let mut q = [0.0; 6];
        let mut v = frame.reaching_acceleration();
        for j in 0..6 {
            // 5. Robust term Q (paper eq. (13)).
            let k1 = self.gains[j].k1;
            q[j] = match st.robust {
                RobustTerm::SuperTwisting => -k1 * n1(s[j]) + self.beta[j],
                RobustTerm::BoundaryLayer { thickness } => {
                    -k1 * ((s[j] / thickness).clamp(-1.0, 1.0) + s[j])
                }
            };
            // 6. Desired earth-frame acceleration η̈_d + Cė − f̂ − Q (paper eq. (10)).
            v[j] = v[j] - f_hat[j] - q[j];
        }
        if st.nominal_feedforward {
            v -= self.nominal.lumped_g(&m.eta, &m.nu);
        }
        // 7. τ = M₀ J⁻¹ v (paper eq. (10) with Jᵀ M_η = M₀ J⁻¹).
        let tau_raw = frame.demand(&self.m0, &v);
        // 8. Direction-preserving saturation (a non-finite demand is replaced by zero).
        let (tau, rho, saturated) = saturate_demand(&tau_raw, &st.tau_max);
        // 9. Conditional integration (anti-windup): β and Ŵ move only on unsaturated steps.
        if !saturated {
            if let RobustTerm::SuperTwisting = st.robust {
                for j in 0..6 {
                    self.beta[j] -= dt * self.gains[j].k2 * n2(s[j], st.n2_coefficient);
                }
            }
            if st.rbf {
                // Ŵ̇ = −γ(σ_j h + σŴ) with σ_j = s_j, or (Jᵀs)_j for body-frame networks
                // (then V = ½sᵀs + Σ W̃ᵀW̃/2γ gives V̇ = sᵀQ − …,
                // docs/controllers.md#weight-adaptation).
                let drive = match st.rbf_inputs {
                    RbfInputs::BodyState => frame.adaptation_drive(),
                    _ => s,
                };
                for j in 0..6 {
                    self.nets[j].adapt(drive[j], dt, &self.laws[j]);
                }
            }
        }
        self.last = AnsDiagnostics {
            s,
            f_hat,
            beta: self.beta,
            rho,
        };
        ControlOutput {
            input: ControlInput::Generalized(tau),
            saturated,
        }
    }
}
