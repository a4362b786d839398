//! The settings of the two MPC controllers: one struct, validated, with the vector, table
//! and TOML forms of [`auv_core::ParamVector`] (counts and flags as [`ParamKind`]s).

use crate::BaselineError;
use auv_core::{ParamBound, ParamKind, ParamVector};
use metaheuristics::{Qpso, Solver};
use std::borrow::Cow;

/// Every setting of [`crate::mpc::QpsoMpc`] (and of [`crate::mpc::LinearMpc`], which solves
/// the same horizon problem by SQP/QP and ignores the QPSO-only keys).
///
/// Symbols (`docs/baselines.md#1-qpso-mpc-what-it-is`): `horizon` = N_p, `control_horizon` = N_c,
/// `sample_time` = T_s, `particles` = P, `iterations` = K. The cost over the horizon is
///
/// ```text
/// J(z) = Σ_{k=1}^{N_p} ω_k [ ‖(η̂_k − η_d,k) ⊘ e_S‖² + w_v ‖(J(η̂_k)ν̂_k − η̇_d,k) ⊘ v_S‖² ]
///      + w_u Σ_{b<N_c} ‖τ_b ⊘ τ_max‖² + w_Δ Σ_{b<N_c} ‖(τ_b − τ_{b−1}) ⊘ (δ_S τ_max)‖²
/// ```
///
/// with ω_k = 1 for k < N_p and ω_{N_p} = `w_terminal`, e_S = (`e_scale_pos` ×3,
/// `e_scale_att` ×3), v_S = (`v_scale_lin` ×3, `v_scale_ang` ×3), δ_S = `delta_scale`.
/// Defaults, and why: `docs/baselines.md#3-defaults-and-the-choices-behind-them`.
#[derive(Debug, Clone, PartialEq)]
pub struct QpsoMpcParams {
    /// Prediction horizon N_p (control intervals of `sample_time`), ≥ 1.
    pub horizon: usize,
    /// Control horizon N_c (free input blocks; move blocking τ_k = τ_{N_c−1} for k ≥ N_c),
    /// 1 ≤ N_c ≤ N_p. The decision vector has 6·N_c components.
    pub control_horizon: usize,
    /// Control sample time T_s (s): the MPC re-plans every T_s and holds its input between
    /// instants. It must be an integer multiple of the closed-loop step.
    pub sample_time: f64,
    /// RK4 substeps per T_s in the prediction (h = T_s / substeps), ≥ 1.
    pub substeps: usize,
    /// QPSO particles P.
    pub particles: usize,
    /// QPSO iterations K (the initial swarm is iteration 0: (K + 1)·P rollouts per instant).
    pub iterations: usize,
    /// Weight w_v of the earth-frame velocity error.
    pub w_v: f64,
    /// Weight w_u of the input magnitude (normalised by τ_max).
    pub w_u: f64,
    /// Weight w_Δ of the input increments (normalised by δ_S τ_max).
    pub w_delta: f64,
    /// Multiplier ω_{N_p} of the last stage's tracking terms (1: no terminal weight).
    pub w_terminal: f64,
    /// Position-error scale e_S (m).
    pub e_scale_pos: f64,
    /// Attitude-error scale e_S (rad).
    pub e_scale_att: f64,
    /// Linear-velocity-error scale v_S (m/s).
    pub v_scale_lin: f64,
    /// Angular-rate-error scale v_S (rad/s).
    pub v_scale_ang: f64,
    /// Increment scale δ_S, as a fraction of τ_max.
    pub delta_scale: f64,
    /// Feedback correction (offset-free MPC): a constant body-acceleration estimate d̂ added
    /// to ν̇ in the prediction, d̂ ← d̂ + α_d (ν_k − ν̂_{k|k−1}) / T_s.
    pub offset_free: bool,
    /// Gain α_d of the correction, in [0, 1].
    pub alpha_d: f64,
    /// Seed the swarm with the previous optimum shifted by one block.
    pub warm_start: bool,
    /// Seed the swarm with the computed-torque plan (nominal model, feedback along the
    /// prediction).
    pub ct_seed: bool,
    /// Bandwidth ω (rad/s) of the computed-torque seed: K_p = ω², K_d = 2ω.
    pub seed_omega: f64,
    /// Fraction of the non-seed particles drawn as Gaussian perturbations of the seeds (the
    /// rest uniform in the box), in [0, 1].
    pub perturb_fraction: f64,
    /// Standard deviation of those perturbations, as a fraction of τ_max (the half-range).
    pub perturb_sigma: f64,
    /// QPSO contraction–expansion coefficient at the first iteration.
    pub beta_start: f64,
    /// QPSO contraction–expansion coefficient at the last iteration.
    pub beta_end: f64,
    /// Linearisations (SQP iterations) of the linear MPC; ignored by QPSO-MPC.
    pub sqp_iterations: usize,
}

impl Default for QpsoMpcParams {
    fn default() -> Self {
        Self {
            horizon: 10,
            control_horizon: 3,
            sample_time: 0.1,
            substeps: 4,
            particles: 30,
            iterations: 30,
            w_v: 0.05,
            w_u: 1e-3,
            w_delta: 1e-2,
            w_terminal: 1.0,
            e_scale_pos: 0.1,
            e_scale_att: 0.05,
            v_scale_lin: 0.5,
            v_scale_ang: 0.25,
            delta_scale: 0.2,
            offset_free: true,
            alpha_d: 0.3,
            warm_start: true,
            ct_seed: true,
            seed_omega: 4.0,
            perturb_fraction: 0.75,
            perturb_sigma: 0.05,
            beta_start: 1.0,
            beta_end: 0.5,
            sqp_iterations: 2,
        }
    }
}

/// Setting names in file (vector) order, with their kinds.
const KEYS: [(&str, ParamKind); 25] = [
    ("horizon", ParamKind::Count),
    ("control_horizon", ParamKind::Count),
    ("sample_time", ParamKind::Real),
    ("substeps", ParamKind::Count),
    ("particles", ParamKind::Count),
    ("iterations", ParamKind::Count),
    ("w_v", ParamKind::Real),
    ("w_u", ParamKind::Real),
    ("w_delta", ParamKind::Real),
    ("w_terminal", ParamKind::Real),
    ("e_scale_pos", ParamKind::Real),
    ("e_scale_att", ParamKind::Real),
    ("v_scale_lin", ParamKind::Real),
    ("v_scale_ang", ParamKind::Real),
    ("delta_scale", ParamKind::Real),
    ("offset_free", ParamKind::Flag),
    ("alpha_d", ParamKind::Real),
    ("warm_start", ParamKind::Flag),
    ("ct_seed", ParamKind::Flag),
    ("seed_omega", ParamKind::Real),
    ("perturb_fraction", ParamKind::Real),
    ("perturb_sigma", ParamKind::Real),
    ("beta_start", ParamKind::Real),
    ("beta_end", ParamKind::Real),
    ("sqp_iterations", ParamKind::Count),
];

/// Largest horizon, control horizon, substep count, swarm size or iteration count accepted
/// (a guard against typos that would make a control step take minutes).
pub const MAX_COUNT: usize = 10_000;

/// QPSO's upper limit on the contraction–expansion coefficient, e^γ ≈ 1.781 (γ Euler's
/// constant), as [`QpsoMpcParams::bound`] states it (validate computes it exactly).
const BETA_LIMIT: f64 = 1.781_072_417_990_198;

impl QpsoMpcParams {
    /// The smallest swarm accepted: two particles (QPSO's mean-best attractor needs more
    /// than one, and the warm start places two seeds), and never below the metaheuristics
    /// crate's minimum for QPSO.
    pub fn min_particles() -> usize {
        Qpso::default().min_population().max(2)
    }

    /// Checks every setting; the error names the setting and its allowed range.
    pub fn validate(&self) -> Result<(), BaselineError> {
        let bad = |field: &str, value: f64, rule: String| {
            Err(BaselineError::invalid(field.to_owned(), value, rule))
        };
        let counts = [
            ("horizon", self.horizon, 1),
            ("substeps", self.substeps, 1),
            ("particles", self.particles, Self::min_particles()),
            ("iterations", self.iterations, 1),
            ("sqp_iterations", self.sqp_iterations, 1),
        ];
        for (field, v, min) in counts {
            if v < min || v > MAX_COUNT {
                return bad(
                    field,
                    v as f64,
                    format!("must be an integer in [{min}, {MAX_COUNT}]"),
                );
            }
        }
        if self.control_horizon < 1 || self.control_horizon > self.horizon {
            return bad(
                "control_horizon",
                self.control_horizon as f64,
                format!("must be an integer in [1, horizon = {}]", self.horizon),
            );
        }
        if !(self.sample_time.is_finite() && self.sample_time > 0.0) {
            return bad(
                "sample_time",
                self.sample_time,
                "must be finite and > 0 (s)".into(),
            );
        }
        for (field, v) in [
            ("w_v", self.w_v),
            ("w_u", self.w_u),
            ("w_delta", self.w_delta),
            ("w_terminal", self.w_terminal),
            ("perturb_sigma", self.perturb_sigma),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(field, v, "must be finite and >= 0, i.e. in [0, inf)".into());
            }
        }
        for (field, v) in [
            ("e_scale_pos", self.e_scale_pos),
            ("e_scale_att", self.e_scale_att),
            ("v_scale_lin", self.v_scale_lin),
            ("v_scale_ang", self.v_scale_ang),
            ("delta_scale", self.delta_scale),
            ("seed_omega", self.seed_omega),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(field, v, "must be finite and > 0, i.e. in (0, inf)".into());
            }
        }
        for (field, v) in [
            ("alpha_d", self.alpha_d),
            ("perturb_fraction", self.perturb_fraction),
        ] {
            if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
                return bad(field, v, "must be in [0, 1]".into());
            }
        }
        let solver = Qpso {
            beta_start: self.beta_start,
            beta_end: self.beta_end,
        };
        if let Err(e) = solver.validate() {
            let (field, v) = if solver.beta_start.is_finite()
                && solver.beta_start > 0.0
                && solver.beta_start < 0.577_215_664_901_532_9_f64.exp()
            {
                ("beta_end", self.beta_end)
            } else {
                ("beta_start", self.beta_start)
            };
            return bad(field, v, format!("must be in (0, 1.781): {e}"));
        }
        Ok(())
    }

    /// The QPSO solver these settings configure.
    pub fn qpso(&self) -> Qpso {
        Qpso {
            beta_start: self.beta_start,
            beta_end: self.beta_end,
        }
    }

    /// Rollouts of the nominal model per control instant: (K + 1)·P.
    pub fn rollouts_per_instant(&self) -> usize {
        (self.iterations + 1) * self.particles
    }
}

impl ParamVector for QpsoMpcParams {
    type Error = BaselineError;
    const CONTROLLER: &'static str = "qpso-mpc";
    const LEN: usize = KEYS.len();

    fn name(i: usize) -> Cow<'static, str> {
        KEYS[i].0.into()
    }

    fn kind(i: usize) -> ParamKind {
        KEYS[i].1
    }

    /// The box of each setting: counts in [1, [`MAX_COUNT`]] (particles from
    /// [`QpsoMpcParams::min_particles`]), weights in [0, ∞), scales, T_s and ω in (0, ∞),
    /// fractions in [0, 1], β in (0, e^γ), flags in {0, 1}. The rules across settings
    /// (N_c ≤ N_p) and the open ends are [`QpsoMpcParams::validate`]'s.
    fn bound(i: usize) -> ParamBound {
        match KEYS[i] {
            ("particles", _) => ParamBound::linear(Self::min_particles() as f64, MAX_COUNT as f64),
            (_, ParamKind::Count) => ParamBound::linear(1.0, MAX_COUNT as f64),
            (_, ParamKind::Flag) => ParamBound::linear(0.0, 1.0),
            ("alpha_d" | "perturb_fraction", _) => ParamBound::linear(0.0, 1.0),
            ("beta_start" | "beta_end", _) => ParamBound::linear(0.0, BETA_LIMIT),
            _ => ParamBound::linear(0.0, f64::INFINITY),
        }
    }

    /// The defaults ([`QpsoMpcParams::default`]: the MPC is hand-set, not tuned).
    fn hand_set() -> Self {
        Self::default()
    }

    fn to_vector(&self) -> Vec<f64> {
        let c = |n: usize| n as f64;
        let f = |b: bool| f64::from(u8::from(b));
        vec![
            c(self.horizon),
            c(self.control_horizon),
            self.sample_time,
            c(self.substeps),
            c(self.particles),
            c(self.iterations),
            self.w_v,
            self.w_u,
            self.w_delta,
            self.w_terminal,
            self.e_scale_pos,
            self.e_scale_att,
            self.v_scale_lin,
            self.v_scale_ang,
            self.delta_scale,
            f(self.offset_free),
            self.alpha_d,
            f(self.warm_start),
            f(self.ct_seed),
            self.seed_omega,
            self.perturb_fraction,
            self.perturb_sigma,
            self.beta_start,
            self.beta_end,
            c(self.sqp_iterations),
        ]
    }

    fn from_vector_unchecked(v: &[f64]) -> Self {
        let c = |x: f64| x as usize;
        let f = |x: f64| x != 0.0;
        Self {
            horizon: c(v[0]),
            control_horizon: c(v[1]),
            sample_time: v[2],
            substeps: c(v[3]),
            particles: c(v[4]),
            iterations: c(v[5]),
            w_v: v[6],
            w_u: v[7],
            w_delta: v[8],
            w_terminal: v[9],
            e_scale_pos: v[10],
            e_scale_att: v[11],
            v_scale_lin: v[12],
            v_scale_ang: v[13],
            delta_scale: v[14],
            offset_free: f(v[15]),
            alpha_d: v[16],
            warm_start: f(v[17]),
            ct_seed: f(v[18]),
            seed_omega: v[19],
            perturb_fraction: v[20],
            perturb_sigma: v[21],
            beta_start: v[22],
            beta_end: v[23],
            sqp_iterations: c(v[24]),
        }
    }

    /// [`QpsoMpcParams::validate`].
    fn validate(&self) -> Result<(), BaselineError> {
        QpsoMpcParams::validate(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use auv_core::ParamToml;

    #[test]
    fn table_round_trips_and_defaults_validate() {
        let p = QpsoMpcParams::default();
        p.validate().unwrap();
        let t = p.to_table();
        assert_eq!(t.len(), KEYS.len());
        assert_eq!(t["horizon"], toml::Value::Integer(10));
        assert_eq!(t["offset_free"], toml::Value::Boolean(true));
        assert_eq!(QpsoMpcParams::from_table(&t).unwrap(), p);
        let text = toml::to_string(&t).unwrap();
        assert_eq!(QpsoMpcParams::from_toml_str(&text).unwrap(), p);
        assert_eq!(QpsoMpcParams::from_vector(&p.to_vector()).unwrap(), p);
        let q = QpsoMpcParams::from_toml_str("horizon = 12\nw_u = 1\noffset_free = false").unwrap();
        assert_eq!((q.horizon, q.w_u, q.offset_free), (12, 1.0, false));
        for (i, x) in p.to_vector().into_iter().enumerate() {
            assert!(QpsoMpcParams::bound(i).contains(x), "{}", KEYS[i].0);
        }
    }

    #[test]
    fn bad_files_name_the_key() {
        let e = QpsoMpcParams::from_toml_str("horizn = 3")
            .unwrap_err()
            .to_string();
        assert!(e.contains("horizn") && e.contains("control_horizon"), "{e}");
        let e = QpsoMpcParams::from_toml_str("horizon = 2.5")
            .unwrap_err()
            .to_string();
        assert!(e.contains("horizon") && e.contains("integer"), "{e}");
        let e = QpsoMpcParams::from_toml_str("offset_free = 1")
            .unwrap_err()
            .to_string();
        assert!(e.contains("offset_free") && e.contains("boolean"), "{e}");
        let e = QpsoMpcParams::from_toml_str("w_v = \"a\"")
            .unwrap_err()
            .to_string();
        assert!(e.contains("w_v") && e.contains("number"), "{e}");
        let e = QpsoMpcParams::from_toml_str("horizon = -1")
            .unwrap_err()
            .to_string();
        assert!(e.contains("horizon") && e.contains("non-negative"), "{e}");
        let e = QpsoMpcParams::from_toml_str("control_horizon = 11")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("control_horizon") && e.contains("horizon = 10"),
            "{e}"
        );
        let mut v = QpsoMpcParams::default().to_vector();
        v[4] = 2.5;
        let e = QpsoMpcParams::from_vector(&v).unwrap_err().to_string();
        assert!(e.contains("particles") && e.contains("integer"), "{e}");
    }
}
