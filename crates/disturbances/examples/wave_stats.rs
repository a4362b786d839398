//! Prints the statistics of each preset's disturbances for a REMUS cruising at 1.5 m/s,
//! 45° to the waves, at a few depths: wave-load RMS and peak, the lumped d_i RMS and the
//! current's speed range.
//!
//! Run: `cargo run -p disturbances --example wave_stats [seed]`

use auv_core::{Disturbance, Mat3, Nu, Vec3, VehicleSnapshot};
use auv_dynamics::RemusParams;
use disturbances::{DisturbanceConfig, Preset};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let seed: u64 = std::env::args()
        .nth(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(1);
    let nominal = RemusParams::prestero();
    let (u, duration, dt) = (1.5, 600.0, 0.05);
    let psi = -std::f64::consts::FRAC_PI_4; // χ_e = β_w − ψ = 45° for β_w = 0
    println!(
        "seed {seed}: REMUS at {u} m/s, heading {:.0} deg, {duration} s record",
        psi.to_degrees()
    );
    println!(
        "{:<6} {:>5} {:>6} {:>5} {:>9} {:>9} {:>9} {:>9} {:>10} {:>12}",
        "preset", "Hs", "Tp", "z", "X_rms", "Y_rms", "|X|max", "N_rms", "|d_u|rms", "current"
    );
    for preset in [Preset::Calm, Preset::Paper, Preset::Rough] {
        let spec = DisturbanceConfig::from_preset(preset, seed).resolve()?;
        let run = spec.realise(&nominal, duration)?;
        for z in [0.0, 1.0, 3.0] {
            let n = (duration / dt) as usize;
            let (mut sx, mut sy, mut sn, mut xmax, mut du) = (0.0, 0.0, 0.0, 0.0f64, 0.0);
            let (mut vmin, mut vmax) = (f64::INFINITY, 0.0f64);
            let (s, c) = psi.sin_cos();
            for j in 0..n {
                let t = j as f64 * dt;
                let v = VehicleSnapshot {
                    position: Vec3::new(u * t * c, u * t * s, z),
                    rotation: Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
                    nu: Nu::new(u, 0.0, 0.0, 0.0, 0.0, 0.0),
                };
                let env = run.disturbance.environment(t, &v);
                sx += env.force[0] * env.force[0];
                sy += env.force[1] * env.force[1];
                sn += env.force[5] * env.force[5];
                xmax = xmax.max(env.force[0].abs());
                du += env.acceleration[0] * env.acceleration[0];
                vmin = vmin.min(env.current.norm());
                vmax = vmax.max(env.current.norm());
            }
            let rms = |s: f64| (s / n as f64).sqrt();
            println!(
                "{:<6} {:>5.2} {:>6.2} {:>5.1} {:>9.2} {:>9.2} {:>9.2} {:>9.3} {:>10.4} {:>5.3}-{:<5.3}{}",
                preset.name(),
                spec.waves.hs,
                spec.waves.tp,
                z,
                rms(sx),
                rms(sy),
                xmax,
                rms(sn),
                rms(du),
                vmin,
                vmax,
                if spec.waves.depth_attenuation {
                    "  (attenuated)"
                } else {
                    ""
                }
            );
        }
    }
    Ok(())
}
