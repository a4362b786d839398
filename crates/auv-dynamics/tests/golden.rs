//! The golden derivative of the foundation issue: Prestero's equations evaluated by an
//! independent implementation at one state.

use auv_core::{Dynamics, Vec12};
use auv_dynamics::{EulerForm, QuaternionForm, Remus, VehicleState};

fn golden_state() -> Vec12 {
    Vec12::from_row_slice(&[
        1.4, 0.1, -0.05, 0.2, -0.1, 0.15, 0.0, 0.0, 0.0, 0.1, -0.2, 0.3,
    ])
}

const GOLDEN: [f64; 12] = [
    -7.593773831e-03,
    -4.540634969e-01,
    -1.601156216e-01,
    -5.098741804e+00,
    1.871014703e-01,
    -6.501539675e-01,
    1.287478780e+00,
    5.076411172e-01,
    2.391628863e-01,
    1.717691241e-01,
    -1.144754290e-01,
    1.420998188e-01,
];

#[test]
fn euler_form_matches_golden_derivative() {
    let model = Remus::prestero();
    assert_eq!(model.params().xprop, 3.86);
    assert_eq!(model.params().kprop, -0.543);
    let input = model.actuators(-0.1, 0.05);
    let d = EulerForm(&model).derivative(0.0, &golden_state(), &input);
    let worst = d
        .iter()
        .zip(GOLDEN.iter())
        .map(|(g, w)| ((g - w) / w).abs())
        .fold(0.0, f64::max);
    eprintln!("golden derivative: worst relative difference {worst:.2e}");
    for (i, (&got, &want)) in d.iter().zip(GOLDEN.iter()).enumerate() {
        let rel = (got - want).abs() / want.abs();
        assert!(
            rel < 1e-8,
            "component {i}: got {got:.12e}, want {want:.12e}, rel {rel:e}"
        );
    }
}

#[test]
fn quaternion_form_has_the_same_body_accelerations() {
    let model = Remus::prestero();
    let input = model.actuators(-0.1, 0.05);
    let s = VehicleState::from_euler_vector(&golden_state());
    let dq = QuaternionForm(&model).derivative(0.0, &s.to_quaternion_vector(), &input);
    for i in 0..9 {
        let rel = (dq[i] - GOLDEN[i]).abs() / GOLDEN[i].abs();
        assert!(rel < 1e-8, "component {i}: {} vs {}", dq[i], GOLDEN[i]);
    }
}
