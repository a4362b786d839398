//! `auvlab_fastmath::sin_cos` is a bit-identical copy of `kinematics::fast_sin_cos`: the same
//! bits at every argument the accuracy harness draws, at the multiples of π/4 and at the
//! range ends. (While both exist; the kinematics is to call the crate's kernel.)

use auv_dynamics::kinematics::fast_sin_cos;
use auvlab_fastmath::accuracy::{Sampler, edge_points};
use auvlab_fastmath::{SIN_COS_ARG_MAX, sin_cos};

#[test]
fn fastmath_sin_cos_is_the_kinematics_kernel_bit_for_bit() {
    let same = |x: f64| {
        let (a, b) = (sin_cos(x), fast_sin_cos(x));
        assert_eq!(
            (a.0.to_bits(), a.1.to_bits()),
            (b.0.to_bits(), b.1.to_bits()),
            "x = {x:e}"
        );
    };
    let mut rng = Sampler::new(0x51c0);
    for _ in 0..1_000_000 {
        same(rng.spread(-SIN_COS_ARG_MAX, SIN_COS_ARG_MAX));
    }
    for x in edge_points(-SIN_COS_ARG_MAX, SIN_COS_ARG_MAX) {
        same(x);
    }
    for k in -1000..=1000 {
        let x = k as f64 * std::f64::consts::FRAC_PI_4;
        for x in [x, x.next_up(), x.next_down()] {
            same(x);
        }
    }
    for x in [2e5, -1e300, f64::INFINITY, f64::NEG_INFINITY] {
        same(x);
    }
    assert!(sin_cos(f64::NAN).0.is_nan() && fast_sin_cos(f64::NAN).0.is_nan());
}
