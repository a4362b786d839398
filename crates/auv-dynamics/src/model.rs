//! The REMUS model: constant mass matrix (eq. A.1) and the force sums ΣX…ΣN.

use crate::input::{ActuatorCommand, ControlInput, InputLimits};
use crate::kinematics::skew;
use crate::{DynamicsError, RemusParams};
use auv_core::{Environment, Mat3, Mat6, Nu, Tau, Vec3};

/// Prestero's REMUS 100 model, ready to evaluate.
///
/// Built once from [`RemusParams`]: the mass matrix M_s = M_RB + M_A of the paper's eq. (A.1)
/// is assembled, checked positive definite and inverted here, never per step.
#[derive(Debug, Clone, PartialEq)]
pub struct Remus {
    params: RemusParams,
    m_rb: Mat6,
    m_a: Mat6,
    m_s: Mat6,
    m_s_inv: Mat6,
    r_g: Vec3,
    inertia: Mat3,
    /// W r_g − B r_b (N·m), the lever of the restoring moment.
    restoring_lever: Vec3,
    limits: InputLimits,
}

impl Remus {
    /// Prestero's REMUS 100 with default limits (fins ±13.6°, generalised force unlimited).
    pub fn prestero() -> Self {
        Self::new(RemusParams::prestero()).expect("embedded vehicle is valid")
    }

    /// Builds the model; fails if the parameters are invalid or M_s is not positive definite.
    pub fn new(params: RemusParams) -> Result<Self, DynamicsError> {
        params.validate()?;
        let p = &params;
        let m = p.mass;
        let r_g = Vec3::new(p.xg, p.yg, p.zg);
        let r_b = Vec3::new(p.xb, p.yb, p.zb);
        #[rustfmt::skip]
        let inertia = Mat3::new(
            p.ixx, -p.ixy, -p.ixz,
            -p.ixy, p.iyy, -p.iyz,
            -p.ixz, -p.iyz, p.izz,
        );
        // Rigid-body mass matrix M_RB = [[m I, −m S(r_g)], [m S(r_g), I_o]] (Fossen 2011, eq. 3.44).
        let mut m_rb = Mat6::zeros();
        m_rb.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Mat3::identity() * m));
        m_rb.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(-skew(&r_g) * m));
        m_rb.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(skew(&r_g) * m));
        m_rb.fixed_view_mut::<3, 3>(3, 3).copy_from(&inertia);
        // Added mass M_A = −[dotted derivatives] (Prestero's non-zero ones).
        let mut m_a = Mat6::zeros();
        m_a[(0, 0)] = -p.xudot;
        m_a[(1, 1)] = -p.yvdot;
        m_a[(1, 5)] = -p.yrdot;
        m_a[(2, 2)] = -p.zwdot;
        m_a[(2, 4)] = -p.zqdot;
        m_a[(3, 3)] = -p.kpdot;
        m_a[(4, 2)] = -p.mwdot;
        m_a[(4, 4)] = -p.mqdot;
        m_a[(5, 1)] = -p.nvdot;
        m_a[(5, 5)] = -p.nrdot;
        let m_s = m_rb + m_a;
        // Positive definiteness of the symmetric part (M_s is symmetric for REMUS).
        let sym = (m_s + m_s.transpose()) * 0.5;
        if sym.cholesky().is_none() {
            return Err(DynamicsError::MassMatrixNotPositiveDefinite);
        }
        let m_s_inv = m_s
            .try_inverse()
            .ok_or(DynamicsError::MassMatrixNotPositiveDefinite)?;
        let restoring_lever = r_g * p.weight - r_b * p.buoyancy;
        let limits = InputLimits {
            delta_max: p.delta_max,
            tau_max: Tau::repeat(f64::INFINITY),
        };
        Ok(Self {
            params,
            m_rb,
            m_a,
            m_s,
            m_s_inv,
            r_g,
            inertia,
            restoring_lever,
            limits,
        })
    }

    /// Replaces the input limits (fin limit and per-axis generalised-force limits).
    pub fn with_limits(mut self, limits: InputLimits) -> Result<Self, DynamicsError> {
        if !(limits.delta_max.is_finite() && limits.delta_max > 0.0) {
            return Err(DynamicsError::invalid(
                "delta_max",
                limits.delta_max,
                "must be finite and > 0",
            ));
        }
        for (i, &t) in limits.tau_max.iter().enumerate() {
            if t.is_nan() || t <= 0.0 {
                return Err(DynamicsError::invalid(
                    format!("tau_max[{i}]"),
                    t,
                    "must be > 0 (or infinite for no limit)",
                ));
            }
        }
        self.limits = limits;
        Ok(self)
    }

    /// The parameters the model was built from.
    pub fn params(&self) -> &RemusParams {
        &self.params
    }

    /// The input limits.
    pub fn limits(&self) -> &InputLimits {
        &self.limits
    }

    /// M_s = M_RB + M_A, the paper's eq. (A.1).
    pub fn mass_matrix(&self) -> &Mat6 {
        &self.m_s
    }

    /// M_s⁻¹ (computed once).
    pub fn mass_matrix_inv(&self) -> &Mat6 {
        &self.m_s_inv
    }

    /// The rigid-body mass matrix M_RB.
    pub fn rigid_body_mass(&self) -> &Mat6 {
        &self.m_rb
    }

    /// The added-mass matrix M_A.
    pub fn added_mass(&self) -> &Mat6 {
        &self.m_a
    }

    /// Prestero's actuator command with the fins at the given angles and the propeller at
    /// the vehicle file's constant thrust and torque.
    pub fn actuators(&self, rudder: f64, stern_plane: f64) -> ControlInput {
        ControlInput::Actuators(ActuatorCommand {
            rudder,
            stern_plane,
            thrust: self.params.xprop,
            torque: self.params.kprop,
        })
    }

    /// Restoring forces on the right-hand side, −g(η), from the body-frame unit vector of
    /// gravity ĝ_b = Rᵀ e_z = (−sθ, cθ sφ, cθ cφ): force (W − B) ĝ_b, moment (W r_g − B r_b) × ĝ_b
    /// (Prestero's X_HS … N_HS; Fossen 2011, eq. 4.6).
    #[inline(always)]
    pub fn restoring(&self, gb: &Vec3) -> Tau {
        let f = gb * (self.params.weight - self.params.buoyancy);
        let mo = self.restoring_lever.cross(gb);
        Tau::new(f.x, f.y, f.z, mo.x, mo.y, mo.z)
    }

    /// Rigid-body Coriolis and centripetal forces on the right-hand side, −C_RB(ν)ν
    /// (Fossen 2011, eq. 3.56): −[m(ω×v + ω×(ω×r_g)); ω×(I_o ω) + m r_g×(ω×v)].
    /// For REMUS these are the explicit m- and I-terms of Prestero's sums.
    #[inline(always)]
    pub fn rigid_body_coriolis(&self, nu: &Nu) -> Tau {
        let m = self.params.mass;
        let v = Vec3::new(nu[0], nu[1], nu[2]);
        let w = Vec3::new(nu[3], nu[4], nu[5]);
        let wxv = w.cross(&v);
        let f = -(wxv + w.cross(&w.cross(&self.r_g))) * m;
        let mo = -(w.cross(&(self.inertia * w)) + self.r_g.cross(&wxv) * m);
        Tau::new(f.x, f.y, f.z, mo.x, mo.y, mo.z)
    }

    /// Prestero's hydrodynamic force sums (drag, lift, Munk moment and the added-mass cross
    /// terms), evaluated at the relative velocity ν_r = ν − ν_c; the added-mass
    /// acceleration terms are in M_s and are not repeated here.
    #[inline(always)]
    pub fn hydrodynamic(&self, nu_r: &Nu) -> Tau {
        let p = &self.params;
        let (u, v, w, pp, q, r) = (nu_r[0], nu_r[1], nu_r[2], nu_r[3], nu_r[4], nu_r[5]);
        let x = p.xuu * u.abs() * u + p.xwq * w * q + p.xqq * q * q + p.xvr * v * r + p.xrr * r * r;
        let y = p.yvv * v.abs() * v
            + p.yrr * r.abs() * r
            + p.yuv * u * v
            + p.ywp * w * pp
            + p.yur * u * r
            + p.ypq * pp * q;
        let z = p.zww * w.abs() * w
            + p.zqq * q.abs() * q
            + p.zuw * u * w
            + p.zuq * u * q
            + p.zvp * v * pp
            + p.zrp * r * pp;
        let k = p.kpp * pp.abs() * pp;
        let m = p.mww * w.abs() * w
            + p.mqq * q.abs() * q
            + p.muq * u * q
            + p.mvp * v * pp
            + p.mrp * r * pp
            + p.muw * u * w;
        let n = p.nvv * v.abs() * v
            + p.nrr * r.abs() * r
            + p.nuv * u * v
            + p.nur * u * r
            + p.nwp * w * pp
            + p.npq * pp * q;
        Tau::new(x, y, z, k, m, n)
    }

    /// The control force τ of an input at relative surge speed `u_r`, after saturation.
    #[inline(always)]
    pub fn control_force(&self, input: &ControlInput, u_r: f64) -> Tau {
        match self.limits.saturate(input) {
            ControlInput::Actuators(a) => {
                let p = &self.params;
                let uu = u_r * u_r;
                Tau::new(
                    a.thrust,
                    p.yuudr * uu * a.rudder,
                    p.zuuds * uu * a.stern_plane,
                    a.torque,
                    p.muuds * uu * a.stern_plane,
                    p.nuudr * uu * a.rudder,
                )
            }
            ControlInput::Generalized(t) => t,
        }
    }

    /// Body accelerations ν̇ = M_s⁻¹ [ΣX … ΣN] (the paper's U̇_s = M_s⁻¹ K_s), given ν, the
    /// rotation body → NED `rot`, the input and the environment.
    ///
    /// With an ocean current v_c (NED), ν_c = Rᵀ v_c drives the hydrodynamic terms through
    /// ν_r = ν − ν_c, and the added-mass inertia M_A ν̇_r = M_A ν̇ − M_A ν̇_c adds M_A ν̇_c to the
    /// right-hand side with ν̇_c = Rᵀ v̇_c − ω × ν_c (Fossen 2011, §10.3). The environment's
    /// lumped acceleration d_i is added last (the paper's U̇_s = M_s⁻¹ K_s + d_i).
    #[inline(always)]
    pub fn body_acceleration(
        &self,
        nu: &Nu,
        rot: &Mat3,
        input: &ControlInput,
        env: &Environment,
    ) -> Nu {
        let gb = Vec3::new(rot[(2, 0)], rot[(2, 1)], rot[(2, 2)]);
        let mut rhs = self.restoring(&gb) + self.rigid_body_coriolis(nu) + env.force;
        let has_current = env.current != Vec3::zeros() || env.current_rate != Vec3::zeros();
        if has_current {
            let w = Vec3::new(nu[3], nu[4], nu[5]);
            let nuc = rot.transpose() * env.current;
            let nuc_dot = rot.transpose() * env.current_rate - w.cross(&nuc);
            let nu_r = Nu::new(
                nu[0] - nuc.x,
                nu[1] - nuc.y,
                nu[2] - nuc.z,
                nu[3],
                nu[4],
                nu[5],
            );
            let nuc_dot6 = Nu::new(nuc_dot.x, nuc_dot.y, nuc_dot.z, 0.0, 0.0, 0.0);
            rhs +=
                self.hydrodynamic(&nu_r) + self.control_force(input, nu_r[0]) + self.m_a * nuc_dot6;
        } else {
            rhs += self.hydrodynamic(nu) + self.control_force(input, nu[0]);
        }
        self.m_s_inv * rhs + env.acceleration
    }

    /// All non-control, non-environment forces on the right-hand side at zero current:
    /// −C(ν)ν − D(ν)ν − g(η), given ĝ_b = Rᵀ e_z.
    #[inline]
    pub fn free_forces(&self, nu: &Nu, gb: &Vec3) -> Tau {
        self.restoring(gb) + self.rigid_body_coriolis(nu) + self.hydrodynamic(nu)
    }
}
