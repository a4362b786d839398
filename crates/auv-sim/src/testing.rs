//! Support for controller tests: a set-point reference, the tracking check that every
//! controller's closed-loop tests apply, a scaled nominal model, a one-step force probe, and
//! what the lane tests of the controllers share (a one-point reference, a reproducible
//! stream, a moving reference, noisy measurements with non-finite values, parameters drawn
//! within or at their bounds).
//!
//! A controller crate's tests dev-depend on `auv-sim` and run the real references and the
//! real loop ([`crate::run_closed_loop`]) instead of local copies:
//!
//! ```
//! use auv_core::{Eta, Reference};
//! use auv_sim::testing::Hold;
//!
//! let p = Hold(Eta::new(1.0, 0.0, 2.0, 0.0, 0.0, 0.5)).at(3.0);
//! assert_eq!(p.eta[2], 2.0);
//! assert_eq!(p.eta_dot, Eta::zeros());
//! ```

use crate::closed_loop::{RunResult, TraceRecorder};
use auv_core::{
    ControlInput, Controller, Eta, Mat6, Measurement, NominalModel, Nu, Reference, ReferencePoint,
    Tau, Vec3,
};

/// A fixed set-point η_d (η̇_d = η̈_d = 0 at every t), for one-step tests of a control law.
/// Its nominal duration is 1 s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hold(pub Eta);

impl Reference for Hold {
    #[inline]
    fn at(&self, _t: f64) -> ReferencePoint {
        ReferencePoint {
            eta: self.0,
            eta_dot: Eta::zeros(),
            eta_ddot: Eta::zeros(),
        }
    }
    fn duration(&self) -> f64 {
        1.0
    }
    fn name(&self) -> &str {
        "hold"
    }
}

/// What a tracking run must achieve ([`assert_tracks`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingLimits {
    /// Bound on the peak position error after the settling time (m), each of x, y, z.
    pub position: f64,
    /// Bound on the peak attitude error after the settling time (rad), each of φ, θ, ψ.
    pub attitude: f64,
    /// Bound on the fraction of control steps flagged saturated.
    pub saturation: f64,
}

impl TrackingLimits {
    /// The acceptance of auvlab's controllers on an undisturbed reference: after 5 s every
    /// position error below 5 cm, every attitude error below 3°, at most 10 % of the steps
    /// saturated.
    pub const ACCEPTANCE: Self = Self {
        position: 0.05,
        attitude: 3.0 * std::f64::consts::PI / 180.0,
        saturation: 0.1,
    };
}

/// The largest peak error after the settling time over (x, y, z) (m) and over (φ, θ, ψ)
/// (rad), `None` when the run has no sample after it.
pub fn peak_errors(result: &RunResult) -> Option<(f64, f64)> {
    let p = result.metrics.peak_error?;
    let max = |s: &[f64]| s.iter().copied().fold(0.0, f64::max);
    Some((max(&p[..3]), max(&p[3..])))
}

/// Asserts that the run `name` tracked within `limits`: it did not diverge, each peak error
/// after the settling time is below its bound, the saturated fraction is below its bound,
/// and at every recorded sample of `trace` the state is finite and τ is finite and within
/// `tau_max` (to 1e-12 relative). Panics with the offending figure otherwise (test support).
pub fn assert_tracks(
    name: &str,
    result: &RunResult,
    trace: &TraceRecorder,
    tau_max: &Tau,
    limits: &TrackingLimits,
) {
    assert!(!result.diverged, "{name}: diverged: {:?}", result.reason);
    let peak = result
        .metrics
        .peak_error
        .unwrap_or_else(|| panic!("{name}: no sample after the settling time"));
    for (j, e) in peak.iter().enumerate() {
        let (bound, unit) = if j < 3 {
            (limits.position, "m")
        } else {
            (limits.attitude, "rad")
        };
        assert!(
            *e < bound,
            "{name} dof {j}: peak error {e} {unit} >= {bound}"
        );
    }
    let sat = result.metrics.saturation_fraction;
    assert!(sat < limits.saturation, "{name}: saturated {sat}");
    assert!(!trace.rows.is_empty(), "{name}: empty trace");
    for row in &trace.rows {
        assert!(row.state.is_finite(), "{name}: state at t = {}", row.t);
        for i in 0..6 {
            let v = row.tau[i];
            assert!(
                v.is_finite() && v.abs() <= tau_max[i] * (1.0 + 1e-12),
                "{name}: tau[{i}] = {v} at t = {} (limit {})",
                row.t,
                tau_max[i]
            );
        }
    }
}

/// A nominal model scaled by `factor`: M₀, M₀⁻¹ and the free forces of `base` multiplied by
/// `factor`, `1/factor` and `factor`, so the accelerations are `base`'s and every force is
/// `factor` times as large. With `factor = 2` (exact in every product and sum) a controller
/// that uses the model only through [`NominalModel`] must command exactly twice `base`'s
/// force: the test of that use.
///
/// ```
/// use auv_core::{NominalModel, Nu, Vec3};
/// use auv_dynamics::Remus;
/// use auv_sim::testing::Scaled;
///
/// let remus = Remus::prestero();
/// let doubled = Scaled::new(&remus, 2.0);
/// assert_eq!(*doubled.mass_matrix(), remus.mass_matrix() * 2.0);
/// let nu = Nu::new(1.0, 0.1, 0.0, 0.0, 0.0, 0.1);
/// let g = Vec3::new(0.0, 0.0, 1.0);
/// assert_eq!(doubled.free_forces(&nu, &g), remus.free_forces(&nu, &g) * 2.0);
/// ```
#[derive(Debug, Clone)]
pub struct Scaled<N> {
    base: N,
    factor: f64,
    m: Mat6,
    m_inv: Mat6,
}

impl<N: NominalModel> Scaled<N> {
    /// `base` with every force multiplied by `factor` (module docs).
    pub fn new(base: N, factor: f64) -> Self {
        Self {
            m: base.mass_matrix() * factor,
            m_inv: base.mass_matrix_inv() * (1.0 / factor),
            factor,
            base,
        }
    }
}

impl<N: NominalModel> NominalModel for Scaled<N> {
    fn mass_matrix(&self) -> &Mat6 {
        &self.m
    }
    fn mass_matrix_inv(&self) -> &Mat6 {
        &self.m_inv
    }
    fn free_forces(&self, nu: &Nu, gravity_body: &Vec3) -> Tau {
        self.base.free_forces(nu, gravity_body) * self.factor
    }
}

/// The generalised force a controller commands at `t` for `measured` and `reference`.
///
/// # Panics
/// When the controller commands actuators instead (test support).
pub fn generalized_force(
    controller: &mut dyn Controller,
    t: f64,
    measured: &Measurement,
    reference: &dyn Reference,
) -> Tau {
    match controller.control(t, measured, reference).input {
        ControlInput::Generalized(tau) => tau,
        ControlInput::Actuators(_) => panic!("{}: generalised force expected", controller.name()),
    }
}

/// A reference that is one given point (η_d, η̇_d, η̈_d) at every t, for comparing a
/// controller with its lanes on one step; its nominal duration is 1 s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct At(pub ReferencePoint);

impl Reference for At {
    fn at(&self, _t: f64) -> ReferencePoint {
        self.0
    }
    fn duration(&self) -> f64 {
        1.0
    }
    fn name(&self) -> &str {
        "at"
    }
}

/// xorshift64 (Marsaglia 2003): a reproducible stream for the lane tests' measurements.
#[derive(Debug, Clone)]
pub struct TestRng(pub u64);

impl TestRng {
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [−1, 1).
    pub fn sym(&mut self) -> f64 {
        2.0 * self.unit() - 1.0
    }
}

/// A moving 6-DOF reference point at `t` (surge at 1 m/s, sinusoidal sway, heave and
/// attitude, a yaw ramp), for the lane tests of the controllers.
pub fn moving_reference_point(t: f64) -> ReferencePoint {
    let (s, c) = (0.3 * t).sin_cos();
    ReferencePoint {
        eta: Eta::new(t, 2.0 * s, 0.5 * c, 0.05 * s, -0.1 * c, 0.2 * t + 3.0),
        eta_dot: Eta::new(1.0, 0.6 * c, -0.15 * s, 0.015 * c, 0.03 * s, 0.2),
        eta_ddot: Eta::new(0.0, -0.18 * s, -0.045 * c, -0.0045 * s, 0.009 * c, 0.0),
    }
}

/// Lane `lane`'s measurement at step `k` of a lane test: `rp` plus uniform noise of
/// amplitude `amplitude[lane]` (1 m/s of surge added); lane 1 gets yaw jumps of up to 3 rad
/// every 7th step, lane 2 NaN, ±∞ and huge values now and then.
pub fn lane_measurement(
    rng: &mut TestRng,
    rp: &ReferencePoint,
    amplitude: [f64; 4],
    lane: usize,
    k: usize,
) -> Measurement {
    let amp = amplitude[lane];
    let mut eta = rp.eta + Eta::from_fn(|_, _| amp * rng.sym());
    let mut nu = Nu::from_fn(|_, _| amp * rng.sym());
    nu[0] += 1.0;
    if lane == 1 && k.is_multiple_of(7) {
        eta[5] += 3.0 * rng.sym();
    }
    if lane == 2 {
        match k % 41 {
            5 => eta[4] = f64::NAN,
            11 => nu[1] = 1e200,
            17 => eta[5] = f64::INFINITY,
            23 => nu[3] = f64::NAN,
            29 => eta[0] = -1e300,
            _ => {}
        }
    }
    Measurement { eta, nu }
}

/// Parameters of `P` drawn uniformly in its encoded space (random within its bounds).
pub fn random_params<P: auv_core::ParamVector>(rng: &mut TestRng) -> P
where
    P::Error: std::fmt::Debug,
{
    let v: Vec<f64> = P::bounds()
        .iter()
        .map(|b| {
            let (lo, hi) = b.encoded();
            b.decode(lo + rng.unit() * (hi - lo))
        })
        .collect();
    P::from_vector(&v).expect("values within the bounds")
}

/// Parameters of `P` with every value at its upper (`upper`) or lower bound.
pub fn bound_params<P: auv_core::ParamVector>(upper: bool) -> P
where
    P::Error: std::fmt::Debug,
{
    let v: Vec<f64> = P::bounds()
        .iter()
        .map(|b| if upper { b.upper } else { b.lower })
        .collect();
    P::from_vector(&v).expect("values at the bounds")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ClosedLoopSettings, run_closed_loop};
    use auv_core::{ControlInput, ControlOutput, Controller, Measurement, NoDisturbance};
    use auv_dynamics::Remus;

    /// A constant force.
    struct Constant(Tau);
    impl Controller for Constant {
        fn control(&mut self, _t: f64, _m: &Measurement, _r: &dyn Reference) -> ControlOutput {
            ControlOutput {
                input: ControlInput::Generalized(self.0),
                saturated: false,
            }
        }
        fn reset(&mut self) {}
        fn period(&self) -> f64 {
            0.01
        }
        fn name(&self) -> &str {
            "constant"
        }
    }

    fn run(reference: &Hold, tau: Tau) -> (RunResult, TraceRecorder) {
        let settings =
            ClosedLoopSettings::for_trajectory(&crate::Trajectory::by_name("paper").unwrap())
                .with_duration(6.0);
        let mut trace = TraceRecorder::default();
        let r = run_closed_loop(
            &Remus::prestero(),
            &NoDisturbance,
            &mut Constant(tau),
            reference,
            &settings,
            &mut trace,
        )
        .unwrap();
        (r, trace)
    }

    #[test]
    fn a_vehicle_at_rest_on_its_set_point_tracks() {
        // At rest at the origin with τ = 0, the errors from η_d = 0 are the vehicle's
        // buoyant drift only (the default REMUS is slightly positively buoyant: it rises
        // about 1 m in these 6 s).
        let (r, trace) = run(&Hold(Eta::zeros()), Tau::zeros());
        let (pos, att) = peak_errors(&r).unwrap();
        assert!(pos < 2.0 && att < 0.2, "{pos} {att}");
        let loose = TrackingLimits {
            position: 2.0,
            attitude: 0.2,
            ..TrackingLimits::ACCEPTANCE
        };
        assert_tracks("rest", &r, &trace, &Tau::repeat(1.0), &loose);
    }

    #[test]
    #[should_panic(expected = "dof 0")]
    fn an_offset_set_point_fails_the_check() {
        let (r, trace) = run(&Hold(Eta::new(10.0, 0.0, 0.0, 0.0, 0.0, 0.0)), Tau::zeros());
        assert_tracks(
            "offset",
            &r,
            &trace,
            &Tau::repeat(1.0),
            &TrackingLimits::ACCEPTANCE,
        );
    }

    #[test]
    #[should_panic(expected = "tau[0]")]
    fn a_force_beyond_the_limits_fails_the_check() {
        let (r, trace) = run(&Hold(Eta::zeros()), Tau::new(1e-6, 0.0, 0.0, 0.0, 0.0, 0.0));
        let loose = TrackingLimits {
            position: 2.0,
            attitude: 0.2,
            ..TrackingLimits::ACCEPTANCE
        };
        assert_tracks("force", &r, &trace, &Tau::repeat(1e-7), &loose);
    }
}
