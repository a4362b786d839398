//! Property tests of the basis and the network: bounds, the recurrence against direct
//! per-node `exp`, the analytic gradient against central finite differences, robustness far
//! outside the grid, and one-step error reduction of the adaptation law.

use proptest::prelude::*;
use rbf_network::{AdaptationLaw, Basis, GaussianGrid, RbfNetwork, ScatteredGaussians};

/// A random grid: 1–4 inputs, 1–7 centres per axis on a random interval, width 0.2–1.5.
fn grid_strategy() -> impl Strategy<Value = GaussianGrid> {
    prop::collection::vec((-1.0f64..0.0, 0.1f64..1.0, 1usize..8, 0.2f64..1.5), 1..5).prop_map(
        |axes| {
            let specs: Vec<_> = axes
                .into_iter()
                .map(|(lo, len, n, b)| (lo, lo + len, n, b))
                .collect();
            GaussianGrid::from_specs(&specs).expect("valid grid")
        },
    )
}

/// A grid plus an input near it (within one unit outside the centre range) and weights.
fn case_strategy(margin: f64) -> impl Strategy<Value = (GaussianGrid, Vec<f64>, Vec<f64>)> {
    grid_strategy().prop_flat_map(move |g| {
        let xs: Vec<_> = g
            .axes()
            .iter()
            .map(|a| (a.lo() - margin)..(a.hi() + margin))
            .collect();
        let w = prop::collection::vec(-5.0f64..5.0, g.n_nodes());
        (Just(g), xs, w)
    })
}

fn close(a: f64, b: f64, rel: f64, abs: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()) + abs
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn activations_in_unit_interval_and_output_bounded_by_l1((g, x, w) in case_strategy(1.0)) {
        let mut net = RbfNetwork::new(g).unwrap();
        net.set_weights(&w).unwrap();
        let y = net.evaluate(&x).unwrap();
        for &h in net.last_activations() {
            prop_assert!(h > 0.0 && h <= 1.0, "h = {h}");
        }
        let l1: f64 = w.iter().map(|v| v.abs()).sum();
        prop_assert!(y.abs() <= l1 * (1.0 + 1e-12), "|y| = {} > ‖W‖₁ = {l1}", y.abs());
    }

    #[test]
    fn recurrence_matches_direct_exp((g, x, _w) in case_strategy(3.0)) {
        let m = g.n_nodes();
        let (mut fast, mut direct) = (vec![0.0; m], vec![0.0; m]);
        g.activations(&x, &mut fast).unwrap();
        g.activations_direct(&x, &mut direct).unwrap();
        for (i, (&a, &b)) in fast.iter().zip(&direct).enumerate() {
            prop_assert!(close(a, b, 1e-12, 1e-300), "node {i}: {a:e} vs {b:e}");
        }
    }

    /// Long axes (up to 25 centres) and narrow widths: the recurrence runs up to 24 steps.
    #[test]
    fn recurrence_accurate_on_long_axes(
        n in 2usize..26, b in 0.05f64..2.0, x in -3.0f64..3.0, y in -3.0f64..3.0
    ) {
        let g = GaussianGrid::from_specs(&[(-1.0, 1.0, n, b), (-2.0, 0.5, 3, 0.7)]).unwrap();
        let m = g.n_nodes();
        let (mut fast, mut direct) = (vec![0.0; m], vec![0.0; m]);
        g.activations(&[x, y], &mut fast).unwrap();
        g.activations_direct(&[x, y], &mut direct).unwrap();
        for (i, (&a, &d)) in fast.iter().zip(&direct).enumerate() {
            prop_assert!(close(a, d, 1e-12, 1e-300), "node {i}: {a:e} vs {d:e}");
        }
    }

    #[test]
    fn gradient_matches_central_differences((g, x, w) in case_strategy(1.0)) {
        let d = g.n_inputs();
        let mut net = RbfNetwork::new(g).unwrap();
        net.set_weights(&w).unwrap();
        let mut grad = vec![0.0; d];
        let y = net.gradient(&x, &mut grad).unwrap();
        prop_assert!(close(y, net.evaluate(&x).unwrap(), 1e-15, 0.0));
        let scale: f64 = w.iter().map(|v| v.abs()).sum::<f64>() / 0.04; // ~ ‖W‖₁ / b_min²
        for k in 0..d {
            let step = 1e-5;
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[k] += step;
            xm[k] -= step;
            let fd = (net.evaluate(&xp).unwrap() - net.evaluate(&xm).unwrap()) / (2.0 * step);
            prop_assert!(close(grad[k], fd, 1e-6, 1e-8 * scale), "d{k}: {} vs {fd}", grad[k]);
        }
    }

    #[test]
    fn finite_far_outside_the_grid(
        (g, _x, w) in case_strategy(0.0),
        far in prop::collection::vec(prop_oneof![-1e3f64..-10.0, 10.0f64..1e3, Just(1e3), Just(-1e3), Just(1e300), Just(-1e300)], 4)
    ) {
        let d = g.n_inputs();
        let x = &far[..d];
        let mut net = RbfNetwork::new(g).unwrap();
        net.set_weights(&w).unwrap();
        let mut grad = vec![0.0; d];
        let y = net.gradient(x, &mut grad).unwrap();
        prop_assert!(y.is_finite());
        prop_assert!(grad.iter().all(|v| v.is_finite()), "{grad:?}");
        prop_assert!(net.last_activations().iter().all(|h| h.is_finite() && (0.0..=1.0).contains(h)));
        net.adapt(1e3, 0.01, &AdaptationLaw::default()).unwrap();
        prop_assert!(net.weights().iter().all(|v| v.is_finite()));
    }

    /// With σ = 0 and s = ŷ − y (regression reading), one step changes the error at the same
    /// input to e·(1 − dt·γ·‖h‖²): it shrinks whenever 0 < dt·γ·‖h‖² < 2.
    #[test]
    fn one_adapt_step_reduces_the_error_at_the_sample(
        (g, x, w) in case_strategy(0.5), target in -3.0f64..3.0
    ) {
        let mut net = RbfNetwork::new(g).unwrap();
        net.set_weights(&w).unwrap();
        let law = AdaptationLaw::new(1.0, 0.0, f64::INFINITY).unwrap();
        let e0 = net.evaluate(&x).unwrap() - target;
        let hh: f64 = net.last_activations().iter().map(|h| h * h).sum();
        let dt = 1.0 / hh; // dt·γ·‖h‖² = 1: the error is removed in one step
        net.adapt(e0, 0.5 * dt, &law).unwrap();
        let e1 = net.evaluate(&x).unwrap() - target;
        prop_assert!(close(e1, 0.5 * e0, 1e-9, 1e-12), "{e1} vs {}", 0.5 * e0);
    }

    #[test]
    fn projection_keeps_weights_in_the_ball(
        (g, x, _w) in case_strategy(0.5),
        s in prop::collection::vec(-1e4f64..1e4, 1..40),
        w_max in 0.1f64..100.0,
    ) {
        let mut net = RbfNetwork::new(g).unwrap();
        let law = AdaptationLaw::new(50.0, 1e-3, w_max).unwrap();
        for &sk in &s {
            net.evaluate(&x).unwrap();
            net.adapt(sk, 0.01, &law).unwrap();
            prop_assert!(net.weight_norm() <= w_max * (1.0 + 1e-12));
        }
    }

    /// Arbitrary-centre basis with the grid's centres reproduces the grid (equal widths).
    #[test]
    fn scattered_equals_grid_with_same_centres(
        n1 in 1usize..6, n2 in 1usize..6, b in 0.2f64..1.5, x in -2.0f64..2.0, y in -2.0f64..2.0
    ) {
        let g = GaussianGrid::from_specs(&[(-1.0, 1.0, n1, b), (-0.5, 2.0, n2, b)]).unwrap();
        let mut centres = Vec::new();
        for i in 0..g.n_nodes() {
            let mut c = vec![0.0; 2];
            g.node_centre(i, &mut c).unwrap();
            centres.push(c);
        }
        let s = ScatteredGaussians::new(&centres, &[b]).unwrap();
        let m = g.n_nodes();
        let (mut a, mut c) = (vec![0.0; m], vec![0.0; m]);
        g.activations(&[x, y], &mut a).unwrap();
        s.activations(&[x, y], &mut c).unwrap();
        for (p, q) in a.iter().zip(&c) {
            prop_assert!(close(*p, *q, 1e-12, 1e-300));
        }
        // and the arbitrary-centre gradient against finite differences
        let w: Vec<f64> = (0..m).map(|i| (i as f64 * 0.7).sin()).collect();
        let mut net = RbfNetwork::with_centres(&centres, &[b]).unwrap();
        net.set_weights(&w).unwrap();
        let mut grad = [0.0; 2];
        net.gradient(&[x, y], &mut grad).unwrap();
        let step = 1e-5;
        let fdx = (net.evaluate(&[x + step, y]).unwrap() - net.evaluate(&[x - step, y]).unwrap()) / (2.0 * step);
        let fdy = (net.evaluate(&[x, y + step]).unwrap() - net.evaluate(&[x, y - step]).unwrap()) / (2.0 * step);
        prop_assert!(close(grad[0], fdx, 1e-6, 1e-7 * m as f64 / (b * b)));
        prop_assert!(close(grad[1], fdy, 1e-6, 1e-7 * m as f64 / (b * b)));
        prop_assert_eq!(net.basis().n_nodes(), m);
    }
}

/// Worst relative error of the recurrence over a dense sweep (reported in docs/rbf-network.md).
#[test]
fn recurrence_worst_case_sweep() {
    let mut worst: f64 = 0.0;
    for &(n, b) in &[(5usize, 0.5f64), (11, 0.2), (21, 0.1), (25, 1.0), (7, 3.0)] {
        let g = GaussianGrid::from_specs(&[(-1.0, 1.0, n, b)]).unwrap();
        let (mut fast, mut direct) = (vec![0.0; n], vec![0.0; n]);
        for k in 0..=4000 {
            let x = -3.0 + 6.0 * k as f64 / 4000.0;
            g.activations(&[x], &mut fast).unwrap();
            g.activations_direct(&[x], &mut direct).unwrap();
            for (&a, &d) in fast.iter().zip(&direct) {
                if d > 1e-300 {
                    worst = worst.max((a - d).abs() / d);
                }
            }
        }
    }
    eprintln!("recurrence worst relative error vs direct exp: {worst:e}");
    assert!(worst < 1e-12, "{worst:e}");
}
