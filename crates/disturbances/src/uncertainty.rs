//! Model uncertainty (the d_i of the paper's Section 2; `docs/disturbances.md#model-uncertainty`).
//!
//! (a) **Parametric plant perturbation**, drawn once per run and applied to the plant only
//! (controllers keep the nominal [`RemusParams`]): every added-mass coefficient and every
//! hydrodynamic damping / lift / added-mass cross-term coefficient is multiplied by
//! (1 + δ), δ ~ U[−p_h, p_h] (`hydro_percent`); m, I_xx, I_yy, I_zz and z_g by (1 + δ),
//! δ ~ U[−p_r, p_r] (`rigid_percent`); with `corners` δ = ±p (random sign) instead. Factors
//! are in (0, 2) (percentages are < 100), so no coefficient changes sign. The symmetric
//! added-mass pairs (Y_ṙ, N_v̇) and (Z_q̇, M_ẇ) share one factor so M_A stays symmetric. Not
//! perturbed: the fin-lift control coefficients (Y_uuδr, Z_uuδs, M_uuδs, N_uuδr: actuator
//! effectiveness, not plant hydrodynamics), the weight W and buoyancy B (a ±5 % weight
//! error would be a ±15 N net buoyancy, dominating every other load), geometry and ρ, g.
//!
//! (b) **Lumped bounded acceleration** added to ν̇ (the paper's U̇_s = M_s⁻¹ K_s + d_i):
//!
//! ```text
//! d_i(t) = d_max,i · clip(0.5 sin(Ω_i t + φ_i) + 0.5 n_i(t), −1, 1)
//! ṅ_i = −n_i/τ_n + √(2/τ_n) ξ_i          (unit-variance Ornstein–Uhlenbeck)
//! ```
//!
//! Ω_i ~ U[Ω_min, Ω_max], φ_i ~ U[0, 2π) per seed; n_i is realised exactly on a grid and
//! interpolated linearly ([`crate::path`]), so d_i is bounded by d_max,i and band-limited
//! (first-order roll-off above 1/(2π τ_n) Hz, plus one tone per axis).

// Lane-wise index loops are deliberate: they are what the vectoriser packs.
#![allow(clippy::needless_range_loop)]

use crate::DisturbanceError;
use crate::error::check;
use crate::path::{GaussMarkovStep, SampledPath, grid_len};
use auv_core::{Disturbance, Environment, Nu, VehicleSnapshot};
use auv_dynamics::RemusParams;
use auvlab_fastmath::{SIN_LANES_ARG_MAX, sin_lanes, sin_std_lanes};
use rand::{Rng, RngExt};
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Parameters of the uncertainty model (validated by [`UncertaintySpec::validate`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySpec {
    /// Whether any uncertainty acts (parametric and lumped).
    pub enabled: bool,
    /// ± percentage on added-mass and damping/lift coefficients (in [0, 100)).
    pub hydro_percent: f64,
    /// ± percentage on m, I_xx, I_yy, I_zz, z_g (in [0, 100)).
    pub rigid_percent: f64,
    /// Draw δ = ±p (worst-case corners) instead of δ ~ U[−p, p].
    pub corners: bool,
    /// Bound d_max of the lumped acceleration per axis [u̇, v̇, ẇ (m/s²), ṗ, q̇, ṙ (rad/s²)],
    /// each ≥ 0; all zero switches the lumped term off.
    pub lumped_max: [f64; 6],
    /// Lowest tone frequency Ω_min (rad/s, ≥ 0).
    pub lumped_omega_min: f64,
    /// Highest tone frequency Ω_max (rad/s, ≥ Ω_min).
    pub lumped_omega_max: f64,
    /// Correlation time τ_n of the Ornstein–Uhlenbeck part (s, > 0).
    pub lumped_tau: f64,
    /// Grid step of the realised noise (s, > 0).
    pub grid_step: f64,
}

/// Coefficients perturbed by `hydro_percent`, grouped: each group shares one factor.
const HYDRO_GROUPS: &[&[&str]] = &[
    &["xudot"],
    &["yvdot"],
    &["zwdot"],
    &["kpdot"],
    &["mqdot"],
    &["nrdot"],
    &["yrdot", "nvdot"],
    &["zqdot", "mwdot"],
    &["xuu"],
    &["xwq"],
    &["xqq"],
    &["xvr"],
    &["xrr"],
    &["yvv"],
    &["yrr"],
    &["yuv"],
    &["yur"],
    &["ywp"],
    &["ypq"],
    &["zww"],
    &["zqq"],
    &["zuw"],
    &["zuq"],
    &["zvp"],
    &["zrp"],
    &["kpp"],
    &["mww"],
    &["mqq"],
    &["muw"],
    &["muq"],
    &["mvp"],
    &["mrp"],
    &["nvv"],
    &["nrr"],
    &["nuv"],
    &["nur"],
    &["nwp"],
    &["npq"],
];

/// Coefficients perturbed by `rigid_percent`, one factor each.
const RIGID: &[&str] = &["mass", "ixx", "iyy", "izz", "zg"];

fn field_mut<'a>(p: &'a mut RemusParams, name: &str) -> &'a mut f64 {
    match name {
        "xudot" => &mut p.xudot,
        "yvdot" => &mut p.yvdot,
        "zwdot" => &mut p.zwdot,
        "kpdot" => &mut p.kpdot,
        "mqdot" => &mut p.mqdot,
        "nrdot" => &mut p.nrdot,
        "yrdot" => &mut p.yrdot,
        "nvdot" => &mut p.nvdot,
        "zqdot" => &mut p.zqdot,
        "mwdot" => &mut p.mwdot,
        "xuu" => &mut p.xuu,
        "xwq" => &mut p.xwq,
        "xqq" => &mut p.xqq,
        "xvr" => &mut p.xvr,
        "xrr" => &mut p.xrr,
        "yvv" => &mut p.yvv,
        "yrr" => &mut p.yrr,
        "yuv" => &mut p.yuv,
        "yur" => &mut p.yur,
        "ywp" => &mut p.ywp,
        "ypq" => &mut p.ypq,
        "zww" => &mut p.zww,
        "zqq" => &mut p.zqq,
        "zuw" => &mut p.zuw,
        "zuq" => &mut p.zuq,
        "zvp" => &mut p.zvp,
        "zrp" => &mut p.zrp,
        "kpp" => &mut p.kpp,
        "mww" => &mut p.mww,
        "mqq" => &mut p.mqq,
        "muw" => &mut p.muw,
        "muq" => &mut p.muq,
        "mvp" => &mut p.mvp,
        "mrp" => &mut p.mrp,
        "nvv" => &mut p.nvv,
        "nrr" => &mut p.nrr,
        "nuv" => &mut p.nuv,
        "nur" => &mut p.nur,
        "nwp" => &mut p.nwp,
        "npq" => &mut p.npq,
        "mass" => &mut p.mass,
        "ixx" => &mut p.ixx,
        "iyy" => &mut p.iyy,
        "izz" => &mut p.izz,
        "zg" => &mut p.zg,
        other => unreachable!("unknown coefficient {other}"),
    }
}

/// Names of the coefficients the parametric uncertainty perturbs (hydrodynamic, then rigid).
pub fn perturbed_coefficients() -> impl Iterator<Item = &'static str> {
    HYDRO_GROUPS
        .iter()
        .flat_map(|g| g.iter().copied())
        .chain(RIGID.iter().copied())
}

impl UncertaintySpec {
    /// Checks every value; `prefix` is the TOML path of the table.
    pub fn validate(&self, prefix: &str) -> Result<(), DisturbanceError> {
        check::within_open(prefix, "hydro_percent", self.hydro_percent, 0.0, 100.0)?;
        check::within_open(prefix, "rigid_percent", self.rigid_percent, 0.0, 100.0)?;
        for (i, &d) in self.lumped_max.iter().enumerate() {
            check::non_negative(prefix, &format!("lumped_max[{i}]"), d)?;
        }
        check::non_negative(prefix, "lumped_omega_min", self.lumped_omega_min)?;
        check::non_negative(prefix, "lumped_omega_max", self.lumped_omega_max)?;
        check::ordered(
            prefix,
            "lumped_omega_min",
            self.lumped_omega_min,
            "lumped_omega_max",
            self.lumped_omega_max,
            false,
        )?;
        check::positive(prefix, "lumped_tau", self.lumped_tau)?;
        check::positive(prefix, "grid_step", self.grid_step)?;
        Ok(())
    }

    /// The perturbed plant: `nominal` with the factors drawn from `rng` (the parameters'
    /// own stream). With both percentages zero it is `nominal` unchanged.
    pub fn perturb<R: Rng>(&self, nominal: &RemusParams, rng: &mut R) -> RemusParams {
        let mut p = nominal.clone();
        let draw = |pct: f64, rng: &mut R| -> f64 {
            let a = pct / 100.0;
            if self.corners {
                if rng.random::<bool>() {
                    1.0 + a
                } else {
                    1.0 - a
                }
            } else {
                1.0 + a * (2.0 * rng.random::<f64>() - 1.0)
            }
        };
        if self.hydro_percent > 0.0 {
            for group in HYDRO_GROUPS {
                let f = draw(self.hydro_percent, rng);
                for name in *group {
                    *field_mut(&mut p, name) *= f;
                }
            }
        }
        if self.rigid_percent > 0.0 {
            for name in RIGID {
                let f = draw(self.rigid_percent, rng);
                *field_mut(&mut p, name) *= f;
            }
        }
        p
    }

    /// `true` when the lumped term is active (some d_max > 0).
    pub fn has_lumped(&self) -> bool {
        self.lumped_max.iter().any(|&d| d > 0.0)
    }

    /// Realises the lumped term up to `horizon` s from `rng` (its own stream).
    pub fn realise_lumped<R: Rng>(
        &self,
        horizon: f64,
        rng: &mut R,
    ) -> Result<LumpedUncertainty, DisturbanceError> {
        let n = grid_len(
            horizon,
            self.grid_step,
            "disturbances.uncertainty.grid_step",
        )?;
        let mut omega = [0.0; 6];
        let mut phase = [0.0; 6];
        for i in 0..6 {
            let u: f64 = rng.random();
            omega[i] = self.lumped_omega_min + (self.lumped_omega_max - self.lumped_omega_min) * u;
            phase[i] = rng.random::<f64>() * TAU;
        }
        // Unit-variance OU: μ = 1/τ_n, σ = √(2/τ_n); stationary start n_i(0) ~ N(0, 1).
        let gm = GaussMarkovStep::new(
            1.0 / self.lumped_tau,
            (2.0 / self.lumped_tau).sqrt(),
            self.grid_step,
        );
        let mut x = [0.0; 6];
        for v in &mut x {
            *v = StandardNormal.sample(rng);
        }
        let mut values = Vec::with_capacity(n);
        values.push(x);
        for _ in 1..n {
            for v in &mut x {
                let xi: f64 = StandardNormal.sample(rng);
                *v = gm.next(*v, 0.0, xi);
            }
            values.push(x);
        }
        Ok(LumpedUncertainty {
            dmax: self.lumped_max,
            max_omega: omega.iter().fold(0.0, |m: f64, w| m.max(w.abs())),
            omega,
            phase,
            noise: SampledPath::new(self.grid_step, values),
        })
    }
}

/// The realised lumped acceleration d_i(t) (a function of time only).
#[derive(Debug, Clone, PartialEq)]
pub struct LumpedUncertainty {
    dmax: [f64; 6],
    omega: [f64; 6],
    phase: [f64; 6],
    /// max_i Ω_i, for the per-call bound on the tone phases.
    max_omega: f64,
    noise: SampledPath<6>,
}

impl LumpedUncertainty {
    /// d(t) = [d_u, d_v, d_w, d_p, d_q, d_r] (m/s², rad/s²).
    #[inline(always)]
    pub fn acceleration(&self, t: f64) -> Nu {
        let n = self.noise.value(t);
        let mut arg = [0.0; 6];
        for i in 0..6 {
            arg[i] = self.omega[i] * t + self.phase[i];
        }
        // |Ω t + φ| ≤ Ω_max |t| + 2π (false for NaN t).
        let tone = if t.abs() * self.max_omega <= SIN_LANES_ARG_MAX - TAU {
            sin_lanes(arg)
        } else {
            sin_std_lanes(arg)
        };
        let mut d = [0.0; 6];
        for i in 0..6 {
            d[i] = self.dmax[i] * (0.5 * tone[i] + 0.5 * n[i]).clamp(-1.0, 1.0);
        }
        Nu::from_column_slice(&d)
    }

    /// Tone frequencies Ω_i (rad/s).
    pub fn tone_frequencies(&self) -> [f64; 6] {
        self.omega
    }

    /// The realised Ornstein–Uhlenbeck grid n_i(t_j).
    pub fn noise(&self) -> &SampledPath<6> {
        &self.noise
    }
}

impl Disturbance for LumpedUncertainty {
    #[inline(always)]
    fn environment(&self, t: f64, _vehicle: &VehicleSnapshot) -> Environment {
        Environment {
            acceleration: self.acceleration(t),
            ..Environment::CALM
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    /// d_i(t) with `f64::sin` and the grid read back by floor/fraction: the reference.
    fn reference(l: &LumpedUncertainty, t: f64) -> [f64; 6] {
        let v = l.noise.values();
        let s = (t * (1.0 / l.noise.step())).clamp(0.0, (v.len() - 1) as f64);
        let j = (s.floor() as usize).min(v.len() - 2);
        let f = s - j as f64;
        std::array::from_fn(|i| {
            let n = v[j][i] + (v[j + 1][i] - v[j][i]) * f;
            let tone = (l.omega[i] * t + l.phase[i]).sin();
            l.dmax[i] * (0.5 * tone + 0.5 * n).clamp(-1.0, 1.0)
        })
    }

    #[test]
    fn fast_lumped_matches_reference() {
        let spec = crate::DisturbanceSpec::preset(crate::Preset::Rough, 5).uncertainty;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let l = spec.realise_lumped(100.0, &mut rng).expect("valid");
        let mut times: Vec<f64> = (0..20_000).map(|_| rng.random_range(-1.0..101.0)).collect();
        times.extend([0.0, 100.0, 1e12, 1e15, -1e14]);
        for t in times {
            let (got, want) = (l.acceleration(t), reference(&l, t));
            for i in 0..6 {
                // Grid read back exactly; the sine within 1e-15 (and f64::sin itself past
                // the fast kernel's range), scaled by d_max/2.
                assert!(
                    (got[i] - want[i]).abs() <= 1e-15 * spec.lumped_max[i],
                    "axis {i}, t = {t}: {} vs {}",
                    got[i],
                    want[i]
                );
            }
        }
        assert!(l.acceleration(f64::NAN).iter().all(|d| d.is_nan()));
    }
}
