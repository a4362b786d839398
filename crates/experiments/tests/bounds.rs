//! Bound-aware evaluation of closed-loop tuning is exact: every algorithm, on the tuning
//! problem of the closed loop (two disturbed cases, random and warm starts, candidates that
//! leave the envelope among them), gives the same history, best position, best cost,
//! evaluations, records, checkpoints and reported cost as exact evaluation, bit for bit;
//! and a bounded closed-loop run that does not stop is the unbounded run.

use disturbances::Preset;
use experiments::tuning::REJECTED_COST;
use experiments::{
    BoundedRun, Case, CostBound, Progress, TunableSpace, TuneSettings, TuningProblem, tune_with,
};
use metaheuristics::study::Algorithm;
use metaheuristics::{Evaluated, Evaluation, IterationRecord, Problem};

fn short_case(seed: u64, duration: f64) -> Case {
    stepped_case(seed, duration, 0.01)
}

/// A case at a coarse step (0.05 s: ANS's defaults leave the envelope there).
fn stepped_case(seed: u64, duration: f64, step: f64) -> Case {
    let c = Case::standard("paper", Some(Preset::Paper), seed).unwrap();
    let mut settings = c.settings;
    settings.duration = duration;
    settings.step = step;
    Case::new(c.nominal, c.reference, settings, c.tau_max, c.preset, seed).unwrap()
}

fn settings(algorithm: Algorithm, warm_start: bool) -> TuneSettings {
    TuneSettings {
        controller: "ans".into(),
        algorithm,
        algorithm_params: None,
        population: 8,
        iterations: 5,
        seed: 5,
        evaluation: Evaluation::Parallel,
        warm_start,
        checkpoint_every: 2,
    }
}

#[derive(Debug, PartialEq)]
struct Outcome {
    history: Vec<u64>,
    best: Vec<u64>,
    best_cost: u64,
    cost: u64,
    evaluations: u64,
    records: Vec<[u64; 7]>,
    checkpoints: Vec<String>,
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// One tuning run: `bound_aware`, and whether progress reads the population statistics.
fn outcome(
    cases: &[Case],
    s: &TuneSettings,
    bound_aware: bool,
    statistics: bool,
) -> (Outcome, u64) {
    let mut records = Vec::new();
    let mut checkpoints = Vec::new();
    let mut record = |r: &IterationRecord| {
        let stats = if statistics {
            [r.mean, r.std, r.min, r.max].map(f64::to_bits)
        } else {
            [0; 4]
        };
        records.push([
            r.iteration as u64,
            r.evaluations,
            r.best_cost.to_bits(),
            stats[0],
            stats[1],
            stats[2],
            stats[3],
        ]);
    };
    let mut hook = |v: serde_json::Value| checkpoints.push(v.to_string());
    let progress = if statistics {
        Progress::Records(&mut record)
    } else {
        Progress::BestSoFar(&mut record)
    };
    let checkpoint: Option<&mut dyn FnMut(serde_json::Value)> =
        if statistics { Some(&mut hook) } else { None };
    let r = tune_with(cases, s, progress, checkpoint, None, bound_aware).unwrap();
    (
        Outcome {
            history: bits(&r.optimiser.history),
            best: bits(&r.optimiser.best_position),
            best_cost: r.optimiser.best_cost.to_bits(),
            cost: r.cost.to_bits(),
            evaluations: r.optimiser.evaluations,
            records,
            checkpoints,
        },
        r.simulated.stopped,
    )
}

#[test]
fn every_algorithm_tunes_the_same_with_bounds() {
    // The second case (coarse step) makes many candidates leave the envelope.
    let cases = [short_case(2, 3.0), stepped_case(7, 3.0, 0.05)];
    let mut report = Vec::new();
    // Every algorithm with its defaults, and HGWO-SA at a low temperature (its default τ₀
    // is the spread of the initial costs, which the failure penalties make ~1e5).
    let configs = Algorithm::ALL
        .into_iter()
        .map(|a| (a, a.name(), None))
        .chain([(
            Algorithm::Igwo,
            "igwo cold",
            Some(serde_json::json!({"t0": 0.5})),
        )]);
    for (algorithm, name, params) in configs {
        for warm in [false, true] {
            let mut s = settings(algorithm, warm);
            s.algorithm_params = params.clone();
            let (exact, none) = outcome(&cases, &s, false, true);
            assert_eq!(none, 0);
            let (bounded, stopped) = outcome(&cases, &s, true, true);
            assert_eq!(bounded, exact, "{name}, warm {warm}");
            let (best_only, stopped_best_only) = outcome(&cases, &s, true, false);
            let mut want = exact;
            for r in &mut want.records {
                r[3..].fill(0);
            }
            want.checkpoints.clear();
            assert_eq!(best_only, want, "{name}, warm {warm}");
            report.push((name, warm, stopped, stopped_best_only));
        }
    }
    eprintln!("{report:?}");
    // The bounds do stop runs: the HGWO-SA and I-GWO-DLH rules with exact populations,
    // the personal-best and best-so-far rules of PSO, QPSO, GWO and random search only
    // without population statistics; SMA, GA and GOA never ask.
    let stopped = |name: &str, exact_population: bool| {
        report
            .iter()
            .filter(|r| r.0 == name)
            .map(|r| if exact_population { r.2 } else { r.3 })
            .sum::<u64>()
    };
    for name in ["igwo cold", "igwo-dlh"] {
        assert!(stopped(name, true) > 0, "{name}");
    }
    for name in ["igwo cold", "igwo-dlh", "gwo", "pso", "qpso", "random"] {
        assert!(stopped(name, false) > 0, "{name}");
    }
    for name in ["sma", "ga", "goa"] {
        assert_eq!(stopped(name, false), 0, "{name}");
    }
    for name in ["gwo", "pso", "qpso", "random", "sma", "ga", "goa"] {
        assert_eq!(stopped(name, true), 0, "{name}");
    }
}

#[test]
fn a_bounded_run_that_does_not_stop_is_the_unbounded_run() {
    let case = short_case(3, 6.0);
    let exact = case.evaluate("ans", None).unwrap();
    for bound in [f64::INFINITY, 1e5, exact.cost().next_up()] {
        let mut c = case.controller("ans", None).unwrap();
        match case
            .run_bounded(c.as_mut(), &CostBound::of_one_run(bound))
            .unwrap()
        {
            BoundedRun::Complete(r) => {
                assert_eq!(r.cost().to_bits(), exact.cost().to_bits());
                assert_eq!(r.metrics.ise.to_bits(), exact.metrics.ise.to_bits());
                assert_eq!(r.steps, exact.steps);
            }
            BoundedRun::Stopped { .. } => panic!("stopped below its cost at bound {bound}"),
        }
    }
    // A bound below the cost stops the run, with a lower bound in [bound, cost].
    for frac in [0.0, 0.3, 0.9, 0.999] {
        let bound = frac * exact.cost();
        let mut c = case.controller("ans", None).unwrap();
        match case
            .run_bounded(c.as_mut(), &CostBound::of_one_run(bound))
            .unwrap()
        {
            BoundedRun::Stopped {
                lower_bound, steps, ..
            } => {
                assert!(lower_bound >= bound && lower_bound <= exact.cost());
                assert!(steps < exact.steps);
            }
            BoundedRun::Complete(r) => {
                assert!(frac > 0.99 && r.cost() == exact.cost(), "{frac}")
            }
        }
    }
}

#[test]
fn a_diverging_candidate_is_bounded_by_its_penalty_not_its_tracking_cost() {
    // A run that leaves the envelope costs J_fail ≥ 1e5 whatever its tracking cost was, so
    // a bound above 1e5 never stops a run on its tracking cost alone, and the tuning
    // problem's bounded cost of any candidate agrees with its exact cost.
    let cases = [stepped_case(2, 6.0, 0.05)];
    let space = TunableSpace::of("ans").unwrap();
    let p = TuningProblem::new(&cases, space).unwrap();
    let b = p.bounds().clone();
    let mut rng = metaheuristics::rng::Rng::seed_from_u64(17);
    let mut diverged = 0;
    for _ in 0..24 {
        let x: Vec<f64> = (0..b.dim())
            .map(|k| rng.range(b.lower()[k], b.upper()[k]))
            .collect();
        let exact = p.cost(&x);
        assert!(exact < REJECTED_COST);
        diverged += usize::from(exact >= 1e5);
        for bound in [
            exact * 0.5,
            exact,
            exact.next_up(),
            1.0,
            1e5,
            1.5e5,
            f64::INFINITY,
        ] {
            match p.cost_bounded(&x, bound) {
                Evaluated::Exact(v) => assert_eq!(v.to_bits(), exact.to_bits()),
                Evaluated::AtLeast(v) => assert!(v >= bound && v <= exact, "{v} {bound} {exact}"),
            }
        }
    }
    assert!(diverged > 0, "no random candidate diverged");
}
