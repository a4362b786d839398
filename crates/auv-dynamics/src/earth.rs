//! The earth-fixed form of the model, paper eqs. (6)–(8).
//!
//! With η̇ = J(η)ν and η̈ = J̇ν + Jν̇, paper eq. (1) M ν̇ + C(ν)ν + D(ν)ν + g(η) = τ becomes
//! M_η η̈ + C_η η̇ + D_η η̇ + g_η = J⁻ᵀ τ (paper eq. (6)) with
//! M_η = J⁻ᵀ M J⁻¹, C_η = J⁻ᵀ [C − M J⁻¹ J̇] J⁻¹, D_η = J⁻ᵀ D J⁻¹, g_η = J⁻ᵀ g.
//!
//! Prestero's coefficients lump added-mass Coriolis, Munk moments and lift into single
//! numbers, so the split between C and D is a convention. Here C(ν) = C_RB(ν) + C_A(ν) with
//! C_A from Fossen's formula on M_A (skew-symmetric, Fossen 2011 eq. 6.43), and D(ν) is the
//! rest: D(ν)ν = −(Prestero's hydrodynamic sums) − C_A(ν)ν. The sum C(ν)ν + D(ν)ν is exactly
//! the model's, which is all the earth-fixed form needs. Only the zero-current case is
//! represented (the controllers' nominal model).

use crate::Remus;
use auv_core::kinematics::{j_dot, j_inverse, j_matrix, rotation_zyx, skew};
use auv_core::{Eta, Mat3, Mat6, NominalModel, Nu, Tau, Vec3};

/// Coriolis–centripetal matrix of a 6×6 mass matrix M = [[M11, M12], [M21, M22]]:
/// C(ν) = [[0, −S(M11ν₁ + M12ν₂)], [−S(M11ν₁ + M12ν₂), −S(M21ν₁ + M22ν₂)]]
/// (Fossen 2011, Theorem 3.2, using the symmetric part of M).
pub fn coriolis_from_mass(m: &Mat6, nu: &Nu) -> Mat6 {
    let ms = (m + m.transpose()) * 0.5;
    let n1 = Vec3::new(nu[0], nu[1], nu[2]);
    let n2 = Vec3::new(nu[3], nu[4], nu[5]);
    let a: Vec3 = ms.fixed_view::<3, 3>(0, 0) * n1 + ms.fixed_view::<3, 3>(0, 3) * n2;
    let b: Vec3 = ms.fixed_view::<3, 3>(3, 0) * n1 + ms.fixed_view::<3, 3>(3, 3) * n2;
    let mut c = Mat6::zeros();
    let sa: Mat3 = -skew(&a);
    c.fixed_view_mut::<3, 3>(0, 3).copy_from(&sa);
    c.fixed_view_mut::<3, 3>(3, 0).copy_from(&sa);
    c.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-skew(&b)));
    c
}

/// The body-frame matrices of paper eq. (1) at ν: (C(ν), D(ν)) with C = C_RB + C_A and D the
/// remaining hydrodynamic terms (see the module docs).
pub fn body_matrices(model: &Remus, nu: &Nu) -> (Mat6, Mat6) {
    let c_rb = coriolis_from_mass(model.rigid_body_mass(), nu);
    let c_a = coriolis_from_mass(model.added_mass(), nu);
    let h = hydrodynamic_matrix(model, nu);
    (c_rb + c_a, h - c_a)
}

/// H(ν) with H(ν)ν = −(Prestero's hydrodynamic sums): each term coef·a·b is put in row of
/// its force and the column of b.
pub fn hydrodynamic_matrix(model: &Remus, nu: &Nu) -> Mat6 {
    let p = model.params();
    let (u, v, w, pp, q, r) = (nu[0], nu[1], nu[2], nu[3], nu[4], nu[5]);
    let mut h = Mat6::zeros();
    h[(0, 0)] = -p.xuu * u.abs();
    h[(0, 4)] = -(p.xwq * w + p.xqq * q);
    h[(0, 5)] = -(p.xvr * v + p.xrr * r);
    h[(1, 1)] = -(p.yvv * v.abs() + p.yuv * u);
    h[(1, 3)] = -(p.ywp * w + p.ypq * q);
    h[(1, 5)] = -(p.yrr * r.abs() + p.yur * u);
    h[(2, 2)] = -(p.zww * w.abs() + p.zuw * u);
    h[(2, 3)] = -(p.zvp * v + p.zrp * r);
    h[(2, 4)] = -(p.zqq * q.abs() + p.zuq * u);
    h[(3, 3)] = -p.kpp * pp.abs();
    h[(4, 2)] = -(p.mww * w.abs() + p.muw * u);
    h[(4, 3)] = -(p.mvp * v + p.mrp * r);
    h[(4, 4)] = -(p.mqq * q.abs() + p.muq * u);
    h[(5, 1)] = -(p.nvv * v.abs() + p.nuv * u);
    h[(5, 3)] = -(p.nwp * w + p.npq * q);
    h[(5, 5)] = -(p.nrr * r.abs() + p.nur * u);
    h
}

/// Restoring vector g(η) of paper eq. (1) (left-hand side).
pub fn restoring_vector(model: &Remus, eta: &Eta) -> Tau {
    let r = rotation_zyx(eta[3], eta[4], eta[5]);
    -model.restoring(&Vec3::new(r[(2, 0)], r[(2, 1)], r[(2, 2)]))
}

/// The earth-fixed matrices of paper eq. (6) at (η, ν).
#[derive(Debug, Clone, PartialEq)]
pub struct EarthFixed {
    /// M_η(η) = J⁻ᵀ M J⁻¹.
    pub m_eta: Mat6,
    /// C_η(ν, η) = J⁻ᵀ [C(ν) − M J⁻¹ J̇] J⁻¹.
    pub c_eta: Mat6,
    /// D_η(ν, η) = J⁻ᵀ D(ν) J⁻¹.
    pub d_eta: Mat6,
    /// g_η(η) = J⁻ᵀ g(η).
    pub g_eta: Tau,
    /// J(η).
    pub j: Mat6,
    /// J(η)⁻¹.
    pub j_inv: Mat6,
}

impl EarthFixed {
    /// Evaluates paper eq. (6)'s matrices. Singular at θ = ±90° (Assumption 1).
    pub fn new(model: &Remus, eta: &Eta, nu: &Nu) -> Self {
        let j = j_matrix(eta);
        let j_inv = j_inverse(eta);
        let j_inv_t = j_inv.transpose();
        let jd = j_dot(eta, nu);
        let m = model.mass_matrix();
        let (c, d) = body_matrices(model, nu);
        Self {
            m_eta: j_inv_t * m * j_inv,
            c_eta: j_inv_t * (c - m * j_inv * jd) * j_inv,
            d_eta: j_inv_t * d * j_inv,
            g_eta: j_inv_t * restoring_vector(model, eta),
            j,
            j_inv,
        }
    }

    /// F_η(η) = J⁻ᵀ τ, the earth-fixed image of a body force.
    pub fn force_to_earth(&self, tau: &Tau) -> Tau {
        self.j_inv.transpose() * tau
    }

    /// R(ζ) = M_η⁻¹ J⁻ᵀ = J M⁻¹ of paper eq. (8).
    pub fn input_matrix(&self, model: &Remus) -> Mat6 {
        self.j * model.mass_matrix_inv()
    }
}

/// G(ζ) of paper eq. (8), η̈ = G(ζ) + R(ζ)τ + D(t), computed without forming M_η:
/// G = −M_η⁻¹(C_η + D_η)η̇ − M_η⁻¹ g_η = J̇ν + J M⁻¹(−C(ν)ν − D(ν)ν − g(η)).
/// It is [`NominalModel::lumped_g`] of `model` (one implementation).
pub fn lumped_g(model: &Remus, eta: &Eta, nu: &Nu) -> Tau {
    NominalModel::lumped_g(model, eta, nu)
}

/// R(ζ) = J(η) M⁻¹ of paper eq. (8).
pub fn input_matrix(model: &Remus, eta: &Eta) -> Mat6 {
    j_matrix(eta) * model.mass_matrix_inv()
}
