//! The yardstick: exact-model computed torque in the earth frame.
//!
//! With the earth-fixed form of paper eq. (8), η̈ = G(ζ) + R(ζ)τ, R = J M⁻¹, the law
//!
//! ```text
//! τ = M J⁻¹ (η̈_d + K_d ė + K_p e − G(ζ)),   e = η_d − η (angles wrapped),  ė = η̇_d − J(η)ν
//! ```
//!
//! makes the error dynamics ë + K_d ė + K_p e = 0 when the model is exact and τ is applied
//! continuously. Gains K_p = ω², K_d = 2ω (critically damped, every DOF). The output is
//! saturated direction-preservingly (`docs/controllers.md#the-law-step-by-step`, step 8): ρ = max_i
//! |τ_i|/τ_max,i, τ ← τ/ρ if ρ > 1. It has no internal state.
//!
//! G(ζ) = J̇ν + J M⁻¹(−C(ν)ν − D(ν)ν − g(η)) is `auv_dynamics::earth::lumped_g`, evaluated
//! here with R, T, T⁻¹ and Ṫ from one [`Attitude`] per step, the controllers' trigonometry
//! (tested equal).

use crate::ExperimentError;
use auv_core::{
    Attitude, ControlInput, ControlOutput, Controller, Measurement, Reference, Tau, Vec3,
    tracking_error,
};
use auv_dynamics::Remus;

/// Exact-model computed-torque controller (see the module docs).
#[derive(Debug, Clone)]
pub struct ComputedTorque {
    model: Remus,
    omega: f64,
    kp: f64,
    kd: f64,
    period: f64,
    tau_max: Tau,
}

impl ComputedTorque {
    /// Default closed-loop bandwidth ω (rad/s).
    pub const DEFAULT_OMEGA: f64 = 5.0;

    /// A controller that knows `model` exactly, with bandwidth `omega` (rad/s, finite,
    /// positive), control period `period` (s, finite, positive) and per-axis force limits
    /// `tau_max` (each positive; `f64::INFINITY` for no limit).
    pub fn new(
        model: Remus,
        omega: f64,
        period: f64,
        tau_max: Tau,
    ) -> Result<Self, ExperimentError> {
        if !(omega.is_finite() && omega > 0.0) {
            return Err(ExperimentError::invalid(
                "omega",
                omega,
                "must be finite and > 0 (rad/s)",
            ));
        }
        if !(period.is_finite() && period > 0.0) {
            return Err(ExperimentError::invalid(
                "period",
                period,
                "must be finite and > 0 (s)",
            ));
        }
        validate_tau_max(&tau_max)?;
        Ok(Self {
            model,
            omega,
            kp: omega * omega,
            kd: 2.0 * omega,
            period,
            tau_max,
        })
    }

    /// The bandwidth ω (rad/s).
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// The unsaturated command τ_raw at `measured` for the reference point at `t`.
    pub fn raw_command(&self, t: f64, measured: &Measurement, reference: &dyn Reference) -> Tau {
        let r = reference.at(t);
        let (eta, nu) = (&measured.eta, &measured.nu);
        let att = Attitude::new_fast(eta[3], eta[4], eta[5]);
        let (rot, tmat, tinv) = (&att.r, &att.t, &att.t_inv);
        let v1 = Vec3::new(nu[0], nu[1], nu[2]);
        let w = Vec3::new(nu[3], nu[4], nu[5]);
        let rates = tmat * w;
        let tdot = att.t_dot(rates.x, rates.y);
        // G = J̇ν + J M⁻¹ (free forces); J̇ν = [R (ω × ν₁); Ṫ ω].
        let gb = att.gravity_body();
        let a = self.model.mass_matrix_inv() * self.model.free_forces(nu, &gb);
        let g_lin = rot * (w.cross(&v1) + Vec3::new(a[0], a[1], a[2]));
        let g_ang = tdot * w + tmat * Vec3::new(a[3], a[4], a[5]);
        let pos_rate = rot * v1;
        let e = tracking_error(&r.eta, eta);
        let mut v = Tau::zeros();
        for i in 0..3 {
            let ed_lin = r.eta_dot[i] - pos_rate[i];
            let ed_ang = r.eta_dot[3 + i] - rates[i];
            v[i] = r.eta_ddot[i] + self.kd * ed_lin + self.kp * e[i] - g_lin[i];
            v[3 + i] = r.eta_ddot[3 + i] + self.kd * ed_ang + self.kp * e[3 + i] - g_ang[i];
        }
        let b1 = rot.transpose() * Vec3::new(v[0], v[1], v[2]);
        let b2 = tinv * Vec3::new(v[3], v[4], v[5]);
        self.model.mass_matrix() * Tau::new(b1.x, b1.y, b1.z, b2.x, b2.y, b2.z)
    }
}

/// The inverse dynamics of a reference point on `model`: the body force that makes the
/// vehicle follow the reference exactly, τ_ff = M J⁻¹(η̈_d − G(η_d, ν_d)) with
/// ν_d = J⁻¹(η_d) η̇_d (paper eq. (8) solved for τ; no disturbance, no feedback).
pub fn inverse_dynamics(model: &Remus, t: f64, reference: &dyn Reference) -> Tau {
    let p = reference.at(t);
    let on = Measurement {
        eta: p.eta,
        nu: auv_dynamics::kinematics::j_inverse(&p.eta) * p.eta_dot,
    };
    // With e = 0 and ė = η̇_d − J ν_d = 0 the computed-torque law is the inverse dynamics.
    let c = ComputedTorque {
        model: model.clone(),
        omega: 1.0,
        kp: 0.0,
        kd: 0.0,
        period: 1.0,
        tau_max: Tau::repeat(f64::INFINITY),
    };
    c.raw_command(t, &on, reference)
}

/// Per-axis peak of |[`inverse_dynamics`]| over t = t_from, t_from + h, …, ≤ t_to.
pub fn inverse_dynamics_peak(
    model: &Remus,
    reference: &dyn Reference,
    h: f64,
    t_from: f64,
    t_to: f64,
) -> Tau {
    let mut peak = Tau::zeros();
    let n = ((t_to - t_from) / h + 1e-9).floor().max(0.0) as usize;
    for k in 0..=n {
        let tau = inverse_dynamics(model, t_from + k as f64 * h, reference);
        peak = peak.zip_map(&tau, |a, b| a.max(b.abs()));
    }
    peak
}

/// Checks per-axis limits: each > 0 (NaN rejected; +∞ allowed).
pub(crate) fn validate_tau_max(tau_max: &Tau) -> Result<(), ExperimentError> {
    auv_core::TauLimits::new(*tau_max)?;
    Ok(())
}

/// [`auv_core::saturate_direction`] with the saturation as a flag
/// (`docs/controllers.md#the-law-step-by-step`, step 8): ρ = maxᵢ |τᵢ|/τ_max,i;
/// if ρ > 1 returns (τ/ρ, true), else (τ, false).
#[inline]
pub fn saturate_flagged(tau: &Tau, tau_max: &Tau) -> (Tau, bool) {
    let (scaled, rho) = auv_core::saturate_direction(tau, tau_max);
    (scaled, rho > 1.0)
}

impl Controller for ComputedTorque {
    fn name(&self) -> &str {
        "ctc"
    }
    fn period(&self) -> f64 {
        self.period
    }
    fn reset(&mut self) {}
    #[inline]
    fn control(
        &mut self,
        t: f64,
        measured: &Measurement,
        reference: &dyn Reference,
    ) -> ControlOutput {
        let raw = self.raw_command(t, measured, reference);
        let (tau, saturated) = saturate_flagged(&raw, &self.tau_max);
        ControlOutput {
            input: ControlInput::Generalized(tau),
            saturated,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::PaperCase1;
    use auv_core::{Eta, Nu, ReferencePoint};
    use auv_dynamics::earth::lumped_g;
    use auv_dynamics::kinematics::{j_inverse, j_matrix};

    use auv_sim::testing::At as Fixed;

    #[test]
    fn matches_the_textbook_formula() {
        let model = Remus::prestero();
        let c = ComputedTorque::new(model.clone(), 3.0, 0.01, Tau::repeat(f64::INFINITY)).unwrap();
        let r = Fixed(ReferencePoint {
            eta: Eta::new(1.0, -2.0, 0.5, 0.3, -0.4, 2.0),
            eta_dot: Eta::new(0.5, 0.1, -0.2, 0.05, 0.02, -0.1),
            eta_ddot: Eta::new(0.1, -0.3, 0.2, 0.4, -0.1, 0.2),
        });
        let m = Measurement {
            eta: Eta::new(0.2, -1.0, 0.1, 0.6, 0.3, -2.5),
            nu: Nu::new(1.2, 0.3, -0.1, 0.4, -0.2, 0.3),
        };
        let p = r.at(0.0);
        let e = tracking_error(&p.eta, &m.eta);
        let ed = p.eta_dot - j_matrix(&m.eta) * m.nu;
        let v = p.eta_ddot + ed * 6.0 + e * 9.0 - lumped_g(&model, &m.eta, &m.nu);
        let expected = model.mass_matrix() * (j_inverse(&m.eta) * v);
        let got = c.raw_command(0.0, &m, &r);
        assert!(
            (got - expected).norm() < 1e-9 * (1.0 + expected.norm()),
            "{got} vs {expected}"
        );
    }

    #[test]
    fn saturation_keeps_direction() {
        let lim = Tau::new(300.0, 600.0, 600.0, 20.0, 100.0, 200.0);
        let (t, s) = saturate_flagged(&Tau::new(600.0, 0.0, 0.0, 0.0, 0.0, 0.0), &lim);
        assert!(s);
        assert_eq!(t, Tau::new(300.0, 0.0, 0.0, 0.0, 0.0, 0.0));
        let raw = Tau::new(100.0, -900.0, 0.0, 5.0, 0.0, 0.0);
        let (t, s) = saturate_flagged(&raw, &lim);
        assert!(s && (t[1] + 600.0).abs() < 1e-12 && (t[0] * 9.0 - 600.0).abs() < 1e-9);
        let (t, s) = saturate_flagged(&Tau::repeat(1.0), &lim);
        assert!(!s && t == Tau::repeat(1.0));
        let mut c = ComputedTorque::new(Remus::prestero(), 5.0, 0.01, lim).unwrap();
        let out = c.control(
            0.0,
            &Measurement {
                eta: Eta::zeros(),
                nu: Nu::zeros(),
            },
            &PaperCase1::default(),
        );
        match out.input {
            ControlInput::Generalized(t) => {
                assert!((0..6).all(|i| t[i].abs() <= lim[i] * (1.0 + 1e-12)));
            }
            ControlInput::Actuators(_) => panic!("expected a generalised force"),
        }
    }

    #[test]
    fn rejects_bad_settings() {
        let m = Remus::prestero();
        let inf = Tau::repeat(f64::INFINITY);
        assert!(ComputedTorque::new(m.clone(), 0.0, 0.01, inf).is_err());
        assert!(ComputedTorque::new(m.clone(), 5.0, f64::NAN, inf).is_err());
        let e = ComputedTorque::new(m, 5.0, 0.01, Tau::new(1.0, 1.0, -1.0, 1.0, 1.0, 1.0))
            .unwrap_err()
            .to_string();
        assert!(e.contains("tau_max[2]"), "{e}");
    }
}
