//! Bound-aware evaluation changes nothing but the work: every algorithm (and the variants
//! whose rules use costs differently) gives bit-identical results, records, checkpoints and
//! resumed runs with and without bounds, on an objective that stops at its bound the way
//! the closed loop does (a cost that only grows term by term, replaced by a failure
//! penalty ≥ 1e5 for some candidates).

use metaheuristics::*;
use serde::Serialize;
use std::sync::atomic::{AtomicU64, Ordering};

const PENALTY: f64 = 1e5;

/// Σ_k (1 + k)(x_k − s_k)² + |sin 3x_k|, accumulated term by term; with `penalties`, a
/// candidate with x_0 + x_1 > 2.2 "diverges" and costs 1e5·(1 + |x_2|/2) instead.
struct Partial {
    bounds: Bounds,
    penalties: bool,
    stopped: AtomicU64,
    exact: AtomicU64,
}

impl Partial {
    fn new(penalties: bool) -> Self {
        Self {
            bounds: Bounds::uniform(8, -2.0, 2.0).unwrap(),
            penalties,
            stopped: AtomicU64::new(0),
            exact: AtomicU64::new(0),
        }
    }

    fn term(k: usize, v: f64) -> f64 {
        let s = 0.3 * k as f64 - 1.0;
        (1.0 + k as f64) * (v - s) * (v - s) + (3.0 * v).sin().abs()
    }

    fn penalty(&self, x: &[f64]) -> Option<f64> {
        (self.penalties && x[0] + x[1] > 2.2).then(|| PENALTY * (1.0 + 0.5 * x[2].abs()))
    }
}

impl Problem for Partial {
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }

    fn cost(&self, x: &[f64]) -> f64 {
        let mut p = 0.0;
        for (k, &v) in x.iter().enumerate() {
            p += Self::term(k, v);
        }
        self.penalty(x).unwrap_or(p)
    }

    fn cost_bounded(&self, x: &[f64], bound: f64) -> Evaluated {
        let mut p = 0.0;
        for (k, &v) in x.iter().enumerate() {
            p += Self::term(k, v);
            // The cost is the final sum (≥ p) or the penalty (≥ 1e5).
            let l = p.min(PENALTY);
            if l >= bound {
                self.stopped.fetch_add(1, Ordering::Relaxed);
                return Evaluated::AtLeast(l);
            }
        }
        self.exact.fetch_add(1, Ordering::Relaxed);
        Evaluated::Exact(self.penalty(x).unwrap_or(p))
    }
}

#[derive(Debug, PartialEq)]
struct Outcome {
    history: Vec<u64>,
    best: Vec<u64>,
    best_cost: u64,
    evaluations: u64,
    /// (iteration, evaluations, best, mean, std, min, max) bits of every record.
    records: Vec<[u64; 7]>,
    checkpoints: Vec<String>,
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Population statistics observed or not, checkpoints written or not.
#[derive(Clone, Copy)]
enum Mode {
    Exact,
    Bounded,
    BoundedBestOnly,
}

fn outcome<S>(solver: &S, p: &Partial, mode: Mode, warm: bool, seed: u64) -> Outcome
where
    S: Solver + Clone,
    S::State: Serialize,
{
    let mut records = Vec::new();
    let mut checkpoints = Vec::new();
    let r = {
        let record = |r: &IterationRecord| {
            records.push([
                r.iteration as u64,
                r.evaluations,
                r.best_cost.to_bits(),
                r.mean.to_bits(),
                r.std.to_bits(),
                r.min.to_bits(),
                r.max.to_bits(),
            ]);
            Control::Continue
        };
        let mut ex = Executor::new(p, solver.clone(), 9)
            .budget(Budget::Iterations(12))
            .seed(seed)
            .evaluation(Evaluation::Sequential);
        if warm {
            ex = ex.initial_positions(vec![vec![0.5; 8]]);
        }
        match mode {
            Mode::Exact | Mode::Bounded => {
                ex = ex
                    .bound_aware(matches!(mode, Mode::Bounded))
                    .observer(record)
                    .checkpoint_every(4, |c: &Checkpoint<S::State>| {
                        checkpoints.push(serde_json::to_string(c).unwrap())
                    });
            }
            Mode::BoundedBestOnly => ex = ex.observer(BestSoFar(record)),
        }
        ex.run().unwrap()
    };
    if matches!(mode, Mode::BoundedBestOnly) {
        // Only these fields are promised to a best-so-far observer.
        for r in &mut records {
            r[3..].fill(0);
        }
    }
    Outcome {
        history: bits(&r.history),
        best: bits(&r.best_position),
        best_cost: r.best_cost.to_bits(),
        evaluations: r.evaluations,
        records,
        checkpoints,
    }
}

/// Compares the three modes and a resume from a bounded checkpoint; returns the number of
/// evaluations stopped at their bound in the two bounded modes.
fn check<S>(name: &str, solver: S) -> (u64, u64)
where
    S: Solver + Clone,
    S::State: Serialize + serde::de::DeserializeOwned,
{
    let mut stopped = (0, 0);
    for (seed, warm, penalties) in [
        (1, false, true),
        (2, true, true),
        (3, false, true),
        (4, false, false),
        (5, true, false),
    ] {
        let p = Partial::new(penalties);
        let exact = outcome(&solver, &p, Mode::Exact, warm, seed);
        assert_eq!(p.stopped.load(Ordering::Relaxed), 0, "{name}");
        let p = Partial::new(penalties);
        let bounded = outcome(&solver, &p, Mode::Bounded, warm, seed);
        stopped.0 += p.stopped.load(Ordering::Relaxed);
        assert_eq!(bounded, exact, "{name}, seed {seed}: bounded vs exact");
        let p = Partial::new(penalties);
        let best_only = outcome(&solver, &p, Mode::BoundedBestOnly, warm, seed);
        stopped.1 += p.stopped.load(Ordering::Relaxed);
        let mut want = exact;
        for r in &mut want.records {
            r[3..].fill(0);
        }
        want.checkpoints.clear();
        assert_eq!(best_only, want, "{name}, seed {seed}: best-only vs exact");
        // A run resumed from a checkpoint of a bounded run ends as the uninterrupted one.
        let cp: Checkpoint<S::State> = serde_json::from_str(&bounded.checkpoints[1]).unwrap();
        let p = Partial::new(penalties);
        let resumed = Executor::new(&p, solver.clone(), 9)
            .evaluation(Evaluation::Sequential)
            .resume_from(cp)
            .run()
            .unwrap();
        assert_eq!(bits(&resumed.history), bounded.history, "{name}: resumed");
        assert_eq!(
            bits(&resumed.best_position),
            bounded.best,
            "{name}: resumed"
        );
    }
    stopped
}

#[test]
fn every_algorithm_decides_the_same_with_bounds() {
    let hot = HgwoSa {
        t0: Some(50.0),
        ..HgwoSa::default()
    };
    let cold = HgwoSa {
        t0: Some(1e-3),
        cooling: 0.5,
        leaders: LeaderMode::Archive,
        ..HgwoSa::default()
    };
    let greedy_gwo = Gwo {
        greedy: true,
        ..Gwo::default()
    };
    let archive_gwo = Gwo {
        leaders: LeaderMode::Archive,
        ..Gwo::default()
    };
    let top3_gwo = Gwo {
        leaders: LeaderMode::CurrentTop3,
        ..Gwo::default()
    };
    let greedy_pso = Pso {
        greedy: true,
        ..Pso::default()
    };
    // (name, stopped with exact population costs, stopped with a best-only observer),
    // and whether bounds can apply in each mode.
    let results = [
        ("igwo", check("igwo", HgwoSa::default()), true, true),
        ("igwo hot", check("igwo hot", hot), true, true),
        (
            "igwo cold archive",
            check("igwo cold archive", cold),
            true,
            true,
        ),
        (
            "igwo-dlh",
            check("igwo-dlh", IgwoDlh::default()),
            true,
            true,
        ),
        ("gwo", check("gwo", Gwo::default()), false, true),
        ("gwo greedy", check("gwo greedy", greedy_gwo), true, true),
        (
            "gwo archive",
            check("gwo archive", archive_gwo),
            false,
            true,
        ),
        ("gwo top3", check("gwo top3", top3_gwo), false, false),
        ("gwo mealpy", check("gwo mealpy", Gwo::mealpy()), true, true),
        ("pso", check("pso", Pso::default()), false, true),
        ("pso greedy", check("pso greedy", greedy_pso), true, true),
        ("pso mealpy", check("pso mealpy", Pso::mealpy()), true, true),
        ("qpso", check("qpso", Qpso::default()), false, true),
        ("random", check("random", RandomSearch), false, true),
        ("sma", check("sma", Sma::default()), false, false),
        ("ga", check("ga", Ga::default()), false, false),
        ("goa", check("goa", Goa::default()), false, false),
    ];
    for (name, (with_stats, best_only), _, _) in results {
        eprintln!("{name}: {with_stats} / {best_only} evaluations stopped");
    }
    for (name, (with_stats, best_only), a, b) in results {
        assert_eq!(
            with_stats > 0,
            a,
            "{name}: {with_stats} stopped with exact populations"
        );
        assert_eq!(
            best_only > 0,
            b,
            "{name}: {best_only} stopped with a best-only observer"
        );
    }
}

#[test]
fn an_exact_problem_is_unaffected() {
    // The default `cost_bounded` evaluates exactly: a benchmark gives the same run either way.
    let f = benchmarks::Benchmark::by_name("rastrigin", 6).unwrap();
    for on in [false, true] {
        let r = Executor::new(&f, HgwoSa::default(), 10)
            .budget(Budget::Iterations(20))
            .seed(4)
            .bound_aware(on)
            .run()
            .unwrap();
        let q = Executor::new(&f, HgwoSa::default(), 10)
            .budget(Budget::Iterations(20))
            .seed(4)
            .run()
            .unwrap();
        assert_eq!(bits(&r.history), bits(&q.history));
    }
}
