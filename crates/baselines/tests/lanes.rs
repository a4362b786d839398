//! `AnfsgaLanes` against `AnfsgaController`: every lane, every step, bit for bit.

use auv_core::{ControlInput, Controller, Eta, Measurement, Nu, Tau, Vec6Of};
use auv_dynamics::Remus;
use auv_sim::testing::{
    At, TestRng, bound_params, lane_measurement, moving_reference_point, random_params,
};
use auvlab_simd::{F64x4, Mask, Real};
use baselines::anfsga::{
    AnfsgaController, AnfsgaLanes, AnfsgaParams, AnfsgaSettings, ApproximatorInputs,
};

/// Lane 1 far off (saturating now and then, inputs beyond the grid's edge).
const AMPLITUDE: [f64; 4] = [0.02, 2.0, 0.05, 0.3];

/// Drives four scalar controllers and the lanes with the same measurements; returns the
/// number of steps with a mixed saturation mask.
fn lanes_match_scalar(settings: AnfsgaSettings, steps: usize, seed: u64) -> usize {
    let remus = Remus::prestero();
    let mut rng = TestRng(seed);
    let params: [AnfsgaParams; 4] = [
        random_params(&mut rng),
        bound_params(true),
        random_params(&mut rng),
        bound_params(false),
    ];
    let mut scalar: Vec<AnfsgaController> = params
        .iter()
        .map(|p| AnfsgaController::new(*p, settings.clone(), &remus).unwrap())
        .collect();
    let refs: Vec<&AnfsgaController> = scalar.iter().collect();
    let mut lanes = AnfsgaLanes::<F64x4>::new(&refs).unwrap();
    let dt = settings.period;
    let mut mixed = 0;
    for k in 0..steps {
        let t = k as f64 * dt;
        let rp = moving_reference_point(t);
        let ms: Vec<Measurement> = (0..4)
            .map(|i| lane_measurement(&mut rng, &rp, AMPLITUDE, i, k))
            .collect();
        let eta = Vec6Of::<F64x4>::from_fn(|r, _| F64x4::from_fn(|i| ms[i].eta[r]));
        let nu = Vec6Of::<F64x4>::from_fn(|r, _| F64x4::from_fn(|i| ms[i].nu[r]));
        let (tau, sat) = lanes.control(t, &eta, &nu, &rp);
        for (i, c) in scalar.iter_mut().enumerate() {
            let out = c.control(t, &ms[i], &At(rp));
            let ControlInput::Generalized(want) = out.input else {
                unreachable!()
            };
            for r in 0..6 {
                assert_eq!(
                    tau[r].lane(i).to_bits(),
                    want[r].to_bits(),
                    "step {k} lane {i} axis {r}: {} vs {}",
                    tau[r].lane(i),
                    want[r]
                );
            }
            assert_eq!(sat.lane(i), out.saturated, "step {k} lane {i}");
            for j in 0..6 {
                for (rr, th) in c.consequents(j).iter().enumerate() {
                    assert_eq!(
                        lanes.consequents(j)[rr].lane(i).to_bits(),
                        th.to_bits(),
                        "step {k} lane {i} theta[{j}][{rr}]"
                    );
                }
            }
        }
        mixed += (sat.any() && !sat.all()) as usize;
    }
    mixed
}

#[test]
fn every_lane_is_its_controller_bit_for_bit() {
    let tight = AnfsgaSettings::new(0.01, Tau::new(20.0, 60.0, 60.0, 10.0, 30.0, 30.0));
    let mixed = lanes_match_scalar(tight.clone(), 600, 0x1234_5678);
    assert!(mixed > 20, "lanes saturate on different steps ({mixed})");
    lanes_match_scalar(tight.with_inputs(ApproximatorInputs::Errors), 400, 0xabcd);
    // Unlimited: every lane adapts on every finite step.
    lanes_match_scalar(
        AnfsgaSettings::new(0.05, Tau::repeat(f64::INFINITY)),
        300,
        7,
    );
}

#[test]
fn packing_keeps_the_states_and_reset_restores_them() {
    let remus = Remus::prestero();
    let settings = AnfsgaSettings::new(0.01, Tau::repeat(1e4));
    let mut c = AnfsgaController::new(AnfsgaParams::default(), settings, &remus).unwrap();
    let rp = moving_reference_point(0.0);
    let m = Measurement {
        eta: Eta::zeros(),
        nu: Nu::zeros(),
    };
    for k in 0..5 {
        c.control(k as f64 * 0.01, &m, &At(rp));
    }
    let fresh =
        AnfsgaController::new(AnfsgaParams::default(), c.settings().clone(), &remus).unwrap();
    let mut lanes = AnfsgaLanes::<F64x4>::new(&[&c, &fresh, &c, &fresh]).unwrap();
    assert_eq!(lanes.consequents(0)[3].lane(0), c.consequents(0)[3]);
    assert_ne!(c.consequents(0)[3], 0.0);
    assert_eq!(lanes.consequents(0)[3].lane(1), 0.0);
    lanes.reset();
    assert!((0..4).all(|i| lanes.consequents(0)[3].lane(i) == 0.0));
}

#[test]
fn lanes_refuse_controllers_with_other_settings() {
    let remus = Remus::prestero();
    let a = AnfsgaSettings::new(0.01, Tau::repeat(100.0));
    let mk = |s: AnfsgaSettings| AnfsgaController::new(AnfsgaParams::default(), s, &remus).unwrap();
    let c = mk(a.clone());
    let other = [
        (
            mk({
                let mut s = a.clone();
                s.theta_max = 50.0;
                s
            }),
            "controllers[2].settings.theta_max",
        ),
        (
            mk(a.clone().with_inputs(ApproximatorInputs::Errors)),
            "controllers[2].settings.inputs",
        ),
        (
            mk(AnfsgaSettings::new(
                0.01,
                Tau::new(100.0, 100.0, 100.0, 100.0, 100.0, 99.0),
            )),
            "controllers[2].settings.tau_max[5]",
        ),
    ];
    for (d, field) in &other {
        let e = AnfsgaLanes::<F64x4>::new(&[&c, &c, d, &c])
            .unwrap_err()
            .to_string();
        assert!(e.contains(field), "{field}: {e}");
    }
    let e = AnfsgaLanes::<F64x4>::new(&[&c, &c])
        .unwrap_err()
        .to_string();
    assert!(e.contains("controllers"), "{e}");
}
