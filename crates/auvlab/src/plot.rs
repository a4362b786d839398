//! `auvlab plot`: redraws every figure and table of the paper's Section 4 from existing
//! study folders (`auvlab study …`), and with `--report` writes the self-contained HTML
//! report. The drawing is `auvlab_plot`'s; this module only parses flags and prints.

use crate::InputError;
use auvlab_plot::bathymetry::Origin;
use auvlab_plot::report::{ReportContext, write_report};
use auvlab_plot::{ITEMS, PlotError, PlotOptions, SeafloorOptions, plot};
use std::path::PathBuf;

/// Arguments of `auvlab plot`.
#[derive(Debug, clap::Args)]
pub struct PlotArgs {
    /// The results folder holding the study folders (population/, convergence/, tracking/,
    /// table2/, and sensitivity/, robustness/, tuning-variance/ when present).
    #[arg(long, value_name = "DIR")]
    pub results: PathBuf,
    /// Where the figures (PNG and SVG) and tables (CSV and Markdown) go. Default:
    /// RESULTS/figures.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Only these figures and tables, comma-separated (fig3, cd, fig4, table1, fig5, fig6,
    /// fig7, fig8, table2, fig9, sensitivity, robustness, tuning-variance); a named item whose
    /// study folder is absent is then an error. Default: every item whose folder is there.
    #[arg(long, value_name = "A,B,…", value_delimiter = ',')]
    pub only: Option<Vec<String>>,
    /// A seafloor grid under Figs. 6 and 8: an ESRI ASCII grid (.asc) or an x,y,depth CSV
    /// (x = longitude, y = latitude in degrees; depth in m, positive down). Default: the
    /// built-in SYNTHETIC seafloor of 48-52° E, 29-31° N.
    #[arg(long, value_name = "FILE")]
    pub bathymetry: Option<PathBuf>,
    /// Longitude and latitude (degrees) of the vehicle's origin on the grid. Default: the
    /// grid's centre.
    #[arg(long, value_name = "LON,LAT")]
    pub origin: Option<String>,
    /// The grid holds elevation (positive up, as GEBCO's) instead of depth.
    #[arg(long)]
    pub elevation: bool,
    /// Use the synthetic seafloor: alone, explicitly; with --bathymetry, as the fallback when
    /// the file does not parse or does not cover the path (otherwise an error).
    #[arg(long)]
    pub synthetic_seafloor: bool,
    /// Also write the self-contained HTML report here (figures inline, tables, statistics,
    /// provenance, the departures from the paper, the 3-D view).
    #[arg(long, value_name = "FILE")]
    pub report: Option<PathBuf>,
}

fn input(e: PlotError) -> anyhow::Error {
    if e.is_input() {
        InputError::from_display(e)
    } else {
        anyhow::Error::new(e)
    }
}

/// Runs `auvlab plot`.
pub fn run(args: PlotArgs) -> anyhow::Result<()> {
    let origin = args
        .origin
        .as_deref()
        .map(Origin::parse)
        .transpose()
        .map_err(input)?;
    if args.elevation && args.bathymetry.is_none() {
        return Err(InputError::from_display(
            "--elevation applies to a --bathymetry file",
        ));
    }
    let opts = PlotOptions {
        out: args
            .out
            .clone()
            .unwrap_or_else(|| args.results.join("figures")),
        results: args.results.clone(),
        only: args.only.clone(),
        seafloor: SeafloorOptions {
            file: args.bathymetry.clone(),
            origin,
            elevation: args.elevation,
            synthetic_fallback: args.synthetic_seafloor,
        },
    };
    let outcome = plot(&opts).map_err(input)?;
    for n in &outcome.notes {
        say!("note: {n}");
    }
    for (name, why) in &outcome.skipped {
        say!("skipped {name}: {why}");
    }
    let mut files = 0;
    for m in &outcome.made {
        let what = ITEMS
            .iter()
            .find(|i| i.name == m.item)
            .map_or("", |i| i.what);
        say!("{:<16} {what}", m.item);
        files += m.figures.len() * 2 + m.tables.len();
    }
    say!("wrote {files} files to {}", opts.out.display());
    if let Some(path) = &args.report {
        let ctx = ReportContext {
            program: format!("auvlab {}", env!("CARGO_PKG_VERSION")),
            git_revision: option_env!("AUVLAB_GIT_REVISION")
                .filter(|s| !s.is_empty())
                .map(String::from),
            command: crate::tune::command_line(),
        };
        write_report(&opts, &outcome, path, &ctx).map_err(input)?;
        say!("wrote {}", path.display());
    }
    Ok(())
}
