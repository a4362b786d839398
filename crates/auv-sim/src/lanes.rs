//! The closed loop of several runs at once, one per lane of a lane type
//! ([`auvlab_simd::Real`]: `F64x4` holds four runs).
//!
//! A batch runs `T::LANES` controllers (a [`LaneController`]: four candidates of a tuning
//! population, say) on the same case: the same plant, disturbance, reference and settings.
//! Per step it does what [`crate::run_closed_loop`] does for each run, in the same order
//! (module docs of [`crate::closed_loop`]), and each lane's result is bit for bit the one-run
//! result of its controller:
//!
//! * the controller's step and the RK4 step of the plant are one call over the lanes (the
//!   model, the integrator and the controller are written once over the lane type; at
//!   `T = f64` that code is the one-run path);
//! * the metrics and the cost bound accumulate in the lanes ([`MetricsAccumulator`] over the
//!   lane type: the one-run accumulator is the same code at `T = f64`);
//! * measuring (Euler angles from the quaternion, unwrapped), the tracking error and the
//!   envelope are per lane, with the one-run functions (they call `atan2` and `asin`, and
//!   each lane stops on its own);
//! * the disturbance held per step is one call over the lanes
//!   ([`Disturbance::environment_lanes`]: each lane's environment at its own state); sampled
//!   per RK4 stage, the plant step is the one-run step lane by lane.
//!
//! A lane that leaves the envelope or reaches its bound stops: its result is fixed there
//! (the failure penalty, or the bound's "at least"), its state is reset to the initial one
//! so that its arithmetic stays finite, and the batch goes on until its last lane stops.
//! Where the fused kernel does not apply (a vehicle without lateral symmetry, or lanes that
//! disagree on whether a current acts), the plant step falls back to the one-run step lane
//! by lane; the results are the same.

use crate::SimError;
use crate::closed_loop::{
    BoundedRun, ClosedLoopSettings, CostBound, DisturbanceSampling, FAIL_PITCH,
    FAIL_POSITION_ERROR, RunResult, failure_cost, preflight_period,
};
use crate::metrics::MetricsAccumulator;
use auv_core::kinematics::rotation_from_quaternion;
use auv_core::tracking_error;
use auv_core::{
    ControlInput, Disturbance, Disturbed, Environment, LaneController, Reference, Tau,
    VehicleSnapshot,
};
use auv_dynamics::forms::{Vec13, sin_pitch};
use auv_dynamics::{QuaternionForm, Remus, VehicleState};
use auvlab_simd::{Mask, Real};
use nalgebra::{SVector, Vector3, Vector4};

/// The widest lane type a batch takes (its per-lane buffers live on the stack).
pub const MAX_LANES: usize = 8;

/// What [`run_closed_loop_lanes`] needs besides the lanes' controller: the case, shared by
/// every lane.
#[derive(Clone, Copy)]
pub struct LaneCase<'a, D: Disturbance> {
    /// The simulated vehicle (its own input limits apply after the controller's).
    pub plant: &'a Remus,
    /// The disturbance.
    pub disturbance: &'a D,
    /// The reference.
    pub reference: &'a dyn Reference,
    /// The loop settings.
    pub settings: &'a ClosedLoopSettings,
}

/// One lane's bookkeeping: everything the one-run loop keeps that is not lane arithmetic.
struct LaneState {
    state: VehicleState,
    /// The lane's integrator state after the last step (read out of the lanes once, for the
    /// envelope checks and the next measurement).
    x: Vec13,
    /// `None` while the lane runs.
    end: Option<BoundedRun>,
    stop: Option<(f64, String)>,
    steps: usize,
    tau: Tau,
}

/// Runs `T::LANES` closed loops of one case at once (module docs): lane `i` runs the lane
/// `i` of `controller` with the cost bound `bounds[i]` (`None`: no bound, the lane runs to
/// its end as [`crate::run_closed_loop`] does). Returns one result per lane:
/// [`BoundedRun::Complete`] with the one-run [`RunResult`] bit for bit (its wall time is the
/// batch's), or [`BoundedRun::Stopped`] where the lane's bound was reached, exactly as
/// [`crate::run_closed_loop_bounded`] returns it.
///
/// Errors are bad settings only: `bounds.len() != T::LANES`, the settings' checks, or a
/// controller period that differs from the control period.
///
/// `#[inline(always)]`: a caller compiles it into its own AVX2 build (`auvlab_simd`).
#[inline(always)]
pub fn run_closed_loop_lanes<T, D, C>(
    case: &LaneCase<'_, D>,
    controller: &mut C,
    bounds: &[Option<CostBound>],
) -> Result<Vec<BoundedRun>, SimError>
where
    T: Real,
    D: Disturbance,
    C: LaneController<T> + ?Sized,
{
    let start = std::time::Instant::now();
    let LaneCase {
        plant,
        disturbance,
        reference,
        settings,
    } = *case;
    if T::LANES > MAX_LANES {
        return Err(SimError::invalid(
            "lanes",
            T::LANES as f64,
            format!("at most {MAX_LANES} lanes"),
        ));
    }
    if bounds.len() != T::LANES {
        return Err(SimError::invalid(
            "bounds",
            bounds.len() as f64,
            format!("one per lane ({})", T::LANES),
        ));
    }
    let (n, hold, rk4, acc0) = preflight_period(controller.period(), settings)?;
    let h = settings.step;
    let form = QuaternionForm(plant);
    let sin_limit = FAIL_PITCH.sin();
    let tau_max = plant.limits().tau_max;
    let x0: Vec13 = settings.initial.to_quaternion_vector();
    let mut x: SVector<T, 13> = x0.map(T::splat);
    let mut lanes: Vec<LaneState> = (0..T::LANES)
        .map(|_| LaneState {
            state: settings.initial,
            x: x0,
            end: None,
            stop: None,
            steps: 0,
            tau: Tau::zeros(),
        })
        .collect();
    // Every lane's metrics, accumulated in the lanes (a lane that ended pushes zeros that
    // nothing reads: its result was taken when it ended).
    let mut acc = MetricsAccumulator::<T>::splat(&acc0);
    let any_bound = bounds.iter().any(Option::is_some);
    let mut held_tau = SVector::<T, 6>::zeros();
    let mut held_sat = T::Mask::splat(false);
    for k in 0..=n {
        let t = k as f64 * h;
        let r = reference.at(t);
        // (`from` an array: `zeros()` goes through nalgebra's generic iterators, which are
        // not inlined into the AVX2 build.)
        let mut eta = SVector::<T, 6>::from([T::zero(); 6]);
        let mut nu = SVector::<T, 6>::from([T::zero(); 6]);
        let mut err = SVector::<T, 6>::from([T::zero(); 6]);
        for (i, l) in lanes.iter_mut().enumerate() {
            if l.end.is_some() {
                continue;
            }
            if k > 0 {
                l.state = VehicleState::from_quaternion_vector(&l.x, Some(&l.state));
            }
            let e = tracking_error(&r.eta, &l.state.eta);
            let pos_err = e.fixed_rows::<3>(0).norm();
            if pos_err > FAIL_POSITION_ERROR {
                l.stop = Some((
                    t,
                    format!("position error {pos_err:.3} m exceeds {FAIL_POSITION_ERROR} m"),
                ));
                l.end = Some(finish(l, &acc.lane(i), settings, n, h));
                continue;
            }
            for j in 0..6 {
                err[j].set_lane(i, e[j]);
                eta[j].set_lane(i, l.state.eta[j]);
                nu[j].set_lane(i, l.state.nu[j]);
            }
        }
        acc.push_sample_lanes(&err, &eta);
        let lower_bounds =
            (any_bound && k % CostBound::CHECK_EVERY == 0).then(|| acc.cost_lower_bound_lanes());
        for (i, l) in lanes.iter_mut().enumerate() {
            if l.end.is_some() {
                continue;
            }
            if let (Some(b), Some(lb)) = (&bounds[i], lower_bounds)
                && let Some(lower_bound) = b.reached(lb.lane(i))
            {
                l.end = Some(BoundedRun::Stopped {
                    lower_bound,
                    t,
                    steps: l.steps,
                });
                continue;
            }
            if k == n {
                l.end = Some(finish(l, &acc.lane(i), settings, n, h));
            }
        }
        if lanes.iter().all(|l| l.end.is_some()) {
            break;
        }
        if k % hold == 0 {
            (held_tau, held_sat) = controller.control_lanes(t, &eta, &nu, &r);
        }
        // The plant's own limits apply at every step (a generalised force: a clamp per axis).
        let mut applied = held_tau;
        for j in 0..6 {
            applied[j] = held_tau[j].clamp(-tau_max[j], tau_max[j]);
        }
        for (i, l) in lanes.iter_mut().enumerate() {
            if l.end.is_some() {
                continue;
            }
            let tau = lane_of(&applied, i);
            if !tau.iter().all(|v| v.is_finite()) {
                l.stop = Some((t, "the controller returned a non-finite input".into()));
                l.end = Some(finish(l, &acc.lane(i), settings, n, h));
                continue;
            }
            l.tau = tau;
        }
        acc.push_control_lanes(&applied, held_sat);
        let running: [bool; MAX_LANES] =
            std::array::from_fn(|i| i < T::LANES && lanes[i].end.is_none());
        x = match settings.sampling {
            DisturbanceSampling::HeldPerStep => {
                // The snapshot `QuaternionForm::snapshot` takes, in lanes.
                let q = Vector4::new(x[9], x[10], x[11], x[12]);
                let snapshot = VehicleSnapshot {
                    position: Vector3::new(x[6], x[7], x[8]),
                    rotation: rotation_from_quaternion(&q),
                    nu: x.fixed_rows::<6>(0).into_owned(),
                };
                let env = disturbance.environment_lanes(t, &snapshot);
                held_step(&form, h, &x, &applied, &env, &running)
            }
            DisturbanceSampling::PerStage => {
                let plant_d = Disturbed::new(&form, disturbance);
                let mut next = x;
                for i in (0..T::LANES).filter(|&i| running[i]) {
                    let xi = lane_of(&x, i);
                    let input = ControlInput::Generalized(lanes[i].tau);
                    let xn = rk4.step(&plant_d, t, &xi, &input);
                    for j in 0..13 {
                        next[j].set_lane(i, xn[j]);
                    }
                }
                next
            }
        };
        let t_next = (k + 1) as f64 * h;
        for (i, l) in lanes.iter_mut().enumerate() {
            if l.end.is_some() {
                continue;
            }
            l.steps += 1;
            l.x = lane_of(&x, i);
            let xi = &l.x;
            let stop = if !xi.iter().all(|v| v.is_finite()) {
                Some("the vehicle state became non-finite".to_string())
            } else {
                let sin_theta = sin_pitch(xi);
                (sin_theta.abs() >= sin_limit).then(|| {
                    format!(
                        "pitch |theta| = {:.2} deg reached the 85 deg envelope",
                        sin_theta.clamp(-1.0, 1.0).asin().abs().to_degrees()
                    )
                })
            };
            if let Some(why) = stop {
                l.stop = Some((t_next, why));
                l.end = Some(finish(l, &acc.lane(i), settings, n, h));
            }
        }
        // A stopped lane restarts from the initial state: its arithmetic stays finite and
        // cheap, and nothing reads it.
        for (i, l) in lanes.iter().enumerate() {
            if l.end.is_some() {
                for j in 0..13 {
                    x[j].set_lane(i, x0[j]);
                }
            }
        }
    }
    let wall = start.elapsed().as_secs_f64();
    Ok(lanes
        .into_iter()
        .map(|l| match l.end.expect("every lane ends by the last step") {
            BoundedRun::Complete(mut r) => {
                r.wall_time_s = wall;
                BoundedRun::Complete(r)
            }
            stopped => stopped,
        })
        .collect())
}

/// The plant step of every running lane under its held environment: the fused lane step
/// when every running lane agrees on whether a current acts and the vehicle has the fused
/// kernel, else the one-run step lane by lane. Either way each lane gets the bits of
/// [`QuaternionForm::rk4_step_held`].
#[inline(always)]
fn held_step<T: Real>(
    form: &QuaternionForm<'_>,
    h: f64,
    x: &SVector<T, 13>,
    applied: &SVector<T, 6>,
    env: &Environment<T>,
    running: &[bool; MAX_LANES],
) -> SVector<T, 13> {
    // `rk4_step_held`'s test, lane by lane.
    let has = |i: usize| {
        (0..3).any(|j| env.current[j].lane(i) != 0.0 || env.current_rate[j].lane(i) != 0.0)
    };
    let live = || (0..T::LANES).filter(|&i| running[i]);
    if let Some(has_current) = live().next().map(has)
        && live().all(|i| has(i) == has_current)
    {
        // rk4_step_held's forcing: the plant-saturated force (saturating it again changes
        // nothing) plus the external force.
        let forcing = applied + env.force;
        if let Some(next) = form.rk4_step_forced(h, x, &forcing, env, has_current) {
            return next;
        }
    }
    let mut next = *x;
    for i in live() {
        let xi = lane_of(x, i);
        let tau = lane_of(applied, i);
        let xn = form.rk4_step_held(h, &xi, &ControlInput::Generalized(tau), &env.lane(i));
        for j in 0..13 {
            next[j].set_lane(i, xn[j]);
        }
    }
    next
}

/// Lane `i` of every element of `v`. (A written-out loop: `SVector::from_fn` with its
/// closure is not always inlined, and a call leaves the AVX2 build of the batch.)
#[inline(always)]
fn lane_of<T: Real, const R: usize>(v: &SVector<T, R>, i: usize) -> SVector<f64, R> {
    let mut a = [0.0; R];
    for (a, v) in a.iter_mut().zip(v.iter()) {
        *a = v.lane(i);
    }
    SVector::from(a)
}

/// The result of a lane that ended (completed, or left the envelope), as the one-run loop
/// builds it.
fn finish(
    l: &LaneState,
    acc: &MetricsAccumulator,
    settings: &ClosedLoopSettings,
    n: usize,
    h: f64,
) -> BoundedRun {
    let mut metrics = acc.finish();
    let tracking_cost = metrics.cost;
    let (diverged, reason, t_end) = match &l.stop {
        None => (false, None, n as f64 * h),
        Some((t_fail, why)) => {
            metrics.cost = failure_cost(settings.duration, *t_fail);
            (true, Some(why.clone()), *t_fail)
        }
    };
    BoundedRun::Complete(RunResult {
        metrics,
        tracking_cost,
        diverged,
        reason,
        t_end,
        steps: l.steps,
        wall_time_s: 0.0,
    })
}
