//! `AnsLanes` against `AnsController`: every lane, every step, bit for bit.

use auv_core::{ControlInput, Controller, Measurement, Tau, Vec6Of};
use auv_dynamics::Remus;
use auv_sim::testing::{
    At, TestRng, bound_params, lane_measurement, moving_reference_point, random_params,
};
use auvlab_simd::{F64x4, Mask, Real};
use smc_controller::{AnsController, AnsLanes, AnsParams, AnsSettings, RbfInputs, RobustTerm};

/// Lane 1 farther off (saturating now and then).
const AMPLITUDE: [f64; 4] = [0.02, 0.6, 0.05, 0.1];

fn force(out: &auv_core::ControlOutput) -> Tau {
    match out.input {
        ControlInput::Generalized(t) => t,
        ControlInput::Actuators(_) => unreachable!(),
    }
}

/// Drives four scalar controllers and the lanes with the same measurements; returns how
/// many steps had a mixed saturation mask, and on how many some lane's network sat on the
/// projection radius while another lane's was inside it.
fn lanes_match_scalar(settings: AnsSettings, steps: usize, seed: u64) -> (usize, usize) {
    let remus = Remus::prestero();
    let mut rng = TestRng(seed);
    let params: [AnsParams; 4] = [
        random_params(&mut rng),
        bound_params(true),
        random_params(&mut rng),
        bound_params(false),
    ];
    let mut scalar: Vec<AnsController> = params
        .iter()
        .map(|p| AnsController::new(*p, settings.clone(), &remus).unwrap())
        .collect();
    let refs: Vec<&AnsController> = scalar.iter().collect();
    let mut lanes = AnsLanes::<F64x4>::new(&refs).unwrap();
    let dt = settings.period;
    let mut mixed = 0;
    let mut mixed_projection = 0;
    let mut saturated_steps = [0usize; 4];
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
            let want = force(&out);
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
            saturated_steps[i] += out.saturated as usize;
            for j in 0..6 {
                assert_eq!(
                    lanes.beta()[j].lane(i).to_bits(),
                    c.diagnostics().beta[j].to_bits(),
                    "step {k} lane {i} beta {j}"
                );
            }
        }
        mixed += (sat.any() && !sat.all()) as usize;
        let on_radius: Vec<bool> = scalar
            .iter()
            .map(|c| (c.network(0).weight_norm() - settings.w_max).abs() < 1e-9 * settings.w_max)
            .collect();
        mixed_projection += (on_radius.contains(&true) && on_radius.contains(&false)) as usize;
    }
    for (i, c) in scalar.iter().enumerate() {
        for j in 0..6 {
            let (a, b) = (lanes.network(j).lane(i), c.network(j));
            let bits = |w: &[f64]| w.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(a.weights()), bits(b.weights()), "lane {i} net {j}");
        }
    }
    assert!(
        saturated_steps.iter().any(|&n| n > 0) && saturated_steps.iter().any(|&n| n < steps),
        "{saturated_steps:?}"
    );
    (mixed, mixed_projection)
}

fn base() -> AnsSettings {
    AnsSettings::new(0.01, Tau::new(300.0, 600.0, 600.0, 20.0, 100.0, 200.0))
}

#[test]
fn lanes_are_the_scalar_controllers_bit_for_bit() {
    let (mixed, _) = lanes_match_scalar(base(), 600, 0x1234_5678_9abc_def1);
    assert!(mixed > 10, "mixed masks on {mixed} steps");
}

#[test]
fn lanes_are_the_scalar_controllers_in_every_setting() {
    let mut variants = vec![
        base().with_rbf_inputs(RbfInputs::SlidingRate),
        base().with_rbf_inputs(RbfInputs::Errors),
        AnsSettings::new(0.01, Tau::repeat(f64::INFINITY)),
    ];
    let mut s = base();
    s.robust = RobustTerm::BoundaryLayer { thickness: 0.3 };
    variants.push(s);
    let mut s = base();
    s.rbf = false;
    variants.push(s);
    let mut s = base();
    s.nominal_feedforward = true;
    variants.push(s);
    for (v, s) in variants.into_iter().enumerate() {
        lanes_match_scalar(s, 500, 0xdead_beef ^ v as u64);
    }
    // Projection in some lanes only (the lanes' γ differ by orders of magnitude).
    let mut s = base();
    s.w_max = 0.5;
    s.tau_max = Tau::repeat(1e4);
    let (_, projected) = lanes_match_scalar(s, 500, 77);
    assert!(projected > 10, "mixed projection on {projected} steps");
}

#[test]
fn one_lane_is_the_controller() {
    let remus = Remus::prestero();
    let mut a = AnsController::new(AnsParams::default(), base(), &remus).unwrap();
    let mut lanes = AnsLanes::<f64>::new(&[&a]).unwrap();
    let mut rng = TestRng(99);
    for k in 0..300 {
        let t = 0.01 * k as f64;
        let rp = moving_reference_point(t);
        let m = lane_measurement(&mut rng, &rp, AMPLITUDE, 2, k);
        let (tau, sat) = lanes.control(t, &m.eta, &m.nu, &rp);
        let out = a.control(t, &m, &At(rp));
        assert_eq!(tau.map(f64::to_bits), force(&out).map(f64::to_bits), "{k}");
        assert_eq!(sat, out.saturated);
    }
    lanes.reset();
    a.reset();
    assert_eq!(lanes.beta(), &[0.0; 6]);
    assert_eq!(lanes.period(), a.period());
}

#[test]
fn packing_checks_the_lane_count_and_the_shared_settings() {
    let remus = Remus::prestero();
    let a = AnsController::new(AnsParams::default(), base(), &remus).unwrap();
    let mut s = base();
    s.sigma = 0.5;
    let b = AnsController::new(AnsParams::default(), s, &remus).unwrap();
    let e = AnsLanes::<F64x4>::new(&[&a, &a, &a])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("controllers") && e.contains('4') && e.contains('3'),
        "{e}"
    );
    let e = AnsLanes::<F64x4>::new(&[&a, &a, &b, &a])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("controllers[2].settings.sigma") && e.contains("0.5"),
        "{e}"
    );
}
