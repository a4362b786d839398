//! # baselines
//!
//! The seed paper's three baselines, each implementing [`auv_core::Controller`], outputting
//! the saturated generalised 6-DOF force like the ANS controller, and selectable by name from
//! `auvlab track --controller {qpso-mpc, anfsga, anfsmc}`:
//!
//! * [`fuzzy`]: membership functions, rule bases and defuzzification, shared by the two
//!   fuzzy sliding-mode controllers;
//! * [`anfsga`]: adaptive neuro-fuzzy sliding mode whose gains are tuned offline by the GA
//!   (after Javadi-Moghaddam & Bagheri 2010, reconstructed:
//!   `docs/baselines.md#anfsga-baselinesanfsga`);
//! * [`anfsmc`]: adaptive neuro-fuzzy sliding mode with online adaptation of its rule
//!   consequents and a nominal-model equivalent control (after Lakhekar, Waghmare &
//!   Vaidyanathan 2016, reconstructed: `docs/baselines.md#anfsmc-baselinesanfsmc`);
//! * [`mpc`]: receding-horizon control on the nominal nonlinear model solved by QPSO at each
//!   control instant (after Gan, Zhu & Ji 2018, reconstructed:
//!   `docs/baselines.md#1-qpso-mpc-what-it-is`), and the
//!   linearised-model MPC whose QP clarabel solves, as a cross-check of what QPSO reaches.
//!
//! Design choices, with references and measured figures: `docs/baselines.md`.
//!
//! # Example
//!
//! ```
//! use auv_core::{ControlInput, Controller, Eta, Measurement, Nu, Reference, ReferencePoint, Tau};
//! use auv_dynamics::Remus;
//! use baselines::anfsga::{AnfsgaController, AnfsgaParams, AnfsgaSettings};
//! use baselines::fuzzy::switching_rule_base;
//!
//! // ANFSGA's switching rule base defuzzifies to exactly sat(s/φ).
//! let flc = switching_rule_base();
//! for x in [-2.0, -0.5, 0.0, 0.25, 3.0] {
//!     assert!((flc.output([x]) - x.clamp(-1.0, 1.0)).abs() < 1e-12);
//! }
//!
//! /// Hold the pose η_d = (1 m, 0, 0, 0, 0, 0).
//! struct Hold;
//! impl Reference for Hold {
//!     fn at(&self, _t: f64) -> ReferencePoint {
//!         let eta = Eta::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
//!         ReferencePoint { eta, eta_dot: Eta::zeros(), eta_ddot: Eta::zeros() }
//!     }
//!     fn duration(&self) -> f64 {
//!         10.0
//!     }
//!     fn name(&self) -> &str {
//!         "hold"
//!     }
//! }
//!
//! let nominal = Remus::prestero();
//! let settings = AnfsgaSettings::new(0.01, Tau::repeat(1e5));
//! let mut anfsga = AnfsgaController::new(AnfsgaParams::default(), settings, &nominal)?;
//! let out = anfsga.control(0.0, &Measurement { eta: Eta::zeros(), nu: Nu::zeros() }, &Hold);
//! let ControlInput::Generalized(tau) = out.input else {
//!     panic!("ANFSGA outputs a generalised force")
//! };
//! assert!(tau[0] > 0.0 && !out.saturated);
//! # Ok::<(), baselines::BaselineError>(())
//! ```

pub mod anfsga;
pub mod anfsmc;
mod error;
pub mod fuzzy;
pub mod mpc;
mod params_table;

pub use error::{BaselineError, Error, Result};
