//! `auvlab simulate`: the vehicle model open loop.

use crate::InputError;
use crate::scenario::{DEFAULT_SCENARIO, ScenarioFile};
use anyhow::Context;
use auv_core::NoDisturbance;
use auv_dynamics::sim::{DEFAULT_PITCH_LIMIT, Sample, simulate_open_loop_partial};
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
    let (samples, stopped) = simulate_open_loop_partial(
        &scenario.model,
        &NoDisturbance,
        &scenario.initial,
        &scenario.input,
        &scenario.timing,
        DEFAULT_PITCH_LIMIT,
    )
    .map_err(InputError::from_display)?;
    let mut text = String::with_capacity(samples.len() * 200);
    text.push_str(CSV_HEADER);
    text.push('\n');
    for s in &samples {
        write_row(&mut text, s);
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

/// Shortest round-trip representation; exponent form for very small or large magnitudes.
pub fn fmt_f64(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || (1e-4..1e15).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn write_row(out: &mut String, s: &Sample) {
    out.push_str(&fmt_f64((s.t * 1e9).round() / 1e9));
    for v in s.state.eta.iter().chain(s.state.nu.iter()) {
        out.push(',');
        out.push_str(&fmt_f64(*v));
    }
    out.push('\n');
}

/// Writes `bytes` to a temporary file beside `path`, then renames it into place.
pub fn write_atomically(path: &std::path::Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
    if let Some(d) = dir {
        std::fs::create_dir_all(d)?;
    }
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path)
}
