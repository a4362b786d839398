//! Cost of one RBF-network step (evaluate + adapt) as the adaptive SMC controller runs it,
//! per DOF and per control step: the factorised grid (2 `exp` per input) for a 2-D 5×5 grid
//! (the controller's default), a 3-D 5×5×5 grid and a 4-D 5×5×5×3 grid, against a
//! naive one-`exp`-per-node evaluation of the same 2-D and 3-D grids, in one group so the
//! ratios come from one run.

use criterion::{Criterion, criterion_group, criterion_main};
use rbf_network::{AdaptationLaw, GaussianGrid, RbfNetwork};
use std::hint::black_box;
use std::time::Duration;

/// A ring of slowly moving inputs (precomputed, so no `sin` in the timed loop), so that
/// successive calls see different `x` (no constant folding, realistic branch behaviour in
/// the nearest-centre search).
struct Inputs {
    xs: Vec<[f64; 4]>,
    i: usize,
}

impl Inputs {
    fn new() -> Self {
        let xs = (0..1024)
            .map(|j| {
                let t = j as f64 * 0.005;
                std::array::from_fn(|k| 0.9 * (t * (1.0 + 0.37 * k as f64)).sin())
            })
            .collect();
        Inputs { xs, i: 0 }
    }
    #[inline(always)]
    fn next(&mut self) -> [f64; 4] {
        self.i = (self.i + 1) & 1023;
        self.xs[self.i]
    }
}

fn bench(c: &mut Criterion) {
    let law = AdaptationLaw::default();
    let dt = 0.005;
    let mut g = c.benchmark_group("rbf");
    g.warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));

    // Calibration: one libm `exp` (the unit the naive evaluation pays per node).
    let mut inputs = Inputs::new();
    g.bench_function("one_exp", |b| {
        b.iter(|| (-black_box(inputs.next()[0])).exp())
    });

    for (name, specs) in [
        ("2d_5x5", vec![(-1.0, 1.0, 5, 0.5); 2]),
        ("3d_5x5x5", vec![(-1.0, 1.0, 5, 0.5); 3]),
        (
            "4d_5x5x5x3",
            vec![
                (-1.0, 1.0, 5, 0.5),
                (-1.0, 1.0, 5, 0.5),
                (-1.0, 1.0, 5, 0.5),
                (-1.0, 1.0, 3, 1.0),
            ],
        ),
    ] {
        let grid = GaussianGrid::from_specs(&specs).expect("grid");
        let d = grid.n_inputs();
        let mut net = RbfNetwork::new(grid).expect("net");
        let mut inputs = Inputs::new();
        g.bench_function(format!("evaluate_adapt_{name}"), |b| {
            b.iter(|| {
                let x = inputs.next();
                let y = net.evaluate(black_box(&x[..d])).expect("eval");
                net.adapt(black_box(0.1 - y), dt, &law).expect("adapt");
                y
            })
        });
        if d <= 3 {
            // Naive: one exp per node (the reference implementation), then the same update.
            let mut h = vec![0.0; net.n_nodes()];
            let mut w = vec![0.0; net.n_nodes()];
            let grid = net.basis().clone();
            g.bench_function(format!("naive_evaluate_adapt_{name}"), |b| {
                b.iter(|| {
                    let x = inputs.next();
                    grid.activations_direct(black_box(&x[..d]), &mut h)
                        .expect("eval");
                    let y: f64 = w.iter().zip(&h).map(|(w, h)| w * h).sum();
                    let gain = dt * law.gamma() * (0.1 - y);
                    let decay = 1.0 - dt * law.gamma() * law.sigma();
                    let mut n2 = 0.0;
                    for (w, h) in w.iter_mut().zip(&h) {
                        *w = decay * *w - gain * h;
                        n2 += *w * *w;
                    }
                    if n2 > law.w_max() * law.w_max() {
                        let s = law.w_max() / n2.sqrt();
                        w.iter_mut().for_each(|w| *w *= s);
                    }
                    y
                })
            });
        }
        let mut h = vec![0.0; net.n_nodes()];
        g.bench_function(format!("activations_only_{name}"), |b| {
            b.iter(|| {
                let x = inputs.next();
                net.activations(black_box(&x[..d]), &mut h).expect("eval");
                h[0]
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
