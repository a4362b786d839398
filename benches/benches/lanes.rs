//! The lane-batched evaluation of ANS candidates (`docs/experiments.md#lane-batched-evaluation`):
//! four 20-s disturbed runs of case 1 (paper eqs. (59)–(61), `paper` preset) in the lanes of
//! one batch against the same four runs one after another, and a tuning population of 25
//! evaluated by the tuning problem with and without lanes (one thread, exact costs). Each
//! pair is measured in one process, for the ratio.

use auvlab_benches::{ans_controllers, population_near_defaults};
use auvlab_simd::{F64x4, Real};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use disturbances::Preset;
use experiments::{Case, TunableSpace, TuningProblem};
use metaheuristics::Problem;
use smc_controller::{AnsController, AnsLanes};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let case = Case::standard("paper", Some(Preset::Paper), 101).expect("case");
    let space = TunableSpace::of("ans").expect("space");
    // Candidates near the defaults: they complete their 20 s (a diverging lane would make
    // the batch cheaper, not the comparison fairer).
    let xs = population_near_defaults(&space, 25, 0.1, 3);
    let controllers = ans_controllers(&case, &space, &xs[..F64x4::LANES * space.dim()]);
    let refs: Vec<&AnsController> = controllers.iter().collect();

    let mut g = c.benchmark_group("lanes");
    g.sample_size(20);
    g.throughput(Throughput::Elements(F64x4::LANES as u64));
    g.bench_function("ans 4 runs paper 20 s, paper preset, in lanes", |b| {
        b.iter(|| {
            let mut lanes = AnsLanes::<F64x4>::new(&refs).expect("lanes");
            black_box(case.run_ans_lanes(&mut lanes, &[None; 4]).expect("batch"))
        })
    });
    g.bench_function("ans 4 runs paper 20 s, paper preset, one by one", |b| {
        b.iter(|| {
            for ctrl in &controllers {
                let mut one = ctrl.clone();
                black_box(case.run(&mut one, &mut ()).expect("run"));
            }
        })
    });
    let cases = [case.clone()];
    let problem = TuningProblem::new(&cases, space.clone()).expect("problem");
    let one_by_one = TuningProblem::new(&cases, space.clone())
        .expect("problem")
        .with_lanes(false);
    let mut out = vec![0.0; 25];
    g.throughput(Throughput::Elements(25));
    g.bench_function("tuning population 25, exact, lanes", |b| {
        b.iter(|| problem.cost_batch(black_box(&xs), &mut out, false))
    });
    g.bench_function("tuning population 25, exact, one by one", |b| {
        b.iter(|| one_by_one.cost_batch(black_box(&xs), &mut out, false))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
