//! The paper's reference trajectories with analytic derivatives
//! (`docs/experiments.md#references-experimentsreference`).
//!
//! Every reference returns (η_d, η̇_d, η̈_d) in closed form; nothing is finite-differenced.
//! Steps (the depth step of paper eq. (61) and the attitude set-points) go through a
//! [`Prefilter`]: a critically damped second-order filter evaluated analytically, so that
//! η̇_d and η̈_d exist. All formulas hold for every t ≥ 0: past [`Reference::duration`] a
//! reference simply continues (the figure-eight and the spiral keep going, the line keeps
//! its course, the filtered steps stay at their final values).

use crate::SimError;
use auv_core::{Eta, Reference, ReferencePoint, wrap_angle};
use auv_dynamics::VehicleState;
use auvlab_fastmath::sin_cos;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, FRAC_PI_4, PI, TAU};

/// Default prefilter time constant τ (s) for the steps of every reference.
///
/// Chosen so that (i) the filtered step is complete before the 5-s transient window of the
/// tracking metrics ends (1 − (1 + t/τ)e^{−t/τ} = 0.9995 at t = 10τ = 5 s), so the RMS and
/// peak errors after 5 s measure tracking of the paper's constant set-points; (ii) it is
/// slower than the yardstick loop (1/ω = 0.2 s at ω = 5 rad/s), so the step is trackable;
/// (iii) its largest acceleration A/τ² (at t = 0: 4 m/s² for the 1-m depth step,
/// 4.2 rad/s² for the 60° roll step) stays within the default force limits
/// ([`auv_dynamics::DEFAULT_TAU_MAX`], whose margin is measured with these references).
pub const DEFAULT_PREFILTER_TAU: f64 = 0.5;

/// Duration (s) of the paper's case 1 (paper eqs. (59)–(61)) and of the straight line.
pub const CASE1_DURATION: f64 = 20.0;

/// Names accepted by [`Trajectory::by_name`].
pub const TRAJECTORY_NAMES: [&str; 3] = ["paper", "straight", "spiral"];

/// A unit step smoothed by a critically damped second-order filter,
/// H(s) = 1/(τs + 1)², evaluated analytically from rest:
///
/// ```text
/// s(t) = 1 − (1 + t/τ) e^{−t/τ},   ṡ(t) = (t/τ²) e^{−t/τ},   s̈(t) = (1 − t/τ)/τ² · e^{−t/τ}
/// ```
///
/// s(0) = ṡ(0) = 0, s̈(0) = 1/τ², no overshoot (critically damped). τ = 0 is the true step
/// of the paper (s = 1 for t ≥ 0, derivatives zero, no impulse).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prefilter {
    tau: f64,
}

impl Prefilter {
    /// A prefilter of time constant `tau` (s), finite and ≥ 0 (0: no filter).
    pub fn new(tau: f64) -> Result<Self, SimError> {
        if !(tau.is_finite() && tau >= 0.0) {
            return Err(SimError::invalid(
                "prefilter_tau",
                tau,
                "must be finite and >= 0 (s)",
            ));
        }
        Ok(Self { tau })
    }

    /// The time constant τ (s).
    pub fn tau(&self) -> f64 {
        self.tau
    }

    /// (s, ṡ, s̈) of the filtered unit step at time `t` (0 before t = 0).
    #[inline]
    pub fn unit_step(&self, t: f64) -> (f64, f64, f64) {
        if t < 0.0 {
            return (0.0, 0.0, 0.0);
        }
        if self.tau == 0.0 {
            return (1.0, 0.0, 0.0);
        }
        let a = t / self.tau;
        let e = (-a).exp();
        let inv2 = 1.0 / (self.tau * self.tau);
        (1.0 - (1.0 + a) * e, t * inv2 * e, (1.0 - a) * inv2 * e)
    }
}

impl Default for Prefilter {
    fn default() -> Self {
        Self {
            tau: DEFAULT_PREFILTER_TAU,
        }
    }
}

/// Writes `amplitude · (s, ṡ, s̈)` into DOF `j` of a reference point.
#[inline]
fn set_step(p: &mut ReferencePoint, j: usize, amplitude: f64, s: (f64, f64, f64)) {
    p.eta[j] = amplitude * s.0;
    p.eta_dot[j] = amplitude * s.1;
    p.eta_ddot[j] = amplitude * s.2;
}

/// The paper's case 1, paper eqs. (59)–(61)
/// (`docs/experiments.md#references-experimentsreference`):
///
/// ```text
/// X_d = 4 cos(πt/10),  Y_d = 3 sin(πt/5),  Z_d = 1 m · s(t)
/// φ_d = (π/3) s(t),    θ_d = (π/4) s(t),   ψ_d = (π/3.5) s(t)
/// ```
///
/// with s(t) the [`Prefilter`]ed unit step. The paper's Z step and constant attitude are
/// steps from the vehicle's initial pose η(0) = 0; a 60° roll step at t = 0 is not trackable,
/// so the attitude set-points are prefiltered from 0 exactly like the depth step (choice;
/// `Prefilter::new(0.0)` gives the paper's literal steps). X and Y are the paper's curves
/// unchanged (X starts 4 m from the vehicle: that offset is part of the paper's case).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperCase1 {
    /// Filter of the depth and attitude steps.
    pub prefilter: Prefilter,
}

impl PaperCase1 {
    /// Amplitude of X_d (m), paper eq. (59).
    pub const X_AMPLITUDE: f64 = 4.0;
    /// Angular frequency of X_d (rad/s), paper eq. (59): π/10.
    pub const X_OMEGA: f64 = PI / 10.0;
    /// Amplitude of Y_d (m), paper eq. (60).
    pub const Y_AMPLITUDE: f64 = 3.0;
    /// Angular frequency of Y_d (rad/s), paper eq. (60): π/5.
    pub const Y_OMEGA: f64 = PI / 5.0;
    /// The depth step (m, z down), paper eq. (61).
    pub const DEPTH: f64 = 1.0;
    /// The attitude set-points (φ, θ, ψ) = (π/3, π/4, π/3.5) rad.
    pub const ATTITUDE: [f64; 3] = [FRAC_PI_3, FRAC_PI_4, PI / 3.5];

    /// Case 1 with the given step prefilter.
    pub fn new(prefilter: Prefilter) -> Self {
        Self { prefilter }
    }
}

impl Default for PaperCase1 {
    fn default() -> Self {
        Self::new(Prefilter::default())
    }
}

impl Reference for PaperCase1 {
    #[inline]
    fn at(&self, t: f64) -> ReferencePoint {
        let mut p = zero_point();
        let (sx, cx) = sin_cos(Self::X_OMEGA * t);
        let (sy, cy) = sin_cos(Self::Y_OMEGA * t);
        let (a, w) = (Self::X_AMPLITUDE, Self::X_OMEGA);
        p.eta[0] = a * cx;
        p.eta_dot[0] = -a * w * sx;
        p.eta_ddot[0] = -a * w * w * cx;
        let (b, v) = (Self::Y_AMPLITUDE, Self::Y_OMEGA);
        p.eta[1] = b * sy;
        p.eta_dot[1] = b * v * cy;
        p.eta_ddot[1] = -b * v * v * sy;
        let s = self.prefilter.unit_step(t);
        set_step(&mut p, 2, Self::DEPTH, s);
        for (k, &angle) in Self::ATTITUDE.iter().enumerate() {
            set_step(&mut p, 3 + k, angle, s);
        }
        p
    }
    fn duration(&self) -> f64 {
        CASE1_DURATION
    }
    fn name(&self) -> &str {
        "paper"
    }
}

/// The straight line of Fig. 7, which the paper does not specify
/// (`docs/experiments.md#references-experimentsreference`):
///
/// ```text
/// x_d = U t cos χ,  y_d = U t sin χ,  z_d = depth · s(t),  φ_d = θ_d = 0,  ψ_d = χ s(t)
/// ```
///
/// defaults U = 1 m/s, χ = π/4 (north-east), depth 1 m, 20 s. The vehicle starts at rest at
/// the origin, so the transients are the initial speed error U, the depth step and the
/// heading step (both through the [`Prefilter`], the heading from the initial ψ = 0): the
/// attitude is level, the heading constant along the course after the filter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StraightLine {
    /// Speed U along the line (m/s).
    pub speed: f64,
    /// Course χ (rad, NED, from north toward east); also the heading set-point.
    pub course: f64,
    /// Depth step (m).
    pub depth: f64,
    /// Filter of the depth and heading steps.
    pub prefilter: Prefilter,
}

impl Default for StraightLine {
    fn default() -> Self {
        Self {
            speed: 1.0,
            course: FRAC_PI_4,
            depth: 1.0,
            prefilter: Prefilter::default(),
        }
    }
}

impl Reference for StraightLine {
    fn at(&self, t: f64) -> ReferencePoint {
        let mut p = zero_point();
        let (s, c) = sin_cos(self.course);
        p.eta[0] = self.speed * t * c;
        p.eta[1] = self.speed * t * s;
        p.eta_dot[0] = self.speed * c;
        p.eta_dot[1] = self.speed * s;
        let f = self.prefilter.unit_step(t);
        set_step(&mut p, 2, self.depth, f);
        set_step(&mut p, 5, self.course, f);
        p
    }
    fn duration(&self) -> f64 {
        CASE1_DURATION
    }
    fn name(&self) -> &str {
        "straight"
    }
}

/// The paper's second path, paper eqs. (62)–(63)
/// (`docs/experiments.md#references-experimentsreference`):
///
/// ```text
/// r(t) = 0.05 (100 + 10 cos(36t/50)),   X_d = r cos(6t/50),   Y_d = r sin(6t/50)
/// ```
///
/// a circle of mean radius 5 m with a ±0.5 m wobble. The missing components (ours,
/// `docs/experiments.md#references-experimentsreference`):
/// Z_d = 1 m · s(t) (the case-1 depth step through the [`Prefilter`]), φ_d = θ_d = 0,
/// ψ_d = atan2(Ẏ_d, Ẋ_d), the path-tangent heading, unwrapped, with
/// ψ̇_d = (ẊŸ − ẎẌ)/(Ẋ² + Ẏ²) and
/// ψ̈_d = [(ẊY⃛ − ẎX⃛)(Ẋ² + Ẏ²) − 2(ẊŸ − ẎẌ)(ẊẌ + ẎŸ)]/(Ẋ² + Ẏ²)² (the speed never
/// vanishes: 0.54–0.71 m/s). Default duration one lap, 2π/(6/50) = 52.36 s; the vehicle
/// starts on the path, η(0) = η_d(0) = [5.5, 0, 0, 0, 0, π/2], at rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spiral {
    /// Depth step (m).
    pub depth: f64,
    /// Filter of the depth step.
    pub prefilter: Prefilter,
}

impl Spiral {
    /// Scale of paper eq. (62): 0.05.
    pub const SCALE: f64 = 0.05;
    /// Mean radius term of paper eq. (62): 100 (× SCALE = 5 m).
    pub const MEAN: f64 = 100.0;
    /// Wobble term of paper eq. (62): 10 (× SCALE = 0.5 m).
    pub const WOBBLE: f64 = 10.0;
    /// Wobble frequency of paper eq. (62): 36/50 rad/s.
    pub const WOBBLE_OMEGA: f64 = 36.0 / 50.0;
    /// Angular rate around the centre, paper eqs. (62)–(63): 6/50 rad/s.
    pub const OMEGA: f64 = 6.0 / 50.0;

    /// r and its first three derivatives.
    #[inline]
    fn radius(t: f64) -> [f64; 4] {
        let (s, c) = sin_cos(Self::WOBBLE_OMEGA * t);
        let a = Self::SCALE * Self::WOBBLE;
        let w = Self::WOBBLE_OMEGA;
        [
            Self::SCALE * Self::MEAN + a * c,
            -a * w * s,
            -a * w * w * c,
            a * w * w * w * s,
        ]
    }

    /// (X, Ẋ, Ẍ, X⃛) and (Y, Ẏ, Ÿ, Y⃛) by the product rule on r(t)·(cos ωt, sin ωt).
    #[inline]
    fn planar(t: f64) -> ([f64; 4], [f64; 4]) {
        let r = Self::radius(t);
        let w = Self::OMEGA;
        let (s, c) = sin_cos(w * t);
        let x = [
            r[0] * c,
            r[1] * c - w * r[0] * s,
            r[2] * c - 2.0 * w * r[1] * s - w * w * r[0] * c,
            r[3] * c - 3.0 * w * r[2] * s - 3.0 * w * w * r[1] * c + w * w * w * r[0] * s,
        ];
        let y = [
            r[0] * s,
            r[1] * s + w * r[0] * c,
            r[2] * s + 2.0 * w * r[1] * c - w * w * r[0] * s,
            r[3] * s + 3.0 * w * r[2] * c - 3.0 * w * w * r[1] * s - w * w * w * r[0] * c,
        ];
        (x, y)
    }
}

impl Default for Spiral {
    fn default() -> Self {
        Self {
            depth: 1.0,
            prefilter: Prefilter::default(),
        }
    }
}

impl Reference for Spiral {
    fn at(&self, t: f64) -> ReferencePoint {
        let mut p = zero_point();
        let (x, y) = Self::planar(t);
        p.eta[0] = x[0];
        p.eta_dot[0] = x[1];
        p.eta_ddot[0] = x[2];
        p.eta[1] = y[0];
        p.eta_dot[1] = y[1];
        p.eta_ddot[1] = y[2];
        set_step(&mut p, 2, self.depth, self.prefilter.unit_step(t));
        // Tangent heading, unwrapped around the mean-circle tangent ωt + π/2: the wobble
        // tilts the tangent by at most atan(|ṙ|/(rω)) ≈ 31°, far inside ±π.
        let base = Self::OMEGA * t + FRAC_PI_2;
        p.eta[5] = base + wrap_angle(y[1].atan2(x[1]) - base);
        let v2 = x[1] * x[1] + y[1] * y[1];
        let cross = x[1] * y[2] - y[1] * x[2];
        let dot = x[1] * x[2] + y[1] * y[2];
        let cross_dot = x[1] * y[3] - y[1] * x[3];
        p.eta_dot[5] = cross / v2;
        p.eta_ddot[5] = (cross_dot * v2 - 2.0 * cross * dot) / (v2 * v2);
        p
    }
    fn duration(&self) -> f64 {
        TAU / Self::OMEGA
    }
    fn name(&self) -> &str {
        "spiral"
    }
}

fn zero_point() -> ReferencePoint {
    ReferencePoint {
        eta: Eta::zeros(),
        eta_dot: Eta::zeros(),
        eta_ddot: Eta::zeros(),
    }
}

/// One of the three references, chosen by name.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Trajectory {
    /// Case 1, paper eqs. (59)–(61).
    Paper(PaperCase1),
    /// The straight line of Fig. 7 (not specified by the paper;
    /// `docs/experiments.md#references-experimentsreference`).
    Straight(StraightLine),
    /// The second path, paper eqs. (62)–(63).
    Spiral(Spiral),
}

impl Trajectory {
    /// `paper`, `straight` or `spiral`, with the default prefilter; any other name is an
    /// error that lists the allowed ones.
    pub fn by_name(name: &str) -> Result<Self, SimError> {
        Self::by_name_with(name, Prefilter::default())
    }

    /// As [`Trajectory::by_name`] with a chosen step prefilter.
    pub fn by_name_with(name: &str, prefilter: Prefilter) -> Result<Self, SimError> {
        match name {
            "paper" => Ok(Self::Paper(PaperCase1::new(prefilter))),
            "straight" => Ok(Self::Straight(StraightLine {
                prefilter,
                ..StraightLine::default()
            })),
            "spiral" => Ok(Self::Spiral(Spiral {
                prefilter,
                ..Spiral::default()
            })),
            _ => Err(SimError::UnknownName {
                what: "trajectory",
                name: name.to_string(),
                allowed: TRAJECTORY_NAMES.join(", "),
            }),
        }
    }

    /// The default initial state: at rest at the origin for `paper` and `straight`, at rest
    /// on the path, η(0) = η_d(0), for `spiral` (the paper states none:
    /// `docs/experiments.md#references-experimentsreference`).
    pub fn initial_state(&self) -> VehicleState {
        let nu = auv_core::Nu::zeros();
        match self {
            Self::Paper(_) | Self::Straight(_) => VehicleState::new(Eta::zeros(), nu),
            Self::Spiral(s) => VehicleState::new(s.at(0.0).eta, nu),
        }
    }

    /// The step prefilter of this trajectory.
    pub fn prefilter(&self) -> Prefilter {
        match self {
            Self::Paper(r) => r.prefilter,
            Self::Straight(r) => r.prefilter,
            Self::Spiral(r) => r.prefilter,
        }
    }

    /// The same trajectory with another step prefilter.
    pub fn with_prefilter(self, prefilter: Prefilter) -> Self {
        match self {
            Self::Paper(_) => Self::Paper(PaperCase1::new(prefilter)),
            Self::Straight(r) => Self::Straight(StraightLine { prefilter, ..r }),
            Self::Spiral(r) => Self::Spiral(Spiral { prefilter, ..r }),
        }
    }

    /// The final values F_j of the DOFs whose reference is a (prefiltered) step from 0, 0 for
    /// the others (the textbook overshoot's step sizes): `paper` z = 1 m and (φ, θ, ψ) =
    /// (π/3, π/4, π/3.5); `straight` z = its depth and ψ = its course; `spiral` z = its
    /// depth (its heading is the path tangent, not a step).
    pub fn step_targets(&self) -> [f64; 6] {
        match self {
            Self::Paper(_) => {
                let [a, b, c] = PaperCase1::ATTITUDE;
                [0.0, 0.0, PaperCase1::DEPTH, a, b, c]
            }
            Self::Straight(r) => [0.0, 0.0, r.depth, 0.0, 0.0, r.course],
            Self::Spiral(r) => [0.0, 0.0, r.depth, 0.0, 0.0, 0.0],
        }
    }

    fn inner(&self) -> &dyn Reference {
        match self {
            Self::Paper(r) => r,
            Self::Straight(r) => r,
            Self::Spiral(r) => r,
        }
    }
}

impl Reference for Trajectory {
    #[inline]
    fn at(&self, t: f64) -> ReferencePoint {
        match self {
            Self::Paper(r) => r.at(t),
            Self::Straight(r) => r.at(t),
            Self::Spiral(r) => r.at(t),
        }
    }
    fn duration(&self) -> f64 {
        self.inner().duration()
    }
    fn name(&self) -> &str {
        self.inner().name()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central differences of η_d and η̇_d against the analytic η̇_d and η̈_d.
    fn check_derivatives(r: &dyn Reference) {
        let h = 1e-5;
        let n = 400;
        for k in 0..=n {
            // Start past 0: the filtered step is one-sided at t = 0.
            let t = 1e-3 + r.duration() * k as f64 / n as f64;
            let (a, b, m) = (r.at(t - h), r.at(t + h), r.at(t));
            for j in 0..6 {
                let fd = (b.eta[j] - a.eta[j]) / (2.0 * h);
                let fdd = (b.eta_dot[j] - a.eta_dot[j]) / (2.0 * h);
                assert!(
                    (fd - m.eta_dot[j]).abs() < 1e-6 * (1.0 + fd.abs()),
                    "{} dof {j} t {t}: d/dt {fd} vs {}",
                    r.name(),
                    m.eta_dot[j]
                );
                assert!(
                    (fdd - m.eta_ddot[j]).abs() < 1e-5 * (1.0 + fdd.abs()),
                    "{} dof {j} t {t}: d2/dt2 {fdd} vs {}",
                    r.name(),
                    m.eta_ddot[j]
                );
            }
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        for name in TRAJECTORY_NAMES {
            check_derivatives(&Trajectory::by_name(name).unwrap());
        }
        check_derivatives(&PaperCase1::new(Prefilter::new(0.0).unwrap()));
    }

    #[test]
    fn prefilter_starts_at_rest_and_settles() {
        let f = Prefilter::default();
        assert_eq!(f.unit_step(0.0), (0.0, 0.0, 1.0 / (f.tau() * f.tau())));
        let (s, sd, _) = f.unit_step(5.0);
        assert!(s > 0.9994 && s < 1.0 && sd > 0.0, "{s} {sd}");
        // Monotone: critically damped, no overshoot.
        let mut prev = 0.0;
        for k in 1..2000 {
            let (s, _, _) = f.unit_step(k as f64 * 0.01);
            assert!(s >= prev && s < 1.0);
            prev = s;
        }
        assert!(Prefilter::new(-1.0).is_err());
        assert!(Prefilter::new(f64::NAN).is_err());
    }

    #[test]
    fn case1_matches_the_paper() {
        let r = PaperCase1::default();
        let p = r.at(0.0);
        assert_eq!(p.eta, Eta::new(4.0, 0.0, 0.0, 0.0, 0.0, 0.0));
        assert!((p.eta_dot[1] - 0.6 * PI).abs() < 1e-12);
        let p = r.at(15.0);
        assert!((p.eta[0] - 4.0 * (1.5 * PI).cos()).abs() < 1e-12);
        assert!((p.eta[1] - 3.0 * (3.0 * PI).sin()).abs() < 1e-12);
        for (k, &a) in PaperCase1::ATTITUDE.iter().enumerate() {
            assert!((p.eta[3 + k] - a).abs() < 1e-9 * a);
        }
        let literal = PaperCase1::new(Prefilter::new(0.0).unwrap()).at(0.0);
        assert_eq!(literal.eta[2], 1.0);
        assert_eq!(literal.eta_dot[2], 0.0);
    }

    #[test]
    fn literal_steps_have_the_papers_values_from_t_0() {
        let r = Trajectory::by_name_with("paper", Prefilter::new(0.0).unwrap()).unwrap();
        let p = r.at(0.0);
        assert_eq!(
            p.eta,
            Eta::new(4.0, 0.0, 1.0, FRAC_PI_3, FRAC_PI_4, PI / 3.5)
        );
        assert_eq!(p.eta_ddot.fixed_rows::<4>(2).norm(), 0.0);
        assert_eq!(r.at(7.3).eta.fixed_rows::<4>(2), p.eta.fixed_rows::<4>(2));
        assert_eq!(r.prefilter().tau(), 0.0);
        // with_prefilter changes the filter and nothing else.
        let d = Trajectory::by_name("paper").unwrap();
        assert_eq!(d.with_prefilter(Prefilter::new(0.0).unwrap()), r);
        assert_eq!(r.with_prefilter(Prefilter::default()), d);
        for name in TRAJECTORY_NAMES {
            let t = Trajectory::by_name(name).unwrap();
            let late = t.at(40.0).eta;
            for (j, &f) in t.step_targets().iter().enumerate() {
                if f != 0.0 {
                    assert!((late[j] - f).abs() < 1e-9, "{name} dof {j}");
                }
            }
        }
    }

    #[test]
    fn spiral_heading_is_tangent_and_continuous() {
        let r = Spiral::default();
        let p0 = r.at(0.0);
        assert!((p0.eta[0] - 5.5).abs() < 1e-12 && p0.eta[1].abs() < 1e-12);
        assert!((p0.eta[5] - FRAC_PI_2).abs() < 1e-12);
        let mut prev = p0.eta[5];
        let steps = 5000;
        for k in 1..=steps {
            let t = 2.0 * r.duration() * k as f64 / steps as f64;
            let p = r.at(t);
            assert!((p.eta[5] - prev).abs() < 0.1, "jump at {t}");
            let (c, s) = (p.eta[5].cos(), p.eta[5].sin());
            let v = p.eta_dot[0].hypot(p.eta_dot[1]);
            assert!((c * v - p.eta_dot[0]).abs() < 1e-9 && (s * v - p.eta_dot[1]).abs() < 1e-9);
            assert!((0.5..0.75).contains(&v), "speed {v}");
            prev = p.eta[5];
        }
        // Two laps: the heading has turned by 4π (continuous, not wrapped).
        assert!((prev - FRAC_PI_2 - 2.0 * TAU).abs() < 1e-9, "{prev}");
    }

    #[test]
    fn straight_line_and_names() {
        let r = Trajectory::by_name("straight").unwrap();
        let p = r.at(10.0);
        assert!((p.eta[0] - 10.0 * FRAC_PI_4.cos()).abs() < 1e-12);
        assert!((p.eta_dot.fixed_rows::<2>(0).norm() - 1.0).abs() < 1e-12);
        assert_eq!(r.initial_state().eta, Eta::zeros());
        let s = Trajectory::by_name("spiral").unwrap();
        assert_eq!(s.initial_state().eta, s.at(0.0).eta);
        let e = Trajectory::by_name("circle").unwrap_err().to_string();
        for n in TRAJECTORY_NAMES {
            assert!(e.contains(n), "{e}");
        }
    }
}
