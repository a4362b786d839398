//! The embedded tuned defaults (ANS by IGWO, ANFSGA by GA) still reproduce the cost recorded
//! in their files on the case recorded beside it. If a change to the model, the disturbances,
//! a controller or the closed loop moves the cost, regenerate the file with its `command`.

use disturbances::Preset;
use experiments::{Case, Protocol};

fn check(controller: &str, text: &str) {
    let t: toml::Table = toml::from_str(text).unwrap();
    let s = &t["settings"];
    let preset: Option<Preset> = match s["disturbances"].as_str().unwrap() {
        "none" => None,
        p => Some(p.parse().unwrap()),
    };
    let seeds: Vec<u64> = match s.get("seeds") {
        Some(v) => v
            .as_array()
            .unwrap()
            .iter()
            .map(|k| k.as_integer().unwrap() as u64)
            .collect(),
        None => vec![s["seed"].as_integer().unwrap() as u64],
    };
    // The protocol recorded by `auvlab tune` (files written before it existed have none:
    // the defaults); the vehicle is the embedded default.
    let mut protocol = Protocol::default();
    if let Some(v) = s.get("prefilter") {
        protocol.prefilter = v.as_float().unwrap();
    }
    if let Some(v) = s.get("start") {
        protocol.start = v.as_str().unwrap().parse().unwrap();
    }
    if let Some(v) = s.get("mp") {
        protocol.mp = v.as_str().unwrap().parse().unwrap();
    }
    if let Some(v) = s.get("control_period") {
        protocol.control_period = Some(v.as_float().unwrap());
    }
    assert!(
        s.get("vehicle")
            .is_none_or(|v| v.as_str() == Some("prestero"))
    );
    let recorded = t["cost"].as_float().unwrap();
    let mut sum = 0.0;
    for &seed in &seeds {
        let trajectory = s["trajectory"].as_str().unwrap();
        let case = Case::standard_with(trajectory, preset, seed, &protocol).unwrap();
        assert_eq!(case.settings.duration, s["duration"].as_float().unwrap());
        // The defaults (None) are the embedded file itself.
        let now = case.evaluate(controller, None).unwrap();
        assert!(!now.diverged, "{controller}, seed {seed}");
        sum += now.cost();
    }
    let now = sum / seeds.len() as f64;
    assert!(
        (now - recorded).abs() <= 1e-9 * recorded,
        "{controller}: the embedded parameters now cost {now} on their tuning cases, the file \
         records {recorded}: regenerate it with {}",
        t["command"]
    );
    // And the tuned parameters beat the hand-set ones they started from on that case.
    let hand = t["tuning"]["hand_set_cost"].as_float().unwrap();
    assert!(
        recorded < hand,
        "{controller}: {recorded} vs hand-set {hand}"
    );
}

#[test]
fn ansigwo_defaults_reproduce_their_recorded_cost() {
    check("ans", smc_controller::params::TUNED_TOML);
}

#[test]
fn anfsga_defaults_reproduce_their_recorded_cost() {
    check("anfsga", baselines::anfsga::TUNED_TOML);
}
