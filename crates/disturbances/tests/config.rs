//! Presets, the `[disturbances]` TOML section, bad input, reproducibility and the all-off path.

mod common;
use auv_core::{Disturbance, Environment, NoDisturbance};
use auv_dynamics::sim::{DEFAULT_PITCH_LIMIT, RunTiming, simulate_open_loop};
use auv_dynamics::{Remus, RemusParams, VehicleState};
use common::snapshot;
use disturbances::{
    DisturbanceConfig, DisturbanceError, DisturbanceSet, DisturbanceSpec, Preset,
    uncertainty::perturbed_coefficients,
};

#[derive(serde::Deserialize)]
struct Scenario {
    disturbances: DisturbanceConfig,
}

fn parse(text: &str) -> Result<DisturbanceConfig, String> {
    toml::from_str::<Scenario>(text)
        .map(|s| s.disturbances)
        .map_err(|e| e.to_string())
}

fn nominal() -> RemusParams {
    RemusParams::prestero()
}

const EVERY_KEY: &str = r#"
[disturbances]
preset = "calm"
seed = 123
[disturbances.current]
enabled = true
mean_speed = 0.2
initial_speed = 0.1
speed_mu = 0.1
speed_noise = 0.02
speed_min = 0.05
speed_max = 0.5
mean_direction = 1.0
initial_direction = 1.1
direction_mu = 0.02
direction_noise = 0.03
direction_spread = 0.5
vertical_angle = 0.05
grid_step = 0.2
[disturbances.waves]
enabled = true
hs = 0.7
tp = 4.0
spectrum = "jonswap"
gamma = 2.0
components = 25
band_low = 0.6
band_high = 2.5
jitter = 0.1
direction = 0.5
depth_attenuation = false
phase = "encounter"
encounter_speed = 1.2
encounter_heading = 0.3
gain = 0.5
[disturbances.uncertainty]
enabled = true
hydro_percent = 15.0
rigid_percent = 3.0
corners = true
lumped_max = [0.01, 0.02, 0.03, 0.004, 0.005, 0.006]
lumped_omega_min = 0.1
lumped_omega_max = 0.9
lumped_tau = 2.0
grid_step = 0.1
"#;

#[test]
fn every_key_is_read_and_overrides_the_preset() {
    let spec = parse(EVERY_KEY).unwrap().resolve().unwrap();
    let c = &spec.current;
    assert_eq!(spec.seed, 123);
    assert_eq!(
        (
            c.mean_speed,
            c.initial_speed,
            c.speed_mu,
            c.speed_noise,
            c.speed_min,
            c.speed_max
        ),
        (0.2, Some(0.1), 0.1, 0.02, 0.05, 0.5)
    );
    assert_eq!(
        (
            c.mean_direction,
            c.initial_direction,
            c.direction_mu,
            c.direction_noise,
            c.direction_spread,
            c.vertical_angle,
            c.grid_step
        ),
        (1.0, Some(1.1), 0.02, 0.03, 0.5, 0.05, 0.2)
    );
    let w = &spec.waves;
    assert_eq!(
        (
            w.hs,
            w.tp,
            w.gamma,
            w.components,
            w.band_low,
            w.band_high,
            w.jitter
        ),
        (0.7, 4.0, 2.0, 25, 0.6, 2.5, 0.1)
    );
    assert_eq!(
        (w.spectrum, w.phase, w.depth_attenuation),
        (
            disturbances::Spectrum::Jonswap,
            disturbances::WavePhase::Encounter,
            false
        )
    );
    assert_eq!(
        (w.direction, w.encounter_speed, w.encounter_heading, w.gain),
        (0.5, 1.2, 0.3, 0.5)
    );
    let u = &spec.uncertainty;
    assert_eq!(
        (
            u.hydro_percent,
            u.rigid_percent,
            u.corners,
            u.lumped_tau,
            u.grid_step
        ),
        (15.0, 3.0, true, 2.0, 0.1)
    );
    assert_eq!(u.lumped_max, [0.01, 0.02, 0.03, 0.004, 0.005, 0.006]);
    assert_eq!((u.lumped_omega_min, u.lumped_omega_max), (0.1, 0.9));
    // Round trip through TOML.
    let cfg = parse(EVERY_KEY).unwrap();
    let text = toml::to_string(&cfg).unwrap();
    assert_eq!(toml::from_str::<DisturbanceConfig>(&text).unwrap(), cfg);
    let spec_text = toml::to_string(&spec).unwrap();
    assert_eq!(toml::from_str::<DisturbanceSpec>(&spec_text).unwrap(), spec);
}

#[test]
fn defaults_and_sub_table_presence() {
    let cfg = parse("[disturbances]\n").unwrap();
    assert_eq!((cfg.preset, cfg.seed), (Preset::None, 0));
    assert!(cfg.resolve().unwrap().is_off());
    // preset none + a sub-table: that component alone.
    let spec = parse("[disturbances]\n[disturbances.current]\nmean_speed = 0.4\n")
        .unwrap()
        .resolve()
        .unwrap();
    assert!(spec.current.enabled && !spec.waves.enabled && !spec.uncertainty.enabled);
    // A sub-table may also switch a component off.
    let spec = parse("[disturbances]\npreset = \"rough\"\n[disturbances.waves]\nenabled = false\n")
        .unwrap()
        .resolve()
        .unwrap();
    assert!(spec.current.enabled && !spec.waves.enabled && spec.uncertainty.enabled);
    assert_eq!("paper".parse::<Preset>().unwrap(), Preset::Paper);
    assert!("mild".parse::<Preset>().unwrap_err().contains("calm"));
}

#[test]
fn unknown_keys_and_presets_are_rejected() {
    for (text, word) in [
        ("[disturbances]\npreset = \"mild\"\n", "mild"),
        ("[disturbances]\nsede = 1\n", "sede"),
        ("[disturbances]\n[disturbances.waves]\nHs = 1.0\n", "Hs"),
        (
            "[disturbances]\n[disturbances.current]\nspeed = 1.0\n",
            "speed",
        ),
        (
            "[disturbances]\n[disturbances.uncertainty]\npercent = 1.0\n",
            "percent",
        ),
        ("[disturbances]\n[disturbances.wind]\nx = 1\n", "wind"),
    ] {
        let e = parse(text).unwrap_err();
        assert!(e.contains(word), "{text}: {e}");
    }
}

fn resolve_err(table: &str, body: &str) -> DisturbanceError {
    let text = format!("[disturbances]\npreset = \"paper\"\n[disturbances.{table}]\n{body}\n");
    parse(&text).unwrap().resolve().unwrap_err()
}

#[test]
fn bad_values_name_the_field() {
    let cases = [
        ("waves", "hs = -1.0", "disturbances.waves.hs", ">= 0"),
        ("waves", "tp = -2.0", "disturbances.waves.tp", "> 0"),
        ("waves", "tp = 0.0", "disturbances.waves.tp", "> 0"),
        (
            "waves",
            "components = 0",
            "disturbances.waves.components",
            "[1,",
        ),
        (
            "waves",
            "band_low = 3.0\nband_high = 2.0",
            "disturbances.waves.band_low",
            "<",
        ),
        ("waves", "gamma = 0.5", "disturbances.waves.gamma", "[1, 7]"),
        (
            "waves",
            "jitter = 0.5",
            "disturbances.waves.jitter",
            "[0, 0.5)",
        ),
        ("waves", "gain = -1.0", "disturbances.waves.gain", ">= 0"),
        ("waves", "hs = nan", "disturbances.waves.hs", ">= 0"),
        (
            "uncertainty",
            "hydro_percent = 100.0",
            "disturbances.uncertainty.hydro_percent",
            "[0, 100)",
        ),
        (
            "uncertainty",
            "rigid_percent = 150.0",
            "disturbances.uncertainty.rigid_percent",
            "[0, 100)",
        ),
        (
            "uncertainty",
            "hydro_percent = -1.0",
            "disturbances.uncertainty.hydro_percent",
            "[0, 100)",
        ),
        (
            "uncertainty",
            "lumped_max = [0.1, 0.1, -0.1, 0.0, 0.0, 0.0]",
            "disturbances.uncertainty.lumped_max[2]",
            ">= 0",
        ),
        (
            "uncertainty",
            "lumped_omega_min = 2.0",
            "disturbances.uncertainty.lumped_omega_min",
            "<=",
        ),
        (
            "uncertainty",
            "lumped_tau = 0.0",
            "disturbances.uncertainty.lumped_tau",
            "> 0",
        ),
        (
            "current",
            "speed_min = 0.5\nspeed_max = 0.2",
            "disturbances.current.speed_min",
            "<=",
        ),
        (
            "current",
            "speed_max = -0.2",
            "disturbances.current.speed_max",
            ">= 0",
        ),
        (
            "current",
            "mean_speed = 0.9",
            "disturbances.current.mean_speed",
            "[0, 0.6]",
        ),
        (
            "current",
            "initial_speed = 0.7",
            "disturbances.current.initial_speed",
            "[0, 0.6]",
        ),
        (
            "current",
            "speed_noise = -0.1",
            "disturbances.current.speed_noise",
            ">= 0",
        ),
        (
            "current",
            "direction_spread = 4.0",
            "disturbances.current.direction_spread",
            "[0, ",
        ),
        (
            "current",
            "grid_step = 0.0",
            "disturbances.current.grid_step",
            "> 0",
        ),
        (
            "current",
            "mean_direction = inf",
            "disturbances.current.mean_direction",
            "finite",
        ),
    ];
    for (table, body, field, rule) in cases {
        let e = resolve_err(table, body);
        assert_eq!(e.field(), Some(field), "{body}: {e}");
        let msg = e.to_string();
        assert!(msg.contains(field) && msg.contains(rule), "{body}: {msg}");
    }
    let msg = resolve_err("waves", "hs = -1.0").to_string();
    assert_eq!(msg, "disturbances.waves.hs must be >= 0 and finite, got -1");
}

#[test]
fn bad_horizon_and_vehicle_are_errors() {
    let spec = DisturbanceSpec::preset(Preset::Paper, 1);
    for h in [-1.0, f64::NAN, f64::INFINITY] {
        let e = spec.realise(&nominal(), h).unwrap_err();
        assert_eq!(e.field(), Some("horizon_s"), "{e}");
    }
    let e = spec.realise(&nominal(), 1e12).unwrap_err();
    assert!(e.to_string().contains("grid_step"), "{e}");
    let mut bad = nominal();
    bad.length = -1.0;
    assert!(matches!(
        spec.realise(&bad, 1.0),
        Err(DisturbanceError::Nominal(_))
    ));
}

#[test]
fn every_preset_realises_finite_disturbances() {
    for preset in Preset::ALL {
        let spec = DisturbanceConfig::from_preset(preset, 3).resolve().unwrap();
        let run = spec.realise(&nominal(), 100.0).unwrap();
        Remus::new(run.plant.clone()).unwrap();
        assert_eq!(run.disturbance.is_calm(), preset == Preset::None);
        for j in 0..400 {
            let t = j as f64 * 0.3 - 5.0; // also before 0 and after the horizon
            let v = snapshot(
                [t, -t, 2.0 + (t * 0.1).sin()],
                t * 0.05,
                [1.5, 0.1, 0.0, 0.0, 0.0, 0.05],
            );
            let env = run.disturbance.environment(t, &v);
            assert!(env.is_finite(), "{preset} t = {t}");
            let parts = run.disturbance.components(t, &v);
            let sum = parts.iter().fold(Environment::CALM, |a, (_, e)| a + *e);
            assert_eq!(sum, env);
            assert_eq!(
                run.disturbance.columns(t, &v).len(),
                DisturbanceSet::COLUMNS.len()
            );
        }
    }
}

#[test]
fn all_off_equals_the_undisturbed_model_exactly() {
    // Every way of switching everything off.
    let mut paper_off = DisturbanceSpec::preset(Preset::Paper, 9);
    paper_off.current.enabled = false;
    paper_off.waves.enabled = false;
    paper_off.uncertainty.enabled = false;
    let mut zeros = DisturbanceSpec::preset(Preset::Paper, 9);
    zeros.waves.enabled = false;
    zeros.current.enabled = false;
    zeros.uncertainty.hydro_percent = 0.0;
    zeros.uncertainty.rigid_percent = 0.0;
    zeros.uncertainty.lumped_max = [0.0; 6];
    let model = Remus::prestero();
    let x0 = VehicleState::new(
        auv_core::Eta::zeros(),
        auv_core::Nu::new(1.5, 0.0, 0.0, 0.0, 0.0, 0.0),
    );
    let input = model.actuators(0.1, -0.05);
    let timing = RunTiming {
        duration: 20.0,
        step: 0.01,
        output_interval: 0.1,
    };
    let reference = simulate_open_loop(
        &model,
        &NoDisturbance,
        &x0,
        &input,
        &timing,
        DEFAULT_PITCH_LIMIT,
    )
    .unwrap();
    for spec in [DisturbanceSpec::preset(Preset::None, 9), paper_off, zeros] {
        let run = spec.realise(&nominal(), 20.0).unwrap();
        assert_eq!(run.plant, nominal());
        assert!(run.disturbance.is_calm());
        assert_eq!(
            run.disturbance
                .environment(1.0, &snapshot([0.0; 3], 0.0, [0.0; 6])),
            Environment::CALM
        );
        let plant = Remus::new(run.plant).unwrap();
        let out = simulate_open_loop(
            &plant,
            &run.disturbance,
            &x0,
            &input,
            &timing,
            DEFAULT_PITCH_LIMIT,
        )
        .unwrap();
        assert_eq!(out, reference);
    }
}

#[test]
fn same_seed_bit_identical_different_seed_different() {
    let spec = |seed| DisturbanceSpec::preset(Preset::Rough, seed);
    let a = spec(4).realise(&nominal(), 30.0).unwrap();
    let b = spec(4).realise(&nominal(), 30.0).unwrap();
    let c = spec(5).realise(&nominal(), 30.0).unwrap();
    assert_eq!(a, b);
    assert_ne!(a.plant, c.plant);
    assert_ne!(
        a.disturbance.waves().unwrap().phases(),
        c.disturbance.waves().unwrap().phases()
    );
    assert_ne!(a.disturbance.current(), c.disturbance.current());
    assert_ne!(a.disturbance.lumped(), c.disturbance.lumped());
    for j in 0..300 {
        let t = j as f64 * 0.1;
        let v = snapshot([t, 0.0, 3.0], 0.2, [1.5, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let (ea, eb) = (a.disturbance.columns(t, &v), b.disturbance.columns(t, &v));
        assert!(ea.iter().zip(&eb).all(|(x, y)| x.to_bits() == y.to_bits()));
    }
}

#[test]
fn parametric_perturbation_respects_bounds_signs_and_definiteness() {
    let nom = nominal();
    let nom_fields: std::collections::HashMap<_, _> = nom.numeric_fields().into_iter().collect();
    let perturbed: std::collections::HashSet<_> = perturbed_coefficients().collect();
    for corners in [false, true] {
        for seed in 0..100 {
            let mut spec = DisturbanceSpec::preset(Preset::Rough, seed);
            spec.uncertainty.corners = corners;
            let (hp, rp) = (
                spec.uncertainty.hydro_percent / 100.0,
                spec.uncertainty.rigid_percent / 100.0,
            );
            let run = spec.realise(&nom, 1.0).unwrap();
            Remus::new(run.plant.clone()).expect("perturbed M_s stays positive definite");
            for (name, v) in run.plant.numeric_fields() {
                let v0 = nom_fields[name];
                if !perturbed.contains(name) {
                    assert_eq!(v, v0, "{name} must not be perturbed");
                    continue;
                }
                let bound = if ["mass", "ixx", "iyy", "izz", "zg"].contains(&name) {
                    rp
                } else {
                    hp
                };
                if v0 == 0.0 {
                    assert_eq!(v, 0.0);
                    continue;
                }
                let f = v / v0;
                assert!(f > 0.0, "{name} changed sign");
                assert!(
                    (f - 1.0).abs() <= bound * (1.0 + 1e-12),
                    "{name}: factor {f}"
                );
                if corners {
                    assert!(
                        ((f - 1.0).abs() - bound).abs() < 1e-12,
                        "{name}: corner factor {f}"
                    );
                }
            }
            // Symmetric added-mass pairs share one factor.
            let p = &run.plant;
            assert!((p.yrdot / nom.yrdot - p.nvdot / nom.nvdot).abs() < 1e-15);
            assert!((p.zqdot / nom.zqdot - p.mwdot / nom.mwdot).abs() < 1e-15);
        }
    }
}

#[test]
fn lumped_uncertainty_is_bounded_and_varies() {
    let spec = DisturbanceSpec::preset(Preset::Rough, 2);
    let lumped = spec
        .uncertainty
        .realise_lumped(
            200.0,
            &mut disturbances::component_rng(2, disturbances::STREAM_LUMPED),
        )
        .unwrap();
    let dmax = spec.uncertainty.lumped_max;
    let mut seen_max = [0.0f64; 6];
    let mut sum_sq = [0.0f64; 6];
    let n = 20_000;
    for j in 0..n {
        let d = lumped.acceleration(j as f64 * 0.01);
        for i in 0..6 {
            assert!(d[i].abs() <= dmax[i], "axis {i}: {} > {}", d[i], dmax[i]);
            seen_max[i] = seen_max[i].max(d[i].abs());
            sum_sq[i] += d[i] * d[i];
        }
    }
    for i in 0..6 {
        let rms = (sum_sq[i] / n as f64).sqrt();
        assert!(
            rms > 0.2 * dmax[i] && seen_max[i] > 0.6 * dmax[i],
            "axis {i}: rms {rms}, max {}",
            seen_max[i]
        );
    }
    for w in lumped.tone_frequencies() {
        assert!(
            (spec.uncertainty.lumped_omega_min..=spec.uncertainty.lumped_omega_max).contains(&w)
        );
    }
}
