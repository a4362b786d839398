//! An ANS or ANFSGA tuning population evaluated in lanes equals the one-run evaluation bit
//! for bit:
//! exact costs, bound-aware costs ("at least" included), the simulation counters, on the AVX2
//! path and on the portable one; and whole tuning runs give the same results with and
//! without lanes.

use disturbances::Preset;
use experiments::{Case, TunableSpace, TuningProblem};
use metaheuristics::{Evaluated, Problem};

/// A population of `n` candidates spread over the whole box (many leave the envelope or
/// saturate) and around the hand-set values (most complete), from a fixed sequence.
fn population(space: &TunableSpace, n: usize, seed: u64) -> Vec<f64> {
    let bounds = space.encoded_bounds();
    let start = space.encode(&space.hand_set).unwrap();
    let mut s = seed | 1;
    let mut unit = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut xs = Vec::new();
    for i in 0..n {
        for (x, (lo, hi)) in start.iter().zip(&bounds) {
            let v = if i % 2 == 0 {
                lo + (hi - lo) * unit()
            } else {
                (x + 0.15 * (hi - lo) * (2.0 * unit() - 1.0)).clamp(*lo, *hi)
            };
            xs.push(v);
        }
    }
    xs
}

fn bits(e: &[Evaluated]) -> Vec<(bool, u64)> {
    e.iter()
        .map(|e| (e.is_exact(), e.value().to_bits()))
        .collect()
}

fn check(controller: &str, cases: &[Case], n: usize, seed: u64) {
    let space = TunableSpace::of(controller).unwrap();
    let xs = population(&space, n, seed);
    let lanes = TuningProblem::new(cases, space.clone()).unwrap();
    let one = TuningProblem::new(cases, space.clone())
        .unwrap()
        .with_lanes(false);
    // Exact costs.
    let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
    lanes.cost_batch(&xs, &mut a, true);
    one.cost_batch(&xs, &mut b, false);
    assert_eq!(
        a.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        b.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    );
    // Bounds around the exact costs: some candidates stop, some do not; one infinite.
    let mut sorted = a.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[n / 2];
    let bounds: Vec<f64> = (0..n)
        .map(|i| match i % 4 {
            0 => f64::INFINITY,
            1 => median,
            2 => 0.5 * a[i],
            _ => 1.5 * a[i],
        })
        .collect();
    let (mut c, mut d) = (
        vec![Evaluated::Exact(0.0); n],
        vec![Evaluated::Exact(0.0); n],
    );
    lanes.cost_batch_bounded(&xs, &bounds, &mut c, true);
    one.cost_batch_bounded(&xs, &bounds, &mut d, false);
    assert_eq!(bits(&c), bits(&d));
    assert!(
        c.iter().any(|e| !e.is_exact()),
        "some candidate stops at its bound"
    );
    assert_eq!(lanes.simulation_counts(), one.simulation_counts());
    // A run that leaves the envelope costs at least 1e5, so its mean over two cases 5e4.
    assert!(
        a.iter().any(|v| *v >= 5e4),
        "some candidate leaves the envelope"
    );
    assert!(a.iter().any(|v| *v < 1e3), "some candidate completes");
}

/// Case 1 under the `paper` preset, `duration` s at step `step` (at 0.05 s many candidates
/// leave the envelope).
fn case(seed: u64, duration: f64, step: f64) -> Case {
    let c = Case::standard("paper", Some(Preset::Paper), seed).unwrap();
    let mut settings = c.settings;
    settings.duration = duration;
    settings.step = step;
    Case::new(c.nominal, c.reference, settings, c.tau_max, c.preset, seed).unwrap()
}

#[test]
fn lanes_equal_one_runs_on_a_population() {
    let cases = [case(101, 6.0, 0.01), case(102, 6.0, 0.05)];
    check("ans", &cases, 23, 0x5eed);
    // The portable path gives the same bits.
    auvlab_simd::force_portable(true);
    check("ans", &cases, 9, 0xbeef);
    auvlab_simd::force_portable(false);
}

#[test]
fn anfsga_lanes_equal_one_runs_on_a_population() {
    // ANFSGA is harder to upset than ANS: at 0.08 s many candidates leave the envelope.
    let cases = [case(101, 4.0, 0.01), case(102, 4.0, 0.08)];
    check("anfsga", &cases, 14, 0xfa11);
    auvlab_simd::force_portable(true);
    check("anfsga", &cases, 9, 0xcafe);
    auvlab_simd::force_portable(false);
}

/// The lane trace records every run of a population evaluation, in batches of four per case
/// and round and the rest one by one, and recording it changes no cost.
#[test]
fn the_lane_trace_accounts_for_every_run() {
    let cases = [case(101, 6.0, 0.01), case(102, 6.0, 0.05)];
    let space = TunableSpace::of("ans").unwrap();
    let n = 23;
    let xs = population(&space, n, 0x7ace);
    let traced = TuningProblem::new(&cases, space.clone())
        .unwrap()
        .with_lane_trace(true);
    let plain = TuningProblem::new(&cases, space).unwrap();
    let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
    traced.cost_batch(&xs, &mut a, true);
    plain.cost_batch(&xs, &mut b, true);
    assert_eq!(
        a.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        b.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    );
    let bounds: Vec<f64> = a.iter().map(|v| 0.8 * v).collect();
    let (mut c, mut d) = (
        vec![Evaluated::Exact(0.0); n],
        vec![Evaluated::Exact(0.0); n],
    );
    traced.cost_batch_bounded(&xs, &bounds, &mut c, true);
    plain.cost_batch_bounded(&xs, &bounds, &mut d, true);
    assert_eq!(bits(&c), bits(&d));
    assert!(plain.lane_trace().is_empty());

    let trace = traced.lane_trace();
    // The exact evaluation is one round: every case of every candidate, 5 batches and 3
    // runs on their own per case.
    let exact: Vec<_> = trace.iter().filter(|r| r.evaluation == 0).collect();
    assert_eq!(exact.len(), 1);
    for case in 0..cases.len() {
        let tasks: Vec<_> = exact[0].tasks.iter().filter(|t| t.case == case).collect();
        assert_eq!(tasks.iter().filter(|t| t.batched).count(), n / 4);
        assert_eq!(tasks.iter().filter(|t| !t.batched).count(), n % 4);
    }
    // The bounded evaluation: a round per case at most, the second for fewer candidates.
    let bounded: Vec<_> = trace.iter().filter(|r| r.evaluation == 1).collect();
    assert!(!bounded.is_empty() && bounded.len() <= cases.len());
    assert_eq!(trace.len(), exact.len() + bounded.len());
    for r in &trace {
        for t in &r.tasks {
            assert_eq!(t.steps.len(), if t.batched { 4 } else { 1 });
        }
    }
    // Every run the counters count, with its steps.
    let counts = traced.simulation_counts();
    let runs: usize = trace
        .iter()
        .flat_map(|r| &r.tasks)
        .map(|t| t.steps.len())
        .sum();
    let steps: usize = trace
        .iter()
        .flat_map(|r| &r.tasks)
        .flat_map(|t| &t.steps)
        .sum();
    assert_eq!((runs as u64, steps as u64), (counts.runs, counts.steps));
    assert_eq!(counts, plain.simulation_counts());
}

/// A tuning run with the lane trace on reports what it reports without, bit for bit.
#[test]
fn a_traced_tuning_run_is_the_untraced_one() {
    let cases = [case(101, 3.0, 0.01)];
    let settings = experiments::TuneSettings {
        controller: "ans".into(),
        algorithm: metaheuristics::study::Algorithm::Igwo,
        algorithm_params: None,
        population: 6,
        iterations: 2,
        seed: 5,
        evaluation: metaheuristics::Evaluation::Parallel,
        warm_start: true,
        checkpoint_every: 0,
    };
    let (mut a, mut b) = (|_: &_| {}, |_: &_| {});
    let records = experiments::Progress::Records;
    let plain = experiments::tune_with(&cases, &settings, records(&mut a), None, None, true);
    let (traced, trace) =
        experiments::tune_with_lane_trace(&cases, &settings, records(&mut b)).unwrap();
    let plain = plain.unwrap();
    assert_eq!(traced.optimiser.history, plain.optimiser.history);
    assert_eq!(
        traced.optimiser.best_position,
        plain.optimiser.best_position
    );
    assert_eq!(traced.cost.to_bits(), plain.cost.to_bits());
    assert_eq!(traced.simulated, plain.simulated);
    // The warm-started initial population and two iterations, each with its batch of four.
    assert_eq!(trace.iter().map(|r| r.evaluation).max(), Some(2));
    assert!(
        trace
            .iter()
            .all(|r| r.tasks.iter().filter(|t| t.batched).count() == 1)
    );
}

/// What [`optimise`] compares, as bits: history, best position, best cost, evaluations, and
/// the simulation counters (runs, steps, stopped runs).
type Outcome = (Vec<u64>, Vec<u64>, u64, u64, (u64, u64, u64));

/// A short bound-aware optimisation of `solver` on `cases`, with or without lanes.
fn optimise<S: metaheuristics::Solver + Clone>(
    controller: &str,
    cases: &[Case],
    solver: S,
    lanes: bool,
) -> Outcome {
    let space = TunableSpace::of(controller).unwrap();
    let p = TuningProblem::new(cases, space).unwrap().with_lanes(lanes);
    let r = metaheuristics::Executor::new(&p, solver, 9)
        .budget(metaheuristics::Budget::Iterations(3))
        .seed(11)
        .evaluation(metaheuristics::Evaluation::Parallel)
        .bound_aware(true)
        .run()
        .unwrap();
    let c = p.simulation_counts();
    (
        r.history.iter().map(|v| v.to_bits()).collect(),
        r.best_position.iter().map(|v| v.to_bits()).collect(),
        r.best_cost.to_bits(),
        r.evaluations,
        (c.runs, c.steps, c.stopped),
    )
}

#[test]
fn whole_optimisations_are_the_same_with_and_without_lanes() {
    // Two cases, one at a coarse step where many candidates leave the envelope.
    let cases = [case(101, 4.0, 0.01), case(102, 4.0, 0.05)];
    let igwo = |l| optimise("ans", &cases, metaheuristics::IgwoDlh::default(), l);
    let with = igwo(true);
    assert!(with.4.2 > 0, "some runs stop at their bound");
    assert_eq!(with, igwo(false), "I-GWO-DLH");
    let hgwo = |l| optimise("ans", &cases, metaheuristics::HgwoSa::default(), l);
    assert_eq!(hgwo(true), hgwo(false), "HGWO-SA (IGWO)");
    let pso = |l| optimise("ans", &cases, metaheuristics::Pso::default(), l);
    assert_eq!(pso(true), pso(false), "PSO");
    let ga = |l| optimise("ans", &cases, metaheuristics::Ga::default(), l);
    assert_eq!(ga(true), ga(false), "GA");
}

#[test]
fn anfsga_optimisations_are_the_same_with_and_without_lanes() {
    let cases = [case(101, 3.0, 0.01), case(102, 3.0, 0.08)];
    // ANFSGA's own optimiser (exact evaluations), and a bound-aware one.
    let ga = |l| optimise("anfsga", &cases, metaheuristics::Ga::default(), l);
    assert_eq!(ga(true), ga(false), "GA");
    let igwo = |l| optimise("anfsga", &cases, metaheuristics::IgwoDlh::default(), l);
    let with = igwo(true);
    assert!(with.4.2 > 0, "some runs stop at their bound");
    assert_eq!(with, igwo(false), "I-GWO-DLH");
}
