//! Criterion benches of the metaheuristics: one iteration of each algorithm on 30-D
//! Rastrigin with population 25 (the seed paper's setting), and whole 9,275-evaluation
//! runs (25 + 370 × 25) single-threaded.

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use metaheuristics::benchmarks::Benchmark;
use metaheuristics::study::Algorithm;
use metaheuristics::{Bounds, Budget, Evaluation, Executor, FnProblem, Problem, Run, Solver};
use std::hint::black_box;
use std::time::Duration;

const POP: usize = 25;
const ITERS: usize = 370;

/// A run advanced to mid-schedule, so the benched iteration is a typical one.
fn mid_run<'p, S: Solver + Clone>(p: &'p dyn Problem, solver: S) -> Run<'p, S> {
    let mut ex = Executor::new(p, solver, POP)
        .budget(Budget::Iterations(ITERS))
        .evaluation(Evaluation::Sequential)
        .seed(1);
    let mut run = ex.start().expect("valid settings");
    for _ in 0..ITERS / 2 {
        run.step();
    }
    run
}

fn bench_step<S: Solver + Clone>(
    c: &mut Criterion,
    group: &str,
    name: &str,
    p: &dyn Problem,
    solver: S,
) {
    let run = mid_run(p, solver);
    c.bench_function(&format!("{group}/{name}/pop25"), |b| {
        b.iter_batched_ref(
            || run.clone(),
            |r| {
                r.step_unbounded();
                black_box(r.best_cost())
            },
            BatchSize::SmallInput,
        )
    });
}

fn all_steps(c: &mut Criterion, group: &str, p: &dyn Problem) {
    bench_step(c, group, "igwo", p, metaheuristics::HgwoSa::default());
    bench_step(c, group, "igwo-dlh", p, metaheuristics::IgwoDlh::default());
    bench_step(c, group, "gwo", p, metaheuristics::Gwo::default());
    bench_step(c, group, "sma", p, metaheuristics::Sma::default());
    bench_step(c, group, "ga", p, metaheuristics::Ga::default());
    bench_step(c, group, "pso", p, metaheuristics::Pso::default());
    bench_step(c, group, "goa", p, metaheuristics::Goa::default());
    bench_step(c, group, "qpso", p, metaheuristics::Qpso::default());
}

/// One iteration on 30-D Rastrigin (25 evaluations included; I-GWO makes 50).
fn iterations(c: &mut Criterion) {
    let p = Benchmark::by_name("rastrigin", 30).expect("known function");
    all_steps(c, "iteration-rastrigin30", &p);
}

/// The optimiser's own overhead per iteration: the same step on a nearly free objective.
fn overhead(c: &mut Criterion) {
    let bounds = Bounds::uniform(30, -5.12, 5.12).expect("valid bounds");
    let p = FnProblem::new(bounds, |x: &[f64]| x[0].abs());
    all_steps(c, "overhead-trivial30", &p);
}

fn whole_runs(c: &mut Criterion) {
    let p = Benchmark::by_name("rastrigin", 30).expect("known function");
    for alg in [Algorithm::Gwo, Algorithm::Igwo, Algorithm::Qpso] {
        let cfg = alg.configure(None).expect("defaults");
        c.bench_function(&format!("run9275/{}/rastrigin30", alg.name()), |b| {
            b.iter(|| {
                let r = cfg
                    .run(
                        &p,
                        POP,
                        Budget::Evaluations(9_275),
                        7,
                        Evaluation::Sequential,
                    )
                    .expect("valid settings");
                black_box(r.best_cost)
            })
        });
    }
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3))
}

criterion_group! {
    name = benches;
    config = config();
    targets = iterations, overhead, whole_runs
}
criterion_main!(benches);
