//! The lane-batched closed loop equals the one-run loop lane by lane, bit for bit: complete
//! runs, runs that leave the envelope, runs stopped at their bound, with a state-dependent
//! disturbance and a current, for both sampling modes and for a vehicle without the fused
//! kernel.

use auv_core::{
    ControlInput, ControlOutput, Controller, Disturbance, Environment, LaneController, Measurement,
    Reference, ReferencePoint, Tau, Vec3, VehicleSnapshot,
};
use auv_dynamics::{Remus, RemusParams};
use auv_sim::{
    BoundedRun, ClosedLoopSettings, CostBound, DisturbanceSampling, LaneCase, MpMode, Trajectory,
    run_closed_loop, run_closed_loop_bounded, run_closed_loop_lanes,
};
use auvlab_simd::{F64x4, Mask, Real};
use nalgebra::SVector;

/// A PD law on the earth-frame pose error, written once over the lane type: the one-run
/// controller is `LanePd<f64>`, the batch `LanePd<F64x4>`. Saturates per axis at 300.
#[derive(Clone, Copy)]
struct LanePd<T: Real> {
    kp: [T; 6],
    kd: [T; 6],
}

const LIMIT: f64 = 300.0;

impl<T: Real> LanePd<T> {
    fn step(
        &self,
        eta: &SVector<T, 6>,
        nu: &SVector<T, 6>,
        r: &ReferencePoint,
    ) -> (SVector<T, 6>, T::Mask) {
        let mut sat = T::Mask::splat(false);
        let tau = SVector::<T, 6>::from_fn(|j, _| {
            let raw = self.kp[j] * (T::splat(r.eta[j]) - eta[j]) - self.kd[j] * nu[j];
            sat = sat | raw.abs().gt(T::splat(LIMIT));
            raw.clamp(-LIMIT, LIMIT)
        });
        (tau, sat)
    }

    fn lane(&self, i: usize) -> LanePd<f64> {
        LanePd {
            kp: self.kp.map(|v| v.lane(i)),
            kd: self.kd.map(|v| v.lane(i)),
        }
    }
}

impl Controller for LanePd<f64> {
    fn control(&mut self, t: f64, m: &Measurement, reference: &dyn Reference) -> ControlOutput {
        let (tau, saturated) = self.step(&m.eta, &m.nu, &reference.at(t));
        ControlOutput {
            input: ControlInput::Generalized(tau),
            saturated,
        }
    }
    fn reset(&mut self) {}
    fn period(&self) -> f64 {
        0.01
    }
    fn name(&self) -> &str {
        "lane-pd"
    }
}

impl<T: Real> LaneController<T> for LanePd<T> {
    fn period(&self) -> f64 {
        0.01
    }
    fn control_lanes(
        &mut self,
        _t: f64,
        eta: &SVector<T, 6>,
        nu: &SVector<T, 6>,
        r: &ReferencePoint,
    ) -> (SVector<T, 6>, T::Mask) {
        self.step(eta, nu, r)
    }
}

/// A current that turns, and a force that depends on the state (so each lane gets its own).
struct Sea {
    current: bool,
}

impl Disturbance for Sea {
    fn environment(&self, t: f64, v: &VehicleSnapshot) -> Environment {
        let (current, current_rate) = if self.current {
            (
                Vec3::new(0.3 * (0.1 * t).cos(), 0.2 * (0.1 * t).sin(), 0.0),
                Vec3::new(-0.03 * (0.1 * t).sin(), 0.02 * (0.1 * t).cos(), 0.0),
            )
        } else {
            (Vec3::zeros(), Vec3::zeros())
        };
        Environment {
            force: Tau::new(
                5.0 * (0.7 * t + v.position.x).sin(),
                -3.0 * v.nu[1],
                2.0 * (v.position.z - 1.0),
                0.1 * v.rotation[(2, 1)],
                -0.5 * v.nu[4],
                1.5 * (0.3 * t).sin(),
            ),
            acceleration: SVector::<f64, 6>::new(0.0, 0.0, 0.001 * t.sin(), 0.0, 0.0, 0.0),
            current,
            current_rate,
        }
    }
}

/// Four controllers: a stiff one that saturates and completes, a soft one that leaves the
/// 85° pitch envelope after 7.6 s, one that turns pitch into a fast instability, and one
/// whose gain is NaN (a non-finite input at once).
fn controllers() -> LanePd<F64x4> {
    let gains = [
        (
            [400.0, 300.0, 500.0, 50.0, 200.0, 250.0],
            [90.0, 90.0, 90.0, 9.0, 40.0, 40.0],
        ),
        (
            [40.0, 40.0, 60.0, 5.0, 30.0, 30.0],
            [60.0, 60.0, 80.0, 4.0, 20.0, 20.0],
        ),
        (
            [40.0, 40.0, 60.0, 5.0, -900.0, 30.0],
            [60.0, 60.0, 80.0, 4.0, -50.0, 20.0],
        ),
        (
            [40.0, f64::NAN, 60.0, 5.0, 30.0, 30.0],
            [60.0, 60.0, 80.0, 4.0, 20.0, 20.0],
        ),
    ];
    LanePd {
        kp: std::array::from_fn(|j| F64x4::from_fn(|i| gains[i].0[j])),
        kd: std::array::from_fn(|j| F64x4::from_fn(|i| gains[i].1[j])),
    }
}

fn same(a: &BoundedRun, b: &BoundedRun) -> bool {
    match (a, b) {
        (BoundedRun::Complete(a), BoundedRun::Complete(b)) => {
            let (mut a, mut b) = (a.clone(), b.clone());
            a.wall_time_s = 0.0;
            b.wall_time_s = 0.0;
            format!("{a:?}") == format!("{b:?}")
        }
        _ => a == b,
    }
}

fn check(plant: &Remus, sea: &Sea, settings: &ClosedLoopSettings, bounds: [Option<f64>; 4]) {
    let reference = Trajectory::by_name("paper").unwrap();
    let batch = controllers();
    let lane_bounds: Vec<Option<CostBound>> = bounds
        .iter()
        .map(|b| b.map(CostBound::of_one_run))
        .collect();
    let case = LaneCase {
        plant,
        disturbance: sea,
        reference: &reference,
        settings,
    };
    let got = run_closed_loop_lanes(&case, &mut batch.clone(), &lane_bounds).unwrap();
    let mut kinds = Vec::new();
    for (i, got) in got.iter().enumerate() {
        let mut one = batch.lane(i);
        let want = match bounds[i] {
            None => BoundedRun::Complete(
                run_closed_loop(plant, sea, &mut one, &reference, settings, &mut ()).unwrap(),
            ),
            Some(b) => run_closed_loop_bounded(
                plant,
                sea,
                &mut one,
                &reference,
                settings,
                &CostBound::of_one_run(b),
            )
            .unwrap(),
        };
        assert!(same(got, &want), "lane {i}:\n{got:?}\nvs\n{want:?}");
        kinds.push(match got {
            BoundedRun::Complete(r) if r.diverged => "diverged",
            BoundedRun::Complete(_) => "complete",
            BoundedRun::Stopped { .. } => "stopped",
        });
    }
    // The cases the test means to cover do occur.
    assert_eq!(kinds[0], "complete", "{kinds:?}");
    let lane1 = if bounds[1] == Some(2.0) {
        "stopped"
    } else {
        "diverged"
    };
    assert_eq!(kinds[1], lane1, "{kinds:?}");
    assert_eq!(kinds[2], "diverged", "{kinds:?}");
    assert_eq!(kinds[3], "diverged", "{kinds:?}");
}

#[test]
fn lanes_equal_one_runs_bit_for_bit() {
    let reference = Trajectory::by_name("paper").unwrap();
    let base = ClosedLoopSettings::for_trajectory(&reference).with_duration(12.0);
    let plant = Remus::prestero();
    for current in [true, false] {
        for sampling in [
            DisturbanceSampling::HeldPerStep,
            DisturbanceSampling::PerStage,
        ] {
            let settings = base.with_sampling(sampling);
            check(&plant, &Sea { current }, &settings, [None; 4]);
            // Lane 1 stops at its bound; lane 0 runs free.
            check(
                &plant,
                &Sea { current },
                &settings,
                [None, Some(2.0), Some(1e9), None],
            );
        }
    }
}

/// The metrics accumulate in the lanes: each Mp definition (the literal one with a step
/// target where the offset one has none, so every branch of the accumulator runs), the
/// cost bound computed from it, bit for bit the one-run metrics.
#[test]
fn every_mp_definition_in_lanes_is_the_one_run_one() {
    let reference = Trajectory::by_name("paper").unwrap();
    let base = ClosedLoopSettings::for_trajectory(&reference).with_duration(12.0);
    let plant = Remus::prestero();
    let targets = [4.0, 0.0, -1.5, 0.0, 0.1, -0.3];
    for mp in [MpMode::Offset, MpMode::Literal, MpMode::Textbook] {
        let settings = base.with_mp(mp, targets);
        check(&plant, &Sea { current: true }, &settings, [None; 4]);
        check(
            &plant,
            &Sea { current: true },
            &settings,
            [None, Some(2.0), Some(1e9), None],
        );
    }
}

#[test]
fn a_vehicle_without_the_fused_kernel_steps_lane_by_lane() {
    let mut p = RemusParams::prestero();
    p.xg = 0.01;
    let plant = Remus::new(p).unwrap();
    let reference = Trajectory::by_name("paper").unwrap();
    let settings = ClosedLoopSettings::for_trajectory(&reference).with_duration(12.0);
    check(
        &plant,
        &Sea { current: true },
        &settings,
        [None, Some(2.0), None, None],
    );
}

#[test]
fn bad_batches_are_errors() {
    let reference = Trajectory::by_name("paper").unwrap();
    let settings = ClosedLoopSettings::for_trajectory(&reference).with_duration(1.0);
    let plant = Remus::prestero();
    let case = LaneCase {
        plant: &plant,
        disturbance: &Sea { current: false },
        reference: &reference,
        settings: &settings,
    };
    assert!(run_closed_loop_lanes(&case, &mut controllers(), &[None; 3]).is_err());
    let slow = settings.with_control_period(Some(0.02));
    let case = LaneCase {
        settings: &slow,
        ..case
    };
    assert!(run_closed_loop_lanes(&case, &mut controllers(), &[None; 4]).is_err());
}
