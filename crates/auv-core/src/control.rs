//! The control vocabulary shared by every controller: references, measurements, and the
//! [`Controller`] trait.
//!
//! A closed loop calls [`Controller::control`] once per control step with the measured state
//! and the reference; the returned input is held over the step (zero-order hold). The
//! controller owns its internal state (adaptive weights, integrators) and [`Controller::reset`]
//! returns it to its initial value.

use crate::{ControlInput, Eta, Nu};
use auvlab_simd::{Mask as _, Real};
use nalgebra::SVector;

/// The reference at one instant: pose η_d and its first two time derivatives (earth frame,
/// angles continuous, i.e. not wrapped).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferencePoint {
    /// η_d = [x, y, z, φ, θ, ψ] (m, rad).
    pub eta: Eta,
    /// η̇_d.
    pub eta_dot: Eta,
    /// η̈_d.
    pub eta_ddot: Eta,
}

/// A reference trajectory with analytic derivatives.
pub trait Reference: Send + Sync {
    /// The reference at time `t` (s). Defined for every t ≥ 0 (held or extrapolated past
    /// the nominal duration, as the implementation documents).
    fn at(&self, t: f64) -> ReferencePoint;
    /// Nominal duration (s) of the manoeuvre.
    fn duration(&self) -> f64;
    /// A short name, for reports.
    fn name(&self) -> &str;
}

impl<R: Reference + ?Sized> Reference for &R {
    fn at(&self, t: f64) -> ReferencePoint {
        (**self).at(t)
    }
    fn duration(&self) -> f64 {
        (**self).duration()
    }
    fn name(&self) -> &str {
        (**self).name()
    }
}

/// What a controller measures: the full state (the paper assumes exact state feedback).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// η = [x, y, z, φ, θ, ψ], angles continuous.
    pub eta: Eta,
    /// ν = [u, v, w, p, q, r].
    pub nu: Nu,
}

/// One control step's output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput {
    /// The input to hold over the step (after the controller's own saturation).
    pub input: ControlInput,
    /// `true` when the controller had to saturate this step.
    pub saturated: bool,
}

/// A feedback controller for the 6-DOF vehicle.
pub trait Controller: Send {
    /// A short name, for reports (`ans`, `qpso-mpc`, …).
    fn name(&self) -> &str;
    /// The control period (s) the controller was built for.
    fn period(&self) -> f64;
    /// Returns every internal state (weights, integrators, filters) to its initial value.
    fn reset(&mut self);
    /// One control step at time `t`.
    fn control(
        &mut self,
        t: f64,
        measured: &Measurement,
        reference: &dyn Reference,
    ) -> ControlOutput;
}

/// Wraps an angle to (−π, π].
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let r = (a + PI).rem_euclid(TAU) - PI;
    if r == -PI { PI } else { r }
}

/// Tracking error e = η_d − η with the three angle errors wrapped to (−π, π] (the paper's
/// sign convention, `docs/controllers.md#conventions`: e = ζ₁ᵈ − ζ₁ of paper eq. (9)).
///
/// Each angle error is wrapped exactly as [`wrap_angle`] wraps it, without its `fmod` in the
/// common case: an error a with a + π ∈ [0, 2π) has (a + π) mod 2π = a + π exactly, so the
/// wrapped value is (a + π) − π; any other error goes through [`wrap_angle`]. The result is
/// bit for bit `wrap_angle` applied to each angle (test `tracking_error_is_wrap_angle_bit_for_bit`).
///
/// Generic over the lane type (`f64`, or four runs in `auvlab_simd::F64x4`): the common case
/// is a select per lane, and [`wrap_angle`] is called lane by lane only when some lane needs
/// it, so every lane is bit for bit the `f64` result (test `tracking_error_lanes_are_scalar`).
#[inline(always)]
pub fn tracking_error<T: Real>(
    reference: &SVector<T, 6>,
    measured: &SVector<T, 6>,
) -> SVector<T, 6> {
    use std::f64::consts::{PI, TAU};
    let mut e = reference - measured;
    for i in 3..6 {
        let a = e[i];
        let x = a + T::splat(PI);
        let fast = x.ge(T::zero()) & x.lt(T::splat(TAU));
        let r = x - T::splat(PI);
        let r = T::select(r.eq(T::splat(-PI)), T::splat(PI), r);
        e[i] = if fast.all() {
            r
        } else {
            T::select(fast, r, a.map(wrap_angle))
        };
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_and_error() {
        assert!((wrap_angle(6.2) - (6.2 - std::f64::consts::TAU)).abs() < 1e-15);
        assert_eq!(wrap_angle(std::f64::consts::PI), std::f64::consts::PI);
        assert_eq!(wrap_angle(-std::f64::consts::PI), std::f64::consts::PI);
        let e = tracking_error(
            &Eta::new(1.0, 0.0, 0.0, 3.1, 0.0, 0.0),
            &Eta::new(0.5, 0.0, 0.0, -3.1, 0.0, 0.0),
        );
        assert!((e[0] - 0.5).abs() < 1e-15);
        assert!(
            (e[3] - (6.2 - std::f64::consts::TAU)).abs() < 1e-12,
            "{}",
            e[3]
        );
    }

    #[test]
    fn tracking_error_is_wrap_angle_bit_for_bit() {
        use std::f64::consts::PI;
        let mut state = 0x1234_5678_9abc_def1u64;
        let mut specials = vec![
            0.0,
            -0.0,
            PI,
            -PI,
            2.0 * PI,
            -2.0 * PI,
            3.0 * PI,
            1e-17,
            -1e-17,
            1e10,
            -7.5,
        ];
        for _ in 0..200_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let u = (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
            specials.push(u * 20.0);
        }
        specials.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
        for &a in &specials {
            for b in [0.0, 0.3, -PI, PI - 1e-16] {
                let r = Eta::new(1.0, 2.0, 3.0, a, b - a, a + b);
                let m = Eta::new(0.5, -1.0, 0.0, b, a, -b);
                let mut want = r - m;
                for i in 3..6 {
                    want[i] = wrap_angle(want[i]);
                }
                let got = tracking_error(&r, &m);
                for j in 0..6 {
                    assert_eq!(got[j].to_bits(), want[j].to_bits(), "{a} {b} {j}");
                }
            }
        }
    }

    /// Lanes of [`tracking_error`] are the scalar function, bit for bit, with lanes on the
    /// fast path and lanes through `wrap_angle` side by side.
    #[test]
    fn tracking_error_lanes_are_scalar() {
        use auvlab_simd::{F64x4, Real as _};
        use std::f64::consts::PI;
        let specials = [
            0.0,
            -0.0,
            PI,
            -PI,
            PI + 1e-15,
            -PI - 1e-15,
            2.0 * PI,
            -2.0 * PI,
            3.0 * PI,
            1e-17,
            1e10,
            -7.5,
            1e300,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.3,
            -3.0,
            4e-16,
        ];
        let pack = |v: &[Eta; 4]| SVector::<F64x4, 6>::from_fn(|j, _| F64x4::from_fn(|i| v[i][j]));
        for w in specials.windows(4) {
            for b in [0.0, 0.3, -PI, PI - 1e-16, 5.0] {
                let r: [Eta; 4] =
                    std::array::from_fn(|i| Eta::new(1.0, 2.0, 3.0, w[i], b - w[i], w[i] + b));
                let m: [Eta; 4] = std::array::from_fn(|i| Eta::new(0.5, -1.0, w[i], b, w[i], -b));
                let got = tracking_error(&pack(&r), &pack(&m));
                for i in 0..4 {
                    let want = tracking_error(&r[i], &m[i]);
                    for j in 0..6 {
                        assert_eq!(
                            got[j].lane(i).to_bits(),
                            want[j].to_bits(),
                            "{w:?} {b} {i} {j}"
                        );
                    }
                }
            }
        }
    }
}
