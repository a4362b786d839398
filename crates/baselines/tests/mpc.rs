//! QPSO-MPC and the clarabel linear MPC: settings, determinism, hold, warm start, and the
//! QPSO-vs-QP gap, on a short closed loop (nominal plant, `auv-sim`'s loop at 0.01 s) on the
//! paper's case 1 (paper eqs. (59)–(61)).

use auv_core::{Controller, Measurement, NoDisturbance, Nu, Tau};
use auv_dynamics::{DEFAULT_TAU_MAX as TAU_MAX, Remus, VehicleState};
use auv_sim::{ClosedLoopSettings, PaperCase1, TraceRecorder, Trajectory, run_closed_loop};
use baselines::BaselineError;
use baselines::mpc::{
    HorizonProblem, LinearMpc, QpsoMpc, QpsoMpcParams, initial_plan, solve_linearised, solve_qpso,
};

const STEP: f64 = 0.01;

/// Small settings for fast tests.
fn small() -> QpsoMpcParams {
    QpsoMpcParams {
        horizon: 5,
        control_horizon: 2,
        particles: 10,
        iterations: 5,
        ..QpsoMpcParams::default()
    }
}

/// Runs the closed loop on the paper's case for `steps` steps from rest at the origin;
/// returns the applied forces τ_0 … τ_{steps−1} and the measured states at the same times.
fn simulate(c: &mut dyn Controller, steps: usize) -> (Vec<Tau>, Vec<VehicleState>) {
    let traj = Trajectory::by_name("paper").unwrap();
    let s = ClosedLoopSettings::for_trajectory(&traj).with_duration(steps as f64 * STEP);
    let mut trace = TraceRecorder::default();
    let r = run_closed_loop(&Remus::prestero(), &NoDisturbance, c, &traj, &s, &mut trace).unwrap();
    assert!(!r.diverged && r.steps == steps, "{:?}", r.reason);
    // The last row repeats the last input at t_N: drop it.
    let rows = &trace.rows[..steps];
    (
        rows.iter().map(|row| row.tau).collect(),
        rows.iter().map(|row| row.state).collect(),
    )
}

fn setting_error(p: QpsoMpcParams) -> String {
    let m = Remus::prestero();
    match QpsoMpc::new(p, &m, STEP, TAU_MAX, 1) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_settings_name_the_parameter_and_its_range() {
    let d = QpsoMpcParams::default;
    let e = setting_error(QpsoMpcParams { horizon: 0, ..d() });
    assert!(e.contains("horizon") && e.contains("[1, "), "{e}");
    let e = setting_error(QpsoMpcParams {
        control_horizon: 0,
        ..d()
    });
    assert!(e.contains("control_horizon"), "{e}");
    let e = setting_error(QpsoMpcParams {
        control_horizon: 11,
        horizon: 10,
        ..d()
    });
    assert!(
        e.contains("control_horizon") && e.contains("horizon = 10"),
        "{e}"
    );
    let e = setting_error(QpsoMpcParams { w_u: -1.0, ..d() });
    assert!(e.contains("w_u") && e.contains(">= 0"), "{e}");
    let e = setting_error(QpsoMpcParams {
        w_delta: f64::NAN,
        ..d()
    });
    assert!(e.contains("w_delta"), "{e}");
    let e = setting_error(QpsoMpcParams {
        sample_time: f64::INFINITY,
        ..d()
    });
    assert!(e.contains("sample_time"), "{e}");
    let e = setting_error(QpsoMpcParams {
        sample_time: 0.015,
        ..d()
    });
    assert!(e.contains("sample_time") && e.contains("multiple"), "{e}");
    let e = setting_error(QpsoMpcParams {
        particles: 1,
        ..d()
    });
    assert!(e.contains("particles") && e.contains("[2, "), "{e}");
    let e = setting_error(QpsoMpcParams {
        alpha_d: 1.5,
        ..d()
    });
    assert!(e.contains("alpha_d") && e.contains("[0, 1]"), "{e}");
    let e = setting_error(QpsoMpcParams {
        beta_start: 2.0,
        ..d()
    });
    assert!(e.contains("beta_start"), "{e}");
    let e = setting_error(QpsoMpcParams {
        e_scale_att: 0.0,
        ..d()
    });
    assert!(e.contains("e_scale_att"), "{e}");
    let m = Remus::prestero();
    let mut lim = TAU_MAX;
    lim[3] = f64::INFINITY;
    let e = QpsoMpc::new(d(), &m, STEP, lim, 1).unwrap_err().to_string();
    assert!(e.contains("tau_max[3]"), "{e}");
    let e = QpsoMpc::new(d(), &m, -1.0, TAU_MAX, 1)
        .unwrap_err()
        .to_string();
    assert!(e.contains("step"), "{e}");
    // The parameter file route reports the same errors.
    let e = <QpsoMpcParams as auv_core::ParamToml>::from_toml_str("w_v = -0.1").unwrap_err();
    assert!(
        matches!(&e, BaselineError::Invalid(v) if v.field == "w_v"),
        "{e}"
    );
}

#[test]
fn holds_between_instants_and_reports_the_loop_step() {
    let m = Remus::prestero();
    let mut c = QpsoMpc::new(small(), &m, STEP, TAU_MAX, 3).unwrap();
    assert_eq!((c.name(), c.period()), ("qpso-mpc", STEP));
    let (taus, _) = simulate(&mut c, 35);
    // Instants at k = 0, 10, 20, 30: constant in between, changing at instants.
    for k in 0..35 {
        if k % 10 != 0 {
            assert_eq!(
                taus[k],
                taus[k - 1],
                "input changed between instants at k = {k}"
            );
        }
    }
    assert_ne!(taus[10], taus[0]);
    assert_eq!(c.diagnostics().instants, 4);
    let per = c.params().rollouts_per_instant() as u64;
    assert!(c.diagnostics().last_rollouts > per, "{:?}", c.diagnostics());
    for tau in &taus {
        assert!((0..6).all(|i| tau[i].is_finite() && tau[i].abs() <= TAU_MAX[i]));
    }
}

#[test]
fn bit_identical_for_a_seed_and_reset_restores_everything() {
    let m = Remus::prestero();
    let mut a = QpsoMpc::new(small(), &m, STEP, TAU_MAX, 11).unwrap();
    let mut b = QpsoMpc::new(small(), &m, STEP, TAU_MAX, 11).unwrap();
    let (ta, sa) = simulate(&mut a, 60);
    let (tb, sb) = simulate(&mut b, 60);
    assert_eq!(ta, tb);
    assert_eq!(sa, sb);
    assert_eq!(a.diagnostics(), b.diagnostics());
    a.reset();
    assert_eq!(a.diagnostics().instants, 0);
    assert_eq!(*a.d_hat(), Nu::zeros());
    let (ta2, _) = simulate(&mut a, 60);
    assert_eq!(ta, ta2, "a reset controller must repeat its run exactly");
    let mut c = QpsoMpc::new(small(), &m, STEP, TAU_MAX, 12).unwrap();
    let (tc, _) = simulate(&mut c, 60);
    assert_ne!(ta, tc, "another seed should give another run");
}

#[test]
fn offset_free_correction_learns_a_nonzero_estimate() {
    let m = Remus::prestero();
    // A plant-model mismatch the correction must see: the controller predicts with a
    // vehicle 20 % heavier in surge than the plant.
    let mut params = m.params().clone();
    params.xudot *= 1.5;
    let wrong = Remus::new(params).unwrap();
    let mut c = QpsoMpc::new(small(), &wrong, STEP, TAU_MAX, 5).unwrap();
    simulate(&mut c, 50);
    assert!(c.d_hat().norm() > 1e-3, "{:?}", c.d_hat());
    let off = QpsoMpcParams {
        offset_free: false,
        ..small()
    };
    let mut c = QpsoMpc::new(off, &wrong, STEP, TAU_MAX, 5).unwrap();
    simulate(&mut c, 50);
    assert_eq!(*c.d_hat(), Nu::zeros());
}

/// A state from the middle of a short closed-loop run with the linear MPC.
fn mid_run_state() -> (f64, Measurement) {
    let m = Remus::prestero();
    let mut c = LinearMpc::new(small(), &m, STEP, TAU_MAX).unwrap();
    let (_, states) = simulate(&mut c, 101);
    let s = states[100];
    (
        1.0,
        Measurement {
            eta: s.eta,
            nu: s.nu,
        },
    )
}

#[test]
fn warm_start_lowers_the_cost_at_equal_particles() {
    let m = Remus::prestero();
    let (t, meas) = mid_run_state();
    let base = QpsoMpcParams {
        horizon: 10,
        control_horizon: 3,
        particles: 12,
        iterations: 8,
        ..QpsoMpcParams::default()
    };
    let cold = QpsoMpcParams {
        warm_start: false,
        ct_seed: false,
        ..base.clone()
    };
    let p = HorizonProblem::new(
        &base,
        &m,
        &TAU_MAX,
        t,
        &meas,
        &PaperCase1::default(),
        &Nu::zeros(),
        &Tau::zeros(),
    )
    .unwrap();
    let (mut warm_sum, mut cold_sum) = (0.0, 0.0);
    let mut warm_better = 0;
    for seed in 0..6 {
        let w = solve_qpso(&p, &base, None, seed).unwrap();
        let c = solve_qpso(&p, &cold, None, seed).unwrap();
        assert!(w.cost <= w.seed_cost, "QPSO never loses its seeds");
        assert!(c.seed_cost.is_nan());
        warm_sum += w.cost;
        cold_sum += c.cost;
        warm_better += (w.cost < c.cost) as usize;
    }
    assert!(
        warm_sum < 0.5 * cold_sum && warm_better == 6,
        "warm {warm_sum} cold {cold_sum} ({warm_better}/6)"
    );
}

#[test]
fn qpso_approaches_the_linearised_qp_optimum() {
    let m = Remus::prestero();
    let (t, meas) = mid_run_state();
    let params = QpsoMpcParams {
        horizon: 10,
        control_horizon: 3,
        ..QpsoMpcParams::default()
    };
    let p = HorizonProblem::new(
        &params,
        &m,
        &TAU_MAX,
        t,
        &meas,
        &PaperCase1::default(),
        &Nu::zeros(),
        &Tau::zeros(),
    )
    .unwrap();
    let z0 = initial_plan(&p, &params, None);
    let qp = solve_linearised(&p, &z0, 3).unwrap();
    assert!(qp.cost < qp.initial_cost, "SQP must improve on its start");
    assert!((p.cost_of(&qp.z) - qp.cost).abs() < 1e-9 * qp.cost);
    let gap = |particles: usize, iterations: usize| {
        let q = QpsoMpcParams {
            particles,
            iterations,
            ..params.clone()
        };
        let mean = (0..3)
            .map(|s| solve_qpso(&p, &q, None, s).unwrap().cost)
            .sum::<f64>()
            / 3.0;
        mean / qp.cost - 1.0
    };
    // Measured (docs/baselines.md#4-figures): 10×5 +614 %, 30×30 +93 %, 100×100 +1.5 %, and
    // 400×200 −10 % (QPSO then beats the local SQP optimum of this non-convex problem).
    let gaps = [gap(10, 5), gap(30, 30), gap(100, 100)];
    eprintln!(
        "J_QP {:.4}; J_QPSO/J_QP - 1 at 10x5, 30x30, 100x100: {gaps:?}",
        qp.cost
    );
    assert!(gaps[0] > gaps[1] && gaps[1] > gaps[2], "{gaps:?}");
    assert!(
        gaps[2] < 0.1,
        "QPSO 100x100 within 10 % of the QP: {gaps:?}"
    );
}

#[test]
fn linear_mpc_runs_as_a_controller() {
    let m = Remus::prestero();
    let mut c = LinearMpc::new(small(), &m, STEP, TAU_MAX).unwrap();
    assert_eq!((c.name(), c.period()), ("linear-mpc", STEP));
    let (taus, states) = simulate(&mut c, 150);
    assert!(taus.iter().all(|t| t.iter().all(|v| v.is_finite())));
    assert_eq!(c.diagnostics().failures, 0);
    // After 1.5 s the depth step (1 m through the prefilter) is mostly done.
    let z = states[149].eta[2];
    assert!(z > 0.5 && z < 1.5, "depth {z}");
    let (a, b) = (c.diagnostics().last_cost, c.diagnostics().last_seed_cost);
    assert!(
        a <= b,
        "the SQP never returns worse than its start: {a} vs {b}"
    );
}
