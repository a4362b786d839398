//! Ablation of the ANS controller on the paper's case under the `paper` disturbances:
//! what the RBF estimator, its inputs and the super-twisting term each contribute.
//!
//! `cargo run --release -p experiments --example ablation [seeds]`
//!
//! Prints, per variant, the mean and standard deviation over seeds 1..=N of the cost of
//! paper eq. (58), the peak position and attitude errors after 5 s, and the chattering.

use auv_dynamics::Remus;
use disturbances::{DisturbanceConfig, Preset};
use experiments::{ClosedLoopSettings, DEFAULT_TAU_MAX, Trajectory, run_closed_loop};
use smc_controller::{AnsController, AnsParams, AnsSettings, RbfInputs, RobustTerm};

fn main() {
    let seeds: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(8);
    let nominal = Remus::prestero();
    let traj = Trajectory::by_name("paper").expect("known trajectory");
    let s = ClosedLoopSettings::for_trajectory(&traj);
    let base = AnsSettings::new(s.step, DEFAULT_TAU_MAX);
    let variants: Vec<(&str, AnsSettings)> = vec![
        ("ANS (body-state RBF + super-twisting)", base.clone()),
        ("RBF off (super-twisting only)", {
            let mut s = base.clone();
            s.rbf = false;
            s
        }),
        (
            "RBF on (s_j, rate_j) inputs",
            base.clone().with_rbf_inputs(RbfInputs::SlidingRate),
        ),
        (
            "RBF on (e_j, edot_j) inputs",
            base.clone().with_rbf_inputs(RbfInputs::Errors),
        ),
        ("boundary-layer SMC instead of super-twisting", {
            let mut s = base.clone();
            s.robust = RobustTerm::BoundaryLayer { thickness: 0.1 };
            s
        }),
        ("nominal-model feedforward (not the paper)", {
            let mut s = base.clone();
            s.nominal_feedforward = true;
            s
        }),
    ];
    println!(
        "paper case, `paper` disturbances, seeds 1..={seeds}, default parameters, tau_max {:?}",
        DEFAULT_TAU_MAX.as_slice()
    );
    println!(
        "{:<46} {:>16} {:>14} {:>14} {:>12} {:>9}",
        "variant", "cost J", "peak pos [cm]", "peak att [deg]", "chattering", "diverged"
    );
    for (name, settings) in &variants {
        let mut costs = Vec::new();
        let (mut pos, mut att, mut chat, mut div) = (0.0f64, 0.0f64, 0.0, 0);
        for seed in 1..=seeds {
            let real = DisturbanceConfig::from_preset(Preset::Paper, seed)
                .resolve()
                .and_then(|sp| sp.realise(nominal.params(), s.duration))
                .expect("preset realises");
            let plant = Remus::new(real.plant.clone()).expect("perturbed plant is valid");
            let mut c = AnsController::new(AnsParams::default(), settings.clone(), &nominal)
                .expect("valid settings");
            let r = run_closed_loop(&plant, &real.disturbance, &mut c, &traj, &s, &mut ())
                .expect("valid loop");
            costs.push(r.cost());
            div += r.diverged as usize;
            let m = &r.metrics;
            pos = pos.max(
                m.peak_error.unwrap()[..3]
                    .iter()
                    .cloned()
                    .fold(0.0, f64::max),
            );
            att = att.max(
                m.peak_error.unwrap()[3..]
                    .iter()
                    .cloned()
                    .fold(0.0, f64::max),
            );
            chat += m.chattering / seeds as f64;
        }
        let n = costs.len() as f64;
        let mean = costs.iter().sum::<f64>() / n;
        let sd =
            (costs.iter().map(|c| (c - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt();
        println!(
            "{name:<46} {:>9.3} ± {:<5.3} {:>14.2} {:>14.2} {:>12.3e} {:>9}",
            mean,
            sd,
            pos * 100.0,
            att.to_degrees(),
            chat,
            div
        );
    }
}
