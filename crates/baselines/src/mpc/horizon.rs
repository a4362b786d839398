//! The finite-horizon problem solved at one control instant: the prediction model (nominal
//! REMUS, quaternion form, RK4), the cost of `docs/baselines.md#1-qpso-mpc-what-it-is`, and the
//! seeds.
//!
//! A rollout allocates nothing: the state is a `Vec13`, the inputs are read from the
//! decision slice, every intermediate is a nalgebra static type on the stack.

use super::QpsoMpcParams;
use crate::BaselineError;
use auv_core::{
    ControlInput, Environment, Eta, Measurement, Nu, Reference, ReferencePoint, Tau,
    VehicleDynamics, saturate_direction, tracking_error, wrap_angle,
};
use auv_dynamics::earth::lumped_g;
use auv_dynamics::forms::Vec13;
use auv_dynamics::kinematics::{
    euler_from_rotation, j_inverse, j_matrix, rotation_from_quaternion,
};
use auv_dynamics::{QuaternionForm, Remus, VehicleState};
use metaheuristics::{Bounds, Problem};
use nalgebra::{SVector, Vector4};

/// The cost given to a candidate whose rollout is not finite
/// (`docs/baselines.md#1-qpso-mpc-what-it-is`).
pub const NONFINITE_COST: f64 = 1e12;

/// Tracking residuals of one prediction stage: 6 scaled pose errors, 6 scaled rate errors.
pub type StageResidual = SVector<f64, 12>;

/// The horizon problem at one control instant, built from a measurement.
///
/// Decision vector z = [τ₀; …; τ_{N_c−1}] ∈ ℝ^{6N_c} (absolute body forces, box
/// |τ_b| ≤ τ_max); it implements [`metaheuristics::Problem`] with that box, so QPSO (or any
/// optimiser of the crate) can minimise [`HorizonProblem::cost`].
#[derive(Debug, Clone)]
pub struct HorizonProblem<'a> {
    model: &'a Remus,
    bounds: Bounds,
    np: usize,
    nc: usize,
    h: f64,
    substeps: usize,
    /// 1/e_S per pose component.
    inv_e: Eta,
    /// √w_v / v_S per rate component.
    inv_v: Eta,
    /// √ω_{N_p}.
    terminal: f64,
    /// w_u / τ_max².
    w_u: Tau,
    /// w_Δ / (δ_S τ_max)².
    w_d: Tau,
    x0: Vec13,
    eta0: Eta,
    nu0: Nu,
    env: Environment,
    tau_prev: Tau,
    tau_max: Tau,
    /// The reference at t + k·T_s, k = 0..=N_p.
    refs: Vec<ReferencePoint>,
}

impl<'a> HorizonProblem<'a> {
    /// The problem at time `t` for the measured state: prediction on `model` (the nominal
    /// vehicle) with the body-acceleration correction `d_hat` added to ν̇, input box
    /// |τ| ≤ `tau_max` (each finite and > 0), previous applied input `tau_prev` (for the
    /// first increment term).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        params: &QpsoMpcParams,
        model: &'a Remus,
        tau_max: &Tau,
        t: f64,
        measured: &Measurement,
        reference: &dyn Reference,
        d_hat: &Nu,
        tau_prev: &Tau,
    ) -> Result<Self, BaselineError> {
        params.validate()?;
        check_tau_max(tau_max)?;
        let (np, nc) = (params.horizon, params.control_horizon);
        let lower: Vec<f64> = (0..6 * nc).map(|i| -tau_max[i % 6]).collect();
        let upper: Vec<f64> = (0..6 * nc).map(|i| tau_max[i % 6]).collect();
        let bounds = Bounds::new(lower, upper)?;
        let ts = params.sample_time;
        let refs = (0..=np).map(|k| reference.at(t + k as f64 * ts)).collect();
        let sv = params.w_v.sqrt();
        let (ep, ea) = (params.e_scale_pos, params.e_scale_att);
        let (vl, va) = (params.v_scale_lin, params.v_scale_ang);
        let x0 = VehicleState::new(measured.eta, measured.nu).to_quaternion_vector();
        Ok(Self {
            model,
            bounds,
            np,
            nc,
            h: ts / params.substeps as f64,
            substeps: params.substeps,
            inv_e: Eta::new(1.0 / ep, 1.0 / ep, 1.0 / ep, 1.0 / ea, 1.0 / ea, 1.0 / ea),
            inv_v: Eta::new(sv / vl, sv / vl, sv / vl, sv / va, sv / va, sv / va),
            terminal: params.w_terminal.sqrt(),
            w_u: tau_max.map(|m| params.w_u / (m * m)),
            w_d: tau_max.map(|m| {
                let s = params.delta_scale * m;
                params.w_delta / (s * s)
            }),
            x0,
            eta0: measured.eta,
            nu0: measured.nu,
            env: Environment {
                acceleration: *d_hat,
                ..Environment::CALM
            },
            tau_prev: *tau_prev,
            tau_max: *tau_max,
            refs,
        })
    }

    /// N_p.
    pub fn horizon(&self) -> usize {
        self.np
    }

    /// N_c.
    pub fn control_horizon(&self) -> usize {
        self.nc
    }

    /// Dimension 6·N_c of the decision vector.
    pub fn dim(&self) -> usize {
        6 * self.nc
    }

    /// The per-axis force limits of the box.
    pub fn tau_max(&self) -> &Tau {
        &self.tau_max
    }

    /// Block `b` of a decision vector.
    #[inline(always)]
    pub fn block(z: &[f64], b: usize) -> Tau {
        Tau::from_column_slice(&z[6 * b..6 * b + 6])
    }

    /// The nominal discrete map over one sample time: `substeps` RK4 steps of the
    /// quaternion form with τ held and d̂ added to ν̇, quaternion renormalised.
    #[inline]
    pub fn advance(&self, x: &Vec13, tau: &Tau) -> Vec13 {
        let form = QuaternionForm(self.model);
        let u = ControlInput::Generalized(*tau);
        let env = &self.env;
        let h = self.h;
        let mut x = *x;
        for _ in 0..self.substeps {
            let k1 = form.derivative_in(0.0, &x, &u, env);
            let k2 = form.derivative_in(0.0, &(x + k1 * (0.5 * h)), &u, env);
            let k3 = form.derivative_in(0.0, &(x + k2 * (0.5 * h)), &u, env);
            let k4 = form.derivative_in(0.0, &(x + k3 * h), &u, env);
            x += (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
            form.project_state(&mut x);
        }
        x
    }

    /// The state one sample time ahead of the measurement under input `tau`.
    pub fn predict_one(&self, tau: &Tau) -> Vec13 {
        self.advance(&self.x0, tau)
    }

    /// Scaled tracking residuals of the predicted state `x` at stage `k` (1..=N_p):
    /// [(η_d − η̂) ⊘ e_S (angles wrapped); √w_v (η̇_d − J(η̂)ν̂) ⊘ v_S], times √ω_{N_p} at the
    /// last stage. Its squared norm is the stage's tracking cost. J(η̂) is formed from the
    /// quaternion's rotation matrix (only the three angles take an `atan2`).
    #[inline]
    pub fn stage_residual(&self, x: &Vec13, k: usize) -> StageResidual {
        let q = Vector4::new(x[9], x[10], x[11], x[12]);
        let r = rotation_from_quaternion(&q);
        let sth = -r[(2, 0)];
        let (c_sp, c_cp) = (r[(2, 1)], r[(2, 2)]);
        let cth = (c_sp * c_sp + c_cp * c_cp).sqrt();
        let phi = c_sp.atan2(c_cp);
        let theta = sth.atan2(cth);
        let psi = r[(1, 0)].atan2(r[(0, 0)]);
        let (sphi, cphi) = (c_sp / cth, c_cp / cth);
        let (p, qq, rr) = (x[3], x[4], x[5]);
        let a = qq * sphi + rr * cphi;
        let rates = [p + a * sth / cth, qq * cphi - rr * sphi, a / cth];
        let lin = r * nalgebra::Vector3::new(x[0], x[1], x[2]);
        let rp = &self.refs[k];
        let scale = if k == self.np { self.terminal } else { 1.0 };
        let mut out = StageResidual::zeros();
        for i in 0..3 {
            out[i] = (rp.eta[i] - x[6 + i]) * self.inv_e[i] * scale;
            out[6 + i] = (rp.eta_dot[i] - lin[i]) * self.inv_v[i] * scale;
            out[9 + i] = (rp.eta_dot[3 + i] - rates[i]) * self.inv_v[3 + i] * scale;
        }
        out[3] = wrap_angle(rp.eta[3] - phi) * self.inv_e[3] * scale;
        out[4] = wrap_angle(rp.eta[4] - theta) * self.inv_e[4] * scale;
        out[5] = wrap_angle(rp.eta[5] - psi) * self.inv_e[5] * scale;
        out
    }

    /// The input terms of the cost: w_u Σ‖τ_b ⊘ τ_max‖² + w_Δ Σ‖(τ_b − τ_{b−1}) ⊘ δ_S τ_max‖²
    /// (τ_{−1} = the previous applied input). Exactly quadratic in z.
    #[inline]
    pub fn input_cost(&self, z: &[f64]) -> f64 {
        let mut j = 0.0;
        let mut prev = self.tau_prev;
        for b in 0..self.nc {
            let tau = Self::block(z, b);
            let d = tau - prev;
            j += self.w_u.dot(&tau.component_mul(&tau)) + self.w_d.dot(&d.component_mul(&d));
            prev = tau;
        }
        j
    }

    /// The cost J(z) of [`crate::mpc::QpsoMpcParams`] (tracking over N_p stages plus the input
    /// terms), by one nonlinear rollout; [`NONFINITE_COST`] when the rollout is not finite.
    pub fn cost_of(&self, z: &[f64]) -> f64 {
        let mut j = self.input_cost(z);
        let mut x = self.x0;
        for k in 1..=self.np {
            let tau = Self::block(z, (k - 1).min(self.nc - 1));
            x = self.advance(&x, &tau);
            j += self.stage_residual(&x, k).norm_squared();
            if !j.is_finite() {
                return NONFINITE_COST;
            }
        }
        if j.is_finite() { j } else { NONFINITE_COST }
    }

    /// The stacked tracking residuals (12·N_p, stage-major) of one rollout into `out`;
    /// `false` if any is non-finite. ‖out‖² + [`HorizonProblem::input_cost`] = J(z).
    pub fn residuals(&self, z: &[f64], out: &mut [f64]) -> bool {
        debug_assert_eq!(out.len(), 12 * self.np);
        let mut x = self.x0;
        for k in 1..=self.np {
            let tau = Self::block(z, (k - 1).min(self.nc - 1));
            x = self.advance(&x, &tau);
            let r = self.stage_residual(&x, k);
            out[12 * (k - 1)..12 * k].copy_from_slice(r.as_slice());
        }
        out.iter().all(|v| v.is_finite())
    }

    /// The previous optimum shifted by one block (the last block repeated), inside the box.
    pub fn shifted(&self, previous: &[f64]) -> Vec<f64> {
        let d = self.dim();
        let mut z = vec![0.0; d];
        let prev_nc = previous.len() / 6;
        if prev_nc == 0 {
            return z;
        }
        for b in 0..self.nc {
            let src = (b + 1).min(prev_nc - 1);
            z[6 * b..6 * b + 6].copy_from_slice(&previous[6 * src..6 * src + 6]);
        }
        self.bounds.clip(&mut z);
        z
    }

    /// The computed-torque plan: the nominal model (with d̂) driven over the control
    /// horizon by τ = M₀ J⁻¹(η̈_d + K_d ė + K_p e − G(η, ν) − J d̂), K_p = ω², K_d = 2ω,
    /// evaluated at each block's predicted start state and held over the block, saturated
    /// direction-preservingly at τ_max. Block 0 is exactly the computed-torque law at the
    /// measured state (the "PD correction" on the inverse dynamics of the plain seed,
    /// `docs/baselines.md#1-qpso-mpc-what-it-is`).
    pub fn computed_torque_plan(&self, omega: f64) -> Vec<f64> {
        let (kp, kd) = (omega * omega, 2.0 * omega);
        let mut z = vec![0.0; self.dim()];
        let mut x = self.x0;
        let (mut eta, mut nu) = (self.eta0, self.nu0);
        for b in 0..self.nc {
            if b > 0 {
                let q = Vector4::new(x[9], x[10], x[11], x[12]);
                let e = euler_from_rotation(&rotation_from_quaternion(&q));
                eta = Eta::new(x[6], x[7], x[8], e.x, e.y, e.z);
                nu = Nu::new(x[0], x[1], x[2], x[3], x[4], x[5]);
            }
            let rp = &self.refs[b];
            let err = tracking_error(&rp.eta, &eta);
            let err_dot = rp.eta_dot - j_matrix(&eta) * nu;
            let v = rp.eta_ddot + err_dot * kd + err * kp - lumped_g(self.model, &eta, &nu);
            let raw = self.model.mass_matrix() * (j_inverse(&eta) * v - self.env.acceleration);
            let tau = if raw.iter().all(|v| v.is_finite()) {
                saturate_direction(&raw, &self.tau_max).0
            } else {
                Tau::zeros()
            };
            z[6 * b..6 * b + 6].copy_from_slice(tau.as_slice());
            x = self.advance(&x, &tau);
        }
        self.bounds.clip(&mut z);
        z
    }

    /// Clips a decision vector into the box (NaN → 0).
    pub fn clip(&self, z: &mut [f64]) {
        self.bounds.clip(z);
    }
}

impl Problem for HorizonProblem<'_> {
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }
    fn cost(&self, x: &[f64]) -> f64 {
        self.cost_of(x)
    }
}

/// Checks the force limits: each finite and > 0 (the QPSO box needs finite bounds).
pub(crate) fn check_tau_max(tau_max: &Tau) -> Result<(), BaselineError> {
    auv_core::TauLimits::finite(*tau_max).map_err(|e| {
        BaselineError::invalid(
            e.field,
            e.value,
            format!("{} (the MPC's input box)", e.rule),
        )
    })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use auv_core::{Eta, Rk4};

    struct Still;
    impl Reference for Still {
        fn at(&self, _t: f64) -> ReferencePoint {
            ReferencePoint {
                eta: Eta::new(1.0, -0.5, 0.3, 0.2, -0.1, 0.4),
                eta_dot: Eta::zeros(),
                eta_ddot: Eta::zeros(),
            }
        }
        fn duration(&self) -> f64 {
            1.0
        }
        fn name(&self) -> &str {
            "still"
        }
    }

    fn problem(model: &Remus) -> HorizonProblem<'_> {
        let params = QpsoMpcParams {
            horizon: 6,
            control_horizon: 2,
            ..QpsoMpcParams::default()
        };
        let m = Measurement {
            eta: Eta::new(0.1, 0.2, -0.1, 0.05, 0.1, -0.2),
            nu: Nu::new(0.8, 0.1, -0.05, 0.2, -0.1, 0.05),
        };
        let tau_max = Tau::new(300.0, 8000.0, 1000.0, 10.0, 200.0, 200.0);
        HorizonProblem::new(
            &params,
            model,
            &tau_max,
            0.0,
            &m,
            &Still,
            &Nu::zeros(),
            &Tau::zeros(),
        )
        .unwrap()
    }

    #[test]
    fn the_discrete_map_is_rk4_on_the_quaternion_form() {
        let model = Remus::prestero();
        let p = problem(&model);
        let tau = Tau::new(20.0, -50.0, 10.0, 0.5, -3.0, 2.0);
        let rk4 = Rk4::new(p.h).unwrap();
        let form = QuaternionForm(&model);
        let u = ControlInput::Generalized(tau);
        let mut x = p.x0;
        for i in 0..p.substeps {
            x = rk4.step(&form, i as f64 * p.h, &x, &u);
        }
        let ours = p.advance(&p.x0, &tau);
        assert!((ours - x).norm() < 1e-12, "{}", (ours - x).norm());
    }

    #[test]
    fn cost_is_residuals_plus_inputs_and_blocks_are_held() {
        let model = Remus::prestero();
        let p = problem(&model);
        let z = p.computed_torque_plan(4.0);
        let mut r = vec![0.0; 12 * p.horizon()];
        assert!(p.residuals(&z, &mut r));
        let j = r.iter().map(|v| v * v).sum::<f64>() + p.input_cost(&z);
        assert!((j - p.cost_of(&z)).abs() < 1e-9 * j);
        // The CT plan beats doing nothing on a reference 1 m away.
        assert!(p.cost_of(&z) < p.cost_of(&vec![0.0; p.dim()]));
        // Shifting repeats the last block.
        let s = p.shifted(&z);
        assert_eq!(&s[0..6], &z[6..12]);
        assert_eq!(&s[6..12], &z[6..12]);
        // A candidate that blows the prediction up costs NONFINITE_COST, never NaN.
        let mut bad = z.clone();
        bad[0] = f64::NAN;
        assert_eq!(p.cost_of(&bad), NONFINITE_COST);
    }
}
