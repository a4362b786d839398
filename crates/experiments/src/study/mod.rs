//! Studies: the paper's Section 4 as sets of independent runs, executed, resumed, sharded,
//! merged and summarised (`auvlab study`, `auvlab merge`).
//!
//! The split follows argmin's problem / executor / observer:
//!
//! * a [`Study`] is the problem set: a fixed list of runs `0..runs()`, each a pure function
//!   of the study's configuration and the run's index (its seeds derive only from the
//!   master seed and that index), and a function from all the runs' records to the output
//!   files;
//! * the [`Executor`] runs the runs that are not on disk yet (in parallel with rayon, every
//!   finished run written at once as `DIR/runs/NNNNNN.json`), so an interrupted study
//!   rerun with the same command resumes; with `--shard I --shards K` it runs only the
//!   indices ≡ I (mod K); [`merge`] joins shard folders;
//! * observers see progress (`auvlab` draws an indicatif bar from it) and the output set
//!   is written as a set ([`output::write_set`]).
//!
//! Because every run is a pure function of (configuration, index) and the outputs are a
//! function of the records in index order, every output file except `manifest.json`
//! (command line, shard) and `timing.csv` (wall times) is bit-identical for any number of
//! threads, any sharding and any interruption.
//!
//! The studies: [`tuning`] (population, Fig. 3; convergence, Table 1 / Fig. 4),
//! [`table2`] (Table 2, Fig. 9, paper eq. (64)) and [`tracking`] (Figs. 5–8). Protocol and choices:
//! `docs/studies.md`.

/// The run-level [`Study`] methods (`runs`, `key`, `run`, `runs_csv`) of a study whose runs
/// are those of its `grid` field, which has inherent methods of the same names; `$record`
/// is the study's record type. Used inside `impl Study for …` blocks.
macro_rules! delegate_runs_to_grid {
    ($record:ty) => {
        fn runs(&self) -> usize {
            self.grid.runs()
        }

        fn key(&self, i: usize) -> ::serde_json::Value {
            self.grid.key(i)
        }

        fn run(&self, i: usize) -> Result<$record, $crate::ExperimentError> {
            self.grid.run(i)
        }

        fn runs_csv(&self, records: &[(usize, &$record)]) -> String {
            self.grid.runs_csv(records)
        }
    };
}

pub mod output;
pub mod sensitivity;
pub mod table2;
pub mod tracking;
pub mod tuning;
pub mod variance;

use crate::ExperimentError;
use output::{
    OutputFile, OutputLock, check_writable, io_error, recover, write_atomically, write_set,
};
use rayon::prelude::*;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Version of the layout of a study folder (manifest and run files).
pub const FORMAT_VERSION: u32 = 1;

/// A set of independent runs and what is made of their results (module docs).
pub trait Study: Sync {
    /// What one run produces (written to `DIR/runs/NNNNNN.json`).
    type Record: Serialize + DeserializeOwned + Send + Sync;

    /// The study's name (`population`, `convergence`, `tracking`, `table2`).
    fn name(&self) -> &'static str;
    /// Every setting the results depend on: two folders with equal configurations hold the
    /// same runs. Recorded in the manifest.
    fn config(&self) -> serde_json::Value;
    /// Number of runs.
    fn runs(&self) -> usize;
    /// What identifies run `index` whatever study it belongs to: a record whose key equals
    /// it is that run's result (so a convergence study can take a population study's runs).
    fn key(&self, index: usize) -> serde_json::Value;
    /// Performs run `index`.
    fn run(&self, index: usize) -> Result<Self::Record, ExperimentError>;
    /// `runs.csv` of the given runs (any subset, in index order).
    fn runs_csv(&self, records: &[(usize, &Self::Record)]) -> String;
    /// The output files made of every run's record (in index order), besides
    /// `manifest.json`, `runs.csv` and `timing.csv`.
    fn outputs(&self, records: &[&Self::Record]) -> Result<Vec<OutputFile>, ExperimentError>;
}

/// Which part of a study a process runs: the indices ≡ `index` (mod `count`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// I, 0 ≤ I < K.
    pub index: usize,
    /// K ≥ 1.
    pub count: usize,
}

impl Shard {
    /// The whole study.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Shard `index` of `count`, checked.
    pub fn new(index: usize, count: usize) -> Result<Self, ExperimentError> {
        if count == 0 {
            return Err(ExperimentError::invalid(
                "shards",
                0.0,
                "must be at least 1",
            ));
        }
        if index >= count {
            return Err(ExperimentError::invalid(
                "shard",
                index as f64,
                format!("must be in 0..{count} (0 <= shard < shards)"),
            ));
        }
        Ok(Self { index, count })
    }

    /// Whether run `i` belongs to this shard.
    pub fn holds(&self, i: usize) -> bool {
        i % self.count == self.index
    }
}

/// Where a result came from: written into every manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// The program and its version (`auvlab 0.1.0`).
    pub program: String,
    /// The git revision the program was built from, when known.
    pub git_revision: Option<String>,
    /// The command line as typed.
    pub command: String,
}

/// `DIR/manifest.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Layout version ([`FORMAT_VERSION`]).
    pub format: u32,
    /// The study's name.
    pub study: String,
    /// Where it came from.
    pub provenance: Provenance,
    /// The study's configuration ([`Study::config`]).
    pub config: serde_json::Value,
    /// The part of the study this folder holds.
    pub shard: Shard,
    /// Runs of the whole study.
    pub runs_total: usize,
    /// Runs whose records are in this folder.
    pub runs_done: usize,
    /// Every run of the study is here and the summary files were written.
    pub complete: bool,
    /// Folders merged into this one (by `auvlab merge`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub merged_from: Vec<String>,
}

/// A run's file: its index, its key and its record.
#[derive(Debug, Serialize, Deserialize)]
struct RunFile<R> {
    index: usize,
    key: serde_json::Value,
    wall_s: f64,
    record: R,
}

/// Progress of an execution, as observers see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Runs of this execution finished so far (those found on disk excluded).
    pub done: usize,
    /// Runs this execution has to do.
    pub todo: usize,
    /// Runs of the shard already on disk when it started.
    pub resumed: usize,
}

/// What an execution did.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Runs performed now.
    pub ran: usize,
    /// Runs found on disk (a resumed study) or taken from `--from` folders.
    pub reused: usize,
    /// Runs of this shard.
    pub shard_runs: usize,
    /// The summary files were written (the folder holds the whole study).
    pub complete: bool,
    /// Files written (relative to the folder).
    pub files: Vec<PathBuf>,
    /// Wall time (s).
    pub wall_s: f64,
}

thread_local! {
    /// How the tuning run on this thread evaluates its candidates (set by the executor
    /// around each run: sequential while other runs keep the threads busy). A scheduling
    /// choice only: every result is the same either way.
    static RUN_EVALUATION: std::cell::Cell<metaheuristics::Evaluation> =
        const { std::cell::Cell::new(metaheuristics::Evaluation::Parallel) };
}

/// A study's tuning run: `controller` tuned by `algorithm` on `cases` (the mean of paper eq. (58)
/// over them) from a random or warm start, no checkpoints. Nothing in a study reads the
/// population statistics, so bound-aware evaluation may also skip every candidate whose cost
/// would only enter them ([`crate::tuning::Progress::BestSoFar`]): every result is
/// bit-identical to `auvlab tune` with the same settings.
#[allow(clippy::too_many_arguments)]
pub(crate) fn tune_run(
    cases: &[crate::Case],
    controller: &str,
    algorithm: metaheuristics::study::Algorithm,
    population: usize,
    iterations: usize,
    seed: u64,
    warm_start: bool,
) -> Result<crate::TuneReport, ExperimentError> {
    let settings = crate::TuneSettings {
        controller: controller.to_string(),
        algorithm,
        algorithm_params: None,
        population,
        iterations,
        seed,
        evaluation: RUN_EVALUATION.with(std::cell::Cell::get),
        warm_start,
        checkpoint_every: 0,
    };
    crate::tuning::tune_with(
        cases,
        &settings,
        crate::tuning::Progress::BestSoFar(&mut |_| {}),
        None,
        None,
        true,
    )
}

/// A summary as pretty JSON with a final line break.
pub(crate) fn stats_json(v: &serde_json::Value) -> Result<String, ExperimentError> {
    serde_json::to_string_pretty(v)
        .map(|s| s + "\n")
        .map_err(|e| ExperimentError::Study {
            field: "summary".into(),
            message: e.to_string(),
        })
}

fn run_path(dir: &Path, index: usize) -> PathBuf {
    dir.join("runs").join(format!("{index:06}.json"))
}

fn read_manifest(dir: &Path) -> Result<Option<Manifest>, ExperimentError> {
    let p = dir.join("manifest.json");
    if !p.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&p).map_err(|e| io_error(&p, e))?;
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| ExperimentError::Study {
            field: "manifest".into(),
            message: format!("{} is not a study manifest: {e}", p.display()),
        })
}

/// Removes the temporary files of run files (and of the manifest) whose writer was killed
/// before its rename (the caller holds the folder's lock, so no live writer owns them).
fn remove_stale_temporaries(dir: &Path) {
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') && name.contains(".tmp") && e.path().is_file() {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
    let Ok(entries) = std::fs::read_dir(dir.join("runs")) else {
        return;
    };
    for e in entries.flatten() {
        if e.file_name().to_string_lossy().starts_with('.') {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// Every run file in `dir/runs` that parses: index → (key, wall time, record). Files that
/// do not parse (a foreign file) are skipped: their run is simply done again.
fn read_runs<R: DeserializeOwned>(dir: &Path) -> BTreeMap<usize, RunFile<R>> {
    let mut out = BTreeMap::new();
    let Ok(entries) = std::fs::read_dir(dir.join("runs")) else {
        return out;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.extension().and_then(|x| x.to_str()) != Some("json") {
            continue;
        }
        if let Ok(text) = std::fs::read_to_string(&p)
            && let Ok(f) = serde_json::from_str::<RunFile<R>>(&text)
        {
            out.insert(f.index, f);
        }
    }
    out
}

/// Runs a [`Study`] into a folder (module docs).
pub struct Executor<'a, S: Study> {
    study: &'a S,
    dir: PathBuf,
    shard: Shard,
    force: bool,
    provenance: Provenance,
    sources: Vec<PathBuf>,
    progress: Option<&'a (dyn Fn(Progress) + Sync)>,
}

impl<'a, S: Study> Executor<'a, S> {
    /// An executor of `study` into `dir` (the whole study, no `--force`).
    pub fn new(study: &'a S, dir: impl Into<PathBuf>, provenance: Provenance) -> Self {
        Self {
            study,
            dir: dir.into(),
            shard: Shard::ALL,
            force: false,
            provenance,
            sources: Vec::new(),
            progress: None,
        }
    }

    /// Runs only `shard`.
    pub fn shard(mut self, shard: Shard) -> Self {
        self.shard = shard;
        self
    }

    /// Replaces a folder that holds another configuration (its runs are deleted).
    pub fn force(mut self, force: bool) -> Self {
        self.force = force;
        self
    }

    /// Study folders whose runs may be reused (a run whose key matches is copied, not
    /// simulated again).
    pub fn sources(mut self, dirs: Vec<PathBuf>) -> Self {
        self.sources = dirs;
        self
    }

    /// Called after every finished run.
    pub fn progress(mut self, f: &'a (dyn Fn(Progress) + Sync)) -> Self {
        self.progress = Some(f);
        self
    }

    /// Checks the folder and takes its lock (`DIR/.lock`: a second process writing the same
    /// folder is refused), then runs what is missing and writes the outputs.
    pub fn run(self) -> Result<Outcome, ExperimentError> {
        let clock = Instant::now();
        let (study, dir) = (self.study, self.dir.as_path());
        let config = study.config();
        check_writable(dir)?;
        // One writer per folder: a second process is refused until this one ends (or dies).
        let _lock = OutputLock::folder(dir)?;
        recover(dir)?;
        let manifest = |runs_done: usize, complete: bool| Manifest {
            format: FORMAT_VERSION,
            study: study.name().to_string(),
            provenance: self.provenance.clone(),
            config: config.clone(),
            shard: self.shard,
            runs_total: study.runs(),
            runs_done,
            complete,
            merged_from: Vec::new(),
        };
        if let Some(old) = read_manifest(dir)? {
            let same = old.study == study.name() && old.config == config && old.shard == self.shard;
            if !same {
                if !self.force {
                    return Err(ExperimentError::Study {
                        field: "out".into(),
                        message: format!(
                            "{} holds {} (study {}, shard {}/{}) with another configuration{}; \
                             choose another folder or pass --force to replace it",
                            dir.display(),
                            if old.complete {
                                "results"
                            } else {
                                "a partial study"
                            },
                            old.study,
                            old.shard.index,
                            old.shard.count,
                            differing_keys(&old.config, &config)
                        ),
                    });
                }
                let runs = dir.join("runs");
                if runs.exists() {
                    std::fs::remove_dir_all(&runs).map_err(|e| io_error(&runs, e))?;
                }
            }
        }
        // The manifest goes first: it proves the folder is writable and lets a rerun with
        // other settings be refused.
        write_manifest(dir, &manifest(0, false))?;

        remove_stale_temporaries(dir);
        let mine: Vec<usize> = (0..study.runs()).filter(|&i| self.shard.holds(i)).collect();
        let mut have: BTreeMap<usize, RunFile<S::Record>> = read_runs(dir);
        have.retain(|&i, f| i < study.runs() && f.key == study.key(i));
        let resumed = mine.iter().filter(|i| have.contains_key(i)).count();
        let mut reused = resumed;
        if !self.sources.is_empty() {
            let mut pool: BTreeMap<String, RunFile<S::Record>> = BTreeMap::new();
            for s in &self.sources {
                if !s.is_dir() {
                    return Err(ExperimentError::Study {
                        field: "from".into(),
                        message: format!("{} is not a study folder", s.display()),
                    });
                }
                for (_, f) in read_runs::<S::Record>(s) {
                    pool.insert(f.key.to_string(), f);
                }
            }
            for &i in &mine {
                if have.contains_key(&i) {
                    continue;
                }
                if let Some(mut f) = pool.remove(&study.key(i).to_string()) {
                    f.index = i;
                    write_run(dir, &f)?;
                    have.insert(i, f);
                    reused += 1;
                }
            }
        }
        let todo: Vec<usize> = mine
            .iter()
            .copied()
            .filter(|i| !have.contains_key(i))
            .collect();
        let (done, started) = (AtomicUsize::new(0), AtomicUsize::new(0));
        let threads = rayon::current_num_threads();
        let (n_todo, progress) = (todo.len(), self.progress);
        if let Some(p) = progress {
            p(Progress {
                done: 0,
                todo: n_todo,
                resumed: reused,
            });
        }
        let fresh: Vec<RunFile<S::Record>> = todo
            .par_iter()
            .map(|&i| {
                let t = Instant::now();
                // While more runs wait than there are threads, a run evaluates its
                // candidates in its own thread: the threads are kept busy by the runs
                // (a run that also spread its candidates over the pool would, on a thread
                // that stole another run while it waited, stall until that run ended). The
                // last runs spread their candidates. Results do not depend on it.
                let waiting = n_todo - started.fetch_add(1, Ordering::Relaxed);
                let inner = if waiting > threads {
                    metaheuristics::Evaluation::Sequential
                } else {
                    metaheuristics::Evaluation::Parallel
                };
                let record = RUN_EVALUATION.with(|e| {
                    e.set(inner);
                    let record = study.run(i);
                    e.set(metaheuristics::Evaluation::Parallel);
                    record
                })?;
                let f = RunFile {
                    index: i,
                    key: study.key(i),
                    wall_s: t.elapsed().as_secs_f64(),
                    record,
                };
                write_run(dir, &f)?;
                let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                if let Some(p) = progress {
                    p(Progress {
                        done: d,
                        todo: n_todo,
                        resumed: reused,
                    });
                }
                Ok(f)
            })
            .collect::<Result<_, ExperimentError>>()?;
        for f in fresh {
            have.insert(f.index, f);
        }
        let in_dir: Vec<usize> = have
            .keys()
            .copied()
            .filter(|&i| self.shard.holds(i))
            .collect();
        let complete = in_dir.len() == study.runs();
        let files = write_outputs(
            study,
            dir,
            &have,
            &in_dir,
            complete,
            manifest(in_dir.len(), complete),
        )?;
        Ok(Outcome {
            ran: n_todo,
            reused,
            shard_runs: mine.len(),
            complete,
            files,
            wall_s: clock.elapsed().as_secs_f64(),
        })
    }
}

/// The top-level keys whose values differ, for an error message.
fn differing_keys(a: &serde_json::Value, b: &serde_json::Value) -> String {
    match (a.as_object(), b.as_object()) {
        (Some(a), Some(b)) => {
            let mut keys: Vec<&String> = a
                .keys()
                .chain(b.keys())
                .filter(|k| a.get(*k) != b.get(*k))
                .collect();
            keys.sort();
            keys.dedup();
            if keys.is_empty() {
                String::new()
            } else {
                format!(
                    " (differs in {})",
                    keys.iter()
                        .map(|k| k.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            }
        }
        _ => String::new(),
    }
}

fn write_manifest(dir: &Path, m: &Manifest) -> Result<(), ExperimentError> {
    let p = dir.join("manifest.json");
    let text = serde_json::to_string_pretty(m).map_err(|e| io_error(&p, e))? + "\n";
    write_atomically(&p, text.as_bytes()).map_err(|e| io_error(&p, e))
}

fn write_run<R: Serialize>(dir: &Path, f: &RunFile<R>) -> Result<(), ExperimentError> {
    let p = run_path(dir, f.index);
    let text = serde_json::to_string(f).map_err(|e| io_error(&p, e))?;
    write_atomically(&p, text.as_bytes()).map_err(|e| io_error(&p, e))
}

/// Writes the output set of the runs `in_dir` (all of them when `complete`).
fn write_outputs<S: Study>(
    study: &S,
    dir: &Path,
    have: &BTreeMap<usize, RunFile<S::Record>>,
    in_dir: &[usize],
    complete: bool,
    manifest: Manifest,
) -> Result<Vec<PathBuf>, ExperimentError> {
    let rows: Vec<(usize, &S::Record)> = in_dir.iter().map(|&i| (i, &have[&i].record)).collect();
    let mut files = vec![OutputFile::text("runs.csv", study.runs_csv(&rows))];
    let mut timing = String::from("run,wall_s\n");
    for &i in in_dir {
        timing += &format!("{i},{}\n", output::fmt_f64(have[&i].wall_s));
    }
    files.push(OutputFile::text("timing.csv", timing));
    if complete {
        let all: Vec<&S::Record> = rows.iter().map(|(_, r)| *r).collect();
        files.extend(study.outputs(&all)?);
    }
    let text = serde_json::to_string_pretty(&manifest).map_err(|e| io_error(dir, e))? + "\n";
    files.push(OutputFile::text("manifest.json", text));
    write_set(dir, &files)?;
    Ok(files.into_iter().map(|f| f.path).collect())
}

/// Joins shard folders of one study into `out` (`auvlab merge`): their manifests must
/// agree on the study and its configuration and their shards must cover every index; the
/// merged folder then holds every run and the summary files, identical to a single-process
/// run's.
pub fn merge<S: Study>(
    study: &S,
    shard_dirs: &[PathBuf],
    out: &Path,
    provenance: Provenance,
) -> Result<Outcome, ExperimentError> {
    let clock = Instant::now();
    let config = study.config();
    let mut counts = Vec::new();
    let mut have: BTreeMap<usize, RunFile<S::Record>> = BTreeMap::new();
    for d in shard_dirs {
        let m = read_manifest(d)?.ok_or_else(|| ExperimentError::Study {
            field: "shard folder".into(),
            message: format!("{} has no manifest.json: not a study folder", d.display()),
        })?;
        if m.study != study.name() || m.config != config {
            return Err(ExperimentError::Study {
                field: "shard folder".into(),
                message: format!(
                    "{} holds study {} with another configuration than {}{}",
                    d.display(),
                    m.study,
                    shard_dirs[0].display(),
                    differing_keys(&m.config, &config)
                ),
            });
        }
        counts.push((m.shard, d));
        for (i, f) in read_runs::<S::Record>(d) {
            if i < study.runs() && f.key == study.key(i) {
                have.entry(i).or_insert(f);
            }
        }
    }
    let missing: Vec<usize> = (0..study.runs())
        .filter(|i| !have.contains_key(i))
        .collect();
    if !missing.is_empty() {
        let k = counts[0].0.count;
        let shards: Vec<usize> = (0..k)
            .filter(|s| !counts.iter().any(|(c, _)| c.count == k && c.index == *s))
            .collect();
        return Err(ExperimentError::Study {
            field: "shard folders".into(),
            message: format!(
                "{} of {} runs are missing (first: {:?}){}; run the missing shards (same command \
                 with --shard I --shards {k}) and merge again",
                missing.len(),
                study.runs(),
                &missing[..missing.len().min(5)],
                if shards.is_empty() {
                    String::new()
                } else {
                    format!("; no folder holds shard(s) {shards:?} of {k}")
                }
            ),
        });
    }
    check_writable(out)?;
    let _lock = OutputLock::folder(out)?;
    recover(out)?;
    if let Some(old) = read_manifest(out)?
        && (old.study != study.name() || old.config != config)
    {
        return Err(ExperimentError::Study {
            field: "out".into(),
            message: format!(
                "{} holds study {} with another configuration; choose another folder",
                out.display(),
                old.study
            ),
        });
    }
    for f in have.values() {
        write_run(out, f)?;
    }
    let all: Vec<usize> = have.keys().copied().collect();
    let mut manifest = Manifest {
        format: FORMAT_VERSION,
        study: study.name().to_string(),
        provenance,
        config,
        shard: Shard::ALL,
        runs_total: study.runs(),
        runs_done: all.len(),
        complete: true,
        merged_from: shard_dirs.iter().map(|d| d.display().to_string()).collect(),
    };
    manifest.merged_from.sort();
    let files = write_outputs(study, out, &have, &all, true, manifest)?;
    Ok(Outcome {
        ran: 0,
        reused: all.len(),
        shard_runs: all.len(),
        complete: true,
        files,
        wall_s: clock.elapsed().as_secs_f64(),
    })
}

/// Any of the studies, rebuilt from a manifest's configuration (for `auvlab merge`).
#[derive(Debug)]
pub enum AnyStudy {
    /// [`tuning::PopulationStudy`].
    Population(tuning::PopulationStudy),
    /// [`tuning::ConvergenceStudy`].
    Convergence(tuning::ConvergenceStudy),
    /// [`tracking::TrackingStudy`].
    Tracking(tracking::TrackingStudy),
    /// [`table2::Table2Study`].
    Table2(table2::Table2Study),
    /// [`variance::VarianceStudy`].
    Variance(variance::VarianceStudy),
    /// [`sensitivity::SensitivityStudy`].
    Sensitivity(sensitivity::SensitivityStudy),
    /// [`sensitivity::RobustnessStudy`].
    Robustness(sensitivity::RobustnessStudy),
}

/// The study names, in the order of the paper's Section 4.
pub const STUDY_NAMES: [&str; 7] = [
    "population",
    "convergence",
    "tracking",
    "table2",
    "sensitivity",
    "robustness",
    "tuning-variance",
];

impl AnyStudy {
    /// The study `name` with configuration `config` (as [`Study::config`] wrote it).
    pub fn from_config(name: &str, config: &serde_json::Value) -> Result<Self, ExperimentError> {
        fn field<T: DeserializeOwned>(
            config: &serde_json::Value,
            key: &str,
        ) -> Result<T, ExperimentError> {
            let v = if key.is_empty() {
                config.clone()
            } else {
                config.get(key).cloned().unwrap_or(serde_json::Value::Null)
            };
            serde_json::from_value(v).map_err(|e| ExperimentError::Study {
                field: "manifest".into(),
                message: format!("the configuration's {key:?} cannot be read: {e}"),
            })
        }
        let algorithms = |c: &serde_json::Value| -> Result<Vec<metaheuristics::study::Algorithm>, ExperimentError> {
            field::<Vec<String>>(c, "algorithms")?
                .iter()
                .map(|a| {
                    metaheuristics::study::Algorithm::parse(a)
                        .map_err(ExperimentError::Optimiser)
                })
                .collect()
        };
        Ok(match name {
            "population" => AnyStudy::Population(tuning::PopulationStudy::new(
                field(config, "base")?,
                algorithms(config)?,
                field(config, "populations")?,
            )?),
            "convergence" => AnyStudy::Convergence(tuning::ConvergenceStudy::new(
                field(config, "base")?,
                algorithms(config)?,
                field(config, "populations")?,
            )?),
            "tracking" => {
                let t: tracking::TrackingStudy = field(config, "")?;
                AnyStudy::Tracking(tracking::TrackingStudy::new(
                    t.controllers,
                    t.trajectories,
                    t.base,
                    t.seed,
                )?)
            }
            "table2" => {
                let t: table2::Table2Study = field(config, "")?;
                AnyStudy::Table2(table2::Table2Study::new(
                    t.controllers,
                    t.params,
                    t.case,
                    t.seeds,
                )?)
            }
            "sensitivity" => {
                let v: sensitivity::SensitivityStudy = field(config, "")?;
                v.validate()?;
                AnyStudy::Sensitivity(v)
            }
            "robustness" => AnyStudy::Robustness(field(config, "")?),
            "tuning-variance" => {
                let v: variance::VarianceStudy = field(config, "")?;
                v.validate()?;
                AnyStudy::Variance(v)
            }
            other => {
                return Err(ExperimentError::UnknownName {
                    what: "study",
                    name: other.to_string(),
                    allowed: STUDY_NAMES.join(", "),
                });
            }
        })
    }
}

/// The configuration recorded in a study folder's manifest (for `auvlab merge`, which
/// rebuilds the study from it): (study name, configuration).
pub fn manifest_of(dir: &Path) -> Result<(String, serde_json::Value), ExperimentError> {
    let m = read_manifest(dir)?.ok_or_else(|| ExperimentError::Study {
        field: "folder".into(),
        message: format!("{} has no manifest.json: not a study folder", dir.display()),
    })?;
    if m.format != FORMAT_VERSION {
        return Err(ExperimentError::Study {
            field: "manifest".into(),
            message: format!(
                "{} has layout version {} (this program reads {FORMAT_VERSION})",
                dir.display(),
                m.format
            ),
        });
    }
    Ok((m.study, m.config))
}
