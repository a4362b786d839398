//! A short study of every algorithm on a benchmark function.
//!
//! `cargo run --release -p metaheuristics --example quick -- [function] [dim] [iters] [runs]`

use metaheuristics::benchmarks::Benchmark;
use metaheuristics::study::{Algorithm, StudyConfig, run_study};
use metaheuristics::{Budget, Evaluation};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let function = args.first().map_or("shifted-rastrigin", String::as_str);
    let dim: usize = args.get(1).map_or(Ok(10), |s| s.parse())?;
    let iters: usize = args.get(2).map_or(Ok(100), |s| s.parse())?;
    let runs: usize = args.get(3).map_or(Ok(5), |s| s.parse())?;
    let problem = Benchmark::by_name(function, dim)?;
    let config = StudyConfig {
        pop: 25,
        budget: Budget::Evaluations(25 * (iters as u64 + 1)),
        runs,
        seed: 2026,
        threads: None,
        evaluation: Evaluation::Sequential,
    };
    println!(
        "{function}, D = {dim}, N = 25, {} evaluations, {runs} runs",
        25 * (iters + 1)
    );
    for alg in Algorithm::ALL {
        let rep = run_study(
            &problem,
            function,
            alg.name(),
            alg.configure(None)?,
            &config,
        )?;
        let s = &rep.summary;
        println!(
            "{:>9}: median {:>12.4e}  mean {:>12.4e}  best {:>12.4e}  {:>8.2} ms/run",
            alg.name(),
            s.median,
            s.mean,
            s.best,
            1e3 * s.mean_wall_s
        );
    }
    Ok(())
}
