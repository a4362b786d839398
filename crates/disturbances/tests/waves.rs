//! Wave spectrum sampling and the paper eqs. (4)–(5) loads.

mod common;
use auv_core::Disturbance;
use common::{mean_var, snapshot};
use disturbances::{
    DisturbanceSpec, Preset, STREAM_WAVES, Spectrum, WavePhase, WaveSpec, Waves, component_rng,
    spectral_density,
};
use proptest::prelude::*;

const RHO: f64 = 1030.0;
const G: f64 = 9.81;
const D: f64 = 0.191;
const L: f64 = 1.33;

fn spec(spectrum: Spectrum, m: usize) -> WaveSpec {
    let mut w = DisturbanceSpec::preset(Preset::Paper, 0).waves;
    w.spectrum = spectrum;
    w.components = m;
    w
}

fn realise(w: &WaveSpec, seed: u64) -> Waves {
    w.realise(D, L, D, RHO, G, &mut component_rng(seed, STREAM_WAVES))
}

/// Variance of the surface elevation at a fixed point over a record of `duration` s.
fn elevation_variance(w: &Waves, duration: f64, dt: f64) -> f64 {
    let n = (duration / dt) as usize;
    let z: Vec<f64> = (0..n)
        .map(|j| w.elevation(j as f64 * dt, 3.0, -2.0))
        .collect();
    mean_var(&z).1
}

#[test]
fn sampled_spectrum_reproduces_hs() {
    for (spectrum, m) in [
        (Spectrum::PiersonMoskowitz, 20),
        (Spectrum::PiersonMoskowitz, 30),
        (Spectrum::Jonswap, 20),
        (Spectrum::Jonswap, 30),
    ] {
        let mut worst: f64 = 0.0;
        for seed in 0..3 {
            let w = spec(spectrum, m);
            let waves = realise(&w, seed);
            let target = w.hs * w.hs / 16.0;
            let var = elevation_variance(&waves, 20_000.0, 0.2);
            let err = var / target - 1.0;
            worst = worst.max(err.abs());
            // The record variance converges to Σ A_i²/2 (the sampled spectrum's area).
            let area: f64 = waves.amplitudes().iter().map(|a| a * a / 2.0).sum();
            assert!(
                (var / area - 1.0).abs() < 0.02,
                "{spectrum:?} M={m}: record {var} vs Σ A²/2 {area}"
            );
        }
        println!(
            "{spectrum:?} M = {m}: worst |var/(Hs²/16) − 1| = {:.4}",
            worst
        );
        assert!(
            worst < 0.05,
            "{spectrum:?} M={m}: H_s variance error {worst}"
        );
    }
}

#[test]
fn spectrum_integrates_to_hs_and_peaks_at_tp() {
    let (hs, tp) = (0.5, 3.5);
    let wp = std::f64::consts::TAU / tp;
    for (spectrum, tol) in [
        (Spectrum::PiersonMoskowitz, 1e-3),
        (Spectrum::Jonswap, 0.03),
    ] {
        let n = 200_000;
        let (a, b) = (0.05 * wp, 40.0 * wp);
        let h = (b - a) / n as f64;
        let mut area = 0.0;
        let mut best = (0.0, 0.0);
        for j in 0..n {
            let w = a + (j as f64 + 0.5) * h;
            let s = spectral_density(spectrum, hs, tp, 3.3, w);
            area += s * h;
            if s > best.1 {
                best = (w, s);
            }
        }
        println!(
            "{spectrum:?}: ∫S/(Hs²/16) = {:.5}, peak at ω = {:.5} (ω_p = {wp:.5})",
            area / (hs * hs / 16.0),
            best.0
        );
        assert!(
            (area / (hs * hs / 16.0) - 1.0).abs() < tol,
            "{spectrum:?} area {area}"
        );
        assert!(
            (best.0 - wp).abs() < 2.0 * h,
            "{spectrum:?} peak {} vs {wp}",
            best.0
        );
    }
}

#[test]
fn sampled_components_peak_at_tp_with_deep_water_dispersion() {
    for spectrum in [Spectrum::PiersonMoskowitz, Spectrum::Jonswap] {
        let w = spec(spectrum, 20);
        let wp = w.peak_frequency();
        for seed in 0..5 {
            let waves = realise(&w, seed);
            let dw = waves.bin_width();
            let (imax, _) = waves
                .amplitudes()
                .iter()
                .enumerate()
                .fold((0, 0.0), |b, (i, &a)| if a > b.1 { (i, a) } else { b });
            let w_peak = waves.frequencies()[imax];
            assert!(
                (w_peak - wp).abs() <= dw,
                "{spectrum:?} seed {seed}: peak {w_peak} vs {wp}"
            );
            for (&om, &k) in waves.frequencies().iter().zip(waves.wavenumbers()) {
                assert!(om >= w.band_low * wp && om <= w.band_high * wp);
                // k = ω²/g, λ = 2π/k = 2πg/ω².
                assert!((k - om * om / G).abs() <= 1e-15 * k);
            }
            // Random phases in [0, 2π).
            assert!(
                waves
                    .phases()
                    .iter()
                    .all(|&p| (0.0..std::f64::consts::TAU).contains(&p))
            );
        }
    }
}

/// Reference implementation of paper eqs. (4)–(5) with `f64::sin`/`exp`.
fn reference_force(w: &WaveSpec, waves: &Waves, t: f64, pos: [f64; 3], psi: f64) -> [f64; 3] {
    let (sb, cb) = w.direction.sin_cos();
    let xi = pos[0] * cb + pos[1] * sb;
    let mut s1 = 0.0;
    let mut s2 = 0.0;
    for i in 0..waves.len() {
        let k = waves.wavenumbers()[i];
        let arg = waves.frequencies()[i] * t - k * xi + waves.phases()[i];
        let att = if w.depth_attenuation {
            (-k * pos[2].max(0.0)).exp()
        } else {
            1.0
        };
        let s = waves.amplitudes()[i] * k * arg.sin() * att;
        s1 += s;
        s2 += s * s;
    }
    let chi = w.direction - psi;
    let c = w.gain * RHO * G * D * L * D;
    [
        c * chi.cos() * s1,
        -c * chi.sin() * s1,
        w.gain * RHO * G * D * L * (L * L - D * D) / 24.0 * (2.0 * chi).sin() * s2,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn force_matches_reference_and_is_finite(
        seed in 0u64..1000, t in 0.0..5000.0f64, x in -500.0..500.0f64, y in -500.0..500.0f64,
        z in -1.0..50.0f64, psi in -7.0..7.0f64, atten in any::<bool>(), jonswap in any::<bool>(),
    ) {
        let mut w = spec(if jonswap { Spectrum::Jonswap } else { Spectrum::PiersonMoskowitz }, 20);
        w.depth_attenuation = atten;
        w.direction = 0.7;
        let waves = realise(&w, seed);
        let v = snapshot([x, y, z], psi, [1.5, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let env = waves.environment(t, &v);
        prop_assert!(env.is_finite());
        let f = env.force;
        prop_assert_eq!((f[2], f[3], f[4]), (0.0, 0.0, 0.0));
        let r = reference_force(&w, &waves, t, [x, y, z], psi);
        let scale = r[0].abs().max(r[1].abs()).max(1e-3);
        prop_assert!((f[0] - r[0]).abs() < 1e-11 * scale.max(1.0), "X {} vs {}", f[0], r[0]);
        prop_assert!((f[1] - r[1]).abs() < 1e-11 * scale.max(1.0), "Y {} vs {}", f[1], r[1]);
        prop_assert!((f[5] - r[2]).abs() < 1e-11 * r[2].abs().max(1e-3), "N {} vs {}", f[5], r[2]);
    }
}

#[test]
fn same_seed_is_bit_identical_and_seeds_differ() {
    let w = spec(Spectrum::Jonswap, 20);
    let a = realise(&w, 11);
    let b = realise(&w, 11);
    let c = realise(&w, 12);
    assert_eq!(a, b);
    assert_ne!(a.phases(), c.phases());
    let mut differs = false;
    for j in 0..500 {
        let t = j as f64 * 0.37;
        let v = snapshot([t, 0.3 * t, 2.0], 0.1 * t, [1.5, 0.0, 0.0, 0.0, 0.0, 0.1]);
        let (fa, fb, fc) = (a.force(t, &v), b.force(t, &v), c.force(t, &v));
        for i in 0..6 {
            assert_eq!(fa[i].to_bits(), fb[i].to_bits());
        }
        differs |= fa != fc;
    }
    assert!(differs);
}

#[test]
fn depth_attenuation_decays_each_component_exponentially() {
    let mut w = spec(Spectrum::PiersonMoskowitz, 1);
    w.depth_attenuation = true;
    let waves = realise(&w, 3);
    let k = waves.wavenumbers()[0];
    for &(t, z) in &[(0.3, 1.0), (7.1, 3.0), (100.0, 10.0)] {
        let top = waves.slope(t, &snapshot([1.0, 2.0, 0.0], 0.0, [0.0; 6]));
        let deep = waves.slope(t, &snapshot([1.0, 2.0, z], 0.0, [0.0; 6]));
        assert!((deep / top - (-k * z).exp()).abs() < 1e-13, "z = {z}");
        // Above the surface (z < 0) the slope is not amplified.
        let above = waves.slope(t, &snapshot([1.0, 2.0, -1.0], 0.0, [0.0; 6]));
        assert_eq!(above, top);
    }
}

#[test]
fn position_phase_equals_encounter_frequency_at_constant_velocity() {
    // A vehicle at speed U on heading ψ0 from the origin sees ϑ_i = (ω_i − k_i U cos χ) t + φ_i.
    let (u, psi0) = (1.5, 2.4);
    let mut pos = spec(Spectrum::PiersonMoskowitz, 20);
    pos.direction = 0.3;
    let mut enc = pos.clone();
    enc.phase = WavePhase::Encounter;
    enc.encounter_speed = u;
    enc.encounter_heading = psi0;
    let (a, b) = (realise(&pos, 5), realise(&enc, 5));
    // Head seas here (|χ| > 90°): ω_e = ω + k U |cos χ| > 0, so the absolute value is inactive.
    assert!((pos.direction - psi0).cos() < 0.0);
    for j in 0..200 {
        let t = j as f64 * 0.5;
        let v = snapshot(
            [u * t * psi0.cos(), u * t * psi0.sin(), 0.0],
            psi0,
            [u, 0.0, 0.0, 0.0, 0.0, 0.0],
        );
        let (fa, fb) = (a.force(t, &v), b.force(t, &v));
        assert!(
            (fa - fb).norm() < 1e-8 * (1.0 + fa.norm()),
            "t = {t}: {fa} vs {fb}"
        );
    }
}

#[test]
fn encounter_angle_geometry() {
    let w = spec(Spectrum::PiersonMoskowitz, 20);
    let waves = realise(&w, 1);
    let t = 12.3;
    // Following seas (χ = 0): no sway force, no yaw moment.
    let f = waves.force(t, &snapshot([0.0; 3], w.direction, [0.0; 6]));
    assert!(f[1].abs() < 1e-12 * f[0].abs().max(1.0) && f[5].abs() < 1e-12);
    // Beam seas (χ = ±90°): no surge force, no yaw moment (sin 2χ = 0).
    let f = waves.force(
        t,
        &snapshot(
            [0.0; 3],
            w.direction - std::f64::consts::FRAC_PI_2,
            [0.0; 6],
        ),
    );
    assert!(f[0].abs() < 1e-12 * f[1].abs().max(1.0) && f[5].abs() < 1e-12 * f[1].abs().max(1.0));
    // 45°: |X| = |Y| and N maximal, same sign as Σσ² (positive).
    let f = waves.force(
        t,
        &snapshot(
            [0.0; 3],
            w.direction - std::f64::consts::FRAC_PI_4,
            [0.0; 6],
        ),
    );
    assert!((f[0].abs() - f[1].abs()).abs() < 1e-9 * f[0].abs().max(1.0));
    assert!(f[5] >= 0.0);
}

#[test]
fn zero_hs_gives_zero_force() {
    let mut w = spec(Spectrum::PiersonMoskowitz, 20);
    w.hs = 0.0;
    let waves = realise(&w, 1);
    let f = waves.force(3.0, &snapshot([1.0, 1.0, 1.0], 0.5, [0.0; 6]));
    assert_eq!(f, auv_core::Tau::zeros());
}
