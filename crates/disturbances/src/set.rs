//! The composed disturbance set a scenario runs with, and its diagnostics.

use crate::current::Current;
use crate::uncertainty::LumpedUncertainty;
use crate::waves::Waves;
use auv_core::{Disturbance, Environment, VehicleSnapshot};
use auv_dynamics::RemusParams;
use auvlab_simd::Real;

/// Current + waves + lumped uncertainty, each optional.
///
/// The components write disjoint parts of the [`Environment`] (current → `current`,
/// `current_rate`; waves → `force`; lumped uncertainty → `acceleration`), so the set's
/// environment is their sum (paper eq. (2): D = D_oc + D_wa, plus d_i). With no component it
/// is exactly [`Environment::CALM`], and a model under it reproduces the undisturbed model
/// bit for bit.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DisturbanceSet {
    current: Option<Current>,
    waves: Option<Waves>,
    lumped: Option<LumpedUncertainty>,
}

impl DisturbanceSet {
    /// Names of the components, in the order of [`DisturbanceSet::components`].
    pub const COMPONENT_NAMES: [&'static str; 3] = ["current", "waves", "uncertainty"];

    /// CSV column names of [`DisturbanceSet::columns`]: the external body force and moment
    /// (N, N·m), the lumped acceleration d_i (m/s², rad/s²) and the NED current (m/s).
    pub const COLUMNS: [&'static str; 15] = [
        "dist_x",
        "dist_y",
        "dist_z",
        "dist_k",
        "dist_m",
        "dist_n",
        "dist_du",
        "dist_dv",
        "dist_dw",
        "dist_dp",
        "dist_dq",
        "dist_dr",
        "current_n",
        "current_e",
        "current_d",
    ];

    /// A set from its parts (`None` switches a component off).
    pub fn new(
        current: Option<Current>,
        waves: Option<Waves>,
        lumped: Option<LumpedUncertainty>,
    ) -> Self {
        Self {
            current,
            waves,
            lumped,
        }
    }

    /// No disturbance at all.
    pub fn none() -> Self {
        Self::default()
    }

    /// The current, if on.
    pub fn current(&self) -> Option<&Current> {
        self.current.as_ref()
    }

    /// The waves, if on.
    pub fn waves(&self) -> Option<&Waves> {
        self.waves.as_ref()
    }

    /// The lumped uncertainty d_i, if on.
    pub fn lumped(&self) -> Option<&LumpedUncertainty> {
        self.lumped.as_ref()
    }

    /// `true` when every component is off (the environment is always CALM).
    pub fn is_calm(&self) -> bool {
        self.current.is_none() && self.waves.is_none() && self.lumped.is_none()
    }

    /// Each component's environment separately, named as in
    /// [`DisturbanceSet::COMPONENT_NAMES`] (CALM for a component that is off).
    pub fn components(
        &self,
        t: f64,
        vehicle: &VehicleSnapshot,
    ) -> [(&'static str, Environment); 3] {
        let f = |d: Option<&dyn Disturbance>| {
            d.map_or(Environment::CALM, |d| d.environment(t, vehicle))
        };
        [
            (
                "current",
                f(self.current.as_ref().map(|d| d as &dyn Disturbance)),
            ),
            (
                "waves",
                f(self.waves.as_ref().map(|d| d as &dyn Disturbance)),
            ),
            (
                "uncertainty",
                f(self.lumped.as_ref().map(|d| d as &dyn Disturbance)),
            ),
        ]
    }

    /// The environment flattened in the order of [`DisturbanceSet::COLUMNS`].
    pub fn columns(&self, t: f64, vehicle: &VehicleSnapshot) -> [f64; 15] {
        environment_columns(&self.environment(t, vehicle))
    }
}

/// An environment flattened in the order of [`DisturbanceSet::COLUMNS`].
pub fn environment_columns(env: &Environment) -> [f64; 15] {
    let mut out = [0.0; 15];
    out[..6].copy_from_slice(env.force.as_slice());
    out[6..12].copy_from_slice(env.acceleration.as_slice());
    out[12..].copy_from_slice(env.current.as_slice());
    out
}

impl Disturbance for DisturbanceSet {
    #[inline]
    fn environment(&self, t: f64, vehicle: &VehicleSnapshot) -> Environment {
        let mut env = Environment::CALM;
        if let Some(c) = &self.current {
            let (v, dv) = c.velocity(t);
            env.current = v;
            env.current_rate = dv;
        }
        if let Some(w) = &self.waves {
            env.force = w.force(t, vehicle);
        }
        if let Some(l) = &self.lumped {
            env.acceleration = l.acceleration(t);
        }
        env
    }

    /// The current and the lumped uncertainty depend on time only: computed once and shared
    /// by the lanes; the wave loads, which depend on each run's position and heading, in lanes
    /// ([`Waves::force_lanes`]). Lane i is [`Disturbance::environment`] of lane i, bit for bit
    /// (tested).
    #[inline(always)]
    fn environment_lanes<T: Real>(&self, t: f64, vehicle: &VehicleSnapshot<T>) -> Environment<T> {
        let mut env = Environment::<T>::splat(&Environment::CALM);
        if let Some(c) = &self.current {
            let (v, dv) = c.velocity(t);
            env.current = v.map(T::splat);
            env.current_rate = dv.map(T::splat);
        }
        if let Some(w) = &self.waves {
            env.force = w.force_lanes(t, vehicle);
        }
        if let Some(l) = &self.lumped {
            env.acceleration = l.acceleration(t).map(T::splat);
        }
        env
    }
}

/// The sum of two disturbances (their environments add), for composing custom models with
/// the ones of this crate.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Sum<A, B>(pub A, pub B);

impl<A: Disturbance, B: Disturbance> Disturbance for Sum<A, B> {
    #[inline]
    fn environment(&self, t: f64, vehicle: &VehicleSnapshot) -> Environment {
        self.0.environment(t, vehicle) + self.1.environment(t, vehicle)
    }
}

/// One run's realisation: the plant to simulate and the disturbance acting on it.
#[derive(Debug, Clone, PartialEq)]
pub struct Realisation {
    /// The plant's parameters: the nominal ones perturbed by the parametric uncertainty (or
    /// identical to them). Build the simulated model from these; controllers keep the nominal.
    pub plant: RemusParams,
    /// Current, waves and lumped uncertainty.
    pub disturbance: DisturbanceSet,
}
