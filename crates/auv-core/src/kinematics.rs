//! Vehicle-independent kinematics: NED earth frame, body frame, ZYX Euler angles and unit
//! quaternions.
//!
//! η = [x, y, z, φ, θ, ψ], ν = [u, v, w, p, q, r], η̇ = J(η) ν with J = diag(R(Θ), T(Θ))
//! (Fossen 2011, eq. 2.40; the paper's J_η of paper eq. (6)). Nothing here knows a vehicle:
//! every model and every controller of the workspace shares these functions.
//!
//! The free functions ([`rotation_zyx`], [`j_matrix`], [`j_inverse`], [`j_dot`], …) evaluate
//! `f64::sin_cos`; the vehicle models integrate with them. [`Attitude`] is the controllers'
//! one evaluation per step of R, T and T⁻¹ at the measured attitude.

use crate::{Eta, Mat3, Mat6, Nu, Vec3};
use nalgebra::{Vector4, matrix};

pub use crate::environment::euler_from_rotation;

/// Skew-symmetric matrix S(a), with S(a) b = a × b.
#[inline]
pub fn skew(a: &Vec3) -> Mat3 {
    matrix![0.0, -a.z, a.y; a.z, 0.0, -a.x; -a.y, a.x, 0.0]
}

/// Rotation body → NED for ZYX Euler angles, R = R_z(ψ) R_y(θ) R_x(φ) (Fossen 2011, eq. 2.18).
#[inline]
pub fn rotation_zyx(phi: f64, theta: f64, psi: f64) -> Mat3 {
    let (sphi, cphi) = phi.sin_cos();
    let (sth, cth) = theta.sin_cos();
    let (spsi, cpsi) = psi.sin_cos();
    rotation_sc(sphi, cphi, sth, cth, spsi, cpsi)
}

/// R(Θ) from the sines and cosines of φ, θ, ψ (lane-generic: the same operations per lane).
#[inline(always)]
fn rotation_sc<T: auvlab_simd::Real>(
    sphi: T,
    cphi: T,
    sth: T,
    cth: T,
    spsi: T,
    cpsi: T,
) -> LMat3<T> {
    matrix![
        cpsi * cth, -spsi * cphi + cpsi * sth * sphi, spsi * sphi + cpsi * cphi * sth;
        spsi * cth, cpsi * cphi + sphi * sth * spsi, -cpsi * sphi + sth * spsi * cphi;
        -sth, cth * sphi, cth * cphi
    ]
}

/// Euler-angle rate matrix T(Θ), Θ̇ = T(Θ) ω (Fossen 2011, eq. 2.29). Singular at θ = ±π/2.
#[inline]
pub fn euler_rate_matrix(phi: f64, theta: f64) -> Mat3 {
    let (sphi, cphi) = phi.sin_cos();
    let (sth, cth) = theta.sin_cos();
    rate_sc(sphi, cphi, sth, cth)
}

/// T(Θ) from the sines and cosines of φ, θ.
#[inline(always)]
fn rate_sc<T: auvlab_simd::Real>(sphi: T, cphi: T, sth: T, cth: T) -> LMat3<T> {
    let tth = sth / cth;
    let (zero, one) = (T::zero(), T::one());
    matrix![
        one, sphi * tth, cphi * tth;
        zero, cphi, -sphi;
        zero, sphi / cth, cphi / cth
    ]
}

/// Inverse of T(Θ): ω = T(Θ)⁻¹ Θ̇ (Fossen 2011, eq. 2.28); defined everywhere.
#[inline]
pub fn euler_rate_matrix_inv(phi: f64, theta: f64) -> Mat3 {
    let (sphi, cphi) = phi.sin_cos();
    let (sth, cth) = theta.sin_cos();
    rate_inv_sc(sphi, cphi, sth, cth)
}

/// T(Θ)⁻¹ from the sines and cosines of φ, θ.
#[inline(always)]
fn rate_inv_sc<T: auvlab_simd::Real>(sphi: T, cphi: T, sth: T, cth: T) -> LMat3<T> {
    let (zero, one) = (T::zero(), T::one());
    matrix![
        one, zero, -sth;
        zero, cphi, cth * sphi;
        zero, -sphi, cth * cphi
    ]
}

/// Lane-generic shorthands of [`Attitude`] and its helpers (`f64` or `auvlab_simd::F64x4`).
type LMat3<T> = nalgebra::Matrix3<T>;
/// A lane-generic 3-vector.
type LVec3<T> = nalgebra::Vector3<T>;
/// A lane-generic 6-vector (η, ν, τ of every lane).
type LVec6<T> = nalgebra::SVector<T, 6>;

/// The 6-DOF kinematic transformation J(η) = diag(R(Θ), T(Θ)) (the paper's J_η, eq. 6).
pub fn j_matrix(eta: &Eta) -> Mat6 {
    let mut j = Mat6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&rotation_zyx(eta[3], eta[4], eta[5]));
    j.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&euler_rate_matrix(eta[3], eta[4]));
    j
}

/// J(η)⁻¹ = diag(Rᵀ, T⁻¹).
pub fn j_inverse(eta: &Eta) -> Mat6 {
    let mut j = Mat6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&rotation_zyx(eta[3], eta[4], eta[5]).transpose());
    j.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&euler_rate_matrix_inv(eta[3], eta[4]));
    j
}

/// J̇(η, ν) = dJ/dt along the motion: Ṙ = R S(ω) and Ṫ = ∂T/∂φ φ̇ + ∂T/∂θ θ̇
/// (needed by C_η of eq. 6).
pub fn j_dot(eta: &Eta, nu: &Nu) -> Mat6 {
    let (phi, theta) = (eta[3], eta[4]);
    let omega = Vec3::new(nu[3], nu[4], nu[5]);
    let r = rotation_zyx(phi, theta, eta[5]);
    let t = euler_rate_matrix(phi, theta);
    let rates = t * omega;
    let (phid, thetad) = (rates.x, rates.y);
    let (sphi, cphi) = phi.sin_cos();
    let (sth, cth) = theta.sin_cos();
    let tth = sth / cth;
    let c2 = cth * cth;
    let dt_dphi = matrix![
        0.0, cphi * tth, -sphi * tth;
        0.0, -sphi, -cphi;
        0.0, cphi / cth, -sphi / cth
    ];
    let dt_dtheta = matrix![
        0.0, sphi / c2, cphi / c2;
        0.0, 0.0, 0.0;
        0.0, sphi * sth / c2, cphi * sth / c2
    ];
    let mut jd = Mat6::zeros();
    jd.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(r * skew(&omega)));
    jd.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(dt_dphi * phid + dt_dtheta * thetad));
    jd
}

/// Unit quaternion q = [η, ε₁, ε₂, ε₃] (scalar first, Fossen's convention) from ZYX Euler
/// angles (Fossen 2011, eq. 2.61 via the rotation matrix, computed directly).
pub fn quaternion_from_euler(phi: f64, theta: f64, psi: f64) -> Vector4<f64> {
    let (sp, cp) = (0.5 * phi).sin_cos();
    let (st, ct) = (0.5 * theta).sin_cos();
    let (ss, cs) = (0.5 * psi).sin_cos();
    Vector4::new(
        cs * ct * cp + ss * st * sp,
        cs * ct * sp - ss * st * cp,
        cs * st * cp + ss * ct * sp,
        ss * ct * cp - cs * st * sp,
    )
}

/// Rotation body → NED of a unit quaternion, R(q) = I + 2η S(ε) + 2 S(ε)² (Fossen 2011, eq. 2.63).
/// The quaternion is used as given (it should be unit norm). Generic over the lane type
/// (`f64`, or four runs in `auvlab_simd::F64x4`; the same operations in each lane).
#[inline(always)]
pub fn rotation_from_quaternion<T: auvlab_simd::Real>(q: &Vector4<T>) -> nalgebra::Matrix3<T> {
    let (e0, e1, e2, e3) = (q[0], q[1], q[2], q[3]);
    let (e11, e22, e33) = (e1 * e1, e2 * e2, e3 * e3);
    let (e12, e13, e23) = (e1 * e2, e1 * e3, e2 * e3);
    let (e01, e02, e03) = (e0 * e1, e0 * e2, e0 * e3);
    let (one, two) = (T::splat(1.0), T::splat(2.0));
    matrix![
        one - two * (e22 + e33), two * (e12 - e03), two * (e13 + e02);
        two * (e12 + e03), one - two * (e11 + e33), two * (e23 - e01);
        two * (e13 - e02), two * (e23 + e01), one - two * (e11 + e22)
    ]
}

/// Quaternion kinematics q̇ = T_q(q) ω = ½ [−εᵀω; ηω + ε × ω] (Fossen 2011, eq. 2.78).
/// Generic over the lane type, as [`rotation_from_quaternion`].
#[inline(always)]
pub fn quaternion_rate<T: auvlab_simd::Real>(
    q: &Vector4<T>,
    w: &nalgebra::Vector3<T>,
) -> Vector4<T> {
    let (e0, e1, e2, e3) = (q[0], q[1], q[2], q[3]);
    let half = T::splat(0.5);
    Vector4::new(
        -half * (e1 * w.x + e2 * w.y + e3 * w.z),
        half * (e0 * w.x + e2 * w.z - e3 * w.y),
        half * (e0 * w.y + e3 * w.x - e1 * w.z),
        half * (e0 * w.z + e1 * w.y - e2 * w.x),
    )
}

/// Unwraps `angle` (in (−π, π]) to the branch closest to `previous`.
#[inline]
pub fn unwrap_near(angle: f64, previous: f64) -> f64 {
    use std::f64::consts::TAU;
    angle + TAU * ((previous - angle) / TAU).round()
}

/// The measured body velocities and the earth-frame rate they give ([`Attitude::earth_rates`]).
///
/// Generic over the lane type (`f64` by default; `auvlab_simd::F64x4` for four runs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EarthRates<T: auvlab_simd::Real = f64> {
    /// Body linear velocity v = (u, v, w).
    pub v: LVec3<T>,
    /// Body angular velocity ω = (p, q, r).
    pub w: LVec3<T>,
    /// Euler-angle rates T(Θ)ω = (φ̇, θ̇, ψ̇).
    pub ang: LVec3<T>,
    /// η̇ = J(η)ν.
    pub eta_dot: LVec6<T>,
}

/// R(Θ), T(Θ), T(Θ)⁻¹ of one attitude from one evaluation of the six sin/cos (for a
/// controller step that needs all three, and J̇ν, at the same attitude).
///
/// Generic over the lane type (`f64` by default; `auvlab_simd::F64x4` holds four runs'
/// attitudes): every method is one code whose lanes compute what the `f64` code computes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attitude<T: auvlab_simd::Real = f64> {
    /// R(Θ), body → NED.
    pub r: LMat3<T>,
    /// T(Θ), Θ̇ = T(Θ) ω.
    pub t: LMat3<T>,
    /// T(Θ)⁻¹.
    pub t_inv: LMat3<T>,
    sphi: T,
    cphi: T,
    sth: T,
    cth: T,
}

impl Attitude<f64> {
    /// R(Θ), T(Θ), T(Θ)⁻¹ (Fossen 2011, eqs. 2.18, 2.28–2.29).
    #[inline]
    pub fn new(phi: f64, theta: f64, psi: f64) -> Self {
        let (sphi, cphi) = phi.sin_cos();
        let (sth, cth) = theta.sin_cos();
        let (spsi, cpsi) = psi.sin_cos();
        Self::from_sin_cos(sphi, cphi, sth, cth, spsi, cpsi)
    }

    /// As [`Attitude::new`], with the sines and cosines from `auvlab_fastmath::sin_cos` (within 1 ulp
    /// of `f64::sin_cos`, no libm call; `docs/fastmath.md`): for controllers' inner loops.
    #[inline]
    pub fn new_fast(phi: f64, theta: f64, psi: f64) -> Self {
        Self::new_fast_lanes(phi, theta, psi)
    }
}

impl<T: auvlab_simd::Real> Attitude<T> {
    /// [`Attitude::new_fast`] of every lane: `auvlab_fastmath::sin_cos_lanes` (each lane the
    /// bits of `auvlab_fastmath::sin_cos`), then [`Attitude::from_sin_cos`]; at `T = f64` it is
    /// `new_fast`.
    #[inline(always)]
    pub fn new_fast_lanes(phi: T, theta: T, psi: T) -> Self {
        let (sphi, cphi) = auvlab_fastmath::sin_cos_lanes(phi);
        let (sth, cth) = auvlab_fastmath::sin_cos_lanes(theta);
        let (spsi, cpsi) = auvlab_fastmath::sin_cos_lanes(psi);
        Self::from_sin_cos(sphi, cphi, sth, cth, spsi, cpsi)
    }

    /// From the sines and cosines of φ, θ, ψ.
    #[inline(always)]
    pub fn from_sin_cos(sphi: T, cphi: T, sth: T, cth: T, spsi: T, cpsi: T) -> Self {
        Self {
            r: rotation_sc(sphi, cphi, sth, cth, spsi, cpsi),
            t: rate_sc(sphi, cphi, sth, cth),
            t_inv: rate_inv_sc(sphi, cphi, sth, cth),
            sphi,
            cphi,
            sth,
            cth,
        }
    }

    /// J(η)⁻¹ a = [Rᵀ a_lin; T⁻¹ a_ang]: an earth-frame vector (a desired η̈, say) in the
    /// body frame, as the controllers' τ = M₀ J⁻¹ a needs it.
    #[inline(always)]
    pub fn j_inv(&self, a: &LVec6<T>) -> LVec6<T> {
        let l = self.r.transpose() * LVec3::new(a[0], a[1], a[2]);
        let w = self.t_inv * LVec3::new(a[3], a[4], a[5]);
        LVec6::new(l.x, l.y, l.z, w.x, w.y, w.z)
    }

    /// ĝ_b = Rᵀ e_z = (R₃₁, R₃₂, R₃₃): the direction of gravity in the body frame, the only
    /// part of the attitude that the restoring forces g(η) depend on.
    #[inline(always)]
    pub fn gravity_body(&self) -> LVec3<T> {
        LVec3::new(self.r[(2, 0)], self.r[(2, 1)], self.r[(2, 2)])
    }

    /// ν split into its linear and angular parts, and η̇ = J(η)ν = [R v; T ω] (eq. 6's
    /// kinematics): what every controller's step computes first from the measured state.
    #[inline(always)]
    pub fn earth_rates(&self, nu: &LVec6<T>) -> EarthRates<T> {
        let v = LVec3::new(nu[0], nu[1], nu[2]);
        let w = LVec3::new(nu[3], nu[4], nu[5]);
        let lin = self.r * v;
        let ang = self.t * w;
        EarthRates {
            v,
            w,
            ang,
            eta_dot: LVec6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z),
        }
    }

    /// Ṫ = ∂T/∂φ φ̇ + ∂T/∂θ θ̇, the time derivative of T(Θ) along the motion (the lower
    /// block of J̇ in [`j_dot`]), from this attitude's sin/cos and the Euler rates φ̇, θ̇.
    #[inline(always)]
    pub fn t_dot(&self, phi_dot: T, theta_dot: T) -> LMat3<T> {
        let (sphi, cphi, sth, cth) = (self.sphi, self.cphi, self.sth, self.cth);
        let tth = sth / cth;
        let c2 = cth * cth;
        let z = T::zero();
        let dt_dphi = matrix![
            z, cphi * tth, -sphi * tth;
            z, -sphi, -cphi;
            z, cphi / cth, -sphi / cth
        ];
        let dt_dtheta = matrix![
            z, sphi / c2, cphi / c2;
            z, z, z;
            z, sphi * sth / c2, cphi * sth / c2
        ];
        dt_dphi * phi_dot + dt_dtheta * theta_dot
    }

    /// J̇(η, ν)ν = [R (ω × v); Ṫ ω] with Ṫ = ∂T/∂φ φ̇ + ∂T/∂θ θ̇ (pure kinematics), reusing
    /// this step's sin/cos; `ang` = T ω = (φ̇, θ̇, ψ̇).
    #[inline(always)]
    pub fn j_dot_nu(&self, v: &LVec3<T>, w: &LVec3<T>, ang: &LVec3<T>) -> LVec6<T> {
        let lin = self.r * w.cross(v);
        let (sphi, cphi, sth, cth) = (self.sphi, self.cphi, self.sth, self.cth);
        let (q, r) = (w.y, w.z);
        let tth = sth / cth;
        let a = q * sphi + r * cphi;
        let b = q * cphi - r * sphi;
        let c2 = cth * cth;
        let (phid, thetad) = (ang.x, ang.y);
        LVec6::new(
            lin.x,
            lin.y,
            lin.z,
            phid * b * tth + thetad * a / c2,
            -phid * a,
            phid * b / cth + thetad * a * sth / c2,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn quaternion_and_euler_rotations_agree() {
        for &(phi, theta, psi) in &[(0.1, -0.2, 0.3), (2.5, 1.2, -3.0), (-1.0, -1.4, 0.7)] {
            let q = quaternion_from_euler(phi, theta, psi);
            assert_relative_eq!(q.norm(), 1.0, epsilon = 1e-14);
            let r1 = rotation_zyx(phi, theta, psi);
            let r2 = rotation_from_quaternion(&q);
            assert_relative_eq!(r1, r2, epsilon = 1e-14);
            let e = euler_from_rotation(&r1);
            assert_relative_eq!(e, Vec3::new(phi, theta, psi), epsilon = 1e-12);
        }
    }

    #[test]
    fn fast_attitude_matches_std_attitude() {
        let a = Attitude::new(0.3, -1.2, 4.0);
        let b = Attitude::new_fast(0.3, -1.2, 4.0);
        assert!((a.r - b.r).amax() < 1e-15 && (a.t - b.t).amax() < 1e-14);
    }

    #[test]
    fn t_dot_is_the_lower_block_of_j_dot() {
        let eta = Eta::new(1.0, 2.0, 3.0, 0.3, -0.4, 0.8);
        let nu = Nu::new(1.2, 0.1, -0.2, 0.3, -0.2, 0.4);
        let att = Attitude::new(eta[3], eta[4], eta[5]);
        let rates = att.t * Vec3::new(nu[3], nu[4], nu[5]);
        let want = j_dot(&eta, &nu).fixed_view::<3, 3>(3, 3).into_owned();
        assert_eq!(att.t_dot(rates.x, rates.y), want);
    }

    #[test]
    fn t_inverse_is_inverse() {
        let t = euler_rate_matrix(0.4, -0.9);
        let ti = euler_rate_matrix_inv(0.4, -0.9);
        assert_relative_eq!(t * ti, Mat3::identity(), epsilon = 1e-13);
    }

    #[test]
    fn j_dot_matches_finite_difference() {
        let eta = Eta::new(1.0, 2.0, 3.0, 0.3, -0.4, 0.8);
        let nu = Nu::new(1.2, 0.1, -0.2, 0.3, -0.2, 0.4);
        let h = 1e-6;
        let j = j_matrix(&eta);
        let eta2 = eta + j * nu * h;
        let eta0 = eta - j * nu * h;
        let fd = (j_matrix(&eta2) - j_matrix(&eta0)) / (2.0 * h);
        assert_relative_eq!(j_dot(&eta, &nu), fd, epsilon = 1e-6);
    }

    #[test]
    fn unwrap_picks_nearest_branch() {
        use std::f64::consts::PI;
        assert_relative_eq!(unwrap_near(-PI + 0.1, PI - 0.1), PI + 0.1, epsilon = 1e-12);
        assert_relative_eq!(unwrap_near(0.2, 4.0 * PI), 4.0 * PI + 0.2, epsilon = 1e-12);
    }
    #[test]
    fn j_dot_nu_matches_the_kinematics_crate() {
        for &(phi, theta, psi) in &[(0.3, -0.4, 0.8), (1.0, 0.78, -2.0), (-2.5, 1.2, 3.0)] {
            let eta = Eta::new(1.0, 2.0, 3.0, phi, theta, psi);
            let nu = Nu::new(1.2, -0.3, 0.2, 0.4, -0.5, 0.3);
            let att = Attitude::new(phi, theta, psi);
            let (v, w) = (
                Vec3::new(nu[0], nu[1], nu[2]),
                Vec3::new(nu[3], nu[4], nu[5]),
            );
            let got = att.j_dot_nu(&v, &w, &(att.t * w));
            let want = j_dot(&eta, &nu) * nu;
            assert!((got - want).amax() < 1e-12, "{got:?} vs {want:?}");
        }
    }
}
