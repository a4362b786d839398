//! What the ocean does to the vehicle, and how it plugs into a vehicle model.
//!
//! A vehicle model implements [`VehicleDynamics`]: its derivative takes, besides the control
//! input, an [`Environment`] (an external body-frame force and an ocean current). A
//! [`Disturbance`] produces that environment from time and the vehicle's kinematic state.
//! [`Disturbed`] composes the two into an ordinary [`Dynamics`], so integrators, controllers
//! and closed loops never need to know whether, or which, disturbances act.

use crate::{Dynamics, Mat3, Nu, StateVector, Tau, Vec3};
use auvlab_simd::Real;
use nalgebra::{SVector, Vector3};

/// The ocean's action on the vehicle at one instant.
///
/// Generic over the lane type (`f64` by default; `F64x4` holds four runs' environments for
/// the lane-batched closed loop, `auvlab_simd`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Environment<T: Real = f64> {
    /// External generalised force in the body frame [X, Y, Z, K, M, N] (N, N·m): wave loads,
    /// lumped uncertainty d_i, … It is added to the right-hand side of M ν̇ = Σ forces.
    pub force: SVector<T, 6>,
    /// Additive body acceleration [u̇, v̇, ẇ, ṗ, q̇, ṙ] (m/s², rad/s²): the lumped uncertainty
    /// d_i of the paper's Section 2, U̇_s = M_s⁻¹ K_s + d_i, added after the mass matrix.
    pub acceleration: SVector<T, 6>,
    /// Ocean-current velocity in the NED frame (m/s). The model uses the relative velocity
    /// ν_r = ν − ν_c in its hydrodynamic terms (paper eq. (3); Fossen 2011, §8.3).
    pub current: Vector3<T>,
    /// Time derivative of the NED current velocity (m/s²), for the added-mass term M_A ν̇_c.
    pub current_rate: Vector3<T>,
}

impl<T: Real> Environment<T> {
    /// Every lane `env` (the environment shared by all runs of a batch).
    #[inline(always)]
    pub fn splat(env: &Environment) -> Self {
        Self {
            force: env.force.map(T::splat),
            acceleration: env.acceleration.map(T::splat),
            current: env.current.map(T::splat),
            current_rate: env.current_rate.map(T::splat),
        }
    }
}

impl Environment<f64> {
    /// No force and no current.
    pub const CALM: Environment = Environment {
        force: Tau::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        acceleration: Nu::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        current: Vec3::new(0.0, 0.0, 0.0),
        current_rate: Vec3::new(0.0, 0.0, 0.0),
    };

    /// `true` when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.force.iter().all(|v| v.is_finite())
            && self.acceleration.iter().all(|v| v.is_finite())
            && self.current.iter().all(|v| v.is_finite())
            && self.current_rate.iter().all(|v| v.is_finite())
    }
}

impl Default for Environment {
    fn default() -> Self {
        Self::CALM
    }
}

impl core::ops::Add for Environment {
    type Output = Environment;
    fn add(self, o: Environment) -> Environment {
        Environment {
            force: self.force + o.force,
            acceleration: self.acceleration + o.acceleration,
            current: self.current + o.current,
            current_rate: self.current_rate + o.current_rate,
        }
    }
}

/// The vehicle's kinematic state as a disturbance model sees it.
///
/// Attitude is given as the rotation matrix R (body → NED), so that a model integrating a
/// quaternion never has to produce Euler angles in its inner loop. For ZYX Euler angles
/// (φ, θ, ψ): `R[(2,0)] = −sin θ`, `R[(0,0)] = cos ψ cos θ`, `R[(1,0)] = sin ψ cos θ`.
/// Generic over the lane type (`f64` by default; `F64x4`: four runs' states).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleSnapshot<T: Real = f64> {
    /// Position of the body origin in NED (m); `position.z` is depth.
    pub position: Vector3<T>,
    /// Rotation body → NED.
    pub rotation: nalgebra::Matrix3<T>,
    /// Body velocity ν = [u, v, w, p, q, r].
    pub nu: SVector<T, 6>,
}

impl VehicleSnapshot {
    /// ZYX Euler angles (φ, θ, ψ) of the attitude, ψ and φ in (−π, π].
    pub fn euler(&self) -> Vec3 {
        euler_from_rotation(&self.rotation)
    }
}

impl<T: Real> VehicleSnapshot<T> {
    /// Lane `i`'s snapshot.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> VehicleSnapshot {
        VehicleSnapshot {
            position: self.position.map(|v| v.lane(i)),
            rotation: self.rotation.map(|v| v.lane(i)),
            nu: self.nu.map(|v| v.lane(i)),
        }
    }
}

impl<T: Real> Environment<T> {
    /// Lane `i`'s environment.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> Environment {
        Environment {
            force: self.force.map(|v| v.lane(i)),
            acceleration: self.acceleration.map(|v| v.lane(i)),
            current: self.current.map(|v| v.lane(i)),
            current_rate: self.current_rate.map(|v| v.lane(i)),
        }
    }

    /// Sets lane `i` to `env`.
    #[inline(always)]
    pub fn set_lane(&mut self, i: usize, env: &Environment) {
        for j in 0..6 {
            self.force[j].set_lane(i, env.force[j]);
            self.acceleration[j].set_lane(i, env.acceleration[j]);
        }
        for j in 0..3 {
            self.current[j].set_lane(i, env.current[j]);
            self.current_rate[j].set_lane(i, env.current_rate[j]);
        }
    }
}

/// ZYX Euler angles (φ, θ, ψ) of a rotation matrix (body → NED), φ and ψ in (−π, π].
#[inline]
pub fn euler_from_rotation(r: &Mat3) -> Vec3 {
    let theta = (-r[(2, 0)]).clamp(-1.0, 1.0).asin();
    Vec3::new(
        r[(2, 1)].atan2(r[(2, 2)]),
        theta,
        r[(1, 0)].atan2(r[(0, 0)]),
    )
}

/// A model of environmental disturbances.
///
/// It is a deterministic function of time and vehicle state once constructed (random
/// constants such as wave phases are drawn from a seed at construction), so it can be shared
/// between threads and evaluated at RK4's intermediate stages.
pub trait Disturbance: Send + Sync {
    /// The environment at time `t` for a vehicle in state `vehicle`.
    fn environment(&self, t: f64, vehicle: &VehicleSnapshot) -> Environment;

    /// The environments at time `t` of several runs, one per lane of `vehicle` (the
    /// lane-batched closed loop). Lane `i` must be, bit for bit,
    /// [`Disturbance::environment`] of lane `i`'s snapshot; the default computes exactly
    /// that, lane by lane. A model overrides it to compute what the lanes share once and the
    /// rest in lanes.
    #[inline]
    fn environment_lanes<T: Real>(&self, t: f64, vehicle: &VehicleSnapshot<T>) -> Environment<T>
    where
        Self: Sized,
    {
        let mut env = Environment::<T>::splat(&Environment::CALM);
        for i in 0..T::LANES {
            env.set_lane(i, &self.environment(t, &vehicle.lane(i)));
        }
        env
    }
}

/// No disturbance: always [`Environment::CALM`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NoDisturbance;

impl Disturbance for NoDisturbance {
    #[inline]
    fn environment(&self, _t: f64, _vehicle: &VehicleSnapshot) -> Environment {
        Environment::CALM
    }
}

impl<D: Disturbance + ?Sized> Disturbance for &D {
    #[inline]
    fn environment(&self, t: f64, vehicle: &VehicleSnapshot) -> Environment {
        (**self).environment(t, vehicle)
    }
}

impl<D: Disturbance + ?Sized> Disturbance for Box<D> {
    #[inline]
    fn environment(&self, t: f64, vehicle: &VehicleSnapshot) -> Environment {
        (**self).environment(t, vehicle)
    }
}

/// A vehicle model whose derivative depends on the ocean's [`Environment`].
pub trait VehicleDynamics {
    /// The integrated state.
    type State: StateVector;
    /// The control input held over a step.
    type Input;

    /// State derivative under environment `env`.
    fn derivative_in(
        &self,
        t: f64,
        x: &Self::State,
        u: &Self::Input,
        env: &Environment,
    ) -> Self::State;

    /// The kinematic snapshot a disturbance model needs.
    fn snapshot(&self, x: &Self::State) -> VehicleSnapshot;

    /// See [`Dynamics::project`].
    #[inline]
    fn project_state(&self, _x: &mut Self::State) {}
}

/// A vehicle model under a disturbance: an ordinary [`Dynamics`].
#[derive(Debug, Clone, Copy)]
pub struct Disturbed<'a, V: ?Sized, D: ?Sized> {
    /// The vehicle model.
    pub vehicle: &'a V,
    /// The disturbance acting on it.
    pub disturbance: &'a D,
}

impl<'a, V: ?Sized, D: ?Sized> Disturbed<'a, V, D> {
    /// Composes `vehicle` with `disturbance`.
    pub fn new(vehicle: &'a V, disturbance: &'a D) -> Self {
        Self {
            vehicle,
            disturbance,
        }
    }
}

impl<V: VehicleDynamics + ?Sized, D: Disturbance + ?Sized> Dynamics for Disturbed<'_, V, D> {
    type State = V::State;
    type Input = V::Input;
    #[inline]
    fn derivative(&self, t: f64, x: &Self::State, u: &Self::Input) -> Self::State {
        let env = self.disturbance.environment(t, &self.vehicle.snapshot(x));
        self.vehicle.derivative_in(t, x, u, &env)
    }
    #[inline]
    fn project(&self, x: &mut Self::State) {
        self.vehicle.project_state(x)
    }
}
