//! The optimiser studies of the paper's Section 4: the population study (Fig. 3) and the
//! convergence study (Table 1, Fig. 4).
//!
//! Both are grids of complete closed-loop tuning runs ([`crate::tune`], exactly what
//! `auvlab tune` runs): a run is (algorithm, population N, replicate r). Replicate r's
//! seeds derive only from the master seed S and r — the optimiser's seed
//! `derive_seed(S, 2r)` and the tuning case's disturbance seed `derive_seed(S, 2r + 1)` —
//! so runs with the same replicate use the same disturbance realisation in every algorithm
//! and, at equal N, the same initial population (common random numbers: the comparison is
//! paired, and a Friedman test blocks on r). Initial populations are random (no warm start).
//! Each run's record carries the equivalent `auvlab tune` command, which reproduces its cost
//! bit for bit, and the held-out cost of its best vector: the mean of paper eq. (58) over the
//! Table 2 seeds (1–8), which the tuning never saw.
//!
//! The convergence study takes each algorithm at one population — the one with the lowest
//! median final cost in the population study's data, or the ones forced by
//! `--populations` — and reports the best-so-far cost per iteration (mean, sd, median,
//! IQR), Table 1's rows, and the same against evaluations (populations spend different
//! budgets). It reuses population runs (same key) instead of simulating them again.

use super::output::{OutputFile, csv_field, fmt_f64};
use super::{Study, stats_json};
use crate::ExperimentError;
use crate::case::Case;
use crate::controllers::TunableSpace;
use crate::spec::CaseSpec;
use crate::tuning::mean_cost;
use auvlab_stats as st;
use disturbances::Preset;
use metaheuristics::rng::derive_seed;
use metaheuristics::study::Algorithm;
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::sync::OnceLock;

/// The paper's algorithms of Fig. 3 and Table 1, in its order, then our null controls
/// (plain GWO and uniform random search).
pub const STUDY_ALGORITHMS: [Algorithm; 7] = [
    Algorithm::Igwo,
    Algorithm::Sma,
    Algorithm::Ga,
    Algorithm::Pso,
    Algorithm::Goa,
    Algorithm::Gwo,
    Algorithm::Random,
];

/// The paper's populations of Fig. 3.
pub const STUDY_POPULATIONS: [usize; 3] = [20, 25, 30];

/// The paper's best population per algorithm (Fig. 3, used for Table 1): IGWO 25, SMA 25,
/// GA 20, PSO 30, GOA 25. The paper's claim, recorded for `--populations paper` and for
/// the labelled column beside ours.
pub const PAPER_BEST_POPULATION: [(Algorithm, usize); 5] = [
    (Algorithm::Igwo, 25),
    (Algorithm::Sma, 25),
    (Algorithm::Ga, 20),
    (Algorithm::Pso, 30),
    (Algorithm::Goa, 25),
];

/// The iterations of the paper's Table 1 rows.
pub const TABLE1_ITERATIONS: [usize; 10] = [1, 50, 100, 150, 200, 250, 280, 310, 340, 370];

/// The paper's Table 1 (average best cost against iteration), as printed, columns IGWO,
/// SMA, GA, PSO, GOA: the paper's claim, shown only beside ours and labelled, never used
/// in a computation. (It is not monotone — IGWO rises from 340 to 370 — which an elitist
/// best-so-far mean cannot do; `docs/studies.md`.)
pub const PAPER_TABLE1: [[f64; 5]; 10] = [
    [497.6930, 521.4729, 520.5839, 518.5003, 519.4789],
    [271.2343, 307.4638, 304.6432, 299.1029, 300.2005],
    [250.0369, 267.5673, 260.9743, 242.0023, 255.9912],
    [207.1003, 248.6288, 240.2234, 217.5074, 230.0591],
    [145.5402, 180.5638, 170.1375, 154.3406, 165.5921],
    [124.6221, 148.5832, 145.4732, 132.6896, 138.6332],
    [124.2666, 145.0385, 138.1377, 130.2643, 135.1777],
    [65.1345, 60.4992, 80.4563, 70.3221, 72.6543],
    [45.2411, 56.3221, 55.3442, 52.5332, 54.4322],
    [45.6432, 49.1345, 51.3454, 52.2542, 54.2664],
];

/// The held-out seeds: the paper's eight Table 2 samples.
pub const HELDOUT_SEEDS: [u64; 8] = [1, 2, 3, 4, 5, 6, 7, 8];

/// What every tuning run of a study shares.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TuningBase {
    /// The tuned controller (the paper: `ans`).
    pub controller: String,
    /// The tuning case but its seed (the paper: case 1, paper eqs. (59)–(61), under the `paper`
    /// disturbances); the held-out cases are the same with the held-out seeds.
    pub case: CaseSpec,
    /// Iterations T of every run (the paper: 370).
    pub iterations: usize,
    /// Runs per (algorithm, population) (the paper: 30).
    pub replicates: usize,
    /// The master seed S.
    pub seed: u64,
    /// Seeds of the held-out evaluation of each run's best vector.
    pub heldout_seeds: Vec<u64>,
}

impl TuningBase {
    /// The paper's protocol: ANS on case 1 under the `paper` disturbances, 370 iterations,
    /// 30 runs, held out on the Table 2 seeds.
    pub fn paper(seed: u64) -> Self {
        Self {
            controller: "ans".into(),
            case: CaseSpec::standard("paper", Some(Preset::Paper)),
            iterations: 370,
            replicates: 30,
            seed,
            heldout_seeds: HELDOUT_SEEDS.to_vec(),
        }
    }

    /// Replicate r's optimiser seed.
    pub fn optimiser_seed(&self, r: usize) -> u64 {
        derive_seed(self.seed, 2 * r as u64)
    }

    /// Replicate r's tuning-case (disturbance) seed.
    pub fn case_seed(&self, r: usize) -> u64 {
        derive_seed(self.seed, 2 * r as u64 + 1)
    }

    /// Whether this is the paper's case (its numbers may be shown beside ours).
    pub fn is_papers_case(&self) -> bool {
        self.controller == "ans" && self.case.is_papers_case()
    }

    fn validate(&self) -> Result<(), ExperimentError> {
        TunableSpace::of(&self.controller)?;
        self.case.build(0)?;
        if self.iterations == 0 {
            return Err(ExperimentError::invalid("iters", 0.0, "must be at least 1"));
        }
        if self.replicates == 0 {
            return Err(ExperimentError::invalid("runs", 0.0, "must be at least 1"));
        }
        if self.heldout_seeds.is_empty() {
            return Err(ExperimentError::invalid(
                "heldout seeds",
                0.0,
                "at least one seed",
            ));
        }
        Ok(())
    }
}

/// One tuning run's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TuningRecord {
    /// The algorithm's CLI name.
    pub algorithm: String,
    /// Population N.
    pub population: usize,
    /// Replicate r.
    pub replicate: usize,
    /// The optimiser's seed.
    pub seed: u64,
    /// The tuning case's disturbance seed.
    pub case_seed: u64,
    /// Final best cost on the tuning case (in-sample: the paper's number).
    pub cost: f64,
    /// Mean cost of the best vector over the held-out seeds.
    pub heldout_cost: f64,
    /// The held-out costs, one per held-out seed.
    pub heldout_costs: Vec<f64>,
    /// Objective evaluations used.
    pub evaluations: u64,
    /// Evaluations per iteration (after the initial population's N).
    pub evaluations_per_iteration: u64,
    /// Iterations performed.
    pub iterations: usize,
    /// The best vector's tuning run left the envelope (its cost is then the penalty).
    pub diverged: bool,
    /// The best vector, decoded, in the controller's parameter order.
    pub params: Vec<f64>,
    /// Best-so-far cost after the initial population (index 0) and each iteration.
    pub history: Vec<f64>,
}

/// One (algorithm, population) cell of a grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Cell {
    /// The algorithm.
    pub algorithm: Algorithm,
    /// Its population.
    pub population: usize,
}

/// Runs `cells` × `base.replicates`; index = cell · R + r.
#[derive(Debug)]
struct Grid {
    base: TuningBase,
    cells: Vec<Cell>,
    space: TunableSpace,
    heldout: OnceLock<Result<Vec<Case>, ExperimentError>>,
}

impl Grid {
    /// The manifest's `config` of a study on this grid: `populations` as the study states
    /// them (a list, or the choice among candidates).
    fn config(
        &self,
        algorithms: &[Algorithm],
        populations: serde_json::Value,
    ) -> serde_json::Value {
        json!({
            "base": self.base,
            "algorithms": algorithms.iter().map(|a| a.name()).collect::<Vec<_>>(),
            "populations": populations,
            "warm_start": false,
            "derivation": "optimiser seed = derive_seed(S, 2r), case seed = derive_seed(S, 2r+1)",
        })
    }

    fn new(base: TuningBase, cells: Vec<Cell>) -> Result<Self, ExperimentError> {
        base.validate()?;
        if cells.is_empty() {
            return Err(ExperimentError::invalid(
                "algorithms",
                0.0,
                "at least one algorithm and one population",
            ));
        }
        for c in &cells {
            check_population("populations", c.algorithm, c.population)?;
        }
        let space = TunableSpace::of(&base.controller)?;
        Ok(Self {
            base,
            cells,
            space,
            heldout: OnceLock::new(),
        })
    }

    fn runs(&self) -> usize {
        self.cells.len() * self.base.replicates
    }

    fn at(&self, i: usize) -> (Cell, usize) {
        (
            self.cells[i / self.base.replicates],
            i % self.base.replicates,
        )
    }

    fn case(&self, seed: u64) -> Result<Case, ExperimentError> {
        self.base.case.build(seed)
    }

    fn key(&self, i: usize) -> serde_json::Value {
        let (c, r) = self.at(i);
        json!({
            "kind": "tuning-run", "base": self.base, "algorithm": c.algorithm.name(),
            "population": c.population, "replicate": r,
        })
    }

    /// The `auvlab tune` command that reproduces run i's cost.
    fn command(&self, rec: &TuningRecord) -> String {
        let b = &self.base;
        format!(
            "auvlab tune --controller {} --algorithm {} --pop {} --iters {} --seed {} \
             --case-seed {} {} --no-warm-start --out run.toml",
            b.controller,
            rec.algorithm,
            rec.population,
            b.iterations,
            rec.seed,
            rec.case_seed,
            b.case.flags().join(" ")
        )
    }

    fn run(&self, i: usize) -> Result<TuningRecord, ExperimentError> {
        let (c, r) = self.at(i);
        let b = &self.base;
        let (seed, case_seed) = (b.optimiser_seed(r), b.case_seed(r));
        let case = self.case(case_seed)?;
        let report = super::tune_run(
            std::slice::from_ref(&case),
            &b.controller,
            c.algorithm,
            c.population,
            b.iterations,
            seed,
            false,
        )?;
        let heldout = self
            .heldout
            .get_or_init(|| b.heldout_seeds.iter().map(|&s| self.case(s)).collect())
            .as_ref()
            .map_err(Clone::clone)?;
        let runs = heldout
            .iter()
            .map(|h| h.evaluate(&b.controller, Some(&report.params)))
            .collect::<Result<Vec<_>, _>>()?;
        let o = &report.optimiser;
        let params = self.space.values(&report.params)?;
        Ok(TuningRecord {
            algorithm: c.algorithm.name().to_string(),
            population: c.population,
            replicate: r,
            seed,
            case_seed,
            cost: report.cost,
            heldout_cost: mean_cost(&runs),
            heldout_costs: runs.iter().map(|r| r.cost()).collect(),
            evaluations: o.evaluations,
            evaluations_per_iteration: (o.evaluations - c.population as u64)
                / o.iterations.max(1) as u64,
            iterations: o.iterations,
            diverged: report.runs.iter().any(|r| r.diverged),
            params,
            history: o.history.clone(),
        })
    }

    fn runs_csv(&self, records: &[(usize, &TuningRecord)]) -> String {
        let mut s = String::from(
            "run,algorithm,population,replicate,seed,case_seed,cost,heldout_cost,evaluations,iterations,diverged,command",
        );
        for n in &self.space.names {
            s.push(',');
            s.push_str(n);
        }
        s.push('\n');
        for (i, r) in records {
            s += &format!(
                "{i},{},{},{},{},{},{},{},{},{},{},{}",
                r.algorithm,
                r.population,
                r.replicate,
                r.seed,
                r.case_seed,
                fmt_f64(r.cost),
                fmt_f64(r.heldout_cost),
                r.evaluations,
                r.iterations,
                r.diverged,
                csv_field(&self.command(r))
            );
            for p in &r.params {
                s.push(',');
                s.push_str(&fmt_f64(*p));
            }
            s.push('\n');
        }
        s
    }
}

/// The records of one cell, in replicate order.
fn cell_records<'r>(records: &[&'r TuningRecord], c: Cell) -> Vec<&'r TuningRecord> {
    records
        .iter()
        .copied()
        .filter(|r| r.algorithm == c.algorithm.name() && r.population == c.population)
        .collect()
}

/// Statistics of one cell's final and held-out costs.
#[derive(Debug, Clone, Serialize)]
struct CellSummary {
    algorithm: String,
    population: usize,
    runs: usize,
    evaluations: u64,
    cost: st::Describe,
    heldout: st::Describe,
    /// Mean held-out cost minus mean in-sample cost (over-fitting to the tuning case).
    overfit: f64,
    diverged: usize,
}

fn cell_summary(records: &[&TuningRecord], c: Cell) -> Result<CellSummary, ExperimentError> {
    let rs = cell_records(records, c);
    let cost: Vec<f64> = rs.iter().map(|r| r.cost).collect();
    let held: Vec<f64> = rs.iter().map(|r| r.heldout_cost).collect();
    let (dc, dh) = (st::describe(&cost)?, st::describe(&held)?);
    Ok(CellSummary {
        algorithm: c.algorithm.name().into(),
        population: c.population,
        runs: rs.len(),
        evaluations: rs.first().map_or(0, |r| r.evaluations),
        overfit: dh.mean - dc.mean,
        cost: dc,
        heldout: dh,
        diverged: rs.iter().filter(|r| r.diverged).count(),
    })
}

/// A Friedman test over algorithms (blocks = replicates, paired by common random numbers)
/// with its post-hoc comparisons and the data of a critical-difference diagram.
fn friedman_json(
    algorithms: &[Algorithm],
    columns: &[Vec<f64>],
) -> Result<serde_json::Value, ExperimentError> {
    let k = columns.len();
    let n = columns.first().map_or(0, Vec::len);
    if k < 2 || n < 2 {
        return Ok(json!(null));
    }
    let blocks: Vec<Vec<f64>> = (0..n)
        .map(|b| columns.iter().map(|c| c[b]).collect())
        .collect();
    let f = st::friedman(&blocks)?;
    let cd = st::nemenyi_critical_difference(k, n, 0.05);
    let pairs: Vec<serde_json::Value> = st::friedman_pairwise(&f)
        .into_iter()
        .map(|p| {
            json!({
                "a": algorithms[p.i].name(), "b": algorithms[p.j].name(), "z": p.z,
                "p_value": p.p_value, "p_holm": p.p_holm,
                "nemenyi_significant_05": p.nemenyi_significant_05,
            })
        })
        .collect();
    // Pairwise Mann–Whitney U on the same data (unpaired view), Holm-adjusted.
    let mut mw = Vec::new();
    let mut raw = Vec::new();
    for a in 0..k {
        for b in a + 1..k {
            let t = st::mann_whitney_u(&columns[a], &columns[b])?;
            raw.push(t.p_value);
            mw.push((a, b, t));
        }
    }
    let adj = st::holm(&raw);
    let mw: Vec<serde_json::Value> = mw
        .into_iter()
        .zip(adj)
        .map(|((a, b, t), h)| {
            json!({
                "a": algorithms[a].name(), "b": algorithms[b].name(), "u": t.statistic,
                "p_value": t.p_value, "p_holm": h, "method": t.method,
            })
        })
        .collect();
    let ranks: serde_json::Map<String, serde_json::Value> = algorithms
        .iter()
        .zip(&f.mean_ranks)
        .map(|(a, r)| (a.name().to_string(), json!(r)))
        .collect();
    Ok(json!({
        "blocks": n, "treatments": k, "statistic": f.statistic, "p_value": f.p_value,
        "mean_ranks": ranks, "critical_difference_05": cd, "pairwise": pairs,
        "mann_whitney": mw,
    }))
}

/// Per-iteration statistics of the best-so-far cost of some runs: rows of convergence.csv.
fn convergence_rows(
    c: Cell,
    rs: &[&TuningRecord],
    out: &mut String,
) -> Result<(), ExperimentError> {
    let Some(first) = rs.first() else {
        return Ok(());
    };
    let len = rs.iter().map(|r| r.history.len()).min().unwrap_or(0);
    for k in 0..len {
        let v: Vec<f64> = rs.iter().map(|r| r.history[k]).collect();
        let d = st::describe(&v)?;
        let evals = c.population as u64 + k as u64 * first.evaluations_per_iteration;
        *out += &format!(
            "{},{},{k},{evals},{},{},{},{},{},{},{},{}\n",
            c.algorithm.name(),
            c.population,
            d.n,
            fmt_f64(d.mean),
            fmt_f64(d.sd),
            fmt_f64(d.median),
            fmt_f64(d.q1),
            fmt_f64(d.q3),
            fmt_f64(d.min),
            fmt_f64(d.max)
        );
    }
    Ok(())
}

const CONVERGENCE_HEADER: &str =
    "algorithm,population,iteration,evaluations,n,mean,sd,median,q1,q3,min,max\n";

/// The population study (Fig. 3): every algorithm at every population, R runs each.
#[derive(Debug)]
pub struct PopulationStudy {
    grid: Grid,
    algorithms: Vec<Algorithm>,
    populations: Vec<usize>,
}

impl PopulationStudy {
    /// A population study; checks every setting (a population below an algorithm's minimum
    /// is an error naming both).
    pub fn new(
        base: TuningBase,
        algorithms: Vec<Algorithm>,
        populations: Vec<usize>,
    ) -> Result<Self, ExperimentError> {
        check_distinct("algorithms", &algorithms)?;
        check_distinct("populations", &populations)?;
        let cells = algorithms
            .iter()
            .flat_map(|&a| {
                populations.iter().map(move |&p| Cell {
                    algorithm: a,
                    population: p,
                })
            })
            .collect();
        Ok(Self {
            grid: Grid::new(base, cells)?,
            algorithms,
            populations,
        })
    }

    /// The shared settings.
    pub fn base(&self) -> &TuningBase {
        &self.grid.base
    }

    /// The equivalent `auvlab tune` command of a record.
    pub fn command(&self, r: &TuningRecord) -> String {
        self.grid.command(r)
    }
}

/// Checks that `algorithm` (with its default settings) can run with `population`; an
/// error names `field`.
pub(super) fn check_population(
    field: &'static str,
    algorithm: Algorithm,
    population: usize,
) -> Result<(), ExperimentError> {
    let min = algorithm
        .configure(None)
        .map_err(ExperimentError::Optimiser)?
        .min_population();
    if population < min {
        return Err(ExperimentError::invalid(
            field,
            population as f64,
            format!("{} needs a population of at least {min}", algorithm.name()),
        ));
    }
    Ok(())
}

fn check_distinct<T: PartialEq + std::fmt::Debug>(
    field: &str,
    v: &[T],
) -> Result<(), ExperimentError> {
    if v.is_empty() {
        return Err(ExperimentError::Study {
            field: field.into(),
            message: "needs at least one value".into(),
        });
    }
    for (i, a) in v.iter().enumerate() {
        if v[..i].contains(a) {
            return Err(ExperimentError::Study {
                field: field.into(),
                message: format!("{a:?} is listed twice"),
            });
        }
    }
    Ok(())
}

impl Study for PopulationStudy {
    type Record = TuningRecord;

    fn name(&self) -> &'static str {
        "population"
    }

    fn config(&self) -> serde_json::Value {
        self.grid.config(&self.algorithms, json!(self.populations))
    }

    delegate_runs_to_grid!(TuningRecord);

    fn outputs(&self, records: &[&TuningRecord]) -> Result<Vec<OutputFile>, ExperimentError> {
        let mut cells = Vec::new();
        let mut conv = String::from(CONVERGENCE_HEADER);
        let mut table = String::from(
            "algorithm,population,runs,evaluations,mean,sd,median,q1,q3,min,max,heldout_mean,heldout_median,overfit\n",
        );
        for c in &self.grid.cells {
            let s = cell_summary(records, *c)?;
            table += &format!(
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                s.algorithm,
                s.population,
                s.runs,
                s.evaluations,
                fmt_f64(s.cost.mean),
                fmt_f64(s.cost.sd),
                fmt_f64(s.cost.median),
                fmt_f64(s.cost.q1),
                fmt_f64(s.cost.q3),
                fmt_f64(s.cost.min),
                fmt_f64(s.cost.max),
                fmt_f64(s.heldout.mean),
                fmt_f64(s.heldout.median),
                fmt_f64(s.overfit)
            );
            convergence_rows(*c, &cell_records(records, *c), &mut conv)?;
            cells.push(s);
        }
        let best = best_populations(records, &self.algorithms, &self.populations)?;
        let mut friedman = Vec::new();
        for &p in &self.populations {
            let cols: Vec<Vec<f64>> = self
                .algorithms
                .iter()
                .map(|&a| {
                    cell_records(
                        records,
                        Cell {
                            algorithm: a,
                            population: p,
                        },
                    )
                    .iter()
                    .map(|r| r.cost)
                    .collect()
                })
                .collect();
            friedman
                .push(json!({"population": p, "test": friedman_json(&self.algorithms, &cols)?}));
        }
        let paper = self.grid.base.is_papers_case().then(|| {
            PAPER_BEST_POPULATION
                .iter()
                .map(|(a, p)| (a.name().to_string(), json!(p)))
                .collect::<serde_json::Map<_, _>>()
        });
        let md = population_markdown(&cells, &best, paper.as_ref());
        let summary = json!({
            "study": "population",
            "cells": cells,
            "best_population_by_median": best.iter().map(|(a, p)| (a.name().to_string(), json!(p))).collect::<serde_json::Map<_, _>>(),
            "paper_best_population": paper,
            "friedman_by_population": friedman,
        });
        Ok(vec![
            OutputFile::text("population.csv", table),
            OutputFile::text("population.md", md),
            OutputFile::text("convergence.csv", conv),
            OutputFile::text("summary.json", stats_json(&summary)?),
        ])
    }
}

/// Each algorithm's population with the lowest median final cost (ties: the smaller N).
fn best_populations(
    records: &[&TuningRecord],
    algorithms: &[Algorithm],
    populations: &[usize],
) -> Result<Vec<(Algorithm, usize)>, ExperimentError> {
    algorithms
        .iter()
        .map(|&a| {
            let mut best: Option<(f64, usize)> = None;
            let mut pops = populations.to_vec();
            pops.sort_unstable();
            for p in pops {
                let v: Vec<f64> = cell_records(
                    records,
                    Cell {
                        algorithm: a,
                        population: p,
                    },
                )
                .iter()
                .map(|r| r.cost)
                .collect();
                if v.is_empty() {
                    continue;
                }
                let m = st::describe(&v)?.median;
                if best.is_none_or(|(bm, _)| m < bm) {
                    best = Some((m, p));
                }
            }
            best.map(|(_, p)| (a, p))
                .ok_or_else(|| ExperimentError::Study {
                    field: "populations".into(),
                    message: format!("no run of {} to choose a population from", a.name()),
                })
        })
        .collect()
}

fn population_markdown(
    cells: &[CellSummary],
    best: &[(Algorithm, usize)],
    paper: Option<&serde_json::Map<String, serde_json::Value>>,
) -> String {
    let mut s = String::from(
        "# Population study (Fig. 3): final best cost of eq. (58) by algorithm and population\n\n\
         | algorithm | N | runs | evaluations | mean | sd | median | q1 | q3 | held-out mean | over-fit |\n\
         |---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for c in cells {
        s += &format!(
            "| {} | {} | {} | {} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:+.4} |\n",
            c.algorithm,
            c.population,
            c.runs,
            c.evaluations,
            c.cost.mean,
            c.cost.sd,
            c.cost.median,
            c.cost.q1,
            c.cost.q3,
            c.heldout.mean,
            c.overfit
        );
    }
    s += "\nBest population by median final cost (ours";
    s += if paper.is_some() {
        "; the paper's claim beside it):\n\n"
    } else {
        "):\n\n"
    };
    for (a, p) in best {
        let theirs = paper
            .and_then(|m| m.get(a.name()))
            .map_or(String::new(), |v| format!(" (paper: {v})"));
        s += &format!("- {}: {p}{theirs}\n", a.name());
    }
    s
}

/// How the convergence study picks each algorithm's population.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PopulationChoice {
    /// The population with the lowest median final cost among these (the population study
    /// of the same settings is run, or reused).
    BestOf(Vec<usize>),
    /// Forced, one per algorithm, in the study's algorithm order.
    Forced(Vec<usize>),
}

/// The convergence study (Table 1, Fig. 4).
#[derive(Debug)]
pub struct ConvergenceStudy {
    grid: Grid,
    algorithms: Vec<Algorithm>,
    choice: PopulationChoice,
}

impl ConvergenceStudy {
    /// A convergence study; `Forced` needs one population per algorithm.
    pub fn new(
        base: TuningBase,
        algorithms: Vec<Algorithm>,
        choice: PopulationChoice,
    ) -> Result<Self, ExperimentError> {
        check_distinct("algorithms", &algorithms)?;
        let cells = match &choice {
            PopulationChoice::BestOf(pops) => {
                check_distinct("populations", pops)?;
                algorithms
                    .iter()
                    .flat_map(|&a| {
                        pops.iter().map(move |&p| Cell {
                            algorithm: a,
                            population: p,
                        })
                    })
                    .collect()
            }
            PopulationChoice::Forced(pops) => {
                if pops.len() != algorithms.len() {
                    return Err(ExperimentError::Study {
                        field: "populations".into(),
                        message: format!(
                            "forcing needs one population per algorithm ({} algorithms, {} populations)",
                            algorithms.len(),
                            pops.len()
                        ),
                    });
                }
                algorithms
                    .iter()
                    .zip(pops)
                    .map(|(&a, &p)| Cell {
                        algorithm: a,
                        population: p,
                    })
                    .collect()
            }
        };
        Ok(Self {
            grid: Grid::new(base, cells)?,
            algorithms,
            choice,
        })
    }

    fn chosen(
        &self,
        records: &[&TuningRecord],
    ) -> Result<Vec<(Algorithm, usize)>, ExperimentError> {
        match &self.choice {
            PopulationChoice::BestOf(pops) => best_populations(records, &self.algorithms, pops),
            PopulationChoice::Forced(pops) => Ok(self
                .algorithms
                .iter()
                .copied()
                .zip(pops.iter().copied())
                .collect()),
        }
    }
}

impl Study for ConvergenceStudy {
    type Record = TuningRecord;

    fn name(&self) -> &'static str {
        "convergence"
    }

    fn config(&self) -> serde_json::Value {
        self.grid.config(&self.algorithms, json!(self.choice))
    }

    delegate_runs_to_grid!(TuningRecord);

    fn outputs(&self, records: &[&TuningRecord]) -> Result<Vec<OutputFile>, ExperimentError> {
        let chosen = self.chosen(records)?;
        let cells: Vec<Cell> = chosen
            .iter()
            .map(|&(a, p)| Cell {
                algorithm: a,
                population: p,
            })
            .collect();
        let per: Vec<Vec<&TuningRecord>> =
            cells.iter().map(|&c| cell_records(records, c)).collect();
        let mut conv = String::from(CONVERGENCE_HEADER);
        for (c, rs) in cells.iter().zip(&per) {
            convergence_rows(*c, rs, &mut conv)?;
        }
        // Table 1: mean best-so-far at the paper's iterations (those this study reached).
        let t = self.grid.base.iterations;
        let paper = self.grid.base.is_papers_case();
        let paper_col = |a: Algorithm| PAPER_BEST_POPULATION.iter().position(|(x, _)| *x == a);
        let mut csv = String::from("iteration");
        let mut md = String::from("| iteration |");
        let mut rule = String::from("|---|");
        for &(a, p) in &chosen {
            csv += &format!(",{}", a.name());
            md += &format!(" {} (N = {p}) |", a.name());
            rule += "---|";
        }
        if paper {
            for &(a, _) in &chosen {
                if paper_col(a).is_some() {
                    csv += &format!(",paper_{}", a.name());
                    md += &format!(" paper {} |", a.name());
                    rule += "---|";
                }
            }
        }
        csv.push('\n');
        md = format!(
            "# Table 1: mean best-so-far cost of eq. (58) against iteration ({} runs per algorithm)\n\n{md}\n{rule}\n",
            self.grid.base.replicates
        );
        let mut rows = Vec::new();
        // The paper's rows this study reached, and its last iteration when that is not one.
        let mut marks: Vec<(Option<usize>, usize)> = TABLE1_ITERATIONS
            .iter()
            .enumerate()
            .filter(|(_, k)| **k <= t)
            .map(|(row, &k)| (Some(row), k))
            .collect();
        if !TABLE1_ITERATIONS.contains(&t) {
            marks.push((None, t));
        }
        for (row, k) in marks {
            let mut line = format!("{k}");
            let mut mline = format!("| {k} |");
            let mut means = Vec::new();
            for rs in &per {
                let v: Vec<f64> = rs.iter().map(|r| r.history[k]).collect();
                let m = st::describe(&v)?.mean;
                means.push(m);
                line += &format!(",{}", fmt_f64(m));
                mline += &format!(" {m:.4} |");
            }
            let mut theirs = Vec::new();
            if paper {
                for &(a, _) in &chosen {
                    if let Some(j) = paper_col(a) {
                        match row {
                            Some(row) => {
                                let v = PAPER_TABLE1[row][j];
                                theirs.push(json!(v));
                                line += &format!(",{v}");
                                mline += &format!(" {v:.4} |");
                            }
                            None => {
                                theirs.push(json!(null));
                                line.push(',');
                                mline += " — |";
                            }
                        }
                    }
                }
            }
            csv += &line;
            csv.push('\n');
            md += &mline;
            md.push('\n');
            rows.push(json!({"iteration": k, "ours": means, "paper": if paper { json!(theirs) } else { json!(null) }}));
        }
        if paper {
            md += "\nThe paper columns are its printed Table 1 (its claim, not our computation).\n";
        }
        // The final costs: paper eq. (64) of IGWO over each other algorithm and the tests.
        let finals: Vec<Vec<f64>> = per
            .iter()
            .map(|rs| rs.iter().map(|r| r.cost).collect())
            .collect();
        let algs: Vec<Algorithm> = chosen.iter().map(|(a, _)| *a).collect();
        let test = friedman_json(&algs, &finals)?;
        // Evaluation-matched view: best-so-far at common evaluation budgets (the smallest
        // total budget of the chosen cells, and its quarters).
        let emin = per
            .iter()
            .filter_map(|rs| rs.first().map(|r| r.evaluations))
            .min()
            .unwrap_or(0);
        let mut matched = String::from(
            "budget,algorithm,population,iteration,evaluations,n,mean,sd,median,q1,q3\n",
        );
        let mut matched_json = Vec::new();
        for frac in [1u64, 2, 3, 4] {
            let budget = emin * frac / 4;
            for (c, rs) in cells.iter().zip(&per) {
                let Some(first) = rs.first() else { continue };
                let e = first.evaluations_per_iteration.max(1);
                let n0 = c.population as u64;
                if budget < n0 {
                    continue;
                }
                let k = (((budget - n0) / e) as usize).min(first.history.len() - 1);
                let v: Vec<f64> = rs.iter().map(|r| r.history[k]).collect();
                let d = st::describe(&v)?;
                matched += &format!(
                    "{budget},{},{},{k},{},{},{},{},{},{},{}\n",
                    c.algorithm.name(),
                    c.population,
                    n0 + k as u64 * e,
                    d.n,
                    fmt_f64(d.mean),
                    fmt_f64(d.sd),
                    fmt_f64(d.median),
                    fmt_f64(d.q1),
                    fmt_f64(d.q3)
                );
                matched_json.push(json!({"budget": budget, "algorithm": c.algorithm.name(), "population": c.population, "iteration": k, "median": d.median, "mean": d.mean}));
            }
        }
        let mut finals_json = Vec::new();
        for (c, _) in cells.iter().zip(&per) {
            finals_json.push(cell_summary(records, *c)?);
        }
        let selection = match &self.choice {
            PopulationChoice::Forced(_) => json!({"rule": "forced by --populations"}),
            PopulationChoice::BestOf(pops) => {
                let mut m = serde_json::Map::new();
                for &a in &self.algorithms {
                    let mut med = serde_json::Map::new();
                    for &p in pops {
                        let v: Vec<f64> = cell_records(
                            records,
                            Cell {
                                algorithm: a,
                                population: p,
                            },
                        )
                        .iter()
                        .map(|r| r.cost)
                        .collect();
                        med.insert(p.to_string(), json!(st::describe(&v)?.median));
                    }
                    m.insert(a.name().into(), json!(med));
                }
                json!({"rule": "lowest median final cost (ties: smaller population)", "medians": m})
            }
        };
        let summary = json!({
            "study": "convergence",
            "chosen_populations": chosen.iter().map(|(a, p)| (a.name().to_string(), json!(p))).collect::<serde_json::Map<_, _>>(),
            "selection": selection,
            "final": finals_json,
            "friedman_final": test,
            "table1": rows,
            "paper_table1_is_shown": paper,
            "evaluation_matched": matched_json,
        });
        Ok(vec![
            OutputFile::text("convergence.csv", conv),
            OutputFile::text("table1.csv", csv),
            OutputFile::text("table1.md", md),
            OutputFile::text("matched.csv", matched),
            OutputFile::text("summary.json", stats_json(&summary)?),
        ])
    }
}
