//! QPSO-MPC and the clarabel linear MPC in the experiments' closed loop on the paper's case 1
//! (paper eqs. (59)–(61)): bounded tracking error, no permanent saturation, never NaN, the
//! cost J of paper eq. (58). Figures in `docs/baselines.md#4-figures`.

use auv_core::NoDisturbance;
use auv_dynamics::Remus;
use auv_sim::testing::peak_errors;
use baselines::mpc::{LinearMpc, QpsoMpc, QpsoMpcParams};
use disturbances::{DisturbanceConfig, Preset};
use experiments::{
    ClosedLoopSettings, DEFAULT_TAU_MAX, RunResult, TraceRecorder, Trajectory, run_closed_loop,
};

fn report(label: &str, r: &RunResult) {
    let m = &r.metrics;
    eprintln!(
        "{label}: J {:.3}, peak error after 5 s {:?}, RMS {:?}, saturated {:.3}, {:.2} s",
        r.cost(),
        m.peak_error.unwrap().map(|v| (v * 1e3).round() / 1e3),
        m.rms_error.unwrap().map(|v| (v * 1e3).round() / 1e3),
        m.saturation_fraction,
        r.wall_time_s
    );
}

fn check_tracking(r: &RunResult, trace: &TraceRecorder) {
    assert!(!r.diverged, "{:?}", r.reason);
    assert!(r.cost().is_finite());
    let (pos, att) = peak_errors(r).unwrap();
    assert!(pos < 0.3, "peak position error after 5 s {pos} m");
    assert!(
        att < 10f64.to_radians(),
        "peak attitude error after 5 s {att} rad"
    );
    // Never saturated permanently: after the transient the input leaves the box limit.
    let late: Vec<_> = trace.rows.iter().filter(|row| row.t >= 5.0).collect();
    let sat = late.iter().filter(|row| row.saturated).count() as f64 / late.len() as f64;
    assert!(sat < 0.2, "saturated {sat} of the time after 5 s");
    assert!(trace.rows.iter().all(|row| {
        row.tau
            .iter()
            .chain(row.state.eta.iter())
            .all(|v| v.is_finite())
    }));
}

#[test]
fn qpso_mpc_tracks_the_paper_case_without_disturbances() {
    let nominal = Remus::prestero();
    let traj = Trajectory::by_name("paper").unwrap();
    let s = ClosedLoopSettings::for_trajectory(&traj);
    let mut c = QpsoMpc::new(
        QpsoMpcParams::default(),
        &nominal,
        s.step,
        DEFAULT_TAU_MAX,
        1,
    )
    .unwrap();
    let mut trace = TraceRecorder::default();
    let r = run_closed_loop(&nominal, &NoDisturbance, &mut c, &traj, &s, &mut trace).unwrap();
    report("qpso-mpc calm", &r);
    check_tracking(&r, &trace);
    assert!(r.cost() < 30.0, "J = {}", r.cost());
    assert_eq!(c.diagnostics().instants, 200);
    assert_eq!(c.diagnostics().failures, 0);
}

#[test]
fn linear_mpc_tracks_the_paper_case_under_the_paper_disturbances() {
    let nominal = Remus::prestero();
    let traj = Trajectory::by_name("paper").unwrap();
    let s = ClosedLoopSettings::for_trajectory(&traj);
    let real = DisturbanceConfig::from_preset(Preset::Paper, 1)
        .resolve()
        .and_then(|sp| sp.realise(nominal.params(), s.duration))
        .unwrap();
    let plant = Remus::new(real.plant.clone()).unwrap();
    let mut c =
        LinearMpc::new(QpsoMpcParams::default(), &nominal, s.step, DEFAULT_TAU_MAX).unwrap();
    let mut trace = TraceRecorder::default();
    let r = run_closed_loop(&plant, &real.disturbance, &mut c, &traj, &s, &mut trace).unwrap();
    report("linear-mpc paper seed 1", &r);
    check_tracking(&r, &trace);
    assert!(r.cost() < 30.0, "J = {}", r.cost());
    // Without the feedback correction the same run is worse (no integral action).
    let off = QpsoMpcParams {
        offset_free: false,
        ..QpsoMpcParams::default()
    };
    let mut c = LinearMpc::new(off, &nominal, s.step, DEFAULT_TAU_MAX).unwrap();
    let r_off = run_closed_loop(&plant, &real.disturbance, &mut c, &traj, &s, &mut ()).unwrap();
    report("linear-mpc paper seed 1, no correction", &r_off);
    assert!(r_off.cost() > r.cost(), "{} vs {}", r_off.cost(), r.cost());
}
