//! The closed loop: plant + disturbance + controller + reference at a fixed step.
//!
//! Per step k (t_k = k·h, k = 0..N, N = ⌊T/h⌋):
//!
//! 1. measure (η, ν) from the quaternion state (φ, ψ unwrapped against the previous step);
//! 2. e_k = η_d(t_k) − η (angles wrapped) into the online [`MetricsAccumulator`]; stop if
//!    ‖e_pos‖ > 100 m; hand a [`TraceRow`] to the [`Observer`];
//! 3. (k < N) the controller's output τ_k, held over [t_k, t_k+1] (zero-order hold); a
//!    non-finite τ stops the run. With a control period of m steps
//!    ([`ClosedLoopSettings::control_period`]) the controller is called only when k is a
//!    multiple of m, and its output is held over the m plant steps in between;
//! 4. one RK4 step of the [`QuaternionForm`] under the disturbance ([`DisturbanceSampling`]);
//!    stop if the state is non-finite or |θ| ≥ 85°.
//!
//! A stopped run (`docs/experiments.md#failure-envelope-and-penalty`) returns the finite penalty
//! J_fail = 1e5·(1 + (T − t_fail)/T) as its cost, `diverged = true` and the reason; the
//! metrics of the samples taken so far are kept (`tracking_cost` is paper eq. (58) over them).
//! An optimiser never sees NaN.

use crate::SimError;
use crate::metrics::{DEFAULT_SETTLE_TIME, Metrics, MetricsAccumulator, MpMode};
use auv_core::tracking_error;
use auv_core::{
    ControlInput, ControlOutput, Controller, Disturbance, Disturbed, Measurement, Reference,
    ReferencePoint, Rk4, Tau, VehicleDynamics,
};
use auv_dynamics::forms::{Vec13, sin_pitch};
use auv_dynamics::{QuaternionForm, Remus, VehicleState};
use serde::Serialize;

/// The trajectory names, re-exported for examples and docs.
pub const TRAJECTORY_NAMES_FOR_DOCS: [&str; 3] = crate::reference::TRAJECTORY_NAMES;

/// Default control and integration step (s).
pub const DEFAULT_STEP: f64 = 0.01;
/// Failure envelope in pitch: 85°, a guard before the Euler singularity at 90°
/// (`docs/experiments.md#failure-envelope-and-penalty`).
pub const FAIL_PITCH: f64 = 85.0 * std::f64::consts::PI / 180.0;
/// Failure envelope in position error: 100 m (`docs/experiments.md#failure-envelope-and-penalty`).
pub const FAIL_POSITION_ERROR: f64 = 100.0;
/// Scale of the failure penalty J_fail = 1e5·(1 + (T − t_fail)/T)
/// (`docs/experiments.md#failure-envelope-and-penalty`).
pub const FAIL_COST_SCALE: f64 = 1e5;

/// How the disturbance is sampled within an RK4 step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DisturbanceSampling {
    /// Evaluated at each of RK4's four stages (t, state of the stage): the disturbance is a
    /// pure function of (t, state), so this is RK4 applied to the disturbed vector field.
    PerStage,
    /// Evaluated once at (t_k, x_k) and held over the step (zero-order hold, the rule for
    /// stochastic processes: `docs/controllers.md#conventions`): one evaluation instead of four.
    /// The default: on the
    /// `paper` preset it changes the cost by far less than the seed-to-seed spread and is
    /// faster (figures in `docs/experiments.md`).
    #[default]
    HeldPerStep,
}

/// Settings of one closed-loop run.
///
/// Built by [`ClosedLoopSettings::for_trajectory`] and adjusted with the `with_*` methods or
/// by setting fields; `#[non_exhaustive]`, so settings can be added without breaking users.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct ClosedLoopSettings {
    /// Integration step h (s), and the control period unless `control_period` is set.
    pub step: f64,
    /// Duration T (s), ≥ h; the run takes ⌊T/h⌋ steps.
    pub duration: f64,
    /// Initial state (η(0), ν(0)).
    pub initial: VehicleState,
    /// Disturbance sampling within a step.
    pub sampling: DisturbanceSampling,
    /// Settling time of the RMS and peak errors (s), and where the cost is split into its
    /// transient and steady parts.
    pub settle_time: f64,
    /// The controller's period (s), a positive whole multiple m of `step`: the controller
    /// runs at every m-th step and its output is held (zero-order hold) over the m plant steps
    /// in between. `None`: the step (m = 1). The controller's own period must equal it.
    pub control_period: Option<f64>,
    /// The overshoot that enters the cost (all three are reported).
    pub mp: MpMode,
    /// Final values of the reference's steps from 0 (0: no step in that DOF), the step
    /// sizes of the textbook Mp ([`crate::Trajectory::step_targets`]).
    pub step_targets: [f64; 6],
}

/// The number of plant steps m per control period: 1 for `None`; for `Some(p)`, p / `step`
/// if that is a positive whole number (to 1e-9 relative), else an error naming
/// `control_period`.
pub fn control_ratio(control_period: Option<f64>, step: f64) -> Result<usize, SimError> {
    let Some(p) = control_period else {
        return Ok(1);
    };
    if !(step.is_finite() && step > 0.0) {
        return Err(SimError::invalid(
            "step",
            step,
            "must be finite and > 0 (s)",
        ));
    }
    let ratio = p / step;
    let m = ratio.round();
    if !(p.is_finite() && m >= 1.0) || (ratio - m).abs() > 1e-9 * m || m > 1e9 {
        return Err(SimError::invalid(
            "control_period",
            p,
            format!("must be a positive whole multiple of the step ({step} s)"),
        ));
    }
    Ok(m as usize)
}

impl ClosedLoopSettings {
    /// Defaults for a trajectory: h = 10 ms, T = its duration, its default initial state,
    /// held disturbance, 5-s settling time, the controller every step, the offset Mp, its
    /// step targets.
    pub fn for_trajectory(trajectory: &crate::Trajectory) -> Self {
        Self {
            step: DEFAULT_STEP,
            duration: trajectory.duration(),
            initial: trajectory.initial_state(),
            sampling: DisturbanceSampling::default(),
            settle_time: DEFAULT_SETTLE_TIME,
            control_period: None,
            mp: MpMode::Offset,
            step_targets: trajectory.step_targets(),
        }
    }

    /// The same settings with integration step h = `step` (s).
    pub fn with_step(self, step: f64) -> Self {
        Self { step, ..self }
    }

    /// The same settings with duration T = `duration` (s).
    pub fn with_duration(self, duration: f64) -> Self {
        Self { duration, ..self }
    }

    /// The same settings with initial state `initial`.
    pub fn with_initial(self, initial: VehicleState) -> Self {
        Self { initial, ..self }
    }

    /// The same settings with disturbance sampling `sampling`.
    pub fn with_sampling(self, sampling: DisturbanceSampling) -> Self {
        Self { sampling, ..self }
    }

    /// The same settings with settling time `settle_time` (s).
    pub fn with_settle_time(self, settle_time: f64) -> Self {
        Self {
            settle_time,
            ..self
        }
    }

    /// The same settings with the controller's period `control_period` (s; `None`: the step).
    pub fn with_control_period(self, control_period: Option<f64>) -> Self {
        Self {
            control_period,
            ..self
        }
    }

    /// The same settings with overshoot `mp` in the cost and the steps' final values
    /// `step_targets`.
    pub fn with_mp(self, mp: MpMode, step_targets: [f64; 6]) -> Self {
        Self {
            mp,
            step_targets,
            ..self
        }
    }

    /// The controller's period (s): `control_period`, or the step.
    pub fn control_period(&self) -> f64 {
        self.control_period.unwrap_or(self.step)
    }

    /// Validates and returns the number of steps N.
    pub fn steps(&self) -> Result<usize, SimError> {
        let (h, t) = (self.step, self.duration);
        if !(h.is_finite() && h > 0.0) {
            return Err(SimError::invalid("step", h, "must be finite and > 0 (s)"));
        }
        if !(t.is_finite() && t >= h) {
            return Err(SimError::invalid(
                "duration",
                t,
                format!("must be finite and >= step ({h} s)"),
            ));
        }
        let n = (t / h + 1e-9).floor();
        if n > 1e9 {
            return Err(SimError::invalid(
                "duration",
                t,
                "more than 1e9 steps: use a larger step",
            ));
        }
        control_ratio(self.control_period, h)?;
        if !self.initial.is_finite() {
            return Err(SimError::invalid(
                "initial",
                f64::NAN,
                "the initial state must be finite",
            ));
        }
        if self.initial.eta[4].abs() >= FAIL_PITCH {
            return Err(SimError::invalid(
                "initial.theta",
                self.initial.eta[4],
                format!("must be inside the pitch envelope |theta| < {FAIL_PITCH} rad (85 deg)"),
            ));
        }
        Ok(n as usize)
    }
}

/// One sample of a run, as an [`Observer`] sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceRow {
    /// t_k (s).
    pub t: f64,
    /// The reference at t_k.
    pub reference: ReferencePoint,
    /// The measured state at t_k (φ, ψ unwrapped).
    pub state: VehicleState,
    /// The body-frame force held over [t_k, t_k+1] (the last row repeats the last input).
    pub tau: Tau,
    /// Whether the controller saturated τ_k.
    pub saturated: bool,
}

/// Receives every sample of a run. `()` ignores them at no cost.
pub trait Observer {
    /// Called once per sample t_0 … t_N.
    fn observe(&mut self, row: &TraceRow);
}

impl Observer for () {
    #[inline(always)]
    fn observe(&mut self, _row: &TraceRow) {}
}

/// Collects every [`TraceRow`] (for CSV output).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TraceRecorder {
    /// The rows, in time order.
    pub rows: Vec<TraceRow>,
}

impl Observer for TraceRecorder {
    fn observe(&mut self, row: &TraceRow) {
        self.rows.push(*row);
    }
}

impl TraceRecorder {
    /// CSV header of [`TraceRecorder::to_csv`] (SI units, radians; τ in the body frame).
    pub const HEADER: &'static str = "t,x_ref,y_ref,z_ref,phi_ref,theta_ref,psi_ref,x,y,z,phi,theta,psi,u,v,w,p,q,r,tau_x,tau_y,tau_z,tau_k,tau_m,tau_n,saturated";

    /// The rows as CSV text with [`TraceRecorder::HEADER`]; numbers formatted by `fmt`.
    pub fn to_csv(&self, fmt: impl Fn(f64) -> String) -> String {
        let mut s = String::with_capacity(64 + self.rows.len() * 420);
        s.push_str(Self::HEADER);
        s.push('\n');
        for r in &self.rows {
            r.write_csv(&mut s, &fmt);
        }
        s
    }
}

impl TraceRow {
    /// Appends this row as one line of [`TraceRecorder::HEADER`]'s CSV (t rounded to 1 ns,
    /// numbers formatted by `fmt`, `saturated` as 0/1): the one row format, also for writers
    /// that stream rows instead of recording them.
    pub fn write_csv(&self, out: &mut String, fmt: impl Fn(f64) -> String) {
        out.push_str(&fmt((self.t * 1e9).round() / 1e9));
        let values = self
            .reference
            .eta
            .iter()
            .chain(self.state.eta.iter())
            .chain(self.state.nu.iter())
            .chain(self.tau.iter());
        for v in values {
            out.push(',');
            out.push_str(&fmt(*v));
        }
        out.push_str(if self.saturated { ",1\n" } else { ",0\n" });
    }
}

/// The outcome of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunResult {
    /// The metrics; `metrics.cost` is paper eq. (58) for a complete run and J_fail for a run that
    /// stopped early.
    #[serde(flatten)]
    pub metrics: Metrics,
    /// Paper eq. (58) over the samples taken (equal to `metrics.cost` for a complete run).
    pub tracking_cost: f64,
    /// `true` when the run left the envelope (`docs/experiments.md#failure-envelope-and-penalty`).
    pub diverged: bool,
    /// Why it stopped, when it did.
    pub reason: Option<String>,
    /// Time of the last sample (s): T for a complete run, t_fail otherwise.
    pub t_end: f64,
    /// Integration steps taken.
    pub steps: usize,
    /// Wall-clock time of the run (s).
    pub wall_time_s: f64,
}

impl RunResult {
    /// The cost an optimiser sees: paper eq. (58), or J_fail.
    pub fn cost(&self) -> f64 {
        self.metrics.cost
    }
}

/// The reference with its point at the current step already evaluated: the loop needs
/// η_d(t_k) for the metrics and the controller asks for the same point, so it is computed
/// once; any other time (an MPC's preview) goes to the reference itself.
struct Evaluated<'a> {
    inner: &'a dyn Reference,
    t: f64,
    point: ReferencePoint,
}

impl Reference for Evaluated<'_> {
    #[inline]
    fn at(&self, t: f64) -> ReferencePoint {
        if t == self.t {
            self.point
        } else {
            self.inner.at(t)
        }
    }
    fn duration(&self) -> f64 {
        self.inner.duration()
    }
    fn name(&self) -> &str {
        self.inner.name()
    }
}

/// The penalty (`docs/experiments.md#failure-envelope-and-penalty`) for a run of nominal duration
/// `duration` stopped at
/// `t_fail`.
pub fn failure_cost(duration: f64, t_fail: f64) -> f64 {
    FAIL_COST_SCALE * (1.0 + ((duration - t_fail) / duration).clamp(0.0, 1.0))
}

/// Runs the closed loop (module docs). `plant` is the simulated vehicle (possibly perturbed,
/// its own input limits apply after the controller's); the controller keeps whatever model
/// it was built with. Errors are bad settings only (including a controller period ≠ the
/// control period, [`ClosedLoopSettings::control_period`]); a run that diverges is an `Ok`
/// with `diverged = true`.
pub fn run_closed_loop<D, C, O>(
    plant: &Remus,
    disturbance: &D,
    controller: &mut C,
    reference: &dyn Reference,
    settings: &ClosedLoopSettings,
    observer: &mut O,
) -> Result<RunResult, SimError>
where
    D: Disturbance + ?Sized,
    C: Controller + ?Sized,
    O: Observer + ?Sized,
{
    match run_loop(
        plant,
        disturbance,
        controller,
        reference,
        settings,
        observer,
        None,
    )? {
        BoundedRun::Complete(r) => Ok(r),
        BoundedRun::Stopped { .. } => unreachable!("a loop without a bound never stops at one"),
    }
}

/// Where a bound-aware run may stop (bound-aware evaluation, `docs/experiments.md`).
///
/// The objective of a tuning candidate is (Σ_{i<k} J_i + J_k + Σ_{i>k} J_i) / `divisor`, the
/// mean over cases of paper eq. (58) or J_fail; run k is the one in progress, `prefix` the sum of
/// the costs of the runs before it (in the order the mean adds them). At a sample where the
/// accumulator's lower bound of the tracking cost is p
/// ([`MetricsAccumulator::cost_lower_bound`]), the objective is at least
///
/// L = (prefix + min(p, 1e5)) / divisor
///
/// because run k either completes with J_k ≥ p or leaves the envelope later and costs
/// J_fail = 1e5·(1 + (T − t_fail)/T) ≥ 1e5, the runs after it cost ≥ 0, and + and / by a
/// positive number round monotonically. The run stops at the first checked sample with
/// L ≥ `bound` and reports L: the candidate's cost is at least its bound, whatever the rest
/// of the run would have done. Checked every [`CostBound::CHECK_EVERY`] samples.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct CostBound {
    /// The bound the objective is compared with.
    pub bound: f64,
    /// The sum of the costs of the earlier runs of the same objective (0 for one run).
    pub prefix: f64,
    /// The number of runs the objective averages (1 for one run).
    pub divisor: f64,
}

impl CostBound {
    /// Samples between two checks of the bound (the check costs about as much as six
    /// divisions; a stop comes at most this many samples late).
    pub const CHECK_EVERY: usize = 4;

    /// The bound of one run of an objective that averages `divisor` runs, the earlier ones
    /// of which sum to `prefix`.
    pub fn new(bound: f64, prefix: f64, divisor: f64) -> Self {
        Self {
            bound,
            prefix,
            divisor,
        }
    }

    /// The bound of a single run's cost.
    pub fn of_one_run(bound: f64) -> Self {
        Self::new(bound, 0.0, 1.0)
    }

    /// The lower bound L of the objective given the lower bound `p` of the current run's
    /// tracking cost, if it has reached the bound (`None` for a NaN `p`: no conclusion).
    #[inline]
    pub fn reached(&self, p: f64) -> Option<f64> {
        if p.is_nan() {
            return None;
        }
        let l = (self.prefix + p.min(FAIL_COST_SCALE)) / self.divisor;
        (l >= self.bound).then_some(l)
    }
}

/// The outcome of a bound-aware run ([`run_closed_loop_bounded`]).
// Returned once per run, by value: boxing the result would only add an allocation.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum BoundedRun {
    /// The run completed (or left the envelope) before its bound was reached: the same
    /// result, bit for bit, as [`run_closed_loop`].
    Complete(RunResult),
    /// The run stopped because the objective's lower bound reached the bound.
    Stopped {
        /// The lower bound L of [`CostBound`] at the stop (≥ the bound).
        lower_bound: f64,
        /// Time of the last sample (s).
        t: f64,
        /// Integration steps taken.
        steps: usize,
    },
}

/// As [`run_closed_loop`] without an observer, stopping as soon as the objective's lower
/// bound reaches `bound` ([`CostBound`]). Every operation of the simulation is the same as in
/// [`run_closed_loop`]; the check only reads the accumulator, so a run that does not stop
/// returns the identical [`RunResult`].
pub fn run_closed_loop_bounded<D, C>(
    plant: &Remus,
    disturbance: &D,
    controller: &mut C,
    reference: &dyn Reference,
    settings: &ClosedLoopSettings,
    bound: &CostBound,
) -> Result<BoundedRun, SimError>
where
    D: Disturbance + ?Sized,
    C: Controller + ?Sized,
{
    run_loop(
        plant,
        disturbance,
        controller,
        reference,
        settings,
        &mut (),
        Some(bound),
    )
}

/// Everything [`run_closed_loop`] checks before its first step: the settings and the
/// controller's period. A run that passes it cannot return an error.
pub fn check_run<C: Controller + ?Sized>(
    controller: &C,
    settings: &ClosedLoopSettings,
) -> Result<(), SimError> {
    preflight(controller, settings).map(|_| ())
}

/// The checks of [`check_run`] and what they compute: N, the hold ratio, the integrator and
/// the accumulator.
fn preflight<C: Controller + ?Sized>(
    controller: &C,
    settings: &ClosedLoopSettings,
) -> Result<(usize, usize, Rk4, MetricsAccumulator), SimError> {
    preflight_period(controller.period(), settings)
}

/// [`preflight`] of a controller with period `period` (also the lane-batched loop's checks).
pub(crate) fn preflight_period(
    period: f64,
    settings: &ClosedLoopSettings,
) -> Result<(usize, usize, Rk4, MetricsAccumulator), SimError> {
    let n = settings.steps()?;
    let h = settings.step;
    let hold = control_ratio(settings.control_period, h)?;
    let cp = settings.control_period();
    if (period - cp).abs() > 1e-9 * cp || period.is_nan() {
        return Err(SimError::invalid(
            "controller period",
            period,
            if settings.control_period.is_some() {
                format!("must equal the control period ({cp} s)")
            } else {
                format!("must equal the step ({h} s)")
            },
        ));
    }
    let rk4 = Rk4::new(h).map_err(|e| SimError::invalid("step", h, e.to_string()))?;
    let acc = MetricsAccumulator::new(h, settings.settle_time)?
        .with_mp(settings.mp, settings.step_targets);
    Ok((n, hold, rk4, acc))
}

/// The loop of [`run_closed_loop`] and [`run_closed_loop_bounded`].
fn run_loop<D, C, O>(
    plant: &Remus,
    disturbance: &D,
    controller: &mut C,
    reference: &dyn Reference,
    settings: &ClosedLoopSettings,
    observer: &mut O,
    bound: Option<&CostBound>,
) -> Result<BoundedRun, SimError>
where
    D: Disturbance + ?Sized,
    C: Controller + ?Sized,
    O: Observer + ?Sized,
{
    let start = std::time::Instant::now();
    let (n, hold, rk4, mut acc) = preflight(controller, settings)?;
    let h = settings.step;
    let form = QuaternionForm(plant);
    let sin_limit = FAIL_PITCH.sin();
    let mut x: Vec13 = settings.initial.to_quaternion_vector();
    let mut state = settings.initial;
    let mut tau = Tau::zeros();
    let mut saturated = false;
    let mut held = ControlOutput {
        input: ControlInput::Generalized(Tau::zeros()),
        saturated: false,
    };
    let mut stop: Option<(f64, String)> = None;
    let mut steps = 0;
    for k in 0..=n {
        let t = k as f64 * h;
        if k > 0 {
            state = VehicleState::from_quaternion_vector(&x, Some(&state));
        }
        let r = reference.at(t);
        let e = tracking_error(&r.eta, &state.eta);
        let pos_err = e.fixed_rows::<3>(0).norm();
        if pos_err > FAIL_POSITION_ERROR {
            stop = Some((
                t,
                format!("position error {pos_err:.3} m exceeds {FAIL_POSITION_ERROR} m"),
            ));
            break;
        }
        acc.push_sample(&e, &state.eta);
        if let Some(b) = bound
            && k % CostBound::CHECK_EVERY == 0
            && let Some(lower_bound) = b.reached(acc.cost_lower_bound())
        {
            return Ok(BoundedRun::Stopped {
                lower_bound,
                t,
                steps,
            });
        }
        if k == n {
            observer.observe(&TraceRow {
                t,
                reference: r,
                state,
                tau,
                saturated,
            });
            break;
        }
        if k % hold == 0 {
            let measured = Measurement {
                eta: state.eta,
                nu: state.nu,
            };
            let evaluated = Evaluated {
                inner: reference,
                t,
                point: r,
            };
            held = controller.control(t, &measured, &evaluated);
        }
        // Between control instants the controller's output is held; the plant's own limits
        // (and, for actuator commands, the speed-dependent fin forces) apply at every step.
        let out = held;
        let applied = plant.control_force(&out.input, state.nu[0]);
        if !applied.iter().all(|v| v.is_finite()) {
            stop = Some((t, "the controller returned a non-finite input".into()));
            break;
        }
        tau = applied;
        saturated = out.saturated;
        observer.observe(&TraceRow {
            t,
            reference: r,
            state,
            tau,
            saturated,
        });
        acc.push_control(&tau, saturated);
        let input = match out.input {
            ControlInput::Generalized(_) => ControlInput::Generalized(tau),
            actuators => actuators,
        };
        x = match settings.sampling {
            DisturbanceSampling::PerStage => {
                rk4.step(&Disturbed::new(&form, disturbance), t, &x, &input)
            }
            DisturbanceSampling::HeldPerStep => {
                // The same step as `rk4` on `Disturbed` with the environment held, with the
                // held force summed once per step (`QuaternionForm::rk4_step_held`).
                let env = disturbance.environment(t, &form.snapshot(&x));
                form.rk4_step_held(h, &x, &input, &env)
            }
        };
        steps += 1;
        let t_next = (k + 1) as f64 * h;
        if !x.iter().all(|v| v.is_finite()) {
            stop = Some((t_next, "the vehicle state became non-finite".into()));
            break;
        }
        let sin_theta = sin_pitch(&x);
        if sin_theta.abs() >= sin_limit {
            stop = Some((
                t_next,
                format!(
                    "pitch |theta| = {:.2} deg reached the 85 deg envelope",
                    sin_theta.clamp(-1.0, 1.0).asin().abs().to_degrees()
                ),
            ));
            break;
        }
    }
    let mut metrics = acc.finish();
    let tracking_cost = metrics.cost;
    let (diverged, reason, t_end) = match stop {
        None => (false, None, n as f64 * h),
        Some((t_fail, why)) => {
            metrics.cost = failure_cost(settings.duration, t_fail);
            (true, Some(why), t_fail)
        }
    };
    Ok(BoundedRun::Complete(RunResult {
        metrics,
        tracking_cost,
        diverged,
        reason,
        t_end,
        steps,
        wall_time_s: start.elapsed().as_secs_f64(),
    }))
}
