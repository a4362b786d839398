//! The controller comparison of the paper's Table 2, Fig. 9 and paper eq. (64), with statistics.
//!
//! Every controller with its embedded (tuned) defaults, or the parameters given, on one
//! case over n samples, each realising the disturbances with its own seed (the study uses
//! S, S + 1, …, S + n − 1; the default S = 1 makes the paper's eight samples seeds 1–8,
//! held out from every tuning).
//! The paper's table is the first eight samples; the same statistics over all n (30 by
//! default) show whether its ordering survives more samples. Per baseline B: the
//! enhancement EP = (1 − J̄_first / J̄_B) × 100 % of paper eq. (64), the samples the first
//! controller wins, a paired Wilcoxon signed-rank test, and percentile-bootstrap 95 %
//! intervals of the mean difference J̄_B − J̄_first and of EP (resampling samples, paired).
//! J is split per DOF and into its transient (t < 5 s) and steady parts, beside the effort
//! and chattering that J does not see. `auvlab compare` is the quick form of this study on
//! the same code path ([`Table2Study::evaluate`], [`Table2Study::summary`]).

use super::output::{OutputFile, fmt_f64, opt_f64};
use super::{Study, stats_json};
use crate::ExperimentError;
use crate::closed_loop::RunResult;
use crate::spec::CaseSpec;
use auvlab_stats as st;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::collections::BTreeMap;

/// The four controllers of the paper's Table 2, in its order.
pub const PAPER_CONTROLLERS: [&str; 4] = ["ans", "anfsga", "qpso-mpc", "anfsmc"];

/// The paper's Table 2 per-sample costs (rows: samples 1–8; columns: ANSIGWO, ANFSGA,
/// QPSO-MPC, ANFSMC), as printed: the paper's claim, shown only beside ours, labelled.
pub const PAPER_TABLE2: [[f64; 4]; 8] = [
    [45.0399, 65.3642, 80.1043, 90.1938],
    [45.1300, 65.2405, 79.2539, 89.8726],
    [45.0002, 65.0130, 79.3002, 90.2000],
    [44.9201, 65.2201, 80.1029, 90.3330],
    [45.1030, 64.8013, 80.1102, 89.5649],
    [45.0999, 65.4403, 79.0005, 90.2940],
    [44.9987, 64.9220, 80.2748, 89.1348],
    [45.1155, 65.1110, 80.0192, 90.1935],
];

/// The paper's Table 2 means as printed ("Average" row).
pub const PAPER_TABLE2_MEANS: [f64; 4] = [45.0509, 65.1390, 79.7707, 89.9733];

/// The number of samples of the paper's Table 2.
pub const PAPER_SAMPLES: usize = 8;

/// Bootstrap resamples of every interval.
pub const BOOTSTRAP_RESAMPLES: usize = 10_000;

/// One closed-loop run of the comparison.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Table2Record {
    /// The controller.
    pub controller: String,
    /// The sample number (1-based, as the paper numbers them).
    pub sample: usize,
    /// The disturbance seed.
    pub seed: u64,
    /// Paper eq. (58), or the failure penalty.
    pub cost: f64,
    /// ISE summed over the six DOF.
    pub ise: f64,
    /// IAE summed over the six DOF.
    pub iae: f64,
    /// Mp (%) summed over the six DOF.
    pub mp: f64,
    /// The part of J accumulated before the settling time (5 s).
    pub cost_transient: f64,
    /// The rest of J.
    pub cost_steady: f64,
    /// J per DOF (ISE_j + IAE_j + Mp_j/4), x, y, z, φ, θ, ψ.
    pub cost_dof: [f64; 6],
    /// ∫|τ| dt summed over the axes.
    pub effort: f64,
    /// Total variation of τ summed over the axes.
    pub chattering: f64,
    /// Fraction of steps saturated.
    pub saturation_fraction: f64,
    /// Peak position error after the settling time (m); `None` (an empty CSV field) when
    /// the run has no sample after it.
    pub peak_position_error: Option<f64>,
    /// Peak attitude error after the settling time (rad); `None` as above.
    pub peak_attitude_error: Option<f64>,
    /// The run left the envelope.
    pub diverged: bool,
    /// Wall time of the closed loop (s; not part of the study's files).
    #[serde(skip)]
    pub wall_time_s: f64,
}

impl Table2Record {
    fn of(controller: &str, sample: usize, seed: u64, r: &RunResult) -> Self {
        let m = &r.metrics;
        let cost_dof: [f64; 6] =
            std::array::from_fn(|j| m.ise_dof[j] + m.iae_dof[j] + 0.25 * m.mp_dof[j]);
        let (cost_transient, cost_steady) = (m.cost_transient, m.cost_steady);
        Self {
            controller: controller.to_string(),
            sample,
            seed,
            cost: r.cost(),
            ise: m.ise,
            iae: m.iae,
            mp: m.mp,
            cost_transient,
            cost_steady,
            cost_dof,
            effort: m.effort,
            chattering: m.chattering,
            saturation_fraction: m.saturation_fraction,
            peak_position_error: m
                .peak_error
                .map(|p| p[..3].iter().fold(0.0_f64, |a, &b| a.max(b))),
            peak_attitude_error: m
                .peak_error
                .map(|p| p[3..].iter().fold(0.0_f64, |a, &b| a.max(b))),
            diverged: r.diverged,
            wall_time_s: r.wall_time_s,
        }
    }
}

/// The comparison: controllers × samples on one case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Table2Study {
    /// Controllers; the first is the one whose enhancement over the others is reported.
    pub controllers: Vec<String>,
    /// Parameter tables by controller (a controller not listed runs its defaults).
    pub params: BTreeMap<String, toml::Table>,
    /// The case but its seed.
    pub case: CaseSpec,
    /// The samples' disturbance seeds (the study: S, S + 1, …, S + n − 1).
    pub seeds: Vec<u64>,
}

impl Table2Study {
    /// The comparison, checked: at least one controller and sample, no name twice, every
    /// controller buildable with its parameters on the case.
    pub fn new(
        controllers: Vec<String>,
        params: BTreeMap<String, toml::Table>,
        case: CaseSpec,
        seeds: Vec<u64>,
    ) -> Result<Self, ExperimentError> {
        if controllers.is_empty() {
            return Err(ExperimentError::Study {
                field: "controllers".into(),
                message: "needs at least one controller".into(),
            });
        }
        for (i, c) in controllers.iter().enumerate() {
            if controllers[..i].contains(c) {
                return Err(ExperimentError::Study {
                    field: "controllers".into(),
                    message: format!("{c:?} is listed twice"),
                });
            }
        }
        for name in params.keys() {
            if !controllers.contains(name) {
                return Err(ExperimentError::Study {
                    field: "params".into(),
                    message: format!("parameters for {name:?}, which is not among the controllers"),
                });
            }
        }
        if seeds.is_empty() || (seeds.len() < 2 && controllers.len() > 1) {
            return Err(ExperimentError::Study {
                field: "seeds".into(),
                message: format!(
                    "needs at least {} samples, got {} (the paired statistics of several \
                     controllers need two)",
                    if controllers.len() > 1 { 2 } else { 1 },
                    seeds.len()
                ),
            });
        }
        for (i, k) in seeds.iter().enumerate() {
            if seeds[..i].contains(k) {
                return Err(ExperimentError::Study {
                    field: "seeds".into(),
                    message: format!("seed {k} is listed twice (each sample needs its own seed)"),
                });
            }
        }
        let s = Self {
            controllers,
            params,
            case,
            seeds,
        };
        let probe = s.case.build(s.seeds[0])?;
        for c in &s.controllers {
            probe.controller(c, s.params.get(c))?;
        }
        Ok(s)
    }

    /// Whether the paper's Table 2 numbers may stand beside ours: its case, its controllers
    /// with their shipped defaults.
    pub fn is_papers_case(&self) -> bool {
        self.case.is_papers_case() && self.params.is_empty()
    }

    /// The seeds S, S + 1, …, S + n − 1 of the study's n samples from master seed S.
    pub fn consecutive_seeds(seed: u64, samples: usize) -> Result<Vec<u64>, ExperimentError> {
        if seed.checked_add(samples as u64).is_none() {
            return Err(ExperimentError::invalid(
                "seed",
                seed as f64,
                "seed + samples must fit in 64 bits",
            ));
        }
        Ok((0..samples as u64).map(|k| seed + k).collect())
    }

    /// Samples n.
    pub fn samples(&self) -> usize {
        self.seeds.len()
    }

    /// The seed of sample index k.
    pub fn sample_seed(&self, k: usize) -> u64 {
        self.seeds[k]
    }

    /// Run i (controller-major).
    fn at(&self, i: usize) -> (usize, usize) {
        (i / self.samples(), i % self.samples())
    }

    /// Every run, in index order, in parallel (the in-memory path of `auvlab compare`).
    pub fn evaluate(&self) -> Result<Vec<Table2Record>, ExperimentError> {
        (0..self.runs())
            .into_par_iter()
            .map(|i| self.run(i))
            .collect()
    }

    /// The statistics of a complete set of records.
    pub fn summary(&self, records: &[&Table2Record]) -> Result<Table2Summary, ExperimentError> {
        let n = self.samples();
        let costs = |c: usize, m: usize| -> Vec<f64> {
            records[c * n..c * n + m].iter().map(|r| r.cost).collect()
        };
        let mut views = Vec::new();
        let mut sizes = vec![n.min(PAPER_SAMPLES)];
        if n > PAPER_SAMPLES {
            sizes.push(n);
        }
        for &m in &sizes {
            let first = costs(0, m);
            let controllers = (0..self.controllers.len())
                .map(|c| {
                    let rs = &records[c * n..c * n + m];
                    let v = costs(c, m);
                    let d = st::describe(&v)?;
                    let mean_of = |f: &dyn Fn(&Table2Record) -> f64| {
                        rs.iter().map(|r| f(r)).sum::<f64>() / m as f64
                    };
                    let comparison = if c == 0 {
                        None
                    } else {
                        Some(self.versus(&first, &v, c)?)
                    };
                    let paper_col = PAPER_CONTROLLERS
                        .iter()
                        .position(|p| *p == self.controllers[c]);
                    let paper = self.is_papers_case() && m == PAPER_SAMPLES;
                    Ok(ControllerStats {
                        controller: self.controllers[c].clone(),
                        cost: d,
                        diverged: rs.iter().filter(|r| r.diverged).count(),
                        cost_transient: mean_of(&|r| r.cost_transient),
                        cost_steady: mean_of(&|r| r.cost_steady),
                        cost_dof: std::array::from_fn(|j| mean_of(&|r| r.cost_dof[j])),
                        effort: mean_of(&|r| r.effort),
                        chattering: mean_of(&|r| r.chattering),
                        saturation_fraction: mean_of(&|r| r.saturation_fraction),
                        versus_first: comparison,
                        paper_mean: paper_col.filter(|_| paper).map(|j| PAPER_TABLE2_MEANS[j]),
                    })
                })
                .collect::<Result<Vec<_>, ExperimentError>>()?;
            views.push(Table2View {
                samples: m,
                controllers,
            });
        }
        Ok(Table2Summary {
            first: self.controllers[0].clone(),
            seeds: self.seeds.clone(),
            papers_case: self.is_papers_case(),
            views,
        })
    }

    /// The first controller against controller c on the same samples.
    fn versus(&self, first: &[f64], other: &[f64], c: usize) -> Result<Versus, ExperimentError> {
        let m = first.len();
        // The bootstrap's seed depends only on the comparison (first seed, controller, view).
        let seed = metaheuristics::rng::derive_seed(self.seeds[0], (c as u64) << 32 | m as u64);
        let diff = st::bootstrap_paired_ci(
            first,
            other,
            0.95,
            BOOTSTRAP_RESAMPLES,
            seed,
            st::mean_difference,
        )?;
        let ep = st::bootstrap_paired_ci(
            first,
            other,
            0.95,
            BOOTSTRAP_RESAMPLES,
            seed ^ 1,
            st::enhancement_percent,
        )?;
        let wilcoxon = if m >= 2 && first.iter().zip(other).any(|(a, b)| a != b) {
            Some(st::wilcoxon_signed_rank(first, other)?)
        } else {
            None
        };
        let paper = self.is_papers_case() && m == PAPER_SAMPLES;
        let paper_ep = match (
            PAPER_CONTROLLERS
                .iter()
                .position(|p| *p == self.controllers[0]),
            PAPER_CONTROLLERS
                .iter()
                .position(|p| *p == self.controllers[c]),
        ) {
            (Some(a), Some(b)) if paper => {
                Some((1.0 - PAPER_TABLE2_MEANS[a] / PAPER_TABLE2_MEANS[b]) * 100.0)
            }
            _ => None,
        };
        Ok(Versus {
            enhancement_percent: st::enhancement_percent(first, other),
            enhancement_ci: ep,
            mean_difference_ci: diff,
            first_wins: first.iter().zip(other).filter(|(a, b)| a < b).count(),
            wilcoxon,
            paper_enhancement_percent: paper_ep,
        })
    }
}

/// The first controller against one other, on the same samples.
#[derive(Debug, Clone, Serialize)]
pub struct Versus {
    /// EP of paper eq. (64) of the first controller over this one (%), from our means.
    pub enhancement_percent: f64,
    /// Its percentile-bootstrap 95 % interval (samples resampled, paired).
    pub enhancement_ci: st::Interval,
    /// Mean difference J̄_this − J̄_first with its 95 % interval (positive: first is better).
    pub mean_difference_ci: st::Interval,
    /// Samples on which the first controller costs less.
    pub first_wins: usize,
    /// Paired Wilcoxon signed-rank test of the costs (none when every pair is equal).
    pub wilcoxon: Option<st::TestResult>,
    /// The paper's EP over this controller (%), from its printed means (its case only).
    pub paper_enhancement_percent: Option<f64>,
}

/// One controller over the samples of a view.
#[derive(Debug, Clone, Serialize)]
pub struct ControllerStats {
    /// The controller.
    pub controller: String,
    /// Mean, sd, median, quartiles of J.
    pub cost: st::Describe,
    /// Runs that left the envelope.
    pub diverged: usize,
    /// Mean transient part of J (t < 5 s).
    pub cost_transient: f64,
    /// Mean steady part of J.
    pub cost_steady: f64,
    /// Mean J per DOF.
    pub cost_dof: [f64; 6],
    /// Mean effort.
    pub effort: f64,
    /// Mean chattering.
    pub chattering: f64,
    /// Mean saturation fraction.
    pub saturation_fraction: f64,
    /// Against the first controller (none for the first).
    pub versus_first: Option<Versus>,
    /// The paper's Table 2 mean (its case and eight samples only).
    pub paper_mean: Option<f64>,
}

/// The statistics over the first `samples` samples.
#[derive(Debug, Clone, Serialize)]
pub struct Table2View {
    /// Samples in this view (8: the paper's table; n: all).
    pub samples: usize,
    /// Per controller, in the study's order.
    pub controllers: Vec<ControllerStats>,
}

/// The comparison's statistics.
#[derive(Debug, Clone, Serialize)]
pub struct Table2Summary {
    /// The controller whose enhancement is reported.
    pub first: String,
    /// The samples' seeds.
    pub seeds: Vec<u64>,
    /// The paper's numbers are shown (its case and controllers' defaults).
    pub papers_case: bool,
    /// The paper's eight samples, then all samples (when more).
    pub views: Vec<Table2View>,
}

const RUNS_HEADER: &str = "run,controller,sample,seed,cost,ise,iae,mp,cost_transient,cost_steady,cost_x,cost_y,cost_z,cost_phi,cost_theta,cost_psi,effort,chattering,saturation_fraction,peak_position_error,peak_attitude_error,diverged\n";

/// `runs.csv` rows of Table 2 records.
pub fn runs_csv(records: &[(usize, &Table2Record)]) -> String {
    let mut s = String::from(RUNS_HEADER);
    for (i, r) in records {
        s += &format!("{i},{},{},{}", r.controller, r.sample, r.seed);
        for v in [r.cost, r.ise, r.iae, r.mp, r.cost_transient, r.cost_steady]
            .iter()
            .chain(&r.cost_dof)
            .chain(&[r.effort, r.chattering, r.saturation_fraction])
        {
            s.push(',');
            s.push_str(&fmt_f64(*v));
        }
        for v in [r.peak_position_error, r.peak_attitude_error] {
            s.push(',');
            s.push_str(&opt_f64(v));
        }
        s += &format!(",{}\n", r.diverged);
    }
    s
}

impl Study for Table2Study {
    type Record = Table2Record;

    fn name(&self) -> &'static str {
        "table2"
    }

    fn config(&self) -> serde_json::Value {
        json!({
            "controllers": self.controllers, "params": self.params, "case": self.case,
            "seeds": self.seeds,
            "bootstrap_resamples": BOOTSTRAP_RESAMPLES,
        })
    }

    fn runs(&self) -> usize {
        self.controllers.len() * self.samples()
    }

    fn key(&self, i: usize) -> serde_json::Value {
        let (c, k) = self.at(i);
        let name = &self.controllers[c];
        json!({
            "kind": "table2-run", "case": self.case, "controller": name,
            "params": self.params.get(name), "seed": self.sample_seed(k),
        })
    }

    fn run(&self, i: usize) -> Result<Table2Record, ExperimentError> {
        let (c, k) = self.at(i);
        let name = &self.controllers[c];
        let seed = self.sample_seed(k);
        let r = self
            .case
            .build(seed)?
            .evaluate(name, self.params.get(name))?;
        Ok(Table2Record::of(name, k + 1, seed, &r))
    }

    fn runs_csv(&self, records: &[(usize, &Table2Record)]) -> String {
        runs_csv(records)
    }

    fn outputs(&self, records: &[&Table2Record]) -> Result<Vec<OutputFile>, ExperimentError> {
        let summary = self.summary(records)?;
        let n = self.samples();
        let m = n.min(PAPER_SAMPLES);
        let paper = self.is_papers_case() && m == PAPER_SAMPLES;
        let paper_col = |name: &str| {
            PAPER_CONTROLLERS
                .iter()
                .position(|p| *p == name)
                .filter(|_| paper)
        };
        // table2.*: the paper's layout, the first eight samples, ours then the paper's.
        let mut csv = String::from("sample,seed");
        let mut md = String::from("| sample | seed |");
        let mut rule = String::from("|---|---|");
        for c in &self.controllers {
            csv += &format!(",{c}");
            md += &format!(" {c} |");
            rule += "---|";
        }
        for c in &self.controllers {
            if paper_col(c).is_some() {
                csv += &format!(",paper_{c}");
                md += &format!(" paper {c} |");
                rule += "---|";
            }
        }
        csv.push('\n');
        md = format!(
            "# Table 2: cost J of eq. (58) per sample ({} on {}, disturbances {})\n\n{md}\n{rule}\n",
            self.controllers.join(", "),
            self.case.trajectory,
            self.case.disturbances.map_or("none", |p| p.name())
        );
        for k in 0..m {
            csv += &format!("{},{}", k + 1, self.sample_seed(k));
            md += &format!("| {} | {} |", k + 1, self.sample_seed(k));
            for c in 0..self.controllers.len() {
                let v = records[c * n + k].cost;
                csv += &format!(",{}", fmt_f64(v));
                md += &format!(" {v:.4} |");
            }
            for c in &self.controllers {
                if let Some(j) = paper_col(c) {
                    csv += &format!(",{}", PAPER_TABLE2[k][j]);
                    md += &format!(" {:.4} |", PAPER_TABLE2[k][j]);
                }
            }
            csv.push('\n');
            md.push('\n');
        }
        let view = &summary.views[0];
        for (label, f) in [
            (
                "mean",
                (|d: &st::Describe| d.mean) as fn(&st::Describe) -> f64,
            ),
            ("sd", |d| d.sd),
            ("median", |d| d.median),
        ] {
            csv += &format!("{label},");
            md += &format!("| **{label}** | |");
            for c in &view.controllers {
                let v = f(&c.cost);
                csv += &format!(",{}", fmt_f64(v));
                md += &format!(" {v:.4} |");
            }
            for c in &self.controllers {
                if let Some(j) = paper_col(c) {
                    let col: Vec<f64> = PAPER_TABLE2.iter().map(|row| row[j]).collect();
                    let d = st::describe(&col)?;
                    // The mean row shows the paper's printed average.
                    let v = if label == "mean" {
                        PAPER_TABLE2_MEANS[j]
                    } else {
                        f(&d)
                    };
                    csv += &format!(",{v}");
                    md += &format!(" {v:.4} |");
                }
            }
            csv.push('\n');
            md.push('\n');
        }
        md += &self.enhancement_markdown(&summary);
        if paper {
            md += "\nThe paper columns are its printed Table 2 and eq. (64) (its claims, not our \
                   computation); its absolute level rests on unpublished choices \
                   (docs/studies.md), so compare rankings and EP, not J.\n";
        }
        let mut stats = String::from(
            "samples,controller,mean_first,mean,mean_difference,difference_low,difference_high,enhancement_percent,enhancement_low,enhancement_high,first_wins,wilcoxon_statistic,wilcoxon_p,wilcoxon_method,paper_enhancement_percent\n",
        );
        let mut decomposition = String::from(
            "samples,controller,mean,cost_transient,cost_steady,transient_share,cost_x,cost_y,cost_z,cost_phi,cost_theta,cost_psi,effort,chattering,saturation_fraction,diverged\n",
        );
        for v in &summary.views {
            let mean_first = v.controllers[0].cost.mean;
            for c in &v.controllers {
                decomposition += &format!(
                    "{},{},{},{},{},{}",
                    v.samples,
                    c.controller,
                    fmt_f64(c.cost.mean),
                    fmt_f64(c.cost_transient),
                    fmt_f64(c.cost_steady),
                    fmt_f64(c.cost_transient / c.cost.mean)
                );
                for x in c
                    .cost_dof
                    .iter()
                    .chain(&[c.effort, c.chattering, c.saturation_fraction])
                {
                    decomposition += &format!(",{}", fmt_f64(*x));
                }
                decomposition += &format!(",{}\n", c.diverged);
                let Some(vs) = &c.versus_first else { continue };
                let (ws, wp, wm) = vs.wilcoxon.as_ref().map_or(
                    (String::new(), String::new(), String::new()),
                    // (+ 0.0 turns a −0 statistic into 0)
                    |w| {
                        (
                            fmt_f64(w.statistic + 0.0),
                            fmt_f64(w.p_value),
                            format!("{:?}", w.method).to_lowercase(),
                        )
                    },
                );
                stats += &format!(
                    "{},{},{},{},{},{},{},{},{},{},{},{ws},{wp},{wm},{}\n",
                    v.samples,
                    c.controller,
                    fmt_f64(mean_first),
                    fmt_f64(c.cost.mean),
                    fmt_f64(vs.mean_difference_ci.estimate),
                    fmt_f64(vs.mean_difference_ci.low),
                    fmt_f64(vs.mean_difference_ci.high),
                    fmt_f64(vs.enhancement_percent),
                    fmt_f64(vs.enhancement_ci.low),
                    fmt_f64(vs.enhancement_ci.high),
                    vs.first_wins,
                    vs.paper_enhancement_percent.map_or(String::new(), fmt_f64)
                );
            }
        }
        Ok(vec![
            OutputFile::text("table2.csv", csv),
            OutputFile::text("table2.md", md),
            OutputFile::text("table2_stats.csv", stats),
            OutputFile::text("decomposition.csv", decomposition),
            OutputFile::text(
                "summary.json",
                stats_json(&serde_json::to_value(&summary).map_err(|e| {
                    ExperimentError::Study {
                        field: "summary".into(),
                        message: e.to_string(),
                    }
                })?)?,
            ),
        ])
    }
}

impl Table2Study {
    fn enhancement_markdown(&self, summary: &Table2Summary) -> String {
        let mut md = String::new();
        for v in &summary.views {
            md += &format!(
                "\n## {} over each controller, {} samples (eq. 64)\n\n\
                 | controller | mean J | EP (%) | EP 95 % CI | mean diff. 95 % CI | {} wins | Wilcoxon p | transient share | paper EP (%) |\n\
                 |---|---|---|---|---|---|---|---|---|\n",
                summary.first, v.samples, summary.first
            );
            for c in &v.controllers {
                let share = c.cost_transient / c.cost.mean * 100.0;
                match &c.versus_first {
                    None => {
                        md += &format!(
                            "| {} | {:.4} | — | — | — | — | — | {share:.1} % | — |\n",
                            c.controller, c.cost.mean
                        )
                    }
                    Some(vs) => {
                        md += &format!(
                            "| {} | {:.4} | {:.2} | [{:.2}, {:.2}] | [{:.4}, {:.4}] | {}/{} | {} | {share:.1} % | {} |\n",
                            c.controller,
                            c.cost.mean,
                            vs.enhancement_percent,
                            vs.enhancement_ci.low,
                            vs.enhancement_ci.high,
                            vs.mean_difference_ci.low,
                            vs.mean_difference_ci.high,
                            vs.first_wins,
                            v.samples,
                            vs.wilcoxon
                                .as_ref()
                                .map_or("—".into(), |w| format!("{:.3e}", w.p_value)),
                            vs.paper_enhancement_percent
                                .map_or("—".into(), |p| format!("{p:.4}")),
                        )
                    }
                }
            }
        }
        md
    }
}
