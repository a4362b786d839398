//! Robust timing under load: the minimum over many short rounds, interleaving one RK4 step
//! of the model with the disturbance sets' `environment()` (ratios from the same rounds).
//!
//! Run: `cargo run --release -p disturbances --example env_timing [rounds]`

use auv_core::{Disturbance, Rk4, VehicleDynamics};
use auv_dynamics::{QuaternionForm, Remus, RemusParams, VehicleState};
use disturbances::{DisturbanceConfig, Preset, WaveOverrides};
use std::hint::black_box;
use std::time::Instant;

fn set(components: Option<usize>, atten: bool) -> disturbances::DisturbanceSet {
    let mut config = DisturbanceConfig::from_preset(Preset::Paper, 7);
    if let Some(m) = components {
        config.waves = Some(WaveOverrides {
            components: Some(m),
            depth_attenuation: Some(atten),
            ..Default::default()
        });
    }
    config
        .resolve()
        .and_then(|s| s.realise(&RemusParams::prestero(), 3600.0))
        .expect("valid preset")
        .disturbance
}

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("rounds"))
        .unwrap_or(40);
    let remus = Remus::prestero();
    let form = QuaternionForm(&remus);
    let rk4 = Rk4::new(0.01).expect("step");
    let x0 = VehicleState::new(
        auv_core::Eta::new(3.0, 2.0, 2.5, 0.01, 0.02, 0.5),
        auv_core::Nu::new(1.5, 0.05, 0.02, 0.01, 0.02, 0.03),
    )
    .to_quaternion_vector();
    let input = remus.actuators(0.05, -0.02);
    let snap = form.snapshot(&x0);
    let sets = [
        ("full (20 waves)", set(Some(20), false)),
        ("full, attenuated", set(Some(20), true)),
        ("paper (30 waves)", set(None, false)),
    ];
    const N: usize = 20_000;
    let mut best = [f64::INFINITY; 4];
    let mut t = 0.0;
    for _ in 0..rounds {
        let start = Instant::now();
        for _ in 0..N {
            black_box(rk4.step(&form, black_box(12.34), black_box(&x0), &input));
        }
        best[0] = best[0].min(start.elapsed().as_secs_f64() / N as f64);
        for (i, (_, s)) in sets.iter().enumerate() {
            let start = Instant::now();
            for _ in 0..N {
                t += 0.0025;
                black_box(s.environment(black_box(t), black_box(&snap)));
            }
            best[i + 1] = best[i + 1].min(start.elapsed().as_secs_f64() / N as f64);
        }
    }
    println!("rk4 step: {:.1} ns", best[0] * 1e9);
    for (i, (name, _)) in sets.iter().enumerate() {
        println!(
            "{name}: {:.1} ns, ratio {:.2}",
            best[i + 1] * 1e9,
            best[i + 1] / best[0]
        );
    }
}
