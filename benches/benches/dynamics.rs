//! Hot paths of the vehicle model: one derivative, one RK4 step, a 20-s run (2000 steps),
//! in both state forms, in one group so the ratios come from one run.

use auv_core::{Dynamics, Eta, NoDisturbance, Nu, Rk4};
use auv_dynamics::sim::{DEFAULT_PITCH_LIMIT, RunTiming, simulate_open_loop};
use auv_dynamics::{EulerForm, QuaternionForm, Remus, VehicleState};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

fn state() -> VehicleState {
    VehicleState::new(
        Eta::new(0.0, 0.0, 0.0, 0.1, -0.2, 0.3),
        Nu::new(1.4, 0.1, -0.05, 0.2, -0.1, 0.15),
    )
}

fn bench_model(c: &mut Criterion) {
    let model = Remus::prestero();
    let input = model.actuators(-0.1, 0.05);
    let s = state();
    let (xe, xq) = (s.to_euler_vector(), s.to_quaternion_vector());
    let rk4 = Rk4::new(0.01).unwrap();
    let mut g = c.benchmark_group("dynamics");
    g.measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_secs(1));
    g.bench_function("derivative/euler", |b| {
        b.iter(|| EulerForm(&model).derivative(0.0, black_box(&xe), black_box(&input)))
    });
    g.bench_function("derivative/quaternion", |b| {
        b.iter(|| QuaternionForm(&model).derivative(0.0, black_box(&xq), black_box(&input)))
    });
    g.bench_function("rk4_step/euler", |b| {
        b.iter(|| rk4.step(&EulerForm(&model), 0.0, black_box(&xe), black_box(&input)))
    });
    g.bench_function("rk4_step/quaternion", |b| {
        b.iter(|| {
            rk4.step(
                &QuaternionForm(&model),
                0.0,
                black_box(&xq),
                black_box(&input),
            )
        })
    });
    g.bench_function("run_20s/quaternion_rk4_2000_steps", |b| {
        b.iter(|| {
            let form = QuaternionForm(&model);
            let mut x = black_box(xq);
            for k in 0..2000 {
                x = rk4.step(&form, k as f64 * 0.01, &x, &input);
            }
            x
        })
    });
    g.bench_function("run_20s/euler_rk4_2000_steps", |b| {
        b.iter(|| {
            let form = EulerForm(&model);
            let mut x = black_box(xe);
            for k in 0..2000 {
                x = rk4.step(&form, k as f64 * 0.01, &x, &input);
            }
            x
        })
    });
    let timing = RunTiming {
        duration: 20.0,
        step: 0.01,
        output_interval: 0.1,
    };
    g.bench_function("run_20s/simulate_open_loop_with_output", |b| {
        b.iter(|| {
            simulate_open_loop(
                &model,
                &NoDisturbance,
                black_box(&s),
                &input,
                &timing,
                DEFAULT_PITCH_LIMIT,
            )
            .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench_model);
criterion_main!(benches);
