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

use metaheuristics::benchmarks::Benchmark;
use metaheuristics::study::{Algorithm, AlgorithmConfig};
use metaheuristics::{Budget, Evaluation, Goa, Gwo, Pso};
use std::fmt::Write as _;
use std::path::PathBuf;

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

/// FNV-1a (64-bit) over the bits of `values`, in order.
fn fnv1a(values: &[f64]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for v in values {
        for b in v.to_bits().to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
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
                    fnv1a(&r.history),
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

// ---- golden-file support (the same format in crates/experiments/tests/golden.rs) ----

/// One pinned value: a key, its exact bits in hex and a readable decimal.
struct Line {
    key: String,
    bits: u64,
    shown: String,
}

impl Line {
    fn float(key: String, v: f64) -> Self {
        Self {
            key,
            bits: v.to_bits(),
            shown: format!("{v:?}"),
        }
    }

    fn int(key: String, v: u64) -> Self {
        Self {
            key,
            bits: v,
            shown: v.to_string(),
        }
    }
}

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

fn render(header: &str, lines: &[Line]) -> String {
    let mut s = String::new();
    // The header's words wrapped at 90 columns.
    let mut line = String::from("#");
    for w in header.split_whitespace() {
        if line.len() + 1 + w.len() > 90 {
            let _ = writeln!(s, "{line}");
            line = String::from("#");
        }
        line.push(' ');
        line.push_str(w);
    }
    let _ = writeln!(s, "{line}");
    for l in lines {
        let _ = writeln!(s, "{} {:016x} {}", l.key, l.bits, l.shown);
    }
    s
}

/// `(key, bits, decimal)` of every non-comment line.
fn parse(text: &str) -> Vec<(String, u64, String)> {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let mut it = l.splitn(3, ' ');
            let key = it.next().unwrap_or_default().to_string();
            let bits = u64::from_str_radix(it.next().unwrap_or_default(), 16)
                .unwrap_or_else(|e| panic!("golden line {l:?}: {e}"));
            (key, bits, it.next().unwrap_or_default().to_string())
        })
        .collect()
}

/// The differences between the golden file and `now`, one line each (empty: identical).
fn differences(golden: &str, now: &[Line]) -> Vec<String> {
    let old = parse(golden);
    let mut d = Vec::new();
    if old.len() != now.len() {
        d.push(format!(
            "the file has {} values, this run {}",
            old.len(),
            now.len()
        ));
    }
    for ((key, bits, shown), l) in old.iter().zip(now) {
        if *key != l.key {
            d.push(format!("key {key:?} in the file, {:?} now", l.key));
        } else if *bits != l.bits {
            d.push(format!(
                "{key}: golden {shown} ({bits:016x}), now {} ({:016x})",
                l.shown, l.bits
            ));
        }
    }
    d
}

/// Restores the dispatch when dropped (also when a comparison panics).
struct PortableGuard;

impl Drop for PortableGuard {
    fn drop(&mut self) {
        metaheuristics::simd::force_portable(false);
    }
}

/// Compares `compute()` with the golden file at `path` on the dispatched code path and on
/// the forced portable one; with `AUVLAB_BLESS=1` rewrites the file instead (and still
/// requires the two paths to agree).
fn check_both_paths(path: &std::path::Path, header: &str, compute: impl Fn() -> Vec<Line>) {
    let dispatched = compute();
    let portable = {
        let _guard = PortableGuard;
        metaheuristics::simd::force_portable(true);
        compute()
    };
    if !metaheuristics::simd::cpu_has_avx2() {
        eprintln!("note: this CPU has no AVX2: both passes ran the portable code");
    }
    let bless = std::env::var_os("AUVLAB_BLESS").is_some_and(|v| v == "1");
    if bless {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, render(header, &dispatched)).unwrap();
        eprintln!("blessed {}", path.display());
    }
    let golden = std::fs::read_to_string(path).unwrap_or_else(|e| {
        panic!(
            "cannot read {}: {e}; generate it with `cargo xtask bless`",
            path.display()
        )
    });
    for (label, lines) in [
        ("dispatched (AVX2 where available)", &dispatched),
        ("portable", &portable),
    ] {
        let d = differences(&golden, lines);
        assert!(
            d.is_empty(),
            "{} values of {} moved on the {label} code path:\n  {}\nIf the change is intended, \
             regenerate the golden files with `cargo xtask bless` in a commit of its own that \
             gives the before/after figures.",
            d.len(),
            path.display(),
            d.iter().take(30).cloned().collect::<Vec<_>>().join("\n  ")
        );
    }
}
