//! Property tests of the model: kinematics, passivity, integrator order, earth-fixed form.

use approx::assert_relative_eq;
use auv_core::{
    DormandPrince45, DormandPrinceSettings, Dynamics, Environment, Eta, Mat6, Nu, Rk4, Tau, Vec3,
    Vec12,
};
use auv_dynamics::earth::{EarthFixed, input_matrix, lumped_g};
use auv_dynamics::kinematics::{j_dot, j_matrix, rotation_zyx};
use auv_dynamics::{ControlInput, EulerForm, QuaternionForm, Remus, RemusParams, VehicleState};
use proptest::prelude::*;
use proptest::strategy::ValueTree;

fn angle() -> impl Strategy<Value = f64> {
    -std::f64::consts::PI..std::f64::consts::PI
}

/// W = B, r_g = r_b, no propeller, fins at zero: only damping, lift and Coriolis act.
fn neutral_model() -> Remus {
    let mut p = RemusParams::prestero();
    p.buoyancy = p.weight;
    p.zg = p.zb;
    p.xprop = 0.0;
    p.kprop = 0.0;
    Remus::new(p).unwrap()
}

fn kinetic_energy(model: &Remus, nu: &Nu) -> f64 {
    let ms = (model.mass_matrix() + model.mass_matrix().transpose()) * 0.5;
    0.5 * nu.dot(&(ms * nu))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn rotation_block_is_orthonormal(phi in angle(), theta in -1.5f64..1.5, psi in angle()) {
        let eta = Eta::new(1.0, -2.0, 3.0, phi, theta, psi);
        let r = j_matrix(&eta).fixed_view::<3, 3>(0, 0).into_owned();
        let err = (r.transpose() * r - nalgebra::Matrix3::identity()).abs().max();
        prop_assert!(err < 1e-14, "RᵀR − I = {err}");
        prop_assert!((r.determinant() - 1.0).abs() < 1e-14);
    }

    /// Passivity: with no restoring forces and no input, the power of all forces is ≤ 0, so
    /// the kinetic energy ½νᵀM_sν never increases.
    #[test]
    fn kinetic_energy_never_increases(
        u in -2.0f64..2.0, v in -1.0f64..1.0, w in -1.0f64..1.0,
        p in -1.0f64..1.0, q in -1.0f64..1.0, r in -1.0f64..1.0,
        phi in angle(), theta in -1.4f64..1.4, psi in angle(),
    ) {
        let model = neutral_model();
        let nu = Nu::new(u, v, w, p, q, r);
        let input = model.actuators(0.0, 0.0);
        let rot = rotation_zyx(phi, theta, psi);
        let nu_dot = model.body_acceleration(&nu, &rot, &input, &Environment::CALM);
        let ms = (model.mass_matrix() + model.mass_matrix().transpose()) * 0.5;
        let power = nu.dot(&(ms * nu_dot));
        prop_assert!(power <= 1e-12, "dE/dt = {power} at ν = {nu:?}");
    }
}

#[test]
fn kinetic_energy_decays_along_a_trajectory() {
    let model = neutral_model();
    let form = QuaternionForm(&model);
    let input = model.actuators(0.0, 0.0);
    let rk = Rk4::new(0.01).unwrap();
    let s0 = VehicleState::new(
        Eta::new(0.0, 0.0, 0.0, 0.3, -0.2, 0.5),
        Nu::new(1.5, 0.3, -0.2, 0.8, -0.4, 0.5),
    );
    let mut x = s0.to_quaternion_vector();
    let mut e_prev = kinetic_energy(&model, &s0.nu);
    let e0 = e_prev;
    for k in 0..2000 {
        x = rk.step(&form, k as f64 * 0.01, &x, &input);
        let nu: Nu = x.fixed_rows::<6>(0).into_owned();
        let e = kinetic_energy(&model, &nu);
        assert!(e <= e_prev * (1.0 + 1e-12), "step {k}: {e} > {e_prev}");
        e_prev = e;
    }
    assert!(
        e_prev < 0.5 * e0,
        "energy should decay noticeably: {e0} -> {e_prev}"
    );
}

/// RK4's global error against a tight Dormand–Prince solution shrinks ≈ 16× when h halves.
#[test]
fn rk4_converges_with_order_four() {
    let model = Remus::prestero();
    let form = EulerForm(&model);
    let input = model.actuators(0.15, -0.1);
    let x0 = VehicleState::new(
        Eta::new(0.0, 0.0, 2.0, 0.2, -0.1, 0.3),
        Nu::new(1.5, 0.1, -0.05, 0.5, -0.1, 0.15),
    )
    .to_euler_vector();
    let t_end = 4.0;
    let dp = DormandPrince45::new(DormandPrinceSettings::default().with_tolerances(1e-13, 1e-14))
        .unwrap();
    let (truth, _) = dp.solve_at(&form, 0.0, &x0, &input, &[t_end]).unwrap();
    let err = |h: f64| {
        let rk = Rk4::new(h).unwrap();
        let n = (t_end / h).round() as usize;
        let mut x: Vec12 = x0;
        for k in 0..n {
            x = rk.step(&form, k as f64 * h, &x, &input);
        }
        (x - truth[0]).amax()
    };
    // Prestero's quadratic drags |v|v are only C¹ where a velocity crosses zero, so the
    // error ratio of a single halving depends on where the crossings fall inside a step;
    // the order is the least-squares slope of log(error) against log(h) over six halvings.
    let hs: [f64; 6] = [0.08, 0.04, 0.02, 0.01, 0.005, 0.0025];
    let pts: Vec<(f64, f64)> = hs.iter().map(|&h| (h.ln(), err(h).ln())).collect();
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let slope = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / pts.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    eprintln!("RK4 observed order (least squares over h = 0.08 .. 0.0025 s): {slope:.3}");
    assert!((3.6..4.6).contains(&slope), "observed order {slope}");
    let e3 = err(0.01);
    assert!(e3 < 1e-5, "RK4 at 0.01 s is accurate: {e3:e}");
}

/// The quaternion and Euler forms integrate the same equations: after 20 s with RK4 at
/// 0.01 s they agree far below the 1e-6 that independent ports are held to.
#[test]
fn quaternion_and_euler_forms_agree_over_20_s() {
    let model = Remus::prestero();
    let input = model.actuators(0.1745, -0.0873);
    let s0 = VehicleState::new(Eta::zeros(), Nu::new(1.5, 0.0, 0.0, 0.0, 0.0, 0.0));
    let rk = Rk4::new(0.01).unwrap();
    let (mut xe, mut xq) = (s0.to_euler_vector(), s0.to_quaternion_vector());
    let mut prev = s0;
    for k in 0..2000 {
        let t = k as f64 * 0.01;
        xe = rk.step(&EulerForm(&model), t, &xe, &input);
        xq = rk.step(&QuaternionForm(&model), t, &xq, &input);
        prev = VehicleState::from_quaternion_vector(&xq, Some(&prev));
    }
    let se = VehicleState::from_euler_vector(&xe);
    let d = (se.eta - prev.eta).amax().max((se.nu - prev.nu).amax());
    assert!(d < 1e-7, "max difference {d:e}");
    assert!(se.eta[5].abs() > 1.0, "the run turns: psi = {}", se.eta[5]);
}

#[test]
fn roll_offset_decays() {
    let mut p = RemusParams::prestero();
    p.kprop = 0.0;
    let model = Remus::new(p).unwrap();
    let input = model.actuators(0.0, 0.0);
    let form = QuaternionForm(&model);
    let rk = Rk4::new(0.01).unwrap();
    for phi0 in [-0.8, -0.3, 0.4, 0.9] {
        let s0 = VehicleState::new(
            Eta::new(0.0, 0.0, 0.0, phi0, 0.0, 0.0),
            Nu::new(1.5, 0.0, 0.0, 0.0, 0.0, 0.0),
        );
        let mut x = s0.to_quaternion_vector();
        let mut prev = s0;
        let mut late_peak: f64 = 0.0;
        for k in 0..3000 {
            x = rk.step(&form, k as f64 * 0.01, &x, &input);
            prev = VehicleState::from_quaternion_vector(&x, Some(&prev));
            if k >= 2500 {
                late_peak = late_peak.max(prev.eta[3].abs());
            }
        }
        assert!(
            late_peak < 0.3 * phi0.abs(),
            "phi0 = {phi0}: roll amplitude in the last 5 s is {late_peak}"
        );
    }
}

/// Paper eqs. (6)–(8): the earth-fixed form reproduces the body-frame accelerations through J(η).
#[test]
fn earth_fixed_form_reproduces_body_dynamics() {
    let model = Remus::prestero();
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = (
        proptest::array::uniform6(-1.0f64..1.0),
        proptest::array::uniform6(-1.0f64..1.0),
        proptest::array::uniform6(-50.0f64..50.0),
    );
    for _ in 0..200 {
        let (a, b, f) = strategy.new_tree(&mut runner).unwrap().current();
        let eta = Eta::new(
            a[0] * 10.0,
            a[1] * 10.0,
            a[2] * 10.0,
            a[3] * 3.0,
            a[4] * 1.3,
            a[5] * 3.0,
        );
        let nu = Nu::new(1.0 + b[0], b[1] * 0.5, b[2] * 0.5, b[3], b[4], b[5]);
        let tau = Tau::from_row_slice(&f);
        let rot = rotation_zyx(eta[3], eta[4], eta[5]);
        let nu_dot = model.body_acceleration(
            &nu,
            &rot,
            &ControlInput::Generalized(tau),
            &Environment::CALM,
        );
        let j = j_matrix(&eta);
        let eta_dot = j * nu;
        let eta_ddot = j_dot(&eta, &nu) * nu + j * nu_dot;
        let e = EarthFixed::new(&model, &eta, &nu);
        let lhs = e.m_eta * eta_ddot + e.c_eta * eta_dot + e.d_eta * eta_dot + e.g_eta;
        let rhs = e.force_to_earth(&tau);
        let scale = rhs.amax().max(1.0);
        assert!(
            (lhs - rhs).amax() < 1e-8 * scale,
            "eq. (6) residual {:e}",
            (lhs - rhs).amax()
        );
        // Paper eq. (8): η̈ = G(ζ) + R(ζ) F_η, with the efficient G equal to the explicit one.
        let g = lumped_g(&model, &eta, &nu);
        let r = input_matrix(&model, &eta);
        assert_relative_eq!(
            g + r * tau,
            eta_ddot,
            epsilon = 1e-9 * eta_ddot.amax().max(1.0)
        );
        let m_eta_inv: Mat6 = e.m_eta.try_inverse().unwrap();
        let g_explicit = -m_eta_inv * (e.c_eta * eta_dot + e.d_eta * eta_dot + e.g_eta);
        assert_relative_eq!(g, g_explicit, epsilon = 1e-8 * g.amax().max(1.0));
        assert_relative_eq!(r, m_eta_inv * e.j_inv.transpose(), epsilon = 1e-9);
        // C(ν) is skew-symmetric (no power), Fossen 2011 Property 3.x.
        let (c, _) = auv_dynamics::earth::body_matrices(&model, &nu);
        assert!(nu.dot(&(c * nu)).abs() < 1e-10);
    }
}

#[test]
fn a_current_pushes_a_vehicle_at_rest_downstream() {
    // A neutral vehicle at rest in a current experiences only the relative-velocity drag:
    // it accelerates towards the current's velocity.
    let model = neutral_model();
    let input = ControlInput::Generalized(Tau::zeros());
    let nu = Nu::zeros();
    let env = Environment {
        current: Vec3::new(0.3, 0.0, 0.0),
        ..Environment::CALM
    };
    let d = model.body_acceleration(&nu, &nalgebra::Matrix3::identity(), &input, &env);
    assert!(d[0] > 0.0, "pushed downstream: {d:?}");
}

#[test]
fn bad_vehicle_files_name_the_field() {
    use auv_dynamics::PRESTERO_REMUS_TOML;
    let cases = [
        (
            PRESTERO_REMUS_TOML.replace("mass = 30.479102956167", "mass = -1.0"),
            "mass",
        ),
        (
            PRESTERO_REMUS_TOML.replace("xuu = -1.62", "xuuu = -1.62"),
            "xuuu",
        ),
        (PRESTERO_REMUS_TOML.replace("zg = 0.0196\n", ""), "zg"),
        (
            PRESTERO_REMUS_TOML.replace("ixx = 0.177", "ixx = nan"),
            "ixx",
        ),
        (
            PRESTERO_REMUS_TOML.replace("kpdot = -0.0704", "kpdot = 5.0"),
            "positive definite",
        ),
    ];
    for (text, field) in cases {
        let err = RemusParams::from_toml_str(&text)
            .and_then(Remus::new)
            .unwrap_err();
        assert!(err.to_string().contains(field), "{field}: {err}");
    }
}

#[test]
fn open_loop_stops_before_the_pitch_singularity() {
    use auv_dynamics::sim::{RunTiming, simulate_open_loop_partial};
    let model = Remus::prestero();
    // A large constant pitch moment flips the nose up past 90 degrees.
    let input = ControlInput::Generalized(Tau::new(0.0, 0.0, 0.0, 0.0, 40.0, 0.0));
    let s0 = VehicleState::new(Eta::zeros(), Nu::new(1.5, 0.0, 0.0, 0.0, 0.0, 0.0));
    let timing = RunTiming {
        duration: 20.0,
        step: 0.01,
        output_interval: 0.1,
    };
    let (rows, stop) = simulate_open_loop_partial(
        &model,
        &auv_core::NoDisturbance,
        &s0,
        &input,
        &timing,
        auv_dynamics::sim::DEFAULT_PITCH_LIMIT,
    )
    .unwrap();
    let stop = stop.expect("the run must stop");
    assert!(stop.to_string().contains("Euler"), "{stop}");
    assert!(rows.len() < 201);
    assert!(
        rows.iter().all(|r| r.state.is_finite()
            && r.state.eta[4].abs() < auv_dynamics::sim::DEFAULT_PITCH_LIMIT)
    );
}

#[test]
fn derivative_is_finite_at_golden_state_in_both_forms() {
    let model = Remus::prestero();
    let s = VehicleState::new(
        Eta::new(0.0, 0.0, 0.0, 0.1, -0.2, 0.3),
        Nu::new(1.4, 0.1, -0.05, 0.2, -0.1, 0.15),
    );
    let input = model.actuators(-0.1, 0.05);
    assert!(
        EulerForm(&model)
            .derivative(0.0, &s.to_euler_vector(), &input)
            .iter()
            .all(|v| v.is_finite())
    );
    assert!(
        QuaternionForm(&model)
            .derivative(0.0, &s.to_quaternion_vector(), &input)
            .iter()
            .all(|v| v.is_finite())
    );
}

#[test]
fn vehicles_by_name() {
    use auv_dynamics::VEHICLE_NAMES;
    let default = RemusParams::by_name("prestero").unwrap();
    assert_eq!(default, RemusParams::prestero());
    assert_eq!(default.yvv, -1310.0);
    let sym = RemusParams::by_name("prestero-yvv131").unwrap();
    assert_eq!(sym.yvv, -131.0);
    assert_eq!(sym.yvv, sym.zww);
    // Only Y_v|v| (and the informational name) differ from the default.
    let (a, b) = (default.numeric_fields(), sym.numeric_fields());
    let differ: Vec<&str> = a
        .iter()
        .zip(&b)
        .filter(|(x, y)| x.1 != y.1)
        .map(|(x, _)| x.0)
        .collect();
    assert_eq!(differ, ["yvv"]);
    assert_ne!(default.name, sym.name);
    for (name, _) in VEHICLE_NAMES {
        assert!(Remus::named(name).is_ok(), "{name}");
    }
    let e = Remus::named("remus600").unwrap_err().to_string();
    assert!(
        e.contains("remus600") && VEHICLE_NAMES.iter().all(|(n, _)| e.contains(n)),
        "{e}"
    );
}
