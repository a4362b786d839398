//! The control laws on scalar plants (the super-twisting test, T2) and the controller's
//! saturation and anti-windup (T6): `docs/controllers.md#tests-that-pin-the-law`.

use auv_core::{ControlInput, Controller, Eta, Measurement, Nu, Tau};
use auv_dynamics::Remus;
use auv_sim::testing::Hold;
use smc_controller::gains::{GainFormula, N2_COEFFICIENT_PROOF, n1, n2, sgn, st_gains};
use smc_controller::{AnsController, AnsParams, AnsSettings};

/// ẍ = u + f(t) with f = sin t, x_d = 0, s = ẋ + x; u = −x_dot_term − k₁N₁(s) + β (paper eq. (13)),
/// integrated at step dt (plant by exact double-integrator update with u held, β by Euler).
/// Returns sup |s| over t > 5 s and the control's total variation.
fn super_twisting_run(dt: f64, sign_smc: bool) -> (f64, f64) {
    let g = st_gains(1.0, 0.5, 4.0, 1.0, GainFormula::Paper);
    assert!((g.k1 - 15.5).abs() < 1e-12 && (g.k2 - 17.5).abs() < 1e-12);
    let (mut x, mut xd, mut beta): (f64, f64, f64) = (0.5, 0.0, 0.0);
    let n = (20.0 / dt).round() as usize;
    let (mut sup, mut tv, mut u_prev): (f64, f64, Option<f64>) = (0.0, 0.0, None);
    for k in 0..n {
        let t = k as f64 * dt;
        let s = xd + x;
        if t > 5.0 {
            sup = sup.max(s.abs());
        }
        // ṡ = ẍ + ẋ = u + f + ẋ; choose u = −ẋ + Q so that ṡ = Q + f.
        let q = if sign_smc {
            -g.k1 * sgn(s)
        } else {
            -g.k1 * n1(s) + beta
        };
        let u = -xd + q;
        if !sign_smc {
            beta -= dt * g.k2 * n2(s, N2_COEFFICIENT_PROOF);
        }
        if let Some(p) = u_prev {
            tv += (u - p).abs();
        }
        u_prev = Some(u);
        // Exact zero-order-hold step of ẍ = u + f, with f taken at mid-step.
        let a = u + (t + 0.5 * dt).sin();
        x += xd * dt + 0.5 * a * dt * dt;
        xd += a * dt;
    }
    (sup, tv)
}

/// T2: the super-twisting term reaches second-order sliding: sup|s| after 5 s is small
/// and shrinks about 4× when the step halves (its precision is O(dt²)).
#[test]
fn super_twisting_reaches_second_order_sliding() {
    let (s1, _) = super_twisting_run(1e-3, false);
    let (s2, _) = super_twisting_run(5e-4, false);
    assert!(s1 < 1e-3, "sup |s| = {s1:e}");
    let ratio = s1 / s2;
    assert!(
        (3.0..5.5).contains(&ratio),
        "ratio {ratio} ({s1:e} / {s2:e})"
    );
}

/// The super-twisting control is continuous: it chatters far less than a sign-function SMC of
/// the same gain, which switches at every step once on the surface.
#[test]
fn super_twisting_chatters_less_than_sign_smc() {
    let (_, tv_st) = super_twisting_run(1e-3, false);
    let (s_sign, tv_sign) = super_twisting_run(1e-3, true);
    assert!(
        tv_st * 20.0 < tv_sign,
        "total variation: super-twisting {tv_st}, sign {tv_sign}"
    );
    assert!(s_sign > 0.0);
}

/// T6: a demand beyond the limits is scaled down as a whole (direction kept), flagged, and
/// neither β nor the network weights move on that step.
#[test]
fn saturation_preserves_direction_and_freezes_adaptation() {
    let model = Remus::prestero();
    let tau_max = Tau::new(300.0, 300.0, 300.0, 10.0, 30.0, 30.0);
    let mut c = AnsController::new(
        AnsParams::default(),
        AnsSettings::new(0.01, tau_max),
        &model,
    )
    .unwrap();
    let far = Hold(Eta::new(100.0, 0.0, 0.0, 0.0, 0.0, 0.0));
    let m = Measurement {
        eta: Eta::zeros(),
        nu: Nu::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };
    let out = c.control(0.0, &m, &far);
    assert!(out.saturated);
    let ControlInput::Generalized(tau) = out.input else {
        panic!("generalised force expected")
    };
    let rho = c.diagnostics().rho;
    assert!(rho > 1.0);
    let worst = (0..6)
        .map(|i| tau[i].abs() / tau_max[i])
        .fold(0.0, f64::max);
    assert!(
        (worst - 1.0).abs() < 1e-12,
        "the binding axis sits on its limit: {worst}"
    );
    assert_eq!(c.diagnostics().beta, [0.0; 6]);
    assert!(c.network(0).weights().iter().all(|w| *w == 0.0));
    // Near the reference nothing saturates, and the states start to move.
    let near = Hold(Eta::new(0.05, 0.0, 0.0, 0.0, 0.0, 0.0));
    let at_rest = Measurement {
        eta: Eta::zeros(),
        nu: Nu::zeros(),
    };
    let out = c.control(0.01, &at_rest, &near);
    assert!(!out.saturated);
    assert!(c.diagnostics().beta.iter().any(|b| *b != 0.0));
    c.reset();
    assert_eq!(c.diagnostics().beta, [0.0; 6]);
}

#[test]
fn bad_settings_name_the_field() {
    let model = Remus::prestero();
    let mut s = AnsSettings::new(0.01, Tau::repeat(100.0));
    s.tau_max[2] = -1.0;
    let e = AnsController::new(AnsParams::default(), s, &model)
        .unwrap_err()
        .to_string();
    assert!(e.contains("tau_max[2]"), "{e}");
    let e = AnsController::new(
        AnsParams::default(),
        AnsSettings::new(0.0, Tau::repeat(1.0)),
        &model,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("period"), "{e}");
}
