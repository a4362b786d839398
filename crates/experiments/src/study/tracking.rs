//! The tracking study of the paper's Figs. 5–8: every controller on every trajectory
//! (`paper`: Figs. 5 and 6; `straight`: Fig. 7; `spiral`, paper eqs. (62)–(63): Fig. 8) under one
//! disturbance realisation (seed S), each run's time series in the `trajectory.csv` format
//! of `auvlab track` and its `summary.json` (`DIR/<trajectory>/<controller>/`), and a table
//! of the costs by trajectory with each trajectory's ranking.

use super::output::{OutputFile, fmt_f64};
use super::{Study, stats_json};
use crate::closed_loop::TraceRecorder;
use crate::spec::CaseSpec;
use crate::{ExperimentError, controllers};
use serde::{Deserialize, Serialize};
use serde_json::json;

/// One run: its summary (the settings and every metric, as `auvlab track` writes them, wall
/// time left out so the file is reproducible) and its time series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackingRecord {
    /// The controller.
    pub controller: String,
    /// The trajectory.
    pub trajectory: String,
    /// The disturbance seed.
    pub seed: u64,
    /// Paper eq. (58) or the failure penalty.
    pub cost: f64,
    /// Left the envelope.
    pub diverged: bool,
    /// `summary.json`.
    pub summary: serde_json::Value,
    /// `trajectory.csv`.
    pub csv: String,
}

/// Controllers × trajectories (index = trajectory-major: t · C + c).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackingStudy {
    /// Controllers (their embedded defaults).
    pub controllers: Vec<String>,
    /// Trajectories.
    pub trajectories: Vec<String>,
    /// Every loop setting but the trajectory (disturbances, step, limits, vehicle, protocol).
    pub base: CaseSpec,
    /// The disturbance seed of every run.
    pub seed: u64,
}

impl TrackingStudy {
    /// The study, checked (names known, none twice).
    pub fn new(
        controllers: Vec<String>,
        trajectories: Vec<String>,
        base: CaseSpec,
        seed: u64,
    ) -> Result<Self, ExperimentError> {
        for (field, v) in [
            ("controllers", &controllers),
            ("trajectories", &trajectories),
        ] {
            if v.is_empty() {
                return Err(ExperimentError::Study {
                    field: field.into(),
                    message: "needs at least one name".into(),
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
        }
        let s = Self {
            controllers,
            trajectories,
            base,
            seed,
        };
        for t in &s.trajectories {
            let case = s.spec(t).build(seed)?;
            for c in &s.controllers {
                case.controller(c, None)?;
            }
        }
        Ok(s)
    }

    fn spec(&self, trajectory: &str) -> CaseSpec {
        CaseSpec {
            trajectory: trajectory.to_string(),
            ..self.base.clone()
        }
    }

    fn at(&self, i: usize) -> (&str, &str) {
        let c = self.controllers.len();
        (&self.trajectories[i / c], &self.controllers[i % c])
    }
}

impl Study for TrackingStudy {
    type Record = TrackingRecord;

    fn name(&self) -> &'static str {
        "tracking"
    }

    fn config(&self) -> serde_json::Value {
        json!(self)
    }

    fn runs(&self) -> usize {
        self.controllers.len() * self.trajectories.len()
    }

    fn key(&self, i: usize) -> serde_json::Value {
        let (t, c) = self.at(i);
        json!({"kind": "tracking-run", "case": self.spec(t), "controller": c, "seed": self.seed})
    }

    fn run(&self, i: usize) -> Result<TrackingRecord, ExperimentError> {
        let (t, c) = self.at(i);
        let case = self.spec(t).build(self.seed)?;
        let mut ctl = case.controller(c, None)?;
        let mut trace = TraceRecorder::default();
        let r = case.run(ctl.as_mut(), &mut trace)?;
        let s = &case.settings;
        // The keys of `auvlab track`'s summary.json (infinite limits as null).
        let mut summary = json!({
            "controller": c,
            "trajectory": t,
            "disturbances": case.preset_name(),
            "seed": self.seed,
            "step": s.step,
            "duration": s.duration,
            "tau_max": case.tau_max.iter().copied().collect::<Vec<f64>>(),
            "params": controllers::resolved_params(c, None)?,
            "params_file": null,
            "vehicle": self.base.vehicle.as_deref().unwrap_or("prestero"),
            "sampling": s.sampling,
            "prefilter_tau": case.reference.prefilter().tau(),
            "start": self.base.protocol.start,
            "control_period": s.control_period(),
            "initial_eta": s.initial.eta.iter().copied().collect::<Vec<f64>>(),
            "initial_nu": s.initial.nu.iter().copied().collect::<Vec<f64>>(),
        });
        let result = serde_json::to_value(&r).map_err(|e| ExperimentError::Study {
            field: "summary".into(),
            message: e.to_string(),
        })?;
        if let (Some(m), Some(res)) = (summary.as_object_mut(), result.as_object()) {
            for (k, v) in res {
                if k != "wall_time_s" {
                    m.insert(k.clone(), v.clone());
                }
            }
        }
        Ok(TrackingRecord {
            controller: c.to_string(),
            trajectory: t.to_string(),
            seed: self.seed,
            cost: r.cost(),
            diverged: r.diverged,
            summary,
            csv: trace.to_csv(fmt_f64),
        })
    }

    fn runs_csv(&self, records: &[(usize, &TrackingRecord)]) -> String {
        let mut s = String::from("run,trajectory,controller,sample,seed,cost,diverged\n");
        for (i, r) in records {
            s += &format!(
                "{i},{},{},1,{},{},{}\n",
                r.trajectory,
                r.controller,
                r.seed,
                fmt_f64(r.cost),
                r.diverged
            );
        }
        s
    }

    fn outputs(&self, records: &[&TrackingRecord]) -> Result<Vec<OutputFile>, ExperimentError> {
        let mut files = Vec::new();
        let mut md = format!(
            "# Tracking (Figs. 5–8): cost J of eq. (58), disturbances {}, seed {}\n\n| trajectory |",
            self.base.disturbances.map_or("none", |p| p.name()),
            self.seed
        );
        for c in &self.controllers {
            md += &format!(" {c} |");
        }
        md += " ranking (best first) |\n|---|";
        md += &"---|".repeat(self.controllers.len() + 1);
        md.push('\n');
        let mut rankings = serde_json::Map::new();
        let nc = self.controllers.len();
        for (ti, t) in self.trajectories.iter().enumerate() {
            let rs = &records[ti * nc..(ti + 1) * nc];
            md += &format!("| {t} |");
            for r in rs {
                md += &format!(
                    " {:.4}{} |",
                    r.cost,
                    if r.diverged { " (diverged)" } else { "" }
                );
                let dir = std::path::Path::new(t).join(&r.controller);
                files.push(OutputFile::text(dir.join("trajectory.csv"), r.csv.clone()));
                files.push(OutputFile::text(
                    dir.join("summary.json"),
                    stats_json(&r.summary)?,
                ));
            }
            let mut order: Vec<&TrackingRecord> = rs.to_vec();
            order.sort_by(|a, b| a.cost.total_cmp(&b.cost));
            let rank: Vec<&str> = order.iter().map(|r| r.controller.as_str()).collect();
            md += &format!(" {} |\n", rank.join(" < "));
            rankings.insert(
                t.clone(),
                json!({"ranking": rank, "costs": rs.iter().map(|r| (r.controller.clone(), json!(r.cost))).collect::<serde_json::Map<_, _>>()}),
            );
        }
        md += "\nThe paper ranks ANSIGWO < ANFSGA < QPSO-MPC < ANFSMC on every trajectory \
               (its Figs. 6–8, qualitatively; it prints no number for them).\n";
        files.push(OutputFile::text("tracking.md", md));
        files.push(OutputFile::text(
            "summary.json",
            stats_json(&json!({"study": "tracking", "by_trajectory": rankings}))?,
        ));
        Ok(files)
    }
}
