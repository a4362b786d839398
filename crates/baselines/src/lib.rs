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

pub mod anfsga;
pub mod anfsmc;
mod error;
pub mod fuzzy;
pub mod mpc;
mod params_table;

pub use error::BaselineError;

/// The crate's error type under its conventional name.
pub type Error = BaselineError;
