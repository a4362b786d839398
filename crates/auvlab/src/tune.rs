//! `auvlab tune`: tunes a controller's parameter vector by a metaheuristic on the closed-loop
//! cost of paper eq. (58) (`experiments::tuning`), with an indicatif progress bar, resumable
//! checkpoints, and an output file that `auvlab track --params` reads.
//!
//! The output is checked for writing and locked (`.FILE.toml.lock` beside it: a second
//! `tune` into the same file is refused) before the optimisation starts.
//!
//! The output TOML holds the metadata keys `controller`, `command` (the exact command line)
//! and `cost` (the closed-loop cost of the written parameters, re-evaluated through the same
//! path as `auvlab track`, so `track --params FILE` with the same trajectory, disturbances,
//! seed and loop flags (vehicle, step, duration, limits, sampling, protocol) reports exactly
//! this number), every parameter by name, and the tables `provenance` (program, version,
//! git revision, command line), `settings` (those flags' values), `tuning` and `history`
//! (best-so-far cost per iteration).

use crate::InputError;
use crate::simulate::write_atomically;
use crate::track::{DEFAULT_VEHICLE, LoopArgs, build_case};
use anyhow::Context;
use disturbances::Preset;
use experiments::controllers::TUNABLE_CONTROLLERS;
use experiments::{TuneSettings, tune};
use indicatif::{ProgressBar, ProgressStyle};
use metaheuristics::Evaluation;
use metaheuristics::study::Algorithm;
use std::path::{Path, PathBuf};

/// Arguments of `auvlab tune`.
#[derive(Debug, clap::Args)]
pub struct TuneArgs {
    /// Controller to tune: ans (ANS; with igwo this is ANSIGWO), anfsga (with ga: ANFSGA),
    /// anfsmc (the "fair tuning" option; the paper leaves it hand-set).
    #[arg(long, value_name = "NAME")]
    pub controller: String,
    /// Optimiser: igwo (HGWO-SA reconstruction), igwo-dlh, gwo, sma, ga, pso, goa, qpso.
    #[arg(long, value_name = "NAME")]
    pub algorithm: String,
    /// Population N.
    #[arg(long, value_name = "N", default_value_t = 25)]
    pub pop: usize,
    /// Iterations T (the paper: 370).
    #[arg(long, value_name = "T", default_value_t = 370)]
    pub iters: usize,
    /// Seed of the optimiser and of the case (disturbance realisation; a stochastic
    /// controller's stream), unless --case-seed is given.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// Seed of the case only (disturbances), when it differs from the optimiser's.
    #[arg(long, value_name = "N", conflicts_with = "case_seeds")]
    pub case_seed: Option<u64>,
    /// Tune on several cases that differ only in their seed (a range FIRST..=LAST or a
    /// comma-separated list): the cost is the mean of paper eq. (58) over them, so the optimiser
    /// cannot fit one disturbance realisation. `cost` is then that mean and `[tuning]` lists
    /// each seed's cost, which `track --params --seed N` reproduces.
    #[arg(long, value_name = "A..=B")]
    pub case_seeds: Option<String>,
    /// Reference trajectory: paper (paper eqs. (59)–(61)), straight, spiral.
    #[arg(long, value_name = "NAME", default_value = "paper")]
    pub trajectory: String,
    /// Disturbance preset (none, calm, paper, rough). Without it no disturbance acts.
    #[arg(long, value_name = "PRESET")]
    pub disturbances: Option<Preset>,
    /// Output parameter file (TOML).
    #[arg(long, value_name = "FILE.toml")]
    pub out: PathBuf,
    /// Optimiser parameter overrides, a JSON object of its fields (as `auvlab optimize`).
    #[arg(long, value_name = "JSON")]
    pub algorithm_params: Option<String>,
    /// Do not put the controller's hand-set parameters into the initial population.
    #[arg(long)]
    pub no_warm_start: bool,
    /// Worker threads for the population's closed loops (results do not depend on it).
    #[arg(long, short = 'j', value_name = "N", visible_alias = "jobs")]
    pub threads: Option<usize>,
    /// Write a resumable checkpoint (FILE.toml.checkpoint.json) every this many iterations;
    /// 0 disables. A rerun with the same arguments resumes from it.
    #[arg(long, value_name = "K", default_value_t = 10)]
    pub checkpoint_every: usize,
    /// Ignore (and overwrite) an existing checkpoint.
    #[arg(long)]
    pub fresh: bool,
    /// Vehicle, step, duration, force limits and sampling of the loop.
    #[command(flatten)]
    pub case: LoopArgs,
    /// No progress bar.
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

/// The command line as typed, shell-quoted where needed (recorded in the output file).
pub(crate) fn command_line() -> String {
    let mut parts = vec!["auvlab".to_string()];
    for a in std::env::args().skip(1) {
        let plain = !a.is_empty()
            && a.chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_./=,:+".contains(c));
        parts.push(if plain {
            a
        } else {
            format!("'{}'", a.replace('\'', r"'\''"))
        });
    }
    parts.join(" ")
}

fn checkpoint_path(out: &Path) -> PathBuf {
    let mut name = out.file_name().unwrap_or_default().to_os_string();
    name.push(".checkpoint.json");
    out.with_file_name(name)
}

/// Runs `auvlab tune`.
pub fn run(args: TuneArgs) -> anyhow::Result<()> {
    if !TUNABLE_CONTROLLERS.contains(&args.controller.as_str()) {
        return Err(InputError::from_display(format!(
            "--controller: {:?} has no tunable vector (allowed: {})",
            args.controller,
            TUNABLE_CONTROLLERS.join(", ")
        )));
    }
    let algorithm = Algorithm::parse(&args.algorithm).map_err(InputError::from_display)?;
    if args.iters == 0 {
        return Err(InputError::from_display(
            "--iters must be at least 1 (got 0)",
        ));
    }
    let algorithm_params = args
        .algorithm_params
        .as_deref()
        .map(serde_json::from_str::<serde_json::Value>)
        .transpose()
        .map_err(|e| InputError::from_display(format!("--algorithm-params: not JSON: {e}")))?;
    if args.pop == 0 {
        return Err(InputError::from_display("--pop must be at least 1 (got 0)"));
    }
    let dim = experiments::TunableSpace::of(&args.controller)
        .map_err(InputError::from_display)?
        .names
        .len();
    // The optimiser keeps the population's positions and at least one more copy.
    crate::guard::room_in_memory(
        &format!("a population of {} vectors of {dim} parameters", args.pop),
        2.0 * 8.0 * args.pop as f64 * dim as f64,
        "--pop",
    )?;
    crate::guard::room_in_memory(
        &format!("the best-so-far history of {} iterations", args.iters),
        8.0 * (args.iters as f64 + 1.0),
        "--iters",
    )?;
    // Nothing is computed before the output is known to be writable and ours alone.
    let _lock = crate::guard::out_file(&args.out)?;
    let case_seeds = match &args.case_seeds {
        Some(s) => crate::compare::parse_seeds(s)
            .map_err(|e| InputError::from_display(format!("--case-seeds: {e}")))?,
        None => vec![args.case_seed.unwrap_or(args.seed)],
    };
    let cases = case_seeds
        .iter()
        .map(|&seed| build_case(&args.trajectory, args.disturbances, seed, &args.case))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let case = &cases[0];
    let settings = TuneSettings {
        controller: args.controller.clone(),
        algorithm,
        algorithm_params: algorithm_params.clone(),
        population: args.pop,
        iterations: args.iters,
        seed: args.seed,
        evaluation: Evaluation::Parallel,
        warm_start: !args.no_warm_start,
        checkpoint_every: args.checkpoint_every,
    };
    // What a checkpoint must match to be resumed.
    let tau: Vec<f64> = case.tau_max.iter().copied().collect();
    let mut key = serde_json::json!({
        "controller": args.controller, "algorithm": algorithm.name(),
        "algorithm_params": algorithm_params, "pop": args.pop, "iters": args.iters,
        "seed": args.seed, "case_seeds": case_seeds, "trajectory": args.trajectory,
        "disturbances": case.preset_name(), "step": case.settings.step,
        "duration": case.settings.duration, "tau_max": tau,
        "vehicle": (args.case.vehicle != DEFAULT_VEHICLE).then(|| args.case.vehicle.clone()),
        "sampling": case.settings.sampling, "warm_start": settings.warm_start,
    });
    // The protocol's options enter the key only when they differ from their defaults, so
    // that a checkpoint of a default run written before these options existed still
    // resumes (its key is the same); any other value makes the key differ.
    let protocol = args.case.protocol();
    let default = experiments::Protocol::default();
    let obj = key.as_object_mut().expect("an object");
    if protocol.prefilter.to_bits() != default.prefilter.to_bits() {
        obj.insert("prefilter".into(), protocol.prefilter.into());
    }
    if protocol.start != default.start {
        obj.insert("start".into(), protocol.start.name().into());
    }
    if protocol.mp != default.mp {
        obj.insert("mp".into(), protocol.mp.name().into());
    }
    let period = case.settings.control_period();
    if experiments::closed_loop::control_ratio(Some(period), case.settings.step)? > 1 {
        obj.insert("control_period".into(), period.into());
    }
    let cp_path = checkpoint_path(&args.out);
    let resume = if args.fresh || !cp_path.exists() {
        None
    } else {
        let text = std::fs::read_to_string(&cp_path)
            .with_context(|| format!("cannot read {}", cp_path.display()))?;
        let v: serde_json::Value = serde_json::from_str(&text)
            .with_context(|| format!("{} is not a checkpoint", cp_path.display()))?;
        if v.get("key") != Some(&key) {
            return Err(InputError::from_display(format!(
                "{} belongs to a tuning run with other settings; delete it or pass --fresh",
                cp_path.display()
            )));
        }
        eprintln!("resuming from {}", cp_path.display());
        v.get("checkpoint").cloned()
    };

    crate::guard::threads(args.threads)?;
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(n) = args.threads {
            b = b.num_threads(n);
        }
        b.build().context("cannot start the worker threads")?
    };
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(args.iters as u64 + 1)
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} iterations, {msg} (eta {eta})",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    let mut progress = |r: &metaheuristics::IterationRecord| {
        bar.set_position(r.iteration as u64 + 1);
        bar.set_message(format!("best J = {:.4}", r.best_cost));
    };
    let mut cp_error: Option<anyhow::Error> = None;
    let mut save = |c: serde_json::Value| {
        let v = serde_json::json!({ "key": key, "checkpoint": c });
        if let Err(e) = serde_json::to_vec(&v)
            .map_err(anyhow::Error::from)
            .and_then(|b| write_atomically(&cp_path, &b).map_err(anyhow::Error::from))
            && cp_error.is_none()
        {
            // Said at once, not after hours of tuning.
            bar.suspend(|| {
                eprintln!(
                    "warning: the checkpoint {} could not be written ({e:#}); the run goes \
                     on but cannot resume from here",
                    cp_path.display()
                )
            });
            cp_error = Some(e);
        }
    };
    let report = pool
        .install(|| {
            tune(
                &cases,
                &settings,
                &mut progress,
                Some(&mut save as &mut dyn FnMut(serde_json::Value)),
                resume,
            )
        })
        .map_err(InputError::from_display)?;
    bar.finish_and_clear();

    let text = render(&args, case, &case_seeds, &settings, &report)?;
    write_atomically(&args.out, text.as_bytes()).with_context(|| {
        format!(
            "cannot write {}{}",
            args.out.display(),
            if cp_path.exists() {
                format!(
                    " (the last checkpoint, {}, is kept: the same command resumes from it)",
                    cp_path.display()
                )
            } else {
                String::new()
            }
        )
    })?;
    let _ = std::fs::remove_file(&cp_path);
    let o = &report.optimiser;
    say!(
        "{} tuned by {} on {} (disturbances {}, seeds {:?}): J = {:.4} (hand-set {:.4}), {} evaluations, {:.1} s",
        args.controller,
        algorithm.name(),
        args.trajectory,
        case.preset_name(),
        case_seeds,
        report.cost,
        report.hand_set_cost,
        o.evaluations,
        o.wall_s
    );
    say!("  wrote {}", args.out.display());
    Ok(())
}

/// The output file: metadata, the parameters in vector order, then the tables.
fn render(
    args: &TuneArgs,
    case: &experiments::Case,
    case_seeds: &[u64],
    settings: &TuneSettings,
    report: &experiments::TuneReport,
) -> anyhow::Result<String> {
    use toml::Value;
    let mut out = String::new();
    out.push_str(
        "# Written by `auvlab tune`; `auvlab track --params` reads it (metadata keys are\n",
    );
    out.push_str("# ignored). `cost` is eq. (58) of these parameters on the case in [settings]\n");
    out.push_str("# (the mean over [settings].seeds when several were tuned on together).\n");
    let line = |k: &str, v: Value| format!("{k} = {v}\n");
    out += &line("controller", Value::String(args.controller.clone()));
    out += &line("command", Value::String(command_line()));
    out += &line("cost", Value::Float(report.cost));
    let space = experiments::TunableSpace::of(&args.controller)?;
    for name in &space.names {
        let v = report
            .params
            .get(name)
            .cloned()
            .context("a tuned parameter is missing")?;
        out += &line(name, v);
    }
    let o = &report.optimiser;
    let m = &report.runs[0].metrics;
    let mut s = toml::Table::new();
    s.insert("trajectory".into(), Value::String(args.trajectory.clone()));
    s.insert(
        "disturbances".into(),
        Value::String(case.preset_name().into()),
    );
    s.insert("seed".into(), Value::Integer(case_seeds[0] as i64));
    if case_seeds.len() > 1 {
        s.insert(
            "seeds".into(),
            Value::Array(
                case_seeds
                    .iter()
                    .map(|&k| Value::Integer(k as i64))
                    .collect(),
            ),
        );
    }
    s.insert("step".into(), Value::Float(case.settings.step));
    s.insert("duration".into(), Value::Float(case.settings.duration));
    s.insert(
        "tau_max".into(),
        Value::Array(case.tau_max.iter().map(|&t| Value::Float(t)).collect()),
    );
    s.insert("vehicle".into(), Value::String(args.case.vehicle.clone()));
    s.insert(
        "prefilter".into(),
        Value::Float(case.reference.prefilter().tau()),
    );
    s.insert("start".into(), Value::String(args.case.start.name().into()));
    s.insert("mp".into(), Value::String(case.settings.mp.name().into()));
    s.insert(
        "control_period".into(),
        Value::Float(case.settings.control_period()),
    );
    let mut t = toml::Table::new();
    t.insert(
        "algorithm".into(),
        Value::String(settings.algorithm.name().into()),
    );
    if let Some(p) = &args.algorithm_params {
        t.insert("algorithm_params".into(), Value::String(p.clone()));
    }
    t.insert(
        "population".into(),
        Value::Integer(settings.population as i64),
    );
    t.insert("iterations".into(), Value::Integer(o.iterations as i64));
    t.insert("seed".into(), Value::Integer(settings.seed as i64));
    t.insert("evaluations".into(), Value::Integer(o.evaluations as i64));
    t.insert("warm_start".into(), Value::Boolean(settings.warm_start));
    t.insert("hand_set_cost".into(), Value::Float(report.hand_set_cost));
    t.insert("wall_s".into(), Value::Float(o.wall_s));
    if case_seeds.len() > 1 {
        t.insert(
            "per_seed_cost".into(),
            Value::Array(report.runs.iter().map(|r| Value::Float(r.cost())).collect()),
        );
    } else {
        t.insert("ise".into(), Value::Float(m.ise));
        t.insert("iae".into(), Value::Float(m.iae));
        t.insert("mp".into(), Value::Float(m.mp));
    }
    t.insert(
        "diverged".into(),
        Value::Boolean(report.runs.iter().any(|r| r.diverged)),
    );
    let mut h = toml::Table::new();
    h.insert(
        "best_cost".into(),
        Value::Array(o.history.iter().map(|&c| Value::Float(c)).collect()),
    );
    let p = crate::study::provenance();
    let mut prov = toml::Table::new();
    prov.insert("program".into(), Value::String(p.program));
    if let Some(r) = p.git_revision {
        prov.insert("git_revision".into(), Value::String(r));
    }
    prov.insert("command".into(), Value::String(p.command));
    for (name, table) in [
        ("provenance", prov),
        ("settings", s),
        ("tuning", t),
        ("history", h),
    ] {
        out.push_str(&format!("\n[{name}]\n"));
        out.push_str(&toml::to_string(&table)?);
    }
    Ok(out)
}
