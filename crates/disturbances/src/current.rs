//! Ocean current: constant, or speed and direction as bounded first-order Gauss–Markov
//! processes in the earth (NED) frame (Fossen 2011, §8.3; `docs/disturbances.md#ocean-current`).
//!
//! ```text
//! V̇_c = −μ_V (V_c − V̄_c) + σ_V w_V,      V_min ≤ V_c ≤ V_max
//! β̇_c = −μ_β (β_c − β̄_c) + σ_β w_β,      |β_c − β̄_c| ≤ Δβ_max
//! v_cⁿ = V_c [cos α_c cos β_c, cos α_c sin β_c, sin α_c]
//! ```
//!
//! β_c is the NED direction the current flows *toward* (0 = north, π/2 = east), α_c its
//! (constant) vertical angle. The model (auv-dynamics) rotates v_cⁿ into the body,
//! ν_c = [Rᵀ v_cⁿ; 0], and uses ν_r = ν − ν_c in its hydrodynamic terms (paper eq. (3) read
//! as the relative-velocity model, `docs/disturbances.md#ocean-current`); this crate supplies v_cⁿ
//! and its NED time derivative v̇_cⁿ.
//!
//! The processes are realised at construction with the exact Gauss–Markov transition on a
//! grid of step `grid_step`, clamped to the bounds after every step, and interpolated
//! linearly (see [`crate::path`]).

use crate::DisturbanceError;
use crate::error::check;
use crate::path::{GaussMarkovStep, SampledPath, grid_len};
use auv_core::{Disturbance, Environment, Vec3, VehicleSnapshot};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// Parameters of the current model (every value validated by [`CurrentSpec::validate`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurrentSpec {
    /// Whether the current acts.
    pub enabled: bool,
    /// Mean speed V̄_c (m/s), in [speed_min, speed_max].
    pub mean_speed: f64,
    /// Initial speed V_c(0) (m/s); `None` starts at the mean.
    pub initial_speed: Option<f64>,
    /// Speed mean-reversion rate μ_V (1/s, ≥ 0); 0 gives Fossen's bounded random walk.
    pub speed_mu: f64,
    /// Speed noise intensity σ_V (m/s/√s, ≥ 0); 0 with V(0) = V̄ gives a constant speed.
    pub speed_noise: f64,
    /// Lower speed bound V_min (m/s, ≥ 0).
    pub speed_min: f64,
    /// Upper speed bound V_max (m/s, ≥ speed_min).
    pub speed_max: f64,
    /// Mean direction β̄_c (rad, NED, the direction the water flows toward).
    pub mean_direction: f64,
    /// Initial direction β_c(0) (rad); `None` starts at the mean.
    pub initial_direction: Option<f64>,
    /// Direction mean-reversion rate μ_β (1/s, ≥ 0).
    pub direction_mu: f64,
    /// Direction noise intensity σ_β (rad/√s, ≥ 0).
    pub direction_noise: f64,
    /// Largest deviation |β_c − β̄_c| (rad, in [0, π]).
    pub direction_spread: f64,
    /// Vertical angle α_c (rad, in [−π/2, π/2]; positive: flowing down).
    pub vertical_angle: f64,
    /// Grid step of the realised processes (s, > 0).
    pub grid_step: f64,
}

impl CurrentSpec {
    /// A constant current of `speed` (m/s) flowing toward NED direction `direction` (rad).
    pub fn constant(speed: f64, direction: f64) -> Self {
        Self {
            enabled: true,
            mean_speed: speed,
            initial_speed: None,
            speed_mu: 0.0,
            speed_noise: 0.0,
            speed_min: 0.0,
            speed_max: speed.max(0.0),
            mean_direction: direction,
            initial_direction: None,
            direction_mu: 0.0,
            direction_noise: 0.0,
            direction_spread: 0.0,
            vertical_angle: 0.0,
            grid_step: 0.1,
        }
    }

    /// Checks every value; `prefix` is the TOML path of the table (for messages).
    pub fn validate(&self, prefix: &str) -> Result<(), DisturbanceError> {
        use std::f64::consts::{FRAC_PI_2, PI};
        check::non_negative(prefix, "speed_min", self.speed_min)?;
        check::non_negative(prefix, "speed_max", self.speed_max)?;
        check::ordered(
            prefix,
            "speed_min",
            self.speed_min,
            "speed_max",
            self.speed_max,
            false,
        )?;
        check::within(
            prefix,
            "mean_speed",
            self.mean_speed,
            self.speed_min,
            self.speed_max,
        )?;
        if let Some(v) = self.initial_speed {
            check::within(prefix, "initial_speed", v, self.speed_min, self.speed_max)?;
        }
        check::non_negative(prefix, "speed_mu", self.speed_mu)?;
        check::non_negative(prefix, "speed_noise", self.speed_noise)?;
        check::finite(prefix, "mean_direction", self.mean_direction)?;
        check::within(prefix, "direction_spread", self.direction_spread, 0.0, PI)?;
        if let Some(b) = self.initial_direction {
            check::within(
                prefix,
                "initial_direction",
                b,
                self.mean_direction - self.direction_spread,
                self.mean_direction + self.direction_spread,
            )?;
        }
        check::non_negative(prefix, "direction_mu", self.direction_mu)?;
        check::non_negative(prefix, "direction_noise", self.direction_noise)?;
        check::within(
            prefix,
            "vertical_angle",
            self.vertical_angle,
            -FRAC_PI_2,
            FRAC_PI_2,
        )?;
        check::positive(prefix, "grid_step", self.grid_step)?;
        Ok(())
    }

    /// `true` when the realisation is a constant vector (no noise, starting at the means).
    pub fn is_constant(&self) -> bool {
        self.speed_noise == 0.0
            && self.direction_noise == 0.0
            && self.initial_speed.is_none_or(|v| v == self.mean_speed)
            && self
                .initial_direction
                .is_none_or(|b| b == self.mean_direction)
    }

    /// Realises the current up to `horizon` seconds from `rng` (the current's own stream).
    /// The settings must be valid (see [`CurrentSpec::validate`]).
    pub fn realise<R: Rng>(&self, horizon: f64, rng: &mut R) -> Result<Current, DisturbanceError> {
        if self.is_constant() {
            let v = ned_velocity(self.mean_speed, self.mean_direction, self.vertical_angle);
            // Validate the horizon for consistency with the stochastic case.
            grid_len(horizon, self.grid_step, "disturbances.current.grid_step")?;
            return Ok(Current {
                kind: CurrentKind::Constant(v),
            });
        }
        let n = grid_len(horizon, self.grid_step, "disturbances.current.grid_step")?;
        let h = self.grid_step;
        let sv = GaussMarkovStep::new(self.speed_mu, self.speed_noise, h);
        let sb = GaussMarkovStep::new(self.direction_mu, self.direction_noise, h);
        let (bmin, bmax) = (
            self.mean_direction - self.direction_spread,
            self.mean_direction + self.direction_spread,
        );
        let mut speed = self.initial_speed.unwrap_or(self.mean_speed);
        let mut dir = self.initial_direction.unwrap_or(self.mean_direction);
        let mut values = Vec::with_capacity(n);
        for j in 0..n {
            if j > 0 {
                // Two normals per step, speed first: the order is part of the realisation.
                let xi_v: f64 = StandardNormal.sample(rng);
                let xi_b: f64 = StandardNormal.sample(rng);
                speed = sv
                    .next(speed, self.mean_speed, xi_v)
                    .clamp(self.speed_min, self.speed_max);
                dir = sb.next(dir, self.mean_direction, xi_b).clamp(bmin, bmax);
            }
            let v = ned_velocity(speed, dir, self.vertical_angle);
            values.push([v.x, v.y, v.z, speed, dir]);
        }
        Ok(Current {
            kind: CurrentKind::Sampled(SampledPath::new(h, values)),
        })
    }
}

/// v_cⁿ = V [cos α cos β, cos α sin β, sin α].
fn ned_velocity(speed: f64, direction: f64, alpha: f64) -> Vec3 {
    let (sb, cb) = direction.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    Vec3::new(speed * ca * cb, speed * ca * sb, speed * sa)
}

#[derive(Debug, Clone, PartialEq)]
enum CurrentKind {
    Constant(Vec3),
    /// Per grid point: [v_N, v_E, v_D, V_c, β_c].
    Sampled(SampledPath<5>),
}

/// A realised ocean current: NED velocity and its rate as functions of time only.
#[derive(Debug, Clone, PartialEq)]
pub struct Current {
    kind: CurrentKind,
}

impl Current {
    /// NED current velocity v_cⁿ(t) (m/s) and its time derivative (m/s²).
    #[inline(always)]
    pub fn velocity(&self, t: f64) -> (Vec3, Vec3) {
        match &self.kind {
            CurrentKind::Constant(v) => (*v, Vec3::zeros()),
            CurrentKind::Sampled(p) => {
                let (v, d) = p.eval_prefix::<3>(t);
                (Vec3::new(v[0], v[1], v[2]), Vec3::new(d[0], d[1], d[2]))
            }
        }
    }

    /// Speed V_c(t) and direction β_c(t) (interpolated between grid points).
    pub fn speed_direction(&self, t: f64) -> (f64, f64) {
        match &self.kind {
            CurrentKind::Constant(v) => (v.norm(), v.y.atan2(v.x)),
            CurrentKind::Sampled(p) => {
                let v = p.value(t);
                (v[3], v[4])
            }
        }
    }

    /// The realised grid, rows [v_N, v_E, v_D, V_c, β_c], or `None` for a constant current.
    pub fn samples(&self) -> Option<&SampledPath<5>> {
        match &self.kind {
            CurrentKind::Constant(_) => None,
            CurrentKind::Sampled(p) => Some(p),
        }
    }
}

impl Disturbance for Current {
    #[inline(always)]
    fn environment(&self, t: f64, _vehicle: &VehicleSnapshot) -> Environment {
        let (current, current_rate) = self.velocity(t);
        Environment {
            current,
            current_rate,
            ..Environment::CALM
        }
    }
}
