//! Controllers by name, for the command line and for studies: one typed registry.
//!
//! [`ControllerKind`] lists every controller ([`CONTROLLER_NAMES`] in that order);
//! [`ControllerParams`] is one controller's typed parameters, read from a parameter table
//! ([`ControllerParams::read`]), decoded from an optimiser's vector ([`TunableSpace::decode`])
//! or written back as a table ([`ControllerParams::to_table`]), and builds the controller
//! ([`ControllerParams::build`]). Each controller's parameter type implements
//! [`auv_core::ParamVector`], so names, bounds and the table form are the type's own.
//!
//! A parameter *file* (what `auvlab track --params` reads, what `auvlab tune` writes) holds
//! metadata beside the parameters ([`PARAMS_FILE_METADATA_KEYS`]); they are stripped here,
//! before the table reaches the controller's parameter reader, which rejects any key that
//! names no parameter.

use crate::ExperimentError;
use crate::ctc::ComputedTorque;
use auv_core::{Controller, ParamBound, ParamToml, ParamVector, Tau};
use auv_dynamics::Remus;
use baselines::anfsga::{AnfsgaController, AnfsgaParams, AnfsgaSettings};
use baselines::anfsmc::{AnfsmcController, AnfsmcParams, AnfsmcSettings};
use baselines::mpc::{LinearMpc, QpsoMpc, QpsoMpcParams};
use serde::Deserialize;
use smc_controller::{AnsController, AnsParams, AnsSettings};

/// Names accepted by [`build`]: the paper's controller, its three baselines, the clarabel
/// linear-MPC cross-check and the exact-model computed-torque yardstick
/// ([`ControllerKind::ALL`] in the same order).
pub const CONTROLLER_NAMES: [&str; 6] =
    ["ans", "qpso-mpc", "anfsga", "anfsmc", "linear-mpc", "ctc"];

/// Controllers with a tunable vector (`auvlab tune --controller`): the kinds whose
/// [`ControllerKind::space`] is `Some`.
pub const TUNABLE_CONTROLLERS: [&str; 3] = ["ans", "anfsga", "anfsmc"];

/// The controllers that draw random numbers (their stream is seeded by [`build_seeded`]'s
/// `seed`); every other controller is deterministic.
pub const STOCHASTIC_CONTROLLERS: [&str; 1] = ["qpso-mpc"];

/// Top-level keys of a parameter file that are metadata, not parameters: written by
/// `auvlab tune` (`cost`, `controller`, `command`, tables `settings`, `tuning`, `history`,
/// `provenance`) and stripped before a controller reads the file's parameters.
pub const PARAMS_FILE_METADATA_KEYS: [&str; 7] = [
    "cost",
    "controller",
    "command",
    "settings",
    "tuning",
    "history",
    "provenance",
];

/// Parameters of `ctc` (TOML: `omega = 5.0`; unknown keys are rejected). Not tunable: the
/// yardstick's bandwidth is fixed by `docs/experiments.md`, so it is read by serde rather
/// than through [`ParamVector`].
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

/// One of the controllers auvlab can run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ControllerKind {
    /// `ans`: the paper's adaptive neural sliding-mode controller ([`AnsParams`]).
    Ans,
    /// `qpso-mpc`: MPC solved by QPSO at each instant ([`QpsoMpcParams`]); stochastic.
    QpsoMpc,
    /// `anfsga`: adaptive neuro-fuzzy sliding mode, GA-tuned ([`AnfsgaParams`]).
    Anfsga,
    /// `anfsmc`: adaptive neuro-fuzzy sliding mode with online adaptation
    /// ([`AnfsmcParams`]).
    Anfsmc,
    /// `linear-mpc`: the clarabel linearised-MPC cross-check ([`QpsoMpcParams`]).
    LinearMpc,
    /// `ctc`: the exact-model computed-torque yardstick ([`CtcParams`]).
    Ctc,
}

impl ControllerKind {
    /// Every kind, in the order of [`CONTROLLER_NAMES`].
    pub const ALL: [Self; 6] = [
        Self::Ans,
        Self::QpsoMpc,
        Self::Anfsga,
        Self::Anfsmc,
        Self::LinearMpc,
        Self::Ctc,
    ];

    /// The name the command line and parameter files use.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Ans => "ans",
            Self::QpsoMpc => "qpso-mpc",
            Self::Anfsga => "anfsga",
            Self::Anfsmc => "anfsmc",
            Self::LinearMpc => "linear-mpc",
            Self::Ctc => "ctc",
        }
    }

    /// The kind named `name`; an unknown name is an error that lists [`CONTROLLER_NAMES`].
    pub fn parse(name: &str) -> Result<Self, ExperimentError> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| ExperimentError::UnknownName {
                what: "controller",
                name: name.to_string(),
                allowed: CONTROLLER_NAMES.join(", "),
            })
    }

    /// Whether the controller draws random numbers (seeded by [`build_seeded`]'s `seed`).
    pub const fn is_stochastic(self) -> bool {
        matches!(self, Self::QpsoMpc)
    }

    /// The controller's tunable vector, for those an optimiser tunes
    /// ([`TUNABLE_CONTROLLERS`]); `None` for the others.
    pub fn space(self) -> Option<TunableSpace> {
        match self {
            Self::Ans => Some(TunableSpace::new::<AnsParams>(self)),
            Self::Anfsga => Some(TunableSpace::new::<AnfsgaParams>(self)),
            Self::Anfsmc => Some(TunableSpace::new::<AnfsmcParams>(self)),
            Self::QpsoMpc | Self::LinearMpc | Self::Ctc => None,
        }
    }
}

/// A controller's typed parameters: the kind and its parameter type's value.
#[derive(Debug, Clone, PartialEq)]
pub enum ControllerParams {
    /// `ans`.
    Ans(AnsParams),
    /// `qpso-mpc`.
    QpsoMpc(QpsoMpcParams),
    /// `anfsga`.
    Anfsga(AnfsgaParams),
    /// `anfsmc`.
    Anfsmc(AnfsmcParams),
    /// `linear-mpc` (the MPC's settings; the QPSO-only ones are ignored).
    LinearMpc(QpsoMpcParams),
    /// `ctc`.
    Ctc(CtcParams),
}

/// The entries of `table` that are not [`PARAMS_FILE_METADATA_KEYS`].
fn parameters_of(table: &toml::Table) -> toml::Table {
    table
        .iter()
        .filter(|(k, _)| !PARAMS_FILE_METADATA_KEYS.contains(&k.as_str()))
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect()
}

/// An [`ExperimentError::Parameters`] of `kind` with `e`'s message.
fn rejected(kind: ControllerKind, e: impl std::fmt::Display) -> ExperimentError {
    ExperimentError::Parameters {
        controller: kind.name().to_string(),
        message: e.to_string(),
    }
}

/// Reads the parameters of a (metadata-stripped) table into `P`, over its defaults.
fn read<P>(kind: ControllerKind, table: Option<&toml::Table>) -> Result<P, ExperimentError>
where
    P: ParamVector,
    P::Error: std::fmt::Display,
{
    match table {
        None => Ok(P::default()),
        Some(t) => P::from_table(t).map_err(|e| rejected(kind, e)),
    }
}

impl ControllerParams {
    /// The parameters controller `kind` runs with given the (possibly partial or absent)
    /// parameter table `table`: its metadata keys stripped, absent parameters at their
    /// defaults; an unknown key, a wrong type or an out-of-bounds value is an
    /// [`ExperimentError::Parameters`] naming the controller and the key.
    pub fn read(
        kind: ControllerKind,
        table: Option<&toml::Table>,
    ) -> Result<Self, ExperimentError> {
        let stripped = table.map(parameters_of);
        let t = stripped.as_ref();
        Ok(match kind {
            ControllerKind::Ans => Self::Ans(read(kind, t)?),
            ControllerKind::QpsoMpc => Self::QpsoMpc(read(kind, t)?),
            ControllerKind::Anfsga => Self::Anfsga(read(kind, t)?),
            ControllerKind::Anfsmc => Self::Anfsmc(read(kind, t)?),
            ControllerKind::LinearMpc => Self::LinearMpc(read(kind, t)?),
            ControllerKind::Ctc => Self::Ctc(match t {
                None => CtcParams::default(),
                Some(t) => t
                    .clone()
                    .try_into()
                    .map_err(|e: toml::de::Error| rejected(kind, e.message()))?,
            }),
        })
    }

    /// The parameters of `kind` from a vector of values in its vector order
    /// ([`ParamVector::from_vector`]: checked against the bounds); `ctc` has no vector.
    pub fn from_vector(kind: ControllerKind, v: &[f64]) -> Result<Self, ExperimentError> {
        fn typed<P: ParamVector>(kind: ControllerKind, v: &[f64]) -> Result<P, ExperimentError>
        where
            P::Error: std::fmt::Display,
        {
            P::from_vector(v).map_err(|e| rejected(kind, e))
        }
        Ok(match kind {
            ControllerKind::Ans => Self::Ans(typed(kind, v)?),
            ControllerKind::QpsoMpc => Self::QpsoMpc(typed(kind, v)?),
            ControllerKind::Anfsga => Self::Anfsga(typed(kind, v)?),
            ControllerKind::Anfsmc => Self::Anfsmc(typed(kind, v)?),
            ControllerKind::LinearMpc => Self::LinearMpc(typed(kind, v)?),
            ControllerKind::Ctc => return Err(rejected(kind, "ctc has no parameter vector")),
        })
    }

    /// The kind these parameters are for.
    pub fn kind(&self) -> ControllerKind {
        match self {
            Self::Ans(_) => ControllerKind::Ans,
            Self::QpsoMpc(_) => ControllerKind::QpsoMpc,
            Self::Anfsga(_) => ControllerKind::Anfsga,
            Self::Anfsmc(_) => ControllerKind::Anfsmc,
            Self::LinearMpc(_) => ControllerKind::LinearMpc,
            Self::Ctc(_) => ControllerKind::Ctc,
        }
    }

    /// Every parameter as a table, vector order (for reports and parameter files).
    pub fn to_table(&self) -> toml::Table {
        match self {
            Self::Ans(p) => p.to_table(),
            Self::QpsoMpc(p) | Self::LinearMpc(p) => p.to_table(),
            Self::Anfsga(p) => p.to_table(),
            Self::Anfsmc(p) => p.to_table(),
            Self::Ctc(p) => {
                let mut t = toml::Table::new();
                t.insert("omega".into(), toml::Value::Float(p.omega));
                t
            }
        }
    }

    /// Builds the controller, knowing the `nominal` model, running at period `step` (s),
    /// saturating at `tau_max`, with `seed` for a stochastic controller (ignored by the
    /// others).
    ///
    /// Model knowledge (docs/controllers.md, docs/baselines.md): `ans` and `anfsga` use the
    /// nominal mass matrix M₀ only; `anfsmc` the full nominal model in its equivalent
    /// control; `qpso-mpc` and `linear-mpc` the full nominal model for prediction; `ctc` is
    /// handed the model it is given (the yardstick runs it on the plant's own model).
    pub fn build(
        &self,
        nominal: &Remus,
        step: f64,
        tau_max: Tau,
        seed: u64,
    ) -> Result<Box<dyn Controller>, ExperimentError> {
        let kind = self.kind();
        Ok(match self {
            Self::Ans(p) => Box::new(ans_controller(p, nominal, step, tau_max)?),
            Self::Anfsga(p) => Box::new(anfsga_controller(p, nominal, step, tau_max)?),
            Self::Anfsmc(p) => Box::new(
                AnfsmcController::new(*p, AnfsmcSettings::new(step, tau_max), nominal)
                    .map_err(|e| rejected(kind, e))?,
            ),
            Self::QpsoMpc(p) => Box::new(
                QpsoMpc::new(p.clone(), nominal, step, tau_max, seed)
                    .map_err(|e| rejected(kind, e))?,
            ),
            Self::LinearMpc(p) => Box::new(
                LinearMpc::new(p.clone(), nominal, step, tau_max).map_err(|e| rejected(kind, e))?,
            ),
            Self::Ctc(p) => Box::new(ComputedTorque::new(
                nominal.clone(),
                p.omega,
                step,
                tau_max,
            )?),
        })
    }
}

/// The ANS controller of `params` as [`ControllerParams::build`] builds it (the concrete type,
/// for the lane-batched evaluation of a tuning population).
pub(crate) fn ans_controller(
    params: &AnsParams,
    nominal: &Remus,
    step: f64,
    tau_max: Tau,
) -> Result<AnsController, ExperimentError> {
    AnsController::new(*params, AnsSettings::new(step, tau_max), nominal)
        .map_err(|e| rejected(ControllerKind::Ans, e))
}

/// The ANFSGA controller of `params` as [`ControllerParams::build`] builds it (the concrete
/// type, for the lane-batched evaluation of a tuning population).
pub(crate) fn anfsga_controller(
    params: &AnfsgaParams,
    nominal: &Remus,
    step: f64,
    tau_max: Tau,
) -> Result<AnfsgaController, ExperimentError> {
    AnfsgaController::new(*params, AnfsgaSettings::new(step, tau_max), nominal)
        .map_err(|e| rejected(ControllerKind::Anfsga, e))
}

/// The complete parameter table controller `name` runs with, given the (possibly partial or
/// absent) table `params`: every parameter with its value, defaults filled in. For reports.
pub fn resolved_params(
    name: &str,
    params: Option<&toml::Table>,
) -> Result<toml::Table, ExperimentError> {
    Ok(ControllerParams::read(ControllerKind::parse(name)?, params)?.to_table())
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

/// As [`build`], with the `seed` of a stochastic controller (QPSO-MPC's swarm; ignored by
/// the deterministic controllers). `auvlab track --seed N` passes the run's seed.
/// [`ControllerParams::build`] says what each controller knows of the model.
pub fn build_seeded(
    name: &str,
    params: Option<&toml::Table>,
    nominal: &Remus,
    step: f64,
    tau_max: Tau,
    seed: u64,
) -> Result<Box<dyn Controller>, ExperimentError> {
    ControllerParams::read(ControllerKind::parse(name)?, params)?
        .build(nominal, step, tau_max, seed)
}

/// A controller's tunable vector: names, bounds (with the encoding an optimiser searches) and
/// the hand-set values, in the controller's vector order. Built from the controller's own
/// parameter type ([`ParamVector`]), so the names are those of its parameter files.
#[derive(Debug, Clone, PartialEq)]
pub struct TunableSpace {
    /// The controller's name.
    pub controller: String,
    /// The controller.
    pub kind: ControllerKind,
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
    /// The space of parameter type `P`, for controller `kind`.
    fn new<P: ParamVector>(kind: ControllerKind) -> Self {
        Self {
            controller: kind.name().to_string(),
            kind,
            names: P::names(),
            bounds: P::bounds(),
            hand_set: P::hand_set().to_vector(),
        }
    }

    /// The space of controller `name` (one of [`TUNABLE_CONTROLLERS`]).
    pub fn of(name: &str) -> Result<Self, ExperimentError> {
        ControllerKind::parse(name)
            .ok()
            .and_then(ControllerKind::space)
            .ok_or_else(|| ExperimentError::UnknownName {
                what: "tunable controller",
                name: name.to_string(),
                allowed: TUNABLE_CONTROLLERS.join(", "),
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

    /// The values of a parameter table in vector order: every name of the space must be
    /// there as a number (other keys are ignored).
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

    /// Decodes an optimiser's vector into the controller's typed parameters: each
    /// coordinate decoded by its bound ([`ParamBound::decode`], round-off clamped), then
    /// checked ([`ControllerParams::from_vector`]). No table in between.
    pub fn decode(&self, x: &[f64]) -> Result<ControllerParams, ExperimentError> {
        self.check_len(x.len())?;
        let v: Vec<f64> = self
            .bounds
            .iter()
            .zip(x)
            .map(|(b, &xi)| b.decode(xi))
            .collect();
        ControllerParams::from_vector(self.kind, &v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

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

    #[test]
    fn the_registry_lists_every_controller_name() {
        let names: Vec<&str> = ControllerKind::ALL.iter().map(|k| k.name()).collect();
        assert_eq!(names, CONTROLLER_NAMES);
        for k in ControllerKind::ALL {
            assert_eq!(ControllerKind::parse(k.name()).unwrap(), k);
            assert_eq!(
                k.space().is_some(),
                TUNABLE_CONTROLLERS.contains(&k.name()),
                "{k:?}"
            );
            assert_eq!(
                k.is_stochastic(),
                STOCHASTIC_CONTROLLERS.contains(&k.name())
            );
            let p = ControllerParams::read(k, None).unwrap();
            assert_eq!(p.kind(), k);
            // Every controller builds from its defaults, and its table reads back.
            let m = Remus::prestero();
            p.build(&m, 0.01, crate::DEFAULT_TAU_MAX, 0).unwrap();
            assert_eq!(ControllerParams::read(k, Some(&p.to_table())).unwrap(), p);
        }
        let e = TunableSpace::of("ctc").unwrap_err().to_string();
        assert!(
            e.contains("ctc") && e.contains("ans, anfsga, anfsmc"),
            "{e}"
        );
    }

    #[test]
    fn parameter_files_lose_their_metadata_and_keep_their_checks() {
        let file = "controller = \"anfsga\"\ncommand = \"auvlab tune\"\ncost = 1.5\nk_x = 7\n\
                    [settings]\nseed = 1\n[tuning]\na = 1\n[history]\nbest_cost = [1.0]\n\
                    [provenance]\nprogram = \"auvlab\"\n";
        let t: toml::Table = toml::from_str(file).unwrap();
        for k in PARAMS_FILE_METADATA_KEYS {
            assert!(t.contains_key(k), "{k}");
        }
        let p = ControllerParams::read(ControllerKind::Anfsga, Some(&t)).unwrap();
        let ControllerParams::Anfsga(p) = p else {
            panic!("{p:?}")
        };
        assert_eq!(p.dof[0].k, 7.0);
        assert_eq!(p.dof[1], AnfsgaParams::default().dof[1]);
        let t: toml::Table = toml::from_str("cost = 1.0\nk_xx = 7").unwrap();
        let e = ControllerParams::read(ControllerKind::Anfsga, Some(&t))
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("anfsga parameters:") && e.contains("`k_xx`") && e.contains("lambda_x"),
            "{e}"
        );
        let t: toml::Table = toml::from_str("cost = 1.0\nhorizon = 3").unwrap();
        assert!(ControllerParams::read(ControllerKind::LinearMpc, Some(&t)).is_ok());
        let t: toml::Table = toml::from_str("gamma_z = 1e9").unwrap();
        let e = ControllerParams::read(ControllerKind::Anfsmc, Some(&t))
            .unwrap_err()
            .to_string();
        assert!(e.contains("gamma_z") && e.contains("[0.1, 100000]"), "{e}");
    }

    /// Vector → params → vector and table → params → table for `kind`, from a point of the
    /// unit cube mapped into the encoded box.
    fn round_trip(kind: ControllerKind, unit: &[f64]) {
        let space = kind.space().unwrap();
        let x: Vec<f64> = space
            .encoded_bounds()
            .iter()
            .zip(unit)
            .map(|(&(lo, hi), &u)| lo + u * (hi - lo))
            .collect();
        let p = space.decode(&x).unwrap();
        let v: Vec<f64> = space
            .bounds
            .iter()
            .zip(&x)
            .map(|(b, &xi)| b.decode(xi))
            .collect();
        let q = ControllerParams::from_vector(kind, &v).unwrap();
        assert_eq!(q, p);
        let back = match &p {
            ControllerParams::Ans(p) => p.to_vector(),
            ControllerParams::Anfsga(p) => p.to_vector(),
            ControllerParams::Anfsmc(p) => p.to_vector(),
            other => panic!("{other:?}"),
        };
        assert_eq!(
            back.iter().map(|b| b.to_bits()).collect::<Vec<_>>(),
            v.iter().map(|b| b.to_bits()).collect::<Vec<_>>()
        );
        let t = p.to_table();
        let mut keys: Vec<String> = t.keys().cloned().collect();
        let mut names = space.names.clone();
        keys.sort();
        names.sort();
        assert_eq!(keys, names);
        assert_eq!(space.values(&t).unwrap(), v);
        let r = ControllerParams::read(kind, Some(&t)).unwrap();
        assert_eq!(r, p);
        assert_eq!(r.to_table(), t);
        // Through TOML text, as `auvlab tune` writes and `auvlab track --params` reads.
        let text = toml::to_string(&t).unwrap();
        let parsed: toml::Table = toml::from_str(&text).unwrap();
        assert_eq!(ControllerParams::read(kind, Some(&parsed)).unwrap(), p);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn ans_round_trips(u in proptest::collection::vec(0.0..=1.0f64, 36)) {
            round_trip(ControllerKind::Ans, &u);
        }
        #[test]
        fn anfsga_round_trips(u in proptest::collection::vec(0.0..=1.0f64, 24)) {
            round_trip(ControllerKind::Anfsga, &u);
        }
        #[test]
        fn anfsmc_round_trips(u in proptest::collection::vec(0.0..=1.0f64, 30)) {
            round_trip(ControllerKind::Anfsmc, &u);
        }
        #[test]
        fn out_of_bounds_values_name_the_field_and_range(
            k in 0usize..3,
            i in 0usize..24,
            above in any::<bool>(),
        ) {
            let kind = [ControllerKind::Ans, ControllerKind::Anfsga, ControllerKind::Anfsmc][k];
            let space = kind.space().unwrap();
            let mut v = space.hand_set.clone();
            let b = space.bounds[i];
            v[i] = if above { b.upper * 1.5 + 1.0 } else { b.lower - 1.0 };
            let e = ControllerParams::from_vector(kind, &v).unwrap_err().to_string();
            let range = format!("[{}, {}]", b.lower, b.upper);
            prop_assert!(e.contains(&space.names[i]) && e.contains(&range), "{}", e);
        }
    }
}
