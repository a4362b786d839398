//! Presets, the scenario's `[disturbances]` TOML section, and realisation from a seed.

use crate::DisturbanceError;
use crate::current::CurrentSpec;
use crate::set::{DisturbanceSet, Realisation};
use crate::uncertainty::UncertaintySpec;
use crate::waves::{Spectrum, WavePhase, WaveSpec};
use auv_dynamics::{Remus, RemusParams};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_4, TAU};

/// ChaCha8 stream of the current (speed and direction noise).
pub const STREAM_CURRENT: u64 = 1;
/// ChaCha8 stream of the waves (frequency jitter and phases).
pub const STREAM_WAVES: u64 = 2;
/// ChaCha8 stream of the parametric plant perturbation.
pub const STREAM_PARAMETERS: u64 = 3;
/// ChaCha8 stream of the lumped uncertainty d_i.
pub const STREAM_LUMPED: u64 = 4;

/// The generator of one component: ChaCha8 keyed by the run seed, on the component's own
/// stream, so switching one component off (or changing its size) never changes another's
/// realisation. Portable and stable across platforms.
pub fn component_rng(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    rng
}

/// Named disturbance levels (values: `docs/disturbances.md`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    /// Everything off (the paper's values are kept, disabled, as a base for overrides).
    #[default]
    None,
    /// Low sea state, weak current, ±10 %; depth attenuation on.
    Calm,
    /// Our default reading of the paper: H_s 0.5 m, 0.3 m/s current, ±20 %.
    Paper,
    /// Stress test: H_s 1 m JONSWAP, 0.6 m/s, ±30 %, 2× lumped noise.
    Rough,
}

impl Preset {
    /// All presets.
    pub const ALL: [Preset; 4] = [Preset::None, Preset::Calm, Preset::Paper, Preset::Rough];

    /// The preset's name as written in TOML and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Preset::None => "none",
            Preset::Calm => "calm",
            Preset::Paper => "paper",
            Preset::Rough => "rough",
        }
    }
}

impl std::str::FromStr for Preset {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Preset::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| {
                format!("unknown disturbance preset {s:?} (expected none, calm, paper or rough)")
            })
    }
}

impl std::fmt::Display for Preset {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Peak period of the modified Pierson–Moskowitz spectrum for `hs` (m):
/// ω_p = (4·3.11/(5 H_s²))^{1/4} ≈ 1.256/√H_s (Fossen 2011, §8.2.1), T_p = 2π/ω_p. Used by
/// the presets.
pub fn modified_pm_peak_period(hs: f64) -> f64 {
    TAU / (4.0 * 3.11 / (5.0 * hs * hs)).powf(0.25)
}

/// The complete, validated description of a run's disturbances (what a preset plus
/// overrides resolves to). Serialisable for results metadata.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceSpec {
    /// Run seed.
    pub seed: u64,
    /// Ocean current.
    pub current: CurrentSpec,
    /// Waves.
    pub waves: WaveSpec,
    /// Model uncertainty.
    pub uncertainty: UncertaintySpec,
}

impl DisturbanceSpec {
    /// The values of `preset` with run seed `seed`.
    pub fn preset(preset: Preset, seed: u64) -> Self {
        // Scale factors relative to the paper preset: current, noise, uncertainty.
        let (v, vmax, vnoise, hs, spectrum, m, atten, hydro, rigid, lumped) = match preset {
            Preset::None | Preset::Paper => (
                0.3,
                0.6,
                0.01,
                0.5,
                Spectrum::PiersonMoskowitz,
                30,
                false,
                20.0,
                5.0,
                1.0,
            ),
            Preset::Calm => (
                0.15,
                0.3,
                0.005,
                0.25,
                Spectrum::PiersonMoskowitz,
                20,
                true,
                10.0,
                2.5,
                0.5,
            ),
            Preset::Rough => (
                0.6,
                1.2,
                0.02,
                1.0,
                Spectrum::Jonswap,
                30,
                false,
                30.0,
                10.0,
                2.0,
            ),
        };
        let on = preset != Preset::None;
        DisturbanceSpec {
            seed,
            current: CurrentSpec {
                enabled: on,
                mean_speed: v,
                initial_speed: None,
                speed_mu: 0.05,
                speed_noise: vnoise,
                speed_min: 0.0,
                speed_max: vmax,
                mean_direction: FRAC_PI_4,
                initial_direction: None,
                direction_mu: 0.05,
                direction_noise: vnoise,
                direction_spread: FRAC_PI_4,
                vertical_angle: 0.0,
                grid_step: 0.1,
            },
            waves: WaveSpec {
                enabled: on,
                hs,
                tp: modified_pm_peak_period(hs),
                spectrum,
                gamma: 3.3,
                components: m,
                band_low: 0.5,
                band_high: 3.0,
                jitter: 0.25,
                direction: 0.0,
                depth_attenuation: atten,
                phase: WavePhase::Position,
                encounter_speed: 1.5,
                encounter_heading: 0.0,
                gain: 1.0,
            },
            uncertainty: UncertaintySpec {
                enabled: on,
                hydro_percent: hydro,
                rigid_percent: rigid,
                corners: false,
                lumped_max: [
                    0.05 * lumped,
                    0.05 * lumped,
                    0.05 * lumped,
                    0.02 * lumped,
                    0.02 * lumped,
                    0.02 * lumped,
                ],
                lumped_omega_min: 0.2,
                lumped_omega_max: 1.0,
                lumped_tau: 1.0,
                grid_step: 0.05,
            },
        }
    }

    /// Checks every value; errors name the TOML field (`disturbances.waves.hs`, …).
    pub fn validate(&self) -> Result<(), DisturbanceError> {
        self.current.validate("disturbances.current")?;
        self.waves.validate("disturbances.waves")?;
        self.uncertainty.validate("disturbances.uncertainty")?;
        Ok(())
    }

    /// `true` when every component is switched off.
    pub fn is_off(&self) -> bool {
        !self.current.enabled && !self.waves.enabled && !self.uncertainty.enabled
    }

    /// Draws the run: the perturbed plant (from `nominal`) and the disturbance set, with
    /// the stochastic processes realised on [0, `horizon_s`] (held constant after it).
    ///
    /// The wave loads use the vehicle's dimensions, B = T = `diameter`, L = `length`, and its
    /// ρ and g (`docs/disturbances.md#resolutions-of-the-papers-disturbance-model`). Components
    /// that are off, a zero H_s… cost nothing: a component is
    /// left out of the set when it is disabled.
    pub fn realise(
        &self,
        nominal: &RemusParams,
        horizon_s: f64,
    ) -> Result<Realisation, DisturbanceError> {
        self.validate()?;
        nominal.validate().map_err(DisturbanceError::Nominal)?;
        if !(horizon_s.is_finite() && horizon_s >= 0.0) {
            return Err(DisturbanceError::invalid(
                "horizon_s",
                horizon_s,
                ">= 0 and finite",
            ));
        }
        let u = &self.uncertainty;
        let plant = if u.enabled && (u.hydro_percent > 0.0 || u.rigid_percent > 0.0) {
            let p = u.perturb(nominal, &mut component_rng(self.seed, STREAM_PARAMETERS));
            Remus::new(p.clone()).map_err(|cause| DisturbanceError::Plant {
                seed: self.seed,
                cause,
            })?;
            p
        } else {
            nominal.clone()
        };
        let current = if self.current.enabled {
            Some(
                self.current
                    .realise(horizon_s, &mut component_rng(self.seed, STREAM_CURRENT))?,
            )
        } else {
            None
        };
        let waves = if self.waves.enabled {
            let d = plant.diameter;
            Some(self.waves.realise(
                d,
                plant.length,
                d,
                plant.rho,
                plant.g,
                &mut component_rng(self.seed, STREAM_WAVES),
            ))
        } else {
            None
        };
        let lumped = if u.enabled && u.has_lumped() {
            Some(u.realise_lumped(horizon_s, &mut component_rng(self.seed, STREAM_LUMPED))?)
        } else {
            None
        };
        Ok(Realisation {
            plant,
            disturbance: DisturbanceSet::new(current, waves, lumped),
        })
    }
}

/// Overrides of `[disturbances.current]` (every key optional; see [`CurrentSpec`]).
#[allow(missing_docs)]
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurrentOverrides {
    pub enabled: Option<bool>,
    pub mean_speed: Option<f64>,
    pub initial_speed: Option<f64>,
    pub speed_mu: Option<f64>,
    pub speed_noise: Option<f64>,
    pub speed_min: Option<f64>,
    pub speed_max: Option<f64>,
    pub mean_direction: Option<f64>,
    pub initial_direction: Option<f64>,
    pub direction_mu: Option<f64>,
    pub direction_noise: Option<f64>,
    pub direction_spread: Option<f64>,
    pub vertical_angle: Option<f64>,
    pub grid_step: Option<f64>,
}

/// Overrides of `[disturbances.waves]` (every key optional; see [`WaveSpec`]).
#[allow(missing_docs)]
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaveOverrides {
    pub enabled: Option<bool>,
    pub hs: Option<f64>,
    pub tp: Option<f64>,
    pub spectrum: Option<Spectrum>,
    pub gamma: Option<f64>,
    pub components: Option<usize>,
    pub band_low: Option<f64>,
    pub band_high: Option<f64>,
    pub jitter: Option<f64>,
    pub direction: Option<f64>,
    pub depth_attenuation: Option<bool>,
    pub phase: Option<WavePhase>,
    pub encounter_speed: Option<f64>,
    pub encounter_heading: Option<f64>,
    pub gain: Option<f64>,
}

/// Overrides of `[disturbances.uncertainty]` (every key optional; see [`UncertaintySpec`]).
#[allow(missing_docs)]
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintyOverrides {
    pub enabled: Option<bool>,
    pub hydro_percent: Option<f64>,
    pub rigid_percent: Option<f64>,
    pub corners: Option<bool>,
    pub lumped_max: Option<[f64; 6]>,
    pub lumped_omega_min: Option<f64>,
    pub lumped_omega_max: Option<f64>,
    pub lumped_tau: Option<f64>,
    pub grid_step: Option<f64>,
}

macro_rules! apply {
    ($spec:expr, $ov:expr; $($f:ident),* $(,)?) => {
        $( if let Some(v) = $ov.$f { $spec.$f = v; } )*
    };
}

/// The scenario's `[disturbances]` section.
///
/// ```toml
/// [disturbances]
/// preset = "paper"      # none | calm | paper | rough (default none)
/// seed = 7              # run seed, 0 … 2^63−1 (default 0)
/// [disturbances.waves]  # any key of the table overrides the preset
/// hs = 0.8
/// ```
///
/// A sub-table that is present switches its component on unless it says `enabled = false`
/// (so `preset = "none"` plus `[disturbances.current]` gives a current alone).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub struct DisturbanceConfig {
    /// The base preset.
    #[serde(default)]
    pub preset: Preset,
    /// The run seed (default 0).
    #[serde(default)]
    pub seed: u64,
    /// Overrides of the current.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub current: Option<CurrentOverrides>,
    /// Overrides of the waves.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub waves: Option<WaveOverrides>,
    /// Overrides of the uncertainty.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<UncertaintyOverrides>,
}

impl DisturbanceConfig {
    /// A configuration of `preset` with `seed` and no overrides (the command line's
    /// `--disturbances PRESET --seed N`).
    pub fn from_preset(preset: Preset, seed: u64) -> Self {
        Self {
            preset,
            seed,
            ..Self::default()
        }
    }

    /// The preset's values with the overrides applied, validated.
    pub fn resolve(&self) -> Result<DisturbanceSpec, DisturbanceError> {
        let mut s = DisturbanceSpec::preset(self.preset, self.seed);
        if let Some(o) = &self.current {
            let c = &mut s.current;
            c.enabled = o.enabled.unwrap_or(true);
            apply!(c, o; mean_speed, speed_mu, speed_noise, speed_min, speed_max,
                mean_direction, direction_mu, direction_noise, direction_spread,
                vertical_angle, grid_step);
            if o.initial_speed.is_some() {
                c.initial_speed = o.initial_speed;
            }
            if o.initial_direction.is_some() {
                c.initial_direction = o.initial_direction;
            }
        }
        if let Some(o) = &self.waves {
            let w = &mut s.waves;
            w.enabled = o.enabled.unwrap_or(true);
            apply!(w, o; hs, tp, spectrum, gamma, components, band_low, band_high, jitter,
                direction, depth_attenuation, phase, encounter_speed, encounter_heading, gain);
        }
        if let Some(o) = &self.uncertainty {
            let u = &mut s.uncertainty;
            u.enabled = o.enabled.unwrap_or(true);
            apply!(u, o; hydro_percent, rigid_percent, corners, lumped_max, lumped_omega_min,
                lumped_omega_max, lumped_tau, grid_step);
        }
        s.validate()?;
        Ok(s)
    }
}
