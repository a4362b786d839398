//! Cost of the full disturbance set (current + 20-component waves + uncertainty) against one
//! RK4 step of the quaternion-form REMUS model, in one group so the ratio comes from one run.

use auv_core::{Disturbance, Disturbed, Rk4, VehicleDynamics};
use auv_dynamics::{QuaternionForm, Remus, RemusParams, VehicleState};
use auvlab_benches::paper_disturbance;
use criterion::{Criterion, criterion_group, criterion_main};
use disturbances::WaveOverrides;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let nominal = RemusParams::prestero();
    let remus = Remus::prestero();
    let form = QuaternionForm(&remus);
    let rk4 = Rk4::new(0.01).expect("step");
    let x0 = VehicleState::new(
        auv_core::Eta::new(3.0, 2.0, 2.5, 0.01, 0.02, 0.5),
        auv_core::Nu::new(1.5, 0.05, 0.02, 0.01, 0.02, 0.03),
    )
    .to_quaternion_vector();
    let input = remus.actuators(0.05, -0.02);
    let snap = form.snapshot(&x0);

    let full = paper_disturbance(
        &nominal,
        3600.0,
        Some(WaveOverrides {
            components: Some(20),
            ..Default::default()
        }),
    );
    let atten = paper_disturbance(
        &nominal,
        3600.0,
        Some(WaveOverrides {
            components: Some(20),
            depth_attenuation: Some(true),
            ..Default::default()
        }),
    );
    let paper = paper_disturbance(&nominal, 3600.0, None);

    let mut g = c.benchmark_group("disturbances");
    g.bench_function("rk4_step_quaternion_form", |b| {
        b.iter(|| rk4.step(&form, black_box(12.34), black_box(&x0), &input))
    });
    let mut t = 0.0;
    g.bench_function("environment_current_waves20_uncertainty", |b| {
        b.iter(|| {
            t += 0.0025;
            full.disturbance.environment(black_box(t), black_box(&snap))
        })
    });
    g.bench_function("environment_waves20_depth_attenuated", |b| {
        b.iter(|| {
            t += 0.0025;
            atten
                .disturbance
                .environment(black_box(t), black_box(&snap))
        })
    });
    g.bench_function("environment_paper_preset_waves30", |b| {
        b.iter(|| {
            t += 0.0025;
            paper
                .disturbance
                .environment(black_box(t), black_box(&snap))
        })
    });
    let disturbed = Disturbed::new(&form, &full.disturbance);
    g.bench_function("rk4_step_disturbed_full_set", |b| {
        b.iter(|| rk4.step(&disturbed, black_box(12.34), black_box(&x0), &input))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
