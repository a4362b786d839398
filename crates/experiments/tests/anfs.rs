//! The fuzzy sliding-mode baselines ANFSGA and ANFSMC (crate `baselines`) in the closed loop
//! of `experiments`: tracking of the paper's case without disturbances (peak and RMS errors
//! after 5 s, the cost of paper eq. (58), saturation), determinism, and a disturbed run.
//!
//! The figures of `docs/baselines.md` ("Measured"; 8 seeds of the `paper` preset) are printed
//! by `cargo run --release -p experiments --example anfs_report`.

use auv_core::{Controller, NoDisturbance};
use auv_dynamics::Remus;
use auv_sim::testing::{TrackingLimits, assert_tracks, peak_errors};
use baselines::anfsga::{AnfsgaController, AnfsgaParams, AnfsgaSettings, ApproximatorInputs};
use baselines::anfsmc::{AnfsmcController, AnfsmcParams, AnfsmcSettings};
use disturbances::{DisturbanceConfig, Preset};
use experiments::{
    ClosedLoopSettings, DEFAULT_TAU_MAX, RunResult, TraceRecorder, Trajectory, run_closed_loop,
};

const STEP: f64 = 0.01;

fn anfsga(model: &Remus) -> AnfsgaController {
    anfsga_at(model, STEP)
}

/// ANFSGA with its defaults for sample time `step`.
fn anfsga_at(model: &Remus, step: f64) -> AnfsgaController {
    AnfsgaController::new(
        AnfsgaParams::default(),
        AnfsgaSettings::new(step, DEFAULT_TAU_MAX),
        model,
    )
    .unwrap()
}

fn anfsmc(model: &Remus) -> AnfsmcController {
    anfsmc_at(model, STEP)
}

/// ANFSMC with its defaults for sample time `step`.
fn anfsmc_at(model: &Remus, step: f64) -> AnfsmcController {
    AnfsmcController::new(
        AnfsmcParams::default(),
        AnfsmcSettings::new(step, DEFAULT_TAU_MAX),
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
    disturbed_at(c, seed, STEP)
}

/// A disturbed run at `step` (also the control period; `c` must be built for it) on the
/// `paper` preset's plant and disturbance realisation for `seed`.
fn disturbed_at(c: &mut dyn Controller, seed: u64, step: f64) -> RunResult {
    let model = Remus::prestero();
    let traj = Trajectory::by_name("paper").unwrap();
    let s = ClosedLoopSettings::for_trajectory(&traj).with_step(step);
    let real = DisturbanceConfig::from_preset(Preset::Paper, seed)
        .resolve()
        .unwrap()
        .realise(model.params(), s.duration)
        .unwrap();
    let plant = Remus::new(real.plant.clone()).unwrap();
    run_closed_loop(&plant, &real.disturbance, c, &traj, &s, &mut ()).unwrap()
}

/// The acceptance of every controller ([`TrackingLimits::ACCEPTANCE`]) on the undisturbed
/// paper case, with a finite cost of eq. (58) below 1e3.
fn tracks(name: &str, c: &mut dyn Controller) {
    let mut trace = TraceRecorder::default();
    let r = undisturbed(c, &mut trace);
    assert_tracks(
        name,
        &r,
        &trace,
        &DEFAULT_TAU_MAX,
        &TrackingLimits::ACCEPTANCE,
    );
    assert!(
        r.cost().is_finite() && r.cost() < 1e3,
        "{name}: J {}",
        r.cost()
    );
}

#[test]
fn anfsga_tracks_the_paper_case() {
    let model = Remus::prestero();
    tracks("anfsga", &mut anfsga(&model));
}

#[test]
fn anfsmc_tracks_the_paper_case() {
    let model = Remus::prestero();
    tracks("anfsmc", &mut anfsmc(&model));
}

#[test]
fn the_spec_table_is_a_weaker_anfsga() {
    // What the departures from the standard form buy (docs/baselines.md#anfsga-baselinesanfsga):
    // the standard-form table, error inputs and |θ| ≤ 30 leave decimetres of error on this vehicle.
    let model = Remus::prestero();
    let mut settings =
        AnfsgaSettings::new(STEP, DEFAULT_TAU_MAX).with_inputs(ApproximatorInputs::Errors);
    settings.theta_max = 30.0;
    settings.sigma = 1e-3;
    let mut spec = AnfsgaController::new(AnfsgaParams::spec_table(), settings, &model).unwrap();
    let r_spec = undisturbed(&mut spec, &mut TraceRecorder::default());
    let r_ours = undisturbed(&mut anfsga(&model), &mut TraceRecorder::default());
    let peak = |r: &RunResult| peak_errors(r).unwrap().0;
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
    let controllers: [Box<dyn Fn() -> Box<dyn Controller>>; 2] = [
        Box::new(|| Box::new(anfsga(&Remus::prestero()))),
        Box::new(|| Box::new(anfsmc(&Remus::prestero()))),
    ];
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

/// Disturbed runs of both fuzzy baselines stay in the envelope with decimetre peak errors, and
/// neither chatters at a step fine enough for its gains.
///
/// ANFSMC (hand-set gains) saturates under 20 % of the steps at the default 10-ms period.
/// ANFSGA's shipped GA-tuned vector has its roll switching gain at the upper bound (k_φ = 100,
/// boundary layer φ_φ ≈ 0.52): on some realisations (seeds 1, 3 and 8 of 1–8) its roll loop
/// limit-cycles at the 10-N·m roll limit at the 10-ms period — a sampled-data chatter that
/// the cost of paper eq. (58) barely sees and the tuning realisations 101–104 do not show
/// (`docs/baselines.md`, "Chattering"). At a 5-ms step the same vector saturates under 20 % on
/// the same seeds: a chatter with another cause (a sign or a unit error) fails here.
#[test]
fn disturbed_runs_stay_bounded() {
    let model = Remus::prestero();
    for (name, step) in [("anfsga", STEP), ("anfsga", STEP / 2.0), ("anfsmc", STEP)] {
        for seed in [1, 2] {
            let mut c: Box<dyn Controller> = match name {
                "anfsga" => Box::new(anfsga_at(&model, step)),
                _ => Box::new(anfsmc_at(&model, step)),
            };
            let r = disturbed_at(c.as_mut(), seed, step);
            assert!(!r.diverged, "{name} seed {seed}: {:?}", r.reason);
            let m = &r.metrics;
            assert!(
                m.peak_error.unwrap()[..3].iter().all(|&e| e < 0.5),
                "{name} seed {seed} step {step}: {:?}",
                m.peak_error
            );
            if name == "anfsmc" || step < STEP {
                assert!(
                    m.saturation_fraction < 0.2,
                    "{name} seed {seed} step {step}: {}",
                    m.saturation_fraction
                );
            }
        }
    }
}
