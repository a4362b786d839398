//! # experiments
//!
//! Controllers by name, closed-loop cases, tuning and the studies of auvlab. The simulation
//! vocabulary lives one layer down in `auv-sim` and is re-exported here under its old paths:
//!
//! * [`reference`]: the paper's references (paper eqs. (59)–(63)), by name ([`Trajectory`]);
//! * [`metrics`]: the cost J of paper eq. (58) and the run's metrics, accumulated online;
//! * [`closed_loop`]: the closed-loop runner ([`run_closed_loop`]) and its bound-aware
//!   variant;
//! * [`ComputedTorque`]: the exact-model yardstick controller;
//! * [`controllers`]: the typed registry of controllers ([`ControllerKind`], their typed
//!   parameters [`ControllerParams`]) and their tunable vectors ([`TunableSpace`]);
//! * [`protocol`]: the options between the well-posed defaults and the paper's literal case 1
//!   ([`Protocol`]: step prefilter, start, overshoot definition, control period);
//! * [`case`]: a prepared closed-loop case (vehicle, reference, disturbance realisation,
//!   protocol), the one path through which `track` and `tune` evaluate a controller;
//! * [`tuning`]: closed-loop tuning, a controller's tunable vector as an optimiser's problem
//!   (ANSIGWO = ANS tuned by IGWO, ANFSGA = ANFS tuned by GA);
//! * [`compare`]: the paper's controller comparison (Table 2, paper eq. (64)) in its quick form;
//! * [`replay`]: a recorded force sequence played back open loop ([`Replay`]);
//! * [`spec`]: a case as data ([`CaseSpec`]), what studies record and rebuild;
//! * [`study`]: the paper's Section 4 as resumable, shardable studies (population,
//!   convergence, tracking, Table 2) with their statistics.
//!
//! Choices and measured figures: `docs/experiments.md`.
//!
//! # Example
//!
//! The computed-torque yardstick on the paper's case 1, without disturbances:
//!
//! ```
//! use auv_core::NoDisturbance;
//! use auv_dynamics::Remus;
//! use experiments::{ClosedLoopSettings, DEFAULT_TAU_MAX, Trajectory, run_closed_loop};
//!
//! let plant = Remus::prestero();
//! let trajectory = Trajectory::by_name("paper")?; // paper eqs. (59)–(61)
//! let settings = ClosedLoopSettings::for_trajectory(&trajectory);
//! let mut ctc =
//!     experiments::controllers::build("ctc", None, &plant, settings.step, DEFAULT_TAU_MAX)?;
//! let run =
//!     run_closed_loop(&plant, &NoDisturbance, ctc.as_mut(), &trajectory, &settings, &mut ())?;
//! assert!(!run.diverged);
//! // The cost of paper eq. (58): finite, dominated by the initial 4-m offset in x.
//! assert!(run.cost() > 5.0 && run.cost() < 50.0);
//! # Ok::<(), experiments::ExperimentError>(())
//! ```

pub mod case;
pub mod compare;
pub mod controllers;
pub mod ctc;
mod error;
pub mod protocol;
pub mod replay;
pub mod spec;
pub mod study;
pub mod tuning;

pub use auv_sim::{closed_loop, metrics, reference};
pub use case::Case;
pub use closed_loop::{
    BoundedRun, ClosedLoopSettings, CostBound, DisturbanceSampling, Observer, RunResult,
    TraceRecorder, TraceRow, run_closed_loop, run_closed_loop_bounded,
};
pub use controllers::{ControllerKind, ControllerParams, TunableSpace};
pub use ctc::{ComputedTorque, saturate_flagged};
pub use error::{Error, ExperimentError, Result};
pub use metrics::{Metrics, MetricsAccumulator};
pub use protocol::{MpMode, Protocol, StartMode};
pub use reference::{PaperCase1, Prefilter, Spiral, StraightLine, Trajectory};
pub use replay::{ForceRecord, Replay};
pub use spec::CaseSpec;
pub use tuning::{
    LaneRound, LaneTask, Progress, SimulationCounts, TuneReport, TuneSettings, TuningProblem, tune,
    tune_with, tune_with_lane_trace,
};

/// Default per-axis limits of the generalised force τ, a property of the vehicle: see
/// [`auv_dynamics::DEFAULT_TAU_MAX`].
pub use auv_dynamics::DEFAULT_TAU_MAX;
