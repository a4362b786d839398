//! The sliding-mode skeleton shared by the adaptive sliding-mode controllers (ANS, ANFSGA,
//! ANFSMC): everything of one control step that does not depend on the controller's own
//! estimator or switching term.
//!
//! One step of such a controller reads, in the order of paper eqs. (9)–(14):
//!
//! ```text
//! e = η_d − η (angles wrapped),  ė = η̇_d − J(η)ν,  s = ė + Λe           (paper eq. (9))
//! f̂ = J̇ν + J(η) â   (â: the controller's estimate of the body acceleration of every
//!                     non-control force, one estimator per body axis)     (paper eq. (8), eq. (11))
//! a = η̈_d + Λė − f̂ + (the controller's switching term)                    (paper eq. (10))
//! τ = M₀ J(η)⁻¹ a   (= JᵀM_η a), then direction-preserving saturation      (paper eq. (10))
//! estimator j adapts on (J(η)ᵀ s)_j, only on unsaturated steps
//! ```
//!
//! [`SlidingFrame`] holds the kinematics, the errors and s of one step and provides each
//! shared operation; [`body_state_inputs`] is the input map of the body-frame estimators.
//! Everything is on static sizes and allocates nothing. The operations are written once, in
//! the order every controller evaluated them before they were shared, so the controllers'
//! results are unchanged bit for bit by the sharing.

use crate::kinematics::{Attitude, EarthRates};
use crate::{Eta, Mat6, Measurement, ReferencePoint, Tau, Vec3, tracking_error};

/// The kinematics, tracking errors and sliding variables of one control step (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlidingFrame {
    attitude: Attitude,
    rates: EarthRates,
    reference: ReferencePoint,
    lambda: [f64; 6],
    e: Eta,
    e_dot: Eta,
    s: [f64; 6],
}

impl SlidingFrame {
    /// The frame of the measured state `measured` against the reference point `reference`,
    /// with the sliding-surface slopes `lambda` = diag(Λ) (the paper's c of paper eq. (9)).
    ///
    /// `attitude` is R, T, T⁻¹ at the measured attitude (`measured.eta[3..6]`).
    #[inline]
    pub fn new(
        attitude: Attitude,
        measured: &Measurement,
        reference: ReferencePoint,
        lambda: [f64; 6],
    ) -> Self {
        let rates = attitude.earth_rates(&measured.nu);
        let e = tracking_error(&reference.eta, &measured.eta);
        let e_dot = reference.eta_dot - rates.eta_dot;
        let mut s = [0.0; 6];
        for (j, s) in s.iter_mut().enumerate() {
            *s = e_dot[j] + lambda[j] * e[j];
        }
        Self {
            attitude,
            rates,
            reference,
            lambda,
            e,
            e_dot,
            s,
        }
    }

    /// R, T, T⁻¹ at the measured attitude.
    #[inline]
    pub fn attitude(&self) -> &Attitude {
        &self.attitude
    }

    /// The measured body velocities split, and η̇ = J(η)ν.
    #[inline]
    pub fn rates(&self) -> &EarthRates {
        &self.rates
    }

    /// The reference point of this step.
    #[inline]
    pub fn reference(&self) -> &ReferencePoint {
        &self.reference
    }

    /// e = η_d − η, angles wrapped to (−π, π] ([`tracking_error`]).
    #[inline]
    pub fn e(&self) -> &Eta {
        &self.e
    }

    /// ė = η̇_d − J(η)ν.
    #[inline]
    pub fn e_dot(&self) -> &Eta {
        &self.e_dot
    }

    /// The sliding variables s_j = ė_j + λ_j e_j (paper eq. (9) with F̂ ≡ 0).
    #[inline]
    pub fn s(&self) -> &[f64; 6] {
        &self.s
    }

    /// J̇(η, ν)ν, pure kinematics ([`Attitude::j_dot_nu`]).
    #[inline]
    pub fn j_dot_nu(&self) -> Eta {
        let r = &self.rates;
        self.attitude.j_dot_nu(&r.v, &r.w, &r.ang)
    }

    /// The lumped earth-frame term of paper eq. (8) from an estimate `a_hat` of the body
    /// acceleration of every non-control force: f̂ = J̇ν + J(η) â (paper eq. (11)'s Ĝ(ζ)
    /// when the estimators work in the body frame).
    #[inline]
    pub fn lumped_estimate(&self, a_hat: &[f64; 6]) -> [f64; 6] {
        let jd_nu = self.j_dot_nu();
        let al = self.attitude.r * Vec3::new(a_hat[0], a_hat[1], a_hat[2]);
        let aa = self.attitude.t * Vec3::new(a_hat[3], a_hat[4], a_hat[5]);
        [
            jd_nu[0] + al.x,
            jd_nu[1] + al.y,
            jd_nu[2] + al.z,
            jd_nu[3] + aa.x,
            jd_nu[4] + aa.y,
            jd_nu[5] + aa.z,
        ]
    }

    /// η̈_d + Λė: the part of paper eq. (10)'s desired acceleration that every controller
    /// shares (each then subtracts its estimate and adds its switching term).
    #[inline]
    pub fn reaching_acceleration(&self) -> Eta {
        let rp = &self.reference;
        Eta::from_fn(|j, _| rp.eta_ddot[j] + self.lambda[j] * self.e_dot[j])
    }

    /// The body force that produces the earth-frame acceleration `a` on the nominal mass
    /// matrix `m0`: τ = M₀ J(η)⁻¹ a, paper eq. (10) with Jᵀ M_η = M₀ J⁻¹. Unsaturated: the
    /// controllers pass it (possibly corrected) to [`crate::saturate_demand`].
    #[inline]
    pub fn demand(&self, m0: &Mat6, a: &Eta) -> Tau {
        m0 * self.attitude.j_inv(a)
    }

    /// J(η)ᵀ s = [Rᵀ s_lin; Tᵀ s_ang]: what body-frame estimator j adapts on. With
    /// V = ½sᵀs + Σ_j W̃_jᵀW̃_j/(2γ_j), the error of f̂ enters V̇ as sᵀJ ã = (Jᵀs)ᵀ ã, so
    /// the gradient law of estimator j is driven by (Jᵀs)_j.
    #[inline]
    pub fn adaptation_drive(&self) -> [f64; 6] {
        let s = &self.s;
        let sl = self.attitude.r.transpose() * Vec3::new(s[0], s[1], s[2]);
        let sa = self.attitude.t.transpose() * Vec3::new(s[3], s[4], s[5]);
        [sl.x, sl.y, sl.z, sa.x, sa.y, sa.z]
    }
}

/// The two body states that dominate each body acceleration in Prestero's force sums, as
/// the inputs of the body-frame estimators: u̇ ← (u, w), v̇ ← (v, u), ẇ ← (w, u),
/// ṗ ← (φ, p), q̇ ← (θ, q), ṙ ← (r, v). Unscaled; each controller normalises them.
#[inline]
pub fn body_state_inputs(measured: &Measurement) -> [[f64; 2]; 6] {
    let (u, v, w) = (measured.nu[0], measured.nu[1], measured.nu[2]);
    let (p, q, r) = (measured.nu[3], measured.nu[4], measured.nu[5]);
    let (phi, theta) = (measured.eta[3], measured.eta[4]);
    [[u, w], [v, u], [w, u], [phi, p], [theta, q], [r, v]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{j_dot, j_inverse, j_matrix};
    use crate::{Nu, saturate_demand};

    fn case() -> (Measurement, ReferencePoint, [f64; 6]) {
        let m = Measurement {
            eta: Eta::new(0.2, -1.0, 0.1, 0.6, 0.3, -2.5),
            nu: Nu::new(1.2, 0.3, -0.1, 0.4, -0.2, 0.3),
        };
        let rp = ReferencePoint {
            // ψ_d − ψ = 5.5 rad: the error must be wrapped to 5.5 − 2π.
            eta: Eta::new(1.0, -2.0, 0.5, 0.3, -0.4, 3.0),
            eta_dot: Eta::new(0.5, 0.1, -0.2, 0.05, 0.02, -0.1),
            eta_ddot: Eta::new(0.1, -0.3, 0.2, 0.4, -0.1, 0.2),
        };
        (m, rp, [0.5, 1.0, 1.5, 2.0, 2.5, 3.0])
    }

    fn frame() -> SlidingFrame {
        let (m, rp, lambda) = case();
        SlidingFrame::new(Attitude::new(m.eta[3], m.eta[4], m.eta[5]), &m, rp, lambda)
    }

    #[test]
    fn sliding_variable_is_e_dot_plus_lambda_e() {
        let (m, rp, lambda) = case();
        let f = frame();
        let e_dot = rp.eta_dot - j_matrix(&m.eta) * m.nu;
        assert!((f.e_dot() - e_dot).amax() < 1e-14);
        assert!((f.e()[5] - (5.5 - std::f64::consts::TAU)).abs() < 1e-14);
        for j in 0..6 {
            assert_eq!(f.s()[j], f.e_dot()[j] + lambda[j] * f.e()[j]);
            let want = e_dot[j] + lambda[j] * tracking_error(&rp.eta, &m.eta)[j];
            assert!((f.s()[j] - want).abs() < 1e-13, "{j}");
        }
        let reach = f.reaching_acceleration();
        for j in 0..6 {
            assert_eq!(reach[j], rp.eta_ddot[j] + lambda[j] * f.e_dot()[j]);
        }
    }

    #[test]
    fn lumped_estimate_is_j_dot_nu_plus_j_a() {
        let (m, _, _) = case();
        let f = frame();
        let a_hat = [0.3, -0.2, 0.1, 1.5, -0.7, 0.4];
        let got = Eta::from_column_slice(&f.lumped_estimate(&a_hat));
        let want = j_dot(&m.eta, &m.nu) * m.nu + j_matrix(&m.eta) * Eta::from_column_slice(&a_hat);
        assert!((got - want).amax() < 1e-12, "{got} vs {want}");
    }

    #[test]
    fn demand_is_m0_j_inverse_a_and_saturates_along_its_direction() {
        let (m, _, _) = case();
        let f = frame();
        // A full, non-symmetric M₀, so a swapped product would show.
        let m0 = Mat6::from_fn(|i, j| {
            if i == j {
                50.0 + i as f64
            } else {
                (i + 2 * j) as f64 * 0.1
            }
        });
        let a = Eta::new(2.0, -1.0, 0.5, 3.0, -0.2, 0.8);
        let raw = f.demand(&m0, &a);
        let want = m0 * (j_inverse(&m.eta) * a);
        assert!((raw - want).amax() < 1e-11 * want.amax(), "{raw} vs {want}");
        let tau_max = Tau::repeat(0.25 * raw.amax());
        let (tau, rho, saturated) = saturate_demand(&raw, &tau_max);
        assert!(saturated && rho > 1.0);
        // Same direction, largest ratio exactly at the limit.
        assert!((tau * rho - raw).amax() < 1e-12 * raw.amax());
        assert!((tau.amax() - tau_max[0]).abs() < 1e-12 * tau_max[0]);
    }

    #[test]
    fn adaptation_drive_is_j_transpose_s() {
        let (m, _, _) = case();
        let f = frame();
        let want = j_matrix(&m.eta).transpose() * Eta::from_column_slice(f.s());
        let got = Eta::from_column_slice(&f.adaptation_drive());
        assert!((got - want).amax() < 1e-13);
    }

    #[test]
    fn body_state_inputs_pair_each_acceleration_with_its_states() {
        let (m, _, _) = case();
        let x = body_state_inputs(&m);
        let (nu, eta) = (m.nu, m.eta);
        assert_eq!(x[0], [nu[0], nu[2]]);
        assert_eq!(x[1], [nu[1], nu[0]]);
        assert_eq!(x[2], [nu[2], nu[0]]);
        assert_eq!(x[3], [eta[3], nu[3]]);
        assert_eq!(x[4], [eta[4], nu[4]]);
        assert_eq!(x[5], [nu[5], nu[1]]);
    }
}
