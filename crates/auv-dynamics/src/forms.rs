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
use crate::kinematics::{
    euler_from_rotation, euler_rate_matrix, quaternion_from_euler, quaternion_rate,
    rotation_from_quaternion, rotation_zyx, unwrap_near,
};
use auv_core::ControlInput;
use auv_core::{Environment, Eta, Nu, Vec3, Vec12, VehicleDynamics, VehicleSnapshot};
use nalgebra::{SVector, Vector4};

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
        let nu: Nu = x.fixed_rows::<6>(0).into_owned();
        let q: Vector4<f64> = x.fixed_rows::<4>(9).into_owned();
        let rot = rotation_from_quaternion(&q);
        let nu_dot = self.0.body_acceleration(&nu, &rot, u, env);
        let pos_dot = rot * Vec3::new(nu[0], nu[1], nu[2]);
        let q_dot = quaternion_rate(&q, &Vec3::new(nu[3], nu[4], nu[5]));
        let mut dx = Vec13::zeros();
        dx.fixed_rows_mut::<6>(0).copy_from(&nu_dot);
        dx.fixed_rows_mut::<3>(6).copy_from(&pos_dot);
        dx.fixed_rows_mut::<4>(9).copy_from(&q_dot);
        dx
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
        let n = (x[9] * x[9] + x[10] * x[10] + x[11] * x[11] + x[12] * x[12]).sqrt();
        let inv = 1.0 / n;
        for i in 9..13 {
            x[i] *= inv;
        }
    }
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
