//! Fixed-step open-loop runs: RK4 with the input held, optional disturbance, and the
//! checks that stop a run before it writes a non-finite or singular row.

use crate::forms::{QuaternionForm, Vec13, VehicleState, sin_pitch};
use crate::{DynamicsError, Remus};
use auv_core::ControlInput;
use auv_core::{Disturbance, Disturbed, Rk4};
use std::ops::ControlFlow;

/// Default largest |θ| a run accepts: 89.9°. Euler-angle kinematics (and every controller
/// formulated in η) is singular at ±90° (the paper's Assumption 1).
pub const DEFAULT_PITCH_LIMIT: f64 = 89.9 * std::f64::consts::PI / 180.0;

/// Timing of a fixed-step run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunTiming {
    /// Simulated time (s), ≥ `step`.
    pub duration: f64,
    /// Integration step (s), > 0.
    pub step: f64,
    /// Output interval (s): a whole multiple of `step`.
    pub output_interval: f64,
}

impl RunTiming {
    /// Validates the timing and returns (number of steps, steps per output).
    ///
    /// The run takes ⌊duration/step⌋ steps (to within 1e-9 of a step) and writes one row
    /// every `output_interval/step` steps, starting with the initial state.
    pub fn steps(&self) -> Result<(usize, usize), DynamicsError> {
        let RunTiming {
            duration,
            step,
            output_interval,
        } = *self;
        if !(step.is_finite() && step > 0.0) {
            return Err(DynamicsError::invalid(
                "step",
                step,
                "must be finite and > 0",
            ));
        }
        if !(duration.is_finite() && duration >= step) {
            return Err(DynamicsError::invalid(
                "duration",
                duration,
                format!("must be finite and >= step ({step})"),
            ));
        }
        if !(output_interval.is_finite() && output_interval >= step) {
            return Err(DynamicsError::invalid(
                "output_interval",
                output_interval,
                format!("must be finite and >= step ({step})"),
            ));
        }
        let ratio = output_interval / step;
        let every = ratio.round();
        if (ratio - every).abs() > 1e-9 * ratio.max(1.0) {
            return Err(DynamicsError::invalid(
                "output_interval",
                output_interval,
                format!("must be a whole multiple of step ({step})"),
            ));
        }
        let n = (duration / step + 1e-9).floor();
        if n > 1e9 {
            return Err(DynamicsError::invalid(
                "duration",
                duration,
                "more than 1e9 steps: use a larger step",
            ));
        }
        Ok((n as usize, every as usize))
    }
}

/// One output row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// The state; φ and ψ unwrapped (continuous).
    pub state: VehicleState,
}

/// Runs the model open loop with a constant input: RK4 on the quaternion form at a fixed
/// step, the disturbance evaluated at every RK4 stage, one [`Sample`] per output interval.
///
/// Fails if the state becomes non-finite or |θ| reaches `pitch_limit`; see
/// [`simulate_open_loop_partial`] to keep the rows written before the failure.
pub fn simulate_open_loop<D: Disturbance + ?Sized>(
    model: &Remus,
    disturbance: &D,
    initial: &VehicleState,
    input: &ControlInput,
    timing: &RunTiming,
    pitch_limit: f64,
) -> Result<Vec<Sample>, DynamicsError> {
    let (rows, stop) =
        simulate_open_loop_partial(model, disturbance, initial, input, timing, pitch_limit)?;
    match stop {
        None => Ok(rows),
        Some(e) => Err(e),
    }
}

/// As [`simulate_open_loop`], but a run that stops early returns the rows written so far
/// (all finite, all inside the envelope) together with the reason it stopped. Invalid
/// settings or initial state are still an `Err`.
pub fn simulate_open_loop_partial<D: Disturbance + ?Sized>(
    model: &Remus,
    disturbance: &D,
    initial: &VehicleState,
    input: &ControlInput,
    timing: &RunTiming,
    pitch_limit: f64,
) -> Result<(Vec<Sample>, Option<DynamicsError>), DynamicsError> {
    let (n, every) = timing.steps()?;
    let mut out = Vec::with_capacity(n / every + 1);
    let stop = simulate_open_loop_streamed(
        model,
        disturbance,
        initial,
        input,
        timing,
        pitch_limit,
        |s| {
            out.push(*s);
            ControlFlow::Continue(())
        },
    )?;
    Ok((out, stop))
}

/// As [`simulate_open_loop_partial`], but each row goes to `emit` as it is made instead of
/// into a vector, so a run of any length takes constant memory. `emit` returning
/// [`ControlFlow::Break`] ends the run there (its own reason: a full disk, say) with
/// `Ok(None)`; a run that stops early returns `Ok(Some(reason))` after the last good row.
pub fn simulate_open_loop_streamed<D: Disturbance + ?Sized>(
    model: &Remus,
    disturbance: &D,
    initial: &VehicleState,
    input: &ControlInput,
    timing: &RunTiming,
    pitch_limit: f64,
    mut emit: impl FnMut(&Sample) -> ControlFlow<()>,
) -> Result<Option<DynamicsError>, DynamicsError> {
    let (n, every) = timing.steps()?;
    if !(pitch_limit.is_finite() && pitch_limit > 0.0 && pitch_limit < std::f64::consts::FRAC_PI_2)
    {
        return Err(DynamicsError::invalid(
            "pitch_limit",
            pitch_limit,
            "must be in (0, pi/2)",
        ));
    }
    check_state(initial, 0.0, pitch_limit)?;
    let form = QuaternionForm(model);
    let plant = Disturbed::new(&form, disturbance);
    let rk4 = Rk4::new(timing.step)?;
    let sin_limit = pitch_limit.sin();
    if emit(&Sample {
        t: 0.0,
        state: *initial,
    })
    .is_break()
    {
        return Ok(None);
    }
    let mut x: Vec13 = initial.to_quaternion_vector();
    let mut last = *initial;
    for k in 1..=n {
        let t0 = (k - 1) as f64 * timing.step;
        x = rk4.step(&plant, t0, &x, input);
        let t = k as f64 * timing.step;
        let sin_theta = sin_pitch(&x);
        if !x.iter().all(|v| v.is_finite()) {
            let e = DynamicsError::NonFinite {
                t,
                what: "vehicle state".into(),
            };
            return Ok(Some(e));
        }
        if sin_theta.abs() >= sin_limit {
            let s = VehicleState::from_quaternion_vector(&x, Some(&last));
            let e = DynamicsError::PitchSingularity {
                t,
                theta_deg: s.eta[4].to_degrees(),
                limit_deg: pitch_limit.to_degrees(),
            };
            return Ok(Some(e));
        }
        if k % every == 0 {
            let s = VehicleState::from_quaternion_vector(&x, Some(&last));
            if emit(&Sample { t, state: s }).is_break() {
                return Ok(None);
            }
            last = s;
        }
    }
    Ok(None)
}

fn check_state(s: &VehicleState, t: f64, pitch_limit: f64) -> Result<(), DynamicsError> {
    if !s.is_finite() {
        return Err(DynamicsError::NonFinite {
            t,
            what: "initial state".into(),
        });
    }
    if s.eta[4].abs() >= pitch_limit {
        return Err(DynamicsError::PitchSingularity {
            t,
            theta_deg: s.eta[4].to_degrees(),
            limit_deg: pitch_limit.to_degrees(),
        });
    }
    Ok(())
}
