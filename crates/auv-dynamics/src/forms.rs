//! Two state representations of the same equations.
//!
//! * [`EulerForm`]: x = (ν, η) ∈ ℝ¹², Prestero's order (u, v, w, p, q, r, x, y, z, φ, θ, ψ),
//!   with η̇ = J(η)ν in ZYX Euler angles. This is the form of the paper and of most ports;
//!   it is singular at θ = ±90°.
//! * [`QuaternionForm`]: x = (ν, p, q) ∈ ℝ¹³, position p in NED and attitude as a unit
//!   quaternion q = [η, ε₁, ε₂, ε₃]. The rotation matrix is a polynomial in q, so a derivative
//!   needs no trigonometric function at all; the quaternion is renormalised after each step.
//!   This is the fast path used by simulations; Euler angles are produced only where read.
//!
//! Both integrate the same vector field; RK4 at 0.01 s gives results that agree far below
//! 1e-6 over 20 s (see the tests).

use crate::Remus;
use crate::model::Fused;
use auv_core::ControlInput;
use auv_core::Rk4;
use auv_core::kinematics::{
    euler_from_rotation, euler_rate_matrix, quaternion_from_euler, quaternion_rate,
    rotation_from_quaternion, rotation_zyx, unwrap_near,
};
use auv_core::{Environment, Eta, Nu, Tau, Vec3, Vec12, VehicleDynamics, VehicleSnapshot};
use auvlab_simd::Real;
use nalgebra::{Matrix3, SVector, Vector3, Vector4};

/// 13-vector (ν, position, quaternion).
pub type Vec13 = SVector<f64, 13>;

/// sin θ of a quaternion-form state: −R₃₁ = −2(ε₁ε₃ − ηε₂). Envelope checks on the pitch
/// angle need no trigonometry.
#[inline]
pub fn sin_pitch(x: &Vec13) -> f64 {
    -2.0 * (x[10] * x[12] - x[9] * x[11])
}

/// A vehicle state in the user-facing form: pose η and body velocity ν.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleState {
    /// η = [x, y, z, φ, θ, ψ].
    pub eta: Eta,
    /// ν = [u, v, w, p, q, r].
    pub nu: Nu,
}

impl VehicleState {
    /// From η and ν.
    pub fn new(eta: Eta, nu: Nu) -> Self {
        Self { eta, nu }
    }

    /// The Euler-form state vector (ν, η).
    pub fn to_euler_vector(&self) -> Vec12 {
        let mut x = Vec12::zeros();
        x.fixed_rows_mut::<6>(0).copy_from(&self.nu);
        x.fixed_rows_mut::<6>(6).copy_from(&self.eta);
        x
    }

    /// From an Euler-form state vector (ν, η).
    pub fn from_euler_vector(x: &Vec12) -> Self {
        Self {
            nu: x.fixed_rows::<6>(0).into_owned(),
            eta: x.fixed_rows::<6>(6).into_owned(),
        }
    }

    /// The quaternion-form state vector (ν, position, q).
    pub fn to_quaternion_vector(&self) -> Vec13 {
        let q = quaternion_from_euler(self.eta[3], self.eta[4], self.eta[5]);
        let mut x = Vec13::zeros();
        x.fixed_rows_mut::<6>(0).copy_from(&self.nu);
        x.fixed_rows_mut::<3>(6)
            .copy_from(&self.eta.fixed_rows::<3>(0));
        x.fixed_rows_mut::<4>(9).copy_from(&q);
        x
    }

    /// From a quaternion-form state vector; φ and ψ are put on the branch nearest to
    /// `previous` (pass the previous state to keep the angles continuous, unwrapped).
    pub fn from_quaternion_vector(x: &Vec13, previous: Option<&VehicleState>) -> Self {
        let q: Vector4<f64> = x.fixed_rows::<4>(9).into_owned();
        let mut e = euler_from_rotation(&rotation_from_quaternion(&q));
        if let Some(prev) = previous {
            e.x = unwrap_near(e.x, prev.eta[3]);
            e.z = unwrap_near(e.z, prev.eta[5]);
        }
        Self {
            nu: x.fixed_rows::<6>(0).into_owned(),
            eta: Eta::new(x[6], x[7], x[8], e.x, e.y, e.z),
        }
    }

    /// `true` when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.eta.iter().chain(self.nu.iter()).all(|v| v.is_finite())
    }
}

/// The model with Euler-angle kinematics; state (ν, η).
#[derive(Debug, Clone, Copy)]
pub struct EulerForm<'a>(pub &'a Remus);

impl VehicleDynamics for EulerForm<'_> {
    type State = Vec12;
    type Input = ControlInput;

    #[inline]
    fn derivative_in(&self, _t: f64, x: &Vec12, u: &ControlInput, env: &Environment) -> Vec12 {
        let nu: Nu = x.fixed_rows::<6>(0).into_owned();
        let (phi, theta, psi) = (x[9], x[10], x[11]);
        let rot = rotation_zyx(phi, theta, psi);
        let nu_dot = self.0.body_acceleration(&nu, &rot, u, env);
        let pos_dot = rot * Vec3::new(nu[0], nu[1], nu[2]);
        let ang_dot = euler_rate_matrix(phi, theta) * Vec3::new(nu[3], nu[4], nu[5]);
        let mut dx = Vec12::zeros();
        dx.fixed_rows_mut::<6>(0).copy_from(&nu_dot);
        dx.fixed_rows_mut::<3>(6).copy_from(&pos_dot);
        dx.fixed_rows_mut::<3>(9).copy_from(&ang_dot);
        dx
    }

    fn snapshot(&self, x: &Vec12) -> VehicleSnapshot {
        VehicleSnapshot {
            position: Vec3::new(x[6], x[7], x[8]),
            rotation: rotation_zyx(x[9], x[10], x[11]),
            nu: x.fixed_rows::<6>(0).into_owned(),
        }
    }
}

impl auv_core::Dynamics for EulerForm<'_> {
    type State = Vec12;
    type Input = ControlInput;
    #[inline]
    fn derivative(&self, t: f64, x: &Vec12, u: &ControlInput) -> Vec12 {
        self.derivative_in(t, x, u, &Environment::CALM)
    }
}

/// The model with quaternion kinematics; state (ν, position, q).
#[derive(Debug, Clone, Copy)]
pub struct QuaternionForm<'a>(pub &'a Remus);

impl VehicleDynamics for QuaternionForm<'_> {
    type State = Vec13;
    type Input = ControlInput;

    #[inline(always)]
    fn derivative_in(&self, _t: f64, x: &Vec13, u: &ControlInput, env: &Environment) -> Vec13 {
        quaternion_derivative(x, |nu, rot| self.0.body_acceleration(nu, rot, u, env))
    }

    fn snapshot(&self, x: &Vec13) -> VehicleSnapshot {
        let q: Vector4<f64> = x.fixed_rows::<4>(9).into_owned();
        VehicleSnapshot {
            position: Vec3::new(x[6], x[7], x[8]),
            rotation: rotation_from_quaternion(&q),
            nu: x.fixed_rows::<6>(0).into_owned(),
        }
    }

    #[inline(always)]
    fn project_state(&self, x: &mut Vec13) {
        normalise_quaternion(x);
    }
}

/// The quaternion of a quaternion-form state renormalised to unit length (lane-generic).
#[inline(always)]
fn normalise_quaternion<T: Real>(x: &mut SVector<T, 13>) {
    let n = (x[9] * x[9] + x[10] * x[10] + x[11] * x[11] + x[12] * x[12]).sqrt();
    let inv = T::one() / n;
    for i in 9..13 {
        x[i] *= inv;
    }
}

impl QuaternionForm<'_> {
    /// The derivative for a state-independent force `forcing` (control + external force,
    /// see [`Remus::body_acceleration_forced`]) under the rest of `env`.
    #[inline(always)]
    pub(crate) fn derivative_forced(&self, x: &Vec13, forcing: &Tau, env: &Environment) -> Vec13 {
        quaternion_derivative(x, |nu, rot| {
            self.0.body_acceleration_forced(nu, rot, forcing, env)
        })
    }

    /// One classical RK4 step of size `h` with the input and the environment held over the
    /// step (the closed loop's zero-order hold and held disturbance sampling), then the
    /// quaternion renormalised: `auv_core::Rk4::step` on `Disturbed<QuaternionForm, held
    /// environment>`, through the same [`Rk4::stages`]. For a generalised force the
    /// saturated control force plus `env.force` is summed once, not once per stage.
    ///
    /// The closed loop's fast path (called by `experiments`), not a stable API: hidden from
    /// the documentation.
    #[doc(hidden)]
    #[inline]
    pub fn rk4_step_held(
        &self,
        h: f64,
        x: &Vec13,
        input: &ControlInput,
        env: &Environment,
    ) -> Vec13 {
        let mut next = match input {
            ControlInput::Generalized(_) => {
                let forcing = self.0.control_force(input, 0.0) + env.force;
                let has_current = env.current != Vec3::zeros() || env.current_rate != Vec3::zeros();
                if let Some(next) = self.rk4_step_forced(h, x, &forcing, env, has_current) {
                    return next;
                }
                Rk4::stages(h, 0.0, x, |_, x: &Vec13| {
                    self.derivative_forced(x, &forcing, env)
                })
            }
            ControlInput::Actuators(_) => Rk4::stages(h, 0.0, x, |_, x: &Vec13| {
                self.derivative_in(0.0, x, input, env)
            }),
        };
        self.project_state(&mut next);
        next
    }
}

impl QuaternionForm<'_> {
    /// One RK4 step of size `h` with a state-independent force `forcing` (the saturated
    /// generalised force plus `env.force`, summed) and the environment held, through the fused
    /// kernel of a laterally symmetric vehicle, then the quaternion renormalised; `None` for
    /// a vehicle without the kernel. Written once over the lane type: at `T = f64` it is
    /// [`QuaternionForm::rk4_step_held`]'s step for a generalised force (which calls it), and
    /// at `T = F64x4` it advances four runs, each lane bit for bit the one run's step.
    /// `has_current`: whether `env` has a current or a current rate (uniform over the lanes).
    ///
    /// The closed loop's fast path, not a stable API: hidden from the documentation.
    #[doc(hidden)]
    #[inline(always)]
    pub fn rk4_step_forced<T: Real>(
        &self,
        h: f64,
        x: &SVector<T, 13>,
        forcing: &SVector<T, 6>,
        env: &Environment<T>,
        has_current: bool,
    ) -> Option<SVector<T, 13>> {
        let stage = ForcedStage {
            fused: self.0.fused()?,
            forcing,
            env,
            has_current,
        };
        let mut next = Rk4::stages(h, 0.0, x, stage);
        normalise_quaternion(&mut next);
        Some(next)
    }
}

/// The stage function of [`QuaternionForm::rk4_step_forced`], compiled into its caller
/// (`#[inline(always)]`, called once in the stage loop of [`Rk4::stages`]): inside an AVX2
/// build of the lane batch it runs as AVX2 code.
struct ForcedStage<'a, T: Real> {
    fused: Fused<'a>,
    forcing: &'a SVector<T, 6>,
    env: &'a Environment<T>,
    has_current: bool,
}

impl<T: Real> auv_core::Stage<SVector<T, 13>> for ForcedStage<'_, T> {
    #[inline(always)]
    fn eval(&mut self, _t: f64, x: &SVector<T, 13>) -> SVector<T, 13> {
        // `quaternion_derivative` without its closure, which would be left out of line.
        let (nu, rot) = quaternion_split(x);
        let nu_dot =
            self.fused
                .forced_acceleration(&nu, &rot, self.forcing, self.env, self.has_current);
        quaternion_assemble(x, &nu, &rot, &nu_dot)
    }
}

/// ẋ of the quaternion form (ν̇, ṗ = Rν, q̇ = ½ q ⊗ ω) with ν̇ = `acceleration(ν, R)`: the
/// kinematics both derivatives share, generic over the lane type.
#[inline(always)]
fn quaternion_derivative<T: Real>(
    x: &SVector<T, 13>,
    acceleration: impl FnOnce(&SVector<T, 6>, &Matrix3<T>) -> SVector<T, 6>,
) -> SVector<T, 13> {
    let (nu, rot) = quaternion_split(x);
    let nu_dot = acceleration(&nu, &rot);
    quaternion_assemble(x, &nu, &rot, &nu_dot)
}

/// ν and R(q) of a quaternion-form state: the first half of [`quaternion_derivative`].
#[inline(always)]
fn quaternion_split<T: Real>(x: &SVector<T, 13>) -> (SVector<T, 6>, Matrix3<T>) {
    let nu: SVector<T, 6> = x.fixed_rows::<6>(0).into_owned();
    let q: Vector4<T> = x.fixed_rows::<4>(9).into_owned();
    (nu, rotation_from_quaternion(&q))
}

/// ẋ from ν̇, ν and R(q): the second half of [`quaternion_derivative`].
#[inline(always)]
fn quaternion_assemble<T: Real>(
    x: &SVector<T, 13>,
    nu: &SVector<T, 6>,
    rot: &Matrix3<T>,
    nu_dot: &SVector<T, 6>,
) -> SVector<T, 13> {
    let q: Vector4<T> = x.fixed_rows::<4>(9).into_owned();
    let pos_dot = rot * Vector3::new(nu[0], nu[1], nu[2]);
    let q_dot = quaternion_rate(&q, &Vector3::new(nu[3], nu[4], nu[5]));
    // Written out: `zeros()` and `copy_from` go through nalgebra's generic iterators, which
    // are not always inlined into a lane batch's AVX2 build.
    SVector::from([
        nu_dot[0], nu_dot[1], nu_dot[2], nu_dot[3], nu_dot[4], nu_dot[5], pos_dot[0], pos_dot[1],
        pos_dot[2], q_dot[0], q_dot[1], q_dot[2], q_dot[3],
    ])
}

impl auv_core::Dynamics for QuaternionForm<'_> {
    type State = Vec13;
    type Input = ControlInput;
    #[inline(always)]
    fn derivative(&self, t: f64, x: &Vec13, u: &ControlInput) -> Vec13 {
        self.derivative_in(t, x, u, &Environment::CALM)
    }
    #[inline(always)]
    fn project(&self, x: &mut Vec13) {
        self.project_state(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use auv_core::{Disturbance, Disturbed};

    struct Held(Environment);
    impl Disturbance for Held {
        fn environment(&self, _t: f64, _v: &VehicleSnapshot) -> Environment {
            self.0
        }
    }

    /// `rk4_step_held` is `Rk4::step` on the held environment: bit for bit without a
    /// current (same sums, same operation order), to rounding with one (fused kernel).
    #[test]
    fn held_step_equals_the_generic_rk4() {
        let model = Remus::prestero();
        let form = QuaternionForm(&model);
        let rk4 = Rk4::new(0.01).unwrap();
        let x0 = VehicleState::new(
            Eta::new(1.0, -2.0, 3.0, 0.4, -0.3, 2.0),
            Nu::new(1.3, 0.4, -0.2, 0.3, -0.1, 0.2),
        )
        .to_quaternion_vector();
        let tau = Tau::new(40.0, -300.0, 80.0, 2.0, -15.0, 9.0);
        let inputs = [ControlInput::Generalized(tau), model.actuators(0.1, -0.05)];
        let calm = Environment::CALM;
        let forced = Environment {
            force: Tau::new(3.0, -2.0, 1.0, 0.1, -0.2, 0.3),
            acceleration: Nu::new(0.01, -0.02, 0.03, 0.0, 0.01, -0.01),
            ..Environment::CALM
        };
        let current = Environment {
            current: Vec3::new(0.3, -0.2, 0.05),
            current_rate: Vec3::new(0.01, 0.02, -0.01),
            ..forced
        };
        for input in &inputs {
            for (env, exact) in [(calm, true), (forced, true), (current, false)] {
                let (mut a, mut b) = (x0, x0);
                for k in 0..200 {
                    a = form.rk4_step_held(0.01, &a, input, &env);
                    b = rk4.step(
                        &Disturbed::new(&form, &Held(env)),
                        k as f64 * 0.01,
                        &b,
                        input,
                    );
                }
                if exact {
                    assert_eq!(a, b, "{input:?} {env:?}");
                } else {
                    assert!((a - b).amax() < 1e-12, "{:e}", (a - b).amax());
                }
            }
        }
    }
}
