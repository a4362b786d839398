//! A closed-loop case as data: what a study records in its manifest and rebuilds a
//! [`Case`] from for any seed, and the `auvlab` flags that build the same case.

use crate::closed_loop::{ClosedLoopSettings, DisturbanceSampling};
use crate::protocol::Protocol;
use crate::{Case, ExperimentError, Trajectory};
use auv_core::Tau;
use auv_dynamics::{Remus, RemusParams};
use disturbances::{
    CurrentOverrides, DisturbanceConfig, Preset, UncertaintyOverrides, WaveOverrides,
};
use serde::{Deserialize, Serialize};

/// Everything of a [`Case`] but its seed, serialisable (limits: `null` is no limit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseSpec {
    /// The reference (`paper`, `straight`, `spiral`).
    pub trajectory: String,
    /// The disturbance preset; `None`: no disturbance, nominal plant.
    pub disturbances: Option<Preset>,
    /// Control and integration step (s).
    pub step: f64,
    /// Duration (s); `None`: the trajectory's.
    pub duration: Option<f64>,
    /// Per-axis force limits; `None`: [`crate::DEFAULT_TAU_MAX`]; a `None` axis is unlimited.
    pub tau_max: Option<[Option<f64>; 6]>,
    /// An embedded vehicle by name ([`auv_dynamics::VEHICLE_NAMES`]) or a vehicle file;
    /// `None`: the embedded Prestero REMUS 100 (`prestero`).
    pub vehicle: Option<String>,
    /// Disturbance sampling within a step.
    pub sampling: DisturbanceSampling,
    /// Prefilter, start, Mp definition and control period ([`Protocol`]).
    #[serde(default)]
    pub protocol: Protocol,
    /// Overrides of the preset's disturbance values (robustness sweeps); needs a preset.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub overrides: Option<DisturbanceOverrides>,
}

/// Overrides of a disturbance preset's current, waves and uncertainty (any value of
/// `docs/disturbances.md`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceOverrides {
    /// Current values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub current: Option<CurrentOverrides>,
    /// Wave values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub waves: Option<WaveOverrides>,
    /// Model-uncertainty values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<UncertaintyOverrides>,
}

impl CaseSpec {
    /// The default case of `trajectory` under `disturbances` (what `auvlab track` builds
    /// without loop flags).
    pub fn standard(trajectory: &str, disturbances: Option<Preset>) -> Self {
        Self {
            trajectory: trajectory.to_string(),
            disturbances,
            step: crate::closed_loop::DEFAULT_STEP,
            duration: None,
            tau_max: None,
            vehicle: None,
            sampling: DisturbanceSampling::default(),
            protocol: Protocol::default(),
            overrides: None,
        }
    }

    /// Whether this is the paper's case 1 under the `paper` disturbances with every loop
    /// setting at its default: the only case where the paper's numbers may stand beside ours.
    pub fn is_papers_case(&self) -> bool {
        *self == Self::standard("paper", Some(Preset::Paper))
    }

    /// The force limits as a vector (∞ for an unlimited axis).
    pub fn tau_max(&self) -> Tau {
        match self.tau_max {
            None => crate::DEFAULT_TAU_MAX,
            Some(v) => Tau::from_iterator(v.iter().map(|x| x.unwrap_or(f64::INFINITY))),
        }
    }

    /// Limits from a vector (∞ becomes an unlimited axis; the default stays `None`).
    pub fn limits_from(tau: &Tau) -> Option<[Option<f64>; 6]> {
        (*tau != crate::DEFAULT_TAU_MAX)
            .then(|| std::array::from_fn(|j| tau[j].is_finite().then_some(tau[j])))
    }

    /// The nominal vehicle: by name when `vehicle` is one of [`auv_dynamics::VEHICLE_NAMES`],
    /// else read from that file.
    pub fn vehicle(&self) -> Result<Remus, ExperimentError> {
        match self.vehicle.as_deref() {
            None => Ok(Remus::prestero()),
            Some(n) if auv_dynamics::VEHICLE_NAMES.iter().any(|(v, _)| *v == n) => {
                Ok(Remus::named(n)?)
            }
            Some(p) => Ok(Remus::new(RemusParams::from_file(std::path::Path::new(
                p,
            ))?)?),
        }
    }

    /// The case for `seed`.
    pub fn build(&self, seed: u64) -> Result<Case, ExperimentError> {
        self.build_with(&self.vehicle()?, seed)
    }

    /// The case for `seed` on an already-read nominal vehicle.
    pub fn build_with(&self, nominal: &Remus, seed: u64) -> Result<Case, ExperimentError> {
        let reference = Trajectory::by_name(&self.trajectory)?;
        let mut settings = ClosedLoopSettings::for_trajectory(&reference);
        settings.step = self.step;
        if let Some(d) = self.duration {
            settings.duration = d;
        }
        settings.sampling = self.sampling;
        let reference = self.protocol.apply(reference, &mut settings)?;
        let config = self.disturbance_config(seed)?;
        let mut case = Case::with_disturbances(
            nominal.clone(),
            reference,
            settings,
            self.tau_max(),
            config,
            seed,
        )?;
        case.protocol = Some(self.protocol);
        Ok(case)
    }

    /// The disturbance configuration for `seed`: the preset with the overrides (`None`
    /// without a preset).
    pub fn disturbance_config(
        &self,
        seed: u64,
    ) -> Result<Option<DisturbanceConfig>, ExperimentError> {
        match (self.disturbances, &self.overrides) {
            (None, Some(_)) => Err(ExperimentError::Study {
                field: "disturbances".into(),
                message: "overrides of disturbance values need a preset".into(),
            }),
            (None, None) => Ok(None),
            (Some(p), o) => {
                let mut c = DisturbanceConfig::from_preset(p, seed);
                if let Some(o) = o {
                    c.current = o.current.clone();
                    c.waves = o.waves.clone();
                    c.uncertainty = o.uncertainty.clone();
                }
                Ok(Some(c))
            }
        }
    }

    /// The `auvlab` flags (of `track`, `tune` and `compare`) that build this case, defaults
    /// left out.
    pub fn flags(&self) -> Vec<String> {
        let mut f = vec!["--trajectory".to_string(), self.trajectory.clone()];
        if let Some(p) = self.disturbances {
            f.extend(["--disturbances".into(), p.name().into()]);
        }
        if self.step != crate::closed_loop::DEFAULT_STEP {
            f.extend(["--step".into(), self.step.to_string()]);
        }
        if let Some(d) = self.duration {
            f.extend(["--duration".into(), d.to_string()]);
        }
        if let Some(t) = self.tau_max {
            let v: Vec<String> = t
                .iter()
                .map(|x| x.map_or("inf".to_string(), |v| v.to_string()))
                .collect();
            f.extend(["--tau-max".into(), v.join(",")]);
        }
        if let Some(v) = &self.vehicle {
            f.extend(["--vehicle".into(), v.clone()]);
        }
        if self.sampling == DisturbanceSampling::PerStage {
            f.extend(["--sampling".into(), "stage".into()]);
        }
        let (p, d) = (&self.protocol, Protocol::default());
        if p.prefilter != d.prefilter {
            f.extend(["--prefilter".into(), p.prefilter.to_string()]);
        }
        if p.start != d.start {
            f.extend(["--start".into(), p.start.name().into()]);
        }
        if p.mp != d.mp {
            f.extend(["--mp".into(), p.mp.name().into()]);
        }
        if let Some(c) = p.control_period {
            f.extend(["--control-period".into(), c.to_string()]);
        }
        f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_standard_spec_builds_the_standard_case() {
        let s = CaseSpec::standard("paper", Some(Preset::Paper));
        assert!(s.is_papers_case());
        let a = s.build(3).unwrap().evaluate("ans", None).unwrap();
        let b = Case::standard("paper", Some(Preset::Paper), 3)
            .unwrap()
            .evaluate("ans", None)
            .unwrap();
        assert_eq!(a.cost().to_bits(), b.cost().to_bits());
        assert_eq!(
            s.flags(),
            ["--trajectory", "paper", "--disturbances", "paper"]
        );
        let mut t = s.clone();
        t.tau_max =
            CaseSpec::limits_from(&Tau::new(100.0, 8000.0, 1000.0, 10.0, 200.0, f64::INFINITY));
        assert!(!t.is_papers_case());
        assert_eq!(t.tau_max()[5], f64::INFINITY);
        assert!(
            t.flags()
                .join(" ")
                .contains("--tau-max 100,8000,1000,10,200,inf")
        );
        assert_eq!(CaseSpec::limits_from(&crate::DEFAULT_TAU_MAX), None);
    }
}
