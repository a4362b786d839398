//! Closed-loop tuning: where the optimisers meet the controllers.
//!
//! A controller's tunable vector ([`TunableSpace`]: names, bounds, encodings) becomes a
//! box-bounded [`Problem`]; a candidate is decoded straight into the controller's typed
//! parameters ([`TunableSpace::decode`]) and evaluated by [`Case::evaluate_params`], the path
//! `auvlab track --params` takes too. Its cost is the closed-loop cost of paper eq. (58) of one [`Case`]
//! (trajectory, disturbance preset, seed) — or the mean over several cases that differ only
//! in their seed, which keeps an optimiser from fitting one disturbance realisation
//! (`docs/experiments.md` shows what single-seed tuning did to ANFSGA). A diverged run costs
//! the finite penalty
//! J_fail = 1e5·(1 + (T − t_fail)/T) of the closed loop, so an optimiser never sees NaN.
//! The population is evaluated in parallel with rayon; each evaluation is a pure function of
//! the candidate, so a tuning run is bit-identical whatever the thread count.
//!
//! ANSIGWO is [`tune`] with `controller = "ans"` and `Algorithm::Igwo`; ANFSGA is
//! `controller = "anfsga"` with `Algorithm::Ga` (`docs/baselines.md#model-knowledge-and-fairness`:
//! same cost, same tuning seed, the paper's 370 iterations × population).

use crate::ExperimentError;
use crate::case::Case;
use crate::closed_loop::{BoundedRun, CostBound, FAIL_COST_SCALE, RunResult, check_run};
use crate::controllers::{
    ControllerKind, ControllerParams, TunableSpace, anfsga_controller, ans_controller,
};
use auv_core::Controller;
use auvlab_simd::{F64x4, Real as _};
use baselines::anfsga::{AnfsgaController, AnfsgaLanes};
use metaheuristics::study::{Algorithm, AlgorithmConfig};
use metaheuristics::{
    BestSoFar, Bounds, Budget, Checkpoint, Control, Evaluated, Evaluation, Executor,
    IterationRecord, OptResult, Problem, Solver, Termination,
};
use rayon::prelude::*;
use serde::Serialize;
use serde::de::DeserializeOwned;
use smc_controller::{AnsController, AnsLanes};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};

/// The cost of a candidate the controller refuses to build (cannot happen for a decoded
/// in-bounds vector; kept finite and equal to the worst failure penalty, J_fail at t = 0).
pub const REJECTED_COST: f64 = 2.0 * FAIL_COST_SCALE;

/// A controller's tunable vector on one or more cases, as an optimiser's problem: the cost
/// is the mean over the cases of paper eq. (58) (or the failure penalty).
///
/// It evaluates with a bound ([`Problem::cost_bounded`]): the cases are run one after the
/// other, each stopping as soon as the mean's lower bound reaches the bound
/// ([`CostBound`]), and the candidate then costs "at least" that lower bound.
///
/// An ANS or ANFSGA population is evaluated in lanes ([`Case::run_ans_lanes`],
/// [`Case::run_anfsga_lanes`]): four candidates' runs of one case at once, each lane bit for
/// bit the candidate's own run, so every cost, every "at least" and every counter equal the
/// one-run evaluation's ([`TuningProblem::with_lanes`] switches it off, for comparisons).
pub struct TuningProblem<'a> {
    cases: &'a [Case],
    space: TunableSpace,
    bounds: Bounds,
    counts: Counters,
    lanes: bool,
    /// The lane trace, when it is recorded ([`TuningProblem::with_lane_trace`]).
    trace: Option<Trace>,
}

/// The recorded rounds, and the number of population evaluations started.
#[derive(Default)]
struct Trace {
    rounds: Mutex<Vec<LaneRound>>,
    evaluations: AtomicUsize,
}

/// One round of a lane-batched population evaluation, as [`TuningProblem::lane_trace`]
/// records it: the tasks that ran side by side on the threads.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LaneRound {
    /// Which population evaluation (0, 1, … in the order they started; a population whose
    /// every candidate was rejected has no round).
    pub evaluation: usize,
    /// The round within it (0: every case of the exact candidates and the first case of the
    /// bounded ones; then the next case of the bounded candidates still undecided).
    pub round: usize,
    /// The round's tasks, in task order.
    pub tasks: Vec<LaneTask>,
}

/// One task of a [`LaneRound`]: the runs of one case in the lanes of one batch, or one run on
/// its own.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LaneTask {
    /// The case (an index into the problem's cases).
    pub case: usize,
    /// `true`: a batch (one run per lane); `false`: one run on the one-run path.
    pub batched: bool,
    /// The integration steps each run took (a run stopped at its bound: the steps up to
    /// there; 0 for a run that returned an error, which checked runs do not), in lane order;
    /// a batch lasts as long as its longest run.
    pub steps: Vec<usize>,
}

/// Work counters of a [`TuningProblem`] (relaxed atomics: evaluations run in parallel).
#[derive(Default)]
struct Counters {
    runs: AtomicU64,
    steps: AtomicU64,
    stopped: AtomicU64,
}

/// What a [`TuningProblem`] simulated: closed-loop runs started, integration steps taken,
/// and runs stopped at their bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SimulationCounts {
    /// Closed-loop runs started (one per case per evaluated candidate, fewer when a
    /// candidate's bound was reached before its last case).
    pub runs: u64,
    /// Integration steps taken over all runs.
    pub steps: u64,
    /// Runs stopped at their bound.
    pub stopped: u64,
}

impl<'a> TuningProblem<'a> {
    /// The problem of tuning `space` on `cases` (at least one).
    pub fn new(cases: &'a [Case], space: TunableSpace) -> Result<Self, ExperimentError> {
        if cases.is_empty() {
            return Err(ExperimentError::invalid(
                "cases",
                0.0,
                "at least one case to tune on",
            ));
        }
        let (lower, upper): (Vec<f64>, Vec<f64>) = space.encoded_bounds().into_iter().unzip();
        let bounds = Bounds::new(lower, upper).map_err(ExperimentError::Optimiser)?;
        Ok(Self {
            cases,
            space,
            bounds,
            counts: Counters::default(),
            lanes: true,
            trace: None,
        })
    }

    /// The same problem recording, when `on`, which runs went into which lane batches
    /// ([`TuningProblem::lane_trace`]): a diagnostic of how well the lanes are used (their
    /// occupancy, the runs left to go one by one). Recording changes no result.
    pub fn with_lane_trace(mut self, on: bool) -> Self {
        self.trace = on.then(Trace::default);
        self
    }

    /// The rounds of every lane-batched population evaluation so far, in the order they ran
    /// (empty unless [`TuningProblem::with_lane_trace`] is on and the populations run in
    /// lanes: ANS or ANFSGA, [`TuningProblem::with_lanes`] on).
    pub fn lane_trace(&self) -> Vec<LaneRound> {
        self.trace
            .as_ref()
            .map(|t| t.rounds.lock().unwrap_or_else(|e| e.into_inner()).clone())
            .unwrap_or_default()
    }

    /// The same problem with the lane-batched evaluation of ANS and ANFSGA populations on
    /// (`true`, the default) or off. The costs are the same either way (tested); only the time
    /// differs.
    pub fn with_lanes(mut self, on: bool) -> Self {
        self.lanes = on;
        self
    }

    /// What this problem has simulated so far.
    pub fn simulation_counts(&self) -> SimulationCounts {
        SimulationCounts {
            runs: self.counts.runs.load(Ordering::Relaxed),
            steps: self.counts.steps.load(Ordering::Relaxed),
            stopped: self.counts.stopped.load(Ordering::Relaxed),
        }
    }

    fn count(&self, steps: usize, stopped: bool) {
        self.counts.runs.fetch_add(1, Ordering::Relaxed);
        self.counts.steps.fetch_add(steps as u64, Ordering::Relaxed);
        if stopped {
            self.counts.stopped.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// The tunable space.
    pub fn space(&self) -> &TunableSpace {
        &self.space
    }

    /// The closed-loop runs of an encoded candidate, one per case.
    pub fn runs(&self, x: &[f64]) -> Result<Vec<RunResult>, ExperimentError> {
        let params = self.space.decode(x)?;
        self.cases
            .iter()
            .map(|c| {
                let r = c.evaluate_params(&params)?;
                self.count(r.steps, false);
                Ok(r)
            })
            .collect()
    }

    /// [`Problem::cost_bounded`]: as [`Problem::cost`], stopping at `bound`.
    ///
    /// Exactness: every controller is built and every run checked ([`check_run`]) before the
    /// first step, so a candidate the exact path rejects ([`REJECTED_COST`]) is rejected here
    /// too and a checked run cannot fail later; runs that complete are the exact runs, and
    /// their mean is computed by [`mean_cost`] as in [`Problem::cost`]; a run stopped at its
    /// bound proves that the mean is at least the [`CostBound`] lower bound reported.
    fn cost_with_bound(&self, x: &[f64], bound: f64) -> Evaluated {
        let Ok(params) = self.space.decode(x) else {
            return Evaluated::Exact(REJECTED_COST);
        };
        let mut controllers = Vec::with_capacity(self.cases.len());
        for c in self.cases {
            match c.controller_with(&params) {
                Ok(ctrl) if check_run(ctrl.as_ref(), &c.settings).is_ok() => controllers.push(ctrl),
                _ => return Evaluated::Exact(REJECTED_COST),
            }
        }
        let mut runs = Vec::with_capacity(self.cases.len());
        let mut rule = CostBound::new(bound, 0.0, self.cases.len() as f64);
        for (c, mut ctrl) in self.cases.iter().zip(controllers) {
            // The runs still to come cost at least 0.
            if let Some(v) = rule.reached(0.0) {
                return Evaluated::AtLeast(v);
            }
            match c.run_bounded(ctrl.as_mut(), &rule) {
                Ok(BoundedRun::Complete(r)) => {
                    self.count(r.steps, false);
                    rule.prefix += r.cost();
                    runs.push(r);
                }
                Ok(BoundedRun::Stopped {
                    lower_bound, steps, ..
                }) => {
                    self.count(steps, true);
                    return Evaluated::AtLeast(lower_bound);
                }
                Err(_) => return Evaluated::Exact(REJECTED_COST),
            }
        }
        Evaluated::Exact(mean_cost(&runs))
    }
}

/// A controller whose population [`TuningProblem::evaluate_in_lanes`] runs in lanes.
trait LaneKind {
    /// One candidate's controller.
    type One: Controller + Clone + Send + Sync;
    /// Candidate `params`' controller on `case`, checked for the run (`None`: rejected, or
    /// not this kind's parameters).
    fn build(params: &ControllerParams, case: &Case) -> Option<Self::One>;
    /// Four candidates' runs of `case` in the lanes of one batch (`None`: an error, which
    /// checked controllers do not raise).
    fn run(
        case: &Case,
        ctrls: [&Self::One; 4],
        bounds: &[Option<CostBound>],
    ) -> Option<Vec<BoundedRun>>;
}

/// A [`LaneKind`] for the controller of `ControllerParams::$variant`: built by `$build`,
/// checked for the run, packed into `$lanes` and run by `Case::$run`.
macro_rules! lane_kind {
    ($(#[$m:meta])* $kind:ident: $variant:ident, $one:ty, $lanes:ident, $build:ident, $run:ident) => {
        $(#[$m])*
        struct $kind;

        impl LaneKind for $kind {
            type One = $one;

            fn build(params: &ControllerParams, case: &Case) -> Option<$one> {
                let ControllerParams::$variant(p) = params else {
                    return None;
                };
                $build(p, &case.nominal, case.settings.control_period(), case.tau_max)
                    .ok()
                    .filter(|ctrl| check_run(ctrl, &case.settings).is_ok())
            }

            fn run(
                case: &Case,
                ctrls: [&$one; 4],
                bounds: &[Option<CostBound>],
            ) -> Option<Vec<BoundedRun>> {
                let mut lanes = $lanes::<F64x4>::new(&ctrls).ok()?;
                case.$run(&mut lanes, bounds).ok()
            }
        }
    };
}

lane_kind! {
    /// ANS in lanes ([`Case::run_ans_lanes`]).
    AnsKind: Ans, AnsController, AnsLanes, ans_controller, run_ans_lanes
}
lane_kind! {
    /// ANFSGA in lanes ([`Case::run_anfsga_lanes`]).
    AnfsgaKind: Anfsga, AnfsgaController, AnfsgaLanes, anfsga_controller, run_anfsga_lanes
}

/// One candidate's progress through the cases of a lane-batched evaluation.
struct Candidate<C> {
    /// The candidate's bound (`None`: exact evaluation).
    bound: Option<f64>,
    /// Its controller on each case.
    controllers: Vec<C>,
    /// The sum of the costs of its completed runs, in case order (bounded candidates).
    prefix: f64,
    /// The next case a bounded candidate runs (its cases run one per round, in order).
    next: usize,
    /// Its run on each case, as they complete.
    runs: Vec<Option<RunResult>>,
    /// Its result, once known before the last case.
    result: Option<Evaluated>,
}

/// One unit of work of a round of [`TuningProblem::evaluate_in_lanes`]: four candidates on
/// a case in the lanes of one batch, or one candidate on its own (a case's last one to
/// three: a batch that is not full costs as much as a full one).
enum Work {
    Lanes { case: usize, members: [usize; 4] },
    One { case: usize, member: usize },
}

impl TuningProblem<'_> {
    /// The population `xs` (rows) evaluated in lanes with `bounds` (one per row; `None`:
    /// exact), or `None` when the lanes do not apply (neither ANS nor ANFSGA, or switched
    /// off).
    ///
    /// The same evaluation as [`Problem::cost_bounded`] row by row (and [`Problem::cost`]
    /// for an infinite bound), reorganised into rounds: every candidate's controllers are
    /// built and checked first (a rejected candidate costs [`REJECTED_COST`]). The first
    /// round runs every case of every exact candidate, and the first case of every bounded
    /// one; each later round runs the next case of each bounded candidate still undecided
    /// (a bounded candidate's cases run in order, because each run's bound depends on the
    /// costs before it: [`CostBound`] of its bound, the prefix of its earlier runs and the
    /// number of cases; a lane that reaches its bound decides its candidate, "at least").
    /// Within a round the runs of a case go four to a batch, and the last one to three run
    /// one by one ([`Case::run`], [`Case::run_bounded`], the same bits); a round's tasks run
    /// in parallel when `parallel`, and their results go to their candidates in task order,
    /// so nothing depends on the thread count. An exact candidate's mean is taken in case
    /// order, as [`Problem::cost`] takes it.
    fn evaluate_in_lanes(
        &self,
        xs: &[f64],
        bounds: &[Option<f64>],
        parallel: bool,
    ) -> Option<Vec<Evaluated>> {
        match (self.lanes, self.space.kind) {
            (true, ControllerKind::Ans) => Some(self.lanes_of::<AnsKind>(xs, bounds, parallel)),
            (true, ControllerKind::Anfsga) => {
                Some(self.lanes_of::<AnfsgaKind>(xs, bounds, parallel))
            }
            _ => None,
        }
    }

    /// [`TuningProblem::evaluate_in_lanes`] for controllers of kind `K`.
    fn lanes_of<K: LaneKind>(
        &self,
        xs: &[f64],
        bounds: &[Option<f64>],
        parallel: bool,
    ) -> Vec<Evaluated> {
        let d = self.bounds.dim();
        let n_cases = self.cases.len();
        let divisor = n_cases as f64;
        let build = |(x, &bound): (&[f64], &Option<f64>)| {
            let controllers = self.space.decode(x).ok().and_then(|p| {
                self.cases
                    .iter()
                    .map(|case| K::build(&p, case))
                    .collect::<Option<Vec<_>>>()
            });
            Candidate {
                bound,
                result: controllers
                    .is_none()
                    .then_some(Evaluated::Exact(REJECTED_COST)),
                controllers: controllers.unwrap_or_default(),
                prefix: 0.0,
                next: 0,
                runs: vec![None; n_cases],
            }
        };
        // Building a controller can cost a fair part of a run (ANFSGA's): in parallel too.
        let evaluation = self
            .trace
            .as_ref()
            .map(|t| t.evaluations.fetch_add(1, Ordering::Relaxed));
        let mut candidates: Vec<Candidate<K::One>> = if parallel {
            xs.par_chunks_exact(d).zip(bounds).map(build).collect()
        } else {
            xs.chunks_exact(d).zip(bounds).map(build).collect()
        };
        for round in 0.. {
            // Who runs which case this round, case by case in candidate order.
            let mut wanted: Vec<Vec<usize>> = vec![Vec::new(); n_cases];
            for (i, c) in candidates.iter_mut().enumerate() {
                if c.result.is_some() {
                    continue;
                }
                match c.bound {
                    None if round == 0 => wanted.iter_mut().for_each(|w| w.push(i)),
                    None => {}
                    // Every case run: its mean, below.
                    Some(_) if c.next == n_cases => {}
                    Some(b) => {
                        // The runs still to come cost at least 0 (as in `cost_with_bound`).
                        if let Some(v) = CostBound::new(b, c.prefix, divisor).reached(0.0) {
                            c.result = Some(Evaluated::AtLeast(v));
                        } else {
                            wanted[c.next].push(i);
                        }
                    }
                }
            }
            let mut tasks = Vec::new();
            let mut singles = Vec::new();
            for (case, members) in wanted.iter().enumerate() {
                let mut groups = members.chunks_exact(F64x4::LANES);
                for g in groups.by_ref() {
                    let members = [g[0], g[1], g[2], g[3]];
                    tasks.push(Work::Lanes { case, members });
                }
                for &member in groups.remainder() {
                    singles.push(Work::One { case, member });
                }
            }
            tasks.append(&mut singles);
            if tasks.is_empty() {
                break;
            }
            let rule =
                |c: &Candidate<K::One>| c.bound.map(|b| CostBound::new(b, c.prefix, divisor));
            let run_task = |task: &Work| -> Vec<Option<BoundedRun>> {
                match *task {
                    Work::Lanes { case, members } => {
                        let ctrls = members.map(|i| &candidates[i].controllers[case]);
                        let lane_bounds = members.map(|i| rule(&candidates[i]));
                        match K::run(&self.cases[case], ctrls, &lane_bounds) {
                            Some(runs) => runs.into_iter().map(Some).collect(),
                            None => vec![None; F64x4::LANES],
                        }
                    }
                    Work::One { case, member } => {
                        let c = &candidates[member];
                        let mut ctrl = c.controllers[case].clone();
                        let run = match rule(c) {
                            Some(b) => self.cases[case].run_bounded(&mut ctrl, &b),
                            None => self.cases[case]
                                .run(&mut ctrl, &mut ())
                                .map(BoundedRun::Complete),
                        };
                        vec![run.ok()]
                    }
                }
            };
            let outcomes: Vec<Vec<Option<BoundedRun>>> = if parallel && tasks.len() > 1 {
                // One task per job: a round has few tasks of unequal length (a batch costs
                // about 2.5 single runs), and rayon's default splitting would leave a thread
                // idle while another works through a run of batches.
                tasks.par_iter().with_max_len(1).map(run_task).collect()
            } else {
                tasks.iter().map(run_task).collect()
            };
            // The round's lane trace, when it is recorded, from the runs as they are applied.
            let mut traced = evaluation.map(|_| Vec::with_capacity(tasks.len()));
            for (task, outcome) in tasks.iter().zip(outcomes) {
                let (case, members): (usize, &[usize]) = match task {
                    Work::Lanes { case, members } => (*case, members),
                    Work::One { case, member } => (*case, std::slice::from_ref(member)),
                };
                let mut steps_of = Vec::new();
                for (&i, run) in members.iter().zip(outcome) {
                    let c = &mut candidates[i];
                    let steps = match run {
                        Some(BoundedRun::Complete(r)) => {
                            self.count(r.steps, false);
                            if c.bound.is_some() {
                                c.prefix += r.cost();
                                c.next += 1;
                            }
                            let steps = r.steps;
                            c.runs[case] = Some(r);
                            steps
                        }
                        Some(BoundedRun::Stopped {
                            lower_bound, steps, ..
                        }) => {
                            self.count(steps, true);
                            c.result = Some(Evaluated::AtLeast(lower_bound));
                            steps
                        }
                        // Cannot happen for checked runs; the exact path's answer to an error.
                        None => {
                            c.result = Some(Evaluated::Exact(REJECTED_COST));
                            0
                        }
                    };
                    if traced.is_some() {
                        steps_of.push(steps);
                    }
                }
                if let Some(t) = &mut traced {
                    t.push(LaneTask {
                        case,
                        batched: matches!(task, Work::Lanes { .. }),
                        steps: steps_of,
                    });
                }
            }
            if let (Some(trace), Some(evaluation), Some(tasks)) = (&self.trace, evaluation, traced)
            {
                trace
                    .rounds
                    .lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .push(LaneRound {
                        evaluation,
                        round,
                        tasks,
                    });
            }
        }
        candidates
            .into_iter()
            .map(|c| {
                c.result.unwrap_or_else(|| {
                    let runs: Vec<RunResult> = c.runs.into_iter().flatten().collect();
                    Evaluated::Exact(mean_cost(&runs))
                })
            })
            .collect()
    }
}

impl Problem for TuningProblem<'_> {
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }

    fn cost_batch(&self, xs: &[f64], out: &mut [f64], parallel: bool) {
        let exact = vec![None; out.len()];
        match self.evaluate_in_lanes(xs, &exact, parallel) {
            Some(r) => {
                for (o, r) in out.iter_mut().zip(r) {
                    *o = r.value();
                }
            }
            None => metaheuristics::row_by_row(self, xs, out, parallel),
        }
    }

    fn cost_batch_bounded(
        &self,
        xs: &[f64],
        bounds: &[f64],
        out: &mut [Evaluated],
        parallel: bool,
    ) {
        let finite: Vec<Option<f64>> = bounds
            .iter()
            .map(|&b| (b < f64::INFINITY).then_some(b))
            .collect();
        match self.evaluate_in_lanes(xs, &finite, parallel) {
            Some(r) => out.copy_from_slice(&r),
            None => metaheuristics::row_by_row_bounded(self, xs, bounds, out, parallel),
        }
    }

    fn cost(&self, x: &[f64]) -> f64 {
        match self.runs(x) {
            Ok(r) => mean_cost(&r),
            Err(_) => REJECTED_COST,
        }
    }

    fn cost_bounded(&self, x: &[f64], bound: f64) -> Evaluated {
        if bound < f64::INFINITY {
            self.cost_with_bound(x, bound)
        } else {
            Evaluated::Exact(self.cost(x))
        }
    }
}

/// Settings of one tuning run.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneSettings {
    /// The controller (`ans`, `anfsga`, `anfsmc`).
    pub controller: String,
    /// The optimiser.
    pub algorithm: Algorithm,
    /// Overrides of the optimiser's parameters (JSON object of its fields), if any.
    pub algorithm_params: Option<serde_json::Value>,
    /// Population N.
    pub population: usize,
    /// Iterations T (the paper: 370).
    pub iterations: usize,
    /// The optimiser's seed.
    pub seed: u64,
    /// Parallel (rayon) or sequential evaluation of the population: same results.
    pub evaluation: Evaluation,
    /// Put the controller's hand-set parameters into the initial population (one agent).
    pub warm_start: bool,
    /// Hand a checkpoint to the caller every this many iterations (0: never).
    pub checkpoint_every: usize,
}

/// The outcome of a tuning run.
#[derive(Debug, Clone)]
pub struct TuneReport {
    /// The best parameters as the parameter file's table (every name of the space, decoded
    /// values): `best.to_table()`.
    pub params: toml::Table,
    /// The best parameters, typed (the optimiser's best position decoded).
    pub best: ControllerParams,
    /// The closed-loop runs of the best parameters, one per case, re-evaluated from `best`
    /// through the same path as `auvlab track --params` ([`Case::evaluate_params`]).
    pub runs: Vec<RunResult>,
    /// The reported cost: the mean of the runs' costs (with one case, `auvlab track
    /// --params` on that case reports exactly this).
    pub cost: f64,
    /// The optimiser's result (best encoded position, best-so-far history, evaluations…).
    pub optimiser: OptResult,
    /// The closed-loop cost of the hand-set parameters on the same case (the start point).
    pub hand_set_cost: f64,
    /// What the optimiser's evaluations simulated (the re-evaluation of the result and of
    /// the hand-set start not included).
    pub simulated: SimulationCounts,
}

/// How [`tune_with`] reports progress.
pub enum Progress<'a> {
    /// Every [`IterationRecord`], its population statistics (`mean`, `std`, `min`, `max`)
    /// those of exact evaluation: the population's costs are kept exact, so bound-aware
    /// evaluation may skip only candidates whose cost is discarded (what [`tune`] does).
    Records(&'a mut dyn FnMut(&IterationRecord)),
    /// Records of which the callback reads only `iteration`, `evaluations`, `best_cost` and
    /// `elapsed_s` ([`metaheuristics::BestSoFar`]): bound-aware evaluation may also skip
    /// candidates whose cost would only have entered the population statistics. Every
    /// result, the best-so-far history, the checkpoints (which keep the population's costs
    /// exact) and those four fields are bit-identical to [`Progress::Records`].
    BestSoFar(&'a mut dyn FnMut(&IterationRecord)),
}

/// The mean cost of runs (the tuning objective over several cases).
pub fn mean_cost(runs: &[RunResult]) -> f64 {
    runs.iter().map(RunResult::cost).sum::<f64>() / runs.len() as f64
}

/// Tunes `settings.controller` on `cases`. `progress` sees every iteration's record;
/// `checkpoint` (when `settings.checkpoint_every > 0`) receives a JSON snapshot of the run
/// from which `resume` continues bit-identically. Evaluation is bound-aware
/// ([`TuningProblem`]), with the population's costs kept exact ([`Progress::Records`]):
/// everything is bit-identical to evaluating every candidate exactly.
pub fn tune(
    cases: &[Case],
    settings: &TuneSettings,
    progress: &mut dyn FnMut(&IterationRecord),
    checkpoint: Option<&mut dyn FnMut(serde_json::Value)>,
    resume: Option<serde_json::Value>,
) -> Result<TuneReport, ExperimentError> {
    tune_with(
        cases,
        settings,
        Progress::Records(progress),
        checkpoint,
        resume,
        true,
    )
}

/// [`tune`] with a choice of progress reporting ([`Progress`]) and of bound-aware
/// evaluation (`bound_aware = false` evaluates every candidate exactly: the reference that
/// the bit-identity tests compare with).
pub fn tune_with(
    cases: &[Case],
    settings: &TuneSettings,
    progress: Progress<'_>,
    checkpoint: Option<&mut dyn FnMut(serde_json::Value)>,
    resume: Option<serde_json::Value>,
    bound_aware: bool,
) -> Result<TuneReport, ExperimentError> {
    let problem = TuningProblem::new(cases, TunableSpace::of(&settings.controller)?)?;
    tune_problem(
        &problem,
        settings,
        progress,
        checkpoint,
        resume,
        bound_aware,
    )
}

/// [`tune_with`] (bound-aware, no checkpoints) with the lane trace on
/// ([`TuningProblem::with_lane_trace`]): the same report bit for bit, and the lane batches of
/// every population it evaluated.
pub fn tune_with_lane_trace(
    cases: &[Case],
    settings: &TuneSettings,
    progress: Progress<'_>,
) -> Result<(TuneReport, Vec<LaneRound>), ExperimentError> {
    let problem =
        TuningProblem::new(cases, TunableSpace::of(&settings.controller)?)?.with_lane_trace(true);
    let report = tune_problem(&problem, settings, progress, None, None, true)?;
    Ok((report, problem.lane_trace()))
}

/// The body of [`tune_with`] on a prepared problem.
fn tune_problem(
    problem: &TuningProblem<'_>,
    settings: &TuneSettings,
    progress: Progress<'_>,
    checkpoint: Option<&mut dyn FnMut(serde_json::Value)>,
    resume: Option<serde_json::Value>,
    bound_aware: bool,
) -> Result<TuneReport, ExperimentError> {
    let cases = problem.cases;
    let space = &problem.space;
    let start = space.encode(&space.hand_set)?;
    let config = settings
        .algorithm
        .configure(settings.algorithm_params.as_ref())
        .map_err(ExperimentError::Optimiser)?;
    let run = Runner {
        problem,
        settings,
        start: if settings.warm_start {
            vec![start.clone()]
        } else {
            Vec::new()
        },
        progress,
        checkpoint,
        resume,
        bound_aware,
    };
    let optimiser = match config {
        AlgorithmConfig::Igwo(a) => run.go(a),
        AlgorithmConfig::IgwoDlh(a) => run.go(a),
        AlgorithmConfig::Gwo(a) => run.go(a),
        AlgorithmConfig::Sma(a) => run.go(a),
        AlgorithmConfig::Ga(a) => run.go(a),
        AlgorithmConfig::Pso(a) => run.go(a),
        AlgorithmConfig::Goa(a) => run.go(a),
        AlgorithmConfig::Qpso(a) => run.go(a),
        AlgorithmConfig::Random(a) => run.go(a),
    }?;
    let simulated = problem.simulation_counts();
    let best = problem.space.decode(&optimiser.best_position)?;
    let runs = cases
        .iter()
        .map(|c| c.evaluate_params(&best))
        .collect::<Result<Vec<_>, _>>()?;
    let hand_set_cost = problem.cost(&start);
    Ok(TuneReport {
        params: best.to_table(),
        best,
        cost: mean_cost(&runs),
        runs,
        optimiser,
        hand_set_cost,
        simulated,
    })
}

/// The generic part of [`tune`] (one monomorphisation per algorithm).
struct Runner<'a, 'b, 'c> {
    problem: &'a TuningProblem<'a>,
    settings: &'a TuneSettings,
    start: Vec<Vec<f64>>,
    progress: Progress<'b>,
    checkpoint: Option<&'c mut dyn FnMut(serde_json::Value)>,
    resume: Option<serde_json::Value>,
    bound_aware: bool,
}

impl Runner<'_, '_, '_> {
    fn go<S>(self, solver: S) -> Result<OptResult, ExperimentError>
    where
        S: Solver + Clone,
        S::State: Serialize + DeserializeOwned,
    {
        let opt = ExperimentError::Optimiser;
        let Runner {
            problem,
            settings,
            start,
            progress,
            checkpoint,
            resume,
            bound_aware,
        } = self;
        let ex = Executor::new(problem, solver, settings.population)
            .budget(Budget::Iterations(settings.iterations))
            .seed(settings.seed)
            .evaluation(settings.evaluation)
            .bound_aware(bound_aware);
        let mut ex = match progress {
            Progress::Records(f) => ex.observer(move |r: &IterationRecord| {
                f(r);
                Control::Continue
            }),
            Progress::BestSoFar(f) => ex.observer(BestSoFar(move |r: &IterationRecord| {
                f(r);
                Control::Continue
            })),
        };
        if !start.is_empty() {
            ex = ex.initial_positions(start);
        }
        if let (Some(hook), true) = (checkpoint, settings.checkpoint_every > 0) {
            ex = ex.checkpoint_every(
                settings.checkpoint_every,
                move |c: &Checkpoint<S::State>| {
                    if let Ok(v) = serde_json::to_value(c) {
                        hook(v);
                    }
                },
            );
        }
        if let Some(v) = resume {
            let c: Checkpoint<S::State> = serde_json::from_value(v)
                .map_err(|e| ExperimentError::Checkpoint(std::sync::Arc::new(e)))?;
            ex = ex.resume_from(c);
        }
        let r = ex.run().map_err(opt)?;
        debug_assert!(
            r.termination == Termination::Budget || r.termination == Termination::Observer
        );
        Ok(r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use disturbances::Preset;

    fn settings(algorithm: Algorithm, evaluation: Evaluation) -> TuneSettings {
        TuneSettings {
            controller: "ans".into(),
            algorithm,
            algorithm_params: None,
            population: 6,
            iterations: 2,
            seed: 11,
            evaluation,
            warm_start: true,
            checkpoint_every: 0,
        }
    }

    fn short_case() -> Case {
        let mut c = Case::standard("paper", Some(Preset::Paper), 2).unwrap();
        c.settings.duration = 4.0;
        Case::new(
            c.nominal.clone(),
            c.reference,
            c.settings,
            c.tau_max,
            c.preset,
            c.seed,
        )
        .unwrap()
    }

    #[test]
    fn tuning_reports_the_cost_track_would_report_and_never_loses_the_start_point() {
        let case = short_case();
        let s = settings(Algorithm::Igwo, Evaluation::Parallel);
        let mut seen = 0;
        let r = tune(
            std::slice::from_ref(&case),
            &s,
            &mut |_| seen += 1,
            None,
            None,
        )
        .unwrap();
        assert_eq!(seen, 3, "initial population + 2 iterations");
        assert_eq!(r.optimiser.evaluations, 6 * 3);
        // The reported cost is that of the decoded parameters through the track path…
        let again = case.evaluate("ans", Some(&r.params)).unwrap();
        assert_eq!(again.cost().to_bits(), r.cost.to_bits());
        // …equal to the optimiser's best (decode is exact on a decoded vector).
        assert_eq!(r.cost.to_bits(), r.optimiser.best_cost.to_bits());
        // The hand-set start was in the population, so the best is no worse.
        assert!(r.cost <= r.hand_set_cost);
        // Sequential and parallel evaluation give the same run.
        let q = tune(
            std::slice::from_ref(&case),
            &settings(Algorithm::Igwo, Evaluation::Sequential),
            &mut |_| {},
            None,
            None,
        )
        .unwrap();
        assert_eq!(q.optimiser.history, r.optimiser.history);
        assert_eq!(q.optimiser.best_position, r.optimiser.best_position);
    }

    #[test]
    fn a_resumed_run_equals_an_uninterrupted_one() {
        let case = short_case();
        let mut s = settings(Algorithm::Ga, Evaluation::Parallel);
        s.iterations = 3;
        s.checkpoint_every = 1;
        let mut snaps = Vec::new();
        let mut hook = |v: serde_json::Value| snaps.push(v);
        let full = tune(
            std::slice::from_ref(&case),
            &s,
            &mut |_| {},
            Some(&mut hook),
            None,
        )
        .unwrap();
        assert!(!snaps.is_empty());
        let first = snaps[0].clone();
        let resumed = tune(
            std::slice::from_ref(&case),
            &s,
            &mut |_| {},
            None,
            Some(first),
        )
        .unwrap();
        assert_eq!(resumed.optimiser.history, full.optimiser.history);
        assert_eq!(resumed.cost.to_bits(), full.cost.to_bits());
    }

    #[test]
    fn several_seeds_tune_the_mean_cost() {
        let a = short_case();
        let mut b = a.clone();
        b = Case::new(
            b.nominal.clone(),
            b.reference,
            b.settings,
            b.tau_max,
            b.preset,
            7,
        )
        .unwrap();
        let cases = [a, b];
        let s = settings(Algorithm::Pso, Evaluation::Parallel);
        let r = tune(&cases, &s, &mut |_| {}, None, None).unwrap();
        assert_eq!(r.runs.len(), 2);
        let each: Vec<f64> = cases
            .iter()
            .map(|c| c.evaluate("ans", Some(&r.params)).unwrap().cost())
            .collect();
        assert_eq!(r.cost.to_bits(), ((each[0] + each[1]) / 2.0).to_bits());
        assert_eq!(r.cost.to_bits(), r.optimiser.best_cost.to_bits());
        assert_ne!(each[0], each[1]);
        assert!(tune(&[], &s, &mut |_| {}, None, None).is_err());
    }

    #[test]
    fn bad_tuning_settings_are_errors() {
        let case = short_case();
        let mut s = settings(Algorithm::Gwo, Evaluation::Sequential);
        s.iterations = 0;
        let e = tune(std::slice::from_ref(&case), &s, &mut |_| {}, None, None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("iterations"), "{e}");
        s.iterations = 1;
        s.controller = "ctc".into();
        let e = tune(std::slice::from_ref(&case), &s, &mut |_| {}, None, None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("ctc") && e.contains("ans"), "{e}");
    }
}
