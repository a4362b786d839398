//! Parameter schedules and statistical properties of the update rules.

use metaheuristics::benchmarks::Benchmark;
use metaheuristics::rng::Rng;
use metaheuristics::*;

fn schedule<S: Solver + Clone>(
    solver: S,
    t_max: usize,
    read: impl Fn(&S::State) -> f64,
) -> Vec<f64> {
    let p = Benchmark::by_name("shifted-sphere", 3).unwrap();
    let mut ex = Executor::new(&p, solver, 6).budget(Budget::Iterations(t_max));
    let mut run = ex.start().unwrap();
    let mut v = Vec::new();
    while run.step() {
        v.push(read(run.state()));
    }
    v
}

#[test]
fn gwo_a_decreases_linearly_from_2_to_0() {
    let t = 50;
    let a = schedule(Gwo::default(), t, |s| s.a);
    assert_eq!(a.len(), t);
    assert!(a.windows(2).all(|w| w[1] < w[0]));
    assert!((a[0] - 2.0 * (1.0 - 1.0 / t as f64)).abs() < 1e-15);
    assert_eq!(*a.last().unwrap(), 0.0);
    let step = a[0] - a[1];
    assert!(
        a.windows(2).all(|w| ((w[0] - w[1]) - step).abs() < 1e-12),
        "not linear"
    );
}

#[test]
fn hgwo_sa_temperature_cools_geometrically() {
    let tau = schedule(
        HgwoSa {
            t0: Some(3.0),
            ..HgwoSa::default()
        },
        20,
        |s| s.temperature,
    );
    for (k, v) in tau.iter().enumerate() {
        let want = 3.0 * 0.95f64.powi(k as i32);
        assert!(
            (v - want).abs() < 1e-12 * want,
            "t = {}: {v} vs {want}",
            k + 1
        );
    }
}

#[test]
fn pso_qpso_goa_sma_schedules_hit_their_endpoints() {
    let t = 40;
    let w = schedule(Pso::default(), t, |s| s.w);
    assert!(w.windows(2).all(|x| x[1] < x[0]));
    assert!((w[t - 1] - Pso::default().w_min).abs() < 1e-15);
    let beta = schedule(Qpso::default(), t, |s| s.beta);
    assert!(beta.windows(2).all(|x| x[1] < x[0]));
    assert!((beta[t - 1] - Qpso::default().beta_end).abs() < 1e-15);
    assert!(beta[0] < Qpso::default().beta_start && beta[0] > Qpso::default().beta_end);
    let c = schedule(Goa::default(), t, |s| s.c);
    assert!(c.windows(2).all(|x| x[1] < x[0]));
    assert!((c[t - 1] - Goa::default().c_min).abs() < 1e-15);
    let ab = schedule(Sma::default(), t, |s| s.ab.0);
    let b = schedule(Sma::default(), t, |s| s.ab.1);
    assert!(ab.windows(2).all(|x| x[1] < x[0]) && b.windows(2).all(|x| x[1] < x[0]));
    assert_eq!((ab[t - 1], b[t - 1]), (0.0, 0.0));
    assert!(ab.iter().all(|v| v.is_finite()));
}

#[test]
fn sma_weights_are_in_range_and_have_the_right_mean() {
    let n = 25;
    let d = 4;
    let l2 = 2f64.log10();
    let mut rng = Rng::seed_from_u64(8);
    let mut order = Vec::new();
    let mut w = vec![0.0; n * d];
    let mut sum_worst = 0.0;
    let reps = 4000;
    for rep in 0..reps {
        let f: Vec<f64> = (0..n).map(|_| rng.range(0.0, 10.0) + rep as f64).collect();
        sma_weights(&f, d, &mut order, &mut w, &mut rng);
        let best = argmin(&f);
        let worst = (0..n).max_by(|&a, &b| f[a].total_cmp(&f[b])).unwrap();
        for i in 0..n {
            let rank = order.iter().position(|&j| j == i).unwrap();
            for k in 0..d {
                let v = w[i * d + k];
                assert!(
                    (1.0 - l2..=1.0 + l2).contains(&v),
                    "weight {v} out of range"
                );
                if 2 * (rank + 1) <= n {
                    assert!(v >= 1.0)
                } else {
                    assert!(v <= 1.0)
                }
            }
        }
        // ρ = 0 for the best agent: its weights are exactly 1.
        assert!(w[best * d..(best + 1) * d].iter().all(|&v| v == 1.0));
        sum_worst += w[worst * d..(worst + 1) * d].iter().sum::<f64>();
    }
    // Worst agent: ρ = 1, W = 1 − r·log10 2, r ~ U(0,1): mean 1 − log10(2)/2, sd log10(2)/√12.
    let m = (reps * d) as f64;
    let mean = sum_worst / m;
    let se = l2 / 12f64.sqrt() / m.sqrt();
    assert!((mean - (1.0 - l2 / 2.0)).abs() < 5.0 * se, "mean {mean}");
    // Degenerate population (all costs equal): finite weights, all equal to 1 or below.
    let f = vec![2.5; n];
    sma_weights(&f, d, &mut order, &mut w, &mut rng);
    assert!(w.iter().all(|v| v.is_finite() && (v - 1.0).abs() < 1e-12));
    // Infinite costs (NaN mapped to +∞) keep weights finite.
    let mut f: Vec<f64> = (0..n).map(|i| i as f64).collect();
    f[3] = f64::INFINITY;
    sma_weights(&f, d, &mut order, &mut w, &mut rng);
    assert!(w.iter().all(|v| v.is_finite()));
}

#[test]
fn gwo_coefficients_are_uniform_on_their_ranges() {
    // With all three leaders at L and the wolf at X = L, the move is
    // Y = L − mean_L(A_L)·|C_L − 1|·L per component; with L = 1 the components of
    // (L − Y) are a(2r−1)|2r'−1| averaged over three leaders: zero mean, and
    // E[(a(2r−1)|2r'−1|)²] = a²/3 · 1/3, so Var(Y) = a²/27.
    let p = FnProblem::new(Bounds::uniform(1, -10.0, 10.0).unwrap(), |x: &[f64]| {
        x[0] * x[0]
    });
    let solver = Gwo::default();
    let n = 4000;
    let mut ex = Executor::new(&p, solver, n)
        .budget(Budget::Iterations(2))
        .initial_positions(vec![vec![1.0]; n]);
    let mut run = ex.start().unwrap();
    run.step();
    let a = run.state().a;
    let ys: Vec<f64> = (0..n).map(|i| run.state().pop.row(i)[0]).collect();
    let mean = ys.iter().sum::<f64>() / n as f64;
    let var = ys.iter().map(|y| (y - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    let want = a * a / 27.0;
    let se_mean = (want / n as f64).sqrt();
    assert!((mean - 1.0).abs() < 5.0 * se_mean, "mean {mean}");
    assert!((var / want - 1.0).abs() < 0.15, "variance {var} vs {want}");
}

#[test]
fn benchmarks_are_zero_at_their_optima() {
    for name in Benchmark::names() {
        for d in [2, 7, 30] {
            let b = Benchmark::by_name(&name, d).unwrap();
            let x = b.optimum_position();
            assert!(b.bounds().contains(&x), "{name}: optimum outside the box");
            let v = b.cost(&x);
            assert!(v.abs() < 1e-9, "{name} D={d}: f(x*) = {v}");
            // Every component moved by 0.7: some |z_k| ≥ 0.7 even after a rotation, which
            // also leaves the flat plateau of the step function.
            let y: Vec<f64> = x.iter().map(|v| v + 0.7).collect();
            assert!(b.cost(&y) > v, "{name}: x* is not better than a neighbour");
        }
    }
}
