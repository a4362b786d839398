//! Evaluates the full disturbance set (current + 20 waves + uncertainty) many times, for
//! instruction-count profiling (`valgrind --tool=callgrind`).
//!
//! Run: `cargo run --release -p disturbances --example env_profile [calls] [variant]`,
//! variant `full` (default), `atten` (depth attenuation on), `paper` (the preset, 30 waves)
//! or `rk4` (one RK4 step of the quaternion-form model instead, the yardstick). Per-call
//! instructions: (count for `calls` − count for 0 calls) / `calls`.

use auv_core::{Disturbance, Mat3, Nu, Vec3, VehicleSnapshot};
use auv_dynamics::RemusParams;
use disturbances::{DisturbanceConfig, Preset, WaveOverrides};
use std::hint::black_box;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let calls: usize = args
        .next()
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(100_000);
    let variant = args.next().unwrap_or_else(|| "full".to_owned());
    let mut config = DisturbanceConfig::from_preset(Preset::Paper, 7);
    match variant.as_str() {
        "full" => {
            config.waves = Some(WaveOverrides {
                components: Some(20),
                ..Default::default()
            })
        }
        "atten" => {
            config.waves = Some(WaveOverrides {
                components: Some(20),
                depth_attenuation: Some(true),
                ..Default::default()
            })
        }
        "paper" | "rk4" => {}
        other => return Err(format!("unknown variant {other}").into()),
    }
    let run = config
        .resolve()?
        .realise(&RemusParams::prestero(), 3600.0)?;
    let snap = VehicleSnapshot {
        position: Vec3::new(3.0, 2.0, 2.5),
        rotation: {
            let (s, c) = 0.5f64.sin_cos();
            Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
        },
        nu: Nu::new(1.5, 0.05, 0.02, 0.01, 0.02, 0.03),
    };
    let mut acc = 0.0;
    let mut t = 0.0;
    if variant == "rk4" {
        // The yardstick: one RK4 step of the quaternion-form model (as the bench).
        use auv_core::{Rk4, VehicleDynamics};
        use auv_dynamics::{QuaternionForm, Remus, VehicleState};
        let remus = Remus::prestero();
        let form = QuaternionForm(&remus);
        let rk4 = Rk4::new(0.01)?;
        let x0 = VehicleState::new(
            auv_core::Eta::new(3.0, 2.0, 2.5, 0.01, 0.02, 0.5),
            Nu::new(1.5, 0.05, 0.02, 0.01, 0.02, 0.03),
        )
        .to_quaternion_vector();
        let input = remus.actuators(0.05, -0.02);
        let _ = form.snapshot(&x0);
        for _ in 0..calls {
            let x = black_box(rk4.step(&form, black_box(12.34), black_box(&x0), &input));
            acc += x[0];
        }
        println!("{variant}: {calls} calls, checksum {acc:.17e}");
        return Ok(());
    }
    for _ in 0..calls {
        t += 0.0025;
        let env = black_box(run.disturbance.environment(black_box(t), black_box(&snap)));
        acc +=
            env.force.sum() + env.acceleration.sum() + env.current.sum() + env.current_rate.sum();
    }
    println!("{variant}: {calls} calls, checksum {acc:.17e}");
    Ok(())
}
