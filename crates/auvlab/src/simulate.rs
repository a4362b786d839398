//! `auvlab simulate`: the vehicle model open loop.

use crate::InputError;
use crate::scenario::{DEFAULT_SCENARIO, ScenarioFile};
use anyhow::Context;
use auv_core::VehicleDynamics;
use auv_dynamics::sim::{DEFAULT_PITCH_LIMIT, Sample, simulate_open_loop_partial};
use auv_dynamics::{EulerForm, Remus};
use disturbances::{DisturbanceConfig, DisturbanceSet, Preset};
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `auvlab simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// Scenario file (TOML). Without it, the embedded default: 20 s at 1.5 m/s, fins at zero.
    #[arg(long, value_name = "FILE.toml")]
    pub scenario: Option<PathBuf>,
    /// Output CSV (header t,x,y,z,phi,theta,psi,u,v,w,p,q,r; SI units, radians). Default: stdout.
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Disturbance preset (none, calm, paper, rough); overrides the scenario's
    /// `[disturbances] preset` and keeps its sub-table overrides. Default: the scenario's, or none.
    #[arg(long, value_name = "PRESET")]
    pub disturbances: Option<Preset>,
    /// Disturbance seed; overrides the scenario's `[disturbances] seed`.
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Append the disturbance at each row as columns: dist_x..dist_n (body force, N and N m),
    /// dist_du..dist_dr (lumped acceleration d_i), current_n, current_e, current_d (NED, m/s).
    #[arg(long)]
    pub disturbance_columns: bool,
}

/// Header of the output CSV.
pub const CSV_HEADER: &str = "t,x,y,z,phi,theta,psi,u,v,w,p,q,r";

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
    let run = spec
        .realise(scenario.model.params(), scenario.timing.duration)
        .map_err(InputError::from_display)?;
    // The plant carries the run's parametric uncertainty (identical to the nominal model
    // when uncertainty is off); it keeps the scenario's input limits.
    let plant = Remus::new(run.plant.clone())
        .and_then(|m| m.with_limits(*scenario.model.limits()))
        .map_err(InputError::from_display)?;
    let (samples, stopped) = simulate_open_loop_partial(
        &plant,
        &run.disturbance,
        &scenario.initial,
        &scenario.input,
        &scenario.timing,
        DEFAULT_PITCH_LIMIT,
    )
    .map_err(InputError::from_display)?;
    let extra = args
        .disturbance_columns
        .then_some((&run.disturbance, &plant));
    let mut text = String::with_capacity(samples.len() * 400);
    text.push_str(CSV_HEADER);
    if extra.is_some() {
        for c in DisturbanceSet::COLUMNS {
            text.push(',');
            text.push_str(c);
        }
    }
    text.push('\n');
    for s in &samples {
        write_row(&mut text, s, extra);
    }
    match &args.out {
        None => {
            let stdout = std::io::stdout();
            let mut lock = stdout.lock();
            lock.write_all(text.as_bytes())?;
        }
        Some(path) => write_atomically(path, text.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?,
    }
    if let Some(e) = stopped {
        anyhow::bail!(
            "simulation stopped early ({} rows written, all finite): {e}",
            samples.len()
        );
    }
    Ok(())
}

pub use experiments::study::output::fmt_f64;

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

fn write_row(out: &mut String, s: &Sample, disturbance: Option<(&DisturbanceSet, &Remus)>) {
    out.push_str(&fmt_f64((s.t * 1e9).round() / 1e9));
    for v in s.state.eta.iter().chain(s.state.nu.iter()) {
        out.push(',');
        out.push_str(&fmt_f64(*v));
    }
    if let Some((d, plant)) = disturbance {
        let snapshot = EulerForm(plant).snapshot(&s.state.to_euler_vector());
        for v in d.columns(s.t, &snapshot) {
            out.push(',');
            out.push_str(&fmt_f64(v));
        }
    }
    out.push('\n');
}

pub use experiments::study::output::write_atomically;
