//! The closed loop of `experiments`: a full 20-s run of case 1 (paper eqs. (59)–(61), 2000 steps at
//! 10 ms) with the computed-torque yardstick, disturbances off and on (`paper` preset, both
//! sampling modes), and one controller step; the same for the ANS controller (the paper's
//! law, crate `smc-controller`), which is what the optimisers will call millions of times.

use auv_core::{Controller, Eta, Measurement, NoDisturbance, Nu};
use auv_dynamics::Remus;
use criterion::{Criterion, criterion_group, criterion_main};
use disturbances::{DisturbanceConfig, Preset};
use experiments::{
    ClosedLoopSettings, ComputedTorque, DEFAULT_TAU_MAX, DisturbanceSampling, Trajectory,
    run_closed_loop,
};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let nominal = Remus::prestero();
    let traj = Trajectory::by_name("paper").expect("trajectory");
    let settings = ClosedLoopSettings::for_trajectory(&traj);
    let run = DisturbanceConfig::from_preset(Preset::Paper, 7)
        .resolve()
        .expect("preset")
        .realise(nominal.params(), settings.duration + 1.0)
        .expect("realisation");
    let plant = Remus::new(run.plant.clone()).expect("plant");
    let mut ctc = ComputedTorque::new(nominal.clone(), 5.0, settings.step, DEFAULT_TAU_MAX)
        .expect("controller");

    let mut g = c.benchmark_group("closed_loop");
    g.sample_size(30);
    g.bench_function("ctc paper 20 s, no disturbance", |b| {
        b.iter(|| {
            let r = run_closed_loop(
                &nominal,
                &NoDisturbance,
                &mut ctc,
                &traj,
                &settings,
                &mut (),
            )
            .expect("run");
            black_box(r.metrics.cost)
        })
    });
    for (label, sampling) in [
        ("held per step", DisturbanceSampling::HeldPerStep),
        ("per RK4 stage", DisturbanceSampling::PerStage),
    ] {
        let s = settings.with_sampling(sampling);
        g.bench_function(format!("ctc paper 20 s, paper preset, {label}"), |b| {
            b.iter(|| {
                let r = run_closed_loop(&plant, &run.disturbance, &mut ctc, &traj, &s, &mut ())
                    .expect("run");
                black_box(r.metrics.cost)
            })
        });
    }
    let m = Measurement {
        eta: Eta::new(3.0, 1.0, 0.8, 0.9, 0.7, 0.8),
        nu: Nu::new(1.0, 0.5, 0.1, 0.1, 0.05, 0.02),
    };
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
            let r = run_closed_loop(
                &nominal,
                &NoDisturbance,
                ans.as_mut(),
                &traj,
                &settings,
                &mut (),
            )
            .expect("run");
            black_box(r.metrics.cost)
        })
    });
    g.bench_function("ans paper 20 s, paper preset, held per step", |b| {
        b.iter(|| {
            ans.reset();
            let r = run_closed_loop(
                &plant,
                &run.disturbance,
                ans.as_mut(),
                &traj,
                &settings,
                &mut (),
            )
            .expect("run");
            black_box(r.metrics.cost)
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
                let r = run_closed_loop(
                    &plant,
                    &run.disturbance,
                    &mut replay,
                    &traj,
                    &settings,
                    &mut (),
                )
                .expect("run");
                black_box(r.metrics.cost)
            })
        },
    );
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
