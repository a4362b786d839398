//! Closed-loop behaviour: the yardstick on the three references, the failure envelope and
//! penalty, the sampling modes, the trace, the default limits' margin.

use auv_core::{
    ControlInput, ControlOutput, Controller, Measurement, NoDisturbance, Reference, Tau,
};
use auv_dynamics::Remus;
use disturbances::{DisturbanceConfig, Preset};
use experiments::closed_loop::{FAIL_COST_SCALE, failure_cost};
use experiments::ctc::inverse_dynamics_peak;
use experiments::reference::TRAJECTORY_NAMES;
use experiments::{
    ClosedLoopSettings, ComputedTorque, DEFAULT_TAU_MAX, DisturbanceSampling, TraceRecorder,
    Trajectory, run_closed_loop,
};

fn ctc(model: &Remus, lim: Tau) -> ComputedTorque {
    ComputedTorque::new(model.clone(), ComputedTorque::DEFAULT_OMEGA, 0.01, lim).unwrap()
}

#[test]
fn yardstick_tracks_every_reference() {
    let model = Remus::prestero();
    for name in TRAJECTORY_NAMES {
        let traj = Trajectory::by_name(name).unwrap();
        let s = ClosedLoopSettings::for_trajectory(&traj);
        let mut c = ctc(&model, DEFAULT_TAU_MAX);
        let r = run_closed_loop(&model, &NoDisturbance, &mut c, &traj, &s, &mut ()).unwrap();
        assert!(!r.diverged, "{name}: {:?}", r.reason);
        let m = &r.metrics;
        assert_eq!(r.steps, (s.duration / s.step + 1e-9).floor() as usize);
        assert_eq!(m.samples, r.steps + 1);
        // The scale: about 0.6 cm and 0.9 deg after the transient on case 1.
        for j in 0..3 {
            assert!(
                m.peak_error.unwrap()[j] < 0.01,
                "{name} dof {j}: {} m",
                m.peak_error.unwrap()[j]
            );
        }
        for j in 3..6 {
            assert!(
                m.peak_error.unwrap()[j] < 1.2f64.to_radians(),
                "{name} dof {j}: {} rad",
                m.peak_error.unwrap()[j]
            );
        }
        assert!(m.cost.is_finite() && m.cost > 0.0 && m.cost == r.tracking_cost);
    }
}

#[test]
fn default_limits_have_the_documented_margin() {
    let model = Remus::prestero();
    for name in TRAJECTORY_NAMES {
        let traj = Trajectory::by_name(name).unwrap();
        let need = inverse_dynamics_peak(&model, &traj, 0.01, 0.0, traj.duration());
        for j in 0..6 {
            assert!(
                1.5 * need[j] <= DEFAULT_TAU_MAX[j],
                "{name} axis {j}: need {}",
                need[j]
            );
        }
    }
    // The case-1 need after the transient is the issue's [30, 2960, 330, 4.1, 20, 50].
    let traj = Trajectory::by_name("paper").unwrap();
    let need = inverse_dynamics_peak(&model, &traj, 0.01, 5.0, 20.0);
    assert!(
        (need[1] - 2960.0).abs() < 30.0 && (need[3] - 4.1).abs() < 0.2,
        "{need}"
    );
    // Steady need of the yardstick under the paper preset (one seed) within 1/1.2 of it.
    let run = DisturbanceConfig::from_preset(Preset::Paper, 1)
        .resolve()
        .unwrap()
        .realise(model.params(), 21.0)
        .unwrap();
    let plant = Remus::new(run.plant.clone()).unwrap();
    let s = ClosedLoopSettings::for_trajectory(&traj);
    let mut c = ctc(&model, Tau::repeat(f64::INFINITY));
    let mut trace = TraceRecorder::default();
    let r = run_closed_loop(&plant, &run.disturbance, &mut c, &traj, &s, &mut trace).unwrap();
    assert!(!r.diverged);
    for row in trace.rows.iter().filter(|row| row.t >= 5.0) {
        for j in 0..6 {
            assert!(
                1.2 * row.tau[j].abs() <= DEFAULT_TAU_MAX[j],
                "t {} axis {j}: {}",
                row.t,
                row.tau[j]
            );
        }
    }
}

/// A controller that always outputs the same force (or NaN).
struct Constant(Tau);
impl Controller for Constant {
    fn name(&self) -> &str {
        "constant"
    }
    fn period(&self) -> f64 {
        0.01
    }
    fn reset(&mut self) {}
    fn control(&mut self, _t: f64, _m: &Measurement, _r: &dyn Reference) -> ControlOutput {
        ControlOutput {
            input: ControlInput::Generalized(self.0),
            saturated: false,
        }
    }
}

#[test]
fn failures_return_the_graded_penalty() {
    let model = Remus::prestero();
    let traj = Trajectory::by_name("straight").unwrap();
    let s = ClosedLoopSettings::for_trajectory(&traj);
    // A large pitch moment flips the vehicle: the 85° envelope.
    let mut c = Constant(Tau::new(0.0, 0.0, 0.0, 0.0, 200.0, 0.0));
    let r = run_closed_loop(&model, &NoDisturbance, &mut c, &traj, &s, &mut ()).unwrap();
    assert!(
        r.diverged && r.reason.as_deref().unwrap().contains("pitch"),
        "{:?}",
        r.reason
    );
    assert!(r.t_end > 0.0 && r.t_end < s.duration);
    assert_eq!(r.cost(), failure_cost(s.duration, r.t_end));
    assert!(r.cost() > FAIL_COST_SCALE && r.cost() < 2.0 * FAIL_COST_SCALE);
    assert!(r.tracking_cost.is_finite() && r.tracking_cost < r.cost());
    // Non-finite controller output: stopped at once, penalty close to 2e5, no NaN anywhere.
    let mut c = Constant(Tau::repeat(f64::NAN));
    let r = run_closed_loop(&model, &NoDisturbance, &mut c, &traj, &s, &mut ()).unwrap();
    assert!(r.diverged && r.t_end == 0.0 && r.cost() == 2.0 * FAIL_COST_SCALE);
    assert!(
        r.metrics
            .ise_dof
            .iter()
            .chain(&r.metrics.effort_dof)
            .all(|v| v.is_finite())
    );
    // A reference running away at 25 m/s from an idle vehicle: the 100-m position envelope
    // is crossed at about t = 4 s.
    let fast = experiments::StraightLine {
        speed: 25.0,
        ..Default::default()
    };
    let mut c = Constant(Tau::zeros());
    let r = run_closed_loop(&model, &NoDisturbance, &mut c, &fast, &s, &mut ()).unwrap();
    assert!(
        r.diverged && r.reason.as_deref().unwrap().contains("position"),
        "{:?}",
        r.reason
    );
    assert!((r.t_end - 4.0).abs() < 0.1, "{}", r.t_end);
    // Failing later costs less.
    assert!(failure_cost(20.0, 15.0) < failure_cost(20.0, 5.0));
}

#[test]
fn settings_are_checked() {
    let model = Remus::prestero();
    let traj = Trajectory::by_name("paper").unwrap();
    let s = ClosedLoopSettings::for_trajectory(&traj);
    let mut c = ComputedTorque::new(model.clone(), 5.0, 0.02, DEFAULT_TAU_MAX).unwrap();
    let e = run_closed_loop(&model, &NoDisturbance, &mut c, &traj, &s, &mut ()).unwrap_err();
    assert!(e.to_string().contains("period"), "{e}");
    let mut c = ctc(&model, DEFAULT_TAU_MAX);
    for bad in [
        s.with_step(0.0),
        s.with_duration(0.001),
        s.with_settle_time(-1.0),
    ] {
        assert!(run_closed_loop(&model, &NoDisturbance, &mut c, &traj, &bad, &mut ()).is_err());
    }
}

#[test]
fn sampling_modes_and_trace() {
    let model = Remus::prestero();
    let traj = Trajectory::by_name("paper").unwrap();
    let s = ClosedLoopSettings::for_trajectory(&traj).with_duration(5.0);
    let stage = s.with_sampling(DisturbanceSampling::PerStage);
    // Without a disturbance the two modes are the same computation.
    let mut trace = TraceRecorder::default();
    let a = run_closed_loop(
        &model,
        &NoDisturbance,
        &mut ctc(&model, DEFAULT_TAU_MAX),
        &traj,
        &s,
        &mut trace,
    )
    .unwrap();
    let b = run_closed_loop(
        &model,
        &NoDisturbance,
        &mut ctc(&model, DEFAULT_TAU_MAX),
        &traj,
        &stage,
        &mut (),
    )
    .unwrap();
    assert_eq!(a.metrics, b.metrics);
    assert_eq!(trace.rows.len(), a.steps + 1);
    assert_eq!(trace.rows[0].t, 0.0);
    assert!((trace.rows.last().unwrap().t - 5.0).abs() < 1e-9);
    let csv = trace.to_csv(|v| format!("{v}"));
    let cols = TraceRecorder::HEADER.split(',').count();
    assert!(csv.lines().skip(1).all(|l| l.split(',').count() == cols));
    assert_eq!(csv.lines().count(), trace.rows.len() + 1);
    // With the paper preset they differ, but little.
    let run = DisturbanceConfig::from_preset(Preset::Paper, 2)
        .resolve()
        .unwrap()
        .realise(model.params(), 6.0)
        .unwrap();
    let plant = Remus::new(run.plant.clone()).unwrap();
    let lim = Tau::repeat(f64::INFINITY);
    let a = run_closed_loop(
        &plant,
        &run.disturbance,
        &mut ctc(&model, lim),
        &traj,
        &s,
        &mut (),
    )
    .unwrap();
    let b = run_closed_loop(
        &plant,
        &run.disturbance,
        &mut ctc(&model, lim),
        &traj,
        &stage,
        &mut (),
    )
    .unwrap();
    let rel = (a.cost() - b.cost()).abs() / b.cost();
    assert!(rel > 0.0 && rel < 1e-2, "{} vs {}", a.cost(), b.cost());
}
