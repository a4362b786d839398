//! # experiments
//!
//! Closed loops, reference trajectories and the paper's cost (eq. 58) for auvlab:
//!
//! * [`reference`]: the paper's references with analytic derivatives: case 1 (eq. 59–61),
//!   the straight line of Fig. 7, the second path (eq. 62–63), by name ([`Trajectory`]);
//! * [`metrics`]: ISE, IAE, robust Mp, the cost J of eq. (58) (controllers spec §1.9) and
//!   the effort, chattering and tracking metrics of spec §6.2, accumulated online;
//! * [`closed_loop`]: plant + disturbance + controller + reference at a fixed step, RK4 on
//!   the quaternion form, zero-order hold, failure envelope and penalty (spec §1.7);
//! * [`ComputedTorque`]: the exact-model yardstick controller;
//! * [`controllers`]: the typed registry of controllers ([`ControllerKind`], their typed
//!   parameters [`ControllerParams`]) and their tunable vectors ([`TunableSpace`]);
//! * [`protocol`]: the options between the well-posed defaults and the paper's literal case 1
//!   ([`Protocol`]: step prefilter, start, overshoot definition, control period);
//! * [`case`]: a prepared closed-loop case (vehicle, reference, disturbance realisation,
//!   protocol), the one path through which `track` and `tune` evaluate a controller;
//! * [`tuning`]: closed-loop tuning, a controller's tunable vector as an optimiser's problem
//!   (ANSIGWO = ANS tuned by IGWO, ANFSGA = ANFS tuned by GA);
//! * [`compare`]: the paper's controller comparison (Table 2, eq. 64) in its quick form;
//! * [`replay`]: a recorded force sequence played back open loop ([`Replay`]);
//! * [`spec`]: a case as data ([`CaseSpec`]), what studies record and rebuild;
//! * [`study`]: the paper's Section 4 as resumable, shardable studies (population,
//!   convergence, tracking, Table 2) with their statistics.
//!
//! Choices and measured figures: `docs/experiments.md`.

pub mod case;
pub mod closed_loop;
pub mod compare;
pub mod controllers;
pub mod ctc;
mod error;
pub mod metrics;
pub mod protocol;
pub mod reference;
pub mod replay;
pub mod spec;
pub mod study;
pub mod tuning;

pub use case::Case;
pub use closed_loop::{
    BoundedRun, ClosedLoopSettings, CostBound, DisturbanceSampling, Observer, RunResult,
    TraceRecorder, TraceRow, run_closed_loop, run_closed_loop_bounded,
};
pub use controllers::{ControllerKind, ControllerParams, TunableSpace};
pub use ctc::{ComputedTorque, saturate_direction};
pub use error::ExperimentError;
pub use metrics::{Metrics, MetricsAccumulator};
pub use protocol::{MpMode, Protocol, StartMode};
pub use reference::{PaperCase1, Prefilter, Spiral, StraightLine, Trajectory};
pub use replay::{ForceRecord, Replay};
pub use spec::CaseSpec;
pub use tuning::{
    Progress, SimulationCounts, TuneReport, TuneSettings, TuningProblem, tune, tune_with,
};

/// The crate's error type under its conventional name.
pub type Error = ExperimentError;

/// Default per-axis limits of the generalised force τ = [X, Y, Z, K, M, N] (N, N·m):
/// [300, 8000, 1000, 10, 200, 200].
///
/// Measured with `cargo run --release -p experiments --example yardstick` (figures and
/// reasoning in `docs/experiments.md`), on the default vehicle (Prestero, Y_v|v| = −1310):
///
/// * nominal inverse dynamics of the three references over their whole duration, prefilter
///   transients included (max over `paper`, `straight`, `spiral`):
///   [40.4, 4901, 327, 4.19, 104.6, 49.7]; after 5 s: [21.6, 2958, 327, 4.15, 20.3, 49.7];
/// * the yardstick's steady peak (t ≥ 5 s) under the `paper` preset, seeds 1–8:
///   [180, 6443, 653, 6.05, 54.4, 102.7].
///
/// Rule: every axis ≥ 1.5× the first and ≥ 1.2× the second (tested). The sway limit is
/// large because Prestero's cross-flow drag Y_v|v| = −1310 dominates when case 1 translates
/// broadside at up to 2.3 m/s; with the symmetric −131 the case-1 need is 483 N.
pub const DEFAULT_TAU_MAX: auv_core::Tau =
    auv_core::Tau::new(300.0, 8000.0, 1000.0, 10.0, 200.0, 200.0);
