//! # auv-core
//!
//! The vocabulary every other auvlab crate speaks, and nothing else:
//!
//! * [`types`]: the fixed-size vectors of Fossen's notation (η, ν, τ) as nalgebra static types;
//! * [`Dynamics`]: a continuous-time model `ẋ = f(t, x, u)` over a [`StateVector`];
//! * [`integrate`]: the fixed-step classical RK4 used by every simulation (input held over the
//!   step) and an adaptive Dormand–Prince 5(4) used by tests as an accuracy oracle;
//! * [`TauLimits`]: validated per-axis limits of the generalised force;
//! * [`ControlInput`] (actuators or a generalised force) and the control vocabulary
//!   ([`Controller`], [`Reference`], [`Measurement`]) that every controller shares;
//! * [`kinematics`]: the vehicle-independent kinematics J(η), J(η)⁻¹, J̇(η, ν), the
//!   controllers' per-step [`Attitude`], quaternions;
//! * [`NominalModel`]: what a model-based controller knows of the vehicle (M₀, the free
//!   forces, G₀), so controllers are written against any vehicle model;
//! * [`sliding`]: the sliding-mode skeleton ([`SlidingFrame`]) the adaptive sliding-mode
//!   controllers share;
//! * [`Environment`] and [`Disturbance`]: what the ocean does to the vehicle (an external
//!   body-frame force and an ocean current), so disturbance models plug into a vehicle model
//!   without the model knowing about them ([`Disturbed`]).
//!
//! * [`ParamVector`]: a controller's parameters as one named, bounded vector (the
//!   optimisers' search space and the name→value form of parameter files; with the `toml`
//!   feature, [`ParamToml`] reads and writes it as TOML).
//!
//! This crate has no I/O and depends on nothing in the workspace.
//!
//! # Example
//!
//! ```
//! use auv_core::{Eta, Tau, saturate_direction, tracking_error};
//!
//! // e = η_d − η with the angle errors wrapped to (−π, π]: a heading of 3.1 rad against a
//! // measured −3.1 rad is 0.083 rad short, not 6.2 rad ahead.
//! let e = tracking_error(
//!     &Eta::new(0.0, 0.0, 0.0, 0.0, 0.0, 3.1),
//!     &Eta::new(1.0, 0.0, 0.0, 0.0, 0.0, -3.1),
//! );
//! assert_eq!(e[0], -1.0);
//! assert!((e[5] - (6.2 - std::f64::consts::TAU)).abs() < 1e-12);
//!
//! // Direction-preserving saturation scales the whole generalised force by the worst axis.
//! let demand = Tau::new(600.0, 150.0, 0.0, 0.0, 0.0, 0.0);
//! let (tau, rho) = saturate_direction(&demand, &Tau::repeat(300.0));
//! assert_eq!(rho, 2.0);
//! assert_eq!((tau[0], tau[1]), (300.0, 75.0));
//! ```

pub mod control;
pub mod environment;
pub mod error;
pub mod input;
pub mod integrate;
pub mod kinematics;
pub mod lane_control;
pub mod limits;
pub mod nominal;
pub mod sliding;
pub mod state;
pub mod tunable;
pub mod types;

pub use control::{
    ControlOutput, Controller, Measurement, Reference, ReferencePoint, tracking_error, wrap_angle,
};
pub use environment::{
    Disturbance, Disturbed, Environment, NoDisturbance, VehicleDynamics, VehicleSnapshot,
};
pub use error::{CoreError, Error, InvalidValue, OutOfBounds, Result, WrongLength};
pub use input::{ActuatorCommand, ControlInput, InputLimits, saturate_demand, saturate_direction};
pub use integrate::{DormandPrince45, DormandPrinceSettings, Rk4, Stage};
pub use kinematics::{Attitude, EarthRates};
pub use lane_control::LaneController;
pub use limits::TauLimits;
pub use nominal::NominalModel;
pub use sliding::{SlidingFrame, body_state_inputs, body_state_inputs_lanes};
pub use state::{AddScaled, StateVector};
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
