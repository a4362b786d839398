//! Golden optimiser runs: every algorithm (the CLI's nine and the mealpy variants of GWO, PSO
//! and GOA) × three benchmark functions × two seeds, with small budgets. The exact bits of
//! the best cost, the best position, a hash of the convergence history and the evaluation
//! count are pinned in `tests/golden/optimisers.txt`.
//!
//! Each run is computed twice in this process: with the run-time dispatch as this CPU
//! allows (the AVX2 kernels where the CPU has them) and with the portable code forced
//! ([`metaheuristics::simd::force_portable`]); both must give the file's bits. A change that
//! moves any value fails here; if the move is intended, regenerate the file with
//! `cargo xtask bless` in a commit of its own that gives the before/after figures.

use auvlab_golden::{FNV1A_START, Line, fnv1a};
use metaheuristics::benchmarks::Benchmark;
use metaheuristics::study::{Algorithm, AlgorithmConfig};
use metaheuristics::{Budget, Evaluation, Goa, Gwo, Pso};
use std::path::{Path, PathBuf};

/// Dimension: odd, so GOA's coordinate pairs end in a 1-D block and the benchmark kernels
/// have a partial lane block.
const DIM: usize = 5;
const POPULATION: usize = 12;
const ITERATIONS: usize = 15;
const SEEDS: [u64; 2] = [1, 2];
const FUNCTIONS: [&str; 3] = ["rastrigin", "shifted-ackley", "rotated-rosenbrock"];

/// The configurations: every [`Algorithm`] with its defaults, then the mealpy variants.
fn configurations() -> Vec<(String, AlgorithmConfig)> {
    let mut v: Vec<(String, AlgorithmConfig)> = Algorithm::ALL
        .into_iter()
        .map(|a| (a.name().to_string(), a.configure(None).unwrap()))
        .collect();
    v.push(("gwo-mealpy".into(), AlgorithmConfig::Gwo(Gwo::mealpy())));
    v.push(("pso-mealpy".into(), AlgorithmConfig::Pso(Pso::mealpy())));
    v.push(("goa-mealpy".into(), AlgorithmConfig::Goa(Goa::mealpy())));
    v
}

/// Every run's pinned values as golden-file lines (`key bits decimal`).
fn compute() -> Vec<Line> {
    let mut out = Vec::new();
    for func in FUNCTIONS {
        let problem = Benchmark::by_name(func, DIM).unwrap();
        for (name, cfg) in configurations() {
            for seed in SEEDS {
                let r = cfg
                    .run(
                        &problem,
                        POPULATION,
                        Budget::Iterations(ITERATIONS),
                        seed,
                        Evaluation::Parallel,
                    )
                    .unwrap();
                let key = format!("{name}/{func}/seed{seed}");
                out.push(Line::float(format!("{key}/best_cost"), r.best_cost));
                for (k, x) in r.best_position.iter().enumerate() {
                    out.push(Line::float(format!("{key}/best_position[{k}]"), *x));
                }
                out.push(Line::int(
                    format!("{key}/history_fnv1a_len{}", r.history.len()),
                    fnv1a(FNV1A_START, r.history.iter().copied()),
                ));
                out.push(Line::int(format!("{key}/evaluations"), r.evaluations));
            }
        }
    }
    out
}

#[test]
fn optimiser_runs_match_the_golden_file_on_both_code_paths() {
    let path = golden_dir().join("optimisers.txt");
    let header = format!(
        "Golden optimiser runs (crates/metaheuristics/tests/golden.rs): every algorithm x \
         {FUNCTIONS:?} x seeds {SEEDS:?}, D = {DIM}, population {POPULATION}, {ITERATIONS} \
         iterations. Columns: key, f64 bits (or integer) in hex, readable decimal. Regenerate \
         with `cargo xtask bless` (its own commit, with before/after figures)."
    );
    check_both_paths(&path, &header, compute);
}

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// [`auvlab_golden::check_both_paths`] with the optimisers' portable switch.
fn check_both_paths(path: &Path, header: &str, compute: impl Fn() -> Vec<Line>) {
    if !metaheuristics::simd::cpu_has_avx2() {
        eprintln!("note: this CPU has no AVX2: both passes ran the portable code");
    }
    auvlab_golden::check_both_paths(path, header, compute, metaheuristics::simd::force_portable);
}
