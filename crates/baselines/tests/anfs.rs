//! ANFSGA and ANFSMC one step at a time: the interface rules of
//! `docs/baselines.md#model-knowledge-and-fairness` and
//! `docs/controllers.md#the-law-step-by-step` (saturation, conditional integration, reset, no NaN),
//! and a short local closed loop
//! (RK4 on the quaternion form, 10-ms zero-order hold, the paper's case 1, paper eqs. (59)–(61))
//! that checks convergence without the `experiments` crate (which depends on this one).

#![allow(clippy::needless_range_loop)]
use auv_core::{
    ControlInput, Controller, Eta, Measurement, Nu, Reference, ReferencePoint, Rk4, Tau,
    tracking_error,
};
use auv_dynamics::{QuaternionForm, Remus, VehicleState};
use baselines::anfsga::{AnfsgaController, AnfsgaParams, AnfsgaSettings};
use baselines::anfsmc::{AnfsmcController, AnfsmcParams, AnfsmcSettings};
use std::f64::consts::PI;

const DT: f64 = 0.01;

/// The paper's case 1 as `experiments::PaperCase1` builds it: X = 4 cos(πt/10),
/// Y = 3 sin(πt/5), and the depth and attitude steps (1 m; π/3, π/4, π/3.5) through the
/// critically damped prefilter 1/(τs + 1)², τ = 0.5 s.
struct PaperCase;

impl Reference for PaperCase {
    fn at(&self, t: f64) -> ReferencePoint {
        let (mut eta, mut d, mut dd) = (Eta::zeros(), Eta::zeros(), Eta::zeros());
        let (wx, wy) = (PI / 10.0, PI / 5.0);
        eta[0] = 4.0 * (wx * t).cos();
        d[0] = -4.0 * wx * (wx * t).sin();
        dd[0] = -4.0 * wx * wx * (wx * t).cos();
        eta[1] = 3.0 * (wy * t).sin();
        d[1] = 3.0 * wy * (wy * t).cos();
        dd[1] = -3.0 * wy * wy * (wy * t).sin();
        let tau = 0.5;
        let a = t / tau;
        let e = (-a).exp();
        let s = (
            1.0 - (1.0 + a) * e,
            t / (tau * tau) * e,
            (1.0 - a) / (tau * tau) * e,
        );
        for (j, amp) in [(2, 1.0), (3, PI / 3.0), (4, PI / 4.0), (5, PI / 3.5)] {
            eta[j] = amp * s.0;
            d[j] = amp * s.1;
            dd[j] = amp * s.2;
        }
        ReferencePoint {
            eta,
            eta_dot: d,
            eta_ddot: dd,
        }
    }
    fn duration(&self) -> f64 {
        20.0
    }
    fn name(&self) -> &str {
        "paper"
    }
}

/// A fixed set-point.
struct Hold(Eta);

impl Reference for Hold {
    fn at(&self, _t: f64) -> ReferencePoint {
        ReferencePoint {
            eta: self.0,
            eta_dot: Eta::zeros(),
            eta_ddot: Eta::zeros(),
        }
    }
    fn duration(&self) -> f64 {
        1.0
    }
    fn name(&self) -> &str {
        "hold"
    }
}

const TAU_MAX: Tau = Tau::new(300.0, 8000.0, 1000.0, 10.0, 200.0, 200.0);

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

/// Runs the local closed loop for `duration` s; returns (peak |e| per DOF after 5 s,
/// saturated-step fraction, the force history).
fn run(c: &mut dyn Controller, duration: f64) -> ([f64; 6], f64, Vec<Tau>) {
    let model = Remus::prestero();
    let form = QuaternionForm(&model);
    let rk4 = Rk4::new(DT).unwrap();
    let mut state = VehicleState::new(Eta::zeros(), Nu::zeros());
    let mut x = state.to_quaternion_vector();
    let n = (duration / DT).round() as usize;
    let (mut peak, mut sat, mut taus) = ([0.0f64; 6], 0usize, Vec::with_capacity(n));
    for k in 0..n {
        let t = k as f64 * DT;
        if k > 0 {
            state = VehicleState::from_quaternion_vector(&x, Some(&state));
        }
        let e = tracking_error(&PaperCase.at(t).eta, &state.eta);
        if t >= 5.0 {
            for j in 0..6 {
                peak[j] = peak[j].max(e[j].abs());
            }
        }
        let out = c.control(
            t,
            &Measurement {
                eta: state.eta,
                nu: state.nu,
            },
            &PaperCase,
        );
        let ControlInput::Generalized(tau) = out.input else {
            panic!("a generalised force is expected");
        };
        assert!(tau.iter().all(|v| v.is_finite()), "{} at t = {t}", c.name());
        sat += out.saturated as usize;
        taus.push(tau);
        x = rk4.step(&form, t, &x, &out.input);
        assert!(x.iter().all(|v| v.is_finite()));
    }
    (peak, sat as f64 / n as f64, taus)
}

#[test]
fn both_track_the_paper_case_in_a_local_loop() {
    let mut cs: [Box<dyn Controller>; 2] = [Box::new(anfsga(TAU_MAX)), Box::new(anfsmc(TAU_MAX))];
    for c in cs.iter_mut() {
        let (peak, sat, taus) = run(c.as_mut(), 12.0);
        for j in 0..3 {
            assert!(peak[j] < 0.05, "{} dof {j}: {} m", c.name(), peak[j]);
        }
        for j in 3..6 {
            assert!(
                peak[j] < 3f64.to_radians(),
                "{} dof {j}: {} rad",
                c.name(),
                peak[j]
            );
        }
        assert!(sat < 0.1, "{}: saturated {sat}", c.name());
        for tau in &taus {
            for i in 0..6 {
                assert!(tau[i].abs() <= TAU_MAX[i] * (1.0 + 1e-12));
            }
        }
        // Reset, run again: bit-identical.
        c.reset();
        let (_, _, again) = run(c.as_mut(), 12.0);
        assert_eq!(taus, again, "{}", c.name());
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
    for j in 0..6 {
        assert_eq!(c.consequents(j), &w0[j]);
    }
    let mut c = anfsmc(Tau::repeat(1e9));
    assert!(!c.control(0.0, &measurement(), &target).saturated);
    assert_ne!(c.consequents(0), &w0[0]);
    c.control(DT, &measurement(), &target);
    c.reset();
    for j in 0..6 {
        assert_eq!(c.consequents(j), &w0[j]);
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
