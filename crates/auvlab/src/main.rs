//! `auvlab`: the command line of the auvlab workspace.
//!
//! Every subcommand lives in its own module; this file only parses and dispatches.
//! Bad input (a missing or unknown field, a value out of range) exits with code 2 and a
//! message that names the field; a run that fails at run time exits with code 1.

/// `println!` that ignores a closed standard output (the summary piped into `head`, say)
/// instead of panicking: the results are in the output files, the printed summary is a
/// convenience.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

mod compare;
mod guard;
mod optimize;
mod plot;
mod scenario;
mod simulate;
mod study;
mod track;
mod tune;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Simulation, control and optimisation of the REMUS 100 AUV (Prestero's 6-DOF model).
#[derive(Debug, Parser)]
#[command(name = "auvlab", version, about, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run the vehicle model open loop from a scenario file (or the embedded default).
    Simulate(simulate::SimulateArgs),
    /// Track a reference trajectory in closed loop and report the paper's cost (paper eq. (58)).
    Track(track::TrackArgs),
    /// Run a metaheuristic on a benchmark function, several seeded runs, and summarise.
    Optimize(optimize::OptimizeArgs),
    /// Tune a controller's parameters by a metaheuristic on the closed-loop cost (paper eq. (58)).
    Tune(tune::TuneArgs),
    /// Compare controllers over several seeds: the paper's Table 2 and paper eq. (64), quick form.
    Compare(compare::CompareArgs),
    /// Run one of the paper's studies (population, convergence, tracking, table2) or ours
    /// (sensitivity, robustness, tuning-variance): resumable, shardable, with statistics.
    Study(study::StudyArgs),
    /// Join the shard folders of one study into one folder with every result.
    Merge(study::MergeArgs),
    /// Draw every figure and table of the studies (PNG and SVG) and, with --report, the
    /// self-contained HTML report.
    Plot(plot::PlotArgs),
    /// Print a Slurm driver script: an array job of K study shards and a merge job after them.
    SlurmScript(study::SlurmArgs),
}

/// An error that is the user's input, not the program's failure: exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct InputError(pub String);

impl InputError {
    /// Wraps any displayable error as an input error.
    pub fn from_display(e: impl std::fmt::Display) -> anyhow::Error {
        anyhow::Error::new(InputError(e.to_string()))
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate(args) => simulate::run(args),
        Command::Optimize(args) => optimize::run(args),
        Command::Track(args) => track::run(args),
        Command::Tune(args) => tune::run(args),
        Command::Compare(args) => compare::run(args),
        Command::Study(args) => study::run(args),
        Command::Merge(args) => study::run_merge(args),
        Command::SlurmScript(args) => study::run_slurm(args),
        Command::Plot(args) => plot::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            if e.downcast_ref::<InputError>().is_some() {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}
