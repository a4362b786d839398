//! How well a tuning run uses the lanes, and what refilling them could gain
//! (docs/experiments.md, "What bounds the speed-up"). For each algorithm, the ANS tuning run
//! of `auvlab tune` (paper case, `paper` disturbances, warm start, bound-aware, population
//! costs exact) with the lane trace on (`experiments::tune_with_lane_trace`); prints its best
//! cost (`auvlab tune`'s with the same settings), the lanes' occupancy and two
//! schedules of the traced run lengths, in units of one batch step:
//!
//! * *batches*: each round's tasks list-scheduled in task order on `THREADS` threads (a batch
//!   lasts as long as its longest run; a run on its own costs `C1` of a batch step per step);
//! * *refilled*: the round's runs drawn from one queue into `THREADS` × 4 lanes, each lane
//!   taking the next run as soon as its own ends, at no cost for the per-lane time that
//!   refilling needs (a thread lasts as long as its busiest lane).
//!
//! `C1` is one run's time over one batch's: `lanes_min` prints both
//! (`cargo run --release -p auvlab-benches --example lanes_min`; one by one / (4 × lanes)).
//!
//! `cargo run --release -p experiments --example lane_schedule -- [ALGORITHMS] [POP] [ITERS]
//! [CASE_SEEDS] [C1] [THREADS]` (defaults igwo,gwo,pso,random; 25; 370; 0; 0.47; 2).

use disturbances::Preset;
use experiments::{Case, LaneRound, Progress, TuneSettings, tune_with_lane_trace};
use metaheuristics::Evaluation;
use metaheuristics::study::Algorithm;

const LANES: usize = 4;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let algorithms: Vec<Algorithm> = args
        .first()
        .map_or("igwo,gwo,pso,random", String::as_str)
        .split(',')
        .map(|a| Algorithm::parse(a).expect("ALGORITHMS: names of `auvlab tune --algorithm`"))
        .collect();
    let pop: usize = args.get(1).map_or(25, |s| s.parse().expect("POP"));
    let iters: usize = args.get(2).map_or(370, |s| s.parse().expect("ITERS"));
    let seeds: Vec<u64> = args
        .get(3)
        .map_or("0", String::as_str)
        .split(',')
        .map(|s| s.parse().expect("CASE_SEEDS: comma-separated integers"))
        .collect();
    let c1: f64 = args.get(4).map_or(0.47, |s| s.parse().expect("C1"));
    let threads: usize = args.get(5).map_or(2, |s| s.parse().expect("THREADS"));
    let cases: Vec<Case> = seeds
        .iter()
        .map(|&s| Case::standard("paper", Some(Preset::Paper), s).expect("case"))
        .collect();
    println!(
        "| algorithm | cost | batches | runs one by one | occupancy | batches (units) | refilled (units) | gain of refilling (batches / refilled) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for algorithm in algorithms {
        // `auvlab tune`'s settings (its seed, warm start and parallel evaluation).
        let settings = TuneSettings {
            controller: "ans".into(),
            algorithm,
            algorithm_params: None,
            population: pop,
            iterations: iters,
            seed: 0,
            evaluation: Evaluation::Parallel,
            warm_start: true,
            checkpoint_every: 0,
        };
        let (report, trace) =
            tune_with_lane_trace(&cases, &settings, Progress::Records(&mut |_| {}))
                .expect("tuning run");
        let s = schedule(&trace, c1, threads);
        println!(
            "| {} | {} | {} | {} | {:.3} | {:.0} | {:.0} | {:.3} |",
            algorithm.name(),
            report.optimiser.best_cost,
            s.batches,
            s.singles,
            s.occupancy,
            s.batched,
            s.refilled,
            s.batched / s.refilled
        );
    }
}

/// The two schedules of a trace (module docs).
struct Schedule {
    batches: usize,
    singles: usize,
    /// Live lane-steps over the batches' lane-steps.
    occupancy: f64,
    batched: f64,
    refilled: f64,
}

fn schedule(trace: &[LaneRound], c1: f64, threads: usize) -> Schedule {
    let (mut batches, mut singles, mut live, mut lane_steps) = (0, 0, 0usize, 0usize);
    let (mut batched, mut refilled) = (0.0, 0.0);
    for round in trace {
        let mut busy = vec![0.0_f64; threads];
        let mut runs = Vec::new();
        for task in &round.tasks {
            let cost = if task.batched {
                let longest = task.steps.iter().copied().max().unwrap_or(0);
                batches += 1;
                live += task.steps.iter().sum::<usize>();
                lane_steps += LANES * longest;
                longest as f64
            } else {
                singles += task.steps.len();
                c1 * task.steps.iter().sum::<usize>() as f64
            };
            // List scheduling: the next task goes to the thread that frees first.
            let t = argmin(&busy);
            busy[t] += cost;
            runs.extend(task.steps.iter().map(|&s| s as f64));
        }
        batched += busy.iter().copied().fold(0.0, f64::max);
        let mut lanes = vec![0.0_f64; threads * LANES];
        for r in runs {
            let l = argmin(&lanes);
            lanes[l] += r;
        }
        refilled += lanes.iter().copied().fold(0.0, f64::max);
    }
    Schedule {
        batches,
        singles,
        occupancy: live as f64 / lane_steps.max(1) as f64,
        batched,
        refilled,
    }
}

/// The index of the smallest value (the first of equals).
fn argmin(v: &[f64]) -> usize {
    (0..v.len()).fold(0, |b, i| if v[i] < v[b] { i } else { b })
}
