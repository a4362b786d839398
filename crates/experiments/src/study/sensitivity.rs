//! What the paper's conclusion depends on: the sensitivity study (one protocol choice at a
//! time around the default) and the robustness study (disturbance and model-error sweeps).
//!
//! Both are grids of named cases × controllers; a run is one (case, controller) evaluated
//! on n samples (disturbance seeds S, S + 1, …), so its record holds n closed loops. With
//! `retune`, ANS (by IGWO) and ANFSGA (by GA) are first tuned for the case with the same
//! budget and tuning seeds (the shipped defaults' protocol: mean of paper eq. (58) over the case
//! seeds 101–104, warm start), and the tuned parameters are then evaluated on the samples;
//! the other controllers run their shipped defaults (they are not tuned in the paper).
//!
//! The sensitivity factors (`docs/studies.md` says why each level):
//! prefilter {0, 0.5 s}; start {origin, on-reference}; τ_max {default, X = 100 N,
//! X = 600 N, unlimited}; Y_v|v| {−1310, −131}; Mp {offset, literal, textbook};
//! disturbances {none, calm, paper, rough}; control period {10, 20, 50 ms}. The default
//! protocol is simulated once and shared by every factor's default level.

use super::output::{OutputFile, csv_field, fmt_f64};
use super::table2::BOOTSTRAP_RESAMPLES;
use super::{Study, stats_json};
use crate::ExperimentError;
use crate::protocol::{MpMode, StartMode};
use crate::spec::{CaseSpec, DisturbanceOverrides};
use crate::tuning::mean_cost;
use auvlab_stats as st;
use disturbances::{CurrentOverrides, Preset, UncertaintyOverrides, WaveOverrides};
use metaheuristics::study::Algorithm;
use serde::{Deserialize, Serialize};
use serde_json::json;

/// One named case of a grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NamedCase {
    /// The factor (`prefilter`, `tau_max`, …; `default` for the shared default case).
    pub factor: String,
    /// The level's label.
    pub level: String,
    /// Robustness: the point's effective mean current speed, H_s and model error.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub coordinates: Vec<(String, f64)>,
    /// The case.
    pub case: CaseSpec,
}

/// The re-tuning budget (`--retune`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Retune {
    /// Population of every tuning run.
    pub population: usize,
    /// Iterations of every tuning run.
    pub iterations: usize,
    /// Optimiser seed.
    pub seed: u64,
    /// The tuning cases' seeds.
    pub case_seeds: Vec<u64>,
}

impl Retune {
    /// The shipped defaults' budget: N = 25, T = 370, seed 0, case seeds 101–104.
    pub fn shipped() -> Self {
        Self {
            population: 25,
            iterations: 370,
            seed: 0,
            case_seeds: super::variance::SHIPPED_TUNING_SEEDS.to_vec(),
        }
    }

    fn algorithm(controller: &str) -> Option<Algorithm> {
        match controller {
            "ans" => Some(Algorithm::Igwo),
            "anfsga" => Some(Algorithm::Ga),
            _ => None,
        }
    }
}

/// Cases × controllers × samples.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseGrid {
    /// The named cases (each factor's default level is the shared `default` case).
    pub cases: Vec<NamedCase>,
    /// Controllers; the first is the one whose enhancement is reported.
    pub controllers: Vec<String>,
    /// The samples' disturbance seeds.
    pub seeds: Vec<u64>,
    /// Re-tune ANS and ANFSGA per case.
    pub retune: Option<Retune>,
}

/// One (case, controller): its tuning (when re-tuned) and its samples.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GridRecord {
    /// Index of the case in the grid.
    pub case: usize,
    /// The controller.
    pub controller: String,
    /// Paper eq. (58) per sample (the failure penalty for a diverged run).
    pub costs: Vec<f64>,
    /// Transient parts (t < 5 s) per sample.
    pub transient: Vec<f64>,
    /// Steady parts per sample.
    pub steady: Vec<f64>,
    /// Saturation fraction per sample.
    pub saturation: Vec<f64>,
    /// Whether each sample left the envelope.
    pub diverged: Vec<bool>,
    /// Re-tuned parameters (decoded, the controller's order) and their tuning cost.
    pub tuned: Option<(Vec<f64>, f64)>,
}

impl CaseGrid {
    fn validate(&self) -> Result<(), ExperimentError> {
        if self.cases.is_empty() || self.controllers.is_empty() || self.seeds.is_empty() {
            return Err(ExperimentError::Study {
                field: "samples".into(),
                message: "needs cases, controllers and at least one sample".into(),
            });
        }
        for (i, c) in self.controllers.iter().enumerate() {
            if self.controllers[..i].contains(c) {
                return Err(ExperimentError::Study {
                    field: "controllers".into(),
                    message: format!("{c:?} is listed twice"),
                });
            }
        }
        for c in &self.cases {
            let case = c
                .case
                .build(self.seeds[0])
                .map_err(|e| ExperimentError::Study {
                    field: format!("{}={}", c.factor, c.level),
                    message: e.to_string(),
                })?;
            for ctl in &self.controllers {
                case.controller(ctl, None)?;
            }
        }
        if let Some(r) = &self.retune
            && (r.iterations == 0 || r.population < 3 || r.case_seeds.is_empty())
        {
            return Err(ExperimentError::Study {
                field: "retune".into(),
                message: "needs at least 1 iteration, a population of at least 3 and a tuning seed"
                    .into(),
            });
        }
        Ok(())
    }

    fn runs(&self) -> usize {
        self.cases.len() * self.controllers.len()
    }

    fn at(&self, i: usize) -> (usize, &str) {
        let n = self.controllers.len();
        (i / n, &self.controllers[i % n])
    }

    fn key(&self, i: usize) -> serde_json::Value {
        let (c, ctl) = self.at(i);
        let retune = self
            .retune
            .as_ref()
            .filter(|_| Retune::algorithm(ctl).is_some());
        json!({
            "kind": "grid-run", "case": self.cases[c].case, "controller": ctl,
            "seeds": self.seeds, "retune": retune,
        })
    }

    fn run(&self, i: usize) -> Result<GridRecord, ExperimentError> {
        let (c, ctl) = self.at(i);
        let spec = &self.cases[c].case;
        let tuned = match (&self.retune, Retune::algorithm(ctl)) {
            (Some(r), Some(algorithm)) => {
                let cases = r
                    .case_seeds
                    .iter()
                    .map(|&s| spec.build(s))
                    .collect::<Result<Vec<_>, _>>()?;
                let report = super::tune_run(
                    &cases,
                    ctl,
                    algorithm,
                    r.population,
                    r.iterations,
                    r.seed,
                    true,
                )?;
                Some((report.params, mean_cost(&report.runs)))
            }
            _ => None,
        };
        let params = tuned.as_ref().map(|(p, _)| p);
        let mut rec = GridRecord {
            case: c,
            controller: ctl.to_string(),
            costs: Vec::new(),
            transient: Vec::new(),
            steady: Vec::new(),
            saturation: Vec::new(),
            diverged: Vec::new(),
            tuned: None,
        };
        for &seed in &self.seeds {
            let r = spec.build(seed)?.evaluate(ctl, params)?;
            rec.costs.push(r.cost());
            rec.transient.push(r.metrics.cost_transient);
            rec.steady.push(r.metrics.cost_steady);
            rec.saturation.push(r.metrics.saturation_fraction);
            rec.diverged.push(r.diverged);
        }
        if let Some((p, cost)) = tuned {
            let space = crate::controllers::TunableSpace::of(ctl)?;
            let v = space.values(&p)?;
            rec.tuned = Some((v, cost));
        }
        Ok(rec)
    }

    /// The `auvlab track` command of one sample (shipped defaults only).
    fn command(&self, c: usize, ctl: &str, seed: u64) -> String {
        let spec = &self.cases[c].case;
        if spec.overrides.is_some() {
            return String::new();
        }
        format!(
            "auvlab track --controller {ctl} --seed {seed} {} --out out/track",
            spec.flags().join(" ")
        )
    }

    fn runs_csv(&self, records: &[(usize, &GridRecord)]) -> String {
        let mut s = String::from(
            "run,factor,level,controller,sample,seed,cost,cost_transient,cost_steady,saturation_fraction,diverged,command\n",
        );
        for (i, r) in records {
            let nc = &self.cases[r.case];
            for (k, &seed) in self.seeds.iter().enumerate() {
                let command = if r.tuned.is_some() {
                    String::new()
                } else {
                    self.command(r.case, &r.controller, seed)
                };
                s += &format!(
                    "{i},{},{},{},{},{seed},{},{},{},{},{},{}\n",
                    csv_field(&nc.factor),
                    csv_field(&nc.level),
                    r.controller,
                    k + 1,
                    fmt_f64(r.costs[k]),
                    fmt_f64(r.transient[k]),
                    fmt_f64(r.steady[k]),
                    fmt_f64(r.saturation[k]),
                    r.diverged[k],
                    csv_field(&command)
                );
            }
        }
        s
    }

    /// The records of case c, in controller order.
    fn of_case<'a, 'r>(&self, records: &'a [&'r GridRecord], c: usize) -> &'a [&'r GridRecord] {
        let n = self.controllers.len();
        &records[c * n..(c + 1) * n]
    }
}

/// Statistics of one controller on one case.
#[derive(Debug, Clone, Serialize)]
struct CellStats {
    controller: String,
    n: usize,
    mean: f64,
    mean_ci: Option<st::Interval>,
    worst: f64,
    rank: usize,
    failures: usize,
    saturation_fraction: f64,
    cost_transient: f64,
    cost_steady: f64,
    /// EP of the first controller over this one (paper eq. (64)), with its paired bootstrap CI.
    enhancement_percent: Option<f64>,
    enhancement_ci: Option<st::Interval>,
    first_wins: Option<usize>,
}

fn cell_stats(
    grid: &CaseGrid,
    rs: &[&GridRecord],
    seed: u64,
) -> Result<Vec<CellStats>, ExperimentError> {
    let means: Vec<f64> = rs
        .iter()
        .map(|r| r.costs.iter().sum::<f64>() / r.costs.len() as f64)
        .collect();
    let first = &rs[0].costs;
    let n = first.len();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    rs.iter()
        .enumerate()
        .map(|(c, r)| {
            let s = metaheuristics::rng::derive_seed(seed, c as u64);
            let rank = 1 + means.iter().filter(|&&m| m < means[c]).count();
            let (ep, ci, wins) = if c == 0 {
                (None, None, None)
            } else {
                let ci = (n >= 2)
                    .then(|| {
                        st::bootstrap_paired_ci(
                            first,
                            &r.costs,
                            0.95,
                            BOOTSTRAP_RESAMPLES,
                            s,
                            st::enhancement_percent,
                        )
                    })
                    .transpose()?;
                (
                    Some(st::enhancement_percent(first, &r.costs)),
                    ci,
                    Some(first.iter().zip(&r.costs).filter(|(a, b)| a < b).count()),
                )
            };
            Ok(CellStats {
                controller: grid.controllers[c].clone(),
                n,
                mean: means[c],
                mean_ci: (n >= 2)
                    .then(|| st::bootstrap_mean_ci(&r.costs, 0.95, BOOTSTRAP_RESAMPLES, s ^ 1))
                    .transpose()?,
                worst: r.costs.iter().fold(f64::MIN, |a, &b| a.max(b)),
                rank,
                failures: r.diverged.iter().filter(|&&d| d).count(),
                saturation_fraction: mean(&r.saturation),
                cost_transient: mean(&r.transient),
                cost_steady: mean(&r.steady),
                enhancement_percent: ep,
                enhancement_ci: ci,
                first_wins: wins,
            })
        })
        .collect()
}

/// The sensitivity study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensitivityStudy {
    /// The grid (cases, controllers, samples, re-tuning).
    pub grid: CaseGrid,
    /// Master seed S (samples S, S + 1, …).
    pub seed: u64,
}

/// The sensitivity levels around `default` (factor, level label, case); the default case
/// itself first, as factor `default`.
pub fn sensitivity_cases(default: &CaseSpec) -> Vec<NamedCase> {
    let named = |factor: &str, level: &str, f: &dyn Fn(&mut CaseSpec)| {
        let mut case = default.clone();
        f(&mut case);
        NamedCase {
            factor: factor.into(),
            level: level.into(),
            coordinates: Vec::new(),
            case,
        }
    };
    let limits = |x: Option<f64>| {
        let mut t = default.tau_max();
        match x {
            Some(v) => t[0] = v,
            // Effectively unlimited: 10^5 N (N·m) per axis is 20× the largest need of the
            // case (sway, ≈ 4.9 kN) and stays finite for the MPC's input box.
            None => t = auv_core::Tau::repeat(1e5),
        }
        CaseSpec::limits_from(&t)
    };
    vec![
        named("default", "base", &|_| {}),
        named("prefilter", "0 s (literal steps)", &|c| {
            c.protocol.prefilter = 0.0
        }),
        named("start", "on-reference", &|c| {
            c.protocol.start = StartMode::OnReference
        }),
        named("tau_max", "X = 100 N", &|c| c.tau_max = limits(Some(100.0))),
        named("tau_max", "X = 600 N", &|c| c.tau_max = limits(Some(600.0))),
        named("tau_max", "unlimited (1e5 per axis)", &|c| {
            c.tau_max = limits(None)
        }),
        named("yvv", "-131", &|c| {
            c.vehicle = Some("prestero-yvv131".into())
        }),
        named("mp", "literal", &|c| c.protocol.mp = MpMode::Literal),
        named("mp", "textbook", &|c| c.protocol.mp = MpMode::Textbook),
        named("disturbances", "none", &|c| c.disturbances = None),
        named("disturbances", "calm", &|c| {
            c.disturbances = Some(Preset::Calm)
        }),
        named("disturbances", "rough", &|c| {
            c.disturbances = Some(Preset::Rough)
        }),
        named("control_period", "20 ms", &|c| {
            c.protocol.control_period = Some(0.02)
        }),
        named("control_period", "50 ms", &|c| {
            c.protocol.control_period = Some(0.05)
        }),
    ]
}

/// The factors, in the order of the summary.
const FACTORS: [&str; 7] = [
    "prefilter",
    "start",
    "tau_max",
    "yvv",
    "mp",
    "disturbances",
    "control_period",
];

/// The label of the base case's level of `factor`.
fn base_level(factor: &str, base: &CaseSpec) -> String {
    let p = &base.protocol;
    let v = match factor {
        "prefilter" => format!("{} s", p.prefilter),
        "start" => p.start.name().to_string(),
        // The levels change X (or every axis): the base by its X limit.
        "tau_max" => format!("X = {} N", base.tau_max()[0]),
        "yvv" => match base.vehicle.as_deref() {
            None | Some("prestero") => "-1310".into(),
            Some("prestero-yvv131") => "-131".into(),
            Some(other) => other.to_string(),
        },
        "mp" => p.mp.name().to_string(),
        "disturbances" => base.disturbances.map_or("none", |d| d.name()).to_string(),
        _ => format!("{} ms", 1e3 * p.control_period.unwrap_or(base.step)),
    };
    format!("{v} (base)")
}

impl SensitivityStudy {
    /// The study around `base` (the paper's case 1 under `paper` with every default by
    /// default), n samples from seed S.
    pub fn new(
        base: CaseSpec,
        controllers: Vec<String>,
        seed: u64,
        samples: usize,
        retune: Option<Retune>,
    ) -> Result<Self, ExperimentError> {
        let s = Self {
            grid: CaseGrid {
                cases: sensitivity_cases(&base),
                controllers,
                seeds: super::table2::Table2Study::consecutive_seeds(seed, samples)?,
                retune,
            },
            seed,
        };
        s.validate()?;
        Ok(s)
    }

    /// Checks the grid.
    pub fn validate(&self) -> Result<(), ExperimentError> {
        self.grid.validate()
    }

    /// (factor, level, case index) rows of the summary: each factor's default level (the
    /// shared default case) first, then its other levels.
    fn rows(&self) -> Vec<(String, String, usize)> {
        let mut out = Vec::new();
        let base = &self.grid.cases[0].case;
        for factor in FACTORS {
            out.push((factor.to_string(), base_level(factor, base), 0));
            for (i, c) in self.grid.cases.iter().enumerate() {
                if c.factor == factor {
                    out.push((factor.to_string(), c.level.clone(), i));
                }
            }
        }
        out
    }
}

impl Study for SensitivityStudy {
    type Record = GridRecord;

    fn name(&self) -> &'static str {
        "sensitivity"
    }

    fn config(&self) -> serde_json::Value {
        json!(self)
    }

    delegate_runs_to_grid!(GridRecord);

    fn outputs(&self, records: &[&GridRecord]) -> Result<Vec<OutputFile>, ExperimentError> {
        let first = &self.grid.controllers[0];
        let mut csv = String::from(
            "factor,level,controller,n,mean,mean_low,mean_high,rank,ep_percent,ep_low,ep_high,failures,cost_transient,cost_steady\n",
        );
        let mut md = format!(
            "# Sensitivity: mean J of eq. (58) over {} samples, one protocol choice at a time{}\n\n\
             | factor | level | {} | ranking (best first) | EP of {first} over each (95 % CI) |\n|---|---|{}---|---|\n",
            self.grid.seeds.len(),
            if self.grid.retune.is_some() {
                " (ANS and ANFSGA re-tuned per setting)"
            } else {
                " (shipped defaults)"
            },
            self.grid.controllers.join(" | "),
            "---|".repeat(self.grid.controllers.len())
        );
        let mut rows_json = Vec::new();
        let mut stats_of = Vec::new();
        for c in 0..self.grid.cases.len() {
            stats_of.push(cell_stats(
                &self.grid,
                self.grid.of_case(records, c),
                self.seed,
            )?);
        }
        for (factor, level, c) in self.rows() {
            let cells = &stats_of[c];
            let mut order: Vec<&CellStats> = cells.iter().collect();
            order.sort_by(|a, b| a.mean.total_cmp(&b.mean));
            md += &format!("| {factor} | {level} |");
            for s in cells {
                md += &format!(
                    " {:.3}{} |",
                    s.mean,
                    if s.failures > 0 {
                        format!(" ({} failed)", s.failures)
                    } else {
                        String::new()
                    }
                );
            }
            md += &format!(
                " {} |",
                order
                    .iter()
                    .map(|s| s.controller.as_str())
                    .collect::<Vec<_>>()
                    .join(" < ")
            );
            let eps: Vec<String> = cells
                .iter()
                .skip(1)
                .map(|s| {
                    format!(
                        "{}: {:.1} %{}",
                        s.controller,
                        s.enhancement_percent.unwrap_or(f64::NAN),
                        s.enhancement_ci
                            .as_ref()
                            .map_or(String::new(), |i| format!(" [{:.1}, {:.1}]", i.low, i.high))
                    )
                })
                .collect();
            md += &format!(" {} |\n", eps.join("; "));
            for s in cells {
                let opt = |v: Option<f64>| v.map_or(String::new(), fmt_f64);
                csv += &format!(
                    "{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                    csv_field(&factor),
                    csv_field(&level),
                    s.controller,
                    s.n,
                    fmt_f64(s.mean),
                    opt(s.mean_ci.as_ref().map(|i| i.low)),
                    opt(s.mean_ci.as_ref().map(|i| i.high)),
                    s.rank,
                    opt(s.enhancement_percent),
                    opt(s.enhancement_ci.as_ref().map(|i| i.low)),
                    opt(s.enhancement_ci.as_ref().map(|i| i.high)),
                    s.failures,
                    fmt_f64(s.cost_transient),
                    fmt_f64(s.cost_steady)
                );
            }
            rows_json.push(json!({"factor": factor, "level": level, "case": self.grid.cases[c].case, "controllers": cells}));
        }
        // Where the first controller loses: said plainly.
        let mut losses = Vec::new();
        let mut default_seen = false;
        for (factor, level, c) in self.rows() {
            // The default case appears under every factor: list it once.
            let (factor, level) = if c == 0 {
                if default_seen {
                    continue;
                }
                default_seen = true;
                (
                    "base protocol".to_string(),
                    "every factor at its base level".to_string(),
                )
            } else {
                (factor, level)
            };
            for s in stats_of[c].iter().skip(1) {
                if s.enhancement_percent.is_some_and(|e| e < 0.0) {
                    losses.push(format!(
                        "{factor} = {level}: {first} loses to {} (EP {:.1} %)",
                        s.controller,
                        s.enhancement_percent.unwrap_or(0.0)
                    ));
                }
            }
        }
        md += &format!(
            "\nThe paper claims EP = 30.8 % (ANFSGA), 43.5 % (QPSO-MPC), 49.9 % (ANFSMC) on its case.\n\n\
             Settings where {first} does not beat a baseline ({}):\n\n{}\n",
            losses.len(),
            if losses.is_empty() {
                "- none".to_string()
            } else {
                losses
                    .iter()
                    .map(|l| format!("- {l}"))
                    .collect::<Vec<_>>()
                    .join("\n")
            }
        );
        let tuned: Vec<serde_json::Value> = records
            .iter()
            .filter_map(|r| {
                r.tuned.as_ref().map(|(p, c)| {
                    json!({"factor": self.grid.cases[r.case].factor, "level": self.grid.cases[r.case].level,
                           "controller": r.controller, "tuning_cost": c, "params": p})
                })
            })
            .collect();
        Ok(vec![
            OutputFile::text("sensitivity.csv", csv),
            OutputFile::text("sensitivity.md", md),
            OutputFile::text(
                "summary.json",
                stats_json(
                    &json!({"study": "sensitivity", "first": first, "rows": rows_json,
                                   "first_loses": losses, "retuned": tuned}),
                )?,
            ),
        ])
    }
}

/// The robustness study: sweeps of current speed, significant wave height and parametric
/// model error around the `paper` preset, a factor at a time, and a current × model-error
/// grid; the shipped defaults of every controller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobustnessStudy {
    /// The grid.
    pub grid: CaseGrid,
    /// Master seed S.
    pub seed: u64,
}

/// The sweep values of the robustness study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sweeps {
    /// Mean current speeds (m/s; `paper`: 0.3).
    pub current: Vec<f64>,
    /// Significant wave heights (m; `paper`: 0.5; 0 switches the waves off).
    pub hs: Vec<f64>,
    /// Parametric model error (±%, of the hydrodynamic coefficients; the rigid-body ones
    /// get a quarter of it, the `paper` ratio 20 : 5).
    pub model_error: Vec<f64>,
    /// Grid current speeds.
    pub grid_current: Vec<f64>,
    /// Grid model errors.
    pub grid_model_error: Vec<f64>,
}

impl Sweeps {
    /// The full sweeps.
    pub fn full() -> Self {
        Self {
            current: vec![0.0, 0.15, 0.3, 0.45, 0.6, 0.9],
            hs: vec![0.0, 0.25, 0.5, 1.0, 1.5, 2.0],
            model_error: vec![0.0, 10.0, 20.0, 30.0, 40.0],
            grid_current: vec![0.0, 0.3, 0.6, 0.9],
            grid_model_error: vec![0.0, 20.0, 40.0],
        }
    }

    /// Three points a sweep and a 2 × 2 grid.
    pub fn quick() -> Self {
        Self {
            current: vec![0.0, 0.3, 0.6],
            hs: vec![0.0, 0.5, 1.0],
            model_error: vec![0.0, 20.0, 40.0],
            grid_current: vec![0.0, 0.6],
            grid_model_error: vec![0.0, 40.0],
        }
    }

    fn check(&self) -> Result<(), ExperimentError> {
        for (field, v, max) in [
            ("sweep-current", &self.current, 5.0),
            ("sweep-hs", &self.hs, 10.0),
            ("sweep-model-error", &self.model_error, 90.0),
            ("grid-current", &self.grid_current, 5.0),
            ("grid-model-error", &self.grid_model_error, 90.0),
        ] {
            if v.is_empty() {
                return Err(ExperimentError::Study {
                    field: field.into(),
                    message: "the sweep is empty".into(),
                });
            }
            for w in v.windows(2) {
                if w[1] <= w[0] {
                    return Err(ExperimentError::Study {
                        field: field.into(),
                        message: format!("the sweep must increase ({} then {})", w[0], w[1]),
                    });
                }
            }
            if let Some(x) = v
                .iter()
                .find(|x| !(x.is_finite() && **x >= 0.0 && **x <= max))
            {
                return Err(ExperimentError::invalid(
                    field,
                    *x,
                    format!("must be in [0, {max}]"),
                ));
            }
        }
        Ok(())
    }
}

fn overrides(current: Option<f64>, hs: Option<f64>, error: Option<f64>) -> DisturbanceOverrides {
    DisturbanceOverrides {
        current: current.map(|v| CurrentOverrides {
            mean_speed: Some(v),
            speed_max: Some((2.0 * v).max(0.6)),
            ..Default::default()
        }),
        waves: hs.map(|h| WaveOverrides {
            enabled: Some(h > 0.0),
            hs: (h > 0.0).then_some(h),
            tp: (h > 0.0).then(|| disturbances::modified_pm_peak_period(h)),
            ..Default::default()
        }),
        uncertainty: error.map(|e| UncertaintyOverrides {
            hydro_percent: Some(e),
            rigid_percent: Some(e / 4.0),
            ..Default::default()
        }),
    }
}

impl RobustnessStudy {
    /// The study: `sweeps` around `base` (its preset's values; the paper's case 1 under
    /// `paper` by default), n samples from seed S.
    pub fn new(
        base: CaseSpec,
        controllers: Vec<String>,
        seed: u64,
        samples: usize,
        sweeps: &Sweeps,
    ) -> Result<Self, ExperimentError> {
        sweeps.check()?;
        if base.disturbances.is_none() {
            return Err(ExperimentError::Study {
                field: "disturbances".into(),
                message:
                    "the robustness sweeps change a preset's values: choose calm, paper or rough"
                        .into(),
            });
        }
        let mut cases = Vec::new();
        let mut push = |factor: &str, swept: Vec<(String, f64)>, o: DisturbanceOverrides| {
            let mut case = base.clone();
            case.overrides = Some(o);
            let level = swept
                .iter()
                .map(|(k, v)| format!("{k}={v}"))
                .collect::<Vec<_>>()
                .join(",");
            cases.push(NamedCase {
                factor: factor.into(),
                level,
                coordinates: Vec::new(),
                case,
            });
        };
        for &v in &sweeps.current {
            push(
                "current",
                vec![("current".into(), v)],
                overrides(Some(v), None, None),
            );
        }
        for &h in &sweeps.hs {
            push("hs", vec![("hs".into(), h)], overrides(None, Some(h), None));
        }
        for &e in &sweeps.model_error {
            push(
                "model_error",
                vec![("model_error".into(), e)],
                overrides(None, None, Some(e)),
            );
        }
        for &v in &sweeps.grid_current {
            for &e in &sweeps.grid_model_error {
                push(
                    "grid",
                    vec![("current".into(), v), ("model_error".into(), e)],
                    overrides(Some(v), None, Some(e)),
                );
            }
        }
        // Every point's effective current speed, H_s and model error (the preset's where not
        // swept), for the tables and plots.
        for nc in &mut cases {
            let d = nc
                .case
                .disturbance_config(seed)?
                .expect("a preset")
                .resolve()
                .map_err(ExperimentError::Disturbances)?;
            let on = |enabled: bool, v: f64| if enabled { v } else { 0.0 };
            nc.coordinates = vec![
                (
                    "current".into(),
                    on(d.current.enabled, d.current.mean_speed),
                ),
                ("hs".into(), on(d.waves.enabled, d.waves.hs)),
                (
                    "model_error".into(),
                    on(d.uncertainty.enabled, d.uncertainty.hydro_percent),
                ),
            ];
        }
        let s = Self {
            grid: CaseGrid {
                cases,
                controllers,
                seeds: super::table2::Table2Study::consecutive_seeds(seed, samples)?,
                retune: None,
            },
            seed,
        };
        s.grid.validate()?;
        Ok(s)
    }
}

impl Study for RobustnessStudy {
    type Record = GridRecord;

    fn name(&self) -> &'static str {
        "robustness"
    }

    fn config(&self) -> serde_json::Value {
        json!(self)
    }

    delegate_runs_to_grid!(GridRecord);

    fn outputs(&self, records: &[&GridRecord]) -> Result<Vec<OutputFile>, ExperimentError> {
        let mut csv = String::from(
            "sweep,current,hs,model_error,controller,n,mean,worst,failure_rate,saturation_fraction\n",
        );
        let mut md = format!(
            "# Robustness: mean and worst J of eq. (58) over {} samples (paper preset, one value changed)\n\n\
             | sweep | point | {} |\n|---|---|{}\n",
            self.grid.seeds.len(),
            self.grid.controllers.join(" | "),
            "---|".repeat(self.grid.controllers.len())
        );
        let mut points = Vec::new();
        for (c, nc) in self.grid.cases.iter().enumerate() {
            let cells = cell_stats(&self.grid, self.grid.of_case(records, c), self.seed)?;
            let coord = |k: &str| -> String {
                nc.coordinates
                    .iter()
                    .find(|(n, _)| n == k)
                    .map_or(String::new(), |(_, v)| fmt_f64(*v))
            };
            md += &format!("| {} | {} |", nc.factor, nc.level);
            for s in &cells {
                md += &format!(
                    " {:.3} (worst {:.3}{}) |",
                    s.mean,
                    s.worst,
                    if s.failures > 0 {
                        format!(", {} failed", s.failures)
                    } else {
                        String::new()
                    }
                );
                csv += &format!(
                    "{},{},{},{},{},{},{},{},{},{}\n",
                    nc.factor,
                    coord("current"),
                    coord("hs"),
                    coord("model_error"),
                    s.controller,
                    s.n,
                    fmt_f64(s.mean),
                    fmt_f64(s.worst),
                    fmt_f64(s.failures as f64 / s.n as f64),
                    fmt_f64(s.saturation_fraction)
                );
            }
            md.push('\n');
            points.push(
                json!({"sweep": nc.factor, "coordinates": nc.coordinates, "controllers": cells}),
            );
        }
        Ok(vec![
            OutputFile::text("robustness.csv", csv),
            OutputFile::text("robustness.md", md),
            OutputFile::text(
                "summary.json",
                stats_json(&json!({"study": "robustness", "points": points}))?,
            ),
        ])
    }
}
