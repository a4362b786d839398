//! The ANS controller (crate `smc-controller`) in the closed loop: tracking of the three
//! references without disturbances, saturation, determinism, and a disturbed run.

use auv_core::NoDisturbance;
use auv_dynamics::{Remus, RemusParams};
use auv_sim::testing::{TrackingLimits, assert_tracks};
use disturbances::{DisturbanceConfig, Preset};
use experiments::reference::TRAJECTORY_NAMES;
use experiments::{
    ClosedLoopSettings, DEFAULT_TAU_MAX, TraceRecorder, Trajectory, controllers, run_closed_loop,
};

fn ans(model: &Remus) -> Box<dyn auv_core::Controller> {
    controllers::build("ans", None, model, 0.01, DEFAULT_TAU_MAX).unwrap()
}

/// The acceptance: after the first 5 s the position error stays below 5 cm and the
/// attitude error below 3°, on every reference, with the default parameters.
#[test]
fn default_ans_tracks_every_reference() {
    let model = Remus::prestero();
    for name in TRAJECTORY_NAMES {
        let traj = Trajectory::by_name(name).unwrap();
        let s = ClosedLoopSettings::for_trajectory(&traj);
        let mut c = ans(&model);
        let mut trace = TraceRecorder::default();
        let r = run_closed_loop(&model, &NoDisturbance, c.as_mut(), &traj, &s, &mut trace).unwrap();
        assert_tracks(
            name,
            &r,
            &trace,
            &DEFAULT_TAU_MAX,
            &TrackingLimits::ACCEPTANCE,
        );
    }
}

#[test]
fn identical_seeds_give_identical_costs() {
    let model = Remus::prestero();
    let traj = Trajectory::by_name("paper").unwrap();
    let s = ClosedLoopSettings::for_trajectory(&traj);
    let run = |seed: u64| {
        let real = DisturbanceConfig::from_preset(Preset::Paper, seed)
            .resolve()
            .unwrap()
            .realise(model.params(), s.duration)
            .unwrap();
        let plant = Remus::new(real.plant.clone()).unwrap();
        let mut c = ans(&model);
        run_closed_loop(&plant, &real.disturbance, c.as_mut(), &traj, &s, &mut ()).unwrap()
    };
    let (a, b, c) = (run(3), run(3), run(4));
    assert_eq!(a.cost().to_bits(), b.cost().to_bits());
    assert_ne!(a.cost(), c.cost());
    assert!(!a.diverged && a.cost().is_finite());
}

#[test]
fn the_network_matters_on_the_paper_case() {
    // Without the RBF estimator the super-twisting integral alone cannot follow the
    // state-dependent lumped term: the error after 5 s is several times larger.
    let model = Remus::prestero();
    let traj = Trajectory::by_name("paper").unwrap();
    let s = ClosedLoopSettings::for_trajectory(&traj);
    let peak = |rbf: bool| {
        let mut settings = smc_controller::AnsSettings::new(0.01, DEFAULT_TAU_MAX);
        settings.rbf = rbf;
        let mut c =
            smc_controller::AnsController::new(Default::default(), settings, &model).unwrap();
        let r = run_closed_loop(&model, &NoDisturbance, &mut c, &traj, &s, &mut ()).unwrap();
        r.metrics.peak_error.unwrap()[1]
    };
    let (with, without) = (peak(true), peak(false));
    assert!(
        with * 3.0 < without,
        "sway peak with RBF {with}, without {without}"
    );
}

#[test]
fn symmetric_cross_flow_drag_variant_tracks_too() {
    let mut p = RemusParams::prestero();
    p.yvv = -131.0;
    let model = Remus::new(p).unwrap();
    let traj = Trajectory::by_name("paper").unwrap();
    let s = ClosedLoopSettings::for_trajectory(&traj);
    let mut c = ans(&model);
    let r = run_closed_loop(&model, &NoDisturbance, c.as_mut(), &traj, &s, &mut ()).unwrap();
    assert!(!r.diverged);
    assert!(r.metrics.peak_error.unwrap()[1] < 0.05);
}
