//! `auvlab optimize`: seeded multi-run studies of a metaheuristic on a benchmark function.
//!
//! The work is done by [`metaheuristics::study`]; this module parses, prints a summary
//! and writes the JSON report atomically, with its `provenance` (program, version, git
//! revision, command line; the resolved settings are the report's `params` and `config`).
//! A non-finite cost is never printed or written: the run fails naming it.

use anyhow::Context;
use metaheuristics::benchmarks::Benchmark;
use metaheuristics::study::{Algorithm, StudyConfig, run_study};
use metaheuristics::{Budget, Evaluation};
use std::path::PathBuf;

/// Arguments of `auvlab optimize`.
#[derive(Debug, clap::Args)]
pub struct OptimizeArgs {
    /// Algorithm: igwo (HGWO-SA reconstruction), igwo-dlh, gwo, sma, ga, pso, goa, qpso,
    /// random.
    #[arg(long, short = 'a')]
    pub algorithm: String,
    /// Benchmark function: sphere, rastrigin, rosenbrock, ackley, griewank, schwefel222,
    /// step; prefixed `shifted-` or `rotated-` for the shifted / shifted-rotated variants.
    #[arg(long, short = 'f')]
    pub function: String,
    /// Dimension D.
    #[arg(long, default_value_t = 30)]
    pub dim: usize,
    /// Population size N.
    #[arg(long, default_value_t = 25)]
    pub pop: usize,
    /// Iterations T (the initial population is iteration 0).
    #[arg(long, default_value_t = 370)]
    pub iters: usize,
    /// Evaluation budget instead of --iters (initial population included); use it to
    /// compare algorithms that spend different evaluations per iteration.
    #[arg(long)]
    pub evals: Option<u64>,
    /// Number of independent runs R.
    #[arg(long, default_value_t = 30)]
    pub runs: usize,
    /// Master seed; run r uses a seed derived from (seed, r).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Parameter overrides as a JSON object of the algorithm's fields, e.g.
    /// '{"greedy":true,"leaders":"CurrentTop3"}'.
    #[arg(long)]
    pub params: Option<String>,
    /// Worker threads (runs are spread over them; results do not depend on it).
    #[arg(long, short = 'j', visible_alias = "jobs")]
    pub threads: Option<usize>,
    /// Write the JSON report here (atomically; checked for writing before the runs start).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Largest dimension at which Schwefel 2.22's product stays finite on its domain
/// (10^308 < f64::MAX < 10^309).
const SCHWEFEL222_MAX_DIM: usize = 308;

/// Runs `auvlab optimize`.
pub fn run(args: OptimizeArgs) -> anyhow::Result<()> {
    fn input(e: impl std::fmt::Display) -> anyhow::Error {
        crate::InputError::from_display(e)
    }
    crate::guard::threads(args.threads)?;
    let algorithm = Algorithm::parse(&args.algorithm).map_err(input)?;
    let problem = Benchmark::by_name(&args.function, args.dim).map_err(input)?;
    let params = match &args.params {
        None => None,
        Some(s) => Some(
            serde_json::from_str::<serde_json::Value>(s)
                .map_err(|e| input(format!("--params: not valid JSON: {e}")))?,
        ),
    };
    let params = algorithm.configure(params.as_ref()).map_err(input)?;
    let base = problem
        .name()
        .trim_start_matches("shifted-")
        .trim_start_matches("rotated-");
    if base == "schwefel222" && args.dim > SCHWEFEL222_MAX_DIM {
        return Err(input(format!(
            "--dim: {} is above {SCHWEFEL222_MAX_DIM} for schwefel222, whose product term \
             prod |x_i| over [-10, 10]^D overflows a 64-bit float (1.8e308) there",
            args.dim
        )));
    }
    if args.pop == 0 || args.runs == 0 {
        return Err(input(format!(
            "--pop and --runs must be at least 1 (got --pop {}, --runs {})",
            args.pop, args.runs
        )));
    }
    // Every algorithm keeps at least the population's positions and one more copy of them.
    crate::guard::room_in_memory(
        &format!("a population of {} in {} dimensions", args.pop, args.dim),
        2.0 * 8.0 * args.pop as f64 * args.dim as f64,
        "--pop",
    )?;
    // The report keeps every run's best position and best-so-far history.
    let iterations = match args.evals {
        Some(e) => e as f64 / args.pop as f64,
        None => args.iters as f64,
    };
    crate::guard::room_in_memory(
        &format!(
            "the report of {} runs (each {} positions and {iterations:.0} history values)",
            args.runs, args.dim
        ),
        8.0 * args.runs as f64 * (args.dim as f64 + iterations + 1.0),
        "--runs",
    )?;
    let _lock = args
        .out
        .as_deref()
        .map(crate::guard::out_file)
        .transpose()?;
    let budget = match args.evals {
        Some(e) => Budget::Evaluations(e),
        None => Budget::Iterations(args.iters),
    };
    let config = StudyConfig {
        pop: args.pop,
        budget,
        runs: args.runs,
        seed: args.seed,
        threads: args.threads,
        evaluation: Evaluation::Sequential,
    };
    let report =
        run_study(&problem, problem.name(), algorithm.name(), params, &config).map_err(input)?;
    let finite = |r: &metaheuristics::study::RunRecord| {
        r.best_cost.is_finite()
            && r.history.iter().all(|c| c.is_finite())
            && r.best_position.iter().all(|x| x.is_finite())
    };
    if let Some(r) = report.runs.iter().find(|r| !finite(r)) {
        anyhow::bail!(
            "run {} (seed {}) met a non-finite cost (best {}): {} is not representable in \
             64-bit floats at D = {}; nothing was written",
            r.run,
            r.seed,
            r.best_cost,
            report.function,
            report.dim
        );
    }
    let s = &report.summary;
    let evals = report.runs.first().map_or(0, |r| r.evaluations);
    say!(
        "{} on {} (D = {}, N = {}, {} evaluations/run, {} runs, seed {})",
        report.algorithm,
        report.function,
        report.dim,
        args.pop,
        evals,
        args.runs,
        args.seed
    );
    say!("  mean   {:.6e}", s.mean);
    say!("  median {:.6e}", s.median);
    say!("  std    {:.6e}", s.std);
    say!("  best   {:.6e}", s.best);
    say!("  worst  {:.6e}", s.worst);
    say!("  wall   {:.3} ms/run", 1e3 * s.mean_wall_s);
    if let Some(path) = &args.out {
        let mut value = serde_json::to_value(&report)?;
        if let Some(obj) = value.as_object_mut() {
            obj.insert("provenance".into(), crate::guard::provenance());
        }
        let json = serde_json::to_vec_pretty(&value)?;
        crate::simulate::write_atomically(path, &json)
            .with_context(|| format!("cannot write {}", path.display()))?;
        say!("  report {}", path.display());
    }
    Ok(())
}
