//! The lane-batched evaluation of ANS and ANFSGA candidates
//! (`docs/experiments.md#lane-batched-evaluation`): four 20-s disturbed runs of case 1 (paper
//! eqs. (59)–(61), `paper` preset) in the lanes of one batch against the same four runs one
//! after another, and a tuning population of 25 evaluated by the tuning problem with and
//! without lanes (one thread, exact costs). Each pair is measured in one process, for the
//! ratio.

use auv_core::Controller;
use auvlab_benches::{anfsga_controllers, ans_controllers, population_near_defaults};
use auvlab_simd::{F64x4, Real};
use baselines::anfsga::{AnfsgaController, AnfsgaLanes};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use disturbances::Preset;
use experiments::{BoundedRun, Case, TunableSpace, TuningProblem};
use metaheuristics::Problem;
use smc_controller::{AnsController, AnsLanes};
use std::hint::black_box;

/// The four runs of `controllers` in one batch (`batch`) against one by one, then a tuning
/// population `xs` of 25 through the tuning problem with and without lanes.
fn pair<C: Controller + Clone>(
    c: &mut Criterion,
    name: &str,
    case: &Case,
    space: &TunableSpace,
    xs: &[f64],
    controllers: &[C],
    batch: impl Fn() -> Vec<BoundedRun>,
) {
    let mut g = c.benchmark_group("lanes");
    g.sample_size(20);
    g.throughput(Throughput::Elements(F64x4::LANES as u64));
    g.bench_function(
        format!("{name} 4 runs paper 20 s, paper preset, in lanes"),
        |b| b.iter(|| black_box(batch())),
    );
    g.bench_function(
        format!("{name} 4 runs paper 20 s, paper preset, one by one"),
        |b| {
            b.iter(|| {
                for ctrl in controllers {
                    let mut one = ctrl.clone();
                    black_box(case.run(&mut one, &mut ()).expect("run"));
                }
            })
        },
    );
    let cases = [case.clone()];
    let problem = TuningProblem::new(&cases, space.clone()).expect("problem");
    let one_by_one = TuningProblem::new(&cases, space.clone())
        .expect("problem")
        .with_lanes(false);
    let mut out = vec![0.0; 25];
    g.throughput(Throughput::Elements(25));
    // The ANS names predate the ANFSGA pair: kept, so that criterion's history still holds.
    let prefix = if name == "ans" {
        String::new()
    } else {
        format!("{name} ")
    };
    g.bench_function(format!("{prefix}tuning population 25, exact, lanes"), |b| {
        b.iter(|| problem.cost_batch(black_box(xs), &mut out, false))
    });
    g.bench_function(
        format!("{prefix}tuning population 25, exact, one by one"),
        |b| b.iter(|| one_by_one.cost_batch(black_box(xs), &mut out, false)),
    );
    g.finish();
}

fn bench(c: &mut Criterion) {
    let case = Case::standard("paper", Some(Preset::Paper), 101).expect("case");
    // Candidates near the defaults: they complete their 20 s (a diverging lane would make
    // the batch cheaper, not the comparison fairer).
    let space = TunableSpace::of("ans").expect("space");
    let xs = population_near_defaults(&space, 25, 0.1, 3);
    let controllers = ans_controllers(&case, &space, &xs[..F64x4::LANES * space.dim()]);
    let refs: Vec<&AnsController> = controllers.iter().collect();
    pair(c, "ans", &case, &space, &xs, &controllers, || {
        let mut lanes = AnsLanes::<F64x4>::new(&refs).expect("lanes");
        case.run_ans_lanes(&mut lanes, &[None; 4]).expect("batch")
    });
    let space = TunableSpace::of("anfsga").expect("space");
    let xs = population_near_defaults(&space, 25, 0.1, 3);
    let controllers = anfsga_controllers(&case, &space, &xs[..F64x4::LANES * space.dim()]);
    let refs: Vec<&AnfsgaController> = controllers.iter().collect();
    pair(c, "anfsga", &case, &space, &xs, &controllers, || {
        let mut lanes = AnfsgaLanes::<F64x4>::new(&refs).expect("lanes");
        case.run_anfsga_lanes(&mut lanes, &[None; 4])
            .expect("batch")
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
