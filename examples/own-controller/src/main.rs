//! Runs the earth-frame PD controller on each of auvlab's references and prints the
//! paper's cost (eq. 58) and the settled RMS position error.

fn main() -> Result<(), experiments::Error> {
    for trajectory in ["straight", "paper", "spiral"] {
        let r = own_controller::run(trajectory, 1.5)?;
        let rms = r.metrics.rms_error.unwrap_or([f64::NAN; 6]);
        println!(
            "{trajectory:<9} cost {:>10.4}  settled RMS error x {:.3} m, y {:.3} m, z {:.3} m{}",
            r.cost(),
            rms[0],
            rms[1],
            rms[2],
            if r.diverged { "  (diverged)" } else { "" }
        );
    }
    Ok(())
}
