//! Ocean current: Gauss–Markov statistics, bounds, rates, and a drifting vehicle.

mod common;
use auv_core::{Disturbance, NoDisturbance};
use auv_dynamics::sim::{DEFAULT_PITCH_LIMIT, RunTiming, simulate_open_loop};
use auv_dynamics::{ControlInput, Remus, RemusParams, VehicleState};
use common::{mean_var, snapshot};
use disturbances::{
    CurrentSpec, DisturbanceConfig, DisturbanceSet, DisturbanceSpec, Preset, STREAM_CURRENT,
    component_rng,
};

fn paper_current() -> CurrentSpec {
    DisturbanceSpec::preset(Preset::Paper, 0).current
}

/// Lag-`lag` autocorrelation of `x`.
fn autocorr(x: &[f64], lag: usize) -> f64 {
    let (m, v) = mean_var(x);
    let n = x.len() - lag;
    (0..n).map(|i| (x[i] - m) * (x[i + lag] - m)).sum::<f64>() / (n as f64 * v)
}

#[test]
fn gauss_markov_mean_variance_and_correlation_match_theory() {
    let mut c = paper_current();
    c.grid_step = 0.5;
    let horizon = 200_000.0;
    let current = c
        .realise(horizon, &mut component_rng(9, STREAM_CURRENT))
        .unwrap();
    let rows = current.samples().unwrap().values();
    for (col, mean, mu, sigma, name) in [
        (3, c.mean_speed, c.speed_mu, c.speed_noise, "speed"),
        (
            4,
            c.mean_direction,
            c.direction_mu,
            c.direction_noise,
            "direction",
        ),
    ] {
        let x: Vec<f64> = rows.iter().map(|r| r[col]).collect();
        let (m, v) = mean_var(&x);
        let var_theory = sigma * sigma / (2.0 * mu);
        // Standard error of the mean of an OU record: √(2 var τ_c / T), τ_c = 1/μ.
        let se = (2.0 * var_theory / mu / horizon).sqrt();
        let lag = (1.0 / mu / c.grid_step) as usize;
        let rho = autocorr(&x, lag);
        println!(
            "{name}: mean {m:.5} (theory {mean:.5}, s.e. {se:.1e}), variance {v:.4e} (theory {var_theory:.4e}, ratio {:.4}), ρ(1/μ) {rho:.4} (theory {:.4})",
            v / var_theory,
            (-1.0f64).exp()
        );
        assert!((m - mean).abs() < 4.0 * se, "{name} mean {m} vs {mean}");
        assert!(
            (v / var_theory - 1.0).abs() < 0.08,
            "{name} variance {v} vs {var_theory}"
        );
        assert!(
            (rho - (-1.0f64).exp()).abs() < 0.05,
            "{name} autocorrelation {rho}"
        );
    }
}

#[test]
fn speed_and_direction_stay_within_bounds() {
    let mut c = paper_current();
    c.speed_min = 0.25;
    c.speed_max = 0.35;
    c.speed_noise = 0.2; // far more than the bounds allow: clamping is active
    c.direction_spread = 0.1;
    c.direction_noise = 0.2;
    c.speed_mu = 0.0; // Fossen's bounded random walk
    let current = c
        .realise(5_000.0, &mut component_rng(1, STREAM_CURRENT))
        .unwrap();
    let rows = current.samples().unwrap().values();
    let (mut hit_lo, mut hit_hi) = (false, false);
    for r in rows {
        assert!(r[3] >= c.speed_min && r[3] <= c.speed_max, "speed {}", r[3]);
        assert!((r[4] - c.mean_direction).abs() <= c.direction_spread + 1e-15);
        hit_lo |= r[3] == c.speed_min;
        hit_hi |= r[3] == c.speed_max;
    }
    assert!(hit_lo && hit_hi, "the test should exercise both bounds");
    // Between grid points the interpolated speed stays within the bounds too.
    for j in 0..20_000 {
        let (v, _) = current.speed_direction(j as f64 * 0.237);
        assert!(v >= c.speed_min && v <= c.speed_max);
    }
}

#[test]
fn rate_is_the_derivative_of_the_interpolated_current() {
    let c = paper_current();
    let current = c
        .realise(100.0, &mut component_rng(3, STREAM_CURRENT))
        .unwrap();
    let h = 1e-6;
    for j in 0..300 {
        let t = 0.013 + j as f64 * 0.31;
        let (v1, rate) = current.velocity(t);
        let (v2, _) = current.velocity(t + h);
        if ((t / c.grid_step).floor() - ((t + h) / c.grid_step).floor()).abs() > 0.0 {
            continue; // crosses a grid point
        }
        let fd = (v2 - v1) / h;
        assert!(
            (fd - rate).norm() < 1e-6 * (1.0 + rate.norm()),
            "t = {t}: {fd} vs {rate}"
        );
        assert!(v1.z == 0.0, "no vertical component by default");
    }
    // Past the horizon the last value is held with zero rate.
    let (v_end, _) = current.velocity(100.0);
    assert_eq!(current.velocity(1e6), (v_end, auv_core::Vec3::zeros()));
}

#[test]
fn constant_current_is_constant() {
    let c = CurrentSpec::constant(0.4, 1.0);
    c.validate("c").unwrap();
    let current = c
        .realise(10.0, &mut component_rng(0, STREAM_CURRENT))
        .unwrap();
    assert!(current.samples().is_none());
    let v = snapshot([1.0, 2.0, 3.0], 0.3, [1.0; 6]);
    let e0 = current.environment(0.0, &v);
    let e1 = current.environment(1e5, &v);
    assert_eq!(e0, e1);
    assert!((e0.current.norm() - 0.4).abs() < 1e-15);
    assert_eq!(e0.current_rate, auv_core::Vec3::zeros());
    assert!((e0.current.y.atan2(e0.current.x) - 1.0).abs() < 1e-15);
}

#[test]
fn current_realisation_does_not_depend_on_other_components() {
    let full = DisturbanceConfig::from_preset(Preset::Paper, 5)
        .resolve()
        .unwrap();
    let mut only = full.clone();
    only.waves.enabled = false;
    only.uncertainty.enabled = false;
    let nominal = RemusParams::prestero();
    let a = full.realise(&nominal, 50.0).unwrap();
    let b = only.realise(&nominal, 50.0).unwrap();
    assert_eq!(a.disturbance.current(), b.disturbance.current());
    assert!(b.disturbance.waves().is_none() && b.disturbance.lumped().is_none());
}

/// A neutrally buoyant vehicle at rest, no thrust, in a constant current drifts up to the
/// current's velocity (the relative velocity ν_r decays through the drag terms).
#[test]
fn drifting_vehicle_reaches_the_current_speed() {
    let mut p = RemusParams::prestero();
    p.weight = p.buoyancy; // no net buoyancy: pure drift
    let model = Remus::new(p.clone()).unwrap();
    let (speed, dir) = (0.3, 0.8);
    let set = DisturbanceSet::new(
        Some(
            CurrentSpec::constant(speed, dir)
                .realise(0.0, &mut component_rng(0, 1))
                .unwrap(),
        ),
        None,
        None,
    );
    let input = ControlInput::Generalized(auv_core::Tau::zeros());
    let timing = RunTiming {
        duration: 3000.0,
        step: 0.05,
        output_interval: 5.0,
    };
    let out = simulate_open_loop(
        &model,
        &set,
        &VehicleState::new(auv_core::Eta::zeros(), auv_core::Nu::zeros()),
        &input,
        &timing,
        DEFAULT_PITCH_LIMIT,
    )
    .unwrap();
    let vc = auv_core::Vec3::new(speed * dir.cos(), speed * dir.sin(), 0.0);
    // Ground velocity in NED from the last two samples' positions.
    let ground = |i: usize| {
        let (a, b) = (&out[i - 1], &out[i]);
        (b.state.eta.fixed_rows::<3>(0) - a.state.eta.fixed_rows::<3>(0)) / (b.t - a.t)
    };
    let err_mid = (ground(out.len() / 2) - vc).norm() / speed;
    let err_end = (ground(out.len() - 1) - vc).norm() / speed;
    println!(
        "drift: |v_ground − v_c|/|v_c| = {err_mid:.4} at t = {} s, {err_end:.4} at t = {} s",
        out[out.len() / 2].t,
        out[out.len() - 1].t
    );
    assert!(err_end < 0.02, "relative drift error {err_end}");
    // Quadratic drag only (no linear damping): the relative speed decays like 1/t, so
    // doubling the time halves it.
    let ratio = err_mid / err_end;
    assert!(
        (1.7..2.3).contains(&ratio),
        "decay ratio {ratio} is not ~2 (1/t law)"
    );
    // Without the current the vehicle stays at rest.
    let still = simulate_open_loop(
        &model,
        &NoDisturbance,
        &VehicleState::new(auv_core::Eta::zeros(), auv_core::Nu::zeros()),
        &input,
        &timing,
        DEFAULT_PITCH_LIMIT,
    )
    .unwrap();
    assert!(still.last().unwrap().state.eta.fixed_rows::<2>(0).norm() < 1e-9);
}
