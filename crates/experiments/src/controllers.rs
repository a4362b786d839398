//! Controllers by name, for the command line and for studies.

use crate::ExperimentError;
use crate::ctc::ComputedTorque;
use auv_core::{Controller, ParamBound, Tau};
use auv_dynamics::Remus;
use baselines::anfsga::{AnfsgaController, AnfsgaParams, AnfsgaSettings};
use baselines::anfsmc::{AnfsmcController, AnfsmcParams, AnfsmcSettings};
use baselines::mpc::{LinearMpc, QpsoMpc, QpsoMpcParams};
use serde::Deserialize;
use smc_controller::{AnsController, AnsParams, AnsSettings};

/// Names accepted by [`build`]: the paper's controller, its three baselines, the clarabel
/// linear-MPC cross-check and the exact-model computed-torque yardstick.
pub const CONTROLLER_NAMES: [&str; 6] =
    ["ans", "qpso-mpc", "anfsga", "anfsmc", "linear-mpc", "ctc"];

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

/// Reads a controller's parameters with its own reader (None: its defaults), mapping the
/// error to [`ExperimentError::Parameters`] naming the controller.
fn read<T, E: std::fmt::Display>(
    controller: &str,
    params: Option<&toml::Table>,
    default: impl FnOnce() -> T,
    from_table: impl FnOnce(&toml::Table) -> Result<T, E>,
) -> Result<T, ExperimentError> {
    match params {
        None => Ok(default()),
        Some(t) => from_table(t).map_err(|e| ExperimentError::Parameters {
            controller: controller.to_string(),
            message: e.to_string(),
        }),
    }
}

fn unknown(name: &str) -> ExperimentError {
    ExperimentError::UnknownName {
        what: "controller",
        name: name.to_string(),
        allowed: CONTROLLER_NAMES.join(", "),
    }
}

fn rejected(controller: &str, e: impl std::fmt::Display) -> ExperimentError {
    ExperimentError::Parameters {
        controller: controller.to_string(),
        message: e.to_string(),
    }
}

/// The complete parameter table controller `name` runs with, given the (possibly partial or
/// absent) table `params`: every parameter with its value, defaults filled in. For reports.
pub fn resolved_params(
    name: &str,
    params: Option<&toml::Table>,
) -> Result<toml::Table, ExperimentError> {
    Ok(match name {
        "ans" => read(name, params, AnsParams::default, AnsParams::from_table)?.to_table(),
        "anfsga" => read(
            name,
            params,
            AnfsgaParams::default,
            AnfsgaParams::from_table,
        )?
        .to_table(),
        "anfsmc" => read(
            name,
            params,
            AnfsmcParams::default,
            AnfsmcParams::from_table,
        )?
        .to_table(),
        "qpso-mpc" | "linear-mpc" => read(
            name,
            params,
            QpsoMpcParams::default,
            QpsoMpcParams::from_table,
        )?
        .to_table(),
        "ctc" => {
            let p: CtcParams = parse(name, params)?;
            let mut t = toml::Table::new();
            t.insert("omega".into(), toml::Value::Float(p.omega));
            t
        }
        _ => return Err(unknown(name)),
    })
}

/// Builds the controller `name` with parameters `params` (a TOML table, controller-specific;
/// None for its defaults), knowing the `nominal` model, running at period `step` (s) and
/// saturating at `tau_max`. Unknown names are an error that lists [`CONTROLLER_NAMES`].
/// A stochastic controller (QPSO-MPC) gets seed 0: see [`build_seeded`].
pub fn build(
    name: &str,
    params: Option<&toml::Table>,
    nominal: &Remus,
    step: f64,
    tau_max: Tau,
) -> Result<Box<dyn Controller>, ExperimentError> {
    build_seeded(name, params, nominal, step, tau_max, 0)
}

/// The controllers that draw random numbers (their stream is seeded by [`build_seeded`]'s
/// `seed`); every other controller is deterministic.
pub const STOCHASTIC_CONTROLLERS: [&str; 1] = ["qpso-mpc"];

/// As [`build`], with the `seed` of a stochastic controller (QPSO-MPC's swarm; ignored by
/// the deterministic controllers). `auvlab track --seed N` passes the run's seed.
///
/// Model knowledge (`docs/baselines.md#model-knowledge-and-fairness`): `ans` and `anfsga` use the
/// nominal mass matrix
/// M₀ only; `anfsmc` the full nominal model in its equivalent control; `qpso-mpc` and
/// `linear-mpc` the full nominal model for prediction; `ctc` is handed the model it is
/// given (the yardstick runs it on the plant's own model).
pub fn build_seeded(
    name: &str,
    params: Option<&toml::Table>,
    nominal: &Remus,
    step: f64,
    tau_max: Tau,
    seed: u64,
) -> Result<Box<dyn Controller>, ExperimentError> {
    Ok(match name {
        "ans" => {
            // The tunable vector's names at the top level (smc_controller::AnsParams).
            let p = read(name, params, AnsParams::default, AnsParams::from_table)?;
            let settings = AnsSettings::new(step, tau_max);
            Box::new(AnsController::new(p, settings, nominal).map_err(|x| rejected(name, x))?)
        }
        "anfsga" => {
            let p = read(
                name,
                params,
                AnfsgaParams::default,
                AnfsgaParams::from_table,
            )?;
            let settings = AnfsgaSettings::new(step, tau_max);
            Box::new(AnfsgaController::new(p, settings, nominal).map_err(|x| rejected(name, x))?)
        }
        "anfsmc" => {
            let p = read(
                name,
                params,
                AnfsmcParams::default,
                AnfsmcParams::from_table,
            )?;
            let settings = AnfsmcSettings::new(step, tau_max);
            Box::new(AnfsmcController::new(p, settings, nominal).map_err(|x| rejected(name, x))?)
        }
        "qpso-mpc" => {
            let p = read(
                name,
                params,
                QpsoMpcParams::default,
                QpsoMpcParams::from_table,
            )?;
            Box::new(QpsoMpc::new(p, nominal, step, tau_max, seed).map_err(|x| rejected(name, x))?)
        }
        "linear-mpc" => {
            let p = read(
                name,
                params,
                QpsoMpcParams::default,
                QpsoMpcParams::from_table,
            )?;
            Box::new(LinearMpc::new(p, nominal, step, tau_max).map_err(|x| rejected(name, x))?)
        }
        "ctc" => {
            let p: CtcParams = parse(name, params)?;
            Box::new(ComputedTorque::new(
                nominal.clone(),
                p.omega,
                step,
                tau_max,
            )?)
        }
        _ => return Err(unknown(name)),
    })
}

/// Controllers with a tunable vector (`auvlab tune --controller`).
pub const TUNABLE_CONTROLLERS: [&str; 3] = ["ans", "anfsga", "anfsmc"];

/// A controller's tunable vector: names, bounds (with the encoding an optimiser searches) and
/// the hand-set values, in the controller's vector order. Built from the controller's own
/// parameter type, so the names are those of its parameter files.
#[derive(Debug, Clone, PartialEq)]
pub struct TunableSpace {
    /// The controller's name.
    pub controller: String,
    /// Parameter names, vector order.
    pub names: Vec<String>,
    /// Their bounds and encodings.
    pub bounds: Vec<ParamBound>,
    /// The hand-set values (documented in the controller's docs), the tuner's warm start.
    /// Fixed in code, so a recorded tuning command regenerates its result even after the
    /// tuned values became the controller's defaults.
    pub hand_set: Vec<f64>,
}

impl TunableSpace {
    /// The space of controller `name` (one of [`TUNABLE_CONTROLLERS`]).
    pub fn of(name: &str) -> Result<Self, ExperimentError> {
        let (names, bounds, hand_set) = match name {
            "ans" => (
                AnsParams::names(),
                AnsParams::bounds().to_vec(),
                AnsParams::hand_set().to_vector().to_vec(),
            ),
            "anfsga" => (
                AnfsgaParams::names(),
                AnfsgaParams::bounds(),
                AnfsgaParams::hand_set().to_vector(),
            ),
            "anfsmc" => (
                AnfsmcParams::names(),
                AnfsmcParams::bounds(),
                AnfsmcParams::hand_set().to_vector(),
            ),
            _ => {
                return Err(ExperimentError::UnknownName {
                    what: "tunable controller",
                    name: name.to_string(),
                    allowed: TUNABLE_CONTROLLERS.join(", "),
                });
            }
        };
        Ok(Self {
            controller: name.to_string(),
            names,
            bounds,
            hand_set,
        })
    }

    /// Dimension of the vector.
    pub fn dim(&self) -> usize {
        self.names.len()
    }

    /// Bounds of the encoded coordinates, vector order.
    pub fn encoded_bounds(&self) -> Vec<(f64, f64)> {
        self.bounds.iter().map(ParamBound::encoded).collect()
    }

    fn check_len(&self, got: usize) -> Result<(), ExperimentError> {
        if got == self.dim() {
            Ok(())
        } else {
            Err(ExperimentError::Parameters {
                controller: self.controller.clone(),
                message: format!("the tunable vector has {} entries, got {got}", self.dim()),
            })
        }
    }

    /// Encodes parameter values (vector order) for an optimiser.
    pub fn encode(&self, values: &[f64]) -> Result<Vec<f64>, ExperimentError> {
        self.check_len(values.len())?;
        Ok(self
            .bounds
            .iter()
            .zip(values)
            .map(|(b, &v)| b.encode(v))
            .collect())
    }

    /// The values of a parameter table in vector order (the inverse of [`Self::decode`]'s
    /// table): every name of the space must be there as a number.
    pub fn values(&self, table: &toml::Table) -> Result<Vec<f64>, ExperimentError> {
        self.names
            .iter()
            .map(|n| {
                table
                    .get(n)
                    .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
                    .ok_or_else(|| ExperimentError::Parameters {
                        controller: self.controller.clone(),
                        message: format!("{n} is missing or not a number"),
                    })
            })
            .collect()
    }

    /// Decodes an optimiser's vector into a parameter table (every name, values clamped to
    /// their bounds against round-off), as `auvlab track --params` reads it.
    pub fn decode(&self, x: &[f64]) -> Result<toml::Table, ExperimentError> {
        self.check_len(x.len())?;
        Ok(self
            .names
            .iter()
            .zip(&self.bounds)
            .zip(x)
            .map(|((n, b), &xi)| (n.clone(), toml::Value::Float(b.decode(xi))))
            .collect())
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
