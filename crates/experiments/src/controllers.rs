//! Controllers by name, for the command line and for studies.

use crate::ExperimentError;
use crate::ctc::ComputedTorque;
use auv_core::{Controller, Tau};
use auv_dynamics::Remus;
use serde::Deserialize;
use smc_controller::{AnsController, AnsParams, AnsSettings};

/// Names accepted by [`build`].
pub const CONTROLLER_NAMES: [&str; 2] = ["ans", "ctc"];

/// Parameters of `ctc` (TOML: `omega = 5.0`; unknown keys are rejected).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CtcParams {
    /// Bandwidth ω (rad/s): K_p = ω², K_d = 2ω.
    #[serde(default = "default_omega")]
    pub omega: f64,
}

fn default_omega() -> f64 {
    ComputedTorque::DEFAULT_OMEGA
}

impl Default for CtcParams {
    fn default() -> Self {
        Self {
            omega: default_omega(),
        }
    }
}

/// Reads a controller's parameter table (None: its defaults).
fn parse<T: for<'de> Deserialize<'de> + Default>(
    controller: &str,
    params: Option<&toml::Table>,
) -> Result<T, ExperimentError> {
    match params {
        None => Ok(T::default()),
        Some(t) => t
            .clone()
            .try_into()
            .map_err(|e: toml::de::Error| ExperimentError::Parameters {
                controller: controller.to_string(),
                message: e.message().to_string(),
            }),
    }
}

/// The complete parameter table controller `name` runs with, given the (possibly partial or
/// absent) table `params`: every parameter with its value, defaults filled in. For reports.
pub fn resolved_params(
    name: &str,
    params: Option<&toml::Table>,
) -> Result<toml::Table, ExperimentError> {
    let err = |message: String| ExperimentError::Parameters {
        controller: name.to_string(),
        message,
    };
    match name {
        "ans" => {
            let p = match params {
                None => AnsParams::default(),
                Some(t) => AnsParams::from_table(t).map_err(|e| err(e.to_string()))?,
            };
            Ok(p.to_table())
        }
        "ctc" => {
            let p: CtcParams = parse(name, params)?;
            let mut t = toml::Table::new();
            t.insert("omega".into(), toml::Value::Float(p.omega));
            Ok(t)
        }
        _ => Err(ExperimentError::UnknownName {
            what: "controller",
            name: name.to_string(),
            allowed: CONTROLLER_NAMES.join(", "),
        }),
    }
}

/// Builds the controller `name` with parameters `params` (a TOML table, controller-specific;
/// None for its defaults), knowing the `nominal` model, running at period `step` (s) and
/// saturating at `tau_max`. Unknown names are an error that lists [`CONTROLLER_NAMES`].
pub fn build(
    name: &str,
    params: Option<&toml::Table>,
    nominal: &Remus,
    step: f64,
    tau_max: Tau,
) -> Result<Box<dyn Controller>, ExperimentError> {
    match name {
        "ctc" => {
            let p: CtcParams = parse(name, params)?;
            Ok(Box::new(ComputedTorque::new(
                nominal.clone(),
                p.omega,
                step,
                tau_max,
            )?))
        }
        "ans" => {
            // The tunable vector's names at the top level (smc_controller::AnsParams).
            let p = match params {
                None => AnsParams::default(),
                Some(t) => AnsParams::from_table(t).map_err(|e| ExperimentError::Parameters {
                    controller: name.to_string(),
                    message: e.to_string(),
                })?,
            };
            let settings = AnsSettings::new(step, tau_max);
            let c = AnsController::new(p, settings, nominal).map_err(|e| {
                ExperimentError::Parameters {
                    controller: name.to_string(),
                    message: e.to_string(),
                }
            })?;
            Ok(Box::new(c))
        }
        _ => Err(ExperimentError::UnknownName {
            what: "controller",
            name: name.to_string(),
            allowed: CONTROLLER_NAMES.join(", "),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(r: Result<Box<dyn Controller>, ExperimentError>) -> String {
        match r {
            Ok(_) => panic!("expected an error"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn builds_by_name_and_checks_parameters() {
        let m = Remus::prestero();
        let lim = crate::DEFAULT_TAU_MAX;
        let c = build("ctc", None, &m, 0.01, lim).unwrap();
        assert_eq!((c.name(), c.period()), ("ctc", 0.01));
        let t: toml::Table = toml::from_str("omega = 3.0").unwrap();
        assert!(build("ctc", Some(&t), &m, 0.01, lim).is_ok());
        let t: toml::Table = toml::from_str("omega = -3.0").unwrap();
        assert!(err(build("ctc", Some(&t), &m, 0.01, lim)).contains("omega"));
        let t: toml::Table = toml::from_str("omga = 3.0").unwrap();
        let e = err(build("ctc", Some(&t), &m, 0.01, lim));
        assert!(e.contains("omga"), "{e}");
        let full = resolved_params("ans", None).unwrap();
        assert_eq!(full.len(), smc_controller::N_PARAMS);
        assert_eq!(
            resolved_params("ctc", None).unwrap()["omega"].as_float(),
            Some(5.0)
        );
        let a = build("ans", None, &m, 0.01, lim).unwrap();
        assert_eq!(a.name(), "ans");
        let t: toml::Table = toml::from_str("c_x = 9.0").unwrap();
        let e = err(build("ans", Some(&t), &m, 0.01, lim));
        assert!(e.contains("c_x") && e.contains("[0.2, 5]"), "{e}");
        let e = err(build("pid", None, &m, 0.01, lim));
        assert!(CONTROLLER_NAMES.iter().all(|n| e.contains(n)), "{e}");
    }
}
