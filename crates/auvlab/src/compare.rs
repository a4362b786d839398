//! `auvlab compare`: the paper's controller comparison (Table 2, paper eq. (64)) in its quick form
//! — ANSIGWO, ANFSGA, QPSO-MPC and ANFSMC with their embedded defaults on the paper's case 1
//! under the `paper` disturbances, eight seeds. Prints our table with the paper's printed
//! means beside it (labelled), and writes `DIR/compare.json` (settings, per-controller
//! statistics, every run) and `DIR/compare.csv` (one row per run), both atomically.

use crate::InputError;
use crate::simulate::fmt_f64;
use crate::track::{LoopArgs, read_table};
use anyhow::Context;
use disturbances::Preset;
use experiments::compare::{PAPER_CONTROLLERS, compare};
use experiments::study::output::{OutputFile, opt_f64, write_set};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Arguments of `auvlab compare`.
#[derive(Debug, clap::Args)]
pub struct CompareArgs {
    /// Controllers, comma-separated; the first is the one whose enhancement (paper eq. (64)) over
    /// the others is reported. Default: the paper's four.
    #[arg(long, value_name = "A,B,…", value_delimiter = ',')]
    pub controllers: Option<Vec<String>>,
    /// Reference trajectory: paper (paper eqs. (59)–(61)), straight, spiral.
    #[arg(long, value_name = "NAME", default_value = "paper")]
    pub trajectory: String,
    /// Disturbance preset (none, calm, paper, rough).
    #[arg(long, value_name = "PRESET", default_value_t = Preset::Paper)]
    pub disturbances: Preset,
    /// Seeds ("samples"): a range FIRST..=LAST or a comma-separated list, no seed twice.
    /// Default 1..=8, the paper's eight samples (the tuned defaults were tuned on seeds
    /// 101-104: these are held out).
    #[arg(long, value_name = "1..=8", default_value = "1..=8")]
    pub seeds: String,
    /// A controller's parameters instead of its embedded defaults, NAME=FILE.toml (a tune
    /// file or a parameter table); repeat the flag for several controllers.
    #[arg(long, value_name = "NAME=FILE")]
    pub params: Vec<String>,
    /// Worker threads (results do not depend on it).
    #[arg(long, short = 'j', value_name = "N", visible_alias = "jobs")]
    pub threads: Option<usize>,
    /// Output directory for compare.json and compare.csv.
    #[arg(long, value_name = "DIR", default_value = "out/compare")]
    pub out: PathBuf,
    /// Vehicle, step, duration, force limits and sampling of the loop.
    #[command(flatten)]
    pub case: LoopArgs,
}

/// `--params NAME=FILE` flags as parameter tables by controller.
fn read_params(
    flags: &[String],
    controllers: &[String],
) -> anyhow::Result<BTreeMap<String, toml::Table>> {
    let mut out = BTreeMap::new();
    for f in flags {
        let (name, file) = f.split_once('=').ok_or_else(|| {
            InputError::from_display(format!("--params: {f:?} is not NAME=FILE.toml"))
        })?;
        if !controllers.iter().any(|c| c == name) {
            return Err(InputError::from_display(format!(
                "--params: {name:?} is not among the controllers ({})",
                controllers.join(", ")
            )));
        }
        if out
            .insert(
                name.to_string(),
                read_table(std::path::Path::new(file))
                    .map_err(|e| InputError::from_display(format!("--params: {e:#}")))?,
            )
            .is_some()
        {
            return Err(InputError::from_display(format!(
                "--params: {name} is given twice"
            )));
        }
    }
    Ok(out)
}

pub(crate) fn parse_seeds(s: &str) -> anyhow::Result<Vec<u64>> {
    let bad = || {
        InputError::from_display(format!(
            "--seeds: {s:?} is neither FIRST..=LAST nor a comma-separated list of integers"
        ))
    };
    if let Some((a, b)) = s.split_once("..=") {
        let (a, b): (u64, u64) = (
            a.trim().parse().map_err(|_| bad())?,
            b.trim().parse().map_err(|_| bad())?,
        );
        if a > b || b - a >= 10_000 {
            return Err(InputError::from_display(format!(
                "--seeds: {s:?} must have FIRST <= LAST and at most 10000 seeds"
            )));
        }
        return Ok((a..=b).collect());
    }
    s.split(',')
        .map(|x| x.trim().parse::<u64>().map_err(|_| bad()))
        .collect()
}

/// Runs `auvlab compare`.
pub fn run(args: CompareArgs) -> anyhow::Result<()> {
    let seeds = parse_seeds(&args.seeds)?;
    let names: Vec<String> = args
        .controllers
        .clone()
        .unwrap_or_else(|| PAPER_CONTROLLERS.map(String::from).to_vec());
    if seeds.len() < 2 && names.len() > 1 {
        return Err(InputError::from_display(format!(
            "--seeds: {:?} is one seed; comparing controllers needs at least 2 (the \
             statistics pair the samples)",
            args.seeds
        )));
    }
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let spec = args.case.spec(&args.trajectory, Some(args.disturbances))?;
    let params = read_params(&args.params, &names)?;
    let _lock = crate::guard::out_dir(&args.out)?;
    crate::guard::threads(args.threads)?;
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(n) = args.threads {
            b = b.num_threads(n);
        }
        b.build().context("cannot start the worker threads")?
    };
    let clock = std::time::Instant::now();
    let report = pool
        .install(|| compare(&refs, params, &spec, &seeds))
        .map_err(InputError::from_display)?;
    let wall = clock.elapsed().as_secs_f64();
    let papers = report.statistics.papers_case;

    say!(
        "Controller comparison on {} (disturbances {}, {} seeds {:?}), cost J of eq. (58):",
        report.trajectory,
        report.disturbances,
        seeds.len(),
        seeds
    );
    say!(
        "  {:<10} {:>9} {:>8} {:>9} {:>5} {:>9} {:>17} {:>6} {:>9}{}",
        "controller",
        "mean J",
        "sd",
        "median",
        "div.",
        "EP ours",
        "EP 95 % CI",
        "wins",
        "Wilcoxon p",
        if papers {
            format!(" | {:>11} {:>9}", "paper mean", "EP paper")
        } else {
            String::new()
        }
    );
    let stats = report.statistics.views.last().expect("a view");
    let first = &report.summary[0].controller;
    for (s, st) in report.summary.iter().zip(&stats.controllers) {
        let ep = |v: f64| format!("{v:.1} %");
        let vs = st.versus_first.as_ref();
        say!(
            "  {:<10} {:>9.4} {:>8.4} {:>9.4} {:>5} {:>9} {:>17} {:>6} {:>9}{}",
            s.controller,
            s.mean,
            s.sd,
            s.median,
            s.diverged,
            if s.controller == *first {
                "—".into()
            } else {
                ep(s.enhancement_percent)
            },
            if s.controller == *first {
                "—".into()
            } else {
                vs.map_or("—".into(), |v| {
                    format!(
                        "[{:.1}, {:.1}] %",
                        v.enhancement_ci.low, v.enhancement_ci.high
                    )
                })
            },
            if s.controller == *first {
                "—".into()
            } else {
                format!("{}/{}", s.first_wins, s.samples)
            },
            vs.and_then(|v| v.wilcoxon.as_ref())
                .map_or("—".into(), |w| format!("{:.3e}", w.p_value)),
            if papers {
                format!(
                    " | {:>11} {:>9}",
                    s.paper_mean.map_or("—".into(), |v| format!("{v:.4}")),
                    match s.paper_enhancement_percent {
                        Some(v) if s.controller != *first => ep(v),
                        _ => "—".into(),
                    }
                )
            } else {
                String::new()
            }
        );
    }
    say!(
        "  EP = (1 - J_{first} / J_other) x 100 % (eq. 64); wins = seeds on which {first} costs less."
    );
    if papers {
        say!(
            "  The paper's columns are its printed Table 2 (its claims, for reference only): its absolute level\n  rests on unpublished choices (docs/studies.md); compare rankings and EP, not J."
        );
    } else {
        say!(
            "  This is not the paper's case 1 with its default settings: the paper's numbers are not shown."
        );
    }
    let transient: Vec<String> = stats
        .controllers
        .iter()
        .map(|c| {
            format!(
                "{} {:.0} %",
                c.controller,
                100.0 * c.cost_transient / c.cost.mean
            )
        })
        .collect();
    say!(
        "  share of J in the transient (t < 5 s): {}",
        transient.join(", ")
    );
    say!(
        "  {}",
        saturated_runs(report.samples.iter().map(|s| {
            let r = &s.record;
            (r.controller.as_str(), r.seed, r.saturation_fraction)
        }))
    );

    let json = serde_json::to_string_pretty(&serde_json::json!({
        "provenance": crate::study::provenance(),
        "comparison": report,
    }))?;
    let mut csv = String::from(
        "controller,seed,cost,ise,iae,mp,peak_position_error,peak_attitude_error,saturation_fraction,diverged,wall_time_s,cost_transient,cost_steady,effort,chattering\n",
    );
    for s in &report.samples {
        let r = &s.record;
        csv.push_str(&format!("{},{}", r.controller, r.seed));
        for v in [
            Some(r.cost),
            Some(r.ise),
            Some(r.iae),
            Some(r.mp),
            r.peak_position_error,
            r.peak_attitude_error,
            Some(r.saturation_fraction),
        ] {
            csv.push(',');
            csv.push_str(&opt_f64(v));
        }
        csv.push_str(&format!(",{},{}", r.diverged, fmt_f64(s.wall_time_s)));
        for v in [r.cost_transient, r.cost_steady, r.effort, r.chattering] {
            csv.push(',');
            csv.push_str(&fmt_f64(v));
        }
        csv.push('\n');
    }
    let (jp, cp) = (args.out.join("compare.json"), args.out.join("compare.csv"));
    write_set(
        &args.out,
        &[
            OutputFile::text("compare.json", json),
            OutputFile::text("compare.csv", csv),
        ],
    )
    .map_err(InputError::from_display)?;
    say!(
        "  {} runs in {wall:.1} s; wrote {} and {}",
        report.samples.len(),
        jp.display(),
        cp.display()
    );
    Ok(())
}

/// Runs saturated on more than this fraction of their control steps are named on the console:
/// after the common first-second transient (1–5 % of the steps for every controller on the
/// paper's case), that much saturation is chattering or a limit held for seconds, which the
/// cost of paper eq. (58) barely shows.
const SATURATION_FLAG: f64 = 0.2;

/// The console line naming, per controller, the seeds whose run saturated on more than
/// [`SATURATION_FLAG`] of its steps; `runs` are (controller, seed, saturated fraction).
fn saturated_runs<'a>(runs: impl IntoIterator<Item = (&'a str, u64, f64)>) -> String {
    let mut by: Vec<(&str, Vec<String>)> = Vec::new();
    for (controller, seed, fraction) in runs {
        if fraction > SATURATION_FLAG {
            let seed = format!("{seed} ({:.0} %)", 100.0 * fraction);
            match by.iter_mut().find(|(c, _)| *c == controller) {
                Some((_, v)) => v.push(seed),
                None => by.push((controller, vec![seed])),
            }
        }
    }
    let pct = 100.0 * SATURATION_FLAG;
    if by.is_empty() {
        return format!("no run saturated on more than {pct:.0} % of its steps");
    }
    let list: Vec<String> = by
        .iter()
        .map(|(c, seeds)| {
            let s = if seeds.len() == 1 { "seed" } else { "seeds" };
            format!("{c}: {s} {}", seeds.join(", "))
        })
        .collect();
    format!(
        "saturated on more than {pct:.0} % of the steps (chattering or a held limit, which eq. (58) \
         barely shows):\n    {}",
        list.join("; ")
    )
}

#[cfg(test)]
mod tests {
    use super::{parse_seeds, saturated_runs};

    #[test]
    fn seeds_parse_as_ranges_or_lists() {
        assert_eq!(parse_seeds("1..=3").unwrap(), [1, 2, 3]);
        assert_eq!(parse_seeds("4, 9").unwrap(), [4, 9]);
        assert!(parse_seeds("3..=1").is_err());
        assert!(parse_seeds("a").is_err());
    }

    #[test]
    fn saturated_runs_are_named_per_controller_and_seed() {
        let line = saturated_runs([
            ("ans", 1, 0.03),
            ("anfsga", 1, 0.555),
            ("anfsga", 2, 0.04),
            ("anfsga", 3, 0.4565),
            ("anfsmc", 7, 0.21),
        ]);
        assert!(
            line.ends_with("anfsga: seeds 1 (56 %), 3 (46 %); anfsmc: seed 7 (21 %)"),
            "{line}"
        );
        assert!(!line.contains("ans:"), "{line}");
        assert_eq!(
            saturated_runs([("ans", 1, 0.2), ("ctc", 2, 0.0)]),
            "no run saturated on more than 20 % of its steps"
        );
    }
}
