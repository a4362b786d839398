//! The paper's cost (eq. 58, made well-defined by controllers spec §1.9) and the extra
//! metrics of spec §6.2, accumulated online, one sample per step, no per-step storage.
//!
//! On the step grid t_k = k·h, k = 0..N, with e_k = η_d(t_k) − η(t_k) (angles wrapped):
//!
//! ```text
//! ISE_j = Σ_k h (e²_j,k + e²_j,k+1)/2          IAE_j = Σ_k h (|e_j,k| + |e_j,k+1|)/2   (trapezoid)
//! Mp_j  = 0 if |e_j,0| < 1e-3, else 100 · max(0, max_k(−sgn(e_j,0) e_j,k)) / |e_j,0|   [%]
//! J     = Σ_j (ISE_j + IAE_j + Mp_j/4)                                               (eq. 58)
//! ```
//!
//! Control metrics over the N inputs τ_k held on [t_k, t_k+1) (zero-order hold):
//! effort_j = ∫|τ_j| dt = Σ_k h|τ_j,k| (exact for the held input; N or N·m times s),
//! chattering_j = Σ_k |τ_j,k+1 − τ_j,k| (total variation, N or N·m; spec §6.2's TV_j is this
//! divided by T), saturation fraction = saturated steps / N. Tracking after a settling time
//! t_s (default 5 s, spec §6.2): rms_j = √(mean over t_k ≥ t_s of e²_j,k) and
//! peak_j = max over t_k ≥ t_s of |e_j,k|.

use crate::ExperimentError;
use auv_core::{Eta, Tau};
use serde::Serialize;

/// |e_j(0)| below which a DOF counts as starting on its reference: Mp_j = 0 (spec §1.9).
pub const MP_EPSILON: f64 = 1e-3;

/// Default settling time (s) before the RMS and peak errors are taken (spec §6.2).
pub const DEFAULT_SETTLE_TIME: f64 = 5.0;

/// The metrics of one run (per DOF in the order x, y, z, φ, θ, ψ; forces X, Y, Z, K, M, N).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// J of eq. (58): Σ_j (ISE_j + IAE_j + Mp_j/4).
    pub cost: f64,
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
    /// Mp_j (percent of the initial offset).
    pub mp_dof: [f64; 6],
    /// ∫|τ_j| dt.
    pub effort_dof: [f64; 6],
    /// Total variation Σ_k |τ_j,k+1 − τ_j,k|.
    pub chattering_dof: [f64; 6],
    /// Peak |τ_j| over the run.
    pub tau_peak: [f64; 6],
    /// RMS error after the settling time.
    pub rms_error: [f64; 6],
    /// Peak |error| after the settling time.
    pub peak_error: [f64; 6],
    /// The settling time used (s).
    pub settle_time: f64,
    /// Fraction of control steps flagged saturated.
    pub saturation_fraction: f64,
    /// Error samples taken (N + 1 for a complete run).
    pub samples: usize,
    /// Control steps taken (N for a complete run).
    pub control_steps: usize,
}

/// Online accumulator of [`Metrics`]: push each error sample with [`push_error`] and each
/// applied input with [`push_control`].
///
/// [`push_error`]: MetricsAccumulator::push_error
/// [`push_control`]: MetricsAccumulator::push_control
#[derive(Debug, Clone, PartialEq)]
pub struct MetricsAccumulator {
    step: f64,
    settle_time: f64,
    samples: usize,
    e0: Eta,
    prev: Eta,
    ise: Eta,
    iae: Eta,
    /// max_k(−sgn(e_j,0) e_j,k).
    crossing: Eta,
    settled_sq: Eta,
    settled_n: usize,
    peak: Eta,
    effort: Tau,
    chattering: Tau,
    tau_peak: Tau,
    prev_tau: Tau,
    control_steps: usize,
    saturated: usize,
}

impl MetricsAccumulator {
    /// An accumulator for samples `step` seconds apart (finite, > 0), RMS and peak errors
    /// taken from `settle_time` on (finite, ≥ 0).
    pub fn new(step: f64, settle_time: f64) -> Result<Self, ExperimentError> {
        if !(step.is_finite() && step > 0.0) {
            return Err(ExperimentError::invalid(
                "step",
                step,
                "must be finite and > 0 (s)",
            ));
        }
        if !(settle_time.is_finite() && settle_time >= 0.0) {
            return Err(ExperimentError::invalid(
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
            crossing: z,
            settled_sq: z,
            settled_n: 0,
            peak: z,
            effort: z,
            chattering: z,
            tau_peak: z,
            prev_tau: z,
            control_steps: 0,
            saturated: 0,
        })
    }

    /// The tracking error e_k at t_k = k·h (k = the number of samples pushed so far), angles
    /// already wrapped (use [`auv_core::tracking_error`]).
    #[inline]
    pub fn push_error(&mut self, e: &Eta) {
        let k = self.samples;
        if k == 0 {
            self.e0 = *e;
        } else {
            let hh = 0.5 * self.step;
            for j in 0..6 {
                let (a, b) = (self.prev[j], e[j]);
                self.ise[j] += hh * (a * a + b * b);
                self.iae[j] += hh * (a.abs() + b.abs());
            }
        }
        for j in 0..6 {
            let s = -self.e0[j].signum() * e[j];
            if s > self.crossing[j] {
                self.crossing[j] = s;
            }
        }
        // Half a step of tolerance so that t_s = 5 s on a 0.01-s grid includes t = 5 s.
        if k as f64 * self.step >= self.settle_time - 0.5 * self.step {
            self.settled_n += 1;
            for j in 0..6 {
                self.settled_sq[j] += e[j] * e[j];
                self.peak[j] = self.peak[j].max(e[j].abs());
            }
        }
        self.prev = *e;
        self.samples += 1;
    }

    /// The input τ_k applied over [t_k, t_k+1), and whether the controller saturated it.
    #[inline]
    pub fn push_control(&mut self, tau: &Tau, saturated: bool) {
        for j in 0..6 {
            let a = tau[j].abs();
            self.effort[j] += self.step * a;
            self.tau_peak[j] = self.tau_peak[j].max(a);
            if self.control_steps > 0 {
                self.chattering[j] += (tau[j] - self.prev_tau[j]).abs();
            }
        }
        self.prev_tau = *tau;
        self.control_steps += 1;
        self.saturated += usize::from(saturated);
    }

    /// The metrics of the samples pushed so far.
    pub fn finish(&self) -> Metrics {
        let arr = |v: &Eta| -> [f64; 6] { std::array::from_fn(|j| v[j]) };
        let mp: [f64; 6] = std::array::from_fn(|j| {
            let e0 = self.e0[j].abs();
            if e0 < MP_EPSILON {
                0.0
            } else {
                100.0 * self.crossing[j].max(0.0) / e0
            }
        });
        let ise = arr(&self.ise);
        let iae = arr(&self.iae);
        let cost = (0..6).map(|j| ise[j] + iae[j] + mp[j] / 4.0).sum();
        let n = self.settled_n.max(1) as f64;
        let rms = std::array::from_fn(|j| {
            if self.settled_n == 0 {
                0.0
            } else {
                (self.settled_sq[j] / n).sqrt()
            }
        });
        Metrics {
            cost,
            ise: ise.iter().sum(),
            iae: iae.iter().sum(),
            mp: mp.iter().sum(),
            effort: self.effort.sum(),
            chattering: self.chattering.sum(),
            ise_dof: ise,
            iae_dof: iae,
            mp_dof: mp,
            effort_dof: arr(&self.effort),
            chattering_dof: arr(&self.chattering),
            tau_peak: arr(&self.tau_peak),
            rms_error: rms,
            peak_error: arr(&self.peak),
            settle_time: self.settle_time,
            saturation_fraction: if self.control_steps == 0 {
                0.0
            } else {
                self.saturated as f64 / self.control_steps as f64
            },
            samples: self.samples,
            control_steps: self.control_steps,
        }
    }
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
        assert!((r.rms_error[3] - e[3].abs()).abs() < 1e-12);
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
                proptest::prop_assert!((r.peak_error[j] - e[j].abs()).abs() < 1e-15);
            }
            proptest::prop_assert!((r.cost - (r.ise + r.iae)).abs() < 1e-9 * (1.0 + r.cost));
        }
    }

    #[test]
    fn settling_window_and_bad_settings() {
        // Error 1 before 5 s, 0.1 after: RMS and peak see only the latter.
        let m = run(0.01, 10.0, |t| if t < 4.999 { 1.0 } else { 0.1 });
        assert!((m.rms_error[0] - 0.1).abs() < 1e-12 && (m.peak_error[0] - 0.1).abs() < 1e-12);
        assert!(MetricsAccumulator::new(0.0, 1.0).is_err());
        assert!(MetricsAccumulator::new(0.01, -1.0).is_err());
    }
}
