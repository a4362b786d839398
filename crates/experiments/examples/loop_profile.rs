//! Runs the 20-s case-1 closed loop many times (for `perf record`): the yardstick, with the
//! `paper` preset held per step when given the argument `paper`, otherwise undisturbed.
//!
//! `cargo run --release -p experiments --example loop_profile -- paper`

use auv_core::NoDisturbance;
use auv_dynamics::Remus;
use disturbances::{DisturbanceConfig, Preset};
use experiments::{
    ClosedLoopSettings, ComputedTorque, DEFAULT_TAU_MAX, Trajectory, run_closed_loop,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let disturbed = std::env::args().nth(1).as_deref() == Some("paper");
    let nominal = Remus::prestero();
    let traj = Trajectory::by_name("paper")?;
    let settings = ClosedLoopSettings::for_trajectory(&traj);
    let run = DisturbanceConfig::from_preset(Preset::Paper, 7)
        .resolve()?
        .realise(nominal.params(), settings.duration + 1.0)?;
    let plant = Remus::new(run.plant.clone())?;
    let mut c = ComputedTorque::new(nominal.clone(), 5.0, settings.step, DEFAULT_TAU_MAX)?;
    let mut best = f64::INFINITY;
    let mut sum = 0.0;
    for _ in 0..500 {
        let t0 = std::time::Instant::now();
        let r = if disturbed {
            run_closed_loop(&plant, &run.disturbance, &mut c, &traj, &settings, &mut ())?
        } else {
            run_closed_loop(&nominal, &NoDisturbance, &mut c, &traj, &settings, &mut ())?
        };
        best = best.min(t0.elapsed().as_secs_f64());
        sum += r.cost();
    }
    println!("best {:.3} ms per run (checksum {sum:.6})", best * 1e3);
    Ok(())
}
