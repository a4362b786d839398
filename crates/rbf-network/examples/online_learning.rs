//! Online learning with an RBF network, two ways:
//!
//! 1. regression (LMS reading, `s = ŷ − y`) of `f(x₁, x₂) = sin(x₁)·cos(x₂)` sampled along a
//!    trajectory, and
//! 2. the sliding-mode reading (the sign test T1, `docs/controllers.md#tests-that-pin-the-law`):
//!    a double integrator `ẍ = f + a`
//!    with an unknown constant force `f = 2`, where the network learns `f̂ → f` from the
//!    sliding variable `s = ė + c·e` alone.
//!
//! Run with `cargo run -p rbf-network --example online_learning`.

use rbf_network::{AdaptationLaw, Error, GaussianGrid, RbfNetwork};

fn main() -> Result<(), Error> {
    // 1. Regression on a 7 × 7 grid over [−1.5, 1.5]².
    let f = |x: &[f64; 2]| x[0].sin() * x[1].cos();
    let mut net = RbfNetwork::new(GaussianGrid::uniform(2, -1.5, 1.5, 7, 0.5)?)?;
    let law = AdaptationLaw::new(2.0, 1e-4, 50.0)?; // dt·γ = 0.02: averages along the path
    let dt = 0.01;
    let probe = [0.7, -0.4];
    let mut h = vec![0.0; net.n_nodes()];
    for k in 0..=30_000 {
        let t = k as f64 * dt;
        let x = [1.4 * (1.1 * t).sin(), 1.4 * (0.77 * t + 0.3).sin()];
        let y_hat = net.evaluate(&x)?;
        net.adapt(y_hat - f(&x), dt, &law)?;
        if k % 5_000 == 0 {
            let e = net.output(&probe, &mut h)? - f(&probe);
            println!(
                "t = {t:6.1} s   error at {probe:?}: {e:+.5}   ‖Ŵ‖ = {:.3}",
                net.weight_norm()
            );
        }
    }
    let mut grad = [0.0; 2];
    let y = net.gradient(&probe, &mut grad)?;
    let exact = [
        probe[0].cos() * probe[1].cos(),
        -probe[0].sin() * probe[1].sin(),
    ];
    println!(
        "ŷ = {y:.4} (f = {:.4}), ∇ŷ = {grad:.3?} (∇f = {exact:.3?})",
        f(&probe)
    );

    // 2. T1: learn an unknown constant force inside a sliding-mode loop.
    let mut net = RbfNetwork::new(GaussianGrid::uniform(2, -1.0, 1.0, 5, 0.5)?)?;
    let law = AdaptationLaw::default(); // γ = 20, σ = 1e-3, W_max = 50
    let (force, c, dt) = (2.0, 1.0, 0.005);
    let (mut x, mut v) = (0.5f64, 0.0f64);
    for k in 0..=4000 {
        let (e, de) = (-x, -v); // e = x_d − x with x_d = 0
        let s = de + c * e;
        let f_hat = net.evaluate(&[e, de])?;
        let a = c * de - f_hat + 5.0 * s; // v = ẍ_d + cė − f̂ − Q, Q = −5s
        net.adapt(s, dt, &law)?; // Ŵ̇ = −γ(s·h + σŴ)
        if k % 800 == 0 {
            println!(
                "t = {:5.1} s   s = {s:+.2e}   f̂ = {f_hat:.4}",
                k as f64 * dt
            );
        }
        let acc = force + a;
        x += v * dt + 0.5 * acc * dt * dt;
        v += acc * dt;
    }
    Ok(())
}
