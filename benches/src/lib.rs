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

/// `n` encoded candidates of `space` (row-major), each the hand-set values' encoding moved
/// by up to ±`spread` of its coordinate's range, clipped into the box; seeded by `seed`
/// (a fixed, portable sequence).
pub fn population_near_defaults(
    space: &experiments::TunableSpace,
    n: usize,
    spread: f64,
    seed: u64,
) -> Vec<f64> {
    let start = space
        .encode(&space.hand_set)
        .expect("hand-set values encode");
    let bounds = space.encoded_bounds();
    let mut state = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    let mut unit = move || {
        // xorshift64*: enough for a bench population.
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut xs = Vec::with_capacity(n * start.len());
    for _ in 0..n {
        for (x, (lo, hi)) in start.iter().zip(&bounds) {
            let v = x + spread * (hi - lo) * (2.0 * unit() - 1.0);
            xs.push(v.clamp(*lo, *hi));
        }
    }
    xs
}

/// The ANS controllers of the encoded candidates `xs` (rows of `space`, the `ans` space) on
/// `case`: what a tuning evaluation builds for each candidate.
pub fn ans_controllers(
    case: &experiments::Case,
    space: &experiments::TunableSpace,
    xs: &[f64],
) -> Vec<smc_controller::AnsController> {
    xs.chunks_exact(space.dim())
        .map(|x| match space.decode(x).expect("decode") {
            experiments::controllers::ControllerParams::Ans(p) => {
                smc_controller::AnsController::new(
                    p,
                    smc_controller::AnsSettings::new(case.settings.control_period(), case.tau_max),
                    &case.nominal,
                )
                .expect("controller")
            }
            _ => panic!("ans_controllers: the candidates of another space"),
        })
        .collect()
}

/// The ANFSGA controllers of the encoded candidates `xs` (rows of `space`, the `anfsga`
/// space) on `case`: what a tuning evaluation builds for each candidate.
pub fn anfsga_controllers(
    case: &experiments::Case,
    space: &experiments::TunableSpace,
    xs: &[f64],
) -> Vec<baselines::anfsga::AnfsgaController> {
    use baselines::anfsga::{AnfsgaController, AnfsgaSettings};
    xs.chunks_exact(space.dim())
        .map(|x| match space.decode(x).expect("decode") {
            experiments::controllers::ControllerParams::Anfsga(p) => AnfsgaController::new(
                p,
                AnfsgaSettings::new(case.settings.control_period(), case.tau_max),
                &case.nominal,
            )
            .expect("controller"),
            _ => panic!("anfsga_controllers: the candidates of another space"),
        })
        .collect()
}
