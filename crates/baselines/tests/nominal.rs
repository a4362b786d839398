//! ANFSGA and ANFSMC on a nominal model other than REMUS, through `auv_core::NominalModel`.

use auv_core::{Eta, Measurement, NominalModel, Nu, Tau};
use auv_dynamics::Remus;
use auv_sim::testing::{Hold, Scaled, generalized_force as force};
use baselines::anfsga::{AnfsgaController, AnfsgaParams, AnfsgaSettings};
use baselines::anfsmc::{AnfsmcController, AnfsmcParams, AnfsmcSettings};

/// τ = M₀J⁻¹a (− the free forces, for ANFSMC): doubling the nominal mass and forces doubles
/// every command bit for bit (a factor of 2 is exact in every product and sum), while the
/// adaptive states, driven by s alone, stay equal.
#[test]
fn the_command_scales_with_the_nominal_model() {
    let remus = Remus::prestero();
    let doubled = Scaled::new(remus.clone(), 2.0);
    let unlimited = Tau::repeat(f64::INFINITY);
    let ga = |n: &dyn NominalModel| {
        AnfsgaController::new(
            AnfsgaParams::default(),
            AnfsgaSettings::new(0.01, unlimited),
            n,
        )
        .unwrap()
    };
    let (mut ga_r, mut ga_d) = (ga(&remus), ga(&doubled));
    let settings = AnfsmcSettings::new(0.01, unlimited);
    let mut mc_r =
        AnfsmcController::new(AnfsmcParams::default(), settings.clone(), &remus).unwrap();
    let mut mc_d = AnfsmcController::new(AnfsmcParams::default(), settings, &doubled).unwrap();
    let r = Hold(Eta::new(2.0, -1.0, 0.5, 0.1, -0.2, 0.7));
    for k in 0..20 {
        let x = 0.05 * k as f64;
        let m = Measurement {
            eta: Eta::new(x, 0.1 * x, 0.0, 0.02, -0.01 * x, 0.3 * x),
            nu: Nu::new(1.0 + x, 0.1, -0.05, 0.01, 0.02 * x, -0.03),
        };
        let t = 0.01 * k as f64;
        let (a, b) = (force(&mut ga_r, t, &m, &r), force(&mut ga_d, t, &m, &r));
        assert_eq!(b, a * 2.0, "anfsga {k}");
        let (a, b) = (force(&mut mc_r, t, &m, &r), force(&mut mc_d, t, &m, &r));
        assert_eq!(b, a * 2.0, "anfsmc {k}");
        assert_ne!(a, Tau::zeros());
    }
}
