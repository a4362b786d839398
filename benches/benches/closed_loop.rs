//! The closed loop of `experiments`: a full 20-s run of case 1 (paper eqs. (59)–(61), 2000 steps at
//! 10 ms) with the computed-torque yardstick, disturbances off and on (`paper` preset, both
//! sampling modes), and one controller step; the same for the ANS controller (the paper's
//! law, crate `smc-controller`), which is what the optimisers will call millions of times.

use auv_core::{Controller, NoDisturbance};
use auv_dynamics::Remus;
use auvlab_benches::{off_reference_measurement, paper_case, paper_disturbance, run_cost};
use criterion::{Criterion, criterion_group, criterion_main};
use experiments::{ComputedTorque, DEFAULT_TAU_MAX, DisturbanceSampling, run_closed_loop};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let (nominal, traj, settings) = paper_case();
    let run = paper_disturbance(nominal.params(), settings.duration + 1.0, None);
    let plant = Remus::new(run.plant.clone()).expect("plant");
    let mut ctc = ComputedTorque::new(nominal.clone(), 5.0, settings.step, DEFAULT_TAU_MAX)
        .expect("controller");

    let mut g = c.benchmark_group("closed_loop");
    g.sample_size(30);
    g.bench_function("ctc paper 20 s, no disturbance", |b| {
        b.iter(|| {
            black_box(run_cost(
                &nominal,
                &NoDisturbance,
                &mut ctc,
                &traj,
                &settings,
            ))
        })
    });
    for (label, sampling) in [
        ("held per step", DisturbanceSampling::HeldPerStep),
        ("per RK4 stage", DisturbanceSampling::PerStage),
    ] {
        let s = settings.with_sampling(sampling);
        g.bench_function(format!("ctc paper 20 s, paper preset, {label}"), |b| {
            b.iter(|| black_box(run_cost(&plant, &run.disturbance, &mut ctc, &traj, &s)))
        });
    }
    let m = off_reference_measurement();
    g.bench_function("ctc one control step", |b| {
        b.iter(|| black_box(ctc.control(black_box(7.3), black_box(&m), &traj)))
    });
    let mut ans =
        experiments::controllers::build("ans", None, &nominal, settings.step, DEFAULT_TAU_MAX)
            .expect("ans");
    g.bench_function("ans one control step", |b| {
        b.iter(|| black_box(ans.control(black_box(7.3), black_box(&m), &traj)))
    });
    g.bench_function("ans paper 20 s, no disturbance", |b| {
        b.iter(|| {
            ans.reset();
            black_box(run_cost(
                &nominal,
                &NoDisturbance,
                ans.as_mut(),
                &traj,
                &settings,
            ))
        })
    });
    g.bench_function("ans paper 20 s, paper preset, held per step", |b| {
        b.iter(|| {
            ans.reset();
            black_box(run_cost(
                &plant,
                &run.disturbance,
                ans.as_mut(),
                &traj,
                &settings,
            ))
        })
    });
    // The floor under any controller: the ANS run's forces replayed open loop (the same
    // trajectory bit for bit; plant, disturbance set, measurement, reference and metrics only).
    let mut record = experiments::ForceRecord::default();
    ans.reset();
    run_closed_loop(
        &plant,
        &run.disturbance,
        ans.as_mut(),
        &traj,
        &settings,
        &mut record,
    )
    .expect("run");
    let mut replay = experiments::Replay::new(record, settings.step).expect("replay");
    g.bench_function(
        "replayed ans forces paper 20 s, paper preset, held per step",
        |b| {
            b.iter(|| {
                black_box(run_cost(
                    &plant,
                    &run.disturbance,
                    &mut replay,
                    &traj,
                    &settings,
                ))
            })
        },
    );
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
