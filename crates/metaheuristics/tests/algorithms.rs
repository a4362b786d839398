//! Behavioural tests of every algorithm: convergence, baselines, bounds, determinism,
//! budgets, schedules, warm start, checkpoints and bad input.

use metaheuristics::benchmarks::{Benchmark, Function, Transform};
use metaheuristics::study::{Algorithm, AlgorithmConfig, StudyConfig, run_study};
use metaheuristics::*;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// The eight optimisers (random search excluded).
fn optimisers() -> Vec<(Algorithm, AlgorithmConfig)> {
    Algorithm::ALL
        .into_iter()
        .filter(|a| *a != Algorithm::Random)
        .map(|a| (a, a.configure(None).unwrap()))
        .collect()
}

fn run(cfg: &AlgorithmConfig, p: &dyn Problem, pop: usize, budget: Budget, seed: u64) -> OptResult {
    cfg.run(p, pop, budget, seed, Evaluation::Sequential)
        .unwrap()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

#[test]
fn every_algorithm_reaches_the_sphere_optimum() {
    let f = Benchmark::new(Function::Sphere, Transform::Plain, 5).unwrap();
    // Tolerance relative to the cost scale of the box (D·b²): 1e-6 of it is ~5e-2 … we
    // ask for an absolute 1e-6, i.e. |x| ≲ 1e-3 in a box of half-width 100.
    for (alg, cfg) in optimisers() {
        let r = run(&cfg, &f, 20, Budget::Evaluations(20_000), 11);
        assert!(
            r.best_cost <= 1e-6,
            "{}: best {} after {} evaluations",
            alg.name(),
            r.best_cost,
            r.evaluations
        );
        let x_err = r.best_position.iter().map(|v| v.abs()).fold(0.0, f64::max);
        assert!(x_err < 1e-3, "{}: position error {x_err}", alg.name());
    }
}

#[test]
fn every_algorithm_beats_random_search_on_every_function() {
    let rs = Algorithm::Random.configure(None).unwrap();
    // 300 iterations: with only 100, canonical GOA (no random numbers after
    // initialisation) loses to random search on shifted Schwefel 2.22 (see the docs).
    let budget = Budget::Evaluations(20 * 301);
    for transform in [Transform::Plain, Transform::Shifted, Transform::Rotated] {
        for func in Function::ALL {
            let p = Benchmark::new(func, transform, 10).unwrap();
            let seeds = [1u64, 2, 3, 4, 5];
            let random = median(
                seeds
                    .iter()
                    .map(|&s| run(&rs, &p, 20, budget, s).best_cost)
                    .collect(),
            );
            for (alg, cfg) in optimisers() {
                let m = median(
                    seeds
                        .iter()
                        .map(|&s| run(&cfg, &p, 20, budget, s).best_cost)
                        .collect(),
                );
                assert!(
                    m < random,
                    "{} on {}: median {m} not below random search {random}",
                    alg.name(),
                    p.name()
                );
            }
        }
    }
}

/// Wraps a problem and records whether any evaluated point left the box.
struct Watch<'a> {
    inner: &'a dyn Problem,
    outside: AtomicBool,
    count: AtomicU64,
}

impl Problem for Watch<'_> {
    fn bounds(&self) -> &Bounds {
        self.inner.bounds()
    }
    fn cost(&self, x: &[f64]) -> f64 {
        self.count.fetch_add(1, Ordering::Relaxed);
        if !self.inner.bounds().contains(x) {
            self.outside.store(true, Ordering::Relaxed);
        }
        self.inner.cost(x)
    }
}

#[test]
fn bounds_are_never_left_and_evaluations_are_counted_exactly() {
    // A linear objective pushes every algorithm against the lower bounds, and an
    // asymmetric box catches sign errors in the repair rules.
    let bounds = Bounds::new(vec![-1.0, 0.5, 10.0, -300.0], vec![2.0, 0.75, 11.0, -299.0]).unwrap();
    let lin = FnProblem::new(bounds, |x: &[f64]| x.iter().sum());
    for (alg, cfg) in optimisers() {
        let w = Watch {
            inner: &lin,
            outside: AtomicBool::new(false),
            count: AtomicU64::new(0),
        };
        let r = run(&cfg, &w, 12, Budget::Iterations(60), 5);
        assert!(
            !w.outside.load(Ordering::Relaxed),
            "{} left the box",
            alg.name()
        );
        assert!(lin.bounds().contains(&r.best_position));
        assert_eq!(
            r.evaluations,
            w.count.load(Ordering::Relaxed),
            "{}",
            alg.name()
        );
        let per = match alg {
            Algorithm::IgwoDlh => 24,
            Algorithm::Ga => 12 - Ga::default().elite_count(12),
            _ => 12,
        };
        assert_eq!(r.evaluations, 12 + 60 * per as u64, "{}", alg.name());
        assert_eq!(r.history.len(), 61);
        assert!(
            r.history.windows(2).all(|h| h[1] <= h[0]),
            "{}: best-so-far increased",
            alg.name()
        );
        assert_eq!(*r.history.last().unwrap(), r.best_cost);
    }
}

#[test]
fn evaluation_budget_is_respected() {
    let p = Benchmark::by_name("shifted-ackley", 6).unwrap();
    for (alg, cfg) in optimisers() {
        let r = run(&cfg, &p, 10, Budget::Evaluations(1_003), 1);
        assert!(r.evaluations <= 1_003, "{}", alg.name());
        let per = match alg {
            Algorithm::IgwoDlh => 20,
            Algorithm::Ga => 10 - Ga::default().elite_count(10),
            _ => 10,
        } as u64;
        assert!(r.evaluations + per > 1_003, "{} stopped early", alg.name());
    }
}

#[test]
fn seeds_reproduce_bit_for_bit_at_one_and_two_threads() {
    let p = Benchmark::by_name("rotated-rastrigin", 8).unwrap();
    for (alg, cfg) in optimisers() {
        let go = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| {
                    cfg.run(&p, 16, Budget::Iterations(40), 99, Evaluation::Parallel)
                        .unwrap()
                })
        };
        let (a, b) = (go(1), go(2));
        let seq = run(&cfg, &p, 16, Budget::Iterations(40), 99);
        let bits = |r: &OptResult| -> Vec<u64> {
            r.best_position
                .iter()
                .chain(&r.history)
                .map(|v| v.to_bits())
                .collect()
        };
        assert_eq!(bits(&a), bits(&b), "{}: 1 vs 2 threads", alg.name());
        assert_eq!(
            bits(&a),
            bits(&seq),
            "{}: parallel vs sequential",
            alg.name()
        );
        let other = run(&cfg, &p, 16, Budget::Iterations(40), 100);
        assert_ne!(
            bits(&a),
            bits(&other),
            "{}: the seed has no effect",
            alg.name()
        );
    }
}

#[test]
fn studies_do_not_depend_on_the_thread_count() {
    let p = Benchmark::by_name("shifted-griewank", 4).unwrap();
    let cfg = Algorithm::Sma.configure(None).unwrap();
    let mk = |threads| StudyConfig {
        pop: 10,
        budget: Budget::Iterations(20),
        runs: 5,
        seed: 3,
        threads: Some(threads),
        evaluation: Evaluation::Sequential,
    };
    let a = run_study(&p, p.name(), "sma", cfg.clone(), &mk(1)).unwrap();
    let b = run_study(&p, p.name(), "sma", cfg, &mk(2)).unwrap();
    for (x, y) in a.runs.iter().zip(&b.runs) {
        assert_eq!(x.seed, y.seed);
        assert_eq!(x.best_cost.to_bits(), y.best_cost.to_bits());
        assert_eq!(x.history, y.history);
    }
    assert_eq!(a.summary.median, b.summary.median);
    let seeds: std::collections::HashSet<u64> = a.runs.iter().map(|r| r.seed).collect();
    assert_eq!(seeds.len(), 5, "run seeds must differ");
}

#[test]
fn checkpoint_resume_is_bit_identical() {
    let p = Benchmark::by_name("shifted-rosenbrock", 5).unwrap();
    let full = Executor::new(&p, Qpso::default(), 10)
        .budget(Budget::Iterations(30))
        .seed(4)
        .run()
        .unwrap();
    let mut saved = Vec::new();
    let _ = Executor::new(&p, Qpso::default(), 10)
        .budget(Budget::Iterations(30))
        .seed(4)
        .checkpoint_every(10, |c: &Checkpoint<QpsoState>| saved.push(c.clone()))
        .run()
        .unwrap();
    assert_eq!(saved.len(), 3);
    // Through JSON and back, as a checkpoint file would be.
    let json = serde_json::to_string(&saved[0]).unwrap();
    let cp: Checkpoint<QpsoState> = serde_json::from_str(&json).unwrap();
    assert_eq!(cp.iteration, 10);
    let resumed = Executor::new(&p, Qpso::default(), 10)
        .budget(Budget::Iterations(30))
        .resume_from(cp)
        .run()
        .unwrap();
    assert_eq!(resumed.best_cost.to_bits(), full.best_cost.to_bits());
    assert_eq!(resumed.history, full.history);
    assert_eq!(resumed.evaluations, full.evaluations);
}

#[test]
fn observers_see_every_iteration_and_can_stop() {
    let p = Benchmark::by_name("sphere", 3).unwrap();
    let mut hist = HistoryObserver::default();
    let r = Executor::new(&p, Pso::default(), 8)
        .budget(Budget::Iterations(25))
        .observer(&mut hist)
        .run()
        .unwrap();
    assert_eq!(hist.records.len(), 26);
    for (rec, h) in hist.records.iter().zip(&r.history) {
        assert_eq!(rec.best_cost, *h);
        assert!(rec.min >= rec.best_cost && rec.max >= rec.mean && rec.mean >= rec.min);
    }
    let r = Executor::new(&p, Pso::default(), 8)
        .budget(Budget::Iterations(25))
        .observer(|rec: &IterationRecord| {
            if rec.iteration >= 5 {
                Control::Stop
            } else {
                Control::Continue
            }
        })
        .run()
        .unwrap();
    assert_eq!((r.iterations, r.termination), (5, Termination::Observer));
    let r = Executor::new(&p, Gwo::default(), 8)
        .budget(Budget::Iterations(1000))
        .target_cost(1e-3)
        .run()
        .unwrap();
    assert_eq!(r.termination, Termination::TargetReached);
    assert!(r.best_cost <= 1e-3 && r.iterations < 1000);
}

#[test]
fn warm_start_places_the_given_positions_first() {
    let p = Benchmark::by_name("shifted-sphere", 4).unwrap();
    let opt = p.optimum_position();
    let r = Executor::new(&p, Qpso::default(), 6)
        .budget(Budget::Iterations(3))
        .evaluation(Evaluation::Sequential)
        .initial_positions(vec![opt.clone()])
        .run()
        .unwrap();
    assert!(
        r.history[0] <= 1e-20,
        "warm start not evaluated: {}",
        r.history[0]
    );
    assert_eq!(r.best_position, opt);
    // Errors: too many rows, wrong dimension, outside the box.
    let bad = |rows: Vec<Vec<f64>>| {
        Executor::new(&p, Qpso::default(), 2)
            .budget(Budget::Iterations(1))
            .initial_positions(rows)
            .run()
            .unwrap_err()
    };
    assert!(matches!(
        bad(vec![opt.clone(); 3]),
        Error::InitialPopulation(_)
    ));
    assert!(matches!(
        bad(vec![vec![0.0; 3]]),
        Error::InitialPopulation(_)
    ));
    assert!(matches!(
        bad(vec![vec![1e9; 4]]),
        Error::InitialPopulation(_)
    ));
    assert!(matches!(
        bad(vec![vec![f64::NAN; 4]]),
        Error::InitialPopulation(_)
    ));
}

#[test]
fn goa_with_coincident_agents_lands_on_the_target() {
    let p = Benchmark::by_name("sphere", 4).unwrap();
    let x = vec![3.0, -2.0, 1.0, 0.5];
    let mut ex = Executor::new(&p, Goa::default(), 5)
        .budget(Budget::Iterations(10))
        .initial_positions(vec![x.clone(); 5]);
    let mut run = ex.start().unwrap();
    assert!(run.step());
    for i in 0..5 {
        assert_eq!(
            run.state().pop.row(i),
            &x[..],
            "agent {i} moved off the target"
        );
    }
}

#[test]
fn bad_input_gives_clear_errors() {
    let p = Benchmark::by_name("sphere", 3).unwrap();
    let e = Executor::new(&p, Gwo::default(), 2).run().unwrap_err();
    assert_eq!(
        e,
        Error::PopulationTooSmall {
            algorithm: "gwo",
            min: 3,
            got: 2
        }
    );
    assert!(e.to_string().contains("at least 3"));
    let e = Executor::new(&p, Sma::default(), 5)
        .budget(Budget::Iterations(0))
        .run()
        .unwrap_err();
    assert!(matches!(e, Error::Budget(_)), "{e}");
    let e = Executor::new(&p, IgwoDlh::default(), 5)
        .budget(Budget::Evaluations(14))
        .run()
        .unwrap_err();
    assert!(matches!(e, Error::Budget(_)), "{e}");
    assert!(matches!(
        Bounds::new(vec![0.0, 2.0], vec![1.0, 1.0]),
        Err(Error::InvertedBound { index: 1, .. })
    ));
    assert!(matches!(
        Bounds::new(vec![0.0, f64::NEG_INFINITY], vec![1.0, 1.0]),
        Err(Error::NonFiniteBound { index: 1, .. })
    ));
    assert!(matches!(
        Bounds::new(vec![f64::NAN], vec![1.0]),
        Err(Error::NonFiniteBound { index: 0, .. })
    ));
    assert!(matches!(
        Bounds::new(vec![], vec![]),
        Err(Error::EmptyBounds)
    ));
    assert!(matches!(
        Bounds::new(vec![0.0], vec![1.0, 2.0]),
        Err(Error::BoundsLengthMismatch { .. })
    ));
    let e = Executor::new(
        &p,
        Sma {
            z: 1.5,
            ..Sma::default()
        },
        5,
    )
    .run()
    .unwrap_err();
    assert!(e.to_string().contains("Sma.z"), "{e}");
    let e = Executor::new(
        &p,
        Qpso {
            beta_start: 2.0,
            ..Qpso::default()
        },
        5,
    )
    .run()
    .unwrap_err();
    assert!(e.to_string().contains("Qpso.beta_start"), "{e}");
    assert!(matches!(
        Algorithm::parse("pso2"),
        Err(Error::UnknownName { .. })
    ));
    assert!(
        Algorithm::parse("pso2")
            .unwrap_err()
            .to_string()
            .contains("igwo-dlh")
    );
    assert!(
        Benchmark::by_name("nope", 3)
            .unwrap_err()
            .to_string()
            .contains("shifted-rastrigin")
    );
    // A misspelt field names the algorithm and keeps the deserialiser's error, typed.
    let e = Algorithm::Gwo
        .configure(Some(&serde_json::json!({"greedyy": true})))
        .unwrap_err();
    let metaheuristics::Error::AlgorithmParams { algorithm, cause } = &e else {
        panic!("{e:?}")
    };
    assert_eq!(*algorithm, "gwo");
    assert!(cause.get().is::<serde_json::Error>(), "{cause:?}");
    assert!(e.to_string().contains("greedyy"), "{e}");
    assert!(
        std::error::Error::source(&e).is_none(),
        "shown once, not also as the source"
    );
    let cfg = StudyConfig {
        pop: 5,
        budget: Budget::Iterations(3),
        runs: 0,
        seed: 0,
        threads: None,
        evaluation: Evaluation::Sequential,
    };
    assert!(
        run_study(
            &p,
            "sphere",
            "gwo",
            Algorithm::Gwo.configure(None).unwrap(),
            &cfg
        )
        .is_err()
    );
}

#[test]
fn nan_costs_count_as_infinity_without_panic() {
    let b = Bounds::uniform(3, -1.0, 1.0).unwrap();
    let always_nan = FnProblem::new(b.clone(), |_x: &[f64]| f64::NAN);
    // NaN on half of the box: the optimum of the other half must still be found.
    let half = FnProblem::new(b, |x: &[f64]| {
        if x[0] < 0.0 {
            f64::NAN
        } else {
            x.iter().map(|v| v * v).sum()
        }
    });
    for (alg, cfg) in optimisers() {
        let r = run(&cfg, &always_nan, 8, Budget::Iterations(20), 1);
        assert_eq!(r.best_cost, f64::INFINITY, "{}", alg.name());
        assert!(r.history.iter().all(|h| *h == f64::INFINITY));
        let r = run(&cfg, &half, 8, Budget::Iterations(50), 1);
        assert!(
            r.best_cost.is_finite() && r.best_position[0] >= 0.0,
            "{}: {}",
            alg.name(),
            r.best_cost
        );
    }
}

#[test]
fn mealpy_presets_match_their_json_overrides() {
    let gwo = Algorithm::Gwo
        .configure(Some(
            &serde_json::json!({"greedy": true, "leaders": "CurrentTop3"}),
        ))
        .unwrap();
    assert_eq!(gwo, AlgorithmConfig::Gwo(Gwo::mealpy()));
    let goa = Algorithm::Goa
        .configure(Some(&serde_json::json!({
            "distance": "Full", "gaussian": true, "greedy": true, "c_max": 2.0
        })))
        .unwrap();
    assert_eq!(goa, AlgorithmConfig::Goa(Goa::mealpy()));
    let pso = Algorithm::Pso
        .configure(Some(&serde_json::json!({
            "greedy": true, "w_max": 0.4, "w_min": 0.4, "c1": 2.05, "c2": 2.05,
            "boundary": "Random", "v_max_frac": 1.0, "v_init_frac": 0.5
        })))
        .unwrap();
    assert_eq!(pso, AlgorithmConfig::Pso(Pso::mealpy()));
}
