//! `auvlab study NAME` and `auvlab merge`: the paper's Section 4 as resumable, shardable
//! studies (`experiments::study`). This module only turns flags into a study, draws the
//! progress bar and prints where the results went.

use crate::InputError;
use crate::track::LoopArgs;
use anyhow::Context;
use disturbances::Preset;
use experiments::study::output::check_writable;
use experiments::study::sensitivity::{Retune, RobustnessStudy, SensitivityStudy, Sweeps};
use experiments::study::table2::{PAPER_CONTROLLERS, PAPER_SAMPLES, Table2Study};
use experiments::study::tracking::TrackingStudy;
use experiments::study::tuning::{
    ConvergenceStudy, PAPER_BEST_POPULATION, PopulationChoice, PopulationStudy, STUDY_ALGORITHMS,
    STUDY_POPULATIONS, TuningBase,
};
use experiments::study::variance::VarianceStudy;
use experiments::study::{
    AnyStudy, Executor, Outcome, Progress, Provenance, STUDY_NAMES, Shard, Study, manifest_of,
    merge,
};
use indicatif::{ProgressBar, ProgressStyle};
use metaheuristics::study::Algorithm;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Quick budgets: the same code with real, smaller budgets.
const QUICK_RUNS: usize = 3;
const QUICK_ITERS: usize = 20;

/// Arguments of `auvlab study`.
#[derive(Debug, clap::Args)]
pub struct StudyArgs {
    /// The study: population (Fig. 3), convergence (Table 1, Fig. 4), tracking (Figs. 5-8),
    /// table2 (Table 2, Fig. 9, paper eq. (64)), sensitivity (one protocol choice at a time),
    /// robustness (current, wave and model-error sweeps), tuning-variance (the shipped
    /// defaults' tuning repeated with K optimiser seeds).
    #[arg(value_name = "NAME")]
    pub name: String,
    /// Real, smaller budgets (population/convergence: 3 runs of 20 iterations; table2: 8
    /// samples; sensitivity: 2 samples; robustness: 3 points a sweep, a 2 x 2 grid, 2 samples;
    /// tuning-variance: 3 seeds, N = 10, T = 10); explicit flags still override.
    #[arg(long)]
    pub quick: bool,
    /// Worker threads (results do not depend on it). Default: SLURM_CPUS_PER_TASK when set,
    /// else every core.
    #[arg(long, short = 'j', value_name = "N", visible_alias = "threads")]
    pub jobs: Option<usize>,
    /// Master seed S: every run's seeds derive only from S and the run's index. Default 1
    /// (tuning-variance: 0, whose first tuning seed reproduces the shipped defaults).
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Run only the indices ≡ I (mod K) (with --shards K); join the folders with `auvlab merge`.
    /// Default: from Slurm's array variables when they are set (I = SLURM_ARRAY_TASK_ID with
    /// --shards K; without it I = ID − SLURM_ARRAY_TASK_MIN and K = SLURM_ARRAY_TASK_COUNT
    /// or MAX − MIN + 1), else the whole study.
    #[arg(long, value_name = "I")]
    pub shard: Option<usize>,
    /// Number of shards K.
    #[arg(long, value_name = "K")]
    pub shards: Option<usize>,
    /// Replace an output folder that holds another configuration.
    #[arg(long)]
    pub force: bool,
    /// Output folder (manifest.json, runs.csv, summary.json, the tables, runs/).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// population/convergence: algorithms, comma-separated (default: igwo, sma, ga, pso,
    /// goa and the null controls gwo, random).
    #[arg(long, value_name = "A,B,…", value_delimiter = ',')]
    pub algorithms: Option<Vec<String>>,
    /// population: the populations (default 20,25,30). convergence: the candidates to choose
    /// the best from (a list), or forced per algorithm: `paper` (IGWO 25, SMA 25, GA 20,
    /// PSO 30, GOA 25; the null controls 25) or `igwo=25,ga=20,…`.
    #[arg(long, value_name = "LIST")]
    pub populations: Option<String>,
    /// population/convergence: runs per algorithm and population (default 30).
    #[arg(long, value_name = "R")]
    pub runs: Option<usize>,
    /// population/convergence: iterations per run (default 370).
    #[arg(long, value_name = "T")]
    pub iters: Option<usize>,
    /// convergence: a population study folder whose runs are reused instead of simulated.
    #[arg(long, value_name = "DIR")]
    pub from: Option<PathBuf>,
    /// tracking/table2/sensitivity/robustness: controllers, comma-separated (default: ans,
    /// anfsga, qpso-mpc, anfsmc).
    #[arg(long, value_name = "A,B,…", value_delimiter = ',')]
    pub controllers: Option<Vec<String>>,
    /// table2, sensitivity: samples (default 30; quick 8 and 2; the paper's Table 2 is the
    /// first 8). robustness: samples a point (default 8; quick 2).
    #[arg(long, value_name = "N")]
    pub samples: Option<usize>,
    /// tracking: trajectories, comma-separated (default: paper, straight, spiral).
    #[arg(long, value_name = "A,B,…", value_delimiter = ',')]
    pub trajectories: Option<Vec<String>>,
    /// sensitivity: re-tune ANS (IGWO) and ANFSGA (GA) for every setting with the shipped
    /// defaults' budget (N = 25, T = 370, case seeds 101-104; quick: N = 10, T = 10, seed 101),
    /// instead of evaluating the shipped defaults off-design.
    #[arg(long)]
    pub retune: bool,
    /// robustness: mean current speeds to sweep (m/s, increasing; default 0,0.15,0.3,0.45,0.6,0.9).
    #[arg(
        long,
        value_name = "LIST",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub sweep_current: Option<Vec<f64>>,
    /// robustness: significant wave heights to sweep (m, increasing; default 0,0.25,0.5,1,1.5,2).
    #[arg(
        long,
        value_name = "LIST",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub sweep_hs: Option<Vec<f64>>,
    /// robustness: parametric model errors to sweep (± %, increasing; default 0,10,20,30,40).
    #[arg(
        long,
        value_name = "LIST",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub sweep_model_error: Option<Vec<f64>>,
    /// robustness: the grid's current speeds (default 0,0.3,0.6,0.9).
    #[arg(
        long,
        value_name = "LIST",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub grid_current: Option<Vec<f64>>,
    /// robustness: the grid's model errors (default 0,20,40).
    #[arg(
        long,
        value_name = "LIST",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub grid_model_error: Option<Vec<f64>>,
    /// tuning-variance: optimiser seeds per controller (default 10; quick 3).
    #[arg(long, value_name = "K")]
    pub tuning_seeds: Option<usize>,
    /// tuning-variance: population of every tuning run (default 25; quick 10).
    #[arg(long, value_name = "N")]
    pub pop: Option<usize>,
    /// The disturbances of every case (none, calm, paper, rough); sensitivity varies them
    /// around this one, robustness sweeps this preset's values.
    #[arg(long, value_name = "PRESET", default_value_t = Preset::Paper)]
    pub disturbances: Preset,
    /// Vehicle, step, protocol (prefilter, start, Mp, control period), duration, force
    /// limits and sampling of every case: the studies run the paper's case 1 (tracking: each
    /// trajectory) with these settings; sensitivity varies one at a time around them.
    #[command(flatten)]
    pub case: LoopArgs,
    /// No progress bar.
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

/// Arguments of `auvlab merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// The merged folder.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// The shard folders (every shard of one study).
    #[arg(value_name = "SHARD_DIR", required = true)]
    pub shards: Vec<PathBuf>,
}

/// The program, its version and git revision, and the command line.
pub(crate) fn provenance() -> Provenance {
    Provenance {
        program: format!("auvlab {}", env!("CARGO_PKG_VERSION")),
        git_revision: option_env!("AUVLAB_GIT_REVISION")
            .filter(|s| !s.is_empty())
            .map(String::from),
        command: crate::tune::command_line(),
    }
}

fn input(e: impl std::fmt::Display) -> anyhow::Error {
    InputError::from_display(e)
}

/// Refuses a flag that the study does not use (never silently ignored).
fn refuse(study: &str, flags: &[(&str, bool)]) -> anyhow::Result<()> {
    for (flag, given) in flags {
        if *given {
            return Err(input(format!("{flag} does not apply to the {study} study")));
        }
    }
    Ok(())
}

fn parse_algorithms(a: &Option<Vec<String>>) -> anyhow::Result<Vec<Algorithm>> {
    match a {
        None => Ok(STUDY_ALGORITHMS.to_vec()),
        Some(v) => v
            .iter()
            .map(|s| Algorithm::parse(s.trim()).map_err(|e| input(format!("--algorithms: {e}"))))
            .collect(),
    }
}

fn parse_list(flag: &str, s: &str) -> anyhow::Result<Vec<usize>> {
    s.split(',')
        .map(|x| {
            x.trim().parse::<usize>().map_err(|_| {
                input(format!(
                    "{flag}: {x:?} is not a whole number (expected a list like 20,25,30)"
                ))
            })
        })
        .collect()
}

fn tuning_base(args: &StudyArgs) -> anyhow::Result<TuningBase> {
    let mut base = TuningBase::paper(args.seed.unwrap_or(1));
    base.case = args.case.spec(
        "paper",
        (args.disturbances != Preset::None).then_some(args.disturbances),
    )?;
    if args.quick {
        base.replicates = QUICK_RUNS;
        base.iterations = QUICK_ITERS;
    }
    if let Some(r) = args.runs {
        base.replicates = r;
    }
    if let Some(t) = args.iters {
        base.iterations = t;
    }
    Ok(base)
}

fn choice(args: &StudyArgs, algorithms: &[Algorithm]) -> anyhow::Result<PopulationChoice> {
    let Some(s) = args.populations.as_deref() else {
        return Ok(PopulationChoice::BestOf(STUDY_POPULATIONS.to_vec()));
    };
    if s.trim() == "paper" {
        return Ok(PopulationChoice::Forced(
            algorithms
                .iter()
                .map(|a| {
                    PAPER_BEST_POPULATION
                        .iter()
                        .find(|(x, _)| x == a)
                        .map_or(25, |(_, p)| *p)
                })
                .collect(),
        ));
    }
    if !s.contains('=') {
        return Ok(PopulationChoice::BestOf(parse_list("--populations", s)?));
    }
    let mut map = BTreeMap::new();
    for part in s.split(',') {
        let (a, p) = part.split_once('=').ok_or_else(|| {
            input(format!(
                "--populations: {part:?} is not ALGORITHM=N (e.g. igwo=25,ga=20)"
            ))
        })?;
        let a = Algorithm::parse(a.trim()).map_err(|e| input(format!("--populations: {e}")))?;
        let p = parse_list("--populations", p)?[0];
        map.insert(a.name(), p);
    }
    let pops = algorithms
        .iter()
        .map(|a| {
            map.remove(a.name())
                .ok_or_else(|| input(format!("--populations: no population for {}", a.name())))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    if let Some(extra) = map.keys().next() {
        return Err(input(format!(
            "--populations: {extra} is not among the study's algorithms"
        )));
    }
    Ok(PopulationChoice::Forced(pops))
}

/// A Slurm variable as a number (unset: None; set but not a number: an error naming it).
fn slurm_var(name: &str) -> anyhow::Result<Option<usize>> {
    match std::env::var(name) {
        Err(_) => Ok(None),
        Ok(v) => v.trim().parse().map(Some).map_err(|_| {
            input(format!(
                "{name}={v:?} is not a whole number (set by Slurm for array jobs)"
            ))
        }),
    }
}

/// The shard: the flags, else Slurm's array variables, else the whole study.
fn shard_of(args: &StudyArgs) -> anyhow::Result<Shard> {
    match (args.shard, args.shards) {
        (Some(i), Some(k)) => return Shard::new(i, k).map_err(input),
        (Some(_), None) => return Err(input("--shard needs --shards K")),
        (None, Some(_)) | (None, None) => {}
    }
    let Some(id) = slurm_var("SLURM_ARRAY_TASK_ID")? else {
        return match args.shards {
            Some(_) => Err(input(
                "--shards needs --shard I (or Slurm's SLURM_ARRAY_TASK_ID in an array job)",
            )),
            None => Ok(Shard::ALL),
        };
    };
    // With --shards K the task id is the shard (the script's array is 0..K-1, and a single
    // index resubmitted with `sbatch --array=7` is still shard 7); without it the array's
    // own range numbers the shards from its first task.
    if let Some(k) = args.shards {
        return Shard::new(id, k).map_err(|e| {
            input(format!(
                "SLURM_ARRAY_TASK_ID = {id} with --shards {k}: {e} (submit the array as \
                 --array=0-{})",
                k.saturating_sub(1)
            ))
        });
    }
    let min = slurm_var("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
    let count = match (
        args.shards,
        slurm_var("SLURM_ARRAY_TASK_COUNT")?,
        slurm_var("SLURM_ARRAY_TASK_MAX")?,
    ) {
        (Some(k), _, _) => k,
        (None, Some(k), _) => k,
        (None, None, Some(max)) if max >= min => max - min + 1,
        _ => {
            return Err(input(
                "SLURM_ARRAY_TASK_ID is set but neither --shards nor SLURM_ARRAY_TASK_COUNT or \
                 SLURM_ARRAY_TASK_MIN/MAX say how many shards there are",
            ));
        }
    };
    let index = id.checked_sub(min).ok_or_else(|| {
        input(format!(
            "SLURM_ARRAY_TASK_ID = {id} is below SLURM_ARRAY_TASK_MIN = {min}"
        ))
    })?;
    Shard::new(index, count).map_err(input)
}

/// The study the flags describe, checked.
fn build(args: &StudyArgs) -> anyhow::Result<AnyStudy> {
    let preset = (args.disturbances != Preset::None).then_some(args.disturbances);
    let base = args.case.spec("paper", preset)?;
    let optimiser_flags = [
        ("--algorithms", args.algorithms.is_some()),
        ("--populations", args.populations.is_some()),
        ("--runs", args.runs.is_some()),
        ("--iters", args.iters.is_some()),
    ];
    let loop_flags = [
        ("--controllers", args.controllers.is_some()),
        ("--samples", args.samples.is_some()),
        ("--trajectories", args.trajectories.is_some()),
    ];
    let from = args.from.is_some();
    if args.name != "sensitivity" {
        refuse(&args.name, &[("--retune", args.retune)])?;
    }
    if args.name != "robustness" {
        refuse(
            &args.name,
            &[
                ("--sweep-current", args.sweep_current.is_some()),
                ("--sweep-hs", args.sweep_hs.is_some()),
                ("--sweep-model-error", args.sweep_model_error.is_some()),
                ("--grid-current", args.grid_current.is_some()),
                ("--grid-model-error", args.grid_model_error.is_some()),
            ],
        )?;
    }
    if args.name != "tuning-variance" {
        refuse(
            &args.name,
            &[
                ("--tuning-seeds", args.tuning_seeds.is_some()),
                ("--pop", args.pop.is_some()),
            ],
        )?;
    }
    Ok(match args.name.as_str() {
        "population" => {
            refuse("population", &loop_flags)?;
            refuse("population", &[("--from", from)])?;
            let pops = match &args.populations {
                None => STUDY_POPULATIONS.to_vec(),
                Some(s) => parse_list("--populations", s)?,
            };
            AnyStudy::Population(
                PopulationStudy::new(
                    tuning_base(args)?,
                    parse_algorithms(&args.algorithms)?,
                    pops,
                )
                .map_err(input)?,
            )
        }
        "convergence" => {
            refuse("convergence", &loop_flags)?;
            let algorithms = parse_algorithms(&args.algorithms)?;
            let choice = choice(args, &algorithms)?;
            AnyStudy::Convergence(
                ConvergenceStudy::new(tuning_base(args)?, algorithms, choice).map_err(input)?,
            )
        }
        "tracking" => {
            refuse("tracking", &optimiser_flags)?;
            refuse(
                "tracking",
                &[("--samples", args.samples.is_some()), ("--from", from)],
            )?;
            AnyStudy::Tracking(
                TrackingStudy::new(
                    args.controllers
                        .clone()
                        .unwrap_or_else(|| PAPER_CONTROLLERS.map(String::from).to_vec()),
                    args.trajectories.clone().unwrap_or_else(|| {
                        experiments::reference::TRAJECTORY_NAMES
                            .map(String::from)
                            .to_vec()
                    }),
                    base.clone(),
                    args.seed.unwrap_or(1),
                )
                .map_err(input)?,
            )
        }
        "table2" => {
            refuse("table2", &optimiser_flags)?;
            refuse(
                "table2",
                &[
                    ("--trajectories", args.trajectories.is_some()),
                    ("--from", from),
                ],
            )?;
            let samples = args
                .samples
                .unwrap_or(if args.quick { PAPER_SAMPLES } else { 30 });
            let n_controllers = args
                .controllers
                .as_ref()
                .map_or(PAPER_CONTROLLERS.len(), Vec::len);
            if samples == 0 || (samples < 2 && n_controllers > 1) {
                return Err(input(format!(
                    "--samples must be at least {} (got {samples}): the paired statistics of \
                     several controllers need two samples",
                    if n_controllers > 1 { 2 } else { 1 }
                )));
            }
            AnyStudy::Table2(
                Table2Study::new(
                    args.controllers
                        .clone()
                        .unwrap_or_else(|| PAPER_CONTROLLERS.map(String::from).to_vec()),
                    BTreeMap::new(),
                    base.clone(),
                    Table2Study::consecutive_seeds(args.seed.unwrap_or(1), samples)
                        .map_err(input)?,
                )
                .map_err(input)?,
            )
        }
        "sensitivity" | "robustness" => {
            refuse(&args.name, &optimiser_flags)?;
            refuse(
                &args.name,
                &[
                    ("--trajectories", args.trajectories.is_some()),
                    ("--from", from),
                ],
            )?;
            let controllers = args
                .controllers
                .clone()
                .unwrap_or_else(|| PAPER_CONTROLLERS.map(String::from).to_vec());
            let seed = args.seed.unwrap_or(1);
            if args.name == "sensitivity" {
                let retune = args.retune.then(|| {
                    let mut r = Retune::shipped();
                    if args.quick {
                        r.population = 10;
                        r.iterations = 10;
                        r.case_seeds = vec![101];
                    }
                    r
                });
                let samples = args.samples.unwrap_or(if args.quick { 2 } else { 30 });
                AnyStudy::Sensitivity(
                    SensitivityStudy::new(base.clone(), controllers, seed, samples, retune)
                        .map_err(input)?,
                )
            } else {
                refuse("robustness", &[("--retune", args.retune)])?;
                let samples = args.samples.unwrap_or(if args.quick { 2 } else { 8 });
                let mut sweeps = if args.quick {
                    Sweeps::quick()
                } else {
                    Sweeps::full()
                };
                for (v, slot) in [
                    (&args.sweep_current, &mut sweeps.current),
                    (&args.sweep_hs, &mut sweeps.hs),
                    (&args.sweep_model_error, &mut sweeps.model_error),
                    (&args.grid_current, &mut sweeps.grid_current),
                    (&args.grid_model_error, &mut sweeps.grid_model_error),
                ] {
                    if let Some(v) = v {
                        *slot = v.clone();
                    }
                }
                AnyStudy::Robustness(
                    RobustnessStudy::new(base.clone(), controllers, seed, samples, &sweeps)
                        .map_err(input)?,
                )
            }
        }
        "tuning-variance" => {
            refuse("tuning-variance", &loop_flags)?;
            refuse(
                "tuning-variance",
                &[
                    ("--algorithms", args.algorithms.is_some()),
                    ("--populations", args.populations.is_some()),
                    ("--runs", args.runs.is_some()),
                    ("--from", from),
                ],
            )?;
            let mut v = VarianceStudy::shipped(
                args.seed.unwrap_or(0),
                args.tuning_seeds.unwrap_or(if args.quick { 3 } else { 10 }),
            );
            v.case = base.clone();
            if args.quick {
                v.population = 10;
                v.iterations = 10;
            }
            if let Some(p) = args.pop {
                v.population = p;
            }
            if let Some(t) = args.iters {
                v.iterations = t;
            }
            v.validate().map_err(input)?;
            AnyStudy::Variance(v)
        }
        other => {
            return Err(input(format!(
                "unknown study {other:?} (allowed: {})",
                STUDY_NAMES.join(", ")
            )));
        }
    })
}

/// Runs `auvlab study`.
pub fn run(args: StudyArgs) -> anyhow::Result<()> {
    let shard = shard_of(&args)?;
    let study = build(&args)?;
    // (The executor takes the folder's lock itself.)
    check_writable(&args.out).map_err(|e| input(format!("--out: {e}")))?;
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(n) = args
            .jobs
            .map_or_else(|| slurm_var("SLURM_CPUS_PER_TASK"), |j| Ok(Some(j)))?
        {
            if n == 0 {
                return Err(input("--jobs must be at least 1 (got 0)"));
            }
            b = b.num_threads(n);
        }
        b.build().context("cannot start the worker threads")?
    };
    let sources: Vec<PathBuf> = args.from.iter().cloned().collect();
    let outcome = pool.install(|| match &study {
        AnyStudy::Population(s) => execute(s, &args, shard, &sources),
        AnyStudy::Convergence(s) => execute(s, &args, shard, &sources),
        AnyStudy::Tracking(s) => execute(s, &args, shard, &sources),
        AnyStudy::Table2(s) => execute(s, &args, shard, &sources),
        AnyStudy::Variance(s) => execute(s, &args, shard, &sources),
        AnyStudy::Sensitivity(s) => execute(s, &args, shard, &sources),
        AnyStudy::Robustness(s) => execute(s, &args, shard, &sources),
    })?;
    report(&args.name, &args.out, &outcome);
    if let (AnyStudy::Convergence(_), Some(f)) = (&study, &args.from)
        && outcome.ran > 0
    {
        say!(
            "  note: {} runs were not in {} and were simulated",
            outcome.ran,
            f.display()
        );
    }
    Ok(())
}

/// Checks the study's flags (the study is built, nothing runs) for `auvlab slurm-script`.
pub(crate) fn check(args: &StudyArgs) -> anyhow::Result<()> {
    build(args).map(|_| ())
}

fn execute<S: Study>(
    study: &S,
    args: &StudyArgs,
    shard: Shard,
    sources: &[PathBuf],
) -> anyhow::Result<Outcome> {
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(0)
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} runs, {per_sec}, {msg} (eta {eta})",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    let observe = |p: Progress| {
        bar.set_length(p.todo as u64);
        bar.set_position(p.done as u64);
        if p.done == 0 {
            bar.set_message(format!("{} reused", p.resumed));
            bar.reset_eta();
        }
    };
    let r = Executor::new(study, &args.out, provenance())
        .shard(shard)
        .force(args.force)
        .sources(sources.to_vec())
        .progress(&observe)
        .run()
        .map_err(input);
    bar.finish_and_clear();
    r
}

fn report(name: &str, out: &std::path::Path, o: &Outcome) {
    say!(
        "{name}: {} runs simulated, {} reused, {} in this folder, {:.1} s",
        o.ran,
        o.reused,
        o.shard_runs,
        o.wall_s
    );
    if !o.complete {
        say!("  a shard: join the shard folders with `auvlab merge --out DIR SHARD_DIR…`");
    }
    let names: Vec<String> = o.files.iter().map(|p| p.display().to_string()).collect();
    let shown = if names.len() > 12 {
        format!("{} and {} more", names[..12].join(", "), names.len() - 12)
    } else {
        names.join(", ")
    };
    say!("  wrote {}/{{{shown}}}", out.display());
}

/// Runs `auvlab merge`.
pub fn run_merge(args: MergeArgs) -> anyhow::Result<()> {
    let (name, config) = manifest_of(&args.shards[0]).map_err(input)?;
    check_writable(&args.out).map_err(|e| input(format!("--out: {e}")))?;
    let study = AnyStudy::from_config(&name, &config).map_err(input)?;
    let p = provenance();
    let o = match &study {
        AnyStudy::Population(s) => merge(s, &args.shards, &args.out, p),
        AnyStudy::Convergence(s) => merge(s, &args.shards, &args.out, p),
        AnyStudy::Tracking(s) => merge(s, &args.shards, &args.out, p),
        AnyStudy::Table2(s) => merge(s, &args.shards, &args.out, p),
        AnyStudy::Variance(s) => merge(s, &args.shards, &args.out, p),
        AnyStudy::Sensitivity(s) => merge(s, &args.shards, &args.out, p),
        AnyStudy::Robustness(s) => merge(s, &args.shards, &args.out, p),
    }
    .map_err(input)?;
    report(&name, &args.out, &o);
    Ok(())
}

/// Arguments of `auvlab slurm-script`.
#[derive(Debug, clap::Args)]
pub struct SlurmArgs {
    /// The study and its options, as for `auvlab study`; --shards K is required and --out
    /// is the folder that will hold `shard-I/` and the merged `merged/`.
    #[command(flatten)]
    pub study: StudyArgs,
    /// Slurm partition (sbatch --partition); default: the cluster's.
    #[arg(long, value_name = "P")]
    pub partition: Option<String>,
    /// Time limit of each shard job (sbatch --time).
    #[arg(long, value_name = "T", default_value = "04:00:00")]
    pub time: String,
    /// CPUs per shard (sbatch --cpus-per-task; the study reads SLURM_CPUS_PER_TASK).
    #[arg(long, value_name = "C", default_value_t = 2)]
    pub cpus: usize,
    /// The auvlab binary the jobs run (a path on the cluster).
    #[arg(long, value_name = "PATH", default_value = "auvlab")]
    pub binary: String,
}

/// POSIX shell quoting.
fn sh(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=,:+@%".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

/// The study's own flags as typed, without those the script sets (--out, --shard(s), --jobs)
/// and the Slurm ones.
fn study_flags(argv: &[String]) -> Vec<String> {
    const DROP_WITH_VALUE: [&str; 9] = [
        "--out",
        "--shard",
        "--shards",
        "--jobs",
        "-j",
        "--partition",
        "--time",
        "--cpus",
        "--binary",
    ];
    let mut out = Vec::new();
    let mut it = argv.iter();
    while let Some(a) = it.next() {
        let flag = a.split('=').next().unwrap_or(a);
        if DROP_WITH_VALUE.contains(&flag) {
            if !a.contains('=') {
                it.next();
            }
            continue;
        }
        out.push(a.clone());
    }
    out
}

/// Runs `auvlab slurm-script`: prints a driver script that submits an array job of K
/// shards and a merge job that runs after all of them succeeded.
pub fn run_slurm(args: SlurmArgs) -> anyhow::Result<()> {
    let k = args
        .study
        .shards
        .ok_or_else(|| input("--shards K is required (the number of array tasks)"))?;
    if k == 0 {
        return Err(input("--shards must be at least 1"));
    }
    if args.study.shard.is_some() {
        return Err(input(
            "--shard is set by Slurm for each array task; leave it out",
        ));
    }
    if args.cpus == 0 {
        return Err(input("--cpus must be at least 1"));
    }
    check(&args.study)?;
    let argv: Vec<String> = std::env::args().collect();
    let pos = argv
        .iter()
        .position(|a| a == "slurm-script")
        .map_or(1, |p| p + 1);
    let flags: Vec<String> = study_flags(&argv[pos..]).iter().map(|f| sh(f)).collect();
    let out = args.study.out.display().to_string();
    let bin = sh(&args.binary);
    let name = &args.study.name;
    let partition = args
        .partition
        .as_deref()
        .map_or(String::new(), |p| format!(" --partition={}", sh(p)));
    say!(
        r#"#!/usr/bin/env bash
# Generated by: {command}
# {program}, git {rev}
# Submits {name} as a Slurm array of {k} shards, then a merge job that runs when all succeeded:
#   bash THIS_SCRIPT
# Shard I writes OUT/shard-I (auvlab takes I and K from SLURM_ARRAY_TASK_ID/COUNT and its
# threads from SLURM_CPUS_PER_TASK); the merge writes OUT/merged. A failed shard can be rerun
# alone with the same command: it resumes. See docs/cluster.md.
set -euo pipefail
OUT={out_q}
mkdir -p "$OUT"
array=$(sbatch --parsable --job-name=auvlab-{name}{partition} --array=0-{last} \
  --cpus-per-task={cpus} --time={time} --output="$OUT/slurm-%A_%a.out" \
  --wrap="{bin} study {flags} --shards {k} --out $OUT/shard-\$SLURM_ARRAY_TASK_ID")
array=${{array%%;*}}
merge=$(sbatch --parsable --job-name=auvlab-{name}-merge{partition} --dependency=afterok:$array \
  --cpus-per-task=1 --time=00:30:00 --output="$OUT/slurm-merge-%j.out" \
  --wrap="{bin} merge --out $OUT/merged $(for i in $(seq 0 {last}); do printf '%s ' "$OUT/shard-$i"; done)")
echo "submitted array job $array ({k} shards) and merge job ${{merge%%;*}}"
"#,
        command = crate::tune::command_line(),
        program = format!("auvlab {}", env!("CARGO_PKG_VERSION")),
        rev = option_env!("AUVLAB_GIT_REVISION")
            .filter(|s| !s.is_empty())
            .unwrap_or("unknown"),
        out_q = sh(&out),
        last = k - 1,
        cpus = args.cpus,
        time = sh(&args.time),
        flags = flags.join(" "),
    );
    Ok(())
}
