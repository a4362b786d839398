//! # auv-sim
//!
//! The simulation vocabulary that controllers, their tests and the studies share, below every
//! controller crate:
//!
//! * [`reference`]: the paper's references with analytic derivatives: case 1 (paper
//!   eqs. (59)–(61)), the straight line of Fig. 7, the second path (paper eqs. (62)–(63)), by
//!   name ([`Trajectory`]), their steps through a [`Prefilter`];
//! * [`metrics`]: ISE, IAE, the overshoot Mp ([`MpMode`]) and the cost J of paper eq. (58),
//!   with effort, chattering and tracking metrics, accumulated online
//!   ([`MetricsAccumulator`]);
//! * [`closed_loop`]: plant + disturbance + controller + reference at a fixed step, RK4 on
//!   the quaternion form, zero-order hold, failure envelope and penalty
//!   ([`run_closed_loop`]), and the bound-aware variant that stops at a partial cost
//!   ([`run_closed_loop_bounded`]);
//! * [`lanes`]: several runs of one case at once in the lanes of a lane type
//!   ([`run_closed_loop_lanes`]), each lane bit for bit its one-run result;
//! * [`testing`]: support for controller tests (a set-point [`testing::Hold`], the
//!   tracking check [`testing::assert_tracks`]).
//!
//! The vehicle's default force limits are [`auv_dynamics::DEFAULT_TAU_MAX`].
//!
//! ```
//! use auv_core::{ControlInput, ControlOutput, Controller, Measurement, NoDisturbance, Reference, Tau};
//! use auv_dynamics::Remus;
//! use auv_sim::{ClosedLoopSettings, Trajectory, run_closed_loop};
//!
//! /// Holds the vehicle with a zero force.
//! struct Idle;
//! impl Controller for Idle {
//!     fn control(&mut self, _t: f64, _m: &Measurement, _r: &dyn Reference) -> ControlOutput {
//!         ControlOutput { input: ControlInput::Generalized(Tau::zeros()), saturated: false }
//!     }
//!     fn reset(&mut self) {}
//!     fn period(&self) -> f64 { 0.01 }
//!     fn name(&self) -> &str { "idle" }
//! }
//!
//! let reference = Trajectory::by_name("paper")?;
//! let settings = ClosedLoopSettings::for_trajectory(&reference).with_duration(1.0);
//! let r = run_closed_loop(&Remus::prestero(), &NoDisturbance, &mut Idle, &reference, &settings, &mut ())?;
//! assert_eq!(r.steps, 100);
//! assert!(!r.diverged && r.cost() > 0.0);
//! # Ok::<(), auv_sim::SimError>(())
//! ```

pub mod closed_loop;
mod error;
pub mod lanes;
pub mod metrics;
pub mod reference;
pub mod testing;

pub use closed_loop::{
    BoundedRun, ClosedLoopSettings, CostBound, DisturbanceSampling, Observer, RunResult,
    TraceRecorder, TraceRow, check_run, control_ratio, failure_cost, run_closed_loop,
    run_closed_loop_bounded,
};
pub use error::{Error, Result, SimError};
pub use lanes::{LaneCase, run_closed_loop_lanes};
pub use metrics::{Metrics, MetricsAccumulator, MpMode};
pub use reference::{PaperCase1, Prefilter, Spiral, StraightLine, Trajectory};
