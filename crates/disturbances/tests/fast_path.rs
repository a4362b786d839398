//! The fast per-step evaluation (polynomial sine and 2^x over structure-of-arrays lanes, direct
//! grid indexing) against a straightforward reference evaluation with `f64::sin`/`f64::exp`,
//! over random states and times, for the whole set (current, waves with and without depth
//! attenuation, lumped uncertainty is checked in its unit tests).
//!
//! Stated tolerance (docs/disturbances.md, "Speed"): every wave-load component within
//! 1e-13 of its scale (ρgBLT·Σ A_i k_i e^{−k_i z} for X and Y, ρgBL(L²−B²)/24·Σ (A_i k_i
//! e^{−k_i z})² for N); the current exact to rounding (1e-15 m/s).

mod common;
use auv_core::Disturbance;
use auv_dynamics::RemusParams;
use common::snapshot;
use disturbances::{DisturbanceSpec, Preset, Realisation};
use proptest::prelude::*;

fn realise(preset: Preset, seed: u64, atten: bool, m: usize) -> (DisturbanceSpec, Realisation) {
    let mut spec = DisturbanceSpec::preset(preset, seed);
    spec.waves.depth_attenuation = atten;
    spec.waves.components = m;
    spec.waves.direction = 0.4;
    let run = spec
        .realise(&RemusParams::prestero(), 600.0)
        .expect("valid preset");
    (spec, run)
}

/// Reference X, Y, N of paper eqs. (4)–(5) with `f64::sin`/`exp`, and their scales.
fn reference_force(
    spec: &DisturbanceSpec,
    run: &Realisation,
    t: f64,
    pos: [f64; 3],
    psi: f64,
) -> ([f64; 3], [f64; 2]) {
    let w = &spec.waves;
    let waves = run.disturbance.waves().expect("waves on");
    let p = &run.plant;
    let (b, l) = (p.diameter, p.length);
    let (sb, cb) = w.direction.sin_cos();
    let xi = pos[0] * cb + pos[1] * sb;
    let (mut s1, mut s2, mut a1, mut a2) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..waves.len() {
        let k = waves.wavenumbers()[i];
        let arg = waves.frequencies()[i] * t - k * xi + waves.phases()[i];
        let att = if w.depth_attenuation {
            (-k * pos[2].max(0.0)).exp()
        } else {
            1.0
        };
        let amp = waves.amplitudes()[i] * k * att;
        let s = amp * arg.sin();
        s1 += s;
        s2 += s * s;
        a1 += amp;
        a2 += amp * amp;
    }
    let chi = w.direction - psi;
    let cxy = w.gain * p.rho * p.g * b * l * b;
    let cn = w.gain * p.rho * p.g * b * l * (l * l - b * b) / 24.0;
    (
        [
            cxy * chi.cos() * s1,
            -cxy * chi.sin() * s1,
            cn * (2.0 * chi).sin() * s2,
        ],
        [cxy * a1, cn * a2],
    )
}

fn check(preset: Preset, seed: u64, atten: bool, m: usize, t: f64, pos: [f64; 3], psi: f64) {
    let (spec, run) = realise(preset, seed, atten, m);
    let v = snapshot(pos, psi, [1.5, 0.1, 0.0, 0.0, 0.0, 0.05]);
    let env = run.disturbance.environment(t, &v);
    assert!(env.is_finite(), "t = {t}, pos = {pos:?}");
    let (r, scale) = reference_force(&spec, &run, t, pos, psi);
    let f = env.force;
    let tol = 1e-13;
    assert!(
        (f[0] - r[0]).abs() <= tol * scale[0],
        "X {} vs {} (t = {t})",
        f[0],
        r[0]
    );
    assert!(
        (f[1] - r[1]).abs() <= tol * scale[0],
        "Y {} vs {} (t = {t})",
        f[1],
        r[1]
    );
    assert!(
        (f[5] - r[2]).abs() <= tol * scale[1],
        "N {} vs {} (t = {t})",
        f[5],
        r[2]
    );
    assert_eq!((f[2], f[3], f[4]), (0.0, 0.0, 0.0));
    // Current: piecewise-linear interpolation of the realised grid, read back directly.
    let current = run.disturbance.current().expect("current on");
    let grid = current.samples().expect("stochastic current");
    let h = grid.step();
    let vals = grid.values();
    let s = (t * (1.0 / h)).clamp(0.0, (vals.len() - 1) as f64);
    let j = (s.floor() as usize).min(vals.len() - 2);
    let fr = s - j as f64;
    let (a, b) = (&vals[j], &vals[j + 1]);
    for (i, (a, b)) in a.iter().zip(b).take(3).enumerate() {
        let want = a + (b - a) * fr;
        assert!(
            (env.current[i] - want).abs() <= 1e-15,
            "current {i} at t = {t}"
        );
    }
    // The lumped term is bounded by d_max (its own tests check it against f64::sin).
    for (i, d) in spec.uncertainty.lumped_max.iter().enumerate() {
        assert!(env.acceleration[i].abs() <= *d);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    #[test]
    fn fast_path_matches_reference(
        seed in 0u64..500, t in 0.0..600.0f64, x in -2000.0..2000.0f64,
        y in -2000.0..2000.0f64, z in -2.0..60.0f64, psi in -7.0..7.0f64,
        atten in any::<bool>(), rough in any::<bool>(), m in 1usize..41,
    ) {
        let preset = if rough { Preset::Rough } else { Preset::Paper };
        check(preset, seed, atten, m, t, [x, y, z], psi);
    }
}

#[test]
fn fast_path_edges() {
    // Surface and above (no attenuation), grid ends, deep water (past the fast 2^x range:
    // the exact path), far field and huge times (past the fast sine's range: f64::sin).
    for &(t, pos) in &[
        (0.0, [0.0, 0.0, 0.0]),
        (600.0, [1.0, -1.0, -3.0]),
        (599.999, [5.0, 5.0, 250.0]),
        (123.4, [0.0, 0.0, 5000.0]),
        (17.0, [3e9, -2e9, 1.0]),
        (1e12, [0.0, 0.0, 2.0]),
        (1e15, [1e3, 1e3, 2.0]),
    ] {
        for atten in [false, true] {
            for m in [1, 2, 20, 30, 31] {
                check(Preset::Paper, 3, atten, m, t, pos, 0.3);
            }
        }
    }
}

#[test]
fn fast_path_is_bit_reproducible_across_threads() {
    let (_, run) = realise(Preset::Rough, 9, true, 30);
    let eval = |k: usize| {
        let t = k as f64 * 0.137;
        let v = snapshot([t, -0.5 * t, 2.0 + (0.01 * t).sin()], 0.02 * t, [1.5; 6]);
        disturbances::environment_columns(&run.disturbance.environment(t, &v)).map(f64::to_bits)
    };
    let serial: Vec<_> = (0..2000).map(eval).collect();
    let threaded: Vec<_> = std::thread::scope(|s| {
        let hs: Vec<_> = (0..4)
            .map(|c| s.spawn(move || (c * 500..(c + 1) * 500).map(eval).collect::<Vec<_>>()))
            .collect();
        hs.into_iter()
            .flat_map(|h| h.join().expect("thread"))
            .collect()
    });
    assert_eq!(serial, threaded);
}
