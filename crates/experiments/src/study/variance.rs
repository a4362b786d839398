//! The tuning-variance study: does the ANSIGWO–ANFSGA ordering survive the optimiser's seed?
//!
//! Each shipped default (ANS tuned by IGWO, ANFSGA tuned by GA) comes from one tuning run
//! (optimiser seed 0). This study repeats that exact tuning protocol — same budget, same
//! tuning cases (the mean of paper eq. (58) over the case seeds 101–104), the hand-set warm start —
//! with K optimiser seeds S, S + 1, …, S + K − 1 (default S = 0, so tuning seed 0 reproduces
//! the shipped file) and evaluates every result on the held-out Table 2 seeds 1–8. Tuning seed
//! k of ANS is paired with tuning seed k of ANFSGA: a Wilcoxon signed-rank test and a paired
//! bootstrap of paper eq. (64)'s enhancement say whether the ordering is a property of the
//! controllers or of one tuning run.

use super::output::{OutputFile, fmt_f64};
use super::tuning::HELDOUT_SEEDS;
use super::{Study, stats_json};
use crate::ExperimentError;
use crate::spec::CaseSpec;
use crate::tuning::mean_cost;
use auvlab_stats as st;
use disturbances::Preset;
use metaheuristics::study::Algorithm;
use serde::{Deserialize, Serialize};
use serde_json::json;

/// The case seeds the shipped defaults were tuned on.
pub const SHIPPED_TUNING_SEEDS: [u64; 4] = [101, 102, 103, 104];

/// One tuned controller of the study: the controller and its optimiser.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Tuned {
    /// The controller (`ans`, `anfsga`).
    pub controller: String,
    /// Its optimiser.
    pub algorithm: Algorithm,
}

/// The study's settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VarianceStudy {
    /// The tuned controllers (the first is the one whose enhancement is reported).
    pub tuned: Vec<Tuned>,
    /// The tuning and evaluation case but its seed.
    pub case: CaseSpec,
    /// The tuning cases' seeds (the cost is the mean over them).
    pub tuning_case_seeds: Vec<u64>,
    /// The held-out seeds.
    pub heldout_seeds: Vec<u64>,
    /// Population N.
    pub population: usize,
    /// Iterations T.
    pub iterations: usize,
    /// First optimiser seed S.
    pub seed: u64,
    /// Optimiser seeds K.
    pub tuning_seeds: usize,
    /// The hand-set vector is one agent of the initial population (as for the shipped
    /// defaults).
    pub warm_start: bool,
}

impl VarianceStudy {
    /// The shipped defaults' protocol (ANS by IGWO, ANFSGA by GA, N = 25, T = 370, case seeds
    /// 101–104, warm start) with `k` optimiser seeds from `seed`.
    pub fn shipped(seed: u64, k: usize) -> Self {
        Self {
            tuned: vec![
                Tuned {
                    controller: "ans".into(),
                    algorithm: Algorithm::Igwo,
                },
                Tuned {
                    controller: "anfsga".into(),
                    algorithm: Algorithm::Ga,
                },
            ],
            case: CaseSpec::standard("paper", Some(Preset::Paper)),
            tuning_case_seeds: SHIPPED_TUNING_SEEDS.to_vec(),
            heldout_seeds: HELDOUT_SEEDS.to_vec(),
            population: 25,
            iterations: 370,
            seed,
            tuning_seeds: k,
            warm_start: true,
        }
    }

    /// Checks the settings (names, budgets, seeds).
    pub fn validate(&self) -> Result<(), ExperimentError> {
        if self.tuned.is_empty() || self.tuning_seeds == 0 {
            return Err(ExperimentError::Study {
                field: "tuning-seeds".into(),
                message: "needs at least one controller and one tuning seed".into(),
            });
        }
        if self.iterations == 0 {
            return Err(ExperimentError::invalid("iters", 0.0, "must be at least 1"));
        }
        if self.tuning_case_seeds.is_empty() || self.heldout_seeds.is_empty() {
            return Err(ExperimentError::Study {
                field: "seeds".into(),
                message: "needs tuning and held-out seeds".into(),
            });
        }
        if self.seed.checked_add(self.tuning_seeds as u64).is_none() {
            return Err(ExperimentError::invalid(
                "seed",
                self.seed as f64,
                "seed + tuning seeds must fit in 64 bits",
            ));
        }
        let case = self.case.build(self.heldout_seeds[0])?;
        for t in &self.tuned {
            crate::controllers::TunableSpace::of(&t.controller)?;
            case.controller(&t.controller, None)?;
            super::tuning::check_population("pop", t.algorithm, self.population)?;
        }
        Ok(())
    }

    fn at(&self, i: usize) -> (&Tuned, u64) {
        (
            &self.tuned[i / self.tuning_seeds],
            self.seed + (i % self.tuning_seeds) as u64,
        )
    }

    /// The `auvlab tune` command of run i.
    fn command(&self, t: &Tuned, seed: u64) -> String {
        let seeds: Vec<String> = self.tuning_case_seeds.iter().map(u64::to_string).collect();
        format!(
            "auvlab tune --controller {} --algorithm {} --pop {} --iters {} --seed {seed} --case-seeds {} {}{} --out run.toml",
            t.controller,
            t.algorithm.name(),
            self.population,
            self.iterations,
            seeds.join(","),
            self.case.flags().join(" "),
            if self.warm_start {
                ""
            } else {
                " --no-warm-start"
            }
        )
    }
}

/// One tuning run and its held-out evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VarianceRecord {
    /// The controller.
    pub controller: String,
    /// The optimiser.
    pub algorithm: String,
    /// The optimiser's seed.
    pub tuning_seed: u64,
    /// The tuning cost (mean over the tuning case seeds).
    pub cost: f64,
    /// Mean cost over the held-out seeds.
    pub heldout_cost: f64,
    /// The held-out costs.
    pub heldout_costs: Vec<f64>,
    /// The tuned parameters, decoded, in the controller's order.
    pub params: Vec<f64>,
    /// The `auvlab tune` command of this run.
    pub command: String,
}

impl Study for VarianceStudy {
    type Record = VarianceRecord;

    fn name(&self) -> &'static str {
        "tuning-variance"
    }

    fn config(&self) -> serde_json::Value {
        json!(self)
    }

    fn runs(&self) -> usize {
        self.tuned.len() * self.tuning_seeds
    }

    fn key(&self, i: usize) -> serde_json::Value {
        let (t, seed) = self.at(i);
        json!({
            "kind": "tuning-variance-run", "tuned": t, "seed": seed, "case": self.case,
            "tuning_case_seeds": self.tuning_case_seeds, "heldout_seeds": self.heldout_seeds,
            "population": self.population, "iterations": self.iterations,
            "warm_start": self.warm_start,
        })
    }

    fn run(&self, i: usize) -> Result<VarianceRecord, ExperimentError> {
        let (t, seed) = self.at(i);
        let cases = self
            .tuning_case_seeds
            .iter()
            .map(|&s| self.case.build(s))
            .collect::<Result<Vec<_>, _>>()?;
        let report = super::tune_run(
            &cases,
            &t.controller,
            t.algorithm,
            self.population,
            self.iterations,
            seed,
            self.warm_start,
        )?;
        let held = self
            .heldout_seeds
            .iter()
            .map(|&s| {
                self.case
                    .build(s)?
                    .evaluate(&t.controller, Some(&report.params))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let space = crate::controllers::TunableSpace::of(&t.controller)?;
        Ok(VarianceRecord {
            controller: t.controller.clone(),
            algorithm: t.algorithm.name().into(),
            tuning_seed: seed,
            cost: report.cost,
            heldout_cost: mean_cost(&held),
            heldout_costs: held.iter().map(|r| r.cost()).collect(),
            params: space.values(&report.params)?,
            command: self.command(t, seed),
        })
    }

    fn runs_csv(&self, records: &[(usize, &VarianceRecord)]) -> String {
        let mut s =
            String::from("run,controller,algorithm,tuning_seed,seed,cost,heldout_cost,command\n");
        for (i, r) in records {
            s += &format!(
                "{i},{},{},{},{},{},{},{}\n",
                r.controller,
                r.algorithm,
                r.tuning_seed,
                r.tuning_seed,
                fmt_f64(r.cost),
                fmt_f64(r.heldout_cost),
                super::output::csv_field(&r.command)
            );
        }
        s
    }

    fn outputs(&self, records: &[&VarianceRecord]) -> Result<Vec<OutputFile>, ExperimentError> {
        let k = self.tuning_seeds;
        let held = |c: usize| -> Vec<f64> {
            records[c * k..(c + 1) * k]
                .iter()
                .map(|r| r.heldout_cost)
                .collect()
        };
        let mut per = Vec::new();
        let mut md = format!(
            "# Tuning variance: held-out J (mean over seeds {:?}) of {} tuning seeds per controller\n\n\
             | controller | optimiser | mean | sd | median | min | max |\n|---|---|---|---|---|---|---|\n",
            self.heldout_seeds, k
        );
        for (c, t) in self.tuned.iter().enumerate() {
            let d = st::describe(&held(c))?;
            md += &format!(
                "| {} | {} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} |\n",
                t.controller,
                t.algorithm.name(),
                d.mean,
                d.sd,
                d.median,
                d.min,
                d.max
            );
            per.push(
                json!({"controller": t.controller, "algorithm": t.algorithm.name(), "heldout": d}),
            );
        }
        let mut pairs = Vec::new();
        let first = held(0);
        for (c, t) in self.tuned.iter().enumerate().skip(1) {
            let other = held(c);
            let wins = first.iter().zip(&other).filter(|(a, b)| a < b).count();
            let ep = st::enhancement_percent(&first, &other);
            let seed = metaheuristics::rng::derive_seed(self.seed, c as u64);
            let ci = if k >= 2 {
                Some(st::bootstrap_paired_ci(
                    &first,
                    &other,
                    0.95,
                    super::table2::BOOTSTRAP_RESAMPLES,
                    seed,
                    st::enhancement_percent,
                )?)
            } else {
                None
            };
            let w = if k >= 2 && first.iter().zip(&other).any(|(a, b)| a != b) {
                Some(st::wilcoxon_signed_rank(&first, &other)?)
            } else {
                None
            };
            let verdict = if wins == k {
                format!(
                    "{} is better on every tuning seed",
                    self.tuned[0].controller
                )
            } else if wins == 0 {
                format!("{} is better on every tuning seed", t.controller)
            } else {
                format!(
                    "the ordering depends on the tuning seed ({} better on {wins} of {k})",
                    self.tuned[0].controller
                )
            };
            md += &format!(
                "\n{} over {}: EP of eq. (64) on the mean held-out J {ep:.2} %{}; {} wins {wins} of {k} paired tuning seeds{}. {verdict}.\n",
                self.tuned[0].controller,
                t.controller,
                ci.as_ref().map_or(String::new(), |c| format!(
                    " (95 % CI [{:.2}, {:.2}] %)",
                    c.low, c.high
                )),
                self.tuned[0].controller,
                w.as_ref().map_or(String::new(), |w| format!(
                    ", Wilcoxon p = {:.3e}",
                    w.p_value
                )),
            );
            pairs.push(json!({
                "first": self.tuned[0].controller, "other": t.controller,
                "enhancement_percent": ep, "enhancement_ci": ci, "first_wins": wins,
                "pairs": k, "wilcoxon": w, "verdict": verdict,
            }));
        }
        Ok(vec![
            OutputFile::text("tuning_variance.md", md),
            OutputFile::text(
                "summary.json",
                stats_json(
                    &json!({"study": "tuning-variance", "controllers": per, "paired": pairs}),
                )?,
            ),
        ])
    }
}
