//! The disturbance set in lanes equals the one-run environment lane by lane, bit for bit:
//! every preset, with and without depth attenuation, on states that take the fast kernels,
//! states beyond their range (a huge position, a deep vehicle, NaN) and a vertical attitude.

use auv_core::kinematics::rotation_zyx;
use auv_core::{Disturbance, Environment, Mat3, Nu, Vec3, VehicleSnapshot};
use auv_dynamics::RemusParams;
use auvlab_fastmath::accuracy::Sampler;
use auvlab_simd::{F64x4, Real};
use disturbances::{DisturbanceSpec, Preset};

fn lanes(s: &[VehicleSnapshot; 4]) -> VehicleSnapshot<F64x4> {
    VehicleSnapshot {
        position: nalgebra::Vector3::from_fn(|j, _| F64x4::from_fn(|i| s[i].position[j])),
        rotation: nalgebra::Matrix3::from_fn(|r, c| F64x4::from_fn(|i| s[i].rotation[(r, c)])),
        nu: nalgebra::SVector::<F64x4, 6>::from_fn(|j, _| F64x4::from_fn(|i| s[i].nu[j])),
    }
}

fn bits(e: &Environment) -> Vec<u64> {
    e.force
        .iter()
        .chain(e.acceleration.iter())
        .chain(e.current.iter())
        .chain(e.current_rate.iter())
        .map(|v| if v.is_nan() { u64::MAX } else { v.to_bits() })
        .collect()
}

fn state(rng: &mut Sampler, odd: usize) -> VehicleSnapshot {
    let mut position = Vec3::new(
        40.0 * rng.signed_unit(),
        40.0 * rng.signed_unit(),
        30.0 * rng.unit(),
    );
    let mut rotation: Mat3 = rotation_zyx(
        rng.signed_unit(),
        1.4 * rng.signed_unit(),
        3.0 * rng.signed_unit(),
    );
    match odd {
        1 => position.x = 3e7, // beyond the sine's range
        2 => position.z = 5e3, // beyond 2^x's range
        3 => position.y = f64::NAN,
        4 => rotation = rotation_zyx(0.3, std::f64::consts::FRAC_PI_2, 1.0), // cos θ = 0
        _ => {}
    }
    VehicleSnapshot {
        position,
        rotation,
        nu: Nu::from_fn(|_, _| rng.signed_unit()),
    }
}

#[test]
fn the_set_in_lanes_equals_the_one_run_environment() {
    let mut rng = Sampler::new(0x1a_4e5);
    for preset in Preset::ALL {
        for atten in [false, true] {
            let mut spec = DisturbanceSpec::preset(preset, 7);
            spec.waves.depth_attenuation = atten;
            let set = spec
                .realise(&RemusParams::prestero(), 30.0)
                .unwrap()
                .disturbance;
            for k in 0..400 {
                let t = 0.01 * k as f64 * 7.3;
                // Every fifth batch has one odd lane; the others take the fast kernels.
                let odd = if k % 5 == 0 { 1 + (k / 5) % 4 } else { 0 };
                let s: [VehicleSnapshot; 4] =
                    std::array::from_fn(|i| state(&mut rng, if i == k % 4 { odd } else { 0 }));
                let got = set.environment_lanes(t, &lanes(&s));
                for (i, si) in s.iter().enumerate() {
                    let want = set.environment(t, si);
                    assert_eq!(
                        bits(&got.lane(i)),
                        bits(&want),
                        "{preset:?} atten {atten} t {t} lane {i}"
                    );
                }
            }
        }
    }
}
