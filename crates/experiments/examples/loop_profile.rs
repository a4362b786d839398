//! Runs the 20-s case-1 closed loop many times (for profilers: callgrind, `perf record`).
//! Arguments: `paper` holds the `paper` preset (seed 7) per step, otherwise undisturbed; a
//! controller name (`ans`, `ctc`, … from `experiments::controllers::CONTROLLER_NAMES`;
//! default `ctc`, the computed-torque yardstick); a run count (default 500); `replay`: run
//! the controller once, record its force at every step, and time the loop with a controller
//! that replays that record (the same trajectory and cost, the controller's own cost
//! removed: what plant, disturbance and loop take alone).
//!
//! `cargo run --release -p experiments --example loop_profile -- paper ans 500`

use disturbances::Preset;
use experiments::{Case, ForceRecord, Replay};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let disturbed = args.iter().any(|a| a == "paper");
    let runs: usize = args.iter().find_map(|a| a.parse().ok()).unwrap_or(500);
    let name = args
        .iter()
        .find(|a| experiments::controllers::CONTROLLER_NAMES.contains(&a.as_str()))
        .map_or("ctc", String::as_str);
    let case = Case::standard("paper", disturbed.then_some(Preset::Paper), 7)?;
    let mut c = case.controller(name, None)?;
    if args.iter().any(|a| a == "replay") {
        let mut rec = ForceRecord::default();
        let r0 = case.run(c.as_mut(), &mut rec)?;
        println!("{name}: cost {:.12} (recorded)", r0.cost());
        c = Box::new(Replay::new(rec, case.settings.step)?);
    }
    let mut best = f64::INFINITY;
    let mut sum = 0.0;
    for _ in 0..runs {
        c.reset();
        let t0 = std::time::Instant::now();
        let r = case.run(c.as_mut(), &mut ())?;
        best = best.min(t0.elapsed().as_secs_f64());
        sum += r.cost();
    }
    println!(
        "{name} {}: best {:.3} ms per run of {runs} (checksum {sum:.12})",
        if disturbed {
            "paper preset"
        } else {
            "undisturbed"
        },
        best * 1e3
    );
    Ok(())
}
