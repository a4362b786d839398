//! Support shared by this crate's integration tests.

use disturbances::Preset;
use experiments::{Case, Protocol};

/// The cases a tuned-defaults file (as `auvlab tune` writes it) records under `[settings]`,
/// one per tuning seed (`seeds`, or the single `seed`), with the recorded protocol (files
/// written before the protocol existed have none: the defaults). The vehicle must be the
/// embedded default and the duration the trajectory's default; both are asserted.
pub fn recorded_cases(text: &str) -> Vec<(u64, Case)> {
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
    let trajectory = s["trajectory"].as_str().unwrap();
    seeds
        .into_iter()
        .map(|seed| {
            let case = Case::standard_with(trajectory, preset, seed, &protocol).unwrap();
            assert_eq!(case.settings.duration, s["duration"].as_float().unwrap());
            (seed, case)
        })
        .collect()
}
