//! The settings of the two MPC controllers: one struct, TOML in and out, validated.

use crate::BaselineError;
use metaheuristics::{Qpso, Solver};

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

/// The kind of a setting in a parameter file.
#[derive(Clone, Copy)]
enum Kind {
    Int,
    Float,
    Bool,
}

/// Setting names in file order, with their kinds.
const KEYS: [(&str, Kind); 25] = [
    ("horizon", Kind::Int),
    ("control_horizon", Kind::Int),
    ("sample_time", Kind::Float),
    ("substeps", Kind::Int),
    ("particles", Kind::Int),
    ("iterations", Kind::Int),
    ("w_v", Kind::Float),
    ("w_u", Kind::Float),
    ("w_delta", Kind::Float),
    ("w_terminal", Kind::Float),
    ("e_scale_pos", Kind::Float),
    ("e_scale_att", Kind::Float),
    ("v_scale_lin", Kind::Float),
    ("v_scale_ang", Kind::Float),
    ("delta_scale", Kind::Float),
    ("offset_free", Kind::Bool),
    ("alpha_d", Kind::Float),
    ("warm_start", Kind::Bool),
    ("ct_seed", Kind::Bool),
    ("seed_omega", Kind::Float),
    ("perturb_fraction", Kind::Float),
    ("perturb_sigma", Kind::Float),
    ("beta_start", Kind::Float),
    ("beta_end", Kind::Float),
    ("sqp_iterations", Kind::Int),
];

/// Largest horizon, control horizon, substep count, swarm size or iteration count accepted
/// (a guard against typos that would make a control step take minutes).
pub const MAX_COUNT: usize = 10_000;

impl QpsoMpcParams {
    /// The smallest swarm accepted: two particles (QPSO's mean-best attractor needs more
    /// than one, and the warm start places two seeds), and never below the metaheuristics
    /// crate's minimum for QPSO.
    pub fn min_particles() -> usize {
        Qpso::default().min_population().max(2)
    }

    /// Every setting name, in file order.
    pub fn names() -> Vec<&'static str> {
        KEYS.iter().map(|(n, _)| *n).collect()
    }

    fn get(&self, name: &str) -> toml::Value {
        use toml::Value::{Boolean, Float, Integer};
        let int = |v: usize| Integer(v as i64);
        match name {
            "horizon" => int(self.horizon),
            "control_horizon" => int(self.control_horizon),
            "sample_time" => Float(self.sample_time),
            "substeps" => int(self.substeps),
            "particles" => int(self.particles),
            "iterations" => int(self.iterations),
            "w_v" => Float(self.w_v),
            "w_u" => Float(self.w_u),
            "w_delta" => Float(self.w_delta),
            "w_terminal" => Float(self.w_terminal),
            "e_scale_pos" => Float(self.e_scale_pos),
            "e_scale_att" => Float(self.e_scale_att),
            "v_scale_lin" => Float(self.v_scale_lin),
            "v_scale_ang" => Float(self.v_scale_ang),
            "delta_scale" => Float(self.delta_scale),
            "offset_free" => Boolean(self.offset_free),
            "alpha_d" => Float(self.alpha_d),
            "warm_start" => Boolean(self.warm_start),
            "ct_seed" => Boolean(self.ct_seed),
            "seed_omega" => Float(self.seed_omega),
            "perturb_fraction" => Float(self.perturb_fraction),
            "perturb_sigma" => Float(self.perturb_sigma),
            "beta_start" => Float(self.beta_start),
            "beta_end" => Float(self.beta_end),
            "sqp_iterations" => int(self.sqp_iterations),
            _ => unreachable!("every key of KEYS is handled"),
        }
    }

    fn set_float(&mut self, name: &str, v: f64) {
        let slot = match name {
            "sample_time" => &mut self.sample_time,
            "w_v" => &mut self.w_v,
            "w_u" => &mut self.w_u,
            "w_delta" => &mut self.w_delta,
            "w_terminal" => &mut self.w_terminal,
            "e_scale_pos" => &mut self.e_scale_pos,
            "e_scale_att" => &mut self.e_scale_att,
            "v_scale_lin" => &mut self.v_scale_lin,
            "v_scale_ang" => &mut self.v_scale_ang,
            "delta_scale" => &mut self.delta_scale,
            "alpha_d" => &mut self.alpha_d,
            "seed_omega" => &mut self.seed_omega,
            "perturb_fraction" => &mut self.perturb_fraction,
            "perturb_sigma" => &mut self.perturb_sigma,
            "beta_start" => &mut self.beta_start,
            "beta_end" => &mut self.beta_end,
            _ => unreachable!("float keys only"),
        };
        *slot = v;
    }

    fn set_int(&mut self, name: &str, v: usize) {
        let slot = match name {
            "horizon" => &mut self.horizon,
            "control_horizon" => &mut self.control_horizon,
            "substeps" => &mut self.substeps,
            "particles" => &mut self.particles,
            "iterations" => &mut self.iterations,
            "sqp_iterations" => &mut self.sqp_iterations,
            _ => unreachable!("integer keys only"),
        };
        *slot = v;
    }

    fn set_bool(&mut self, name: &str, v: bool) {
        let slot = match name {
            "offset_free" => &mut self.offset_free,
            "warm_start" => &mut self.warm_start,
            "ct_seed" => &mut self.ct_seed,
            _ => unreachable!("boolean keys only"),
        };
        *slot = v;
    }

    /// Reads a TOML parameter file (see [`QpsoMpcParams::from_table`]).
    pub fn from_toml_str(text: &str) -> Result<Self, BaselineError> {
        let table: toml::Table = toml::from_str(text)?;
        Self::from_table(&table)
    }

    /// Reads a parameter table: absent keys keep their defaults, the metadata keys of
    /// [`auv_core::PARAMS_FILE_METADATA_KEYS`] are ignored, an unknown key is an error that
    /// names it and lists the valid ones, a value of the wrong type is an error; the result
    /// is validated ([`QpsoMpcParams::validate`]).
    pub fn from_table(table: &toml::Table) -> Result<Self, BaselineError> {
        let mut p = Self::default();
        for (key, value) in table {
            if auv_core::PARAMS_FILE_METADATA_KEYS.contains(&key.as_str()) {
                continue;
            }
            let Some(&(name, kind)) = KEYS.iter().find(|(n, _)| n == key) else {
                return Err(BaselineError::ParamsFile(format!(
                    "unknown parameter `{key}`; the qpso-mpc parameters are {}",
                    Self::names().join(", ")
                )));
            };
            let wrong = |want: &str| {
                BaselineError::ParamsFile(format!(
                    "parameter `{name}` must be {want}, got {}",
                    value.type_str()
                ))
            };
            match (kind, value) {
                (Kind::Float, toml::Value::Float(f)) => p.set_float(name, *f),
                (Kind::Float, toml::Value::Integer(n)) => p.set_float(name, *n as f64),
                (Kind::Float, _) => return Err(wrong("a number")),
                (Kind::Int, toml::Value::Integer(n)) => {
                    if *n < 0 {
                        return Err(BaselineError::invalid(
                            name,
                            *n as f64,
                            "must be a non-negative integer",
                        ));
                    }
                    p.set_int(name, (*n as u64).min(usize::MAX as u64) as usize)
                }
                (Kind::Int, _) => return Err(wrong("an integer")),
                (Kind::Bool, toml::Value::Boolean(b)) => p.set_bool(name, *b),
                (Kind::Bool, _) => return Err(wrong("a boolean")),
            }
        }
        p.validate()?;
        Ok(p)
    }

    /// Every setting as a TOML table (file order; integers, floats and booleans).
    pub fn to_table(&self) -> toml::Table {
        KEYS.iter()
            .map(|(n, _)| (n.to_string(), self.get(n)))
            .collect()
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_round_trips_and_defaults_validate() {
        let p = QpsoMpcParams::default();
        p.validate().unwrap();
        let t = p.to_table();
        assert_eq!(t.len(), KEYS.len());
        assert_eq!(QpsoMpcParams::from_table(&t).unwrap(), p);
        let text = toml::to_string(&t).unwrap();
        assert_eq!(QpsoMpcParams::from_toml_str(&text).unwrap(), p);
        let q =
            QpsoMpcParams::from_toml_str("horizon = 12\nw_u = 1\ncost = 3.0\noffset_free = false")
                .unwrap();
        assert_eq!((q.horizon, q.w_u, q.offset_free), (12, 1.0, false));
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
        assert!(e.contains("horizon"), "{e}");
    }
}
