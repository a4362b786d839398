//! Measures the figures of `docs/experiments.md`: the computed-torque yardstick on the three
//! references (errors after 5 s, the generalised force each needs), with Prestero's
//! Y_v|v| = −1310 and the symmetric −131, and the two disturbance-sampling modes on the
//! `paper` preset (cost difference, speed).
//!
//! `cargo run --release -p experiments --example yardstick`

use auv_core::{NoDisturbance, Tau};
use auv_dynamics::{Remus, RemusParams};
use disturbances::{DisturbanceConfig, Preset};
use experiments::{
    ClosedLoopSettings, ComputedTorque, DEFAULT_TAU_MAX, DisturbanceSampling, Trajectory,
    closed_loop::TRAJECTORY_NAMES_FOR_DOCS, ctc::inverse_dynamics_peak, run_closed_loop,
};

fn fmt6(v: &[f64; 6], scale: [f64; 6]) -> String {
    v.iter()
        .zip(scale)
        .map(|(a, s)| format!("{:10.3e}", a * s))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Peak |τ_j| of the rows from `from` seconds on.
struct PeakAfter {
    from: f64,
    peak: [f64; 6],
}

impl experiments::Observer for PeakAfter {
    fn observe(&mut self, row: &experiments::TraceRow) {
        if row.t >= self.from - 1e-9 {
            for j in 0..6 {
                self.peak[j] = self.peak[j].max(row.tau[j].abs());
            }
        }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let unlimited = Tau::repeat(f64::INFINITY);
    let cm_deg = [
        100.0,
        100.0,
        100.0,
        57.29577951308232,
        57.29577951308232,
        57.29577951308232,
    ];
    let one = [1.0; 6];
    for (label, yvv) in [
        ("Prestero yvv = -1310", None),
        ("symmetric yvv = -131", Some(-131.0)),
    ] {
        let mut p = RemusParams::prestero();
        if let Some(y) = yvv {
            p.yvv = y;
        }
        let model = Remus::new(p)?;
        println!("== {label}");
        for name in TRAJECTORY_NAMES_FOR_DOCS {
            let traj = Trajectory::by_name(name)?;
            let settings = ClosedLoopSettings::for_trajectory(&traj);
            let all = inverse_dynamics_peak(&model, &traj, settings.step, 0.0, settings.duration);
            let late = inverse_dynamics_peak(&model, &traj, settings.step, 5.0, settings.duration);
            let a: [f64; 6] = std::array::from_fn(|j| all[j]);
            let l: [f64; 6] = std::array::from_fn(|j| late[j]);
            println!(
                "{name:9} inverse dynamics peak, all t  {}\n{name:9} inverse dynamics peak, t >= 5 {}",
                fmt6(&a, one),
                fmt6(&l, one)
            );
            for (lim_label, lim) in [
                ("unlimited", unlimited),
                ("DEFAULT_TAU_MAX", DEFAULT_TAU_MAX),
            ] {
                let mut c = ComputedTorque::new(
                    model.clone(),
                    ComputedTorque::DEFAULT_OMEGA,
                    settings.step,
                    lim,
                )?;
                let r = run_closed_loop(&model, &NoDisturbance, &mut c, &traj, &settings, &mut ())?;
                let m = &r.metrics;
                println!(
                    "{name:9} {lim_label:16} J {:8.4} div {} sat {:.4}\n   rms cm/deg  {}\n   peak cm/deg {}\n   |tau| peak  {}",
                    m.cost,
                    r.diverged,
                    m.saturation_fraction,
                    fmt6(&m.rms_error.unwrap(), cm_deg),
                    fmt6(&m.peak_error.unwrap(), cm_deg),
                    fmt6(&m.tau_peak, one)
                );
            }
        }
    }
    // Undisturbed run time, minimum over repetitions.
    for name in TRAJECTORY_NAMES_FOR_DOCS {
        let traj = Trajectory::by_name(name)?;
        let settings = ClosedLoopSettings::for_trajectory(&traj);
        let model = Remus::prestero();
        let mut c = ComputedTorque::new(
            model.clone(),
            ComputedTorque::DEFAULT_OMEGA,
            settings.step,
            DEFAULT_TAU_MAX,
        )?;
        let mut best = f64::INFINITY;
        for _ in 0..50 {
            let t0 = std::time::Instant::now();
            std::hint::black_box(run_closed_loop(
                &model,
                &NoDisturbance,
                &mut c,
                &traj,
                &settings,
                &mut (),
            )?);
            best = best.min(t0.elapsed().as_secs_f64());
        }
        println!(
            "{name:9} no disturbance: {:.3} ms per run ({} steps, {:.0} ns/step)",
            best * 1e3,
            (settings.duration / settings.step + 1e-9).floor(),
            best / (settings.duration / settings.step).floor() * 1e9
        );
    }
    // Need under the paper preset (nominal CTC, perturbed plant), and sampling modes.
    let nominal = Remus::prestero();
    println!("== paper preset, CTC without limits (nominal model, perturbed plant), seeds 1..=8");
    for name in TRAJECTORY_NAMES_FOR_DOCS {
        let traj = Trajectory::by_name(name)?;
        let base = ClosedLoopSettings::for_trajectory(&traj);
        let mut need = [0.0f64; 6];
        let mut need_late = [0.0f64; 6];
        let mut dj = Vec::new();
        let mut times = [0.0f64; 2];
        for seed in 1..=8u64 {
            let run = DisturbanceConfig::from_preset(Preset::Paper, seed)
                .resolve()?
                .realise(nominal.params(), base.duration + 1.0)?;
            let plant = Remus::new(run.plant.clone())?;
            let mut costs = [0.0; 2];
            let mut late = PeakAfter {
                from: 5.0,
                peak: [0.0; 6],
            };
            {
                let mut c = ComputedTorque::new(
                    nominal.clone(),
                    ComputedTorque::DEFAULT_OMEGA,
                    base.step,
                    unlimited,
                )?;
                run_closed_loop(&plant, &run.disturbance, &mut c, &traj, &base, &mut late)?;
                for (n, p) in need_late.iter_mut().zip(late.peak) {
                    *n = n.max(p);
                }
            }
            for (i, mode) in [
                DisturbanceSampling::PerStage,
                DisturbanceSampling::HeldPerStep,
            ]
            .into_iter()
            .enumerate()
            {
                let settings = base.with_sampling(mode);
                let mut c = ComputedTorque::new(
                    nominal.clone(),
                    ComputedTorque::DEFAULT_OMEGA,
                    settings.step,
                    unlimited,
                )?;
                // Warm and time over several repetitions.
                // Minimum over repetitions: the least disturbed by other load on the machine.
                let mut best = f64::INFINITY;
                let mut r = None;
                for _ in 0..20 {
                    let t0 = std::time::Instant::now();
                    r = Some(run_closed_loop(
                        &plant,
                        &run.disturbance,
                        &mut c,
                        &traj,
                        &settings,
                        &mut (),
                    )?);
                    best = best.min(t0.elapsed().as_secs_f64());
                }
                times[i] += best;
                let r = r.unwrap();
                costs[i] = r.cost();
                if i == 0 {
                    for (n, p) in need.iter_mut().zip(r.metrics.tau_peak) {
                        *n = n.max(p);
                    }
                }
            }
            dj.push((costs[0], costs[1]));
        }
        let maxrel = dj
            .iter()
            .map(|(a, b)| ((b - a) / a).abs())
            .fold(0.0, f64::max);
        let maxabs = dj.iter().map(|(a, b)| (b - a).abs()).fold(0.0, f64::max);
        let mean: f64 = dj.iter().map(|p| p.0).sum::<f64>() / dj.len() as f64;
        let sd =
            (dj.iter().map(|p| (p.0 - mean).powi(2)).sum::<f64>() / (dj.len() - 1) as f64).sqrt();
        println!(
            "{name:9} CTC |tau| peak t >= 5 {}\n{name:9} need(unlimited) {}\n   J per-stage mean {mean:.4} sd {sd:.4}; held-vs-stage max |dJ| {maxabs:.2e} (rel {maxrel:.2e}); wall per-stage {:.3} ms held {:.3} ms",
            fmt6(&need_late, one),
            fmt6(&need, one),
            times[0] / 8.0 * 1e3,
            times[1] / 8.0 * 1e3
        );
    }
    Ok(())
}
