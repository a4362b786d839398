//! Criterion benchmarks of auvlab hot paths (see `benches/`) and the fixtures they share.
//!
//! The fixtures panic on failure (`expect`): they build fixed, valid set-ups, and a bench
//! that cannot build its set-up has nothing to measure.

use auv_core::{Controller, Disturbance, Eta, Measurement, Nu};
use auv_dynamics::{Remus, RemusParams};
use disturbances::{DisturbanceConfig, Preset, Realisation, WaveOverrides};
use experiments::{ClosedLoopSettings, Trajectory, run_closed_loop};

/// Case 1's set-up (paper eqs. (59)–(61)): the nominal REMUS, the `paper` trajectory and
/// its closed-loop settings.
pub fn paper_case() -> (Remus, Trajectory, ClosedLoopSettings) {
    let traj = Trajectory::by_name("paper").expect("trajectory");
    let settings = ClosedLoopSettings::for_trajectory(&traj);
    (Remus::prestero(), traj, settings)
}

/// The `paper` disturbance preset with seed 7, its wave settings overridden by `waves`,
/// realised for the vehicle `params` over `horizon` seconds.
pub fn paper_disturbance(
    params: &RemusParams,
    horizon: f64,
    waves: Option<WaveOverrides>,
) -> Realisation {
    let mut config = DisturbanceConfig::from_preset(Preset::Paper, 7);
    if waves.is_some() {
        config.waves = waves;
    }
    config
        .resolve()
        .expect("valid preset")
        .realise(params, horizon)
        .expect("realisation")
}

/// A measurement off the reference, for one-step benches: η = (3, 1, 0.8 m; 0.9, 0.7,
/// 0.8 rad), ν = (1, 0.5, 0.1 m/s; 0.1, 0.05, 0.02 rad/s).
pub fn off_reference_measurement() -> Measurement {
    Measurement {
        eta: Eta::new(3.0, 1.0, 0.8, 0.9, 0.7, 0.8),
        nu: Nu::new(1.0, 0.5, 0.1, 0.1, 0.05, 0.02),
    }
}

/// The cost J (paper eq. (58)) of one closed-loop run of `controller` on `plant` under
/// `disturbance` along `traj`, without an observer.
pub fn run_cost<D, C>(
    plant: &Remus,
    disturbance: &D,
    controller: &mut C,
    traj: &Trajectory,
    settings: &ClosedLoopSettings,
) -> f64
where
    D: Disturbance + ?Sized,
    C: Controller + ?Sized,
{
    run_closed_loop(plant, disturbance, controller, traj, settings, &mut ())
        .expect("run")
        .metrics
        .cost
}
