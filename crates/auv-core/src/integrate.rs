//! Integrators: classical RK4 at a fixed step, and adaptive Dormand–Prince 5(4).

use crate::{AddScaled, CoreError, Dynamics, StateVector};

/// Classical fourth-order Runge–Kutta at a fixed step; the input is held over the step.
///
/// It allocates nothing: four derivative evaluations and four linear combinations per step,
/// then [`Dynamics::project`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4 {
    h: f64,
}

impl Rk4 {
    /// RK4 with step `h` (s). `h` must be finite and positive.
    pub fn new(h: f64) -> Result<Self, CoreError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(CoreError::invalid("step", h, "must be finite and > 0"));
        }
        Ok(Self { h })
    }

    /// The step size (s).
    #[inline]
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// One step from `(t, x)` with input `u` held over `[t, t + h]`.
    #[inline]
    pub fn step<D: Dynamics>(&self, sys: &D, t: f64, x: &D::State, u: &D::Input) -> D::State {
        let mut next = Self::stages(self.h, t, x, |t, x: &D::State| sys.derivative(t, x, u));
        sys.project(&mut next);
        next
    }

    /// The four stages of classical RK4 for the vector field `f(t, x)` over one step of
    /// size `h` from `(t, x)`, and their combination x + h/6·k₁ + h/3·k₂ + h/3·k₃ + h/6·k₄,
    /// without a projection: [`Rk4::step`] is this followed by [`Dynamics::project`]. For a
    /// caller that holds more than the input over a step (a pre-summed force, a sampled
    /// environment) and must give the same bits as `step` (same stage times, same operation
    /// order). No allocation.
    #[inline(always)]
    pub fn stages<S: AddScaled>(h: f64, t: f64, x: &S, mut f: impl Stage<S>) -> S {
        // One call of `f` in a loop, not four: a caller's stage function is then inlined
        // once (into an AVX2 build of the caller, say) instead of four times.
        let mut k = [*x; 4];
        for s in 0..4 {
            let (ts, xs) = match s {
                0 => (t, *x),
                3 => (t + h, x.add_scaled(h, &k[2])),
                _ => (t + 0.5 * h, x.add_scaled(0.5 * h, &k[s - 1])),
            };
            k[s] = f.eval(ts, &xs);
        }
        x.add_scaled(h / 6.0, &k[0])
            .add_scaled(h / 3.0, &k[1])
            .add_scaled(h / 3.0, &k[2])
            .add_scaled(h / 6.0, &k[3])
    }
}

/// The stage function of [`Rk4::stages`]: ẋ at `(t, x)`. Every closure `FnMut(f64, &S) -> S`
/// is one; a hot caller implements it on a struct of its own with an `#[inline(always)]`
/// `eval`, so that the one call in the stage loop is compiled into the caller (into an AVX2
/// build of the caller, say) rather than left out of line.
pub trait Stage<S> {
    /// ẋ at `(t, x)`.
    fn eval(&mut self, t: f64, x: &S) -> S;
}

impl<S, F: FnMut(f64, &S) -> S> Stage<S> for F {
    #[inline(always)]
    fn eval(&mut self, t: f64, x: &S) -> S {
        self(t, x)
    }
}

/// Settings of [`DormandPrince45`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct DormandPrinceSettings {
    /// Relative tolerance per component.
    pub rtol: f64,
    /// Absolute tolerance per component.
    pub atol: f64,
    /// Initial step (s).
    pub h_init: f64,
    /// Smallest step allowed before giving up (s).
    pub h_min: f64,
    /// Largest step allowed (s).
    pub h_max: f64,
    /// Step budget for one call.
    pub max_steps: usize,
}

impl Default for DormandPrinceSettings {
    fn default() -> Self {
        Self {
            rtol: 1e-10,
            atol: 1e-12,
            h_init: 1e-3,
            h_min: 1e-12,
            h_max: 0.1,
            max_steps: 10_000_000,
        }
    }
}

impl DormandPrinceSettings {
    /// These settings with relative tolerance `rtol` and absolute tolerance `atol`.
    ///
    /// ```
    /// use auv_core::DormandPrinceSettings;
    ///
    /// let s = DormandPrinceSettings::default().with_tolerances(1e-13, 1e-14);
    /// assert_eq!((s.rtol, s.atol), (1e-13, 1e-14));
    /// ```
    #[must_use]
    pub fn with_tolerances(mut self, rtol: f64, atol: f64) -> Self {
        self.rtol = rtol;
        self.atol = atol;
        self
    }
}

/// Adaptive Dormand–Prince 5(4) (Dormand & Prince 1980; Hairer, Nørsett & Wanner, *Solving
/// ODEs I*, Table 5.2) with local extrapolation, FSAL, and the standard elementary step-size
/// controller. Used by tests as an accuracy oracle for [`Rk4`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DormandPrince45 {
    settings: DormandPrinceSettings,
}

/// Counters of one adaptive integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DormandPrinceStats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Derivative evaluations.
    pub evaluations: usize,
}

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error coefficients: b (5th order) − b* (4th order).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

impl DormandPrince45 {
    /// An integrator with the given settings (validated).
    pub fn new(settings: DormandPrinceSettings) -> Result<Self, CoreError> {
        let check = |field: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(CoreError::invalid(field, v, "must be finite and > 0"))
            }
        };
        check("rtol", settings.rtol)?;
        check("atol", settings.atol)?;
        check("h_init", settings.h_init)?;
        check("h_min", settings.h_min)?;
        check("h_max", settings.h_max)?;
        Ok(Self { settings })
    }

    /// Integrates from `(t0, x0)` with `u` held constant and returns the state at each of
    /// `times` (which must be non-decreasing and ≥ `t0`). Steps land exactly on each time.
    pub fn solve_at<D: Dynamics>(
        &self,
        sys: &D,
        t0: f64,
        x0: &D::State,
        u: &D::Input,
        times: &[f64],
    ) -> Result<(Vec<D::State>, DormandPrinceStats), CoreError> {
        let s = &self.settings;
        let mut stats = DormandPrinceStats::default();
        let mut out = Vec::with_capacity(times.len());
        let mut t = t0;
        let mut x = *x0;
        let mut h = s.h_init.min(s.h_max);
        let mut k1 = sys.derivative(t, &x, u);
        stats.evaluations += 1;
        for &t_out in times {
            if t_out < t {
                return Err(CoreError::invalid(
                    "times",
                    t_out,
                    "output times must be non-decreasing and not before t0",
                ));
            }
            while t < t_out {
                if stats.accepted + stats.rejected >= s.max_steps {
                    return Err(CoreError::TooManySteps {
                        steps: stats.accepted + stats.rejected,
                        t_end: t_out,
                    });
                }
                let remaining = t_out - t;
                let last = h >= remaining;
                let h_try = if last { remaining } else { h };
                let k2 = sys.derivative(t + C2 * h_try, &x.add_scaled(h_try * A21, &k1), u);
                let x3 = x.add_scaled(h_try * A31, &k1).add_scaled(h_try * A32, &k2);
                let k3 = sys.derivative(t + C3 * h_try, &x3, u);
                let x4 = x
                    .add_scaled(h_try * A41, &k1)
                    .add_scaled(h_try * A42, &k2)
                    .add_scaled(h_try * A43, &k3);
                let k4 = sys.derivative(t + C4 * h_try, &x4, u);
                let x5 = x
                    .add_scaled(h_try * A51, &k1)
                    .add_scaled(h_try * A52, &k2)
                    .add_scaled(h_try * A53, &k3)
                    .add_scaled(h_try * A54, &k4);
                let k5 = sys.derivative(t + C5 * h_try, &x5, u);
                let x6 = x
                    .add_scaled(h_try * A61, &k1)
                    .add_scaled(h_try * A62, &k2)
                    .add_scaled(h_try * A63, &k3)
                    .add_scaled(h_try * A64, &k4)
                    .add_scaled(h_try * A65, &k5);
                let k6 = sys.derivative(t + h_try, &x6, u);
                let x_new = x
                    .add_scaled(h_try * B1, &k1)
                    .add_scaled(h_try * B3, &k3)
                    .add_scaled(h_try * B4, &k4)
                    .add_scaled(h_try * B5, &k5)
                    .add_scaled(h_try * B6, &k6);
                let k7 = sys.derivative(t + h_try, &x_new, u);
                stats.evaluations += 6;
                // Error estimate (5th minus embedded 4th order), scaled RMS norm.
                let (c1, c3, c4) = (k1.components(), k3.components(), k4.components());
                let (c5, c6, c7) = (k5.components(), k6.components(), k7.components());
                let (xa, xb) = (x.components(), x_new.components());
                let mut err_vec = 0.0;
                for i in 0..xa.len() {
                    let e = h_try
                        * (E1 * c1[i]
                            + E3 * c3[i]
                            + E4 * c4[i]
                            + E5 * c5[i]
                            + E6 * c6[i]
                            + E7 * c7[i]);
                    let sc = s.atol + s.rtol * xa[i].abs().max(xb[i].abs());
                    err_vec += (e / sc) * (e / sc);
                }
                let n = xa.len().max(1) as f64;
                let err = (err_vec / n).sqrt();
                if !err.is_finite() {
                    h = h_try * 0.1;
                    stats.rejected += 1;
                    if h < s.h_min {
                        return Err(CoreError::NonFinite { t });
                    }
                    continue;
                }
                let factor = if err == 0.0 {
                    5.0
                } else {
                    (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
                };
                if err <= 1.0 {
                    t = if last { t_out } else { t + h_try };
                    x = x_new;
                    sys.project(&mut x);
                    k1 = if last {
                        // `project` may have moved x; recompute to stay consistent.
                        stats.evaluations += 1;
                        sys.derivative(t, &x, u)
                    } else {
                        k7
                    };
                    stats.accepted += 1;
                    if !last {
                        h = (h_try * factor).min(s.h_max);
                    }
                } else {
                    stats.rejected += 1;
                    h = h_try * factor.min(1.0);
                    if h < s.h_min {
                        return Err(CoreError::StepSizeUnderflow {
                            t,
                            h,
                            h_min: s.h_min,
                        });
                    }
                }
            }
            out.push(x);
        }
        Ok((out, stats))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::SVector;

    /// Harmonic oscillator ẍ = −x.
    struct Osc;
    impl Dynamics for Osc {
        type State = SVector<f64, 2>;
        type Input = ();
        fn derivative(&self, _t: f64, x: &Self::State, _u: &()) -> Self::State {
            SVector::<f64, 2>::new(x[1], -x[0])
        }
    }

    #[test]
    fn rk4_is_fourth_order() {
        let x0 = SVector::<f64, 2>::new(1.0, 0.0);
        let err = |h: f64| {
            let rk = Rk4::new(h).unwrap();
            let n = (1.0 / h).round() as usize;
            let mut x = x0;
            for i in 0..n {
                x = rk.step(&Osc, i as f64 * h, &x, &());
            }
            (x[0] - 1f64.cos()).abs()
        };
        let ratio = err(0.02) / err(0.01);
        assert!((14.0..18.0).contains(&ratio), "ratio {ratio}");
    }

    #[test]
    fn dopri_hits_tolerance_and_output_times() {
        let dp = DormandPrince45::new(DormandPrinceSettings::default()).unwrap();
        let times: Vec<f64> = (0..=10).map(|i| i as f64).collect();
        let (xs, stats) = dp
            .solve_at(&Osc, 0.0, &SVector::<f64, 2>::new(1.0, 0.0), &(), &times)
            .unwrap();
        for (t, x) in times.iter().zip(&xs) {
            assert!((x[0] - t.cos()).abs() < 1e-8, "t={t}: {}", x[0]);
        }
        assert!(stats.accepted > 10);
    }

    #[test]
    fn bad_settings_are_named() {
        let e = Rk4::new(0.0).unwrap_err();
        assert!(e.to_string().contains("step"));
        let e = DormandPrince45::new(DormandPrinceSettings {
            rtol: -1.0,
            ..Default::default()
        })
        .unwrap_err();
        assert!(e.to_string().contains("rtol"));
    }
}
