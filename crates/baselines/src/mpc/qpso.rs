//! QPSO-MPC: the horizon problem solved by the metaheuristics crate's QPSO at every control
//! instant (`docs/baselines.md#1-qpso-mpc-what-it-is`).

use super::QpsoMpcParams;
use super::core::{MpcDiagnostics, MpcLoop};
use super::horizon::HorizonProblem;
use crate::BaselineError;
use auv_core::{ControlOutput, Controller, Measurement, Nu, Reference, Tau};
use auv_dynamics::Remus;
use metaheuristics::rng::{Rng, derive_seed};
use metaheuristics::{Budget, Evaluation, Executor};

/// The result of one horizon optimisation.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The optimum z* = [τ₀; …; τ_{N_c−1}].
    pub z: Vec<f64>,
    /// Its cost J(z*) (nonlinear rollout).
    pub cost: f64,
    /// The lowest cost among the seeds (NaN without seeds).
    pub seed_cost: f64,
    /// Nominal-model rollouts spent.
    pub rollouts: u64,
}

/// The swarm's initial positions (the warm start of `docs/baselines.md#1-qpso-mpc-what-it-is`): the
/// shifted previous optimum
/// (if `previous` is given and `warm_start` is on), the computed-torque plan (if `ct_seed`),
/// then `perturb_fraction` of the remaining particles as Gaussian perturbations of those
/// seeds (σ = `perturb_sigma`·τ_max, taking the seeds in turn) and the rest uniform in the
/// box. Without seeds the list is empty (the executor then draws the whole swarm
/// uniformly). Returns the rows and the number of seeds at their head.
pub fn initial_swarm(
    problem: &HorizonProblem<'_>,
    params: &QpsoMpcParams,
    previous: Option<&[f64]>,
    rng: &mut Rng,
) -> (Vec<Vec<f64>>, usize) {
    let mut rows = Vec::with_capacity(params.particles);
    if params.warm_start
        && let Some(prev) = previous
    {
        rows.push(problem.shifted(prev));
    }
    if params.ct_seed {
        rows.push(problem.computed_torque_plan(params.seed_omega));
    }
    let seeds = rows.len().min(params.particles);
    rows.truncate(seeds);
    if seeds == 0 {
        return (rows, 0);
    }
    let rest = params.particles - seeds;
    let perturbed = (params.perturb_fraction * rest as f64).round() as usize;
    let tau_max = *problem.tau_max();
    let d = problem.dim();
    for i in 0..rest {
        let mut z: Vec<f64> = if i < perturbed {
            let base = &rows[i % seeds];
            (0..d)
                .map(|k| base[k] + params.perturb_sigma * tau_max[k % 6] * rng.normal())
                .collect()
        } else {
            (0..d)
                .map(|k| rng.range(-tau_max[k % 6], tau_max[k % 6]))
                .collect()
        };
        problem.clip(&mut z);
        rows.push(z);
    }
    (rows, seeds)
}

/// Minimises the horizon problem by QPSO (P particles, K iterations, sequential
/// evaluation, β from `beta_start` to `beta_end`) from the warm start of
/// [`initial_swarm`]; every random draw comes from `seed`.
pub fn solve_qpso(
    problem: &HorizonProblem<'_>,
    params: &QpsoMpcParams,
    previous: Option<&[f64]>,
    seed: u64,
) -> Result<Plan, BaselineError> {
    let mut rng = Rng::seed_from_u64(derive_seed(seed, 0));
    let (rows, seeds) = initial_swarm(problem, params, previous, &mut rng);
    let seed_cost = rows[..seeds]
        .iter()
        .map(|z| problem.cost_of(z))
        .fold(f64::NAN, f64::min);
    let r = Executor::new(problem, params.qpso(), params.particles)
        .budget(Budget::Iterations(params.iterations))
        .evaluation(Evaluation::Sequential)
        .initial_positions(rows)
        .seed(derive_seed(seed, 1))
        .run()?;
    Ok(Plan {
        z: r.best_position,
        cost: r.best_cost,
        seed_cost,
        rollouts: r.evaluations + seeds as u64,
    })
}

/// QPSO-MPC (`docs/baselines.md#1-qpso-mpc-what-it-is`; module docs of [`crate::mpc`]).
///
/// Re-plans every `sample_time` and holds its input between instants, while
/// [`Controller::period`] reports the closed-loop step it was built for; outputs the
/// generalised force τ, inside the box |τ| ≤ τ_max and passed through the same
/// direction-preserving saturation as ANS.
#[derive(Debug, Clone)]
pub struct QpsoMpc {
    core: MpcLoop,
    seed: u64,
}

impl QpsoMpc {
    /// A controller predicting with the `nominal` model, called every `step` seconds by the
    /// closed loop (`sample_time` must be an integer multiple of it), force limits `tau_max`
    /// (finite, > 0), random stream `seed`.
    pub fn new(
        params: QpsoMpcParams,
        nominal: &Remus,
        step: f64,
        tau_max: Tau,
        seed: u64,
    ) -> Result<Self, BaselineError> {
        Ok(Self {
            core: MpcLoop::new(params, nominal, step, tau_max)?,
            seed,
        })
    }

    /// The settings.
    pub fn params(&self) -> &QpsoMpcParams {
        &self.core.params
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
    /// random stream), without applying it: the controller's state does not change.
    pub fn plan(
        &self,
        t: f64,
        measured: &Measurement,
        reference: &dyn Reference,
    ) -> Result<Plan, BaselineError> {
        let problem = self.core.problem(t, measured, reference)?;
        solve_qpso(
            &problem,
            &self.core.params,
            self.core.previous.as_deref(),
            derive_seed(self.seed, self.core.diag.instants),
        )
    }
}

impl Controller for QpsoMpc {
    fn name(&self) -> &str {
        "qpso-mpc"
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
        let instant_seed = derive_seed(self.seed, self.core.diag.instants);
        self.core
            .run_instant(t, measured, reference, |problem, previous, params| {
                solve_qpso(problem, params, previous, instant_seed)
                    .map(|p| (p.z, p.cost, p.seed_cost, p.rollouts))
            })
    }
}
