//! ANFSMC: adaptive neuro-fuzzy sliding-mode control, after Lakhekar, Waghmare &
//! Vaidyanathan (2016, "Diving autopilot design for underwater vehicles using an adaptive
//! neuro-fuzzy sliding mode controller", in *Advances and Applications in Nonlinear Control
//! Systems*, Springer, 477–503; the seed paper's ref. [18]). Only its introduction was
//! available: this is a reconstruction in the standard form of its family (fuzzy
//! sliding-mode control whose rule consequents adapt online;
//! `docs/baselines.md#anfsmc-baselinesanfsmc`),
//! applied **decentralised per DOF on the fully actuated model**.
//!
//! Per DOF j, at each control step (in the order of `docs/controllers.md#the-law-step-by-step`):
//!
//! ```text
//! s_j    = ė_j + λ_j e_j
//! ṡ_j    ≈ first-order filtered difference of s_j (time constant 50 ms)
//! ξ_j    = normalised firing of the 5 × 5 Gaussian grid on
//!          [clip(s_j/φ_s,j, ±1.5), clip(ṡ_j/φ_ṡ,j, ±1.5)]
//! u_nf,j = w_jᵀ ξ_j,     w_j,r(0) = K₀,j · (s-centre of rule r)   (a fuzzy SMC rule table)
//! τ      = M₀ J⁻¹(η̈_d + Λė − J̇ν + u_nf) + C₀(ν)ν + D₀(ν)ν + g₀(η)   (equivalent + hitting)
//! ẇ_j    = γ_j (s_j ξ_j − σ (w_j − w_j(0))),  |w_j,r| ≤ w_max      only on unsaturated steps
//! ```
//!
//! then direction-preserving saturation at τ_max. On the nominal plant the equivalent
//! control gives η̈ = η̈_d + Λė + u_nf, i.e. ṡ_j = −u_nf,j (plus the model error): the rule
//! table's output has the sign of s, and V = ½s² + w̃ᵀw̃/(2γ) gives the gradient law on
//! s·ṡ above. The central rules then act as an adaptive integral term, and the
//! leakage pulls towards the initial table.
//!
//! **Model knowledge: the full nominal model** (M₀, C₀, D₀, g₀ and the kinematics) in the
//! equivalent control — the standard form of this family, and more than ANS and ANFSGA know
//! (M₀ only). Reports must state this asymmetry (`docs/baselines.md#model-knowledge-and-fairness`).

use crate::BaselineError;
use crate::anfsga::{non_negative, positive, validate_common};
use crate::fuzzy::{MAX_RULES, RuleBase, gaussian_grid};
use crate::params_table::{self, DofParams};
use auv_core::{
    Attitude, ControlInput, ControlOutput, Controller, Encoding, Mat6, Measurement, NominalModel,
    ParamBound, ParamVector, Reference, SlidingFrame, Tau, saturate_demand,
};
use std::sync::Arc;

/// One DOF's parameters (bounds ours, for the "fair tuning" option).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnfsmcDof {
    /// Sliding-surface slope λ_j (1/s).
    pub lambda: f64,
    /// Scale K₀,j of the initial rule table (m/s² or rad/s²): the output at s = ±φ_s.
    pub k0: f64,
    /// Normalising scale φ_s,j of s (the table's boundary layer).
    pub phi_s: f64,
    /// Normalising scale φ_ṡ,j of ṡ.
    pub phi_sdot: f64,
    /// Adaptation rate γ_j of the rule consequents.
    pub gamma: f64,
}

impl AnfsmcDof {
    /// Parameter stems in vector order.
    pub const STEMS: [&'static str; 5] = ["lambda", "k0", "phi_s", "phi_sdot", "gamma"];
    /// Bounds and encodings of [λ, K₀, φ_s, φ_ṡ, γ] (ours; the source gives none): λ as
    /// ANFSGA's, the scale parameters in log₁₀ over three to six decades around
    /// the defaults, γ up to 1e5 as ANFSGA's (normalised firing strengths).
    pub const BOUNDS: [ParamBound; 5] = [
        ParamBound {
            lower: 0.2,
            upper: 5.0,
            encoding: Encoding::Linear,
        },
        ParamBound::log10(0.1, 100.0),
        ParamBound::log10(0.01, 2.0),
        ParamBound::log10(0.01, 20.0),
        ParamBound::log10(0.1, 1e5),
    ];
}

impl DofParams<5> for AnfsmcDof {
    const STEMS: [&'static str; 5] = Self::STEMS;
    const BOUNDS: [ParamBound; 5] = Self::BOUNDS;

    fn to_array(self) -> [f64; 5] {
        [self.lambda, self.k0, self.phi_s, self.phi_sdot, self.gamma]
    }

    fn from_array(v: [f64; 5]) -> Self {
        Self {
            lambda: v[0],
            k0: v[1],
            phi_s: v[2],
            phi_sdot: v[3],
            gamma: v[4],
        }
    }
}

/// The 30-parameter vector of ANFSMC, DOF-major:
/// `lambda_x, k0_x, phi_s_x, phi_sdot_x, gamma_x, lambda_y, …, gamma_psi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnfsmcParams {
    /// Per DOF, in the order x, y, z, φ, θ, ψ.
    pub dof: [AnfsmcDof; 6],
}

impl AnfsmcParams {
    /// Parameters per DOF.
    pub const PER_DOF: usize = 5;
    /// Length of the tunable vector (6 DOF × [`Self::PER_DOF`]).
    pub const N_PARAMS: usize = 6 * Self::PER_DOF;
}

impl ParamVector for AnfsmcParams {
    type Error = BaselineError;
    const CONTROLLER: &'static str = "ANFSMC";
    const LEN: usize = Self::N_PARAMS;

    /// `{stem}_{dof}` (`lambda_x, k0_x, …, gamma_psi`), stems [`AnfsmcDof::STEMS`].
    fn name(i: usize) -> std::borrow::Cow<'static, str> {
        params_table::name::<AnfsmcDof, 5>(i)
    }

    /// [`AnfsmcDof::BOUNDS`] of the parameter's stem.
    fn bound(i: usize) -> ParamBound {
        params_table::bound::<AnfsmcDof, 5>(i)
    }

    /// [`AnfsmcParams::hand_set`].
    fn hand_set() -> Self {
        AnfsmcParams::hand_set()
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

impl Default for AnfsmcParams {
    /// The hand-set defaults ([`AnfsmcParams::hand_set`]).
    fn default() -> Self {
        Self::hand_set()
    }
}

impl AnfsmcParams {
    /// The hand-set defaults (the paper does not tune ANFSMC): translation λ 1.5, K₀ 10,
    /// φ_s 0.5, φ_ṡ 10, γ 1000; rotation λ 2, K₀ 20, φ_s 0.25, φ_ṡ 5, γ 1000. Against the
    /// standard-form table ([`AnfsmcParams::spec_table`]): K₀ ×5/×4 (the table's 2 m/s²
    /// cannot reject the current's unmodelled
    /// cross-flow drag), φ_ṡ ×5 (the differenced ṡ is noisy under waves; with the table's
    /// φ_ṡ the adapted consequents chatter on it and roll saturates), γ ×50–100 (normalised
    /// firing strengths, see [`AnfsmcDof::BOUNDS`]). `docs/baselines.md#anfsmc-baselinesanfsmc` has
    /// the figures.
    pub fn hand_set() -> Self {
        let trans = AnfsmcDof {
            lambda: 1.5,
            k0: 10.0,
            phi_s: 0.5,
            phi_sdot: 10.0,
            gamma: 1000.0,
        };
        let rot = AnfsmcDof {
            lambda: 2.0,
            k0: 20.0,
            phi_s: 0.25,
            phi_sdot: 5.0,
            gamma: 1000.0,
        };
        Self {
            dof: [trans, trans, trans, rot, rot, rot],
        }
    }

    /// The standard-form table of the reconstruction (`docs/baselines.md#anfsmc-baselinesanfsmc`):
    /// translation λ 1.5, K₀ 2, φ_s 0.5, φ_ṡ 2, γ 10; rotation λ 2, K₀ 5, φ_s 0.25, φ_ṡ 1, γ 20.
    pub fn spec_table() -> Self {
        let trans = AnfsmcDof {
            lambda: 1.5,
            k0: 2.0,
            phi_s: 0.5,
            phi_sdot: 2.0,
            gamma: 10.0,
        };
        let rot = AnfsmcDof {
            lambda: 2.0,
            k0: 5.0,
            phi_s: 0.25,
            phi_sdot: 1.0,
            gamma: 20.0,
        };
        Self {
            dof: [trans, trans, trans, rot, rot, rot],
        }
    }
}

/// Everything about ANFSMC that is not tuned.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct AnfsmcSettings {
    /// Control period (s); w is integrated by explicit Euler at this period.
    pub period: f64,
    /// Per-axis limit of the body force τ (N, N·m): direction-preserving saturation.
    pub tau_max: Tau,
    /// Width σ_mf of the 5 × 5 Gaussian membership functions (normalised units).
    pub sigma_mf: f64,
    /// σ-modification towards the initial table.
    pub sigma: f64,
    /// Bound on every consequent, |w_j,r| ≤ w_max (m/s² or rad/s²).
    pub w_max: f64,
    /// The normalised inputs are clipped to ±`input_clip` (the partitions' declared range).
    pub input_clip: f64,
    /// Time constant of the first-order filter of the differenced ṡ (s).
    pub sdot_filter_tau: f64,
}

impl AnfsmcSettings {
    /// Defaults for control period `period` (s) and force limits `tau_max`: the standard
    /// form's σ_mf = 0.35, σ = 1e-3, inputs clipped to ±1.5, ṡ filter 50 ms; w_max = 500 (its
    /// 50 is below the ≈ 45 m/s² of sway cross-flow drag the consequents may have to
    /// hold when the nominal model is wrong).
    pub fn new(period: f64, tau_max: Tau) -> Self {
        Self {
            period,
            tau_max,
            sigma_mf: 0.35,
            sigma: 1e-3,
            w_max: 500.0,
            input_clip: 1.5,
            sdot_filter_tau: 0.05,
        }
    }

    fn validate(&self) -> Result<(), BaselineError> {
        validate_common(self.period, &self.tau_max)?;
        positive("sigma_mf", self.sigma_mf)?;
        positive("w_max", self.w_max)?;
        positive("input_clip", self.input_clip)?;
        non_negative("sigma", self.sigma)?;
        non_negative("sdot_filter_tau", self.sdot_filter_tau)?;
        Ok(())
    }
}

/// What the last ANFSMC step computed, for logs and tests.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AnfsmcDiagnostics {
    /// Sliding variables s_j.
    pub s: [f64; 6],
    /// Filtered ṡ_j.
    pub s_dot: [f64; 6],
    /// Neuro-fuzzy hitting terms u_nf,j (earth-frame accelerations).
    pub u_nf: [f64; 6],
    /// Saturation ratio ρ (> 1: saturated).
    pub rho: f64,
}

/// The ANFSMC controller (module docs).
#[derive(Debug, Clone)]
pub struct AnfsmcController {
    params: AnfsmcParams,
    settings: AnfsmcSettings,
    nominal: Arc<dyn NominalModel>,
    m0: Mat6,
    rules: RuleBase<2>,
    w0: [[f64; MAX_RULES]; 6],
    w: [[f64; MAX_RULES]; 6],
    s_prev: [f64; 6],
    s_dot: [f64; 6],
    started: bool,
    last: AnfsmcDiagnostics,
}

impl AnfsmcController {
    /// A controller with parameters `params` (checked), settings (checked) and the nominal
    /// model used in the equivalent control (M₀, C₀ν + D₀ν + g₀): any [`NominalModel`]
    /// (`auv_dynamics::Remus` for the REMUS 100), cloned.
    pub fn new<N: NominalModel + Clone + 'static>(
        params: AnfsmcParams,
        settings: AnfsmcSettings,
        nominal: &N,
    ) -> Result<Self, BaselineError> {
        AnfsmcParams::from_vector(&params.to_vector())?;
        settings.validate()?;
        let centres = [-1.0, -0.5, 0.0, 0.5, 1.0];
        // Unit rule table: consequent = the rule's s-centre (a conventional FSMC table).
        let rules = gaussian_grid(
            ["s_over_phi_s", "sdot_over_phi_sdot"],
            settings.sigma_mf,
            settings.input_clip,
            |[i, _]| centres[i],
        )?;
        let w0 = std::array::from_fn(|j| {
            let k0 = params.dof[j].k0;
            let mut w = [0.0; MAX_RULES];
            for (r, c) in rules.consequents()[..rules.len()].iter().enumerate() {
                w[r] = (k0 * c).clamp(-settings.w_max, settings.w_max);
            }
            w
        });
        Ok(Self {
            params,
            settings,
            nominal: Arc::new(nominal.clone()),
            m0: *nominal.mass_matrix(),
            rules,
            w0,
            w: w0,
            s_prev: [0.0; 6],
            s_dot: [0.0; 6],
            started: false,
            last: AnfsmcDiagnostics::default(),
        })
    }

    /// The parameters.
    pub fn params(&self) -> &AnfsmcParams {
        &self.params
    }

    /// The settings.
    pub fn settings(&self) -> &AnfsmcSettings {
        &self.settings
    }

    /// What the last step computed.
    pub fn diagnostics(&self) -> &AnfsmcDiagnostics {
        &self.last
    }

    /// The consequents w_j of DOF `j` (the first 25 entries are used).
    pub fn consequents(&self, j: usize) -> &[f64; MAX_RULES] {
        &self.w[j]
    }
}

impl Controller for AnfsmcController {
    fn name(&self) -> &str {
        "anfsmc"
    }

    fn period(&self) -> f64 {
        self.settings.period
    }

    fn reset(&mut self) {
        self.w = self.w0;
        self.s_prev = [0.0; 6];
        self.s_dot = [0.0; 6];
        self.started = false;
        self.last = AnfsmcDiagnostics::default();
    }

    #[allow(clippy::needless_range_loop)]
    fn control(&mut self, t: f64, m: &Measurement, reference: &dyn Reference) -> ControlOutput {
        let st = &self.settings;
        let dt = st.period;
        // 1.–3. Kinematics, errors, s = ė + λe, and the filtered difference ṡ.
        let lambda = std::array::from_fn(|j| self.params.dof[j].lambda);
        let att = Attitude::new_fast(m.eta[3], m.eta[4], m.eta[5]);
        let frame = SlidingFrame::new(att, m, reference.at(t), lambda);
        let s = *frame.s();
        if self.started {
            let alpha = dt / (st.sdot_filter_tau + dt);
            for j in 0..6 {
                let raw = (s[j] - self.s_prev[j]) / dt;
                let next = self.s_dot[j] + alpha * (raw - self.s_dot[j]);
                // A non-finite measurement must not poison the filter for ever.
                self.s_dot[j] = if next.is_finite() { next } else { 0.0 };
            }
        }
        self.started = true;
        self.s_prev = s;
        // 4. Neuro-fuzzy hitting control u_nf = wᵀξ (inputs clipped to the declared range
        //    by the partitions themselves).
        let mut xi = [[0.0; MAX_RULES]; 6];
        let mut u_nf = [0.0; 6];
        let mut a = frame.reaching_acceleration();
        for j in 0..6 {
            let d = self.params.dof[j];
            let f = self
                .rules
                .firing([s[j] / d.phi_s, self.s_dot[j] / d.phi_sdot]);
            u_nf[j] = f.weighted(&self.w[j]);
            xi[j] = f.xi;
            a[j] += u_nf[j];
        }
        // 5. Equivalent control from the nominal model plus hitting term:
        //    τ = M₀J⁻¹(η̈_d + Λė − J̇ν + u_nf) − (−C₀ν − D₀ν − g₀).
        a -= frame.j_dot_nu();
        let gb = frame.attitude().gravity_body();
        let tau_raw = frame.demand(&self.m0, &a) - self.nominal.free_forces(&m.nu, &gb);
        // 6. Direction-preserving saturation (a non-finite demand becomes zero, flagged).
        let (tau, rho, saturated) = saturate_demand(&tau_raw, &st.tau_max);
        // 7. Conditional integration: the consequents adapt only on unsaturated steps.
        if !saturated {
            let n = self.rules.len();
            for j in 0..6 {
                let g = self.params.dof[j].gamma;
                let (w, w0) = (&mut self.w[j], &self.w0[j]);
                for rr in 0..n {
                    let next = w[rr] + dt * g * (s[j] * xi[j][rr] - st.sigma * (w[rr] - w0[rr]));
                    w[rr] = next.clamp(-st.w_max, st.w_max);
                }
            }
        }
        self.last = AnfsmcDiagnostics {
            s,
            s_dot: self.s_dot,
            u_nf,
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
    use auv_core::ParamToml;
    use auv_dynamics::Remus;

    #[test]
    fn names_bounds_and_defaults() {
        let names = AnfsmcParams::names();
        assert_eq!(names.len(), 30);
        assert_eq!(
            &names[..5],
            &["lambda_x", "k0_x", "phi_s_x", "phi_sdot_x", "gamma_x"]
        );
        assert_eq!(names[29], "gamma_psi");
        assert_eq!(AnfsmcParams::bounds().len(), 30);
        let p = AnfsmcParams::default();
        assert_eq!(AnfsmcParams::from_vector(&p.to_vector()).unwrap(), p);
        let text = toml::to_string(&p.to_table()).unwrap();
        assert_eq!(AnfsmcParams::from_toml_str(&text).unwrap(), p);
    }

    #[test]
    fn parameter_and_setting_errors_name_the_field() {
        let mut v = AnfsmcParams::default().to_vector();
        v[8] = 0.0; // phi_sdot_y
        let e = AnfsmcParams::from_vector(&v).unwrap_err().to_string();
        assert!(
            e.contains("phi_sdot_y") && e.contains("0.01") && e.contains("20"),
            "{e}"
        );
        let e = AnfsmcParams::from_toml_str("k_x = 1")
            .unwrap_err()
            .to_string();
        assert!(e.contains("`k_x`") && e.contains("k0_x"), "{e}");
        let m = Remus::prestero();
        let ok = AnfsmcSettings::new(0.01, Tau::repeat(100.0));
        let p = AnfsmcParams::default();
        assert!(AnfsmcController::new(p, ok.clone(), &m).is_ok());
        for (s, field) in [
            (
                AnfsmcSettings {
                    w_max: -1.0,
                    ..ok.clone()
                },
                "w_max",
            ),
            (
                AnfsmcSettings {
                    input_clip: f64::NAN,
                    ..ok.clone()
                },
                "input_clip",
            ),
            (
                AnfsmcSettings {
                    period: f64::INFINITY,
                    ..ok.clone()
                },
                "period",
            ),
            // ±4 is far beyond the outer centres ±1: the Gaussians do not cover it.
            (
                AnfsmcSettings {
                    input_clip: 4.0,
                    ..ok.clone()
                },
                "range",
            ),
        ] {
            let e = AnfsmcController::new(p, s, &m).unwrap_err().to_string();
            assert!(e.contains(field), "{field}: {e}");
        }
    }

    #[test]
    fn initial_table_is_a_fuzzy_smc_law() {
        let m = Remus::prestero();
        let p = AnfsmcParams::default();
        let c = AnfsmcController::new(p, AnfsmcSettings::new(0.01, Tau::repeat(1e4)), &m).unwrap();
        let w = c.consequents(0);
        // Row-major grid, s first: rules 0..5 have s-centre −1, rules 20..25 have +1.
        assert_eq!(w[0], -p.dof[0].k0);
        assert_eq!(w[24], p.dof[0].k0);
        assert_eq!(w[12], 0.0);
    }
}
