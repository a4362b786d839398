//! The REMUS model: constant mass matrix (eq. A.1), the force sums ΣX…ΣN written out, and
//! the one dispatcher that picks the fused kernel of `symmetric.rs` where it applies.

mod symmetric;

use crate::{DynamicsError, RemusParams};
use auv_core::kinematics::skew;
use auv_core::{ActuatorCommand, ControlInput, InputLimits};
use auv_core::{Environment, Mat3, Mat6, Nu, Tau, Vec3};
use auvlab_simd::Real;
use nalgebra::{Matrix3, SVector, Vector3};
use symmetric::SymmetricKernel;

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
        model.symmetric = SymmetricKernel::new(&model.params, &model.m_s);
        Ok(model)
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
        auv_core::TauLimits::new(limits.tau_max)?;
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
    /// current (x_g = y_g = 0, no products of inertia). For the tests that pin the kernel.
    #[cfg(test)]
    pub(crate) fn uses_symmetric_kernel(&self) -> bool {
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
    /// Generic over the lane type (`f64`, or four runs in `auvlab_simd::F64x4`).
    #[inline(always)]
    pub fn restoring<T: Real>(&self, gb: &Vector3<T>) -> SVector<T, 6> {
        let f = gb * T::splat(self.params.weight - self.params.buoyancy);
        let mo = self.restoring_lever.map(T::splat).cross(gb);
        SVector::<T, 6>::new(f.x, f.y, f.z, mo.x, mo.y, mo.z)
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
        self.acceleration(nu, rot, Forcing::Input(input), env)
    }

    /// [`Remus::body_acceleration`] for an input whose force does not depend on the state (a
    /// saturated generalised force), with `forcing` = control force + `env.force` already
    /// summed: the closed loop computes it once per step instead of once per RK4 stage.
    /// `env.force` itself is not read; `env.acceleration` and the current are.
    #[inline(always)]
    pub(crate) fn body_acceleration_forced(
        &self,
        nu: &Nu,
        rot: &Mat3,
        forcing: &Tau,
        env: &Environment,
    ) -> Nu {
        self.acceleration(nu, rot, Forcing::Summed(forcing), env)
    }

    /// The one dispatcher behind both entry points. A symmetric vehicle takes the fused
    /// kernel at zero current (for any input: the fins' force is evaluated at ν's surge
    /// first) and under a current when the force is state-independent; a general vehicle
    /// takes the explicit sums at zero current (ν_r = ν, no M_A ν̇_c term); the rest (fins
    /// under a current, a general vehicle under a current) goes to
    /// [`Remus::body_acceleration_explicit`]. Each branch keeps its own summation order: the
    /// two entry points agree bit for bit where they take the fused kernel (tested), to
    /// rounding elsewhere (a pre-summed force is added in one piece).
    #[inline(always)]
    fn acceleration(&self, nu: &Nu, rot: &Mat3, forcing: Forcing<'_>, env: &Environment) -> Nu {
        let has_current = env.current != Vec3::zeros() || env.current_rate != Vec3::zeros();
        let gb = Vec3::new(rot[(2, 0)], rot[(2, 1)], rot[(2, 2)]);
        match (&self.symmetric, has_current) {
            (Some(k), false) => {
                let tau = forcing.total(self, nu[0], env);
                k.acceleration(self, nu, &gb, &tau) + env.acceleration
            }
            // Under a current the fins' force depends on the relative surge: only a
            // state-independent force takes the fused kernel.
            (Some(k), true) if forcing.is_state_independent() => {
                let tau = forcing.total(self, 0.0, env);
                k.current_acceleration(self, nu, rot, &tau, env)
            }
            (None, false) => {
                let free =
                    self.restoring(&gb) + self.rigid_body_coriolis(nu) + self.hydrodynamic(nu);
                self.m_s_inv * forcing.add_to(free, self, nu[0], env) + env.acceleration
            }
            _ => match forcing {
                Forcing::Input(input) => self.body_acceleration_explicit(nu, rot, input, env),
                Forcing::Summed(total) => {
                    let env = Environment {
                        force: *total,
                        ..*env
                    };
                    let input = ControlInput::Generalized(Tau::zeros());
                    self.body_acceleration_explicit(nu, rot, &input, &env)
                }
            },
        }
    }

    /// ν̇ for a state-independent force `total` (control + external, summed) through the fused
    /// kernel of a laterally symmetric vehicle, `None` for a vehicle without one: the branch
    /// of the dispatcher that the closed loop's held steps take, generic over the lane type
    /// (`f64`, or four runs in `auvlab_simd::F64x4`; the same operations in each lane).
    /// `has_current` says whether `env` has a current or a current rate (the batched loop
    /// shares the current between its lanes and decides once).
    #[inline(always)]
    pub(crate) fn fused(&self) -> Option<Fused<'_>> {
        self.symmetric.as_ref().map(|kernel| Fused {
            model: self,
            kernel,
        })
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

/// The fused kernel of a laterally symmetric vehicle, with its vehicle ([`Remus::fused`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fused<'a> {
    model: &'a Remus,
    kernel: &'a SymmetricKernel,
}

impl Fused<'_> {
    /// ν̇ for a state-independent force `total` (control + external, summed): the branch of
    /// the dispatcher that the closed loop's held steps take, generic over the lane type
    /// (`f64`, or four runs in `auvlab_simd::F64x4`; the same operations in each lane).
    /// `has_current` says whether `env` has a current or a current rate (the batched loop
    /// shares the current between its lanes and decides once).
    #[inline(always)]
    pub(crate) fn forced_acceleration<T: Real>(
        &self,
        nu: &SVector<T, 6>,
        rot: &Matrix3<T>,
        total: &SVector<T, 6>,
        env: &Environment<T>,
        has_current: bool,
    ) -> SVector<T, 6> {
        if has_current {
            self.kernel
                .current_acceleration(self.model, nu, rot, total, env)
        } else {
            let gb = Vector3::new(rot[(2, 0)], rot[(2, 1)], rot[(2, 2)]);
            self.kernel.acceleration(self.model, nu, &gb, total) + env.acceleration
        }
    }
}

/// Where the dispatcher takes the state-independent part of the forces from.
#[derive(Debug, Clone, Copy)]
enum Forcing<'a> {
    /// A control input (saturated at the relative surge speed) plus `env.force`.
    Input(&'a ControlInput),
    /// The control force plus `env.force`, already summed (a generalised force).
    Summed(&'a Tau),
}

impl Forcing<'_> {
    /// `true` unless the force depends on the state (fins: on the surge speed).
    #[inline(always)]
    fn is_state_independent(&self) -> bool {
        !matches!(self, Forcing::Input(ControlInput::Actuators(_)))
    }

    /// Control force + `env.force` at relative surge speed `u_r`.
    #[inline(always)]
    fn total(&self, model: &Remus, u_r: f64, env: &Environment) -> Tau {
        match self {
            Forcing::Input(input) => model.control_force(input, u_r) + env.force,
            Forcing::Summed(total) => **total,
        }
    }

    /// `acc` + control force + `env.force`, added in that order.
    #[inline(always)]
    fn add_to(&self, acc: Tau, model: &Remus, u_r: f64, env: &Environment) -> Tau {
        match self {
            Forcing::Input(input) => acc + model.control_force(input, u_r) + env.force,
            Forcing::Summed(total) => acc + **total,
        }
    }
}

/// The ocean current of `env` seen from the body (Fossen 2011, §10.3): the relative
/// velocity ν_r = ν − [ν_c; 0] with ν_c = Rᵀ v_c, the body-frame current rate
/// ν̇_c = Rᵀ v̇_c − ω × ν_c, and ω × ν_c itself. Generic over the lane type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyCurrent<T: Real = f64> {
    /// ν_r = ν − [ν_c; 0].
    pub nu_r: SVector<T, 6>,
    /// ν̇_c = Rᵀ v̇_c − ω × ν_c.
    pub nuc_dot: Vector3<T>,
    /// ω × ν_c.
    pub w_cross_nuc: Vector3<T>,
}

/// [`BodyCurrent`] for body velocity `nu`, attitude `rot` (body → NED) and the current and
/// current rate of `env`.
#[inline(always)]
pub fn body_current<T: Real>(
    nu: &SVector<T, 6>,
    rot: &Matrix3<T>,
    env: &Environment<T>,
) -> BodyCurrent<T> {
    let w = Vector3::new(nu[3], nu[4], nu[5]);
    let rt = rot.transpose();
    let nuc = rt * env.current;
    let w_cross_nuc = w.cross(&nuc);
    BodyCurrent {
        nu_r: SVector::<T, 6>::new(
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
