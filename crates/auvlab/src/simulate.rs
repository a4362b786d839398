//! `auvlab simulate`: the vehicle model open loop.
//!
//! The rows stream to the output as they are made (constant memory for any duration). With
//! `--out FILE.csv` the CSV and its provenance sidecar `FILE.csv.json` (program, version,
//! git revision, command line, the resolved scenario and disturbances, rows written, why a
//! run stopped) are written as a set: both new, or after a failure both as they were.

use crate::InputError;
use crate::scenario::{DEFAULT_SCENARIO, ScenarioFile};
use anyhow::Context;
use auv_core::VehicleDynamics;
use auv_dynamics::sim::{DEFAULT_PITCH_LIMIT, Sample, simulate_open_loop_streamed};
use auv_dynamics::{EulerForm, Remus};
use disturbances::{DisturbanceConfig, DisturbanceSet, Preset};
use experiments::study::output::{OutputFile, SetWriter};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::Write;
use std::ops::ControlFlow;
use std::path::PathBuf;

/// Arguments of `auvlab simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// Scenario file (TOML). Without it, the embedded default: 20 s at 1.5 m/s, fins at zero.
    #[arg(long, value_name = "FILE.toml")]
    pub scenario: Option<PathBuf>,
    /// Output CSV (header t,x,y,z,phi,theta,psi,u,v,w,p,q,r; SI units, radians), with its
    /// provenance in FILE.csv.json beside it. Default: stdout (no provenance file).
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Disturbance preset (none, calm, paper, rough); overrides the scenario's
    /// `[disturbances] preset` and keeps its sub-table overrides. Default: the scenario's, or none.
    #[arg(long, value_name = "PRESET")]
    pub disturbances: Option<Preset>,
    /// Disturbance seed; overrides the scenario's `[disturbances] seed`. Without disturbances
    /// it changes nothing (a warning says so).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Append the disturbance at each row as columns: dist_x..dist_n (body force, N and N m),
    /// dist_du..dist_dr (lumped acceleration d_i), current_n, current_e, current_d (NED, m/s).
    #[arg(long)]
    pub disturbance_columns: bool,
    /// No progress bar (shown for long runs only, on a terminal).
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

/// Header of the output CSV.
pub const CSV_HEADER: &str = "t,x,y,z,phi,theta,psi,u,v,w,p,q,r";

/// Bytes per row, for the disk-space check: the state (measured 150-250) and the
/// disturbance columns (about 230 more).
const ROW_BYTES: f64 = 260.0;
const DISTURBANCE_ROW_BYTES: f64 = 250.0;
/// Runs longer than this many rows draw a progress bar.
const BAR_ROWS: usize = 200_000;

/// Where the rows go.
enum Sink {
    Stdout(std::io::BufWriter<std::io::StdoutLock<'static>>),
    File(std::io::BufWriter<std::fs::File>),
}

impl Sink {
    fn writer(&mut self) -> &mut dyn Write {
        match self {
            Sink::Stdout(w) => w,
            Sink::File(w) => w,
        }
    }
}

/// Runs `auvlab simulate`.
pub fn run(args: SimulateArgs) -> anyhow::Result<()> {
    let (file, base) = match &args.scenario {
        Some(p) => (
            ScenarioFile::read(p).map_err(InputError::from_display)?,
            p.parent().map(|d| d.to_path_buf()),
        ),
        None => (
            ScenarioFile::parse(DEFAULT_SCENARIO, "(embedded default)")
                .map_err(InputError::from_display)?,
            None,
        ),
    };
    let scenario = file
        .build(base.as_deref())
        .map_err(InputError::from_display)?;
    let config = effective_disturbances(&scenario.disturbances, args.disturbances, args.seed);
    let spec = config.resolve().map_err(InputError::from_display)?;
    if let Some(s) = args.seed
        && spec.is_off()
    {
        eprintln!(
            "warning: --seed {s} changes nothing: no disturbance acts (give --disturbances \
             PRESET or a [disturbances] table)"
        );
    }
    let run = spec
        .realise(scenario.model.params(), scenario.timing.duration)
        .map_err(InputError::from_display)?;
    // The plant carries the run's parametric uncertainty (identical to the nominal model
    // when uncertainty is off); it keeps the scenario's input limits.
    let plant = Remus::new(run.plant.clone())
        .and_then(|m| m.with_limits(*scenario.model.limits()))
        .map_err(InputError::from_display)?;
    let (n, every) = scenario
        .timing
        .steps()
        .map_err(|e| InputError::from_display(format!("scenario: {e}")))?;
    let rows = n / every + 1;

    // Check, lock and size the output before the run.
    let lock_and_set = match &args.out {
        None => None,
        Some(path) => {
            let lock = crate::guard::out_file(path)?;
            let dir = match path.parent() {
                Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
                _ => PathBuf::from("."),
            };
            let per_row = ROW_BYTES
                + if args.disturbance_columns {
                    DISTURBANCE_ROW_BYTES
                } else {
                    0.0
                };
            crate::guard::room_on_disk(
                &dir,
                &format!("{} ({rows} rows)", path.display()),
                rows as f64 * per_row,
                "scenario duration",
            )?;
            let name = path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let set = SetWriter::begin_named(&dir, &format!(".{name}.staging"))
                .map_err(InputError::from_display)?;
            Some((lock, set, name))
        }
    };
    let (mut sink, mut set) = match lock_and_set {
        None => (
            Sink::Stdout(std::io::BufWriter::new(std::io::stdout().lock())),
            None,
        ),
        Some((lock, mut set, name)) => {
            let w = set.create(&name)?;
            (Sink::File(w), Some((lock, set, name)))
        }
    };
    let extra = args
        .disturbance_columns
        .then_some((&run.disturbance, &plant));
    let mut line = String::with_capacity(512);
    line.push_str(CSV_HEADER);
    if extra.is_some() {
        for c in DisturbanceSet::COLUMNS {
            line.push(',');
            line.push_str(c);
        }
    }
    line.push('\n');
    let mut io_error: Option<std::io::Error> = sink.writer().write_all(line.as_bytes()).err();
    let mut bad_value: Option<String> = None;
    let mut written = 0usize;
    let bar = if args.quiet || rows < BAR_ROWS || args.out.is_none() {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(rows as u64)
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:30} {percent} % of {len} rows (eta {eta})",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    let stopped = simulate_open_loop_streamed(
        &plant,
        &run.disturbance,
        &scenario.initial,
        &scenario.input,
        &scenario.timing,
        DEFAULT_PITCH_LIMIT,
        |s| {
            if io_error.is_some() {
                return ControlFlow::Break(());
            }
            line.clear();
            if let Err(what) = write_row(&mut line, s, extra) {
                bad_value = Some(what);
                return ControlFlow::Break(());
            }
            if let Err(e) = sink.writer().write_all(line.as_bytes()) {
                io_error = Some(e);
                return ControlFlow::Break(());
            }
            written += 1;
            if written.is_multiple_of(65_536) {
                bar.set_position(written as u64);
            }
            ControlFlow::Continue(())
        },
    )
    .map_err(InputError::from_display)?;
    bar.finish_and_clear();
    let (flushed, csv_file) = match sink {
        Sink::Stdout(mut w) => (w.flush(), None),
        Sink::File(w) => (Ok(()), Some(w)),
    };
    let target = args
        .out
        .as_ref()
        .map_or("standard output".to_string(), |p| p.display().to_string());
    if let Some(e) = io_error.or(flushed.err()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe && args.out.is_none() {
            return Ok(());
        }
        anyhow::bail!("cannot write {target}: {e}; an earlier file there is unchanged");
    }
    let stop_reason = match (&bad_value, &stopped) {
        (Some(what), _) => Some(what.clone()),
        (None, Some(e)) => Some(e.to_string()),
        (None, None) => None,
    };
    if let (Some((_lock, mut set, name)), Some(csv_file)) = (set.take(), csv_file) {
        set.close(csv_file)
            .with_context(|| format!("cannot write {target}"))?;
        let sidecar_name = format!("{name}.json");
        let meta = serde_json::json!({
            "provenance": crate::guard::provenance(),
            "settings": {
                "scenario": args.scenario.as_ref().map(|p| p.display().to_string()),
                "duration": scenario.timing.duration,
                "step": scenario.timing.step,
                "output_interval": scenario.timing.output_interval,
                "eta": scenario.initial.eta.as_slice(),
                "nu": scenario.initial.nu.as_slice(),
                "vehicle": file.vehicle.as_ref().map(|p| p.display().to_string()),
                "input": format!("{:?}", scenario.input),
                "disturbances": without_nulls(serde_json::to_value(&config)?),
                "disturbance_columns": args.disturbance_columns,
            },
            "rows": written,
            "stopped": stop_reason,
        });
        set.add(&OutputFile::text(
            sidecar_name,
            serde_json::to_string_pretty(&meta)? + "\n",
        ))?;
        set.commit()
            .with_context(|| format!("cannot write {target}"))?;
    }
    if let Some(what) = bad_value {
        anyhow::bail!(
            "simulation stopped at {what} ({written} rows written, every value finite); check \
             the [disturbances] values (a wave height or current far outside any sea state)"
        );
    }
    if let Some(e) = stopped {
        anyhow::bail!("simulation stopped early ({written} rows written, all finite): {e}");
    }
    Ok(())
}

pub use experiments::study::output::fmt_f64;

/// `v` without its `null` entries (the settings left to the preset).
fn without_nulls(v: serde_json::Value) -> serde_json::Value {
    match v {
        serde_json::Value::Object(m) => m
            .into_iter()
            .filter(|(_, x)| !x.is_null())
            .map(|(k, x)| (k, without_nulls(x)))
            .collect(),
        other => other,
    }
}

/// The scenario's disturbance configuration with the command line's preset and seed on top.
fn effective_disturbances(
    file: &DisturbanceConfig,
    preset: Option<Preset>,
    seed: Option<u64>,
) -> DisturbanceConfig {
    let mut c = file.clone();
    if let Some(p) = preset {
        c.preset = p;
    }
    if let Some(s) = seed {
        c.seed = s;
    }
    c
}

/// One CSV row; `Err` names the first non-finite value (never written).
fn write_row(
    out: &mut String,
    s: &Sample,
    disturbance: Option<(&DisturbanceSet, &Remus)>,
) -> Result<(), String> {
    out.push_str(&fmt_f64((s.t * 1e9).round() / 1e9));
    for v in s.state.eta.iter().chain(s.state.nu.iter()) {
        out.push(',');
        out.push_str(&fmt_f64(*v));
    }
    if let Some((d, plant)) = disturbance {
        let snapshot = EulerForm(plant).snapshot(&s.state.to_euler_vector());
        for (name, v) in DisturbanceSet::COLUMNS
            .iter()
            .zip(d.columns(s.t, &snapshot))
        {
            if !v.is_finite() {
                return Err(format!(
                    "t = {} s: the disturbance column {name} is {v}",
                    s.t
                ));
            }
            out.push(',');
            out.push_str(&fmt_f64(v));
        }
    }
    out.push('\n');
    Ok(())
}

pub use experiments::study::output::write_atomically;
