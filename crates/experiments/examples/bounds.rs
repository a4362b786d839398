//! Steps saved by bound-aware evaluation over whole tuning runs (docs/experiments.md,
//! "Bound-aware evaluation"): for each algorithm, the ANS tuning run of `auvlab tune` (paper
//! case, `paper` disturbances, one case seed) evaluated exactly, bound-aware with the
//! population's costs exact (what `tune` does) and bound-aware with a best-so-far observer;
//! checks that the three give the same result bit for bit and prints the integration steps
//! each simulated.
//!
//! `cargo run --release -p experiments --example bounds -- [POP] [ITERS] [SEED] [ALGORITHMS]`
//! (defaults 25, 370, 0, every algorithm).

use disturbances::Preset;
use experiments::{Case, Progress, TuneSettings, tune_with};
use metaheuristics::Evaluation;
use metaheuristics::study::Algorithm;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let pop: usize = args.first().map_or(25, |s| s.parse().unwrap());
    let iters: usize = args.get(1).map_or(370, |s| s.parse().unwrap());
    let seed: u64 = args.get(2).map_or(0, |s| s.parse().unwrap());
    let algorithms: Vec<Algorithm> = match args.get(3) {
        Some(list) => list
            .split(',')
            .map(|a| Algorithm::parse(a).unwrap())
            .collect(),
        None => Algorithm::ALL.to_vec(),
    };
    let case = Case::standard("paper", Some(Preset::Paper), seed).unwrap();
    let cases = std::slice::from_ref(&case);
    println!(
        "| algorithm | start | steps exact | steps bounded (tune) | saved | steps bounded (best-so-far) | saved | runs stopped (tune / best-so-far) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for algorithm in algorithms {
        for warm_start in [false, true] {
            let s = TuneSettings {
                controller: "ans".into(),
                algorithm,
                algorithm_params: None,
                population: pop,
                iterations: iters,
                seed,
                evaluation: Evaluation::Parallel,
                warm_start,
                checkpoint_every: 0,
            };
            let run = |progress: Progress<'_>, bound_aware| {
                tune_with(cases, &s, progress, None, None, bound_aware).unwrap()
            };
            let (mut a, mut b, mut c) = (|_: &_| {}, |_: &_| {}, |_: &_| {});
            let exact = run(Progress::Records(&mut a), false);
            let bounded = run(Progress::Records(&mut b), true);
            let best_only = run(Progress::BestSoFar(&mut c), true);
            for r in [&bounded, &best_only] {
                assert_eq!(r.optimiser.history, exact.optimiser.history);
                assert_eq!(r.optimiser.best_position, exact.optimiser.best_position);
                assert_eq!(r.cost.to_bits(), exact.cost.to_bits());
            }
            let saved = |n: u64| 100.0 * (1.0 - n as f64 / exact.simulated.steps as f64);
            println!(
                "| {} | {} | {} | {} | {:.1} % | {} | {:.1} % | {} / {} |",
                algorithm.name(),
                if warm_start { "warm" } else { "random" },
                exact.simulated.steps,
                bounded.simulated.steps,
                saved(bounded.simulated.steps),
                best_only.simulated.steps,
                saved(best_only.simulated.steps),
                bounded.simulated.stopped,
                best_only.simulated.stopped,
            );
        }
    }
}
