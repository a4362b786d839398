//! The hot paths allocate nothing: a counting global allocator around one RK4 step and one
//! derivative of each state form.
#![allow(unsafe_code)] // a GlobalAlloc wrapper is unsafe by definition; it only counts.

use auv_core::{Dynamics, Eta, Nu, Rk4};
use auv_dynamics::{EulerForm, QuaternionForm, Remus, VehicleState};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    // Per thread: the tests run in parallel, and one test's set-up must not count as an
    // allocation inside another's measured loop.
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

/// Allocations made so far by the calling thread.
fn allocations() -> usize {
    ALLOCS.with(Cell::get)
}

// SAFETY: forwards every call to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn rk4_steps_do_not_allocate() {
    let model = Remus::prestero();
    let input = model.actuators(0.1, -0.05);
    let s = VehicleState::new(
        Eta::new(0.0, 0.0, 1.0, 0.1, -0.2, 0.3),
        Nu::new(1.5, 0.1, 0.0, 0.1, 0.0, 0.1),
    );
    let (mut xe, mut xq) = (s.to_euler_vector(), s.to_quaternion_vector());
    let rk4 = Rk4::new(0.01).unwrap();
    let before = allocations();
    for k in 0..100 {
        let t = k as f64 * 0.01;
        xe = rk4.step(&EulerForm(&model), t, &xe, &input);
        xq = rk4.step(&QuaternionForm(&model), t, &xq, &input);
        let _ = EulerForm(&model).derivative(t, &xe, &input);
    }
    let after = allocations();
    assert!(xe.iter().chain(xq.iter()).all(|v| v.is_finite()));
    assert_eq!(after - before, 0, "allocations inside RK4 steps");
}

#[test]
fn closed_loop_hot_paths_do_not_allocate() {
    use auv_core::{ControlInput, Environment, Measurement, Tau, Vec3};
    let model = Remus::prestero();
    let form = QuaternionForm(&model);
    let traj = experiments::Trajectory::by_name("paper").unwrap();
    let mut ans =
        experiments::controllers::build("ans", None, &model, 0.01, experiments::DEFAULT_TAU_MAX)
            .unwrap();
    let env = Environment {
        current: Vec3::new(0.2, 0.1, 0.0),
        ..Environment::CALM
    };
    let mut x = VehicleState::new(Eta::zeros(), Nu::zeros()).to_quaternion_vector();
    let before = allocations();
    for k in 0..100 {
        let t = k as f64 * 0.01;
        let s = VehicleState::from_quaternion_vector(&x, None);
        let m = Measurement {
            eta: s.eta,
            nu: s.nu,
        };
        let out = ans.control(t, &m, &traj);
        let tau = match out.input {
            ControlInput::Generalized(t) => t,
            _ => Tau::zeros(),
        };
        x = form.rk4_step_held(0.01, &x, &ControlInput::Generalized(tau), &env);
    }
    let after = allocations();
    assert!(x.iter().all(|v| v.is_finite()));
    assert_eq!(
        after - before,
        0,
        "allocations in the ANS step or the held RK4 step"
    );
}

/// Records the calling thread's allocation count at the first and the last sample of a run
/// (without allocating itself).
#[derive(Default)]
struct AllocationProbe {
    first: Option<usize>,
    last: usize,
    rows: usize,
}

impl experiments::Observer for AllocationProbe {
    fn observe(&mut self, _row: &experiments::TraceRow) {
        let now = allocations();
        self.first.get_or_insert(now);
        self.last = now;
        self.rows += 1;
    }
}

/// The whole closed loop, step by step, allocates nothing: `run_closed_loop` on the paper's
/// case with the disturbed plant of the `paper` preset (current, waves, lumped uncertainty,
/// perturbed parameters) under both disturbance samplings, for the ANS controller, the two
/// fuzzy sliding-mode baselines and the computed-torque yardstick. Counted between the first
/// and the last sample (the set-up and the result are outside).
#[test]
fn closed_loop_runs_do_not_allocate_per_step() {
    use disturbances::{DisturbanceConfig, Preset};
    use experiments::{ClosedLoopSettings, DisturbanceSampling, Trajectory, run_closed_loop};
    let nominal = Remus::prestero();
    let traj = Trajectory::by_name("paper").unwrap();
    let base = ClosedLoopSettings::for_trajectory(&traj).with_duration(3.0);
    let real = DisturbanceConfig::from_preset(Preset::Paper, 1)
        .resolve()
        .unwrap()
        .realise(nominal.params(), base.duration)
        .unwrap();
    let plant = Remus::new(real.plant.clone()).unwrap();
    for name in ["ans", "anfsga", "anfsmc", "ctc"] {
        for sampling in [
            DisturbanceSampling::HeldPerStep,
            DisturbanceSampling::PerStage,
        ] {
            let s = base.with_sampling(sampling);
            let mut c = experiments::controllers::build(
                name,
                None,
                &nominal,
                s.step,
                experiments::DEFAULT_TAU_MAX,
            )
            .unwrap();
            let mut probe = AllocationProbe::default();
            let r = run_closed_loop(&plant, &real.disturbance, c.as_mut(), &traj, &s, &mut probe)
                .unwrap();
            assert!(!r.diverged, "{name}: {:?}", r.reason);
            assert_eq!(probe.rows, r.steps + 1, "{name}");
            assert_eq!(
                probe.last - probe.first.unwrap(),
                0,
                "{name} ({sampling:?}): allocations inside the closed loop's steps"
            );
        }
    }
}

/// The allocations of one lane batch of four candidates near the defaults of `controller`
/// over `duration` s of the paper's case (the `paper` preset, held per step), built, packed
/// and run by `batch` (building and packing allocate the same whatever the duration); every
/// lane must complete.
fn batch_allocations(
    controller: &str,
    duration: f64,
    batch: impl Fn(&experiments::Case, &[f64]) -> Vec<experiments::BoundedRun>,
) -> usize {
    use auvlab_simd::{F64x4, Real};
    let mut case =
        experiments::Case::standard("paper", Some(disturbances::Preset::Paper), 101).unwrap();
    case.settings = case.settings.with_duration(duration);
    let space = experiments::TunableSpace::of(controller).unwrap();
    let xs = auvlab_benches::population_near_defaults(&space, F64x4::LANES, 0.05, 5);
    let before = allocations();
    let runs = batch(&case, &xs);
    let after = allocations();
    for r in &runs {
        let experiments::BoundedRun::Complete(r) = r else {
            panic!("no bound was given")
        };
        assert!(!r.diverged, "{:?}", r.reason);
    }
    after - before
}

/// A lane batch allocates only when it starts and when a lane ends, never per step: four
/// ANS candidates in the lanes of `Case::run_ans_lanes` and four ANFSGA candidates in those
/// of `Case::run_anfsga_lanes` make the same number of allocations over 2 s as over 6 s of
/// the paper's case.
#[test]
fn lane_batches_do_not_allocate_per_step() {
    use auvlab_simd::F64x4;
    use baselines::anfsga::{AnfsgaController, AnfsgaLanes};
    use smc_controller::{AnsController, AnsLanes};
    let space = |name| experiments::TunableSpace::of(name).unwrap();
    let ans = |duration| {
        batch_allocations("ans", duration, |case, xs| {
            let controllers = auvlab_benches::ans_controllers(case, &space("ans"), xs);
            let refs: Vec<&AnsController> = controllers.iter().collect();
            let mut lanes = AnsLanes::<F64x4>::new(&refs).unwrap();
            case.run_ans_lanes(&mut lanes, &[None; 4]).unwrap()
        })
    };
    let anfsga = |duration| {
        batch_allocations("anfsga", duration, |case, xs| {
            let controllers = auvlab_benches::anfsga_controllers(case, &space("anfsga"), xs);
            let refs: Vec<&AnfsgaController> = controllers.iter().collect();
            let mut lanes = AnfsgaLanes::<F64x4>::new(&refs).unwrap();
            case.run_anfsga_lanes(&mut lanes, &[None; 4]).unwrap()
        })
    };
    for (name, count) in [("ANS", &ans as &dyn Fn(f64) -> usize), ("ANFSGA", &anfsga)] {
        // A first batch builds what a process caches (ANFSGA's rule bases).
        count(1.0);
        let (short, long) = (count(2.0), count(6.0));
        assert_eq!(
            short, long,
            "{name}: allocations grow with the number of steps: {short} over 2 s, {long} over 6 s"
        );
    }
}
