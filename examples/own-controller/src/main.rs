//! Runs the nominal-model PD controller on each of auvlab's references, undisturbed and under
//! the `paper` disturbance preset (seed 1), and prints the paper's cost (eq. 58) and the
//! settled RMS position error.

use disturbances::Preset;

fn main() -> Result<(), experiments::Error> {
    for trajectory in ["straight", "paper", "spiral"] {
        for (label, disturbances) in [("none", None), ("paper", Some((Preset::Paper, 1)))] {
            let r = own_controller::run(trajectory, 1.5, disturbances)?;
            let rms = r.metrics.rms_error.unwrap_or([f64::NAN; 6]);
            println!(
                "{trajectory:<9} {label:<6} cost {:>9.4}  settled RMS error x {:.3} m, y {:.3} m, z {:.3} m, roll {:.2} deg{}",
                r.cost(),
                rms[0],
                rms[1],
                rms[2],
                rms[3].to_degrees(),
                if r.diverged { "  (diverged)" } else { "" }
            );
        }
    }
    Ok(())
}
