//! # auv-core
//!
//! The vocabulary every other auvlab crate speaks, and nothing else:
//!
//! * [`types`]: the fixed-size vectors of Fossen's notation (η, ν, τ) as nalgebra static types;
//! * [`Dynamics`]: a continuous-time model `ẋ = f(t, x, u)` over a [`StateVector`];
//! * [`integrate`]: the fixed-step classical RK4 used by every simulation (input held over the
//!   step) and an adaptive Dormand–Prince 5(4) used by tests as an accuracy oracle;
//! * [`ControlInput`] (actuators or a generalised force) and the control vocabulary
//!   ([`Controller`], [`Reference`], [`Measurement`]) that every controller shares;
//! * [`Environment`] and [`Disturbance`]: what the ocean does to the vehicle (an external
//!   body-frame force and an ocean current), so disturbance models plug into a vehicle model
//!   without the model knowing about them ([`Disturbed`]).
//!
//! * [`ParamVector`]: a controller's parameters as one named, bounded vector (the
//!   optimisers' search space and the name→value form of parameter files; with the `toml`
//!   feature, [`ParamToml`] reads and writes it as TOML).
//!
//! This crate has no I/O and depends on nothing in the workspace.

pub mod control;
pub mod environment;
pub mod error;
pub mod input;
pub mod integrate;
pub mod state;
pub mod tunable;
pub mod types;

pub use control::{
    ControlOutput, Controller, Measurement, Reference, ReferencePoint, tracking_error, wrap_angle,
};
pub use environment::{
    Disturbance, Disturbed, Environment, NoDisturbance, VehicleDynamics, VehicleSnapshot,
};
pub use error::CoreError;
pub use input::{ActuatorCommand, ControlInput, InputLimits, saturate_demand, saturate_direction};
pub use integrate::{DormandPrince45, DormandPrinceSettings, Rk4};
pub use state::StateVector;
#[cfg(feature = "toml")]
pub use tunable::ParamToml;
pub use tunable::{
    Encoding, ParamBound, ParamError, ParamKind, ParamValue, ParamVector, dof_major_name,
};
pub use types::*;

/// A continuous-time dynamical system `ẋ = f(t, x, u)`.
///
/// The input `u` is whatever drives the system (actuator commands, a generalised force, …);
/// integrators hold it constant over one step (zero-order hold).
pub trait Dynamics {
    /// The state that is integrated.
    type State: StateVector;
    /// The input held over one integration step.
    type Input;

    /// The state derivative `f(t, x, u)`.
    fn derivative(&self, t: f64, x: &Self::State, u: &Self::Input) -> Self::State;

    /// Maps a state back onto the manifold it lives on after an integration step
    /// (for example, renormalises a unit quaternion). The default does nothing.
    #[inline]
    fn project(&self, _x: &mut Self::State) {}
}

impl<D: Dynamics + ?Sized> Dynamics for &D {
    type State = D::State;
    type Input = D::Input;
    #[inline]
    fn derivative(&self, t: f64, x: &Self::State, u: &Self::Input) -> Self::State {
        (**self).derivative(t, x, u)
    }
    #[inline]
    fn project(&self, x: &mut Self::State) {
        (**self).project(x)
    }
}
