//! The executor: owns the loop, the budget, termination, observers and checkpoints.

use crate::core::{Context, Population, Solver, SolverState};
use crate::error::{Error, Result};
use crate::problem::{Evaluation, Evaluator, Problem};
use crate::rng::Rng;
use serde::{Deserialize, Serialize};
use std::time::{Duration, Instant};

/// How much work a run may do.
///
/// Convention (as mealpy): the initial population costs `N` evaluations and is
/// "iteration 0"; each iteration then costs [`Solver::evaluations_per_iteration`].
/// With `Iterations(T)` a run uses `N + T·e` evaluations; with `Evaluations(E)` the number
/// of iterations is the largest `T` with `N + T·e ≤ E` (so an algorithm that spends `2N`
/// per iteration, like I-GWO, gets half the iterations).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Budget {
    /// A number of iterations `T ≥ 1`.
    Iterations(usize),
    /// A number of objective evaluations (initial population included).
    Evaluations(u64),
}

/// Why a run stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Termination {
    /// The iteration / evaluation budget is used up.
    Budget,
    /// The best cost reached the target.
    TargetReached,
    /// The wall-time limit passed.
    TimeLimit,
    /// An observer asked to stop.
    Observer,
}

/// What an observer may ask for after an iteration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    /// Go on.
    Continue,
    /// Stop the run now.
    Stop,
}

/// Per-iteration summary handed to observers.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct IterationRecord {
    /// Iteration index (0 = initial population).
    pub iteration: usize,
    /// Evaluations used so far.
    pub evaluations: u64,
    /// Best-so-far cost.
    pub best_cost: f64,
    /// Mean cost of the current population (`+∞` if any agent is `+∞`).
    pub mean: f64,
    /// Standard deviation of the current population's costs.
    pub std: f64,
    /// Smallest cost in the current population.
    pub min: f64,
    /// Largest cost in the current population.
    pub max: f64,
    /// Seconds since the run started.
    pub elapsed_s: f64,
}

/// Something called after the initial population and after every iteration.
pub trait Observer {
    /// Sees the record of the iteration just completed.
    fn observe(&mut self, record: &IterationRecord) -> Control;

    /// Whether this observer reads the population statistics of the records (`mean`,
    /// `std`, `min`, `max`). While any observer does (the default), every cost stored in
    /// the population is exact, so those statistics are exactly those of exact evaluation;
    /// an observer that reads only `iteration`, `evaluations`, `best_cost` and `elapsed_s`
    /// says `false` ([`BestSoFar`]) and lets bound-aware evaluation skip more work
    /// (`docs/metaheuristics.md`, "Bound-aware evaluation").
    fn needs_population_costs(&self) -> bool {
        true
    }
}

impl<F: FnMut(&IterationRecord) -> Control> Observer for F {
    fn observe(&mut self, record: &IterationRecord) -> Control {
        self(record)
    }
}

/// An observer that reads only `iteration`, `evaluations`, `best_cost` and `elapsed_s` of
/// each record (a progress bar): it does not need the population's costs, so it does not
/// keep bound-aware evaluation from skipping the candidates whose costs only feed the
/// population statistics. The `mean`, `std`, `min` and `max` it is handed are then over
/// costs some of which may be lower bounds; the fields it reads are exact.
pub struct BestSoFar<F>(pub F);

impl<F: FnMut(&IterationRecord) -> Control> Observer for BestSoFar<F> {
    fn observe(&mut self, record: &IterationRecord) -> Control {
        (self.0)(record)
    }
    fn needs_population_costs(&self) -> bool {
        false
    }
}

/// Collects every [`IterationRecord`] (population statistics for convergence plots).
#[derive(Clone, Debug, Default)]
pub struct HistoryObserver {
    /// The records, in iteration order.
    pub records: Vec<IterationRecord>,
}

impl Observer for HistoryObserver {
    fn observe(&mut self, record: &IterationRecord) -> Control {
        self.records.push(*record);
        Control::Continue
    }
}

impl Observer for &mut HistoryObserver {
    fn observe(&mut self, record: &IterationRecord) -> Control {
        (**self).observe(record)
    }
}

/// A complete snapshot of a run: resuming from it is bit-identical to not stopping.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Checkpoint<St> {
    /// The algorithm state.
    pub state: St,
    /// The generator, positioned where the run left it.
    pub rng: Rng,
    /// Iterations completed.
    pub iteration: usize,
    /// Planned iterations `T`.
    pub max_iterations: usize,
    /// Evaluations used.
    pub evaluations: u64,
    /// Best-so-far history up to `iteration`.
    pub history: Vec<f64>,
    /// The run's seed.
    pub seed: u64,
}

/// The outcome of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OptResult {
    /// Best position found.
    pub best_position: Vec<f64>,
    /// Its cost.
    pub best_cost: f64,
    /// Best-so-far cost after the initial population (index 0) and after each iteration.
    pub history: Vec<f64>,
    /// Objective evaluations used.
    pub evaluations: u64,
    /// Iterations performed.
    pub iterations: usize,
    /// Wall time of the run in seconds.
    pub wall_s: f64,
    /// Why it stopped.
    pub termination: Termination,
    /// The seed of the run.
    pub seed: u64,
}

/// A boxed checkpoint callback.
type CheckpointHook<'p, S> = Box<dyn FnMut(&Checkpoint<<S as Solver>::State>) + 'p>;

/// Runs a [`Solver`] on a [`Problem`].
///
/// ```
/// use metaheuristics::{benchmarks::Benchmark, Budget, Executor, Gwo};
/// let f = Benchmark::by_name("sphere", 5).unwrap();
/// let r = Executor::new(&f, Gwo::default(), 10)
///     .budget(Budget::Iterations(200))
///     .seed(7)
///     .run()
///     .unwrap();
/// assert_eq!(r.evaluations, 10 + 200 * 10);
/// assert!(r.best_cost < 1e-6);
/// ```
pub struct Executor<'p, S: Solver> {
    problem: &'p dyn Problem,
    solver: S,
    population: usize,
    budget: Budget,
    seed: u64,
    evaluation: Evaluation,
    target: Option<f64>,
    time_limit: Option<Duration>,
    initial: Vec<Vec<f64>>,
    observers: Vec<Box<dyn Observer + 'p>>,
    checkpoint: Option<(usize, CheckpointHook<'p, S>)>,
    resume: Option<Checkpoint<S::State>>,
    bound_aware: bool,
}

impl<'p, S: Solver> Executor<'p, S> {
    /// An executor for `solver` with `population` agents on `problem`; defaults: 100
    /// iterations, seed 0, parallel evaluation, no target, no time limit.
    pub fn new(problem: &'p dyn Problem, solver: S, population: usize) -> Self {
        Self {
            problem,
            solver,
            population,
            budget: Budget::Iterations(100),
            seed: 0,
            evaluation: Evaluation::Parallel,
            target: None,
            time_limit: None,
            initial: Vec::new(),
            observers: Vec::new(),
            checkpoint: None,
            resume: None,
            bound_aware: true,
        }
    }

    /// Bound-aware evaluation (default `true`): solvers hand each candidate the bound
    /// below which its exact cost matters, and a [`Problem`] that overrides
    /// [`Problem::cost_bounded`] may stop there. Every decision, the best-so-far history,
    /// the result, the records observers see and the checkpoints are bit-identical to
    /// `false` (exact evaluation of every candidate); only work is saved.
    pub fn bound_aware(mut self, on: bool) -> Self {
        self.bound_aware = on;
        self
    }

    /// Sets the budget.
    pub fn budget(mut self, budget: Budget) -> Self {
        self.budget = budget;
        self
    }

    /// Sets the seed of the run's generator.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Sequential or rayon-parallel evaluation (same results either way).
    pub fn evaluation(mut self, evaluation: Evaluation) -> Self {
        self.evaluation = evaluation;
        self
    }

    /// Stops as soon as the best cost is `<= target`.
    pub fn target_cost(mut self, target: f64) -> Self {
        self.target = Some(target);
        self
    }

    /// Stops after the iteration during which `limit` elapsed.
    pub fn time_limit(mut self, limit: Duration) -> Self {
        self.time_limit = Some(limit);
        self
    }

    /// Warm start: these positions become the first agents of the initial population
    /// (the rest is drawn uniformly in the box). At most `population` rows, each of
    /// dimension `D`, finite and inside the box (else [`Error::InitialPopulation`]).
    pub fn initial_positions(mut self, rows: Vec<Vec<f64>>) -> Self {
        self.initial = rows;
        self
    }

    /// Adds an observer.
    pub fn observer(mut self, observer: impl Observer + 'p) -> Self {
        self.observers.push(Box::new(observer));
        self
    }

    /// Calls `hook` with a [`Checkpoint`] every `every` iterations.
    pub fn checkpoint_every(
        mut self,
        every: usize,
        hook: impl FnMut(&Checkpoint<S::State>) + 'p,
    ) -> Self {
        self.checkpoint = Some((every.max(1), Box::new(hook)));
        self
    }

    /// Continues from a checkpoint instead of drawing an initial population (the seed,
    /// budget and population of the checkpoint's run are used).
    pub fn resume_from(mut self, checkpoint: Checkpoint<S::State>) -> Self {
        self.resume = Some(checkpoint);
        self
    }

    /// Validates everything and plans the run; returns `T` and `D`.
    fn plan(&self) -> Result<usize> {
        self.solver.validate()?;
        let n = self.population;
        let min = self.solver.min_population();
        if n < min {
            return Err(Error::PopulationTooSmall {
                algorithm: self.solver.name(),
                min,
                got: n,
            });
        }
        let per = self.solver.evaluations_per_iteration(n) as u64;
        match self.budget {
            Budget::Iterations(0) => Err(Error::Budget(
                "iterations must be at least 1 (got 0)".into(),
            )),
            Budget::Iterations(t) => Ok(t),
            Budget::Evaluations(e) => {
                let t = e.saturating_sub(n as u64) / per.max(1);
                if e < n as u64 + per {
                    Err(Error::Budget(format!(
                        "{e} evaluations do not allow one iteration of {} with population {n} \
                         (need at least {} = N + {per} per iteration)",
                        self.solver.name(),
                        n as u64 + per
                    )))
                } else {
                    Ok(t as usize)
                }
            }
        }
    }

    /// Draws, checks and evaluates the initial population; returns a [`Run`] ready to step.
    /// A run stepped by hand keeps every population cost exact (its [`Run::record`] and
    /// [`Run::checkpoint`] may be read at any time).
    pub fn start(&mut self) -> Result<Run<'p, S>>
    where
        S: Clone,
    {
        self.start_with(true)
    }

    /// [`Executor::start`]; `population_exact`: whether every population cost must stay
    /// exact (see [`Evaluator::population_costs_needed`]).
    fn start_with(&mut self, population_exact: bool) -> Result<Run<'p, S>>
    where
        S: Clone,
    {
        let t_max = self.plan()?;
        let bounds = self.problem.bounds();
        let d = bounds.dim();
        let n = self.population;
        let clock = Instant::now();
        if let Some(cp) = self.resume.take() {
            if cp.state.population().d != d {
                return Err(Error::InitialPopulation(format!(
                    "checkpoint has dimension {} but the problem has {d}",
                    cp.state.population().d
                )));
            }
            let mut eval = Evaluator::new(self.problem, self.evaluation);
            eval.set_bounds_policy(self.bound_aware, population_exact);
            eval.set_evaluations(cp.evaluations);
            return Ok(Run {
                solver: self.solver.clone(),
                state: cp.state,
                rng: cp.rng,
                eval,
                iteration: cp.iteration,
                max_iterations: cp.max_iterations,
                history: cp.history,
                seed: cp.seed,
                clock,
            });
        }
        if self.initial.len() > n {
            return Err(Error::InitialPopulation(format!(
                "{} warm-start rows for a population of {n}",
                self.initial.len()
            )));
        }
        let mut pop = Population::zeros(n, d);
        for (i, row) in self.initial.iter().enumerate() {
            if row.len() != d {
                return Err(Error::InitialPopulation(format!(
                    "row {i} has {} components, the problem has {d}",
                    row.len()
                )));
            }
            if !bounds.contains(row) {
                return Err(Error::InitialPopulation(format!(
                    "row {i} is not finite or lies outside the bounds"
                )));
            }
            pop.row_mut(i).copy_from_slice(row);
        }
        let mut rng = Rng::seed_from_u64(self.seed);
        for i in self.initial.len()..n {
            for k in 0..d {
                pop.x[i * d + k] = rng.range(bounds.lower()[k], bounds.upper()[k]);
            }
        }
        let mut eval = Evaluator::new(self.problem, self.evaluation);
        eval.set_bounds_policy(self.bound_aware, population_exact);
        eval.evaluate(&pop.x, &mut pop.f);
        let state = {
            let mut ctx = Context {
                rng: &mut rng,
                eval: &mut eval,
                iteration: 0,
                max_iterations: t_max,
            };
            self.solver.init(pop, &mut ctx)
        };
        let mut history = Vec::with_capacity(t_max + 1);
        history.push(state.best_cost());
        Ok(Run {
            solver: self.solver.clone(),
            state,
            rng,
            eval,
            iteration: 0,
            max_iterations: t_max,
            history,
            seed: self.seed,
            clock,
        })
    }

    /// Runs to termination and returns the result.
    pub fn run(mut self) -> Result<OptResult>
    where
        S: Clone,
    {
        // Population costs must stay exact when an observer reads their statistics or a
        // checkpoint records them.
        let population_exact =
            self.checkpoint.is_some() || self.observers.iter().any(|o| o.needs_population_costs());
        let mut run = self.start_with(population_exact)?;
        let mut termination = Termination::Budget;
        if !self.notify(&run) {
            termination = Termination::Observer;
        }
        while termination == Termination::Budget && run.step() {
            if !self.notify(&run) {
                termination = Termination::Observer;
                break;
            }
            if let Some((every, hook)) = self.checkpoint.as_mut()
                && run.iteration % *every == 0
            {
                hook(&run.checkpoint());
            }
            if let Some(target) = self.target
                && run.best_cost() <= target
            {
                termination = Termination::TargetReached;
                break;
            }
            if let Some(limit) = self.time_limit
                && run.clock.elapsed() >= limit
            {
                termination = Termination::TimeLimit;
                break;
            }
        }
        if termination == Termination::Budget
            && let Some(target) = self.target
            && run.best_cost() <= target
        {
            termination = Termination::TargetReached;
        }
        Ok(run.finish(termination))
    }

    fn notify(&mut self, run: &Run<'p, S>) -> bool {
        if self.observers.is_empty() {
            return true;
        }
        let rec = run.record();
        let mut go_on = true;
        for o in &mut self.observers {
            if o.observe(&rec) == Control::Stop {
                go_on = false;
            }
        }
        go_on
    }
}

/// A run in progress: step it yourself (tight loops, benches) or let
/// [`Executor::run`] drive it.
#[derive(Clone)]
pub struct Run<'p, S: Solver> {
    solver: S,
    state: S::State,
    rng: Rng,
    eval: Evaluator<'p>,
    iteration: usize,
    max_iterations: usize,
    history: Vec<f64>,
    seed: u64,
    clock: Instant,
}

impl<'p, S: Solver> Run<'p, S> {
    /// Performs the next iteration; `false` (and nothing done) once the budget is used up.
    pub fn step(&mut self) -> bool {
        if self.iteration >= self.max_iterations {
            return false;
        }
        self.iteration += 1;
        let mut ctx = Context {
            rng: &mut self.rng,
            eval: &mut self.eval,
            iteration: self.iteration,
            max_iterations: self.max_iterations,
        };
        self.solver.step(&mut self.state, &mut ctx);
        self.history.push(self.state.best_cost());
        true
    }

    /// Performs one iteration even past the planned budget (schedules stay at their
    /// final value); for benchmarking an iteration in isolation.
    pub fn step_unbounded(&mut self) {
        let t = (self.iteration + 1).min(self.max_iterations);
        self.iteration += 1;
        let mut ctx = Context {
            rng: &mut self.rng,
            eval: &mut self.eval,
            iteration: t,
            max_iterations: self.max_iterations,
        };
        self.solver.step(&mut self.state, &mut ctx);
    }

    /// Best cost so far.
    pub fn best_cost(&self) -> f64 {
        self.state.best_cost()
    }

    /// The algorithm state.
    pub fn state(&self) -> &S::State {
        &self.state
    }

    /// Iterations completed.
    pub fn iteration(&self) -> usize {
        self.iteration
    }

    /// Evaluations used.
    pub fn evaluations(&self) -> u64 {
        self.eval.evaluations()
    }

    /// Evaluations that stopped at their bound (bound-aware evaluation).
    pub fn stopped_evaluations(&self) -> u64 {
        self.eval.stopped_evaluations()
    }

    /// The current [`IterationRecord`].
    pub fn record(&self) -> IterationRecord {
        let (mean, std, min, max) = self.state.population().cost_stats();
        IterationRecord {
            iteration: self.iteration,
            evaluations: self.eval.evaluations(),
            best_cost: self.state.best_cost(),
            mean,
            std,
            min,
            max,
            elapsed_s: self.clock.elapsed().as_secs_f64(),
        }
    }

    /// A snapshot to resume from.
    pub fn checkpoint(&self) -> Checkpoint<S::State> {
        Checkpoint {
            state: self.state.clone(),
            rng: self.rng.clone(),
            iteration: self.iteration,
            max_iterations: self.max_iterations,
            evaluations: self.eval.evaluations(),
            history: self.history.clone(),
            seed: self.seed,
        }
    }

    /// Ends the run.
    pub fn finish(self, termination: Termination) -> OptResult {
        OptResult {
            best_position: self.state.best_position().to_vec(),
            best_cost: self.state.best_cost(),
            history: self.history,
            evaluations: self.eval.evaluations(),
            iterations: self.iteration,
            wall_s: self.clock.elapsed().as_secs_f64(),
            termination,
            seed: self.seed,
        }
    }
}
