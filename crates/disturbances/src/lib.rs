//! # disturbances
//!
//! Seeded, reproducible environmental disturbances and model uncertainty for the auvlab
//! REMUS model, plugged in through [`auv_core::Disturbance`] so the model never knows which
//! disturbances act (paper eq. (2): D = D_oc + D_wa, plus the d_i of its Section 2):
//!
//! * [`current`]: ocean current, constant or with speed and direction as bounded first-order
//!   Gauss–Markov processes in NED (Fossen 2011, §8.3); the model uses ν_r = ν − ν_c
//!   (paper eq. (3) as the relative-velocity model);
//! * [`waves`]: the first-order wave loads of paper eqs. (4)–(5) from a Pierson–Moskowitz or
//!   JONSWAP spectrum (Fossen 2011, §8.2.1), deep-water dispersion, position-based
//!   (encounter) phase, optional depth attenuation;
//! * [`uncertainty`]: a parametric perturbation of the plant's mass and damping coefficients
//!   drawn once per run, and a bounded, band-limited lumped acceleration d_i(t);
//! * [`DisturbanceConfig`] (the scenario's `[disturbances]` TOML section) →
//!   [`DisturbanceSpec`] (validated values) → [`Realisation`] (perturbed plant +
//!   [`DisturbanceSet`]) for one seed; presets `none`, `calm`, `paper`, `rough`.
//!
//! Everything random is drawn at construction from ChaCha8 streams derived from the one run
//! seed (one stream per component, [`component_rng`]); afterwards a disturbance is a pure
//! function of (t, vehicle state), as RK4 requires. Documentation of the models, defaults,
//! presets and measured figures: `docs/disturbances.md`.
//!
//! ```
//! use auv_core::Disturbed;
//! use auv_dynamics::{QuaternionForm, Remus, RemusParams};
//! use disturbances::{DisturbanceConfig, Preset};
//!
//! let config = DisturbanceConfig::from_preset(Preset::Paper, 42);
//! let spec = config.resolve()?;
//! let run = spec.realise(&RemusParams::prestero(), 60.0)?;
//! let plant = Remus::new(run.plant.clone())?; // perturbed plant; controllers keep nominal
//! let form = QuaternionForm(&plant);
//! let _dynamics = Disturbed::new(&form, &run.disturbance); // a plain auv_core::Dynamics
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod config;
pub mod current;
mod error;
pub mod path;
mod set;
pub mod uncertainty;
pub mod waves;

pub use config::{
    CurrentOverrides, DisturbanceConfig, DisturbanceSpec, Preset, STREAM_CURRENT, STREAM_LUMPED,
    STREAM_PARAMETERS, STREAM_WAVES, UncertaintyOverrides, WaveOverrides, component_rng,
    modified_pm_peak_period,
};
pub use current::{Current, CurrentSpec};
pub use error::{DisturbanceError, Error, Result};
pub use set::{DisturbanceSet, Realisation, Sum, environment_columns};
pub use uncertainty::{LumpedUncertainty, UncertaintySpec};
pub use waves::{Spectrum, WavePhase, WaveSpec, Waves, spectral_density};
