//! Scenario files of `auvlab simulate`.
//!
//! ```toml
//! duration = 20.0            # s, >= step
//! step = 0.01                # s, > 0 (RK4, input held over the step)
//! output_interval = 0.1      # s, a whole multiple of step
//! eta = [0, 0, 0, 0, 0, 0]   # x, y, z (m, NED), phi, theta, psi (rad)
//! nu = [1.5, 0, 0, 0, 0, 0]  # u, v, w (m/s), p, q, r (rad/s)
//! vehicle = "my-vehicle.toml"  # optional; default: Prestero's REMUS 100 (embedded)
//!
//! [input]                    # optional; default: fins at zero, Prestero's propeller
//! rudder = 0.1745            # rad (default 0), saturated at +-delta_max
//! stern_plane = -0.0873      # rad (default 0)
//! thrust = 3.86              # N, optional override of the vehicle's xprop
//! torque = -0.543            # N m, optional override of the vehicle's kprop
//! # or, instead of fins and propeller, a generalised body force:
//! # tau = [X, Y, Z, K, M, N]
//! # tau_max = [..6]          # optional per-axis saturation of tau (default: none)
//!
//! [disturbances]             # optional; default: none act
//! preset = "paper"           # none | calm | paper | rough
//! seed = 7                   # the run seed (default 0)
//! [disturbances.waves]       # optional overrides of the preset (docs/disturbances.md)
//! hs = 0.8
//! ```

use auv_core::Tau;
use auv_dynamics::sim::RunTiming;
use auv_dynamics::{ActuatorCommand, ControlInput, InputLimits, Remus, RemusParams, VehicleState};
use disturbances::DisturbanceConfig;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The embedded default scenario.
pub const DEFAULT_SCENARIO: &str = include_str!("../scenarios/default.toml");

/// A scenario file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Simulated time (s).
    pub duration: f64,
    /// Integration step (s).
    pub step: f64,
    /// Output interval (s).
    pub output_interval: f64,
    /// Initial pose [x, y, z, φ, θ, ψ].
    pub eta: [f64; 6],
    /// Initial body velocity [u, v, w, p, q, r].
    pub nu: [f64; 6],
    /// Optional vehicle file (relative paths are relative to the scenario file).
    #[serde(default)]
    pub vehicle: Option<PathBuf>,
    /// Constant input.
    #[serde(default)]
    pub input: Option<InputSection>,
    /// Disturbances (`[disturbances]`; default: none).
    #[serde(default)]
    pub disturbances: Option<DisturbanceConfig>,
}

/// The `[input]` table.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputSection {
    /// Rudder δr (rad).
    pub rudder: Option<f64>,
    /// Stern plane δs (rad).
    pub stern_plane: Option<f64>,
    /// Propeller thrust override (N).
    #[serde(alias = "propeller_force", alias = "xprop")]
    pub thrust: Option<f64>,
    /// Propeller torque override (N·m).
    #[serde(alias = "propeller_torque", alias = "kprop")]
    pub torque: Option<f64>,
    /// Generalised body force instead of fins and propeller.
    pub tau: Option<[f64; 6]>,
    /// Per-axis saturation of `tau`.
    pub tau_max: Option<[f64; 6]>,
}

/// A validated scenario, ready to run.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Timing.
    pub timing: RunTiming,
    /// Initial state.
    pub initial: VehicleState,
    /// The model (vehicle and limits).
    pub model: Remus,
    /// The constant input.
    pub input: ControlInput,
    /// The disturbance configuration (preset `none` when the file has none).
    pub disturbances: DisturbanceConfig,
}

fn finite(field: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("scenario: {field} = {v} must be finite"))
    }
}

impl ScenarioFile {
    /// Parses a scenario's text; `origin` names it in error messages.
    pub fn parse(text: &str, origin: &str) -> Result<Self, String> {
        toml::from_str(text).map_err(|e| format!("scenario {origin}: {e}"))
    }

    /// Reads a scenario file.
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("--scenario: cannot read {}: {e}", path.display()))?;
        Self::parse(&text, &path.display().to_string())
    }

    /// Validates every value and builds the model; `base` resolves a relative vehicle path.
    pub fn build(&self, base: Option<&Path>) -> Result<Scenario, String> {
        let timing = RunTiming {
            duration: self.duration,
            step: self.step,
            output_interval: self.output_interval,
        };
        timing.steps().map_err(|e| format!("scenario: {e}"))?;
        let names = [
            "eta[0] (x)",
            "eta[1] (y)",
            "eta[2] (z)",
            "eta[3] (phi)",
            "eta[4] (theta)",
            "eta[5] (psi)",
        ];
        for (i, v) in self.eta.iter().enumerate() {
            finite(names[i], *v)?;
        }
        let nu_names = [
            "nu[0] (u)",
            "nu[1] (v)",
            "nu[2] (w)",
            "nu[3] (p)",
            "nu[4] (q)",
            "nu[5] (r)",
        ];
        for (i, v) in self.nu.iter().enumerate() {
            finite(nu_names[i], *v)?;
        }
        if self.eta[4].abs() >= auv_dynamics::sim::DEFAULT_PITCH_LIMIT {
            return Err(format!(
                "scenario: eta[4] (theta) = {} rad must satisfy |theta| < {:.6} rad (89.9 deg): Euler angles are singular at +-90 deg",
                self.eta[4],
                auv_dynamics::sim::DEFAULT_PITCH_LIMIT
            ));
        }
        let params = match &self.vehicle {
            None => RemusParams::prestero(),
            Some(p) => {
                let path = match base {
                    Some(b) if p.is_relative() => b.join(p),
                    _ => p.clone(),
                };
                RemusParams::from_file(&path).map_err(|e| e.to_string())?
            }
        };
        let mut model = Remus::new(params).map_err(|e| format!("vehicle: {e}"))?;
        let inp = self.input.clone().unwrap_or_default();
        let input = match inp.tau {
            Some(tau) => {
                for (field, v) in [
                    ("input.rudder", inp.rudder),
                    ("input.stern_plane", inp.stern_plane),
                    ("input.thrust", inp.thrust),
                    ("input.torque", inp.torque),
                ] {
                    if v.is_some() {
                        return Err(format!(
                            "scenario: {field} cannot be combined with input.tau (a generalised force replaces fins and propeller)"
                        ));
                    }
                }
                for (i, v) in tau.iter().enumerate() {
                    finite(&format!("input.tau[{i}]"), *v)?;
                }
                if let Some(max) = inp.tau_max {
                    let limits = InputLimits {
                        delta_max: model.limits().delta_max,
                        tau_max: Tau::from_row_slice(&max),
                    };
                    model = model
                        .with_limits(limits)
                        .map_err(|e| format!("scenario: input.{e}"))?;
                }
                ControlInput::Generalized(Tau::from_row_slice(&tau))
            }
            None => {
                if inp.tau_max.is_some() {
                    return Err("scenario: input.tau_max needs input.tau".into());
                }
                let p = model.params();
                let cmd = ActuatorCommand {
                    rudder: finite("input.rudder", inp.rudder.unwrap_or(0.0))?,
                    stern_plane: finite("input.stern_plane", inp.stern_plane.unwrap_or(0.0))?,
                    thrust: finite("input.thrust", inp.thrust.unwrap_or(p.xprop))?,
                    torque: finite("input.torque", inp.torque.unwrap_or(p.kprop))?,
                };
                ControlInput::Actuators(cmd)
            }
        };
        Ok(Scenario {
            timing,
            initial: VehicleState::new(self.eta.into(), self.nu.into()),
            model,
            input,
            disturbances: self.disturbances.clone().unwrap_or_default(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ISSUE_EXAMPLE: &str = r#"
duration = 20.0
step = 0.01
output_interval = 0.1
eta = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
nu = [1.5, 0.0, 0.0, 0.0, 0.0, 0.0]

[input]
rudder = 0.1745
stern_plane = -0.0873
"#;

    #[test]
    fn issue_example_is_accepted() {
        let s = ScenarioFile::parse(ISSUE_EXAMPLE, "example")
            .unwrap()
            .build(None)
            .unwrap();
        assert_eq!(s.timing.steps().unwrap(), (2000, 10));
        match s.input {
            ControlInput::Actuators(a) => {
                assert_eq!(
                    (a.rudder, a.stern_plane, a.thrust, a.torque),
                    (0.1745, -0.0873, 3.86, -0.543)
                )
            }
            _ => panic!("expected actuators"),
        }
    }

    #[test]
    fn disturbance_section_is_read_and_checked() {
        let text = format!(
            "{ISSUE_EXAMPLE}\n[disturbances]\npreset = \"paper\"\nseed = 3\n[disturbances.waves]\nhs = 0.8\n"
        );
        let s = ScenarioFile::parse(&text, "t")
            .unwrap()
            .build(None)
            .unwrap();
        assert_eq!(s.disturbances.seed, 3);
        assert!(s.disturbances.resolve().is_ok());
        let bad = text.replace("hs = 0.8", "hs = -0.8");
        let s = ScenarioFile::parse(&bad, "t").unwrap().build(None).unwrap();
        let err = s.disturbances.resolve().unwrap_err().to_string();
        assert!(err.contains("hs"), "{err}");
        let unknown = text.replace("hs = 0.8", "height = 0.8");
        let err = ScenarioFile::parse(&unknown, "t").unwrap_err();
        assert!(err.contains("height"), "{err}");
    }

    #[test]
    fn default_scenario_is_valid() {
        ScenarioFile::parse(DEFAULT_SCENARIO, "default")
            .unwrap()
            .build(None)
            .unwrap();
    }

    #[test]
    fn errors_name_the_field() {
        let cases = [
            (ISSUE_EXAMPLE.replace("step = 0.01", "step = -0.01"), "step"),
            (
                ISSUE_EXAMPLE.replace("duration = 20.0", "duration = 0.001"),
                "duration",
            ),
            (
                ISSUE_EXAMPLE.replace("output_interval = 0.1", "output_interval = 0.015"),
                "output_interval",
            ),
            (
                ISSUE_EXAMPLE.replace("rudder = 0.1745", "rudder = 0.1745\nrudr = 1"),
                "rudr",
            ),
            (ISSUE_EXAMPLE.replace("duration = 20.0\n", ""), "duration"),
            (
                ISSUE_EXAMPLE.replace(
                    "eta = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
                    "eta = [0.0, 0.0, 0.0, 0.0, 1.5708, 0.0]",
                ),
                "theta",
            ),
            (
                ISSUE_EXAMPLE.replace("rudder = 0.1745", "rudder = 0.1\ntau = [1,0,0,0,0,0]"),
                "input.rudder",
            ),
            (
                ISSUE_EXAMPLE.replace(
                    "nu = [1.5, 0.0, 0.0, 0.0, 0.0, 0.0]",
                    "nu = [1.5, 0.0, 0.0, 0.0, 0.0, nan]",
                ),
                "nu[5]",
            ),
        ];
        for (text, field) in cases {
            let err = ScenarioFile::parse(&text, "t").and_then(|f| f.build(None).map(|_| ()));
            let msg = err.expect_err(field);
            assert!(msg.contains(field), "{field}: {msg}");
        }
    }
}
