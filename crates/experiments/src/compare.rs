//! The paper's controller comparison in its quick form (Table 2 and paper eq. (64)), `auvlab
//! compare`: the [`Table2Study`]'s runs evaluated in memory (no study folder) and its
//! statistics, plus the per-controller summary that `compare.json` has always carried.
//!
//! The runs are independent closed loops evaluated in parallel with rayon and collected in
//! (controller, seed) order, so the report does not depend on the thread count. The paper's
//! own numbers are carried only as labelled columns beside ours, and only on its case.

use crate::ExperimentError;
use crate::spec::CaseSpec;
use crate::study::table2::{Table2Record, Table2Study, Table2Summary};
use serde::Serialize;
use std::collections::BTreeMap;

pub use crate::study::table2::{PAPER_CONTROLLERS, PAPER_TABLE2_MEANS};

/// One closed-loop run of the comparison.
#[derive(Debug, Clone, Serialize)]
pub struct Sample {
    /// The run's metrics.
    #[serde(flatten)]
    pub record: Table2Record,
    /// Wall time of the run (s).
    pub wall_time_s: f64,
}

/// The statistics of one controller over the samples.
#[derive(Debug, Clone, Serialize)]
pub struct ControllerSummary {
    /// The controller.
    pub controller: String,
    /// Samples (seeds).
    pub samples: usize,
    /// Mean cost.
    pub mean: f64,
    /// Sample standard deviation (n − 1).
    pub sd: f64,
    /// Median cost.
    pub median: f64,
    /// Diverged runs.
    pub diverged: usize,
    /// EP of paper eq. (64) of the first controller over this one (%), from our means.
    pub enhancement_percent: f64,
    /// Samples on which the first controller's cost is lower (paired by seed).
    pub first_wins: usize,
    /// The paper's Table 2 mean for this controller (its case only).
    pub paper_mean: Option<f64>,
    /// The paper's EP over this controller (%), recomputed from its printed means.
    pub paper_enhancement_percent: Option<f64>,
    /// Mean wall time of one run (s).
    pub mean_wall_s: f64,
}

/// A whole comparison.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// The trajectory.
    pub trajectory: String,
    /// The disturbance preset (`none` without one).
    pub disturbances: String,
    /// The case but its seed (every loop setting).
    pub case: CaseSpec,
    /// Parameter tables given per controller (others ran their embedded defaults).
    pub params: BTreeMap<String, toml::Table>,
    /// The seeds.
    pub seeds: Vec<u64>,
    /// Per controller over every seed, in the order asked.
    pub summary: Vec<ControllerSummary>,
    /// The Table 2 statistics: intervals, tests, the J decomposition (the paper's eight
    /// samples, then all, when there are more).
    pub statistics: Table2Summary,
    /// Every run, controller-major.
    pub samples: Vec<Sample>,
}

/// Runs `controllers` (their embedded defaults, or `params`) on `case` for every seed. The
/// first controller is the one whose enhancement over the others is reported.
pub fn compare(
    controllers: &[&str],
    params: BTreeMap<String, toml::Table>,
    case: &CaseSpec,
    seeds: &[u64],
) -> Result<Comparison, ExperimentError> {
    let study = Table2Study::new(
        controllers.iter().map(|c| c.to_string()).collect(),
        params,
        case.clone(),
        seeds.to_vec(),
    )?;
    let records = study.evaluate()?;
    let refs: Vec<&Table2Record> = records.iter().collect();
    let statistics = study.summary(&refs)?;
    let n = seeds.len();
    let all = statistics.views.last().expect("at least one view");
    let summary = all
        .controllers
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let rs = &records[i * n..(i + 1) * n];
            let vs = c.versus_first.as_ref();
            ControllerSummary {
                controller: c.controller.clone(),
                samples: n,
                mean: c.cost.mean,
                sd: c.cost.sd,
                median: c.cost.median,
                diverged: c.diverged,
                enhancement_percent: vs.map_or(0.0, |v| v.enhancement_percent),
                first_wins: vs.map_or(0, |v| v.first_wins),
                paper_mean: statistics.views[0].controllers[i].paper_mean,
                paper_enhancement_percent: statistics.views[0].controllers[i]
                    .versus_first
                    .as_ref()
                    .and_then(|v| v.paper_enhancement_percent),
                mean_wall_s: rs.iter().map(|r| r.wall_time_s).sum::<f64>() / n as f64,
            }
        })
        .collect();
    Ok(Comparison {
        trajectory: case.trajectory.clone(),
        disturbances: case.disturbances.map_or("none", |p| p.name()).to_string(),
        case: case.clone(),
        params: study.params.clone(),
        seeds: seeds.to_vec(),
        summary,
        statistics,
        samples: records
            .into_iter()
            .map(|r| Sample {
                wall_time_s: r.wall_time_s,
                record: r,
            })
            .collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use disturbances::Preset;

    #[test]
    fn the_paper_enhancements_recompute_from_its_means() {
        let ep = |b: f64| (1.0 - PAPER_TABLE2_MEANS[0] / b) * 100.0;
        assert!((ep(PAPER_TABLE2_MEANS[1]) - 30.8388).abs() < 1e-3);
        assert!((ep(PAPER_TABLE2_MEANS[2]) - 43.5245).abs() < 1e-3);
        assert!((ep(PAPER_TABLE2_MEANS[3]) - 49.9285).abs() < 1e-3);
    }

    #[test]
    fn order_paper_columns_and_errors() {
        let spec = CaseSpec::standard("straight", Some(Preset::Calm));
        let c = compare(&["ans", "ctc"], BTreeMap::new(), &spec, &[1, 2]).unwrap();
        assert_eq!(c.samples.len(), 4);
        assert_eq!(
            c.samples
                .iter()
                .map(|s| (s.record.controller.as_str(), s.record.seed))
                .collect::<Vec<_>>(),
            [("ans", 1), ("ans", 2), ("ctc", 1), ("ctc", 2)]
        );
        assert_eq!(c.summary[0].enhancement_percent, 0.0);
        let mean = (c.samples[2].record.cost + c.samples[3].record.cost) / 2.0;
        assert_eq!(c.summary[1].mean.to_bits(), mean.to_bits());
        // Not the paper's case: none of its numbers are shown.
        assert_eq!(c.summary[0].paper_mean, None);
        let paper = CaseSpec::standard("paper", Some(Preset::Paper));
        let e = compare(&["ans", "pid"], BTreeMap::new(), &paper, &[1, 2])
            .unwrap_err()
            .to_string();
        assert!(e.contains("pid"), "{e}");
        assert!(compare(&["ans"], BTreeMap::new(), &paper, &[]).is_err());
        let e = compare(&["ans"], BTreeMap::new(), &paper, &[1, 1])
            .unwrap_err()
            .to_string();
        assert!(e.contains("twice"), "{e}");
        let e = compare(&["ans", "ans"], BTreeMap::new(), &paper, &[1, 2])
            .unwrap_err()
            .to_string();
        assert!(e.contains("twice"), "{e}");
        // Two controllers on one sample: the paired statistics are impossible, said up front.
        let e = compare(&["ans", "anfsmc"], BTreeMap::new(), &paper, &[1])
            .unwrap_err()
            .to_string();
        assert!(e.contains("at least 2 samples"), "{e}");
    }
}
