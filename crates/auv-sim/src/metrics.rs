//! The paper's cost (paper eq. (58), made well-defined:
//! `docs/experiments.md#metrics-experimentsmetrics`) and the
//! extra metrics, accumulated online, one sample per step, no per-step storage.
//!
//! On the step grid t_k = k·h, k = 0..N, with e_k = η_d(t_k) − η(t_k) (angles wrapped):
//!
//! ```text
//! ISE_j = Σ_k h (e²_j,k + e²_j,k+1)/2          IAE_j = Σ_k h (|e_j,k| + |e_j,k+1|)/2   (trapezoid)
//! Mp_j  = 0 if |e_j,0| < 1e-3, else 100 · max(0, max_k(−sgn(e_j,0) e_j,k)) / |e_j,0|   [%]
//! J     = Σ_j (ISE_j + IAE_j + Mp_j/4)                                               (paper eq. (58))
//! ```
//!
//! Mp_j above is the default [`MpMode::Offset`]; [`MpMode::Literal`] (the paper's printed
//! Mp = (ζ_d − ζ)/ζ · 100 % where |ζ| ≥ [`MP_LITERAL_MIN_OUTPUT`]) and [`MpMode::Textbook`]
//! (percent overshoot of the reference's steps) are computed alongside (they need the
//! measured η: [`MetricsAccumulator::push_sample`]) and the chosen one enters J. J is also
//! split at the settling time t_s: `cost_transient` = the ISE + IAE terms of the trapezoid
//! intervals that start before t_s, plus every Mp_j/4 (overshoot is a transient property);
//! `cost_steady` = the ISE + IAE terms of the intervals from t_s on. Their sum is J up to
//! rounding (the same terms summed in another order).
//!
//! Control metrics over the N inputs τ_k held on [t_k, t_k+1) (zero-order hold):
//! effort_j = ∫|τ_j| dt = Σ_k h|τ_j,k| (exact for the held input; N or N·m times s),
//! chattering_j = Σ_k |τ_j,k+1 − τ_j,k| (total variation, N or N·m; divided by T it is the
//! total-variation rate in N/s), saturation fraction = saturated steps / N. Tracking after a
//! settling time
//! t_s (default 5 s, after the initial transient): rms_j = √(mean over t_k ≥ t_s of e²_j,k) and
//! peak_j = max over t_k ≥ t_s of |e_j,k|.

use crate::SimError;
use auv_core::{Eta, Tau, Vec6Of, wrap_angle};
use auvlab_simd::{Mask as _, Real};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// |e_j(0)| below which a DOF counts as starting on its reference: Mp_j = 0
/// (`docs/experiments.md#metrics-experimentsmetrics`).
pub const MP_EPSILON: f64 = 1e-3;

/// Default settling time (s) before the RMS and peak errors are taken.
pub const DEFAULT_SETTLE_TIME: f64 = 5.0;

/// |ζ_j| (m for x, y, z; rad for φ, θ, ψ) below which the paper's literal
/// Mp = (ζ_d − ζ)/ζ · 100 % is not evaluated ([`MpMode::Literal`]): the ratio is undefined at
/// ζ = 0 and meaningless near it. 0.1 m / 0.1 rad (5.7°) is a tenth of case 1's depth step
/// and about a seventh of its smallest attitude set-point (π/4 rad).
pub const MP_LITERAL_MIN_OUTPUT: f64 = 0.1;

/// Which overshoot Mp enters the cost J of paper eq. (58) (all three are always reported).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MpMode {
    /// The robust overshoot of the initial offset (the default since the first closed loop):
    /// Mp_j = 0 if |e_j(0)| < 1e-3, else 100·max(0, max_k(−sgn(e_j(0)) e_j,k))/|e_j(0)|.
    /// Name `offset`.
    #[default]
    Offset,
    /// The paper's printed formula Mp = (ζ_d − ζ)/ζ × 100 %, as far as it is defined:
    /// Mp_j = max(0, max over the samples with |ζ_j,k| ≥ [`MP_LITERAL_MIN_OUTPUT`] of
    /// 100·e_j,k/|ζ_j,k|), with ζ the measured η and e = η_d − η (angles wrapped); 0 when no
    /// sample qualifies. Name `literal`.
    Literal,
    /// Percent overshoot of a step response: for each DOF whose reference is a step from 0 to
    /// a final value F_j ≠ 0 ([`Trajectory::step_targets`]: z, φ, θ, ψ of `paper`; z, ψ of
    /// `straight`; z of `spiral`), Mp_j = 100·max(0, max_k (ζ_j,k − F_j)·sgn(F_j))/|F_j|
    /// (angle differences wrapped); 0 for the other DOFs. Name `textbook`.
    ///
    /// [`Trajectory::step_targets`]: crate::Trajectory::step_targets
    Textbook,
}

impl MpMode {
    /// The accepted names, in declaration order.
    pub const NAMES: &'static [&'static str] = &["offset", "literal", "textbook"];

    /// The name (as on the command line and in serde).
    pub fn name(&self) -> &'static str {
        match self {
            Self::Offset => "offset",
            Self::Literal => "literal",
            Self::Textbook => "textbook",
        }
    }
}

impl std::str::FromStr for MpMode {
    type Err = SimError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        [Self::Offset, Self::Literal, Self::Textbook]
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| SimError::UnknownName {
                what: "Mp mode",
                name: s.to_string(),
                allowed: Self::NAMES.join(", "),
            })
    }
}

impl std::fmt::Display for MpMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The metrics of one run (per DOF in the order x, y, z, φ, θ, ψ; forces X, Y, Z, K, M, N).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// J of paper eq. (58): Σ_j (ISE_j + IAE_j + Mp_j/4), Mp of the chosen [`MpMode`].
    pub cost: f64,
    /// The part of J before the settling time: ISE + IAE of the trapezoid intervals that
    /// start before it, plus Σ_j Mp_j/4.
    pub cost_transient: f64,
    /// The part of J from the settling time on: ISE + IAE of the remaining intervals.
    /// `cost_transient + cost_steady` = J up to rounding.
    pub cost_steady: f64,
    /// Σ_j ISE_j.
    pub ise: f64,
    /// Σ_j IAE_j.
    pub iae: f64,
    /// Σ_j Mp_j (percent).
    pub mp: f64,
    /// Σ_j ∫|τ_j| dt (mixes N·s and N·m·s, as the cost mixes m and rad).
    pub effort: f64,
    /// Σ_j of the total variations of τ_j.
    pub chattering: f64,
    /// ISE_j (m²·s or rad²·s).
    pub ise_dof: [f64; 6],
    /// IAE_j (m·s or rad·s).
    pub iae_dof: [f64; 6],
    /// Mp_j of the chosen mode (percent), the one in J.
    pub mp_dof: [f64; 6],
    /// Which Mp is in J and in `mp`, `mp_dof`.
    pub mp_mode: MpMode,
    /// Mp_j of [`MpMode::Offset`] (percent of the initial offset).
    pub mp_offset_dof: [f64; 6],
    /// Mp_j of [`MpMode::Literal`] (0 if only [`MetricsAccumulator::push_error`] was used).
    pub mp_literal_dof: [f64; 6],
    /// Mp_j of [`MpMode::Textbook`] (0 if only [`MetricsAccumulator::push_error`] was used).
    pub mp_textbook_dof: [f64; 6],
    /// ∫|τ_j| dt.
    pub effort_dof: [f64; 6],
    /// Total variation Σ_k |τ_j,k+1 − τ_j,k|.
    pub chattering_dof: [f64; 6],
    /// Peak |τ_j| over the run.
    pub tau_peak: [f64; 6],
    /// RMS error after the settling time; `None` (JSON `null`) when no sample lies after it
    /// (a run shorter than the settling time, or one that diverged before it).
    pub rms_error: Option<[f64; 6]>,
    /// Peak |error| after the settling time; `None` as for `rms_error`.
    pub peak_error: Option<[f64; 6]>,
    /// The settling time used (s).
    pub settle_time: f64,
    /// Fraction of control steps flagged saturated.
    pub saturation_fraction: f64,
    /// Error samples taken (N + 1 for a complete run).
    pub samples: usize,
    /// Control steps taken (N for a complete run).
    pub control_steps: usize,
}

/// Online accumulator of [`Metrics`]: push each sample with [`push_sample`] (error and
/// measured η) or [`push_error`] (error only) and each applied input with [`push_control`].
///
/// Generic over the lane type `T` (`f64` by default): `MetricsAccumulator<F64x4>` holds the
/// accumulators of four runs that push their samples together (the lane-batched closed loop,
/// [`crate::lanes`]). The accumulation is written once ([`push_sample_lanes`],
/// [`push_control_lanes`], [`cost_lower_bound_lanes`]), and the one-run methods are it at
/// `T = f64`; [`lane`] gives lane i's accumulator, bit for bit the one that run's samples
/// would have built alone.
///
/// [`push_sample`]: MetricsAccumulator::push_sample
/// [`push_error`]: MetricsAccumulator::push_error
/// [`push_control`]: MetricsAccumulator::push_control
/// [`push_sample_lanes`]: MetricsAccumulator::push_sample_lanes
/// [`push_control_lanes`]: MetricsAccumulator::push_control_lanes
/// [`cost_lower_bound_lanes`]: MetricsAccumulator::cost_lower_bound_lanes
/// [`lane`]: MetricsAccumulator::lane
#[derive(Debug, Clone, PartialEq)]
pub struct MetricsAccumulator<T: Real = f64> {
    step: f64,
    settle_time: f64,
    samples: usize,
    e0: Vec6Of<T>,
    prev: Vec6Of<T>,
    ise: Vec6Of<T>,
    iae: Vec6Of<T>,
    /// ISE_j + IAE_j of the intervals that start before the settling time / from it on.
    track_transient: Vec6Of<T>,
    track_steady: Vec6Of<T>,
    /// Whether the previous sample was in the settled window.
    prev_settled: bool,
    /// max_k(−sgn(e_j,0) e_j,k).
    crossing: Vec6Of<T>,
    mp_mode: MpMode,
    /// Final values of the reference's steps (0: no step), for the textbook Mp.
    step_targets: [f64; 6],
    /// max(0, max_k e_j,k/|ζ_j,k|) over |ζ_j,k| ≥ MP_LITERAL_MIN_OUTPUT.
    literal: Vec6Of<T>,
    /// max(0, max_k (ζ_j,k − F_j)·sgn(F_j)).
    beyond: Vec6Of<T>,
    settled_sq: Vec6Of<T>,
    settled_n: usize,
    peak: Vec6Of<T>,
    effort: Vec6Of<T>,
    chattering: Vec6Of<T>,
    tau_peak: Vec6Of<T>,
    prev_tau: Vec6Of<T>,
    control_steps: usize,
    /// Control steps flagged saturated (an integer, exact in f64 below 2⁵³).
    saturated: T,
}

impl MetricsAccumulator {
    /// An accumulator for samples `step` seconds apart (finite, > 0), RMS and peak errors
    /// taken from `settle_time` on (finite, ≥ 0).
    pub fn new(step: f64, settle_time: f64) -> Result<Self, SimError> {
        if !(step.is_finite() && step > 0.0) {
            return Err(SimError::invalid(
                "step",
                step,
                "must be finite and > 0 (s)",
            ));
        }
        if !(settle_time.is_finite() && settle_time >= 0.0) {
            return Err(SimError::invalid(
                "settle_time",
                settle_time,
                "must be finite and >= 0 (s)",
            ));
        }
        let z = Eta::zeros();
        Ok(Self {
            step,
            settle_time,
            samples: 0,
            e0: z,
            prev: z,
            ise: z,
            iae: z,
            track_transient: z,
            track_steady: z,
            prev_settled: false,
            crossing: z,
            mp_mode: MpMode::Offset,
            step_targets: [0.0; 6],
            literal: z,
            beyond: z,
            settled_sq: z,
            settled_n: 0,
            peak: z,
            effort: z,
            chattering: z,
            tau_peak: z,
            prev_tau: z,
            control_steps: 0,
            saturated: 0.0,
        })
    }

    /// The same accumulator with `mode`'s Mp in the cost, and `step_targets` the final values
    /// F_j of the reference's steps from 0 (0 where a DOF has no step) for the textbook Mp.
    pub fn with_mp(mut self, mode: MpMode, step_targets: [f64; 6]) -> Self {
        self.mp_mode = mode;
        self.step_targets = step_targets;
        self
    }

    /// The tracking error e_k at t_k = k·h (k = the number of samples pushed so far), angles
    /// already wrapped (use [`auv_core::tracking_error`]), without the measured state: the
    /// literal and textbook Mp stay 0 (use [`MetricsAccumulator::push_sample`] for them).
    #[inline]
    pub fn push_error(&mut self, e: &Eta) {
        self.push_error_lanes(e);
    }

    /// As [`MetricsAccumulator::push_error`], with the measured η_k (φ, ψ unwrapped) for the
    /// literal and textbook Mp.
    #[inline]
    pub fn push_sample(&mut self, e: &Eta, eta: &Eta) {
        self.push_sample_lanes(e, eta);
    }

    /// The input τ_k applied over [t_k, t_k+1), and whether the controller saturated it.
    #[inline]
    pub fn push_control(&mut self, tau: &Tau, saturated: bool) {
        self.push_control_lanes(tau, saturated);
    }

    /// A lower bound of the cost J (paper eq. (58)) that the run will have when it completes,
    /// whatever samples are pushed after these: J of the samples so far.
    ///
    /// Why it is one, in floating point: every ISE_j and IAE_j only grows (each trapezoid
    /// term is ≥ 0 and rounding to nearest is monotone, so fl(a + x) ≥ a for x ≥ 0); the
    /// offset and textbook Mp_j are running maxima (an update only when the new value is
    /// strictly larger) put through the same monotone expression as in `finish`; and J is
    /// the same sum of monotone operations (`cost_of`). The literal Mp is updated on the test
    /// e > l·z, whose rounding can let an update lower the stored ratio l by up to 2 ulp
    /// (fl(e/z) ≥ l(1 − 2ε)); over at most 10⁹ + 1 samples ([`crate::ClosedLoopSettings::steps`]
    /// allows no more) that is a factor ≥ 1 − 4.5·10⁻⁷, so the literal term enters the bound
    /// scaled by 1 − 10⁻⁶. It is a bound of the tracking cost only: a run that leaves the
    /// envelope later costs J_fail ≥ 1e5 instead (`closed_loop::CostBound`).
    #[inline]
    pub fn cost_lower_bound(&self) -> f64 {
        self.cost_lower_bound_lanes()
    }

    /// The metrics of the samples pushed so far.
    pub fn finish(&self) -> Metrics {
        let arr = |v: &Eta| -> [f64; 6] { std::array::from_fn(|j| v[j]) };
        let offset = self.mp_offset();
        let literal = self.mp_literal();
        let textbook = self.mp_textbook();
        let mp = match self.mp_mode {
            MpMode::Offset => offset,
            MpMode::Literal => literal,
            MpMode::Textbook => textbook,
        };
        let ise = arr(&self.ise);
        let iae = arr(&self.iae);
        let cost = cost_of(&ise, &iae, &mp);
        let mp_quarter: f64 = mp.iter().map(|m| m / 4.0).sum();
        let n = self.settled_n as f64;
        let settled = self.settled_n > 0;
        let rms = settled.then(|| std::array::from_fn(|j| (self.settled_sq[j] / n).sqrt()));
        Metrics {
            cost,
            cost_transient: self.track_transient.sum() + mp_quarter,
            cost_steady: self.track_steady.sum(),
            ise: ise.iter().sum(),
            iae: iae.iter().sum(),
            mp: mp.iter().sum(),
            effort: self.effort.sum(),
            chattering: self.chattering.sum(),
            ise_dof: ise,
            iae_dof: iae,
            mp_dof: mp,
            mp_mode: self.mp_mode,
            mp_offset_dof: offset,
            mp_literal_dof: literal,
            mp_textbook_dof: textbook,
            effort_dof: arr(&self.effort),
            chattering_dof: arr(&self.chattering),
            tau_peak: arr(&self.tau_peak),
            rms_error: rms,
            peak_error: settled.then(|| arr(&self.peak)),
            settle_time: self.settle_time,
            saturation_fraction: if self.control_steps == 0 {
                0.0
            } else {
                self.saturated / self.control_steps as f64
            },
            samples: self.samples,
            control_steps: self.control_steps,
        }
    }
}

impl<T: Real> MetricsAccumulator<T> {
    /// Every lane a copy of `acc` (its settings and the samples it holds).
    pub fn splat(acc: &MetricsAccumulator) -> Self {
        acc.convert(T::splat)
    }

    /// Lane `i`'s accumulator (`i < T::LANES`).
    pub fn lane(&self, i: usize) -> MetricsAccumulator {
        self.convert(|x| x.lane(i))
    }

    /// The same accumulator with every accumulated value put through `v`.
    fn convert<U: Real>(&self, v: impl Fn(T) -> U) -> MetricsAccumulator<U> {
        let m = |x: &Vec6Of<T>| x.map(&v);
        MetricsAccumulator {
            step: self.step,
            settle_time: self.settle_time,
            samples: self.samples,
            e0: m(&self.e0),
            prev: m(&self.prev),
            ise: m(&self.ise),
            iae: m(&self.iae),
            track_transient: m(&self.track_transient),
            track_steady: m(&self.track_steady),
            prev_settled: self.prev_settled,
            crossing: m(&self.crossing),
            mp_mode: self.mp_mode,
            step_targets: self.step_targets,
            literal: m(&self.literal),
            beyond: m(&self.beyond),
            settled_sq: m(&self.settled_sq),
            settled_n: self.settled_n,
            peak: m(&self.peak),
            effort: m(&self.effort),
            chattering: m(&self.chattering),
            tau_peak: m(&self.tau_peak),
            prev_tau: m(&self.prev_tau),
            control_steps: self.control_steps,
            saturated: v(self.saturated),
        }
    }

    /// [`push_error`](MetricsAccumulator::push_error) of every lane: lane i's error `e`.
    #[inline(always)]
    pub fn push_error_lanes(&mut self, e: &Vec6Of<T>) {
        let k = self.samples;
        // Half a step of tolerance so that t_s = 5 s on a 0.01-s grid includes t = 5 s.
        let settled = k as f64 * self.step >= self.settle_time - 0.5 * self.step;
        if k == 0 {
            self.e0 = *e;
        } else {
            let hh = T::splat(0.5 * self.step);
            let part = if self.prev_settled {
                &mut self.track_steady
            } else {
                &mut self.track_transient
            };
            for j in 0..6 {
                let (a, b) = (self.prev[j], e[j]);
                let (sq, ab) = (hh * (a * a + b * b), hh * (a.abs() + b.abs()));
                self.ise[j] += sq;
                self.iae[j] += ab;
                part[j] += sq + ab;
            }
        }
        self.prev_settled = settled;
        for j in 0..6 {
            let s = -self.e0[j].signum() * e[j];
            self.crossing[j] = T::select(s.gt(self.crossing[j]), s, self.crossing[j]);
        }
        if settled {
            self.settled_n += 1;
            for j in 0..6 {
                self.settled_sq[j] += e[j] * e[j];
                self.peak[j] = self.peak[j].max(e[j].abs());
            }
        }
        self.prev = *e;
        self.samples += 1;
    }

    /// [`push_sample`](MetricsAccumulator::push_sample) of every lane: lane i's error `e`
    /// and measured `eta`.
    #[inline(always)]
    pub fn push_sample_lanes(&mut self, e: &Vec6Of<T>, eta: &Vec6Of<T>) {
        self.push_error_lanes(e);
        for j in 0..6 {
            let z = eta[j].abs();
            // e/z > max, without a division per sample where no lane updates (z > 0 there).
            let up = z.ge(T::splat(MP_LITERAL_MIN_OUTPUT)) & e[j].gt(self.literal[j] * z);
            if up.any() {
                self.literal[j] = T::select(up, e[j] / z, self.literal[j]);
            }
            let f = self.step_targets[j];
            if f != 0.0 {
                let mut d = eta[j] - T::splat(f);
                if j >= 3 {
                    let far = d.abs().gt(T::splat(PI));
                    if far.any() {
                        d = T::select(far, d.map(wrap_angle), d);
                    }
                }
                let over = d * T::splat(f.signum());
                self.beyond[j] = T::select(over.gt(self.beyond[j]), over, self.beyond[j]);
            }
        }
    }

    /// [`push_control`](MetricsAccumulator::push_control) of every lane: lane i's input
    /// `tau`, and whether lane i's controller saturated it.
    #[inline(always)]
    pub fn push_control_lanes(&mut self, tau: &Vec6Of<T>, saturated: T::Mask) {
        for j in 0..6 {
            let a = tau[j].abs();
            self.effort[j] += T::splat(self.step) * a;
            self.tau_peak[j] = self.tau_peak[j].max(a);
            if self.control_steps > 0 {
                self.chattering[j] += (tau[j] - self.prev_tau[j]).abs();
            }
        }
        self.prev_tau = *tau;
        self.control_steps += 1;
        self.saturated += T::select(saturated, T::one(), T::zero());
    }

    /// [`cost_lower_bound`](MetricsAccumulator::cost_lower_bound) of every lane.
    #[inline(always)]
    pub fn cost_lower_bound_lanes(&self) -> T {
        let ise: [T; 6] = std::array::from_fn(|j| self.ise[j]);
        let iae: [T; 6] = std::array::from_fn(|j| self.iae[j]);
        let mp = match self.mp_mode {
            MpMode::Offset => self.mp_offset(),
            MpMode::Literal => {
                std::array::from_fn(|j| T::splat(100.0) * (self.literal[j] * T::splat(1.0 - 1e-6)))
            }
            MpMode::Textbook => self.mp_textbook(),
        };
        cost_of(&ise, &iae, &mp)
    }

    /// Mp_j of [`MpMode::Offset`] (percent).
    #[inline]
    fn mp_offset(&self) -> [T; 6] {
        std::array::from_fn(|j| {
            let e0 = self.e0[j].abs();
            let mp = T::splat(100.0) * self.crossing[j].max(T::zero()) / e0;
            T::select(e0.lt(T::splat(MP_EPSILON)), T::zero(), mp)
        })
    }

    /// Mp_j of [`MpMode::Literal`] (percent).
    #[inline]
    fn mp_literal(&self) -> [T; 6] {
        std::array::from_fn(|j| T::splat(100.0) * self.literal[j])
    }

    /// Mp_j of [`MpMode::Textbook`] (percent).
    #[inline]
    fn mp_textbook(&self) -> [T; 6] {
        std::array::from_fn(|j| {
            let f = self.step_targets[j];
            if f == 0.0 {
                T::zero()
            } else {
                T::splat(100.0) * self.beyond[j] / T::splat(f.abs())
            }
        })
    }
}

/// J of paper eq. (58) from its terms, the one expression [`MetricsAccumulator::finish`] and
/// [`MetricsAccumulator::cost_lower_bound`] share (summed from −0 in DOF order, as
/// `Iterator::sum` of `f64` does).
#[inline]
fn cost_of<T: Real>(ise: &[T; 6], iae: &[T; 6], mp: &[T; 6]) -> T {
    let mut total = T::splat(-0.0);
    for j in 0..6 {
        total += ise[j] + iae[j] + mp[j] / T::splat(4.0);
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;
    use auv_core::tracking_error;

    /// Pushes e(t_k) for k = 0..=T/h in DOF 0 (others zero).
    fn run(h: f64, t_end: f64, f: impl Fn(f64) -> f64) -> Metrics {
        let mut m = MetricsAccumulator::new(h, DEFAULT_SETTLE_TIME).unwrap();
        let n = (t_end / h).round() as usize;
        for k in 0..=n {
            let mut e = Eta::zeros();
            e[0] = f(k as f64 * h);
            m.push_error(&e);
        }
        m.finish()
    }

    #[test]
    fn t5_exponential_decay() {
        let (e0, tau0, t_end) = (2.0, 1.5, 20.0);
        let m = run(1e-3, t_end, |t: f64| e0 * (-t / tau0).exp());
        let ise = e0 * e0 * tau0 / 2.0 * (1.0 - (-2.0 * t_end / tau0).exp());
        let iae = e0 * tau0 * (1.0 - (-t_end / tau0).exp());
        assert!(
            (m.ise_dof[0] - ise).abs() < 1e-4 && (ise - 3.0).abs() < 1e-4,
            "{}",
            m.ise_dof[0]
        );
        assert!(
            (m.iae_dof[0] - iae).abs() < 1e-4 && (iae - 3.0).abs() < 1e-4,
            "{}",
            m.iae_dof[0]
        );
        assert_eq!(m.mp_dof[0], 0.0);
        assert!((m.cost - (m.ise_dof[0] + m.iae_dof[0])).abs() < 1e-12);
        assert_eq!(m.samples, 20_001);
    }

    #[test]
    fn t5_overshoot_of_a_step() {
        // Second-order step response with exactly 20 % overshoot: e = 1 − y.
        let ln = 0.2f64.ln();
        let zeta = -ln / (std::f64::consts::PI.powi(2) + ln * ln).sqrt();
        let wn = 2.0;
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let phi = (1.0 - zeta * zeta).sqrt().atan2(zeta);
        let y = |t: f64| {
            1.0 - (-zeta * wn * t).exp() * (wd * t + phi).sin() / (1.0 - zeta * zeta).sqrt()
        };
        let m = run(1e-3, 20.0, |t| 1.0 - y(t));
        assert!((m.mp_dof[0] - 20.0).abs() < 1e-3, "{}", m.mp_dof[0]);
        // A DOF that starts on its reference has Mp = 0 even if it moves later.
        let m = run(1e-3, 20.0, |t| 0.5 * (t).sin() * 1e-4f64.max(t.min(1.0)));
        assert_eq!(m.mp_dof[0], 0.0);
        // Negative initial offsets count crossings upward.
        let m = run(1e-2, 10.0, |t| -(1.0 - y(t)));
        assert!((m.mp_dof[0] - 20.0).abs() < 1e-2, "{}", m.mp_dof[0]);
    }

    #[test]
    fn t5_angle_wrap() {
        let e = tracking_error(
            &Eta::new(0.0, 0.0, 0.0, 3.1, 0.0, 0.0),
            &Eta::new(0.0, 0.0, 0.0, -3.1, 0.0, 0.0),
        );
        assert!((e[3] - (6.2 - std::f64::consts::TAU)).abs() < 1e-12);
        assert!((e[3] + 0.083).abs() < 1e-3);
        let mut m = MetricsAccumulator::new(0.5, 0.0).unwrap();
        for _ in 0..3 {
            m.push_error(&e);
        }
        let r = m.finish();
        assert!((r.iae_dof[3] - e[3].abs()).abs() < 1e-12);
        assert!((r.rms_error.unwrap()[3] - e[3].abs()).abs() < 1e-12);
    }

    #[test]
    fn control_metrics() {
        let mut m = MetricsAccumulator::new(0.1, 0.0).unwrap();
        let taus = [1.0, -2.0, 3.0, 3.0];
        for (k, &t) in taus.iter().enumerate() {
            let mut tau = Tau::zeros();
            tau[1] = t;
            m.push_control(&tau, k == 1);
        }
        let r = m.finish();
        assert!((r.effort_dof[1] - 0.1 * 9.0).abs() < 1e-12);
        assert!((r.chattering_dof[1] - 8.0).abs() < 1e-12);
        assert_eq!(r.tau_peak[1], 3.0);
        assert_eq!(r.saturation_fraction, 0.25);
        assert_eq!(r.chattering, 8.0);
    }

    proptest::proptest! {
        /// A constant error: ISE = e²T and IAE = |e|T exactly (trapezoid), no crossing (Mp 0),
        /// and the cost is their sum.
        #[test]
        fn constant_error_integrals(e in proptest::array::uniform6(-5.0f64..5.0), n in 1usize..400) {
            let h = 0.01;
            let mut m = MetricsAccumulator::new(h, 0.0).unwrap();
            let e = Eta::from_row_slice(&e);
            for _ in 0..=n {
                m.push_error(&e);
            }
            let r = m.finish();
            let t = n as f64 * h;
            for j in 0..6 {
                proptest::prop_assert!((r.ise_dof[j] - e[j] * e[j] * t).abs() < 1e-9 * (1.0 + e[j] * e[j] * t));
                proptest::prop_assert!((r.iae_dof[j] - e[j].abs() * t).abs() < 1e-9 * (1.0 + e[j].abs() * t));
                proptest::prop_assert_eq!(r.mp_dof[j], 0.0);
                proptest::prop_assert!((r.peak_error.unwrap()[j] - e[j].abs()).abs() < 1e-15);
            }
            proptest::prop_assert!((r.cost - (r.ise + r.iae)).abs() < 1e-9 * (1.0 + r.cost));
        }
    }

    #[test]
    fn literal_and_textbook_overshoot() {
        // Step of 1 in z (DOF 2) with exactly 20 % overshoot, ζ = y(t), e = 1 − y.
        let ln = 0.2f64.ln();
        let zeta = -ln / (std::f64::consts::PI.powi(2) + ln * ln).sqrt();
        let (wn, h) = (2.0, 1e-3);
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let phi = (1.0 - zeta * zeta).sqrt().atan2(zeta);
        let y = |t: f64| {
            1.0 - (-zeta * wn * t).exp() * (wd * t + phi).sin() / (1.0 - zeta * zeta).sqrt()
        };
        let mut targets = [0.0; 6];
        targets[2] = 1.0;
        for mode in [MpMode::Offset, MpMode::Literal, MpMode::Textbook] {
            let mut m = MetricsAccumulator::new(h, DEFAULT_SETTLE_TIME)
                .unwrap()
                .with_mp(mode, targets);
            let mut lit: f64 = 0.0;
            for k in 0..=10_000 {
                let z = y(k as f64 * h);
                let (mut e, mut eta) = (Eta::zeros(), Eta::zeros());
                (e[2], eta[2]) = (1.0 - z, z);
                if z.abs() >= MP_LITERAL_MIN_OUTPUT {
                    lit = lit.max(100.0 * (1.0 - z) / z.abs());
                }
                m.push_sample(&e, &eta);
            }
            let r = m.finish();
            assert!((r.mp_textbook_dof[2] - 20.0).abs() < 1e-3, "{r:?}");
            assert!((r.mp_offset_dof[2] - 20.0).abs() < 1e-3);
            assert!((r.mp_literal_dof[2] - lit).abs() < 1e-12 * lit, "{lit}");
            // The first sample above 0.1 m is about 900 % behind its reference.
            assert!(lit > 500.0, "{lit}");
            assert_eq!(r.mp_textbook_dof[0], 0.0);
            let chosen = match mode {
                MpMode::Offset => r.mp_offset_dof,
                MpMode::Literal => r.mp_literal_dof,
                MpMode::Textbook => r.mp_textbook_dof,
            };
            assert_eq!(r.mp_dof, chosen);
            assert_eq!(r.mp_mode, mode);
            assert!((r.cost_transient + r.cost_steady - r.cost).abs() < 1e-12 * r.cost);
        }
        // Negative steps count excursions below the target; angles are wrapped.
        let mut targets = [0.0; 6];
        targets[5] = -1.0;
        let mut m = MetricsAccumulator::new(0.1, 0.0)
            .unwrap()
            .with_mp(MpMode::Textbook, targets);
        for z in [0.0, -0.5, -1.25, -1.0, -1.0 + std::f64::consts::TAU] {
            let mut eta = Eta::zeros();
            eta[5] = z;
            m.push_sample(&Eta::zeros(), &eta);
        }
        assert!((m.finish().mp_textbook_dof[5] - 25.0).abs() < 1e-12);
        // Only |ζ| ≥ 0.1 counts for the literal Mp, and it is never negative.
        let mut m = MetricsAccumulator::new(0.1, 0.0).unwrap();
        for (e, z) in [(5.0, 0.05), (0.1, 0.5), (-0.3, 0.6)] {
            let (mut ev, mut eta) = (Eta::zeros(), Eta::zeros());
            (ev[0], eta[0]) = (e, z);
            (ev[1], eta[1]) = (-e, z);
            m.push_sample(&ev, &eta);
        }
        let r = m.finish();
        assert!((r.mp_literal_dof[0] - 20.0).abs() < 1e-12, "{r:?}");
        assert!((r.mp_literal_dof[1] - 50.0).abs() < 1e-12, "{r:?}");
    }

    #[test]
    fn the_cost_splits_at_the_settling_time() {
        // A constant error: ISE + IAE accrue at (e² + |e|) per second.
        let e = 0.5;
        let m = run(0.01, 20.0, |_| e);
        let rate = e * e + e;
        assert!(
            (m.cost_transient - 5.0 * rate).abs() < 1e-9,
            "{}",
            m.cost_transient
        );
        assert!(
            (m.cost_steady - 15.0 * rate).abs() < 1e-9,
            "{}",
            m.cost_steady
        );
        assert!((m.cost_transient + m.cost_steady - m.cost).abs() < 1e-12 * m.cost);
        // The existing totals are untouched by the split.
        assert!((m.ise + m.iae - m.cost).abs() < 1e-12 * m.cost);
        // Overshoot goes to the transient part.
        let m = run(0.01, 10.0, |t| if t < 1.0 { 1.0 } else { -0.5 });
        assert!((m.mp_dof[0] - 50.0).abs() < 1e-12);
        let steady = 5.0 * (0.25 + 0.5);
        assert!((m.cost_steady - steady).abs() < 1e-9, "{}", m.cost_steady);
        assert!((m.cost_transient + m.cost_steady - m.cost).abs() < 1e-12 * m.cost);
    }

    #[test]
    fn settling_window_and_bad_settings() {
        // Error 1 before 5 s, 0.1 after: RMS and peak see only the latter.
        let m = run(0.01, 10.0, |t| if t < 4.999 { 1.0 } else { 0.1 });
        assert!(
            (m.rms_error.unwrap()[0] - 0.1).abs() < 1e-12
                && (m.peak_error.unwrap()[0] - 0.1).abs() < 1e-12
        );
        // A run that ends before the settling time has no settled window: absent, not 0.
        let short = run(0.01, 3.0, |_| 1.0);
        assert_eq!((short.rms_error, short.peak_error), (None, None));
        assert!(short.cost > 0.0);
        assert!(MetricsAccumulator::new(0.0, 1.0).is_err());
        assert!(MetricsAccumulator::new(0.01, -1.0).is_err());
    }

    /// Four runs' samples pushed in lanes give each run's accumulator bit for bit: every
    /// metric, the lower bound at every step, in each Mp definition, with samples that cross
    /// zero, saturate now and then, sit below the literal Mp's output floor and wrap angles.
    #[test]
    fn lanes_accumulate_what_each_run_accumulates() {
        use auvlab_simd::{F64x4, Mask4};
        let mut rng = crate::testing::TestRng(0x2545_f491_4f6c_dd1d);
        let mut rnd = move || rng.sym();
        let targets = [4.0, 0.0, -1.5, 0.0, 0.1, -3.0];
        for mode in [MpMode::Offset, MpMode::Literal, MpMode::Textbook] {
            let one = MetricsAccumulator::new(0.01, 0.5)
                .unwrap()
                .with_mp(mode, targets);
            let mut runs = [one.clone(), one.clone(), one.clone(), one.clone()];
            let mut lanes = MetricsAccumulator::<F64x4>::splat(&one);
            for k in 0..300 {
                let scale = [0.05, 1.0, 4.0, 0.5];
                let es: Vec<Eta> = (0..4)
                    .map(|i| Eta::from_fn(|_, _| scale[i] * rnd()))
                    .collect();
                let etas: Vec<Eta> = (0..4)
                    .map(|i| Eta::from_fn(|_, _| 4.0 * scale[i] * rnd()))
                    .collect();
                let taus: Vec<Tau> = (0..4).map(|_| Tau::from_fn(|_, _| 100.0 * rnd())).collect();
                let sat = [k % 3 == 0, k % 5 == 0, false, true];
                let pack = |v: &[Eta]| Vec6Of::<F64x4>::from_fn(|j, _| F64x4::from_fn(|i| v[i][j]));
                lanes.push_sample_lanes(&pack(&es), &pack(&etas));
                lanes.push_control_lanes(&pack(&taus), Mask4::new(sat));
                let lb = lanes.cost_lower_bound_lanes();
                for (i, r) in runs.iter_mut().enumerate() {
                    r.push_sample(&es[i], &etas[i]);
                    r.push_control(&taus[i], sat[i]);
                    assert_eq!(
                        lb.lane(i).to_bits(),
                        r.cost_lower_bound().to_bits(),
                        "{mode:?} step {k} lane {i}"
                    );
                }
            }
            for (i, r) in runs.iter().enumerate() {
                assert_eq!(
                    format!("{:?}", lanes.lane(i).finish()),
                    format!("{:?}", r.finish()),
                    "{mode:?} lane {i}"
                );
                assert_eq!(&lanes.lane(i), r);
            }
        }
    }
}
