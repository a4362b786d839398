//! The fuzzy sliding-mode baselines ANFSGA and ANFSMC (crate `baselines`) in the closed loop
//! of `experiments`: tracking of the paper's case without disturbances (peak and RMS errors
//! after 5 s, the cost of paper eq. (58), saturation), determinism, and a disturbed run.
//!
//! `cargo test --release -p experiments --test anfs -- --ignored --nocapture` prints the
//! figures of `docs/baselines.md` ("Measured"; 8 seeds of the `paper` preset).

use auv_core::{Controller, NoDisturbance};
use auv_dynamics::Remus;
use baselines::anfsga::{AnfsgaController, AnfsgaParams, AnfsgaSettings, ApproximatorInputs};
use baselines::anfsmc::{AnfsmcController, AnfsmcParams, AnfsmcSettings};
use disturbances::{DisturbanceConfig, Preset};
use experiments::{
    ClosedLoopSettings, DEFAULT_TAU_MAX, RunResult, TraceRecorder, Trajectory, run_closed_loop,
};

const STEP: f64 = 0.01;

fn anfsga(model: &Remus) -> AnfsgaController {
    AnfsgaController::new(
        AnfsgaParams::default(),
        AnfsgaSettings::new(STEP, DEFAULT_TAU_MAX),
        model,
    )
    .unwrap()
}

fn anfsmc(model: &Remus) -> AnfsmcController {
    AnfsmcController::new(
        AnfsmcParams::default(),
        AnfsmcSettings::new(STEP, DEFAULT_TAU_MAX),
        model,
    )
    .unwrap()
}

fn undisturbed(c: &mut dyn Controller, trace: &mut TraceRecorder) -> RunResult {
    let model = Remus::prestero();
    let traj = Trajectory::by_name("paper").unwrap();
    let s = ClosedLoopSettings::for_trajectory(&traj);
    run_closed_loop(&model, &NoDisturbance, c, &traj, &s, trace).unwrap()
}

fn disturbed(c: &mut dyn Controller, seed: u64) -> RunResult {
    let model = Remus::prestero();
    let traj = Trajectory::by_name("paper").unwrap();
    let s = ClosedLoopSettings::for_trajectory(&traj);
    let real = DisturbanceConfig::from_preset(Preset::Paper, seed)
        .resolve()
        .unwrap()
        .realise(model.params(), s.duration)
        .unwrap();
    let plant = Remus::new(real.plant.clone()).unwrap();
    run_closed_loop(&plant, &real.disturbance, c, &traj, &s, &mut ()).unwrap()
}

fn summary(name: &str, r: &RunResult) -> String {
    let m = &r.metrics;
    format!(
        "{name:<28} J {:>8.3}  peak pos [cm] {:>6.2} {:>6.2} {:>6.2}  peak att [deg] {:>6.2} {:>6.2} {:>6.2}  \
         rms [cm|deg] {:.2} {:.2} {:.2} {:.2} {:.2} {:.2}  sat {:.4}  div {}",
        r.cost(),
        m.peak_error.unwrap()[0] * 100.0,
        m.peak_error.unwrap()[1] * 100.0,
        m.peak_error.unwrap()[2] * 100.0,
        m.peak_error.unwrap()[3].to_degrees(),
        m.peak_error.unwrap()[4].to_degrees(),
        m.peak_error.unwrap()[5].to_degrees(),
        m.rms_error.unwrap()[0] * 100.0,
        m.rms_error.unwrap()[1] * 100.0,
        m.rms_error.unwrap()[2] * 100.0,
        m.rms_error.unwrap()[3].to_degrees(),
        m.rms_error.unwrap()[4].to_degrees(),
        m.rms_error.unwrap()[5].to_degrees(),
        m.saturation_fraction,
        r.diverged
    )
}

/// The acceptance of the ANS controller (experiments/tests/ans.rs), applied to a baseline:
/// after 5 s the position error stays below 5 cm and the attitude error below 3°; the run
/// never diverges, never saturates for more than 10 % of its steps, τ is finite and inside
/// τ_max at every step, and the state stays finite.
fn assert_tracks(name: &str, c: &mut dyn Controller) -> RunResult {
    let mut trace = TraceRecorder::default();
    let r = undisturbed(c, &mut trace);
    println!("{}", summary(name, &r));
    assert!(!r.diverged, "{name}: {:?}", r.reason);
    let m = &r.metrics;
    for j in 0..3 {
        assert!(
            m.peak_error.unwrap()[j] < 0.05,
            "{name} dof {j}: {} m",
            m.peak_error.unwrap()[j]
        );
    }
    for j in 3..6 {
        assert!(
            m.peak_error.unwrap()[j] < 3f64.to_radians(),
            "{name} dof {j}: {} rad",
            m.peak_error.unwrap()[j]
        );
    }
    assert!(
        m.saturation_fraction < 0.1,
        "{name}: saturated {}",
        m.saturation_fraction
    );
    for row in &trace.rows {
        for i in 0..6 {
            assert!(
                row.tau[i].is_finite() && row.tau[i].abs() <= DEFAULT_TAU_MAX[i] * (1.0 + 1e-12)
            );
        }
        assert!(row.state.is_finite());
    }
    assert!(r.cost().is_finite() && r.cost() < 1e3);
    r
}

#[test]
fn anfsga_tracks_the_paper_case() {
    let model = Remus::prestero();
    assert_tracks("anfsga", &mut anfsga(&model));
}

#[test]
fn anfsmc_tracks_the_paper_case() {
    let model = Remus::prestero();
    assert_tracks("anfsmc", &mut anfsmc(&model));
}

#[test]
fn the_spec_table_is_a_weaker_anfsga() {
    // What the departures from the standard form buy (docs/baselines.md#anfsga-baselinesanfsga):
    // the standard-form table, error inputs and |θ| ≤ 30 leave decimetres of error on this vehicle.
    let model = Remus::prestero();
    let settings = AnfsgaSettings {
        theta_max: 30.0,
        sigma: 1e-3,
        ..AnfsgaSettings::new(STEP, DEFAULT_TAU_MAX).with_inputs(ApproximatorInputs::Errors)
    };
    let mut spec = AnfsgaController::new(AnfsgaParams::spec_table(), settings, &model).unwrap();
    let r_spec = undisturbed(&mut spec, &mut TraceRecorder::default());
    let r_ours = undisturbed(&mut anfsga(&model), &mut TraceRecorder::default());
    let peak = |r: &RunResult| {
        r.metrics.peak_error.unwrap()[..3]
            .iter()
            .cloned()
            .fold(0.0, f64::max)
    };
    println!("{}\n{}", summary("spec", &r_spec), summary("ours", &r_ours));
    assert!(
        peak(&r_ours) * 5.0 < peak(&r_spec),
        "{} vs {}",
        peak(&r_ours),
        peak(&r_spec)
    );
    assert!(r_ours.cost() < r_spec.cost());
}

#[test]
fn runs_are_deterministic_and_reset_restores_the_initial_state() {
    let model = Remus::prestero();
    let controllers: [Box<dyn Fn() -> Box<dyn Controller>>; 2] = [
        Box::new(|| Box::new(anfsga(&Remus::prestero()))),
        Box::new(|| Box::new(anfsmc(&Remus::prestero()))),
    ];
    let _ = model;
    for make in &controllers {
        let mut a = make();
        let mut b = make();
        let ra = disturbed(a.as_mut(), 3);
        let rb = disturbed(b.as_mut(), 3);
        assert_eq!(ra.cost().to_bits(), rb.cost().to_bits(), "{}", a.name());
        // The same controller, reset, repeats the run bit for bit.
        a.reset();
        let again = disturbed(a.as_mut(), 3);
        assert_eq!(ra.cost().to_bits(), again.cost().to_bits(), "{}", a.name());
        let mut t1 = TraceRecorder::default();
        let mut t2 = TraceRecorder::default();
        a.reset();
        undisturbed(a.as_mut(), &mut t1);
        a.reset();
        undisturbed(a.as_mut(), &mut t2);
        assert_eq!(t1, t2, "{}", a.name());
        // Another seed is another run.
        let other = disturbed(b.as_mut(), 4);
        assert_ne!(ra.cost(), other.cost());
    }
}

#[test]
fn disturbed_runs_stay_bounded() {
    let model = Remus::prestero();
    let mut cs: [Box<dyn Controller>; 2] = [Box::new(anfsga(&model)), Box::new(anfsmc(&model))];
    for c in cs.iter_mut() {
        for seed in [1, 2] {
            c.reset();
            let r = disturbed(c.as_mut(), seed);
            println!("{}", summary(&format!("{} seed {seed}", c.name()), &r));
            assert!(!r.diverged, "{} seed {seed}: {:?}", c.name(), r.reason);
            let m = &r.metrics;
            assert!(
                m.peak_error.unwrap()[..3].iter().all(|&e| e < 0.5),
                "{}: {:?}",
                c.name(),
                m.peak_error
            );
            assert!(
                m.saturation_fraction < 0.2,
                "{}: {}",
                c.name(),
                m.saturation_fraction
            );
        }
    }
}

#[test]
#[ignore = "prints the figures of docs/baselines.md"]
fn report() {
    let model = Remus::prestero();
    let base = AnfsgaSettings::new(STEP, DEFAULT_TAU_MAX);
    let spec_ga = AnfsgaSettings {
        theta_max: 30.0,
        sigma: 1e-3,
        ..base.clone().with_inputs(ApproximatorInputs::Errors)
    };
    let mk_ga = |p: AnfsgaParams, s: &AnfsgaSettings| -> Box<dyn Controller> {
        Box::new(AnfsgaController::new(p, s.clone(), &model).unwrap())
    };
    let mk_mc = |p: AnfsmcParams, s: AnfsmcSettings| -> Box<dyn Controller> {
        Box::new(AnfsmcController::new(p, s, &model).unwrap())
    };
    let spec_mc = AnfsmcSettings {
        w_max: 50.0,
        ..AnfsmcSettings::new(STEP, DEFAULT_TAU_MAX)
    };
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
    let seeds: u64 = std::env::var("ANFS_SEEDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(8);
    for (name, c) in variants.iter_mut() {
        c.reset();
        let t0 = std::time::Instant::now();
        let r = undisturbed(c.as_mut(), &mut TraceRecorder::default());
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
            let m = &r.metrics;
            pos = pos.max(
                m.peak_error.unwrap()[..3]
                    .iter()
                    .cloned()
                    .fold(0.0, f64::max),
            );
            att = att.max(
                m.peak_error.unwrap()[3..]
                    .iter()
                    .cloned()
                    .fold(0.0, f64::max),
            );
            sat = sat.max(m.saturation_fraction);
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
