//! Golden closed-loop results on the paper case (paper eqs. (59)–(61)) with the `paper`
//! disturbances:
//!
//! * the tuned defaults' costs (paper eq. (58)): the embedded ANS (IGWO-tuned) and ANFSGA
//!   (GA-tuned) parameters evaluated on the cases recorded in their files, exactly as
//!   `tests/tuned_defaults.rs` does, but pinned to the bit (that test allows 10⁻⁹ relative);
//! * closed-loop traces of ANS, ANFSGA, ANFSMC, CTC and QPSO-MPC (a short run) for one seed:
//!   η, ν and τ at fixed sample times, a hash of the whole trace and the cost.
//!
//! The values are in `tests/golden/{tuned_defaults,traces}.txt`. Each is computed with the
//! run-time dispatch as this CPU allows and again with the portable code forced
//! ([`metaheuristics::simd::force_portable`]: QPSO-MPC's swarm and every tuning run go
//! through the optimiser's kernels); both must give the file's bits. If a move is intended,
//! regenerate with `cargo xtask bless` in a commit of its own with the before/after figures.

use auvlab_golden::{FNV1A_START, Line, fnv1a};
mod common;

use common::recorded_cases;
use disturbances::Preset;
use experiments::{Case, TraceRecorder};
use std::path::{Path, PathBuf};

/// The seed of the traces' disturbance realisation (and of QPSO-MPC's swarm).
const TRACE_SEED: u64 = 7;
/// The traced controllers and their run length (s; `None`: the case's full 20 s).
const TRACED: [(&str, Option<f64>); 5] = [
    ("ans", None),
    ("anfsga", None),
    ("anfsmc", None),
    ("ctc", None),
    ("qpso-mpc", Some(1.0)),
];
/// The sample times (s) whose η, ν, τ are pinned (those within the run).
const SAMPLE_TIMES: [f64; 8] = [0.0, 0.5, 1.0, 2.0, 5.0, 10.0, 15.0, 20.0];

fn tuned_defaults() -> Vec<Line> {
    let mut out = Vec::new();
    for (controller, text) in [
        ("ans", smc_controller::params::TUNED_TOML),
        ("anfsga", baselines::anfsga::TUNED_TOML),
    ] {
        let cases = recorded_cases(text);
        let mut sum = 0.0;
        for (seed, case) in &cases {
            let r = case.evaluate(controller, None).unwrap();
            out.push(Line::float(
                format!("{controller}/seed{seed}/cost"),
                r.cost(),
            ));
            sum += r.cost();
        }
        out.push(Line::float(
            format!("{controller}/mean_cost"),
            sum / cases.len() as f64,
        ));
    }
    out
}

fn traces() -> Vec<Line> {
    let mut out = Vec::new();
    for (controller, duration) in TRACED {
        let mut case = Case::standard("paper", Some(Preset::Paper), TRACE_SEED).unwrap();
        if let Some(d) = duration {
            case.settings.duration = d;
        }
        let mut c = case.controller(controller, None).unwrap();
        let mut trace = TraceRecorder::default();
        let r = case.run(c.as_mut(), &mut trace).unwrap();
        let step = case.settings.step;
        for t in SAMPLE_TIMES
            .into_iter()
            .filter(|t| *t <= case.settings.duration)
        {
            let row = &trace.rows[(t / step).round() as usize];
            assert!(
                (row.t - t).abs() < 1e-9,
                "{controller}: sample at {}",
                row.t
            );
            for (name, v) in [
                ("eta", row.state.eta),
                ("nu", row.state.nu),
                ("tau", row.tau),
            ] {
                for (k, x) in v.iter().enumerate() {
                    out.push(Line::float(format!("{controller}/t{t}/{name}[{k}]"), *x));
                }
            }
        }
        let h = trace.rows.iter().fold(FNV1A_START, |h, row| {
            let values = row
                .state
                .eta
                .iter()
                .chain(row.state.nu.iter())
                .chain(row.tau.iter());
            fnv1a(h, values.copied())
        });
        out.push(Line::int(
            format!("{controller}/trace_fnv1a_rows{}", trace.rows.len()),
            h,
        ));
        out.push(Line::float(format!("{controller}/cost"), r.cost()));
    }
    out
}

/// The golden tests toggle a process-wide switch: one at a time.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

#[test]
fn tuned_defaults_costs_match_the_golden_file_on_both_code_paths() {
    let _one = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let header = "Golden costs of the embedded tuned defaults (crates/experiments/tests/golden.rs):                   paper eq. (58) of the ANS (IGWO) and ANFSGA (GA) defaults on the cases their                   files record. Columns: key, f64 bits in hex, readable decimal. Regenerate with                   `cargo xtask bless` (its own commit, with before/after figures).";
    check_both_paths(
        &golden_dir().join("tuned_defaults.txt"),
        header,
        tuned_defaults,
    );
}

#[test]
fn closed_loop_traces_match_the_golden_file_on_both_code_paths() {
    let _one = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let header = format!(
        "Golden closed-loop traces (crates/experiments/tests/golden.rs): paper case, paper          disturbances, seed {TRACE_SEED}; eta, nu, tau at t = {SAMPLE_TIMES:?} s, a hash of          every row and the cost (paper eq. (58)); qpso-mpc runs 1 s. Columns: key, f64 bits          (or integer) in hex, readable decimal. Regenerate with `cargo xtask bless` (its own          commit, with before/after figures)."
    );
    check_both_paths(&golden_dir().join("traces.txt"), &header, traces);
}

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// [`auvlab_golden::check_both_paths`] with the optimisers' portable switch.
fn check_both_paths(path: &Path, header: &str, compute: impl Fn() -> Vec<Line>) {
    if !metaheuristics::simd::cpu_has_avx2() {
        eprintln!("note: this CPU has no AVX2: both passes ran the portable code");
    }
    auvlab_golden::check_both_paths(path, header, compute, metaheuristics::simd::force_portable);
}
