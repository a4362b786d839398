//! Open-loop replay of a recorded control sequence.
//!
//! [`ForceRecord`] is an [`Observer`] that keeps the generalised force applied at every
//! sample of a run (and whether the controller saturated it); [`Replay`] is a
//! [`Controller`] that plays such a record back, ignoring the measurement. Replaying the
//! record of a run through [`run_closed_loop`](crate::run_closed_loop) on the same plant,
//! disturbance and settings gives that run again, bit for bit (the plant sees the same force
//! sequence). Two uses:
//!
//! * timing the loop without the controller: the replayed run costs what the plant, the
//!   disturbance set and the loop (measurement, reference, metrics) cost alone, the floor
//!   under any controller's closed-loop time (`docs/experiments.md`, Speed);
//! * open-loop studies: the same force sequence on a perturbed plant or under another
//!   disturbance realisation shows what feedback contributes.

use crate::closed_loop::{Observer, TraceRow};
use crate::error::ExperimentError;
use auv_core::{ControlInput, ControlOutput, Controller, Measurement, Reference, Tau};

/// Keeps τ_k and the saturation flag of every sample (row k holds the force held over
/// [t_k, t_k+1]; the last row repeats the last force).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ForceRecord {
    /// τ_k per sample.
    pub tau: Vec<Tau>,
    /// Whether the controller saturated τ_k.
    pub saturated: Vec<bool>,
}

impl Observer for ForceRecord {
    fn observe(&mut self, row: &TraceRow) {
        self.tau.push(row.tau);
        self.saturated.push(row.saturated);
    }
}

/// Plays a [`ForceRecord`] back: at t = k·h it returns the generalised force τ_k of the record
/// (the last one beyond its end).
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    record: ForceRecord,
    step: f64,
}

impl Replay {
    /// A replay of `record`, sampled every `step` seconds (the step of the recorded run).
    ///
    /// # Errors
    /// [`ExperimentError::Invalid`] naming `step` (finite, > 0) or `record` (non-empty, as
    /// many flags as forces, every force finite).
    pub fn new(record: ForceRecord, step: f64) -> Result<Self, ExperimentError> {
        if !(step.is_finite() && step > 0.0) {
            return Err(ExperimentError::invalid(
                "step",
                step,
                "must be finite and > 0 (s)",
            ));
        }
        if record.tau.is_empty() || record.tau.len() != record.saturated.len() {
            return Err(ExperimentError::invalid(
                "record",
                record.tau.len() as f64,
                format!(
                    "must hold at least one force and one flag per force ({} flags)",
                    record.saturated.len()
                ),
            ));
        }
        if let Some(k) = record
            .tau
            .iter()
            .position(|t| !t.iter().all(|v| v.is_finite()))
        {
            return Err(ExperimentError::invalid(
                "record.tau",
                k as f64,
                "every recorded force must be finite (index of the first that is not)",
            ));
        }
        Ok(Self { record, step })
    }

    /// The record played back.
    pub fn record(&self) -> &ForceRecord {
        &self.record
    }
}

impl Controller for Replay {
    fn name(&self) -> &str {
        "replay"
    }

    fn period(&self) -> f64 {
        self.step
    }

    fn reset(&mut self) {}

    #[inline]
    fn control(
        &mut self,
        t: f64,
        _measured: &Measurement,
        _reference: &dyn Reference,
    ) -> ControlOutput {
        let last = self.record.tau.len() - 1;
        let k = if t > 0.0 {
            ((t / self.step).round() as usize).min(last)
        } else {
            0
        };
        ControlOutput {
            input: ControlInput::Generalized(self.record.tau[k]),
            saturated: self.record.saturated[k],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ClosedLoopSettings, DEFAULT_TAU_MAX, Trajectory, run_closed_loop};
    use auv_dynamics::Remus;
    use disturbances::{DisturbanceConfig, Preset};

    /// Replaying an ANS run under the `paper` preset gives the same run, bit for bit.
    #[test]
    fn replay_reproduces_the_recorded_run() {
        let nominal = Remus::prestero();
        let traj = Trajectory::by_name("paper").unwrap();
        let settings = ClosedLoopSettings::for_trajectory(&traj);
        let run = DisturbanceConfig::from_preset(Preset::Paper, 3)
            .resolve()
            .unwrap()
            .realise(nominal.params(), settings.duration + 1.0)
            .unwrap();
        let plant = Remus::new(run.plant.clone()).unwrap();
        let mut ans =
            crate::controllers::build("ans", None, &nominal, settings.step, DEFAULT_TAU_MAX)
                .unwrap();
        let mut record = ForceRecord::default();
        let r0 = run_closed_loop(
            &plant,
            &run.disturbance,
            ans.as_mut(),
            &traj,
            &settings,
            &mut record,
        )
        .unwrap();
        assert_eq!(record.tau.len(), r0.steps + 1);
        let mut replay = Replay::new(record, settings.step).unwrap();
        let r1 = run_closed_loop(
            &plant,
            &run.disturbance,
            &mut replay,
            &traj,
            &settings,
            &mut (),
        )
        .unwrap();
        assert!(!r0.diverged);
        assert_eq!(r0.metrics, r1.metrics);
        // Open loop on another realisation: the same forces no longer give the same cost.
        let other = DisturbanceConfig::from_preset(Preset::Paper, 4)
            .resolve()
            .unwrap()
            .realise(nominal.params(), settings.duration + 1.0)
            .unwrap();
        let plant2 = Remus::new(other.plant.clone()).unwrap();
        let r2 = run_closed_loop(
            &plant2,
            &other.disturbance,
            &mut replay,
            &traj,
            &settings,
            &mut (),
        )
        .unwrap();
        assert_ne!(r2.metrics.cost, r0.metrics.cost);
    }

    #[test]
    fn bad_records_are_rejected() {
        let ok = ForceRecord {
            tau: vec![Tau::zeros()],
            saturated: vec![false],
        };
        assert!(
            Replay::new(ok.clone(), 0.0)
                .unwrap_err()
                .to_string()
                .contains("step")
        );
        assert!(Replay::new(ForceRecord::default(), 0.01).is_err());
        let mut nan = ok.clone();
        nan.tau[0][2] = f64::NAN;
        assert!(
            Replay::new(nan, 0.01)
                .unwrap_err()
                .to_string()
                .contains("record.tau")
        );
        let mut r = Replay::new(ok, 0.01).unwrap();
        let m = Measurement {
            eta: auv_core::Eta::zeros(),
            nu: auv_core::Nu::zeros(),
        };
        let traj = Trajectory::by_name("paper").unwrap();
        // Beyond the record the last force is held.
        assert_eq!(
            r.control(5.0, &m, &traj).input,
            ControlInput::Generalized(Tau::zeros())
        );
    }
}
