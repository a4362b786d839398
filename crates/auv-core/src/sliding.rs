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
use crate::{Measurement, ReferencePoint, tracking_error};
use auvlab_simd::Real;
use nalgebra::{Matrix6, SVector, Vector3};

/// The kinematics, tracking errors and sliding variables of one control step (module docs).
///
/// Generic over the lane type (`f64` by default; `auvlab_simd::F64x4` is four runs' steps
/// against one shared reference point): each lane computes what the `f64` frame computes,
/// operation for operation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlidingFrame<T: Real = f64> {
    attitude: Attitude<T>,
    rates: EarthRates<T>,
    reference: ReferencePoint,
    lambda: [T; 6],
    e: SVector<T, 6>,
    e_dot: SVector<T, 6>,
    s: [T; 6],
}

impl SlidingFrame<f64> {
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
        Self::new_lanes(attitude, &measured.eta, &measured.nu, reference, lambda)
    }
}

impl<T: Real> SlidingFrame<T> {
    /// [`SlidingFrame::new`] of every lane: lane i's measured pose `eta` and velocity `nu`
    /// and slopes `lambda` against the reference point shared by all lanes. At `T = f64` it
    /// is `new`.
    #[inline(always)]
    pub fn new_lanes(
        attitude: Attitude<T>,
        eta: &SVector<T, 6>,
        nu: &SVector<T, 6>,
        reference: ReferencePoint,
        lambda: [T; 6],
    ) -> Self {
        let rates = attitude.earth_rates(nu);
        let e = tracking_error(&reference.eta.map(T::splat), eta);
        let e_dot = reference.eta_dot.map(T::splat) - rates.eta_dot;
        let mut s = [T::zero(); 6];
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
    pub fn attitude(&self) -> &Attitude<T> {
        &self.attitude
    }

    /// The measured body velocities split, and η̇ = J(η)ν.
    #[inline]
    pub fn rates(&self) -> &EarthRates<T> {
        &self.rates
    }

    /// The reference point of this step.
    #[inline]
    pub fn reference(&self) -> &ReferencePoint {
        &self.reference
    }

    /// e = η_d − η, angles wrapped to (−π, π] ([`tracking_error`]).
    #[inline]
    pub fn e(&self) -> &SVector<T, 6> {
        &self.e
    }

    /// ė = η̇_d − J(η)ν.
    #[inline]
    pub fn e_dot(&self) -> &SVector<T, 6> {
        &self.e_dot
    }

    /// The sliding variables s_j = ė_j + λ_j e_j (paper eq. (9) with F̂ ≡ 0).
    #[inline]
    pub fn s(&self) -> &[T; 6] {
        &self.s
    }

    /// J̇(η, ν)ν, pure kinematics ([`Attitude::j_dot_nu`]).
    #[inline(always)]
    pub fn j_dot_nu(&self) -> SVector<T, 6> {
        let r = &self.rates;
        self.attitude.j_dot_nu(&r.v, &r.w, &r.ang)
    }

    /// The lumped earth-frame term of paper eq. (8) from an estimate `a_hat` of the body
    /// acceleration of every non-control force: f̂ = J̇ν + J(η) â (paper eq. (11)'s Ĝ(ζ)
    /// when the estimators work in the body frame).
    #[inline(always)]
    pub fn lumped_estimate(&self, a_hat: &[T; 6]) -> [T; 6] {
        let jd_nu = self.j_dot_nu();
        let al = self.attitude.r * Vector3::new(a_hat[0], a_hat[1], a_hat[2]);
        let aa = self.attitude.t * Vector3::new(a_hat[3], a_hat[4], a_hat[5]);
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
    #[inline(always)]
    pub fn reaching_acceleration(&self) -> SVector<T, 6> {
        let rp = &self.reference;
        SVector::from_fn(|j, _| T::splat(rp.eta_ddot[j]) + self.lambda[j] * self.e_dot[j])
    }

    /// The body force that produces the earth-frame acceleration `a` on the nominal mass
    /// matrix `m0`: τ = M₀ J(η)⁻¹ a, paper eq. (10) with Jᵀ M_η = M₀ J⁻¹. Unsaturated: the
    /// controllers pass it (possibly corrected) to [`crate::saturate_demand`].
    #[inline(always)]
    pub fn demand(&self, m0: &Matrix6<T>, a: &SVector<T, 6>) -> SVector<T, 6> {
        m0 * self.attitude.j_inv(a)
    }

    /// J(η)ᵀ s = [Rᵀ s_lin; Tᵀ s_ang]: what body-frame estimator j adapts on. With
    /// V = ½sᵀs + Σ_j W̃_jᵀW̃_j/(2γ_j), the error of f̂ enters V̇ as sᵀJ ã = (Jᵀs)ᵀ ã, so
    /// the gradient law of estimator j is driven by (Jᵀs)_j.
    #[inline(always)]
    pub fn adaptation_drive(&self) -> [T; 6] {
        let s = &self.s;
        let sl = self.attitude.r.transpose() * Vector3::new(s[0], s[1], s[2]);
        let sa = self.attitude.t.transpose() * Vector3::new(s[3], s[4], s[5]);
        [sl.x, sl.y, sl.z, sa.x, sa.y, sa.z]
    }
}

/// The two body states that dominate each body acceleration in Prestero's force sums, as
/// the inputs of the body-frame estimators: u̇ ← (u, w), v̇ ← (v, u), ẇ ← (w, u),
/// ṗ ← (φ, p), q̇ ← (θ, q), ṙ ← (r, v). Unscaled; each controller normalises them.
#[inline]
pub fn body_state_inputs(measured: &Measurement) -> [[f64; 2]; 6] {
    body_state_inputs_lanes(&measured.eta, &measured.nu)
}

/// [`body_state_inputs`] of every lane, from the measured pose `eta` and velocity `nu`.
#[inline(always)]
pub fn body_state_inputs_lanes<T: Real>(eta: &SVector<T, 6>, nu: &SVector<T, 6>) -> [[T; 2]; 6] {
    let (u, v, w) = (nu[0], nu[1], nu[2]);
    let (p, q, r) = (nu[3], nu[4], nu[5]);
    let (phi, theta) = (eta[3], eta[4]);
    [[u, w], [v, u], [w, u], [phi, p], [theta, q], [r, v]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{j_dot, j_inverse, j_matrix};
    use crate::{Eta, Mat6, Nu, Tau, saturate_demand};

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

    /// A frame of four lanes is four scalar frames, bit for bit, in every output (and so is
    /// the lane-wise attitude, fallback angles of the fast sine included).
    // Parallel arrays per lane, indexed as the lanes are.
    #[allow(clippy::needless_range_loop)]
    #[test]
    fn lane_frames_are_scalar_frames() {
        use auvlab_simd::{F64x4, Real as _};
        let (m, rp, lambda) = case();
        let angles = [
            [0.6, 0.3, -2.5],
            [f64::NAN, 1.2, 3.0],
            [2e5, -std::f64::consts::FRAC_PI_2, 1e-300],
            [-3.1, 0.0, 7.0],
        ];
        let ms: [Measurement; 4] = std::array::from_fn(|i| {
            let mut mi = m;
            for k in 0..3 {
                mi.eta[3 + k] = angles[i][k];
            }
            mi.nu[i] += 0.5 * i as f64;
            mi
        });
        let pack = |f: &dyn Fn(usize) -> Eta| {
            SVector::<F64x4, 6>::from_fn(|j, _| F64x4::from_fn(|i| f(i)[j]))
        };
        let (eta, nu) = (pack(&|i| ms[i].eta), pack(&|i| ms[i].nu));
        let lam: [F64x4; 6] =
            std::array::from_fn(|j| F64x4::from_fn(|i| lambda[j] * (1.0 + i as f64)));
        let att = Attitude::new_fast_lanes(eta[3], eta[4], eta[5]);
        let f = SlidingFrame::new_lanes(att, &eta, &nu, rp, lam);
        let a_hat: [F64x4; 6] = std::array::from_fn(|j| F64x4::from_fn(|i| 0.1 * (i + j) as f64));
        let m0 = Mat6::from_fn(|i, j| {
            if i == j {
                50.0 + i as f64
            } else {
                (i + 2 * j) as f64 * 0.1
            }
        });
        let a = pack(&|i| Eta::new(2.0, -1.0, 0.5, 3.0, -0.2, 0.8 + i as f64));
        // The same bits, or both NaN: a NaN's sign and payload are not specified by Rust
        // (LLVM may swap the operands of a commutative operation).
        let same = |x: F64x4, y: f64, i: usize, what: &str| {
            let x = x.lane(i);
            assert!(
                x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()),
                "lane {i}: {what}: {x} vs {y}"
            );
        };
        for i in 0..4 {
            let mi = &ms[i];
            let g = SlidingFrame::new(
                Attitude::new_fast(mi.eta[3], mi.eta[4], mi.eta[5]),
                mi,
                rp,
                std::array::from_fn(|j| lambda[j] * (1.0 + i as f64)),
            );
            let ai = std::array::from_fn(|j| 0.1 * (i + j) as f64);
            let (est, est_g) = (f.lumped_estimate(&a_hat), g.lumped_estimate(&ai));
            let (dr, dr_g) = (f.adaptation_drive(), g.adaptation_drive());
            let dem = f.demand(&m0.map(F64x4::splat), &a);
            let dem_g = g.demand(&m0, &Eta::from_fn(|j, _| a[j].lane(i)));
            let td = f.attitude().t_dot(nu[3], nu[4]);
            let td_g = g.attitude().t_dot(mi.nu[3], mi.nu[4]);
            for j in 0..6 {
                same(f.s()[j], g.s()[j], i, "s");
                same(f.e()[j], g.e()[j], i, "e");
                same(f.e_dot()[j], g.e_dot()[j], i, "e_dot");
                same(f.j_dot_nu()[j], g.j_dot_nu()[j], i, "j_dot_nu");
                same(
                    f.reaching_acceleration()[j],
                    g.reaching_acceleration()[j],
                    i,
                    "reach",
                );
                same(est[j], est_g[j], i, "lumped");
                same(dr[j], dr_g[j], i, "drive");
                same(dem[j], dem_g[j], i, "demand");
                same(f.rates().eta_dot[j], g.rates().eta_dot[j], i, "eta_dot");
            }
            for k in 0..9 {
                same(f.attitude().r[k], g.attitude().r[k], i, "R");
                same(f.attitude().t[k], g.attitude().t[k], i, "T");
                same(f.attitude().t_inv[k], g.attitude().t_inv[k], i, "T⁻¹");
                same(td[k], td_g[k], i, "Ṫ");
            }
            let bs = body_state_inputs_lanes(&eta, &nu);
            let bs_g = body_state_inputs(mi);
            for j in 0..6 {
                same(bs[j][0], bs_g[j][0], i, "inputs");
                same(bs[j][1], bs_g[j][1], i, "inputs");
            }
        }
    }
}
