//! Model predictive control on the nominal nonlinear model
//! (`docs/baselines.md#1-qpso-mpc-what-it-is`):
//! QPSO-MPC (after Gan, Zhu & Ji 2018, reconstructed) and, as its cross-check, the
//! linearised-model MPC whose QP clarabel solves.
//!
//! # The three elements
//!
//! * **Prediction model**: the nominal REMUS (`auv_dynamics::Remus`, the same equations as
//!   the plant with nominal parameters; never the disturbed or perturbed plant) in the
//!   quaternion form, integrated by RK4 at h = T_s / `substeps` with the input held over
//!   each sample time. The MPC therefore knows the whole nominal model, while ANS knows only
//!   M₀: an asymmetry in the MPC's favour that reports must state
//!   (`docs/baselines.md#model-knowledge-and-fairness`).
//! * **Receding optimisation**: at each control instant t the decision vector
//!   z = [τ₀; …; τ_{N_c−1}] (absolute body forces, box |τ| ≤ τ_max, move blocking
//!   τ_k = τ_{N_c−1} for k ≥ N_c) minimises the cost of [`QpsoMpcParams`] over N_p samples;
//!   τ₀ is applied and held for T_s. [`QpsoMpc`] minimises it with the metaheuristics
//!   crate's [`metaheuristics::Qpso`] (sequential evaluation, warm-started swarm, one seeded
//!   stream per instant); [`LinearMpc`] by SQP with clarabel QPs ([`solve_linearised`]).
//! * **Feedback correction** (`offset_free`): a constant body-acceleration estimate d̂ is
//!   added to ν̇ in the prediction and updated at each instant by
//!   d̂ ← d̂ + α_d (ν_k − ν̂_{k|k−1}) / T_s, where ν̂_{k|k−1} is the one-step prediction made
//!   at the previous instant with the input actually applied. It gives the MPC integral
//!   action against currents, waves and model error.
//!
//! # Control rate and hold
//!
//! The closed loop (`experiments::run_closed_loop`) calls every controller once per control
//! period (the simulation step, 0.01 s by default, unless a whole multiple of it is set) and
//! requires `period()` to equal that period. The MPC plans at its own, slower rate 1/T_s
//! (10 Hz by default): it reports `period()` = the closed-loop period it was built with, re-plans at the first call and then whenever
//! t ≥ t_last + T_s − step/2, and between instants returns the held output unchanged
//! (zero-order hold at T_s). T_s must be an integer multiple of the step.
//!
//! # Determinism
//!
//! Instant k (counted from the last [`auv_core::Controller::reset`]) draws its warm-start
//! perturbations and the QPSO run from seeds derived from (run seed, k) by SplitMix64, so a
//! run is bit-identical for a given seed, and `reset` restores everything (d̂, the hold,
//! the previous optimum, the instant counter and with it the random stream).
//!
//! Design choices, references and measured figures:
//! `docs/baselines.md#qpso-mpc-and-the-clarabel-linear-mpc-baselinesmpc`.

mod controller;
mod core;
mod horizon;
mod linear;
mod params;
mod qpso;

pub use self::core::MpcDiagnostics;
pub use controller::{InstantSolver, Mpc};
pub use horizon::{HorizonProblem, NONFINITE_COST, StageResidual};
pub use linear::{LinearMpc, LinearPlan, SqpSolver, initial_plan, solve_linearised};
pub use params::{MAX_COUNT, QpsoMpcParams};
pub use qpso::{Plan, QpsoMpc, QpsoSolver, initial_swarm, solve_qpso};
