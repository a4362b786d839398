//! The MPC as a [`Controller`]: one receding-horizon loop ([`MpcLoop`]: control instants
//! every `sample_time`, zero-order hold, offset-free correction, warm start), generic over
//! the method that solves the horizon problem at an instant ([`InstantSolver`]).

use super::QpsoMpcParams;
use super::core::{MpcDiagnostics, MpcLoop};
use super::horizon::HorizonProblem;
use crate::BaselineError;
use auv_core::{ControlOutput, Controller, Measurement, Nu, Reference, Tau};
use auv_dynamics::Remus;
use std::fmt::Debug;

/// A method that solves the horizon problem at one control instant: what distinguishes
/// [`crate::mpc::QpsoMpc`] ([`crate::mpc::QpsoSolver`]) from [`crate::mpc::LinearMpc`]
/// ([`crate::mpc::SqpSolver`]).
pub trait InstantSolver: Clone + Debug + Send {
    /// The controller's name ([`Controller::name`]).
    const NAME: &'static str;

    /// What one solve returns.
    type Plan;

    /// Minimises `problem` at control instant `instant` (counted from the last
    /// [`Controller::reset`]), warm-started from the `previous` instant's optimum.
    fn solve(
        &self,
        problem: &HorizonProblem<'_>,
        params: &QpsoMpcParams,
        previous: Option<&[f64]>,
        instant: u64,
    ) -> Result<Self::Plan, BaselineError>;

    /// What the loop records of a plan: the optimum z*, its cost J(z*), the best seed's
    /// cost and the nominal-model rollouts the instant spent.
    fn summary(plan: Self::Plan) -> (Vec<f64>, f64, f64, u64);
}

/// A model predictive controller on the nominal nonlinear model (module docs of
/// [`crate::mpc`]) whose horizon problem `S` solves.
///
/// Re-plans every `sample_time` and holds its input between instants, while
/// [`Controller::period`] reports the closed-loop step it was built for; outputs the
/// generalised force τ, inside the box |τ| ≤ τ_max and passed through the same
/// direction-preserving saturation as ANS. If a solve fails, it applies the better seed
/// and counts the failure in the diagnostics.
#[derive(Debug, Clone)]
pub struct Mpc<S> {
    core: MpcLoop,
    solver: S,
}

impl<S: InstantSolver> Mpc<S> {
    /// A controller predicting with the `nominal` model, called every `step` seconds by the
    /// closed loop (`sample_time` must be an integer multiple of it), force limits `tau_max`
    /// (finite, > 0), solving each instant's horizon problem with `solver`.
    pub fn with_solver(
        params: QpsoMpcParams,
        nominal: &Remus,
        step: f64,
        tau_max: Tau,
        solver: S,
    ) -> Result<Self, BaselineError> {
        Ok(Self {
            core: MpcLoop::new(params, nominal, step, tau_max)?,
            solver,
        })
    }

    /// The settings.
    pub fn params(&self) -> &QpsoMpcParams {
        &self.core.params
    }

    /// The horizon solver.
    pub fn solver(&self) -> &S {
        &self.solver
    }

    /// What the last instants computed.
    pub fn diagnostics(&self) -> &MpcDiagnostics {
        &self.core.diag
    }

    /// The current correction d̂.
    pub fn d_hat(&self) -> &Nu {
        &self.core.d_hat
    }

    /// The horizon problem the controller would solve at `t` for `measured` (its current
    /// d̂ and last input), for comparisons; nothing changes.
    pub fn problem(
        &self,
        t: f64,
        measured: &Measurement,
        reference: &dyn Reference,
    ) -> Result<HorizonProblem<'_>, BaselineError> {
        self.core.problem(t, measured, reference)
    }

    /// Solves the horizon problem at `t` as the next control instant would (same seeds and
    /// warm start), without applying it: the controller's state does not change.
    pub fn plan(
        &self,
        t: f64,
        measured: &Measurement,
        reference: &dyn Reference,
    ) -> Result<S::Plan, BaselineError> {
        let problem = self.core.problem(t, measured, reference)?;
        self.solver.solve(
            &problem,
            &self.core.params,
            self.core.previous.as_deref(),
            self.core.diag.instants,
        )
    }
}

impl<S: InstantSolver> Controller for Mpc<S> {
    fn name(&self) -> &str {
        S::NAME
    }

    fn period(&self) -> f64 {
        self.core.step
    }

    fn reset(&mut self) {
        self.core.reset();
    }

    fn control(
        &mut self,
        t: f64,
        measured: &Measurement,
        reference: &dyn Reference,
    ) -> ControlOutput {
        if !self.core.due(t) {
            return self.core.held();
        }
        let instant = self.core.diag.instants;
        let solver = &self.solver;
        self.core
            .run_instant(t, measured, reference, |problem, previous, params| {
                solver
                    .solve(problem, params, previous, instant)
                    .map(S::summary)
            })
    }
}
