//! The figures of `docs/baselines.md` ("Measured"): the fuzzy sliding-mode baselines ANFSGA and
//! ANFSMC, with their defaults and as the controllers' descriptions print them, on the
//! paper's case without disturbances and under the `paper` preset.
//!
//! `cargo run --release -p experiments --example anfs_report [seeds]`
//!
//! Prints, per variant, the undisturbed run (cost of paper eq. (58), peak and RMS errors after 5 s,
//! saturated fraction, wall time per run), then over seeds 1..=N (default 8) of the `paper`
//! preset the mean and standard deviation of the cost, the worst peak errors, the largest
//! saturated fraction and the number of diverged runs.

use auv_core::{Controller, NoDisturbance};
use auv_dynamics::Remus;
use auv_sim::testing::peak_errors;
use baselines::anfsga::{AnfsgaController, AnfsgaParams, AnfsgaSettings, ApproximatorInputs};
use baselines::anfsmc::{AnfsmcController, AnfsmcParams, AnfsmcSettings};
use disturbances::{DisturbanceConfig, Preset};
use experiments::{ClosedLoopSettings, DEFAULT_TAU_MAX, RunResult, Trajectory, run_closed_loop};

const STEP: f64 = 0.01;

fn undisturbed(c: &mut dyn Controller) -> RunResult {
    let model = Remus::prestero();
    let traj = Trajectory::by_name("paper").expect("known trajectory");
    let s = ClosedLoopSettings::for_trajectory(&traj);
    run_closed_loop(&model, &NoDisturbance, c, &traj, &s, &mut ()).expect("valid settings")
}

fn disturbed(c: &mut dyn Controller, seed: u64) -> RunResult {
    let model = Remus::prestero();
    let traj = Trajectory::by_name("paper").expect("known trajectory");
    let s = ClosedLoopSettings::for_trajectory(&traj);
    let real = DisturbanceConfig::from_preset(Preset::Paper, seed)
        .resolve()
        .and_then(|sp| sp.realise(model.params(), s.duration))
        .expect("the paper preset");
    let plant = Remus::new(real.plant.clone()).expect("a valid perturbed plant");
    run_closed_loop(&plant, &real.disturbance, c, &traj, &s, &mut ()).expect("valid settings")
}

fn summary(name: &str, r: &RunResult) -> String {
    let m = &r.metrics;
    let (p, q) = (
        m.peak_error.unwrap_or([f64::NAN; 6]),
        m.rms_error.unwrap_or([f64::NAN; 6]),
    );
    format!(
        "{name:<28} J {:>8.3}  peak pos [cm] {:>6.2} {:>6.2} {:>6.2}  peak att [deg] {:>6.2} {:>6.2} {:>6.2}  \
         rms [cm|deg] {:.2} {:.2} {:.2} {:.2} {:.2} {:.2}  sat {:.4}  div {}",
        r.cost(),
        p[0] * 100.0,
        p[1] * 100.0,
        p[2] * 100.0,
        p[3].to_degrees(),
        p[4].to_degrees(),
        p[5].to_degrees(),
        q[0] * 100.0,
        q[1] * 100.0,
        q[2] * 100.0,
        q[3].to_degrees(),
        q[4].to_degrees(),
        q[5].to_degrees(),
        m.saturation_fraction,
        r.diverged
    )
}

fn main() {
    let seeds: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(8);
    let model = Remus::prestero();
    let base = AnfsgaSettings::new(STEP, DEFAULT_TAU_MAX);
    let mut spec_ga = base.clone().with_inputs(ApproximatorInputs::Errors);
    spec_ga.theta_max = 30.0;
    spec_ga.sigma = 1e-3;
    let mk_ga = |p: AnfsgaParams, s: &AnfsgaSettings| -> Box<dyn Controller> {
        Box::new(AnfsgaController::new(p, s.clone(), &model).expect("valid settings"))
    };
    let mk_mc = |p: AnfsmcParams, s: AnfsmcSettings| -> Box<dyn Controller> {
        Box::new(AnfsmcController::new(p, s, &model).expect("valid settings"))
    };
    let mut spec_mc = AnfsmcSettings::new(STEP, DEFAULT_TAU_MAX);
    spec_mc.w_max = 50.0;
    let mut variants: Vec<(String, Box<dyn Controller>)> = vec![
        (
            "anfsga (defaults)".into(),
            mk_ga(AnfsgaParams::default(), &base),
        ),
        (
            "anfsga error inputs".into(),
            mk_ga(
                AnfsgaParams::default(),
                &base.clone().with_inputs(ApproximatorInputs::Errors),
            ),
        ),
        (
            "anfsga standard form".into(),
            mk_ga(AnfsgaParams::spec_table(), &spec_ga),
        ),
        (
            "anfsmc (defaults)".into(),
            mk_mc(
                AnfsmcParams::default(),
                AnfsmcSettings::new(STEP, DEFAULT_TAU_MAX),
            ),
        ),
        (
            "anfsmc standard form".into(),
            mk_mc(AnfsmcParams::spec_table(), spec_mc),
        ),
    ];
    for (name, c) in variants.iter_mut() {
        c.reset();
        let t0 = std::time::Instant::now();
        let r = undisturbed(c.as_mut());
        let wall = t0.elapsed().as_secs_f64();
        println!(
            "{}  ({:.2} ms/run)",
            summary(&format!("{name} (none)"), &r),
            wall * 1e3
        );
        let mut costs = Vec::new();
        let (mut pos, mut att, mut sat, mut div) = (0.0f64, 0.0f64, 0.0f64, 0);
        for seed in 1..=seeds {
            c.reset();
            let r = disturbed(c.as_mut(), seed);
            costs.push(r.cost());
            div += r.diverged as usize;
            let (p, a) = peak_errors(&r).unwrap_or((f64::NAN, f64::NAN));
            pos = pos.max(p);
            att = att.max(a);
            sat = sat.max(r.metrics.saturation_fraction);
        }
        let n = costs.len() as f64;
        let mean = costs.iter().sum::<f64>() / n;
        let sd =
            (costs.iter().map(|c| (c - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt();
        println!(
            "{name:<28} paper preset, {seeds} seeds: J {mean:.3} ± {sd:.3}; worst peak pos {:.2} cm, att {:.2} deg; max sat {sat:.4}; diverged {div}",
            pos * 100.0,
            att.to_degrees()
        );
    }
}
