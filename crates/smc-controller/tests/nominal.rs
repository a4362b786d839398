//! The ANS controller on nominal models other than REMUS, through `auv_core::NominalModel`.

use auv_core::kinematics::j_matrix;
use auv_core::{Eta, Mat6, Measurement, NominalModel, Nu, Tau, Vec3};
use auv_dynamics::Remus;
use auv_sim::testing::{Hold, Scaled, generalized_force as force};
use smc_controller::{AnsController, AnsParams, AnsSettings};

/// A fully actuated neutrally buoyant body with linear damping, M₀ν̇ = τ − dν: no REMUS.
#[derive(Debug, Clone)]
struct PointMass {
    m: Mat6,
    m_inv: Mat6,
    damping: f64,
}

impl NominalModel for PointMass {
    fn mass_matrix(&self) -> &Mat6 {
        &self.m
    }
    fn mass_matrix_inv(&self) -> &Mat6 {
        &self.m_inv
    }
    fn free_forces(&self, nu: &Nu, _gravity_body: &Vec3) -> Tau {
        -nu * self.damping
    }
}

/// τ = M₀J⁻¹v: doubling the nominal mass doubles every command bit for bit (a factor of 2
/// is exact in every product and sum), as long as the adaptive states agree — and they do,
/// since they are driven by s, which does not depend on the model.
#[test]
fn the_command_scales_with_the_nominal_mass() {
    let remus = Remus::prestero();
    let doubled = Scaled::new(remus.clone(), 2.0);
    let settings = AnsSettings::new(0.01, Tau::repeat(f64::INFINITY));
    let mut a = AnsController::new(AnsParams::default(), settings.clone(), &remus).unwrap();
    let mut b = AnsController::new(AnsParams::default(), settings.clone(), &doubled).unwrap();
    let mut ff = settings;
    ff.nominal_feedforward = true;
    let mut c = AnsController::new(AnsParams::default(), ff.clone(), &remus).unwrap();
    let mut d = AnsController::new(AnsParams::default(), ff, &doubled).unwrap();
    let r = Hold(Eta::new(2.0, -1.0, 0.5, 0.1, -0.2, 0.7));
    for k in 0..20 {
        let x = 0.05 * k as f64;
        let m = Measurement {
            eta: Eta::new(x, 0.1 * x, 0.0, 0.02, -0.01 * x, 0.3 * x),
            nu: Nu::new(1.0 + x, 0.1, -0.05, 0.01, 0.02 * x, -0.03),
        };
        let t = 0.01 * k as f64;
        assert_eq!(
            force(&mut b, t, &m, &r),
            force(&mut a, t, &m, &r) * 2.0,
            "{k}"
        );
        // With the feedforward, G₀ = J̇ν + JM₀⁻¹(free) is the same for both models (up
        // to the rounding of M₀⁻¹/2 · 2F), so the commands still differ by the factor.
        let (tc, td) = (force(&mut c, t, &m, &r), force(&mut d, t, &m, &r));
        assert!(
            (td - tc * 2.0).amax() <= 1e-12 * tc.amax(),
            "{k}: {td} vs {tc}"
        );
    }
}

/// A user's own vehicle: ANS with its default gains holds a 30 kg point mass at a set-point,
/// the plant M₀ν̇ = τ − dν, η̇ = J(η)ν integrated by explicit Euler at 1 ms.
#[test]
fn ans_holds_a_vehicle_that_is_not_remus() {
    let m = 30.0;
    let body = PointMass {
        m: Mat6::identity() * m,
        m_inv: Mat6::identity() / m,
        damping: 20.0,
    };
    let mut c = AnsController::new(
        AnsParams::default(),
        AnsSettings::new(0.01, Tau::repeat(2000.0)),
        &body,
    )
    .unwrap();
    let target = Eta::new(1.0, -0.5, 0.3, 0.1, -0.1, 0.4);
    let r = Hold(target);
    let (mut eta, mut nu) = (Eta::zeros(), Nu::zeros());
    let h = 1e-3;
    let mut tau = Tau::zeros();
    for k in 0..20_000 {
        if k % 10 == 0 {
            tau = force(&mut c, k as f64 * h, &Measurement { eta, nu }, &r);
        }
        let nu_dot = body.m_inv * (tau + body.free_forces(&nu, &Vec3::z()));
        eta += j_matrix(&eta) * nu * h;
        nu += nu_dot * h;
    }
    let err = (target - eta).amax();
    assert!(err < 0.02, "error after 20 s: {err}, η = {eta}");
}
