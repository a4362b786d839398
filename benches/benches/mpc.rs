//! The MPC baselines (crate `baselines::mpc`): one rollout of the nominal model over the
//! horizon, one QPSO-MPC control instant at the default budget (30 particles × 30
//! iterations, N_p = 10, 4 RK4 substeps), one linear-MPC instant (clarabel SQP), and a
//! whole 20-s closed-loop run of case 1 with QPSO-MPC.

use auv_core::{Controller, Measurement, NoDisturbance, Nu, Reference, Tau};
use auvlab_benches::{paper_case, run_cost};
use baselines::mpc::{HorizonProblem, LinearMpc, QpsoMpc, QpsoMpcParams, initial_plan};
use criterion::{Criterion, criterion_group, criterion_main};
use experiments::DEFAULT_TAU_MAX;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let (nominal, traj, settings) = paper_case();
    let params = QpsoMpcParams::default();
    // A state on the reference at t = 8 s.
    let t = 8.0;
    let p = traj.at(t);
    let measured = Measurement {
        eta: p.eta,
        nu: auv_dynamics::kinematics::j_inverse(&p.eta) * p.eta_dot,
    };
    let problem = HorizonProblem::new(
        &params,
        &nominal,
        &DEFAULT_TAU_MAX,
        t,
        &measured,
        &traj,
        &Nu::zeros(),
        &Tau::zeros(),
    )
    .expect("problem");
    let z = initial_plan(&problem, &params, None);

    let mut g = c.benchmark_group("mpc");
    g.bench_function("rollout (N_p = 10, 4 substeps)", |b| {
        b.iter(|| black_box(problem.cost_of(black_box(&z))))
    });
    g.sample_size(20);
    g.bench_function("qpso-mpc instant (30x30)", |b| {
        let ctrl = QpsoMpc::new(params.clone(), &nominal, settings.step, DEFAULT_TAU_MAX, 1)
            .expect("controller");
        b.iter(|| black_box(ctrl.plan(t, &measured, &traj).expect("plan").cost))
    });
    g.bench_function("linear-mpc instant (2 SQP iterations)", |b| {
        let ctrl =
            LinearMpc::new(params.clone(), &nominal, settings.step, DEFAULT_TAU_MAX).expect("ctrl");
        b.iter(|| black_box(ctrl.plan(t, &measured, &traj).expect("plan").cost))
    });
    g.sample_size(10);
    g.bench_function("qpso-mpc paper 20 s, no disturbance", |b| {
        let mut ctrl = QpsoMpc::new(params.clone(), &nominal, settings.step, DEFAULT_TAU_MAX, 1)
            .expect("controller");
        b.iter(|| {
            ctrl.reset();
            black_box(run_cost(
                &nominal,
                &NoDisturbance,
                &mut ctrl,
                &traj,
                &settings,
            ))
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
