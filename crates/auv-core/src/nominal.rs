//! The nominal model a model-based controller knows: the [`NominalModel`] trait.
//!
//! The sliding-mode controllers (ANS, ANFSGA, ANFSMC) use a vehicle model only through the
//! constant mass matrix M₀ of paper eq. (1) (τ = M₀J⁻¹a, paper eq. (10) with
//! JᵀM_η = M₀J⁻¹) and, where they cancel the known dynamics, the free body forces
//! −C(ν)ν − D(ν)ν − g(η) and the earth-frame lumped term G₀(ζ) of paper eq. (8). This trait is
//! exactly that much, so a controller can be built on any vehicle model that provides it
//! (`auv_dynamics::Remus` implements it).

use crate::kinematics::{j_dot, j_matrix, rotation_zyx};
use crate::{Eta, Mat6, Nu, Tau, Vec3};

/// What a model-based controller knows of the vehicle (module docs).
///
/// Every quantity is at zero ocean current and without disturbance: it is the *nominal*
/// model, which a controller may know, not the plant.
///
/// ```
/// use auv_core::{Eta, Mat6, NominalModel, Nu, Tau, Vec3};
///
/// /// A neutrally buoyant point mass: M₀ = m I, no hydrodynamics, no restoring force.
/// #[derive(Debug)]
/// struct PointMass { m: Mat6, m_inv: Mat6 }
///
/// impl NominalModel for PointMass {
///     fn mass_matrix(&self) -> &Mat6 { &self.m }
///     fn mass_matrix_inv(&self) -> &Mat6 { &self.m_inv }
///     fn free_forces(&self, _nu: &Nu, _gravity_body: &Vec3) -> Tau { Tau::zeros() }
/// }
///
/// let p = PointMass { m: Mat6::identity() * 30.0, m_inv: Mat6::identity() / 30.0 };
/// // At rest, G₀ = J̇ν + J M₀⁻¹ · 0 = 0.
/// assert_eq!(p.lumped_g(&Eta::zeros(), &Nu::zeros()), Tau::zeros());
/// ```
pub trait NominalModel: Send + Sync + core::fmt::Debug {
    /// M₀, the constant body-frame mass matrix of paper eq. (1) (rigid body plus added mass).
    fn mass_matrix(&self) -> &Mat6;

    /// M₀⁻¹.
    fn mass_matrix_inv(&self) -> &Mat6;

    /// The free body forces −C(ν)ν − D(ν)ν − g(η) of paper eq. (1) at zero current: every
    /// force on the right-hand side of M₀ν̇ = … except the control force. The attitude enters
    /// only through the restoring forces, as the body-frame direction of gravity
    /// `gravity_body` = Rᵀe_z ([`crate::kinematics::Attitude::gravity_body`]).
    fn free_forces(&self, nu: &Nu, gravity_body: &Vec3) -> Tau;

    /// G₀(ζ) of paper eq. (8), η̈ = G(ζ) + R(ζ)τ:
    /// G₀ = −M_η⁻¹(C_η + D_η)η̇ − M_η⁻¹g_η = J̇ν + J M₀⁻¹(−C(ν)ν − D(ν)ν − g(η)),
    /// evaluated without forming M_η (the kinematics with `f64::sin_cos`).
    fn lumped_g(&self, eta: &Eta, nu: &Nu) -> Tau {
        let r = rotation_zyx(eta[3], eta[4], eta[5]);
        let gb = Vec3::new(r[(2, 0)], r[(2, 1)], r[(2, 2)]);
        let free = self.free_forces(nu, &gb);
        j_dot(eta, nu) * nu + j_matrix(eta) * (self.mass_matrix_inv() * free)
    }
}

impl<N: NominalModel + ?Sized> NominalModel for &N {
    #[inline]
    fn mass_matrix(&self) -> &Mat6 {
        (**self).mass_matrix()
    }
    #[inline]
    fn mass_matrix_inv(&self) -> &Mat6 {
        (**self).mass_matrix_inv()
    }
    #[inline]
    fn free_forces(&self, nu: &Nu, gravity_body: &Vec3) -> Tau {
        (**self).free_forces(nu, gravity_body)
    }
    #[inline]
    fn lumped_g(&self, eta: &Eta, nu: &Nu) -> Tau {
        (**self).lumped_g(eta, nu)
    }
}
