//! # auv-dynamics
//!
//! Prestero's six-degree-of-freedom model of the REMUS 100 AUV (T. Prestero, *Verification of
//! a Six-Degree of Freedom Simulation Model for the REMUS Autonomous Underwater Vehicle*, MIT
//! 2001), written in Fossen's notation (paper eq. (1) and Appendix A):
//!
//! ```text
//! M_s ν̇ = f_hs(η) + f_rb(ν) + f_hd(ν_r) + τ + τ_env + M_A ν̇_c        (body frame)
//! η̇ = J(η) ν                                                          (kinematics)
//! ```
//!
//! * [`RemusParams`]: every coefficient under Prestero's name, loadable from TOML, with
//!   Prestero's set embedded as the default vehicle;
//! * [`Remus`]: the model (constant mass matrix M_s of eq. A.1 inverted once), the force sums
//!   ΣX…ΣN, the actuator and generalised-force inputs ([`ControlInput`]);
//! * two state representations that integrate the same equations: [`EulerForm`] (12 states
//!   (ν, η), Euler-angle kinematics, the form of the paper and of most ports) and
//!   [`QuaternionForm`] (13 states, attitude as a unit quaternion: no trigonometry and no
//!   singularity in the integrator; the fast path);
//! * [`earth`]: the earth-fixed form of paper eqs. (6)–(8): M_η, C_η, D_η, g_η, G(ζ), R(ζ);
//! * `Remus` implements [`auv_core::NominalModel`], so every model-based controller can use
//!   it as its nominal model; the kinematics are vehicle-independent and live in
//!   [`auv_core::kinematics`] ([`kinematics`] re-exports the paths used elsewhere);
//! * [`sim`]: fixed-step open-loop runs;
//! * [`DEFAULT_TAU_MAX`]: the vehicle's default force limits.
//!
//! Sign conventions (Prestero): a positive rudder angle δr produces +Y at the tail and a
//! negative yaw moment, turning the vehicle to port; a positive stern-plane angle δs
//! produces −Z at the tail and a negative pitch moment, pitching the nose down.
//!
//! # Example
//!
//! ```
//! use auv_core::{Eta, Nu};
//! use auv_dynamics::{Remus, earth};
//!
//! let model = Remus::prestero();
//! // Level, at the cruise speed of 1.5 m/s: the lumped term G(ζ) of paper eq. (8), the
//! // acceleration of every non-control force in the earth frame, decelerates the vehicle.
//! let g = earth::lumped_g(&model, &Eta::zeros(), &Nu::new(1.5, 0.0, 0.0, 0.0, 0.0, 0.0));
//! assert!(g.iter().all(|a| a.is_finite()));
//! assert!(g[0] < 0.0);
//! ```

mod current_load;
pub mod earth;
mod error;
pub mod forms;
pub mod kinematics;
mod limits;
mod model;
mod nominal;
mod params;
pub mod sim;

pub use auv_core::{ActuatorCommand, ControlInput, InputLimits};
pub use error::{DynamicsError, Error, Result};
pub use forms::{EulerForm, QuaternionForm, VehicleState};
pub use limits::DEFAULT_TAU_MAX;
pub use model::{BodyCurrent, Remus, body_current};
pub use params::{PRESTERO_REMUS_TOML, PRESTERO_YVV131_TOML, RemusParams, VEHICLE_NAMES};

/// The README's "Using the crates" example, compiled and run by `cargo test --doc`.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
