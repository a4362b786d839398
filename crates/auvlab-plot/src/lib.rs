//! `auvlab-plot`: every figure and table of the paper's Section 4 drawn from auvlab's study
//! folders (`auvlab study …`, `docs/studies.md`), and one self-contained HTML report.
//!
//! * [`plot`] reads a results folder (`population/`, `convergence/`, `tracking/`, `table2/`,
//!   and, when present, `sensitivity/`, `robustness/`, `tuning-variance/`), draws each
//!   figure as PNG and SVG (plotters' bitmap and SVG backends, text in the embedded DejaVu
//!   Sans, so no system font is needed) and writes Tables 1 and 2 as CSV and Markdown, ours
//!   beside the paper's;
//! * [`report::write_report`] writes `report.html`: every figure inline, the tables, the
//!   statistics, each study's provenance, the departures from the paper, and an interactive
//!   3-D view of the vehicle along the paths (inline JavaScript and canvas, data embedded).
//!
//! The paper's numbers come from the studies' own files (the `paper_*` columns the studies
//! write when the case is the paper's); this crate adds none. It depends on no simulation
//! crate. Figures and their data files: `docs/report.md`.

pub mod bathymetry;
pub mod data;
mod draw;
mod error;
mod figures;
pub mod report;
pub mod tables;

pub use draw::{
    CONTROLLERS, Rendered, algorithm_colour, controller_colour, controller_label, quantile_sorted,
};
pub use error::{Error, PlotError, Result};
pub use figures::tracking::{Run, TrackingData, read_series};

use bathymetry::{Grid, Origin, Seafloor};
use data::{StudyDir, study_command};
use draw::render;
use figures::compare::{
    Fig9, RobustnessCurves, RobustnessData, RobustnessGrid, Sensitivity, TuningVariance,
};
use figures::tracking::{Fig5, Fig7, PathMap};
use figures::tuning::{CdFigure, Fig3, Fig4};
use std::path::{Path, PathBuf};

/// One figure or table that can be asked for with `--only`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Item {
    /// Its name (`fig3`, `table2`, …).
    pub name: &'static str,
    /// The study folders it reads (the first is required; `cd` takes either).
    pub studies: &'static [&'static str],
    /// The files it reads, relative to the results folder.
    pub reads: &'static str,
    /// What it shows.
    pub what: &'static str,
}

/// Every item, in the report's order.
pub const ITEMS: [Item; 13] = [
    Item {
        name: "fig3",
        studies: &["population"],
        reads: "population/runs.csv, population/summary.json",
        what: "Fig. 3: final tuning cost by algorithm and population (box plots)",
    },
    Item {
        name: "cd",
        studies: &["population", "convergence"],
        reads: "population/summary.json (friedman_by_population), convergence/summary.json (friedman_final)",
        what: "critical-difference diagrams of the optimisers (Demšar 2006)",
    },
    Item {
        name: "fig4",
        studies: &["convergence"],
        reads: "convergence/convergence.csv, convergence/table1.csv, convergence/matched.csv",
        what: "Fig. 4: mean best-so-far against iteration and against evaluations",
    },
    Item {
        name: "table1",
        studies: &["convergence"],
        reads: "convergence/table1.csv, convergence/summary.json",
        what: "Table 1: mean best-so-far at the paper's iterations, ours beside the paper's",
    },
    Item {
        name: "fig5",
        studies: &["tracking"],
        reads: "tracking/runs.csv, tracking/paper/CONTROLLER/trajectory.csv",
        what: "Fig. 5: six-DOF tracking of case 1",
    },
    Item {
        name: "fig6",
        studies: &["tracking"],
        reads: "tracking/paper/CONTROLLER/trajectory.csv and the seafloor",
        what: "Fig. 6: XY paths of case 1 over the seafloor",
    },
    Item {
        name: "fig7",
        studies: &["tracking"],
        reads: "tracking/straight/CONTROLLER/trajectory.csv",
        what: "Fig. 7: the straight line (plan, side view, cross-track error)",
    },
    Item {
        name: "fig8",
        studies: &["tracking"],
        reads: "tracking/spiral/CONTROLLER/trajectory.csv and the seafloor",
        what: "Fig. 8: XY paths of the spiral (eqs. 62-63) over the seafloor",
    },
    Item {
        name: "table2",
        studies: &["table2"],
        reads: "table2/table2.csv, table2/table2_stats.csv",
        what: "Table 2 and eq. (64), ours beside the paper's",
    },
    Item {
        name: "fig9",
        studies: &["table2"],
        reads: "table2/runs.csv, table2/table2.csv, table2/table2_stats.csv, table2/decomposition.csv",
        what: "Fig. 9: per-sample cost, means with spread and EP, transient/steady split",
    },
    Item {
        name: "sensitivity",
        studies: &["sensitivity"],
        reads: "sensitivity/sensitivity.csv",
        what: "forest plot of EP per factor and level",
    },
    Item {
        name: "robustness",
        studies: &["robustness"],
        reads: "robustness/robustness.csv",
        what: "J against each disturbance sweep, and the current × model-error grid",
    },
    Item {
        name: "tuning-variance",
        studies: &["tuning-variance"],
        reads: "tuning-variance/runs.csv",
        what: "held-out J of each controller over tuning seeds",
    },
];

/// The item named `name`.
pub fn item(name: &str) -> Option<&'static Item> {
    ITEMS.iter().find(|i| i.name == name)
}

/// Where the seafloor of Figs. 6 and 8 comes from.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SeafloorOptions {
    /// A grid file (`.asc` or `x,y,depth` `.csv`); none: the synthetic seafloor.
    pub file: Option<PathBuf>,
    /// Where the vehicle's origin sits (default: the centre of the grid).
    pub origin: Option<Origin>,
    /// The grid holds elevation (positive up) rather than depth.
    pub elevation: bool,
    /// Fall back to the synthetic seafloor when the file does not parse or cover the path.
    pub synthetic_fallback: bool,
}

/// What [`plot`] is asked to do.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotOptions {
    /// The results folder (holding the study folders).
    pub results: PathBuf,
    /// Where the figures and tables go.
    pub out: PathBuf,
    /// Only these items (names of [`ITEMS`]); none: every item whose study folder is there.
    pub only: Option<Vec<String>>,
    /// The seafloor.
    pub seafloor: SeafloorOptions,
}

/// One item made.
#[derive(Debug, Clone, PartialEq)]
pub struct Made {
    /// The item's name.
    pub item: String,
    /// Its figures (none for a table).
    pub figures: Vec<Rendered>,
    /// Its table files (CSV and Markdown).
    pub tables: Vec<PathBuf>,
}

/// What [`plot`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The items made, in [`ITEMS`] order.
    pub made: Vec<Made>,
    /// Items not made, each with the reason (a study folder that is absent).
    pub skipped: Vec<(String, String)>,
    /// Notes (a fallback to the synthetic seafloor, say).
    pub notes: Vec<String>,
    /// The seafloor used and its origin (when Figs. 6 or 8 were drawn).
    pub seafloor: Option<(String, Origin)>,
}

/// The items selected by `only` (checked names) or all of them.
pub fn selection(only: &Option<Vec<String>>) -> Result<Vec<&'static Item>, PlotError> {
    match only {
        None => Ok(ITEMS.iter().collect()),
        Some(names) => {
            let mut out: Vec<&'static Item> = Vec::new();
            for n in names {
                let n = n.trim();
                if n.is_empty() {
                    continue;
                }
                let it = item(n).ok_or_else(|| {
                    PlotError::Input(format!(
                        "--only: unknown figure or table {n:?} (allowed: {})",
                        ITEMS.iter().map(|i| i.name).collect::<Vec<_>>().join(", ")
                    ))
                })?;
                if !out.contains(&it) {
                    out.push(it);
                }
            }
            out.sort_by_key(|i| ITEMS.iter().position(|j| j == *i));
            if out.is_empty() {
                return Err(PlotError::Input("--only: no figure named".into()));
            }
            Ok(out)
        }
    }
}

fn named(e: PlotError, item: &str) -> PlotError {
    match e {
        PlotError::Draw { figure, message } if figure.is_empty() => PlotError::Draw {
            figure: item.into(),
            message,
        },
        e => e,
    }
}

/// The seafloor and origin for the maps, per the options (falling back to the synthetic
/// one only when asked).
fn seafloor(
    opts: &SeafloorOptions,
    notes: &mut Vec<String>,
) -> Result<(Seafloor, Origin), PlotError> {
    let synthetic = |notes: &mut Vec<String>| {
        let ext = Seafloor::Synthetic.extent();
        let o = match opts.origin {
            Some(o) if ext.contains(o.lon, o.lat) => o,
            Some(o) => {
                notes.push(format!(
                    "--origin {},{} is outside the synthetic seafloor; its centre is used",
                    o.lon, o.lat
                ));
                ext.centre()
            }
            None => ext.centre(),
        };
        (Seafloor::Synthetic, o)
    };
    let Some(file) = &opts.file else {
        return Ok(synthetic(notes));
    };
    match Grid::read(file, opts.elevation) {
        Ok(g) => {
            let o = opts.origin.unwrap_or_else(|| g.extent().centre());
            Ok((Seafloor::Grid(g), o))
        }
        Err(e) if opts.synthetic_fallback => {
            notes.push(format!(
                "{e}; falling back to the SYNTHETIC seafloor (--synthetic-seafloor)"
            ));
            Ok(synthetic(notes))
        }
        Err(e) => Err(e),
    }
}

/// A map of one trajectory, with the coverage fallback.
#[allow(clippy::too_many_arguments)]
fn path_map(
    name: &str,
    title: &str,
    runs: &[Run],
    floor: &mut (Seafloor, Origin),
    opts: &SeafloorOptions,
    notes: &mut Vec<String>,
    subtitle: &dyn Fn(&Seafloor, &Origin) -> String,
) -> Result<PathMap, PlotError> {
    match PathMap::new(
        name,
        title,
        runs,
        &floor.0,
        floor.1,
        subtitle(&floor.0, &floor.1),
    ) {
        Ok(m) => Ok(m),
        Err(e) if opts.synthetic_fallback && !floor.0.is_synthetic() => {
            notes.push(format!(
                "{e}; falling back to the SYNTHETIC seafloor (--synthetic-seafloor)"
            ));
            let o = Seafloor::Synthetic.extent().centre();
            *floor = (Seafloor::Synthetic, o);
            PathMap::new(
                name,
                title,
                runs,
                &floor.0,
                floor.1,
                subtitle(&floor.0, &floor.1),
            )
        }
        Err(e) => Err(e),
    }
}

/// Draws the selected figures and writes the tables (module docs).
///
/// Without `only`, an item whose study folder is absent is skipped (and listed in
/// [`Outcome::skipped`]); with `only`, it is an error naming the missing file and the
/// `auvlab study` command that makes it. A folder that is there but incomplete or
/// malformed is always an error.
pub fn plot(opts: &PlotOptions) -> Result<Outcome, PlotError> {
    if !opts.results.is_dir() {
        return Err(PlotError::Input(format!(
            "--results {}: not a folder (it should hold the study folders population/, \
             convergence/, tracking/, table2/ …; make them with `auvlab study NAME --out {}/NAME`)",
            opts.results.display(),
            opts.results.display()
        )));
    }
    let items = selection(&opts.only)?;
    let strict = opts.only.is_some();
    let results = &opts.results;
    let mut studies: std::collections::BTreeMap<&str, Option<StudyDir>> = Default::default();
    for it in &items {
        for s in it.studies {
            if !studies.contains_key(s) {
                studies.insert(s, StudyDir::open(results, s)?);
            }
        }
    }
    let get = |s: &str| studies.get(s).and_then(Option::as_ref);
    let mut out = Outcome {
        made: vec![],
        skipped: vec![],
        notes: vec![],
        seafloor: None,
    };
    let mut tracking: Option<TrackingData> = None;
    let mut floor: Option<(Seafloor, Origin)> = None;
    for it in items {
        let present: Vec<&StudyDir> = it.studies.iter().filter_map(|s| get(s)).collect();
        let first = it.studies[0];
        if present.is_empty() {
            let file = match first {
                "tracking" => "runs.csv",
                "sensitivity" => "sensitivity.csv",
                "robustness" => "robustness.csv",
                _ => "runs.csv",
            };
            let e = PlotError::Missing {
                file: results.join(first).join(file),
                command: study_command(results, first),
            };
            if strict {
                return Err(e);
            }
            out.skipped.push((it.name.to_string(), e.to_string()));
            continue;
        }
        let dir = |s: &str| {
            get(s).ok_or_else(|| PlotError::Missing {
                file: results.join(s).join("manifest.json"),
                command: study_command(results, s),
            })
        };
        let mut made = Made {
            item: it.name.into(),
            figures: vec![],
            tables: vec![],
        };
        let o = &opts.out;
        let r = (|| -> Result<(), PlotError> {
            match it.name {
                "fig3" => made
                    .figures
                    .push(render(&Fig3::load(dir("population")?)?, o)?),
                "cd" => {
                    let cd = CdFigure::load(get("population"), get("convergence"))?;
                    if cd.is_empty() {
                        return Err(PlotError::data(
                            results.join("population/summary.json"),
                            "no Friedman test to draw (fewer than two algorithms or two runs)",
                        ));
                    }
                    made.figures.push(render(&cd, o)?);
                }
                "fig4" => {
                    let s = dir("convergence")?;
                    made.figures.push(render(&Fig4::load(s, false)?, o)?);
                    made.figures.push(render(&Fig4::load(s, true)?, o)?);
                }
                "table1" => {
                    let t = tables::table1(dir("convergence")?)?;
                    made.tables.extend(write_table(&t, o, "table1")?);
                }
                "fig5" | "fig6" | "fig7" | "fig8" => {
                    let s = dir("tracking")?;
                    if tracking.is_none() {
                        tracking = Some(TrackingData::load(s)?);
                    }
                    let Some(td) = tracking.as_ref() else {
                        return Ok(());
                    };
                    match it.name {
                        "fig5" => made.figures.push(render(&Fig5::new(td, s)?, o)?),
                        "fig7" => made.figures.push(render(&Fig7::new(td, s)?, o)?),
                        _ => {
                            if floor.is_none() {
                                floor = Some(seafloor(&opts.seafloor, &mut out.notes)?);
                            }
                            let Some(fl) = floor.as_mut() else {
                                return Ok(());
                            };
                            let (traj, title) = if it.name == "fig6" {
                                ("paper", "Fig. 6 — XY paths of case 1 over the seafloor")
                            } else {
                                (
                                    "spiral",
                                    "Fig. 8 — XY paths of the spiral, X_d = 0.05(100 + 10 cos(36t/50)) cos(6t/50)",
                                )
                            };
                            let dist = td.disturbances.clone();
                            let seed = td.seed.clone();
                            let sub = move |f: &Seafloor, _: &Origin| {
                                format!("{}; disturbances {dist}, seed {seed}", f.label())
                            };
                            let runs = td.trajectory(s, traj)?;
                            let m = path_map(
                                it.name,
                                title,
                                runs,
                                fl,
                                &opts.seafloor,
                                &mut out.notes,
                                &sub,
                            )?;
                            made.figures.push(render(&m, o)?);
                            out.seafloor = Some((fl.0.label(), fl.1));
                        }
                    }
                }
                "table2" => {
                    let s = dir("table2")?;
                    made.tables
                        .extend(write_table(&tables::table2(s)?, o, "table2")?);
                    made.tables
                        .extend(write_table(&tables::table2_ep(s)?, o, "table2_ep")?);
                }
                "fig9" => made.figures.push(render(&Fig9::load(dir("table2")?)?, o)?),
                "sensitivity" => made
                    .figures
                    .push(render(&Sensitivity::load(dir("sensitivity")?)?, o)?),
                "robustness" => {
                    let d = RobustnessData::load(dir("robustness")?)?;
                    made.figures.push(render(&RobustnessCurves(&d), o)?);
                    if d.has_grid() {
                        made.figures.push(render(&RobustnessGrid(&d), o)?);
                    }
                }
                "tuning-variance" => made
                    .figures
                    .push(render(&TuningVariance::load(dir("tuning-variance")?)?, o)?),
                _ => {}
            }
            Ok(())
        })();
        r.map_err(|e| named(e, it.name))?;
        out.made.push(made);
    }
    Ok(out)
}

/// Writes `NAME.csv` and `NAME.md`.
fn write_table(t: &tables::Table, out: &Path, name: &str) -> Result<Vec<PathBuf>, PlotError> {
    let csv = out.join(format!("{name}.csv"));
    let md = out.join(format!("{name}.md"));
    draw::write_file(&csv, t.to_csv().as_bytes())?;
    draw::write_file(&md, t.to_markdown().as_bytes())?;
    Ok(vec![csv, md])
}
