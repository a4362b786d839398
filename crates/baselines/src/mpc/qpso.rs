//! QPSO-MPC: the horizon problem solved by the metaheuristics crate's QPSO at every control
//! instant (`docs/baselines.md#1-qpso-mpc-what-it-is`).

use super::QpsoMpcParams;
use super::controller::{InstantSolver, Mpc};
use super::horizon::HorizonProblem;
use crate::BaselineError;
use auv_core::Tau;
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

/// The horizon solver of QPSO-MPC: [`solve_qpso`] with the instant's random stream,
/// derived from (`seed`, instant) by SplitMix64.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct QpsoSolver {
    /// The run's random seed.
    pub seed: u64,
}

impl InstantSolver for QpsoSolver {
    const NAME: &'static str = "qpso-mpc";
    type Plan = Plan;

    fn solve(
        &self,
        problem: &HorizonProblem<'_>,
        params: &QpsoMpcParams,
        previous: Option<&[f64]>,
        instant: u64,
    ) -> Result<Plan, BaselineError> {
        solve_qpso(problem, params, previous, derive_seed(self.seed, instant))
    }

    fn summary(p: Plan) -> (Vec<f64>, f64, f64, u64) {
        (p.z, p.cost, p.seed_cost, p.rollouts)
    }
}

/// QPSO-MPC (`docs/baselines.md#1-qpso-mpc-what-it-is`; module docs of [`crate::mpc`]): the MPC loop with the horizon problem solved
/// by QPSO ([`QpsoSolver`]); [`Mpc::plan`] returns a [`Plan`].
pub type QpsoMpc = Mpc<QpsoSolver>;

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
        Self::with_solver(params, nominal, step, tau_max, QpsoSolver { seed })
    }
}
