//! Multi-run studies: `R` seeded runs of one algorithm on one problem, summary statistics
//! and a JSON report (the engine behind `auvlab optimize`).

use crate::algorithms::{
    ga::Ga, goa::Goa, gwo::Gwo, gwo::HgwoSa, igwo_dlh::IgwoDlh, pso::Pso, qpso::Qpso,
    random_search::RandomSearch, sma::Sma,
};
use crate::core::Solver;
use crate::error::{Error, Result};
use crate::executor::{Budget, Executor, OptResult};
use crate::problem::{Evaluation, Problem};
use crate::rng::derive_seed;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The algorithms by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    /// HGWO-SA reconstruction of the seed paper's IGWO ([`HgwoSa`]).
    Igwo,
    /// Dimension-learning I-GWO ([`IgwoDlh`]).
    IgwoDlh,
    /// Canonical GWO ([`Gwo`]).
    Gwo,
    /// Slime mould algorithm ([`Sma`]).
    Sma,
    /// Real-coded GA ([`Ga`]).
    Ga,
    /// Inertia-weight PSO ([`Pso`]).
    Pso,
    /// Grasshopper optimisation ([`Goa`]).
    Goa,
    /// Quantum-behaved PSO ([`Qpso`]).
    Qpso,
    /// Uniform random search ([`RandomSearch`]).
    Random,
}

impl Algorithm {
    /// Every algorithm, in CLI order.
    pub const ALL: [Algorithm; 9] = [
        Algorithm::Igwo,
        Algorithm::IgwoDlh,
        Algorithm::Gwo,
        Algorithm::Sma,
        Algorithm::Ga,
        Algorithm::Pso,
        Algorithm::Goa,
        Algorithm::Qpso,
        Algorithm::Random,
    ];

    /// CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Igwo => "igwo",
            Algorithm::IgwoDlh => "igwo-dlh",
            Algorithm::Gwo => "gwo",
            Algorithm::Sma => "sma",
            Algorithm::Ga => "ga",
            Algorithm::Pso => "pso",
            Algorithm::Goa => "goa",
            Algorithm::Qpso => "qpso",
            Algorithm::Random => "random",
        }
    }

    /// Parses a CLI name (error lists the allowed names).
    pub fn parse(name: &str) -> Result<Self> {
        let lower = name.to_ascii_lowercase();
        Self::ALL
            .into_iter()
            .find(|a| a.name() == lower)
            .ok_or_else(|| Error::UnknownName {
                kind: "algorithm",
                name: name.to_string(),
                allowed: Self::ALL.map(|a| a.name()).join(", "),
            })
    }

    /// The algorithm with its default parameters overridden by the fields of `params`
    /// (a JSON object of the parameter struct's fields; unknown fields are an error).
    pub fn configure(self, params: Option<&serde_json::Value>) -> Result<AlgorithmConfig> {
        fn make<T: Default + serde::de::DeserializeOwned>(
            v: Option<&serde_json::Value>,
            algorithm: &'static str,
        ) -> Result<T> {
            match v {
                None => Ok(T::default()),
                Some(v) => serde_json::from_value(v.clone()).map_err(|e| Error::AlgorithmParams {
                    algorithm,
                    cause: crate::error::Source::new(e),
                }),
            }
        }
        let n = self.name();
        Ok(match self {
            Algorithm::Igwo => AlgorithmConfig::Igwo(make(params, n)?),
            Algorithm::IgwoDlh => AlgorithmConfig::IgwoDlh(make(params, n)?),
            Algorithm::Gwo => AlgorithmConfig::Gwo(make(params, n)?),
            Algorithm::Sma => AlgorithmConfig::Sma(make(params, n)?),
            Algorithm::Ga => AlgorithmConfig::Ga(make(params, n)?),
            Algorithm::Pso => AlgorithmConfig::Pso(make(params, n)?),
            Algorithm::Goa => AlgorithmConfig::Goa(make(params, n)?),
            Algorithm::Qpso => AlgorithmConfig::Qpso(make(params, n)?),
            Algorithm::Random => AlgorithmConfig::Random(RandomSearch),
        })
    }
}

/// A configured algorithm (parameter struct), dispatching to the generic executor.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum AlgorithmConfig {
    /// [`HgwoSa`].
    Igwo(HgwoSa),
    /// [`IgwoDlh`].
    IgwoDlh(IgwoDlh),
    /// [`Gwo`].
    Gwo(Gwo),
    /// [`Sma`].
    Sma(Sma),
    /// [`Ga`].
    Ga(Ga),
    /// [`Pso`].
    Pso(Pso),
    /// [`Goa`].
    Goa(Goa),
    /// [`Qpso`].
    Qpso(Qpso),
    /// [`RandomSearch`].
    Random(RandomSearch),
}

fn run_generic<S: Solver + Clone>(
    problem: &dyn Problem,
    solver: S,
    pop: usize,
    budget: Budget,
    seed: u64,
    evaluation: Evaluation,
) -> Result<OptResult> {
    Executor::new(problem, solver, pop)
        .budget(budget)
        .seed(seed)
        .evaluation(evaluation)
        .run()
}

impl AlgorithmConfig {
    /// The smallest population the algorithm works with.
    pub fn min_population(&self) -> usize {
        match self {
            AlgorithmConfig::Igwo(a) => a.min_population(),
            AlgorithmConfig::IgwoDlh(a) => a.min_population(),
            AlgorithmConfig::Gwo(a) => a.min_population(),
            AlgorithmConfig::Sma(a) => a.min_population(),
            AlgorithmConfig::Ga(a) => a.min_population(),
            AlgorithmConfig::Pso(a) => a.min_population(),
            AlgorithmConfig::Goa(a) => a.min_population(),
            AlgorithmConfig::Qpso(a) => a.min_population(),
            AlgorithmConfig::Random(a) => a.min_population(),
        }
    }

    /// One run.
    pub fn run(
        &self,
        problem: &dyn Problem,
        pop: usize,
        budget: Budget,
        seed: u64,
        evaluation: Evaluation,
    ) -> Result<OptResult> {
        let (p, b, s, e) = (pop, budget, seed, evaluation);
        match self {
            AlgorithmConfig::Igwo(a) => run_generic(problem, a.clone(), p, b, s, e),
            AlgorithmConfig::IgwoDlh(a) => run_generic(problem, a.clone(), p, b, s, e),
            AlgorithmConfig::Gwo(a) => run_generic(problem, a.clone(), p, b, s, e),
            AlgorithmConfig::Sma(a) => run_generic(problem, a.clone(), p, b, s, e),
            AlgorithmConfig::Ga(a) => run_generic(problem, a.clone(), p, b, s, e),
            AlgorithmConfig::Pso(a) => run_generic(problem, a.clone(), p, b, s, e),
            AlgorithmConfig::Goa(a) => run_generic(problem, a.clone(), p, b, s, e),
            AlgorithmConfig::Qpso(a) => run_generic(problem, a.clone(), p, b, s, e),
            AlgorithmConfig::Random(a) => run_generic(problem, a.clone(), p, b, s, e),
        }
    }
}

/// Settings of a study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StudyConfig {
    /// Population size.
    pub pop: usize,
    /// Per-run budget.
    pub budget: Budget,
    /// Number of runs `R ≥ 1`.
    pub runs: usize,
    /// Master seed; run `r` uses [`derive_seed`]`(seed, r)`.
    pub seed: u64,
    /// Worker threads (`None` = rayon's default). Runs are spread over the threads.
    pub threads: Option<usize>,
    /// Evaluation mode inside each run (default sequential: runs are already parallel).
    pub evaluation: Evaluation,
}

/// One run of a study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// Run index `r`.
    pub run: usize,
    /// The run's own seed (pass it to [`Executor::seed`] to replay this run alone).
    pub seed: u64,
    /// Best cost.
    pub best_cost: f64,
    /// Best position.
    pub best_position: Vec<f64>,
    /// Evaluations used.
    pub evaluations: u64,
    /// Iterations performed.
    pub iterations: usize,
    /// Best-so-far cost after the initial population and after each iteration.
    pub history: Vec<f64>,
    /// Wall seconds.
    pub wall_s: f64,
}

/// Summary statistics of the runs' best costs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Mean.
    pub mean: f64,
    /// Median.
    pub median: f64,
    /// Sample standard deviation (`n − 1`; 0 for one run).
    pub std: f64,
    /// Smallest.
    pub best: f64,
    /// Largest.
    pub worst: f64,
    /// Mean wall seconds per run.
    pub mean_wall_s: f64,
}

impl Summary {
    /// Statistics of `costs` with wall times `walls`.
    pub fn of(costs: &[f64], walls: &[f64]) -> Self {
        let n = costs.len();
        let mut sorted = costs.to_vec();
        sorted.sort_by(f64::total_cmp);
        let mean = costs.iter().sum::<f64>() / n as f64;
        let median = if n % 2 == 1 {
            sorted[n / 2]
        } else {
            0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
        };
        let std = if n > 1 {
            (costs.iter().map(|c| (c - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        Self {
            mean,
            median,
            std,
            best: sorted[0],
            worst: sorted[n - 1],
            mean_wall_s: walls.iter().sum::<f64>() / walls.len().max(1) as f64,
        }
    }
}

/// The JSON report of a study.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StudyReport {
    /// Algorithm name.
    pub algorithm: String,
    /// Parameters used.
    pub params: AlgorithmConfig,
    /// Problem name.
    pub function: String,
    /// Dimension.
    pub dim: usize,
    /// Settings.
    pub config: StudyConfig,
    /// The runs, in run order.
    pub runs: Vec<RunRecord>,
    /// Summary of the best costs.
    pub summary: Summary,
}

/// Runs a study of `algorithm` on `problem` (named `name` in the report).
pub fn run_study(
    problem: &dyn Problem,
    name: &str,
    algorithm: &str,
    params: AlgorithmConfig,
    config: &StudyConfig,
) -> Result<StudyReport> {
    if config.runs == 0 {
        return Err(Error::Study("runs must be at least 1 (got 0)".into()));
    }
    let work = || -> Result<Vec<RunRecord>> {
        (0..config.runs)
            .into_par_iter()
            .map(|r| {
                let seed = derive_seed(config.seed, r as u64);
                let res =
                    params.run(problem, config.pop, config.budget, seed, config.evaluation)?;
                Ok(RunRecord {
                    run: r,
                    seed,
                    best_cost: res.best_cost,
                    best_position: res.best_position,
                    evaluations: res.evaluations,
                    iterations: res.iterations,
                    history: res.history,
                    wall_s: res.wall_s,
                })
            })
            .collect()
    };
    let runs = match config.threads {
        Some(0) => return Err(Error::Study("threads must be at least 1 (got 0)".into())),
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .map_err(|e| Error::ThreadPool(crate::error::Source::new(e)))?
            .install(work)?,
        None => work()?,
    };
    let costs: Vec<f64> = runs.iter().map(|r| r.best_cost).collect();
    let walls: Vec<f64> = runs.iter().map(|r| r.wall_s).collect();
    Ok(StudyReport {
        algorithm: algorithm.to_string(),
        params,
        function: name.to_string(),
        dim: problem.bounds().dim(),
        config: config.clone(),
        summary: Summary::of(&costs, &walls),
        runs,
    })
}
