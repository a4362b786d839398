//! The QPSO-MPC budget study of `docs/baselines-mpc.md` (ignored: minutes of CPU).
//!
//! `cargo test --release -p experiments --test mpc_study -- --ignored --nocapture`
//!
//! Environment: `MPC_SEEDS` (disturbance seeds, default 3), `MPC_CONFIGS` (a `;`-separated
//! list of TOML snippets, each one configuration; default: the budget ladder).

use auv_core::NoDisturbance;
use auv_dynamics::Remus;
use baselines::mpc::{LinearMpc, QpsoMpc, QpsoMpcParams};
use disturbances::{DisturbanceConfig, Preset};
use experiments::{ClosedLoopSettings, DEFAULT_TAU_MAX, Trajectory, run_closed_loop};

fn run(params: &QpsoMpcParams, linear: bool, disturbed: Option<u64>) -> (f64, f64, f64, f64, bool) {
    let nominal = Remus::prestero();
    let traj = Trajectory::by_name("paper").expect("trajectory");
    let s = ClosedLoopSettings::for_trajectory(&traj);
    let mut c: Box<dyn auv_core::Controller> = if linear {
        Box::new(LinearMpc::new(params.clone(), &nominal, s.step, DEFAULT_TAU_MAX).unwrap())
    } else {
        Box::new(QpsoMpc::new(params.clone(), &nominal, s.step, DEFAULT_TAU_MAX, 1).unwrap())
    };
    let r = match disturbed {
        None => run_closed_loop(&nominal, &NoDisturbance, &mut *c, &traj, &s, &mut ()).unwrap(),
        Some(seed) => {
            let real = DisturbanceConfig::from_preset(Preset::Paper, seed)
                .resolve()
                .and_then(|sp| sp.realise(nominal.params(), s.duration))
                .unwrap();
            let plant = Remus::new(real.plant.clone()).unwrap();
            run_closed_loop(&plant, &real.disturbance, &mut *c, &traj, &s, &mut ()).unwrap()
        }
    };
    let m = &r.metrics;
    let pos = m.peak_error.unwrap()[..3]
        .iter()
        .cloned()
        .fold(0.0, f64::max);
    let att = m.peak_error.unwrap()[3..]
        .iter()
        .cloned()
        .fold(0.0, f64::max);
    (r.cost(), pos, att, r.wall_time_s, r.diverged)
}

#[test]
#[ignore]
fn budget_study() {
    let seeds: u64 = std::env::var("MPC_SEEDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    let configs: Vec<String> = match std::env::var("MPC_CONFIGS") {
        Ok(s) => s.split(';').map(|c| c.trim().replace(',', "\n")).collect(),
        Err(_) => [15, 20, 30, 50]
            .iter()
            .map(|n| format!("particles = {n}\niterations = {n}"))
            .collect(),
    };
    println!(
        "{:<60} {:>9} {:>8} {:>8} {:>7} {:>16} {:>8}",
        "config", "J calm", "pos cm", "att deg", "t [s]", "J paper", "t [s]"
    );
    for cfg in &configs {
        let linear = cfg.contains("linear");
        let text: String = cfg
            .lines()
            .filter(|l| !l.contains("linear"))
            .collect::<Vec<_>>()
            .join("\n");
        let p = <QpsoMpcParams as auv_core::ParamToml>::from_toml_str(&text).expect("config");
        let (j0, pos, att, t0, d0) = run(&p, linear, None);
        let mut js = Vec::new();
        let mut tt = 0.0;
        let mut div = 0;
        for seed in 1..=seeds {
            let (j, _, _, t, d) = run(&p, linear, Some(seed));
            js.push(j);
            tt += t / seeds as f64;
            div += d as usize;
        }
        let n = js.len() as f64;
        let mean = js.iter().sum::<f64>() / n.max(1.0);
        let sd = (js.iter().map(|c| (c - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt();
        println!(
            "{:<60} {:>9.3} {:>8.2} {:>8.2} {:>7.2} {:>9.3} ± {:<5.2} {:>8.2}{}",
            cfg.replace('\n', ", "),
            j0,
            pos * 100.0,
            att.to_degrees(),
            t0,
            mean,
            sd,
            tt,
            if d0 || div > 0 { " DIVERGED" } else { "" }
        );
    }
}

/// One run, printed: `MPC_CONFIG` (TOML, `,` for newlines), `MPC_SEED` (0 = calm).
#[test]
#[ignore]
fn one_run() {
    let cfg = std::env::var("MPC_CONFIG")
        .unwrap_or_default()
        .replace(',', "\n");
    let seed: u64 = std::env::var("MPC_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    let p = <QpsoMpcParams as auv_core::ParamToml>::from_toml_str(&cfg).expect("config");
    let nominal = Remus::prestero();
    let traj = Trajectory::by_name("paper").expect("trajectory");
    let s = ClosedLoopSettings::for_trajectory(&traj);
    let mut c = QpsoMpc::new(p, &nominal, s.step, DEFAULT_TAU_MAX, 1).unwrap();
    let mut rec = experiments::TraceRecorder::default();
    let real = DisturbanceConfig::from_preset(Preset::Paper, seed.max(1))
        .resolve()
        .and_then(|sp| sp.realise(nominal.params(), s.duration))
        .unwrap();
    let plant = Remus::new(real.plant.clone()).unwrap();
    let r = if seed == 0 {
        run_closed_loop(&nominal, &NoDisturbance, &mut c, &traj, &s, &mut rec).unwrap()
    } else {
        run_closed_loop(&plant, &real.disturbance, &mut c, &traj, &s, &mut rec).unwrap()
    };
    println!(
        "cost {} diverged {} reason {:?} t_end {}",
        r.cost(),
        r.diverged,
        r.reason,
        r.t_end
    );
    let n = rec.rows.len();
    for row in rec.rows.iter().skip(n.saturating_sub(300)).step_by(10) {
        println!(
            "t {:6.2} eta {:?} nu {:?} tau {:?}",
            row.t,
            row.state
                .eta
                .iter()
                .map(|v| format!("{v:.2}"))
                .collect::<Vec<_>>(),
            row.state
                .nu
                .iter()
                .map(|v| format!("{v:.2}"))
                .collect::<Vec<_>>(),
            row.tau
                .iter()
                .map(|v| format!("{v:.1}"))
                .collect::<Vec<_>>()
        );
    }
    println!("diag {:?}", c.diagnostics());
}
