//! The QPSO-MPC budget study of `docs/baselines.md#4-figures` (minutes of CPU), and one run
//! printed in detail.
//!
//! ```text
//! cargo run --release -p experiments --example mpc_study -- budget [seeds] [configs]
//! cargo run --release -p experiments --example mpc_study -- run [config] [seed]
//! ```
//!
//! `budget`: per configuration, the undisturbed run (cost of eq. (58), peak position and
//! attitude errors after 5 s, wall time) and the mean ± standard deviation of the cost over
//! seeds 1..=`seeds` (default 3) of the `paper` preset. `configs` is a `;`-separated list of
//! TOML snippets (`,` for newlines), each one configuration (a snippet containing `linear`
//! runs the clarabel linear MPC); default: the ladder of 15, 20, 30 and 50 particles and
//! iterations. `run`: one QPSO-MPC run with `config` (TOML, `,` for newlines; default the
//! defaults) under seed `seed` of the `paper` preset (0, the default: no disturbance), its
//! last 3 s every 0.1 s, and the controller's diagnostics.

use auv_core::NoDisturbance;
use auv_dynamics::Remus;
use auv_sim::testing::peak_errors;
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
    let (pos, att) = peak_errors(&r).unwrap_or((f64::NAN, f64::NAN));
    (r.cost(), pos, att, r.wall_time_s, r.diverged)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize| args.get(i).map(String::as_str);
    match arg(0) {
        Some("budget") => budget_study(arg(1).and_then(|s| s.parse().ok()).unwrap_or(3), arg(2)),
        Some("run") => one_run(
            arg(1).unwrap_or_default(),
            arg(2).and_then(|s| s.parse().ok()).unwrap_or(0),
        ),
        _ => {
            eprintln!("usage: mpc_study budget [seeds] [configs] | mpc_study run [config] [seed]");
            std::process::exit(2);
        }
    }
}

fn budget_study(seeds: u64, configs: Option<&str>) {
    let configs: Vec<String> = match configs {
        Some(s) => s.split(';').map(|c| c.trim().replace(',', "\n")).collect(),
        None => [15, 20, 30, 50]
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

/// One run, printed: `config` (TOML, `,` for newlines), `seed` (0 = calm).
fn one_run(config: &str, seed: u64) {
    let cfg = config.replace(',', "\n");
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
