//! ANFSGA and ANFSMC one step at a time: the interface rules of
//! `docs/baselines.md#model-knowledge-and-fairness` and
//! `docs/controllers.md#the-law-step-by-step` (saturation, conditional integration, reset, no NaN),
//! and a short closed loop on the paper's case (paper eqs. (59)–(61)) through `auv-sim`'s
//! references and loop.

use auv_core::{ControlInput, Controller, Eta, Measurement, NoDisturbance, Nu, Tau};
use auv_dynamics::{DEFAULT_TAU_MAX as TAU_MAX, Remus};
use auv_sim::testing::{Hold, TrackingLimits, assert_tracks};
use auv_sim::{ClosedLoopSettings, RunResult, TraceRecorder, Trajectory, run_closed_loop};
use baselines::anfsga::{AnfsgaController, AnfsgaParams, AnfsgaSettings};
use baselines::anfsmc::{AnfsmcController, AnfsmcParams, AnfsmcSettings};

const DT: f64 = 0.01;

fn anfsga(tau_max: Tau) -> AnfsgaController {
    AnfsgaController::new(
        AnfsgaParams::default(),
        AnfsgaSettings::new(DT, tau_max),
        &Remus::prestero(),
    )
    .unwrap()
}

fn anfsmc(tau_max: Tau) -> AnfsmcController {
    AnfsmcController::new(
        AnfsmcParams::default(),
        AnfsmcSettings::new(DT, tau_max),
        &Remus::prestero(),
    )
    .unwrap()
}

/// Runs the closed loop on the paper's case for `duration` s, undisturbed, from rest at the
/// origin; returns the result and the trace.
fn run(c: &mut dyn Controller, duration: f64) -> (RunResult, TraceRecorder) {
    let traj = Trajectory::by_name("paper").unwrap();
    let s = ClosedLoopSettings::for_trajectory(&traj).with_duration(duration);
    let mut trace = TraceRecorder::default();
    let r = run_closed_loop(&Remus::prestero(), &NoDisturbance, c, &traj, &s, &mut trace).unwrap();
    (r, trace)
}

#[test]
fn both_track_the_paper_case() {
    let mut cs: [Box<dyn Controller>; 2] = [Box::new(anfsga(TAU_MAX)), Box::new(anfsmc(TAU_MAX))];
    for c in cs.iter_mut() {
        let (r, trace) = run(c.as_mut(), 12.0);
        let name = c.name().to_string();
        assert_tracks(&name, &r, &trace, &TAU_MAX, &TrackingLimits::ACCEPTANCE);
        // Reset, run again: bit-identical.
        c.reset();
        let (_, again) = run(c.as_mut(), 12.0);
        assert_eq!(trace, again, "{name}");
    }
}

fn measurement() -> Measurement {
    Measurement {
        eta: Eta::new(0.0, 0.0, 0.0, 0.1, -0.1, 0.2),
        nu: Nu::new(0.5, 0.1, -0.1, 0.05, 0.02, -0.03),
    }
}

#[test]
fn saturated_steps_freeze_the_adaptation_anfsga() {
    // A 4-m error against a 1-N limit: saturated, the consequents must not move.
    let target = Hold(Eta::new(4.0, 1.0, 1.0, 0.5, 0.2, 0.4));
    let mut c = anfsga(Tau::repeat(1.0));
    let out = c.control(0.0, &measurement(), &target);
    assert!(out.saturated);
    let ControlInput::Generalized(tau) = out.input else {
        unreachable!()
    };
    assert!((tau.amax() - 1.0).abs() < 1e-12, "{tau:?}");
    for j in 0..6 {
        assert!(c.consequents(j).iter().all(|&v| v == 0.0));
    }
    // With room to act the consequents move, and reset brings them back.
    let mut c = anfsga(Tau::repeat(1e9));
    assert!(!c.control(0.0, &measurement(), &target).saturated);
    assert!(c.consequents(0).iter().any(|&v| v != 0.0));
    c.reset();
    for j in 0..6 {
        assert!(c.consequents(j).iter().all(|&v| v == 0.0));
    }
}

#[test]
fn saturated_steps_freeze_the_adaptation_anfsmc() {
    let target = Hold(Eta::new(4.0, 1.0, 1.0, 0.5, 0.2, 0.4));
    let mut c = anfsmc(Tau::repeat(1.0));
    let w0: Vec<[f64; 49]> = (0..6).map(|j| *c.consequents(j)).collect();
    assert!(c.control(0.0, &measurement(), &target).saturated);
    for (j, w) in w0.iter().enumerate() {
        assert_eq!(c.consequents(j), w);
    }
    let mut c = anfsmc(Tau::repeat(1e9));
    assert!(!c.control(0.0, &measurement(), &target).saturated);
    assert_ne!(c.consequents(0), &w0[0]);
    c.control(DT, &measurement(), &target);
    c.reset();
    for (j, w) in w0.iter().enumerate() {
        assert_eq!(c.consequents(j), w);
    }
    assert_eq!(c.diagnostics().s, [0.0; 6]);
}

#[test]
fn a_non_finite_measurement_gives_zero_force_and_no_learning() {
    let target = Hold(Eta::zeros());
    let bad = Measurement {
        eta: Eta::new(f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0),
        nu: Nu::zeros(),
    };
    let mut cs: [Box<dyn Controller>; 2] = [Box::new(anfsga(TAU_MAX)), Box::new(anfsmc(TAU_MAX))];
    for c in cs.iter_mut() {
        let out = c.control(0.0, &bad, &target);
        assert!(out.saturated, "{}", c.name());
        assert_eq!(out.input, ControlInput::Generalized(Tau::zeros()));
        // The next, valid step is finite again (no state was poisoned).
        let out = c.control(DT, &measurement(), &target);
        let ControlInput::Generalized(tau) = out.input else {
            unreachable!()
        };
        assert!(tau.iter().all(|v| v.is_finite()), "{}: {tau:?}", c.name());
    }
}

#[test]
fn names_and_periods() {
    assert_eq!(anfsga(TAU_MAX).name(), "anfsga");
    assert_eq!(anfsmc(TAU_MAX).name(), "anfsmc");
    assert_eq!(anfsga(TAU_MAX).period(), DT);
    assert_eq!(anfsmc(TAU_MAX).period(), DT);
}
