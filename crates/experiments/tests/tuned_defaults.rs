//! The embedded tuned defaults (ANS by IGWO, ANFSGA by GA) still reproduce the cost recorded
//! in their files on the case recorded beside it. If a change to the model, the disturbances,
//! a controller or the closed loop moves the cost, regenerate the file with its `command`.

mod common;

fn check(controller: &str, text: &str) {
    let t: toml::Table = toml::from_str(text).unwrap();
    let cases = common::recorded_cases(text);
    let recorded = t["cost"].as_float().unwrap();
    let mut sum = 0.0;
    for (seed, case) in &cases {
        // The defaults (None) are the embedded file itself.
        let now = case.evaluate(controller, None).unwrap();
        assert!(!now.diverged, "{controller}, seed {seed}");
        sum += now.cost();
    }
    let now = sum / cases.len() as f64;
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
