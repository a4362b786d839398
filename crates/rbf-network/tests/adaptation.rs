//! The adaptation law: sign (T1, `docs/controllers.md#tests-that-pin-the-law`), learning a
//! known function, the
//! projection bound and the leakage.

use rbf_network::{AdaptationLaw, GaussianGrid, RbfNetwork};

/// Outcome of test T1's closed loop.
struct T1 {
    f_hat: f64,
    s: f64,
    max_norm: f64,
}

/// T1: ẍ = f + a, f = 2 (unknown), x(0) = 0.5, x_d = 0, c = 1,
/// Q = −5s, γ = 20, σ = 1e-3, W_max = 50, 25-node network on x = [e, ė], dt = 0.005, 20 s.
/// Control (`docs/controllers.md#the-law-step-by-step`): a = ẍ_d + c·ė − f̂ − Q, e = x_d − x,
/// s = ė + c·e, so ṡ = Q + f̂ − f.
/// `sign = +1` is the law as implemented (Ŵ̇ = −γ s h); `−1` feeds −s (the wrong sign).
fn run_t1(sign: f64) -> T1 {
    let grid = GaussianGrid::uniform(2, -1.0, 1.0, 5, 0.5).unwrap();
    let mut net = RbfNetwork::new(grid).unwrap();
    let law = AdaptationLaw::new(20.0, 1e-3, 50.0).unwrap();
    let (f, c, dt) = (2.0, 1.0, 0.005);
    let (mut x, mut v) = (0.5f64, 0.0f64);
    let (mut f_hat, mut s, mut max_norm) = (0.0, 0.0, 0.0f64);
    for _ in 0..4000 {
        let (e, de) = (-x, -v);
        s = de + c * e;
        f_hat = net.evaluate(&[e, de]).unwrap();
        let q = -5.0 * s;
        let a = c * de - f_hat - q;
        net.adapt(sign * s, dt, &law).unwrap();
        max_norm = max_norm.max(net.weight_norm());
        // Zero-order hold: the plant's acceleration is constant over the step (exact).
        let acc = f + a;
        x += v * dt + 0.5 * acc * dt * dt;
        v += acc * dt;
    }
    // Estimate at the final state (after the last update).
    let f_end = net.evaluate(&[-x, -v]).unwrap();
    let _ = f_hat;
    T1 {
        f_hat: f_end,
        s,
        max_norm,
    }
}

#[test]
fn t1_adaptation_sign_learns_the_constant_force() {
    let r = run_t1(1.0);
    eprintln!(
        "T1: f̂(20 s) = {:.5}, s = {:e}, max ‖Ŵ‖ = {:.3}",
        r.f_hat, r.s, r.max_norm
    );
    assert!((r.f_hat - 2.0).abs() < 0.02, "f̂ = {}", r.f_hat);
    assert!(r.s.abs() < 1e-3, "s = {}", r.s);
    assert!(r.max_norm <= 50.0 + 1e-9);
}

#[test]
fn t1_opposite_sign_does_not_learn() {
    let r = run_t1(-1.0);
    eprintln!("T1 wrong sign: f̂(20 s) = {:.5}, s = {:e}", r.f_hat, r.s);
    assert!(
        (r.f_hat - 2.0).abs() > 1.0 || r.s.abs() > 1e-2,
        "f̂ = {}, s = {}",
        r.f_hat,
        r.s
    );
}

/// Online learning of f(x₁, x₂) = sin(πx₁/2)·cos(x₂) along a Lissajous trajectory covering
/// [−1, 1]², regression reading s = ŷ − y (LMS). The RMS error on a test grid falls from the
/// RMS of f (weights 0, ≈ 0.59) to under 5 % of it. γ = 2 (dt·γ = 0.02): a larger gain
/// (γ = 20) converges faster along the path but keeps a larger misadjustment off it (≈ 8 %),
/// because consecutive samples along a trajectory are strongly correlated.
#[test]
fn learns_a_smooth_function_along_a_trajectory() {
    let f = |x1: f64, x2: f64| (std::f64::consts::FRAC_PI_2 * x1).sin() * x2.cos();
    let grid = GaussianGrid::uniform(2, -1.0, 1.0, 7, 1.0 / 3.0).unwrap();
    let mut net = RbfNetwork::new(grid).unwrap();
    let law = AdaptationLaw::new(2.0, 1e-4, 50.0).unwrap();
    let mut h = vec![0.0; net.n_nodes()];
    let rms = |net: &RbfNetwork, h: &mut [f64]| {
        let mut acc = 0.0;
        let mut n = 0;
        for i in 0..=20 {
            for j in 0..=20 {
                let (x1, x2) = (-0.9 + 1.8 * i as f64 / 20.0, -0.9 + 1.8 * j as f64 / 20.0);
                let e = net.output(&[x1, x2], h).unwrap() - f(x1, x2);
                acc += e * e;
                n += 1;
            }
        }
        (acc / n as f64).sqrt()
    };
    let before = rms(&net, &mut h);
    let dt = 0.01;
    let mut checkpoints = Vec::new();
    for k in 0..40_000 {
        let t = k as f64 * dt;
        let x = [0.95 * (1.1 * t).sin(), 0.95 * (0.77 * t + 0.3).sin()];
        let y_hat = net.evaluate(&x).unwrap();
        net.adapt(y_hat - f(x[0], x[1]), dt, &law).unwrap();
        if k % 10_000 == 9_999 {
            checkpoints.push(rms(&net, &mut h));
        }
    }
    eprintln!("sin·cos RMS error: before {before:.4}, checkpoints {checkpoints:?}");
    let after = *checkpoints.last().unwrap();
    assert!(after < 0.05 * before, "before {before}, after {after}");
    assert!(after < 0.7 * checkpoints[0], "{checkpoints:?}");
}

#[test]
fn weights_stay_within_w_max_under_large_excitation() {
    let grid = GaussianGrid::uniform(3, -1.0, 1.0, 5, 0.5).unwrap();
    let mut net = RbfNetwork::new(grid).unwrap();
    let law = AdaptationLaw::new(500.0, 0.0, 3.0).unwrap();
    let mut hit = false;
    for k in 0..2000 {
        let t = k as f64 * 0.01;
        net.evaluate(&[t.sin(), (2.0 * t).cos(), 0.2]).unwrap();
        net.adapt(100.0 * (0.3 * t).sin().signum(), 0.01, &law)
            .unwrap();
        let n = net.weight_norm();
        assert!(n <= 3.0 * (1.0 + 1e-12), "‖W‖ = {n}");
        hit |= n > 3.0 * (1.0 - 1e-9);
    }
    assert!(hit, "the projection must have been active");
}

#[test]
fn leakage_shrinks_weights_without_excitation() {
    let grid = GaussianGrid::uniform(2, -1.0, 1.0, 5, 0.5).unwrap();
    let mut net = RbfNetwork::new(grid).unwrap();
    let w0: Vec<f64> = (0..25).map(|i| (i as f64 - 12.0) * 0.5).collect();
    net.set_weights(&w0).unwrap();
    let law = AdaptationLaw::new(20.0, 0.1, 1e3).unwrap();
    let dt = 0.01;
    net.evaluate(&[0.3, -0.4]).unwrap();
    let mut prev = net.weight_norm();
    for _ in 0..100 {
        net.adapt(0.0, dt, &law).unwrap();
        let n = net.weight_norm();
        assert!(n < prev);
        prev = n;
    }
    // Explicit Euler of Ŵ̇ = −γσŴ: Ŵ_k = (1 − dt·γ·σ)^k Ŵ₀.
    let factor = (1.0 - dt * 20.0 * 0.1f64).powi(100);
    for (w, w0) in net.weights().iter().zip(&w0) {
        assert!((w - factor * w0).abs() <= 1e-12 * w0.abs().max(1.0));
    }
    // σ = 0, s = 0: nothing moves; γ = 0: frozen whatever s is.
    let before = net.weights().to_vec();
    net.adapt(0.0, dt, &AdaptationLaw::new(20.0, 0.0, 1e3).unwrap())
        .unwrap();
    net.adapt(5.0, dt, &AdaptationLaw::new(0.0, 0.1, 1e3).unwrap())
        .unwrap();
    assert_eq!(net.weights(), &before[..]);
    net.reset();
    assert!(net.weights().iter().all(|&w| w == 0.0));
    assert!(net.last_activations().iter().all(|&h| h == 0.0));
}
