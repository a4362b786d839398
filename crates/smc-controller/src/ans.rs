//! The ANS controller: one control step of paper eqs. (9)–(20) in the order of
//! `docs/controllers.md#the-law-step-by-step`, on the shared sliding-mode skeleton
//! ([`auv_core::SlidingFrame`]).
//!
//! The step is written once, over a lane type `T: auvlab_simd::Real` (`LawState::step`):
//! [`AnsController`] runs it at `T = f64`, [`AnsLanes`] runs `T::LANES` controllers (their
//! own parameters and states, shared settings) in the lanes of one value, each lane bit for
//! bit the controller it was packed from. Branches on the settings are the same for every
//! lane; branches on values (sgn, saturation, conditional integration, the networks'
//! non-finite guards) are selects per lane.

use crate::gains::{GainFormula, N2_COEFFICIENT_PROOF, StGains, n1, n2, st_gains};
use crate::{AnsError, AnsParams};
use auv_core::ParamVector as _;
use auv_core::{
    Attitude, ControlInput, ControlOutput, Controller, Mat6Of, Measurement, NominalModel,
    Reference, ReferencePoint, SlidingFrame, Tau, Vec6Of, body_state_inputs_lanes, saturate_demand,
};
use auvlab_simd::{Mask as _, Real};
use rbf_network::{AdaptationLaw, Grid2Network, factors_from_arguments};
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
    nominal: Arc<dyn NominalModel>,
    /// What the networks see: the input scales, and which inputs share their factors.
    inputs: NetInputs,
    /// Parameters, M₀, β and the networks: the one-lane state of the law.
    law: LawState<f64>,
    last: AnsDiagnostics,
}

/// What the law needs per lane: the tuned constants (c_j, k₁ⱼ, k₂ⱼ, γ_j), M₀, and the
/// adaptive states β_j and Ŵ_j. `T = f64` is one controller ([`AnsController`]); a wider
/// `T` is one controller per lane ([`AnsLanes`]).
#[derive(Debug, Clone)]
struct LawState<T: Real> {
    /// Sliding-surface slopes c_j (paper eq. (9)).
    lambda: [T; 6],
    /// k₁ⱼ (paper eq. (17), clamped).
    k1: [T; 6],
    /// k₂ⱼ (paper eq. (18), clamped).
    k2: [T; 6],
    /// Learning rates γ_j.
    gamma: [T; 6],
    /// M₀ of the nominal model (paper eq. (1)).
    m0: Mat6Of<T>,
    /// Super-twisting integral states β_j (paper eq. (14)).
    beta: [T; 6],
    /// The RBF networks (paper eqs. (11)–(12)).
    nets: [Grid2Network<RBF_NODES, T>; 6],
}

/// How the step feeds its six networks.
#[derive(Debug, Clone, PartialEq)]
struct NetInputs {
    /// 1 / `settings.input_scale` (a product per input instead of a division).
    inv_scale: [[f64; 2]; 6],
    /// Per network input (j, d): the index of its factor set among the distinct ones.
    set: [[usize; 2]; 6],
    /// The network input (j, d) each distinct factor set is computed from, in order.
    owners: [(usize, usize); 12],
    /// How many distinct factor sets there are (≤ 12).
    distinct: usize,
}

impl NetInputs {
    /// The scales of `settings`, and the sharing: with body-state inputs, two network
    /// inputs that see the same body state (u feeds three networks, v and w two each) at
    /// the same scale on the same grid axis have the same factors g_{d,k}, bit for bit, so
    /// the step computes them once. Which inputs see the same state is read off
    /// [`body_state_inputs_lanes`] itself, with a probe whose twelve states all differ.
    fn new(settings: &AnsSettings, net: &Grid2Network<RBF_NODES>) -> Self {
        let inv_scale = settings.input_scale.map(|sc| sc.map(|v| 1.0 / v));
        let state = if settings.rbf_inputs == RbfInputs::BodyState {
            let probe = |k: usize| Vec6Of::<f64>::from_fn(|i, _| (k + i + 1) as f64);
            body_state_inputs_lanes(&probe(0), &probe(6)).map(|x| x.map(f64::to_bits))
        } else {
            // Sliding variables, rates and errors of different DOFs: nothing is shared.
            std::array::from_fn(|j| [2 * j as u64, 2 * j as u64 + 1])
        };
        let mut set = [[0; 2]; 6];
        let mut owners = [(0, 0); 12];
        let mut distinct = 0;
        for j in 0..6 {
            for d in 0..2 {
                let same = |&(i, e): &(usize, usize)| {
                    state[i][e] == state[j][d]
                        && inv_scale[i][e].to_bits() == inv_scale[j][d].to_bits()
                        && net.same_factors(e, net, d)
                };
                set[j][d] = match owners[..distinct].iter().position(same) {
                    Some(k) => k,
                    None => {
                        owners[distinct] = (j, d);
                        distinct += 1;
                        distinct - 1
                    }
                };
            }
        }
        Self {
            inv_scale,
            set,
            owners,
            distinct,
        }
    }
}

/// One step's results per lane.
struct StepOut<T: Real> {
    tau: Vec6Of<T>,
    rho: T,
    saturated: T::Mask,
    s: [T; 6],
    f_hat: [T; 6],
}

/// G₀(ζ) of paper eq. (8) of every lane: lane i's η, ν through lane i's nominal model
/// (`nominals[i]`, the scalar [`NominalModel::lumped_g`]), packed back.
#[inline(always)]
fn lumped_g_lanes<T: Real>(
    nominals: &[Arc<dyn NominalModel>],
    eta: &Vec6Of<T>,
    nu: &Vec6Of<T>,
) -> Vec6Of<T> {
    let mut g = Vec6Of::<T>::zeros();
    for (i, nominal) in nominals.iter().enumerate().take(T::LANES) {
        let gi = nominal.lumped_g(&eta.map(|x| x.lane(i)), &nu.map(|x| x.lane(i)));
        for (k, gk) in g.iter_mut().enumerate() {
            gk.set_lane(i, gi[k]);
        }
    }
    g
}

impl<T: Real> LawState<T> {
    /// One control step of every lane (paper eqs. (9)–(20), the numbered steps of
    /// `docs/controllers.md#the-law-step-by-step`) at the measured `eta`, `nu` against the
    /// reference point `rp`; `nominals[i]` is lane i's nominal model (used only with
    /// [`AnsSettings::nominal_feedforward`]). Updates β and the networks in the lanes that
    /// did not saturate.
    // The law is written per DOF j, indexing several parallel arrays as the equations do.
    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    fn step(
        &mut self,
        st: &AnsSettings,
        inputs: &NetInputs,
        nominals: &[Arc<dyn NominalModel>],
        eta: &Vec6Of<T>,
        nu: &Vec6Of<T>,
        rp: ReferencePoint,
    ) -> StepOut<T> {
        let dt = st.period;
        // 1.–3. Kinematics at the measured attitude, errors and s = ė + Ce (paper eq. (9)).
        let att = Attitude::new_fast_lanes(eta[3], eta[4], eta[5]);
        let frame = SlidingFrame::new_lanes(att, eta, nu, rp, self.lambda);
        let s = *frame.s();
        // 4. RBF estimate of the lumped term (paper eqs. (11)–(12)).
        let mut f_hat = [T::zero(); 6];
        let mut body_acc = [T::zero(); 6];
        if st.rbf {
            match st.rbf_inputs {
                RbfInputs::BodyState => {
                    let raw = body_state_inputs_lanes(eta, nu);
                    let x: [[T; 2]; 6] = std::array::from_fn(|j| {
                        let sc = inputs.inv_scale[j];
                        [raw[j][0] * sc[0], raw[j][1] * sc[1]]
                    });
                    // The factors of each distinct input once, all in one loop.
                    let mut g = [[T::zero(); RBF_NODES]; 12];
                    let owners = &inputs.owners[..inputs.distinct];
                    for (gk, &(j, d)) in g.iter_mut().zip(owners) {
                        *gk = self.nets[j].factor_arguments(d, x[j][d]);
                    }
                    factors_from_arguments(g[..inputs.distinct].as_flattened_mut());
                    for j in 0..6 {
                        let finite = x[j][0].is_finite() & x[j][1].is_finite();
                        let gj = inputs.set[j].map(|k| g[k]);
                        body_acc[j] = self.nets[j].evaluate_factors(gj, finite);
                    }
                    // Ĝ = J̇ν + J â (kinematics only; â from the networks).
                    f_hat = frame.lumped_estimate(&body_acc);
                }
                RbfInputs::SlidingRate | RbfInputs::Errors => {
                    let (e, e_dot, eta_dot) = (frame.e(), frame.e_dot(), &frame.rates().eta_dot);
                    for j in 0..6 {
                        let sc = inputs.inv_scale[j];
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
        let mut q = [T::zero(); 6];
        let mut v = frame.reaching_acceleration();
        for j in 0..6 {
            // 5. Robust term Q (paper eq. (13)).
            let k1 = self.k1[j];
            q[j] = match st.robust {
                RobustTerm::SuperTwisting => -k1 * n1(s[j]) + self.beta[j],
                RobustTerm::BoundaryLayer { thickness } => {
                    -k1 * ((s[j] / T::splat(thickness)).clamp(-1.0, 1.0) + s[j])
                }
            };
            // 6. Desired earth-frame acceleration η̈_d + Cė − f̂ − Q (paper eq. (10)).
            v[j] = v[j] - f_hat[j] - q[j];
        }
        if st.nominal_feedforward {
            v -= lumped_g_lanes(nominals, eta, nu);
        }
        // 7. τ = M₀ J⁻¹ v (paper eq. (10) with Jᵀ M_η = M₀ J⁻¹).
        let tau_raw = frame.demand(&self.m0, &v);
        // 8. Direction-preserving saturation (a non-finite demand is replaced by zero).
        let (tau, rho, saturated) = saturate_demand(&tau_raw, &st.tau_max);
        // 9. Conditional integration (anti-windup): β and Ŵ move only on unsaturated steps,
        // lane by lane.
        let live = !saturated;
        if live.any() {
            if let RobustTerm::SuperTwisting = st.robust {
                for j in 0..6 {
                    let b = self.beta[j] - T::splat(dt) * self.k2[j] * n2(s[j], st.n2_coefficient);
                    self.beta[j] = T::select(live, b, self.beta[j]);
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
                    // A saturated lane adapts on NaN, which leaves its weights alone.
                    let d = T::select(live, drive[j], T::splat(f64::NAN));
                    self.nets[j].adapt_lanes(d, dt, self.gamma[j], st.sigma, st.w_max);
                }
            }
        }
        StepOut {
            tau,
            rho,
            saturated,
            s,
            f_hat,
        }
    }

    /// β and the networks back to 0.
    fn reset(&mut self) {
        self.beta = [T::zero(); 6];
        for n in &mut self.nets {
            n.reset();
        }
    }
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
        for d in &params.dof {
            // The law's checks (the adaptation itself takes γ, σ, W_max as numbers).
            AdaptationLaw::new(d.gamma, settings.sigma, settings.w_max)?;
        }
        let net = Grid2Network::<RBF_NODES>::uniform(-1.0, 1.0, settings.rbf_width)?;
        let law = LawState {
            lambda: params.dof.map(|d| d.c),
            k1: gains.map(|g| g.k1),
            k2: gains.map(|g| g.k2),
            gamma: params.dof.map(|d| d.gamma),
            m0: *nominal.mass_matrix(),
            beta: [0.0; 6],
            nets: std::array::from_fn(|_| net.clone()),
        };
        Ok(Self {
            params,
            gains,
            nominal: Arc::new(nominal.clone()),
            inputs: NetInputs::new(&settings, &net),
            law,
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
        &self.law.nets[j]
    }
}

/// `T::LANES` ANS controllers in the lanes of one: each lane has its own parameters
/// (c_j, the gains, γ_j), its own M₀ and nominal model and its own states β, Ŵ; the settings
/// are shared. One [`AnsLanes::control`] is one control step of every lane, and lane i
/// computes, bit for bit, what [`AnsController::control`] of the controller it was packed
/// from computes on lane i's measurement (the step is the same generic code).
///
/// ```
/// use auv_core::{Controller, Eta, Measurement, Nu, ReferencePoint, Tau};
/// use auvlab_simd::{F64x4, Mask as _, Real as _};
/// use smc_controller::{AnsController, AnsLanes, AnsParams, AnsSettings};
///
/// let nominal = auv_dynamics::Remus::prestero();
/// let settings = AnsSettings::new(0.01, Tau::repeat(1e5));
/// let one = AnsController::new(AnsParams::default(), settings, &nominal)?;
/// let mut lanes = AnsLanes::<F64x4>::new(&[&one, &one, &one, &one])?;
/// let rp = ReferencePoint {
///     eta: Eta::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0),
///     eta_dot: Eta::zeros(),
///     eta_ddot: Eta::zeros(),
/// };
/// let zero = auv_core::Vec6Of::<F64x4>::zeros();
/// let (tau, saturated) = lanes.control(0.0, &zero, &zero, &rp);
/// assert!(tau[0].lane(3) > 0.0 && !saturated.any());
/// # Ok::<(), smc_controller::AnsError>(())
/// ```
#[derive(Debug, Clone)]
pub struct AnsLanes<T: Real> {
    settings: AnsSettings,
    inputs: NetInputs,
    /// Lane i's nominal model (G₀ of the feedforward).
    nominals: Vec<Arc<dyn NominalModel>>,
    law: LawState<T>,
}

impl<T: Real> AnsLanes<T> {
    /// Packs `T::LANES` controllers, lane i from `controllers[i]` with its parameters and
    /// its current states (β, the networks' weights).
    ///
    /// # Errors
    /// [`AnsError::Length`] (`controllers`) unless there are `T::LANES` controllers;
    /// [`AnsError::Invalid`] naming the first setting (`controllers[i].settings.<field>`)
    /// in which a controller differs from `controllers[0]` (the lanes share their settings).
    pub fn new(controllers: &[&AnsController]) -> Result<Self, AnsError> {
        if controllers.len() != T::LANES {
            return Err(
                auv_core::WrongLength::new("controllers", T::LANES, controllers.len()).into(),
            );
        }
        let first = controllers[0];
        for (i, c) in controllers.iter().enumerate().skip(1) {
            if let Some((field, value)) = settings_difference(&first.settings, &c.settings) {
                return Err(AnsError::invalid(
                    format!("controllers[{i}].settings.{field}"),
                    value,
                    "must equal controllers[0]'s (the lanes share their settings)",
                ));
            }
        }
        let pack6 = |f: &dyn Fn(&LawState<f64>) -> [f64; 6]| -> [T; 6] {
            std::array::from_fn(|j| T::from_fn(|i| f(&controllers[i].law)[j]))
        };
        let nets: Vec<&[Grid2Network<RBF_NODES>; 6]> =
            controllers.iter().map(|c| &c.law.nets).collect();
        let mut packed = Vec::with_capacity(6);
        for j in 0..6 {
            let lane_nets: Vec<&Grid2Network<RBF_NODES>> = nets.iter().map(|n| &n[j]).collect();
            packed.push(Grid2Network::from_lanes(&lane_nets)?);
        }
        let nets: [Grid2Network<RBF_NODES, T>; 6] = packed
            .try_into()
            .unwrap_or_else(|_| unreachable!("six networks"));
        let law = LawState {
            lambda: pack6(&|l| l.lambda),
            k1: pack6(&|l| l.k1),
            k2: pack6(&|l| l.k2),
            gamma: pack6(&|l| l.gamma),
            m0: Mat6Of::<T>::from_fn(|r, c| T::from_fn(|i| controllers[i].law.m0[(r, c)])),
            beta: pack6(&|l| l.beta),
            nets,
        };
        Ok(Self {
            settings: first.settings.clone(),
            inputs: first.inputs.clone(),
            nominals: controllers.iter().map(|c| Arc::clone(&c.nominal)).collect(),
            law,
        })
    }

    /// One control step of every lane at time `t`, with lane i's measured pose `eta` and
    /// velocity `nu`, against the reference point `reference` shared by all lanes (the law
    /// itself does not read `t`; [`AnsController::control`] reads its reference at `t`).
    /// Returns τ (saturated) and the mask of the lanes that saturated: lane i is, bit for
    /// bit, [`AnsController::control`] of controller i on lane i's measurement. Allocates
    /// nothing.
    #[inline(always)]
    pub fn control(
        &mut self,
        t: f64,
        eta: &Vec6Of<T>,
        nu: &Vec6Of<T>,
        reference: &ReferencePoint,
    ) -> (Vec6Of<T>, T::Mask) {
        let _ = t;
        let out = self.law.step(
            &self.settings,
            &self.inputs,
            &self.nominals,
            eta,
            nu,
            *reference,
        );
        (out.tau, out.saturated)
    }

    /// The control period (s), the same for every lane.
    pub fn period(&self) -> f64 {
        self.settings.period
    }

    /// Every lane's β and networks back to 0 (as [`Controller::reset`]).
    pub fn reset(&mut self) {
        self.law.reset();
    }

    /// The shared settings.
    pub fn settings(&self) -> &AnsSettings {
        &self.settings
    }

    /// The super-twisting integral states β_j of every lane.
    pub fn beta(&self) -> &[T; 6] {
        &self.law.beta
    }

    /// The RBF networks of DOF `j`, one per lane.
    pub fn network(&self, j: usize) -> &Grid2Network<RBF_NODES, T> {
        &self.law.nets[j]
    }
}

impl<T: Real> auv_core::LaneController<T> for AnsLanes<T> {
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
fn settings_difference(a: &AnsSettings, b: &AnsSettings) -> Option<(String, f64)> {
    let flag = |x: bool| if x { 1.0 } else { 0.0 };
    if a.period.to_bits() != b.period.to_bits() {
        return Some(("period".into(), b.period));
    }
    if let Some(i) = (0..6).find(|&i| a.tau_max[i].to_bits() != b.tau_max[i].to_bits()) {
        return Some((format!("tau_max[{i}]"), b.tau_max[i]));
    }
    if a.rbf != b.rbf {
        return Some(("rbf".into(), flag(b.rbf)));
    }
    if a.rbf_inputs != b.rbf_inputs {
        return Some(("rbf_inputs".into(), f64::NAN));
    }
    if a.rbf_width.to_bits() != b.rbf_width.to_bits() {
        return Some(("rbf_width".into(), b.rbf_width));
    }
    for j in 0..6 {
        for k in 0..2 {
            if a.input_scale[j][k].to_bits() != b.input_scale[j][k].to_bits() {
                return Some((format!("input_scale[{j}][{k}]"), b.input_scale[j][k]));
            }
        }
    }
    for (field, x, y) in [
        ("sigma", a.sigma, b.sigma),
        ("w_max", a.w_max, b.w_max),
        ("n2_coefficient", a.n2_coefficient, b.n2_coefficient),
    ] {
        if x.to_bits() != y.to_bits() {
            return Some((field.into(), y));
        }
    }
    if a.gain_formula != b.gain_formula {
        return Some(("gain_formula".into(), f64::NAN));
    }
    match (a.robust, b.robust) {
        (RobustTerm::SuperTwisting, RobustTerm::SuperTwisting) => {}
        (
            RobustTerm::BoundaryLayer { thickness: x },
            RobustTerm::BoundaryLayer { thickness: y },
        ) if x.to_bits() == y.to_bits() => {}
        (_, RobustTerm::BoundaryLayer { thickness }) => {
            return Some(("robust.thickness".into(), thickness));
        }
        (_, RobustTerm::SuperTwisting) => return Some(("robust".into(), f64::NAN)),
    }
    if a.nominal_feedforward != b.nominal_feedforward {
        return Some(("nominal_feedforward".into(), flag(b.nominal_feedforward)));
    }
    // A field this list does not know yet.
    (a != b).then(|| ("(a setting)".into(), f64::NAN))
}

impl Controller for AnsController {
    fn name(&self) -> &str {
        "ans"
    }

    fn period(&self) -> f64 {
        self.settings.period
    }

    fn reset(&mut self) {
        self.law.reset();
        self.last = AnsDiagnostics::default();
    }

    fn control(&mut self, t: f64, m: &Measurement, reference: &dyn Reference) -> ControlOutput {
        let out = self.law.step(
            &self.settings,
            &self.inputs,
            std::slice::from_ref(&self.nominal),
            &m.eta,
            &m.nu,
            reference.at(t),
        );
        self.last = AnsDiagnostics {
            s: out.s,
            f_hat: out.f_hat,
            beta: self.law.beta,
            rho: out.rho,
        };
        ControlOutput {
            input: ControlInput::Generalized(out.tau),
            saturated: out.saturated,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use auv_core::Tau;
    use auv_sim::testing::{At, TestRng, lane_measurement, moving_reference_point};

    fn unshared(inv_scale: [[f64; 2]; 6]) -> NetInputs {
        NetInputs {
            inv_scale,
            set: std::array::from_fn(|j| [2 * j, 2 * j + 1]),
            owners: std::array::from_fn(|k| (k / 2, k % 2)),
            distinct: 12,
        }
    }

    /// u feeds three networks, v and w two each: 8 distinct factor sets of 12 inputs with
    /// the default scales; a scale of its own, or inputs that are not body states, share
    /// nothing more.
    #[test]
    fn body_state_inputs_share_their_factors() {
        let net = Grid2Network::<RBF_NODES>::uniform(-1.0, 1.0, 0.3).unwrap();
        let mut settings = AnsSettings::new(0.01, Tau::repeat(1e5));
        let i = NetInputs::new(&settings, &net);
        assert_eq!(i.distinct, 8);
        let s = i.set;
        assert!(s[0][0] == s[1][1] && s[1][1] == s[2][1], "u: {s:?}");
        assert_eq!(s[0][1], s[2][0], "w: {s:?}");
        assert_eq!(s[1][0], s[5][1], "v: {s:?}");
        settings.input_scale[2][1] = 2.6;
        let i = NetInputs::new(&settings, &net);
        assert_eq!(i.distinct, 9);
        assert_ne!(i.set[2][1], i.set[0][0]);
        let i = NetInputs::new(
            &settings.clone().with_rbf_inputs(RbfInputs::SlidingRate),
            &net,
        );
        assert_eq!(i.distinct, 12);
        assert_eq!(i, unshared(i.inv_scale));
    }

    /// The step with shared factors is, bit for bit, the step with every input's factors
    /// computed on its own: τ, the saturation flag and every weight, over random
    /// measurements that saturate now and then and are sometimes NaN or huge.
    #[test]
    fn shared_factors_change_no_bit() {
        let remus = auv_dynamics::Remus::prestero();
        let mut rng = TestRng(17);
        let settings = AnsSettings::new(0.01, Tau::repeat(1000.0));
        let mut shared = AnsController::new(AnsParams::default(), settings, &remus).unwrap();
        assert_eq!(shared.inputs.distinct, 8);
        let mut own = shared.clone();
        own.inputs = unshared(own.inputs.inv_scale);
        let mut saturated = 0;
        for k in 0..2000 {
            let t = k as f64 * 0.01;
            let rp = moving_reference_point(t);
            let mut m = lane_measurement(&mut rng, &rp, [0.02, 0.3, 0.05, 0.02], k % 4, k);
            if k % 97 == 0 {
                m.nu[k % 6] = f64::NAN;
            }
            let (a, b) = (shared.control(t, &m, &At(rp)), own.control(t, &m, &At(rp)));
            assert_eq!(a.saturated, b.saturated, "step {k}");
            saturated += a.saturated as usize;
            let bits = |o: &ControlOutput| match o.input {
                ControlInput::Generalized(t) => t.map(f64::to_bits),
                ControlInput::Actuators(_) => unreachable!(),
            };
            assert_eq!(bits(&a), bits(&b), "step {k}");
            for j in 0..6 {
                let w = |c: &AnsController| {
                    c.network(j)
                        .weights()
                        .iter()
                        .map(|w| w.to_bits())
                        .collect::<Vec<_>>()
                };
                assert_eq!(w(&shared), w(&own), "step {k} network {j}");
            }
        }
        assert!(
            saturated > 20 && saturated < 1900,
            "{saturated} saturated steps"
        );
    }
}
