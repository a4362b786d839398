//! `auvlab track`: a controller tracking one of the paper's references in closed loop.
//!
//! Writes `DIR/trajectory.csv` (one row per step: t, η_d, η, ν, τ, saturated) and
//! `DIR/summary.json` (provenance, settings and every metric: the cost of paper eq. (58), ISE, IAE,
//! Mp, effort, chattering, RMS and peak errors after 5 s — `null` when the run has no
//! sample after 5 s —, saturation fraction, divergence) as a set (both new or both as they
//! were), and prints a short summary. The trajectory streams to disk as the loop runs, so a
//! run of any length takes constant memory. Definitions: `docs/experiments.md`.

use crate::InputError;
use crate::simulate::fmt_f64;
use anyhow::Context;
use auv_core::{DOF_NAMES, InvalidValue, Tau};
use auv_dynamics::Remus;
use disturbances::Preset;
use experiments::closed_loop::DEFAULT_STEP;
use experiments::closed_loop::Observer;
use experiments::controllers::{ControllerKind, ControllerParams};
use experiments::reference::DEFAULT_PREFILTER_TAU;
use experiments::study::output::{OutputFile, SetWriter};
use experiments::{
    Case, CaseSpec, DisturbanceSampling, ExperimentError, MpMode, Protocol, RunResult, StartMode,
    TraceRecorder, TraceRow, Trajectory,
};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Disturbance sampling on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SamplingArg {
    /// Evaluated once per step and held (default).
    Held,
    /// Evaluated at each RK4 stage.
    Stage,
}

/// Arguments of `auvlab track`.
#[derive(Debug, clap::Args)]
pub struct TrackArgs {
    /// Controller: ans (the paper's ANS; tuned by IGWO = ANSIGWO), qpso-mpc, anfsga, anfsmc
    /// (the paper's baselines), linear-mpc (clarabel cross-check), ctc (exact-model computed
    /// torque, the yardstick).
    #[arg(long, value_name = "NAME")]
    pub controller: String,
    /// Reference trajectory: paper (paper eqs. (59)–(61)), straight (Fig. 7), spiral
    /// (paper eqs. (62)–(63)).
    #[arg(long, value_name = "NAME")]
    pub trajectory: String,
    /// Disturbance preset (none, calm, paper, rough). Without it no disturbance acts and the
    /// plant is the nominal vehicle.
    #[arg(long, value_name = "PRESET")]
    pub disturbances: Option<Preset>,
    /// Disturbance seed (and qpso-mpc's swarm); default 0. Without --disturbances it changes
    /// nothing for the deterministic controllers (a warning says so).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Controller parameters (TOML table; ctc: `omega = 5.0`). Default: the controller's.
    #[arg(long, value_name = "FILE.toml")]
    pub params: Option<PathBuf>,
    /// Output directory for trajectory.csv and summary.json (created; locked while the run
    /// writes it).
    #[arg(long, value_name = "DIR", default_value = ".")]
    pub out: PathBuf,
    /// No progress bar (shown for long runs only, on a terminal).
    #[arg(long, short = 'q')]
    pub quiet: bool,
    /// Vehicle, step, duration, force limits and sampling of the loop.
    #[command(flatten)]
    pub case: LoopArgs,
}

/// The default of `--vehicle`.
pub(crate) const DEFAULT_VEHICLE: &str = "prestero";

/// The loop's vehicle and settings, shared by `track` and `tune`.
#[derive(Debug, clap::Args)]
pub struct LoopArgs {
    /// Vehicle: an embedded one by name (prestero: Prestero's REMUS 100 with his
    /// Y_v|v| = -1310; prestero-yvv131: the same with the symmetric Y_v|v| = -131) or a
    /// vehicle file (TOML, Prestero's names; a name wins over a file of the same name: write
    /// ./NAME for the file).
    #[arg(long, value_name = "NAME|FILE.toml", default_value = DEFAULT_VEHICLE)]
    pub vehicle: String,
    /// Integration step (s); also the control period unless --control-period is given.
    #[arg(long, value_name = "S", default_value_t = DEFAULT_STEP, allow_negative_numbers = true)]
    pub step: f64,
    /// Control period (s), a positive whole multiple of --step: the controller runs every
    /// control period and its output is held in between. Default: the step.
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub control_period: Option<f64>,
    /// Time constant (s) of the critically damped prefilter on the reference's steps (case 1:
    /// the Z step and the attitude set-points); 0 = the paper's literal steps from t = 0.
    #[arg(long, value_name = "SECONDS", default_value_t = DEFAULT_PREFILTER_TAU, allow_negative_numbers = true)]
    pub prefilter: f64,
    /// Initial state: origin (the trajectory's rest start; case 1: at the origin, 4 m from
    /// X_d(0)) or on-reference (eta(0) = eta_d(0), nu(0) = J^-1 eta_d'(0)).
    #[arg(long, value_name = "MODE", default_value = "origin", value_parser = start_parser())]
    pub start: StartMode,
    /// Overshoot Mp in the cost (paper eq. (58)): offset (relative to the initial offset), literal
    /// (the paper's printed (zeta_d - zeta)/zeta x 100 %), textbook (step-response overshoot).
    #[arg(long, value_name = "MODE", default_value = "offset", value_parser = mp_parser())]
    pub mp: MpMode,
    /// Duration (s). Default: the trajectory's (20 s; spiral one lap, 52.36 s).
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Per-axis force limits X,Y,Z,K,M,N (N, N m; "inf" for none).
    /// Default: 300,8000,1000,10,200,200.
    #[arg(
        long,
        value_name = "X,Y,Z,K,M,N",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub tau_max: Option<Vec<f64>>,
    /// Disturbance sampling within a step.
    #[arg(long, value_enum, default_value_t = SamplingArg::Held)]
    pub sampling: SamplingArg,
}

use clap::builder::TypedValueParser as _;

fn start_parser() -> impl clap::builder::TypedValueParser<Value = StartMode> {
    clap::builder::PossibleValuesParser::new(StartMode::NAMES)
        .map(|s| s.parse::<StartMode>().expect("a possible value"))
}

fn mp_parser() -> impl clap::builder::TypedValueParser<Value = MpMode> {
    clap::builder::PossibleValuesParser::new(MpMode::NAMES)
        .map(|s| s.parse::<MpMode>().expect("a possible value"))
}

impl LoopArgs {
    /// The protocol of these arguments.
    pub(crate) fn protocol(&self) -> Protocol {
        let mut p = Protocol::default();
        p.prefilter = self.prefilter;
        p.start = self.start;
        p.mp = self.mp;
        p.control_period = self.control_period;
        p
    }
}

/// The settings recorded in summary.json.
#[derive(Debug, Serialize)]
struct Settings<'a> {
    controller: &'a str,
    trajectory: &'a str,
    disturbances: &'a str,
    seed: u64,
    step: f64,
    duration: f64,
    /// Infinite limits are written as null.
    tau_max: [f64; 6],
    params: Option<serde_json::Value>,
    params_file: Option<String>,
    /// The vehicle's name or file, as given (default `prestero`).
    vehicle: &'a str,
    sampling: DisturbanceSampling,
    prefilter_tau: f64,
    start: StartMode,
    // The Mp mode is the result's `mp_mode` (a settings key `mp` would collide with the
    // result's total Mp).
    /// The controller's period (s): the step unless --control-period was given.
    control_period: f64,
    initial_eta: [f64; 6],
    initial_nu: [f64; 6],
}

#[derive(Debug, Serialize)]
struct Summary<'a> {
    /// Program, version, git revision and command line.
    provenance: serde_json::Value,
    #[serde(flatten)]
    settings: Settings<'a>,
    #[serde(flatten)]
    result: &'a RunResult,
}

pub(crate) fn read_table(path: &Path) -> anyhow::Result<toml::Table> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError::from_display(format!("cannot read {}: {e}", path.display())))?;
    toml::from_str(&text).map_err(|e| InputError::from_display(format!("{}: {e}", path.display())))
}

/// The vehicle of `--vehicle`: an embedded one by name, else a vehicle file.
pub(crate) fn vehicle(arg: &str) -> anyhow::Result<Remus> {
    let names = || {
        auv_dynamics::VEHICLE_NAMES
            .iter()
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
            .join(", ")
    };
    if auv_dynamics::VEHICLE_NAMES.iter().any(|(n, _)| *n == arg) {
        return Remus::named(arg).map_err(InputError::from_display);
    }
    let path = Path::new(arg);
    if !path.is_file() {
        return Err(InputError::from_display(format!(
            "--vehicle: {arg:?} is neither a vehicle name (allowed: {}) nor a vehicle file (TOML)",
            names()
        )));
    }
    auv_dynamics::RemusParams::from_file(path)
        .and_then(Remus::new)
        .map_err(|e| InputError::from_display(format!("--vehicle: {e}")))
}

/// An experiments error as an input error, naming the flag for the protocol's fields.
fn input_error(e: ExperimentError) -> anyhow::Error {
    match e {
        ExperimentError::Invalid(InvalidValue {
            field, value, rule, ..
        }) if field == "prefilter" || field == "control_period" => {
            InputError::from_display(format!(
                "--{}: invalid value {value}: {rule}",
                field.replace('_', "-")
            ))
        }
        e => InputError::from_display(e),
    }
}

impl LoopArgs {
    /// The case of `trajectory` under `disturbances` with these flags, as data (checked:
    /// every problem is an input error naming the flag).
    pub(crate) fn spec(
        &self,
        trajectory: &str,
        disturbances: Option<Preset>,
    ) -> anyhow::Result<CaseSpec> {
        Trajectory::by_name(trajectory).map_err(InputError::from_display)?;
        vehicle(&self.vehicle)?;
        let tau_max = match self.tau_max.as_deref() {
            None => None,
            Some(v) if v.len() == 6 => {
                for (axis, x) in ["X", "Y", "Z", "K", "M", "N"].iter().zip(v) {
                    if x.is_nan() || *x <= 0.0 {
                        return Err(InputError::from_display(format!(
                            "--tau-max: the {axis} limit is {x}; every limit must be > 0 \
                             (N or N m; inf for none)"
                        )));
                    }
                }
                CaseSpec::limits_from(&Tau::from_iterator(v.iter().copied()))
            }
            Some(v) => {
                return Err(InputError::from_display(format!(
                    "--tau-max needs 6 comma-separated values X,Y,Z,K,M,N, got {}",
                    v.len()
                )));
            }
        };
        let spec = CaseSpec {
            trajectory: trajectory.to_string(),
            disturbances,
            step: self.step,
            duration: self.duration,
            tau_max,
            vehicle: (self.vehicle != DEFAULT_VEHICLE).then(|| self.vehicle.clone()),
            sampling: match self.sampling {
                SamplingArg::Held => DisturbanceSampling::HeldPerStep,
                SamplingArg::Stage => DisturbanceSampling::PerStage,
            },
            protocol: self.protocol(),
            overrides: None,
        };
        self.protocol().validate(self.step).map_err(input_error)?;
        Ok(spec)
    }
}

/// Prepares the closed-loop case (vehicle, reference, settings, protocol, disturbance
/// realisation) of `trajectory` under `disturbances` realised with `seed`; every problem is
/// an input error naming the flag or field.
pub(crate) fn build_case(
    trajectory: &str,
    disturbances: Option<Preset>,
    seed: u64,
    a: &LoopArgs,
) -> anyhow::Result<Case> {
    a.spec(trajectory, disturbances)?
        .build(seed)
        .map_err(input_error)
}

/// Bytes per row of trajectory.csv, for the disk-space check (measured: 440-470).
const TRACE_ROW_BYTES: f64 = 470.0;
/// Runs longer than this many rows draw a progress bar.
const BAR_ROWS: usize = 200_000;

/// Streams trajectory.csv as the loop runs (constant memory); the first write error stops
/// the writing and is reported after the run.
struct TraceWriter<W: Write> {
    out: W,
    line: String,
    error: Option<std::io::Error>,
    rows: u64,
    bar: ProgressBar,
}

impl<W: Write> Observer for TraceWriter<W> {
    fn observe(&mut self, row: &TraceRow) {
        if self.error.is_some() {
            return;
        }
        self.line.clear();
        row.write_csv(&mut self.line, fmt_f64);
        if let Err(e) = self.out.write_all(self.line.as_bytes()) {
            self.error = Some(e);
        }
        self.rows += 1;
        if self.rows.is_multiple_of(65_536) {
            self.bar.set_position(self.rows);
        }
    }
}

/// Warns when the parameter file was made by `auvlab tune` on other settings than this run
/// (its `cost` then does not apply), naming each differing setting.
fn warn_tuned_elsewhere(file: &Path, table: &toml::Table, here: &[(&str, toml::Value)]) {
    let Some(toml::Value::Table(tuned)) = table.get("settings") else {
        return;
    };
    let mut differ = Vec::new();
    for (key, value) in here {
        let Some(theirs) = tuned.get(*key) else {
            continue;
        };
        let same = match (key, theirs, value) {
            (_, toml::Value::Float(a), toml::Value::Float(b)) => a.to_bits() == b.to_bits(),
            (_, toml::Value::Array(a), toml::Value::Array(b)) => {
                a.len() == b.len()
                    && a.iter().zip(b).all(|(x, y)| match (x, y) {
                        (toml::Value::Float(x), toml::Value::Float(y)) => {
                            x.to_bits() == y.to_bits()
                        }
                        _ => x == y,
                    })
            }
            _ => theirs == value,
        };
        let seed_in_list = *key == "seed"
            && tuned
                .get("seeds")
                .and_then(toml::Value::as_array)
                .is_some_and(|l| l.contains(value));
        if !same && !seed_in_list {
            differ.push(format!("{key} = {theirs} (this run: {value})"));
        }
    }
    if !differ.is_empty() {
        eprintln!(
            "warning: {} was tuned with other settings than this run: {}; its recorded cost \
             does not apply here (the parameters are used as they are)",
            file.display(),
            differ.join(", ")
        );
    }
}

/// Runs `auvlab track`.
pub fn run(args: TrackArgs) -> anyhow::Result<()> {
    let seed = args.seed.unwrap_or(0);
    let case = build_case(&args.trajectory, args.disturbances, seed, &args.case)?;
    let params = args.params.as_deref().map(read_table).transpose()?;
    // The file's parameters, typed (its metadata stripped): what the controller runs with
    // and what the summary records.
    let kind = ControllerKind::parse(&args.controller).map_err(InputError::from_display)?;
    let typed = ControllerParams::read(kind, params.as_ref()).map_err(InputError::from_display)?;
    let mut controller = case
        .controller_with(&typed)
        .map_err(InputError::from_display)?;
    if let Some(s) = args.seed
        && args.disturbances.is_none()
        && !kind.is_stochastic()
    {
        eprintln!(
            "warning: --seed {s} changes nothing: without --disturbances no disturbance acts \
             and {} is deterministic (the seed drives the disturbance realisation and \
             qpso-mpc's swarm)",
            args.controller
        );
    }
    let (trajectory, settings, tau_max) = (&case.reference, &case.settings, case.tau_max);
    let preset = args.disturbances.unwrap_or(Preset::None);
    let prefilter_tau = trajectory.prefilter().tau();
    if let (Some(file), Some(table)) = (&args.params, &params) {
        use toml::Value as V;
        warn_tuned_elsewhere(
            file,
            table,
            &[
                ("trajectory", V::String(args.trajectory.clone())),
                ("disturbances", V::String(preset.name().into())),
                ("seed", V::Integer(seed as i64)),
                ("step", V::Float(settings.step)),
                ("duration", V::Float(settings.duration)),
                (
                    "tau_max",
                    V::Array(tau_max.iter().map(|&t| V::Float(t)).collect()),
                ),
                ("vehicle", V::String(args.case.vehicle.clone())),
                ("prefilter", V::Float(prefilter_tau)),
                ("start", V::String(args.case.start.name().into())),
                ("mp", V::String(settings.mp.name().into())),
                ("control_period", V::Float(settings.control_period())),
            ],
        );
    }

    // The output is checked, locked and known to fit before the loop starts.
    let rows = case.settings.steps().map_err(|e| input_error(e.into()))? + 1;
    let _lock = crate::guard::out_dir(&args.out)?;
    crate::guard::room_on_disk(
        &args.out,
        &format!("trajectory.csv ({rows} rows)"),
        rows as f64 * TRACE_ROW_BYTES,
        "--duration",
    )?;
    let mut set = SetWriter::begin(&args.out).map_err(InputError::from_display)?;
    let csv_path = args.out.join("trajectory.csv");
    let json_path = args.out.join("summary.json");
    let mut file = set.create("trajectory.csv")?;
    writeln!(file, "{}", TraceRecorder::HEADER)
        .with_context(|| format!("cannot write {}", csv_path.display()))?;
    let bar = if args.quiet || rows < BAR_ROWS {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(rows as u64)
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:30} {percent} % of {len} steps (eta {eta})",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    let mut trace = TraceWriter {
        out: file,
        line: String::with_capacity(512),
        error: None,
        rows: 0,
        bar,
    };
    let result = case
        .run(controller.as_mut(), &mut trace)
        .map_err(InputError::from_display)?;
    trace.bar.finish_and_clear();
    if let Some(e) = trace.error {
        anyhow::bail!(
            "cannot write {}: {e}; nothing in {} was replaced",
            csv_path.display(),
            args.out.display()
        );
    }
    set.close(trace.out)?;

    let summary = Summary {
        provenance: crate::guard::provenance(),
        settings: Settings {
            controller: &args.controller,
            trajectory: &args.trajectory,
            disturbances: preset.name(),
            seed,
            step: settings.step,
            duration: settings.duration,
            tau_max: std::array::from_fn(|j| tau_max[j]),
            // Every parameter the controller ran with (defaults filled in).
            params: Some(
                serde_json::to_value(typed.to_table())
                    .context("controller parameters are not representable as JSON")?,
            ),
            params_file: args.params.as_ref().map(|p| p.display().to_string()),
            vehicle: &args.case.vehicle,
            sampling: settings.sampling,
            prefilter_tau,
            start: args.case.start,
            control_period: settings.control_period(),
            initial_eta: std::array::from_fn(|j| settings.initial.eta[j]),
            initial_nu: std::array::from_fn(|j| settings.initial.nu[j]),
        },
        result: &result,
    };
    let json = serde_json::to_string_pretty(&summary)?;
    set.add(&OutputFile::text("summary.json", json))?;
    set.commit()?;

    let m = &result.metrics;
    say!(
        "{} on {} (disturbances {}, seed {}): J = {:.4}  [ISE {:.4}, IAE {:.4}, Mp ({}) {:.2} %]  {} steps, {:.2} ms",
        args.controller,
        args.trajectory,
        preset.name(),
        seed,
        m.cost,
        m.ise,
        m.iae,
        m.mp_mode,
        m.mp,
        result.steps,
        result.wall_time_s * 1e3
    );
    let per_dof = |v: &[f64; 6]| {
        DOF_NAMES
            .iter()
            .zip(v)
            .map(|(n, x)| format!("{n} {x:.3e}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    say!(
        "  J before {} s {:.4}, after {:.4}",
        m.settle_time,
        m.cost_transient,
        m.cost_steady
    );
    let absent = || format!("n/a (no sample after {} s)", m.settle_time);
    say!(
        "  rms error after {} s: {}",
        m.settle_time,
        m.rms_error.as_ref().map_or_else(absent, per_dof)
    );
    say!(
        "  peak error after {} s: {}",
        m.settle_time,
        m.peak_error.as_ref().map_or_else(absent, per_dof)
    );
    say!(
        "  effort {:.4e}, chattering {:.4e}, saturated {:.1} % of steps",
        m.effort,
        m.chattering,
        100.0 * m.saturation_fraction
    );
    say!("  wrote {} and {}", csv_path.display(), json_path.display());
    if result.diverged {
        anyhow::bail!(
            "the closed loop left the envelope at t = {} s: {} (cost J_fail = {}; outputs written)",
            result.t_end,
            result.reason.as_deref().unwrap_or("unknown"),
            m.cost
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streamed_rows_are_the_recorders_csv() {
        let case = Case::standard("paper", Some(Preset::Paper), 3).unwrap();
        let mut c = case.controller("anfsmc", None).unwrap();
        let mut rec = TraceRecorder::default();
        case.run(c.as_mut(), &mut rec).unwrap();
        // The writer `auvlab track` streams trajectory.csv through, fed the same run.
        let mut writer = TraceWriter {
            out: Vec::new(),
            line: String::new(),
            error: None,
            rows: 0,
            bar: ProgressBar::hidden(),
        };
        for r in &rec.rows {
            writer.observe(r);
        }
        assert!(writer.error.is_none());
        assert_eq!(writer.rows, rec.rows.len() as u64);
        let streamed = format!(
            "{}\n{}",
            TraceRecorder::HEADER,
            String::from_utf8(writer.out).unwrap()
        );
        assert_eq!(streamed, rec.to_csv(fmt_f64));
        assert!(rec.rows.iter().any(|r| r.saturated));
    }
}
