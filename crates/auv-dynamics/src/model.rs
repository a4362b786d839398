//! The REMUS model: constant mass matrix (eq. A.1) and the force sums ΣX…ΣN.

use crate::{DynamicsError, RemusParams};
use auv_core::kinematics::skew;
use auv_core::{ActuatorCommand, ControlInput, InputLimits};
use auv_core::{Environment, Mat3, Mat6, Nu, Tau, Vec3};
use nalgebra::Matrix3;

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
    /// The fused kernel for laterally symmetric vehicles, when it applies.
    symmetric: Option<SymmetricKernel>,
}

/// Prestero's force sums regrouped for a vehicle with x_g = y_g = 0 and no products of
/// inertia (every torpedo-shaped AUV, REMUS among them): the rigid-body Coriolis terms merge
/// into the hydrodynamic coefficients exactly as in Prestero's own sums (for example
/// (X_wq − m) wq), and M_s splits into a longitudinal block {u, w, q} and a lateral block
/// {v, p, r}, so M_s⁻¹ is two 3×3 blocks. Used at zero current; equal to the explicit sums
/// to rounding (tested).
#[derive(Debug, Clone, PartialEq)]
struct SymmetricKernel {
    /// M_s⁻¹ restricted to (u, w, q) × (X, Z, M).
    lon_inv: Matrix3<f64>,
    /// M_s⁻¹ restricted to (v, p, r) × (Y, K, N).
    lat_inv: Matrix3<f64>,
    c: MergedCoefficients,
}

/// Merged coefficients (names: force row, then monomial).
#[derive(Debug, Clone, PartialEq)]
struct MergedCoefficients {
    x_wq: f64,
    x_vr: f64,
    x_pr: f64,
    y_wp: f64,
    y_ur: f64,
    y_qr: f64,
    z_uq: f64,
    z_vp: f64,
    z_pp_qq: f64,
    k_qr: f64,
    k_wp_ur: f64,
    m_rp: f64,
    m_vr_wq: f64,
    n_pq: f64,
}

impl Remus {
    /// Prestero's REMUS 100 with default limits (fins ±13.6°, generalised force unlimited).
    pub fn prestero() -> Self {
        Self::new(RemusParams::prestero()).expect("embedded vehicle is valid")
    }

    /// The embedded vehicle `name` ([`crate::VEHICLE_NAMES`]: `prestero`, `prestero-yvv131`)
    /// with default limits; an unknown name is an error listing the allowed ones.
    pub fn named(name: &str) -> Result<Self, DynamicsError> {
        Self::new(RemusParams::by_name(name)?)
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
        let mut model = Self {
            params,
            m_rb,
            m_a,
            m_s,
            m_s_inv,
            r_g,
            inertia,
            restoring_lever,
            limits,
            symmetric: None,
        };
        model.symmetric = model.symmetric_kernel();
        Ok(model)
    }

    /// Builds the fused kernel if the vehicle is laterally symmetric in mass (see
    /// [`SymmetricKernel`]): x_g = y_g = 0, no products of inertia, and M_s exactly
    /// block-decoupled between {u, w, q} and {v, p, r}.
    fn symmetric_kernel(&self) -> Option<SymmetricKernel> {
        let p = &self.params;
        if p.xg != 0.0 || p.yg != 0.0 || p.ixy != 0.0 || p.ixz != 0.0 || p.iyz != 0.0 {
            return None;
        }
        const LON: [usize; 3] = [0, 2, 4];
        const LAT: [usize; 3] = [1, 3, 5];
        for &i in &LON {
            for &j in &LAT {
                if self.m_s[(i, j)] != 0.0 || self.m_s[(j, i)] != 0.0 {
                    return None;
                }
            }
        }
        let block = |idx: [usize; 3]| Matrix3::from_fn(|i, j| self.m_s[(idx[i], idx[j])]);
        let lon_inv = block(LON).try_inverse()?;
        let lat_inv = block(LAT).try_inverse()?;
        let m = p.mass;
        let zg = p.zg;
        Some(SymmetricKernel {
            lon_inv,
            lat_inv,
            c: MergedCoefficients {
                x_wq: p.xwq - m,
                x_vr: p.xvr + m,
                x_pr: -m * zg,
                y_wp: p.ywp + m,
                y_ur: p.yur - m,
                y_qr: -m * zg,
                z_uq: p.zuq + m,
                z_vp: p.zvp - m,
                z_pp_qq: m * zg,
                k_qr: -(p.izz - p.iyy),
                k_wp_ur: -m * zg,
                m_rp: p.mrp - (p.ixx - p.izz),
                m_vr_wq: m * zg,
                n_pq: p.npq - (p.iyy - p.ixx),
            },
        })
    }

    /// The fused zero-current kernel: Prestero's sums as he writes them (section 7a of the
    /// parameter notes), then the two 3×3 blocks of M_s⁻¹.
    #[inline(always)]
    fn symmetric_acceleration(&self, k: &SymmetricKernel, nu: &Nu, gb: &Vec3, tau: &Tau) -> Nu {
        let p = &self.params;
        let c = &k.c;
        let (u, v, w, pp, q, r) = (nu[0], nu[1], nu[2], nu[3], nu[4], nu[5]);
        let hs = self.restoring(gb);
        let x = hs[0]
            + p.xuu * u.abs() * u
            + c.x_wq * w * q
            + p.xqq * q * q
            + c.x_vr * v * r
            + p.xrr * r * r
            + c.x_pr * pp * r
            + tau[0];
        let y = hs[1]
            + p.yvv * v.abs() * v
            + p.yrr * r.abs() * r
            + p.yuv * u * v
            + c.y_wp * w * pp
            + c.y_ur * u * r
            + p.ypq * pp * q
            + c.y_qr * q * r
            + tau[1];
        let z = hs[2]
            + p.zww * w.abs() * w
            + p.zqq * q.abs() * q
            + p.zuw * u * w
            + c.z_uq * u * q
            + c.z_vp * v * pp
            + p.zrp * r * pp
            + c.z_pp_qq * (pp * pp + q * q)
            + tau[2];
        let kk =
            hs[3] + p.kpp * pp.abs() * pp + c.k_qr * q * r + c.k_wp_ur * (w * pp - u * r) + tau[3];
        let mm = hs[4]
            + p.mww * w.abs() * w
            + p.mqq * q.abs() * q
            + p.muq * u * q
            + p.mvp * v * pp
            + c.m_rp * r * pp
            + c.m_vr_wq * (v * r - w * q)
            + p.muw * u * w
            + tau[4];
        let nn = hs[5]
            + p.nvv * v.abs() * v
            + p.nrr * r.abs() * r
            + p.nuv * u * v
            + p.nur * u * r
            + p.nwp * w * pp
            + c.n_pq * pp * q
            + tau[5];
        let lon = k.lon_inv * Vec3::new(x, z, mm);
        let lat = k.lat_inv * Vec3::new(y, kk, nn);
        Nu::new(lon.x, lat.x, lon.y, lat.y, lon.z, lat.z)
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

    /// `true` when the fused kernel for laterally symmetric vehicles is in use at zero
    /// current (x_g = y_g = 0, no products of inertia).
    pub fn uses_symmetric_kernel(&self) -> bool {
        self.symmetric.is_some()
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
        let lim = &self.limits;
        match input {
            ControlInput::Actuators(a) => {
                let p = &self.params;
                let uu = u_r * u_r;
                let dr = a.rudder.clamp(-lim.delta_max, lim.delta_max);
                let ds = a.stern_plane.clamp(-lim.delta_max, lim.delta_max);
                Tau::new(
                    a.thrust,
                    p.yuudr * uu * dr,
                    p.zuuds * uu * ds,
                    a.torque,
                    p.muuds * uu * ds,
                    p.nuudr * uu * dr,
                )
            }
            ControlInput::Generalized(t) => t.zip_map(&lim.tau_max, |v, m| v.clamp(-m, m)),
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
        let has_current = env.current != Vec3::zeros() || env.current_rate != Vec3::zeros();
        if let Some(k) = &self.symmetric {
            if !has_current {
                let gb = Vec3::new(rot[(2, 0)], rot[(2, 1)], rot[(2, 2)]);
                let tau = self.control_force(input, nu[0]) + env.force;
                return self.symmetric_acceleration(k, nu, &gb, &tau) + env.acceleration;
            }
            // With a current the control force of the fins depends on the relative surge.
            if let ControlInput::Generalized(_) = input {
                let tau = self.control_force(input, 0.0) + env.force;
                return self.symmetric_current_acceleration(k, nu, rot, &tau, env);
            }
            return self.body_acceleration_explicit(nu, rot, input, env);
        }
        if !has_current {
            let gb = Vec3::new(rot[(2, 0)], rot[(2, 1)], rot[(2, 2)]);
            let rhs = self.restoring(&gb)
                + self.rigid_body_coriolis(nu)
                + self.hydrodynamic(nu)
                + self.control_force(input, nu[0])
                + env.force;
            return self.m_s_inv * rhs + env.acceleration;
        }
        self.body_acceleration_explicit(nu, rot, input, env)
    }

    /// [`Remus::body_acceleration`] for an input whose force does not depend on the state (a
    /// saturated generalised force), with `forcing` = control force + `env.force` already
    /// summed: the closed loop computes it once per step instead of once per RK4 stage.
    /// `env.force` itself is not read; `env.acceleration` and the current are.
    #[inline(always)]
    pub fn body_acceleration_forced(
        &self,
        nu: &Nu,
        rot: &Mat3,
        forcing: &Tau,
        env: &Environment,
    ) -> Nu {
        let has_current = env.current != Vec3::zeros() || env.current_rate != Vec3::zeros();
        if let Some(k) = &self.symmetric {
            if !has_current {
                let gb = Vec3::new(rot[(2, 0)], rot[(2, 1)], rot[(2, 2)]);
                return self.symmetric_acceleration(k, nu, &gb, forcing) + env.acceleration;
            }
            return self.symmetric_current_acceleration(k, nu, rot, forcing, env);
        }
        let env2 = Environment {
            force: *forcing,
            ..*env
        };
        let input = ControlInput::Generalized(Tau::zeros());
        if !has_current {
            let gb = Vec3::new(rot[(2, 0)], rot[(2, 1)], rot[(2, 2)]);
            let rhs = self.restoring(&gb)
                + self.rigid_body_coriolis(nu)
                + self.hydrodynamic(nu)
                + env2.force;
            return self.m_s_inv * rhs + env.acceleration;
        }
        self.body_acceleration_explicit(nu, rot, &input, &env2)
    }

    /// The fused kernel under a current (symmetric vehicles, `tau` = every state-independent
    /// force: control + external). The merged sums are evaluated at the relative velocity
    /// ν_r = ν − ν_c; since the rigid-body Coriolis terms are linear in the linear velocity
    /// for a given ω, C_RB(ν)ν − C_RB(ν_r)ν_r = [m ω × ν_c; m r_g × (ω × ν_c)], which is added
    /// back with the added-mass term M_A ν̇_c (ν̇_c = Rᵀ v̇_c − ω × ν_c, only its linear part
    /// is non-zero). Equal to [`Remus::body_acceleration_explicit`] to rounding (tested).
    #[inline(always)]
    fn symmetric_current_acceleration(
        &self,
        k: &SymmetricKernel,
        nu: &Nu,
        rot: &Mat3,
        tau: &Tau,
        env: &Environment,
    ) -> Nu {
        let p = &self.params;
        let gb = Vec3::new(rot[(2, 0)], rot[(2, 1)], rot[(2, 2)]);
        let BodyCurrent {
            nu_r,
            nuc_dot,
            w_cross_nuc: wxc,
        } = body_current(nu, rot, env);
        let m = p.mass;
        // −C_RB(ν)ν + C_RB(ν_r)ν_r: force −m ω×ν_c, moment −m r_g×(ω×ν_c), r_g = (0, 0, z_g).
        let zg = p.zg;
        let f = -wxc * m;
        let mo = Vec3::new(zg * wxc.y, -zg * wxc.x, 0.0) * m;
        // M_A [ν̇_c; 0] with Prestero's added-mass pattern (see `Remus::new`).
        let (a, b, c) = (nuc_dot.x, nuc_dot.y, nuc_dot.z);
        let extra = Tau::new(
            f.x - p.xudot * a,
            f.y - p.yvdot * b,
            f.z - p.zwdot * c,
            mo.x,
            mo.y - p.mwdot * c,
            -p.nvdot * b,
        );
        self.symmetric_acceleration(k, &nu_r, &gb, &(tau + extra)) + env.acceleration
    }

    /// The same body accelerations as [`Remus::body_acceleration`], always through the
    /// explicit force sums (the general path that a current takes). For tests and for
    /// readers: it is the model as written in `docs/model.md`.
    pub fn body_acceleration_explicit(
        &self,
        nu: &Nu,
        rot: &Mat3,
        input: &ControlInput,
        env: &Environment,
    ) -> Nu {
        let gb = Vec3::new(rot[(2, 0)], rot[(2, 1)], rot[(2, 2)]);
        let BodyCurrent { nu_r, nuc_dot, .. } = body_current(nu, rot, env);
        let nuc_dot6 = Nu::new(nuc_dot.x, nuc_dot.y, nuc_dot.z, 0.0, 0.0, 0.0);
        let rhs = self.restoring(&gb)
            + self.rigid_body_coriolis(nu)
            + env.force
            + self.hydrodynamic(&nu_r)
            + self.control_force(input, nu_r[0])
            + self.m_a * nuc_dot6;
        self.m_s_inv * rhs + env.acceleration
    }

    /// All non-control, non-environment forces on the right-hand side at zero current:
    /// −C(ν)ν − D(ν)ν − g(η), given ĝ_b = Rᵀ e_z.
    #[inline]
    pub fn free_forces(&self, nu: &Nu, gb: &Vec3) -> Tau {
        self.restoring(gb) + self.rigid_body_coriolis(nu) + self.hydrodynamic(nu)
    }
}

/// The ocean current of `env` seen from the body (Fossen 2011, §10.3): the relative
/// velocity ν_r = ν − [ν_c; 0] with ν_c = Rᵀ v_c, the body-frame current rate
/// ν̇_c = Rᵀ v̇_c − ω × ν_c, and ω × ν_c itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyCurrent {
    /// ν_r = ν − [ν_c; 0].
    pub nu_r: Nu,
    /// ν̇_c = Rᵀ v̇_c − ω × ν_c.
    pub nuc_dot: Vec3,
    /// ω × ν_c.
    pub w_cross_nuc: Vec3,
}

/// [`BodyCurrent`] for body velocity `nu`, attitude `rot` (body → NED) and the current and
/// current rate of `env`.
#[inline(always)]
pub fn body_current(nu: &Nu, rot: &Mat3, env: &Environment) -> BodyCurrent {
    let w = Vec3::new(nu[3], nu[4], nu[5]);
    let rt = rot.transpose();
    let nuc = rt * env.current;
    let w_cross_nuc = w.cross(&nuc);
    BodyCurrent {
        nu_r: Nu::new(
            nu[0] - nuc.x,
            nu[1] - nuc.y,
            nu[2] - nuc.z,
            nu[3],
            nu[4],
            nu[5],
        ),
        nuc_dot: rt * env.current_rate - w_cross_nuc,
        w_cross_nuc,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use auv_core::kinematics::rotation_zyx;

    /// The fused kernel under a current, and the pre-summed forcing entry point, equal the
    /// explicit force sums to rounding.
    #[test]
    fn fused_current_kernel_equals_explicit_sums() {
        let model = Remus::prestero();
        assert!(model.uses_symmetric_kernel());
        let mut state = 0x0dd_b1a5_e5ba_d5eeu64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..2000 {
            let nu = Nu::from_fn(|i, _| 2.0 * next() * if i < 3 { 1.0 } else { 0.7 });
            let rot = rotation_zyx(1.4 * next(), 1.4 * next(), 3.0 * next());
            let tau = Tau::from_fn(|_, _| 100.0 * next());
            let env = Environment {
                force: Tau::from_fn(|_, _| 20.0 * next()),
                acceleration: Nu::from_fn(|_, _| 0.1 * next()),
                current: Vec3::from_fn(|_, _| 0.5 * next()),
                current_rate: Vec3::from_fn(|_, _| 0.05 * next()),
            };
            let input = ControlInput::Generalized(tau);
            let slow = model.body_acceleration_explicit(&nu, &rot, &input, &env);
            let fast = model.body_acceleration(&nu, &rot, &input, &env);
            let forced = model.body_acceleration_forced(&nu, &rot, &(tau + env.force), &env);
            let scale = slow.amax().max(1.0);
            assert!(
                (fast - slow).amax() <= 1e-12 * scale,
                "{fast:?} vs {slow:?}"
            );
            assert!(
                (forced - slow).amax() <= 1e-12 * scale,
                "{forced:?} vs {slow:?}"
            );
            let calm = Environment {
                current: Vec3::zeros(),
                current_rate: Vec3::zeros(),
                ..env
            };
            let a = model.body_acceleration(&nu, &rot, &input, &calm);
            let b = model.body_acceleration_forced(&nu, &rot, &(tau + calm.force), &calm);
            assert_eq!(a, b);
        }
    }
}
