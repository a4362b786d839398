//! The fuzzy baselines (`baselines::anfsga`, `baselines::anfsmc`) beside the ANS controller:
//! one control step each, and a full 20-s closed loop of case 1 (paper eqs. (59)–(61)) under the
//! `paper`
//! preset, built through `experiments::Case` exactly as `auvlab track` and `auvlab tune` build
//! them. QPSO-MPC and the linear MPC have their own bench (`mpc`): they are three to four
//! orders of magnitude slower per step.

use auvlab_benches::off_reference_measurement;
use criterion::{Criterion, criterion_group, criterion_main};
use disturbances::Preset;
use experiments::Case;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let case = Case::standard("paper", Some(Preset::Paper), 7).expect("case");
    let m = off_reference_measurement();
    let mut g = c.benchmark_group("baselines");
    g.sample_size(30);
    for name in ["ans", "anfsga", "anfsmc"] {
        let mut ctrl = case.controller(name, None).expect("controller");
        g.bench_function(format!("{name} one control step"), |b| {
            b.iter(|| black_box(ctrl.control(black_box(7.3), black_box(&m), &case.reference)))
        });
        g.bench_function(format!("{name} paper 20 s, paper preset"), |b| {
            b.iter(|| {
                ctrl.reset();
                let r = case.run(ctrl.as_mut(), &mut ()).expect("run");
                black_box(r.metrics.cost)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
