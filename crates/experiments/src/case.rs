//! A closed-loop *case*: the vehicle, the reference, the disturbance realisation and the loop
//! settings, prepared once and run many times.
//!
//! `auvlab track` and `auvlab tune` both evaluate a controller through
//! [`Case::evaluate_params`] (typed parameters: `track` reads them from its parameter file,
//! `tune` decodes them from the optimiser's vector), so the cost that `tune` writes into a
//! parameter file is, bit for bit, the cost that `track --params` reports for the same
//! trajectory, disturbances and seed.

use crate::closed_loop::{
    BoundedRun, ClosedLoopSettings, CostBound, Observer, RunResult, run_closed_loop,
    run_closed_loop_bounded,
};
use crate::controllers::{ControllerKind, ControllerParams};
use crate::{ExperimentError, Protocol, Trajectory};
use auv_core::{Controller, LaneController, NoDisturbance, Tau};
use auv_dynamics::Remus;
use auv_sim::{LaneCase, run_closed_loop_lanes};
use auvlab_simd::F64x4;
use baselines::anfsga::AnfsgaLanes;
use disturbances::{DisturbanceConfig, DisturbanceSet, Preset};
use smc_controller::AnsLanes;

/// Extra horizon (s) of the pre-sampled disturbance processes beyond the run's duration.
const DISTURBANCE_MARGIN_S: f64 = 1.0;

/// Everything a closed-loop run needs except the controller.
#[derive(Debug, Clone)]
pub struct Case {
    /// The nominal vehicle: what controllers know.
    pub nominal: Remus,
    /// The reference.
    pub reference: Trajectory,
    /// Loop settings (step, duration, initial state, sampling, control period, Mp mode).
    pub settings: ClosedLoopSettings,
    /// The protocol the case was prepared with ([`Case::with_protocol`],
    /// [`Case::standard_with`], [`Case::standard`]); `None` for [`Case::new`], which takes
    /// the reference and the settings as given. A record: the runs read the reference and
    /// the settings, into which the protocol was applied.
    pub protocol: Option<Protocol>,
    /// Per-axis force limits handed to the controller.
    pub tau_max: Tau,
    /// The disturbance preset; `None` means no disturbance at all and the nominal plant.
    pub preset: Option<Preset>,
    /// The seed of the disturbance realisation and of stochastic controllers.
    pub seed: u64,
    /// The plant (the nominal vehicle with the preset's parametric uncertainty).
    plant: Remus,
    /// The realised disturbance (`None` without a preset).
    disturbance: Option<DisturbanceSet>,
}

impl Case {
    /// Prepares a case from a reference and settings taken as given: validates the settings
    /// and realises the disturbance preset (when given) for `seed` over the run's duration.
    /// Without a preset no disturbance acts and the plant is the nominal vehicle.
    pub fn new(
        nominal: Remus,
        reference: Trajectory,
        settings: ClosedLoopSettings,
        tau_max: Tau,
        preset: Option<Preset>,
        seed: u64,
    ) -> Result<Self, ExperimentError> {
        Self::with_disturbances(
            nominal,
            reference,
            settings,
            tau_max,
            preset.map(|p| DisturbanceConfig::from_preset(p, seed)),
            seed,
        )
    }

    /// As [`Case::new`] with a whole disturbance configuration (a preset and overrides of
    /// any of its values) instead of a preset; its seed is replaced by `seed`.
    pub fn with_disturbances(
        nominal: Remus,
        reference: Trajectory,
        settings: ClosedLoopSettings,
        tau_max: Tau,
        config: Option<DisturbanceConfig>,
        seed: u64,
    ) -> Result<Self, ExperimentError> {
        settings.steps()?;
        let preset = config.as_ref().map(|c| c.preset);
        let (plant, disturbance) = match config {
            None => (nominal.clone(), None),
            Some(mut c) => {
                c.seed = seed;
                let run = c
                    .resolve()
                    .and_then(|s| {
                        s.realise(nominal.params(), settings.duration + DISTURBANCE_MARGIN_S)
                    })
                    .map_err(ExperimentError::Disturbances)?;
                (Remus::new(run.plant)?, Some(run.disturbance))
            }
        };
        Ok(Self {
            nominal,
            reference,
            settings,
            protocol: None,
            tau_max,
            preset,
            seed,
            plant,
            disturbance,
        })
    }

    /// As [`Case::new`] under `protocol` ([`Protocol::apply`]): the reference takes the
    /// protocol's prefilter, the settings its start (initial state), Mp mode and control
    /// period; step, duration, sampling and settling time are kept from `settings`. Errors
    /// name the offending field (`prefilter`, `control_period`, …).
    #[allow(clippy::too_many_arguments)]
    pub fn with_protocol(
        nominal: Remus,
        reference: Trajectory,
        mut settings: ClosedLoopSettings,
        tau_max: Tau,
        preset: Option<Preset>,
        seed: u64,
        protocol: &Protocol,
    ) -> Result<Self, ExperimentError> {
        let reference = protocol.apply(reference, &mut settings)?;
        let mut case = Self::new(nominal, reference, settings, tau_max, preset, seed)?;
        case.protocol = Some(*protocol);
        Ok(case)
    }

    /// The default case of a trajectory: the embedded vehicle, the trajectory's default
    /// settings, the default force limits and the default [`Protocol`].
    pub fn standard(
        trajectory: &str,
        preset: Option<Preset>,
        seed: u64,
    ) -> Result<Self, ExperimentError> {
        Self::standard_with(trajectory, preset, seed, &Protocol::default())
    }

    /// As [`Case::standard`] under `protocol`.
    pub fn standard_with(
        trajectory: &str,
        preset: Option<Preset>,
        seed: u64,
        protocol: &Protocol,
    ) -> Result<Self, ExperimentError> {
        let reference = Trajectory::by_name(trajectory)?;
        let settings = ClosedLoopSettings::for_trajectory(&reference);
        Self::with_protocol(
            Remus::prestero(),
            reference,
            settings,
            crate::DEFAULT_TAU_MAX,
            preset,
            seed,
            protocol,
        )
    }

    /// The plant the loop integrates.
    pub fn plant(&self) -> &Remus {
        &self.plant
    }

    /// The preset's name (`none` without one).
    pub fn preset_name(&self) -> &'static str {
        self.preset.unwrap_or(Preset::None).name()
    }

    /// Builds controller `name` with parameter table `params` (None: its defaults; metadata
    /// keys of a parameter file stripped, [`ControllerParams::read`]) for this case.
    pub fn controller(
        &self,
        name: &str,
        params: Option<&toml::Table>,
    ) -> Result<Box<dyn Controller>, ExperimentError> {
        self.controller_with(&ControllerParams::read(
            ControllerKind::parse(name)?,
            params,
        )?)
    }

    /// Builds the controller of typed `params` for this case (nominal model, control period
    /// as its sample time, force limits, seed).
    pub fn controller_with(
        &self,
        params: &ControllerParams,
    ) -> Result<Box<dyn Controller>, ExperimentError> {
        params.build(
            &self.nominal,
            self.settings.control_period(),
            self.tau_max,
            self.seed,
        )
    }

    /// Runs `controller` through the case, handing every sample to `observer`.
    pub fn run<O: Observer>(
        &self,
        controller: &mut dyn Controller,
        observer: &mut O,
    ) -> Result<RunResult, ExperimentError> {
        match &self.disturbance {
            None => run_closed_loop(
                &self.plant,
                &NoDisturbance,
                controller,
                &self.reference,
                &self.settings,
                observer,
            ),
            Some(d) => run_closed_loop(
                &self.plant,
                d,
                controller,
                &self.reference,
                &self.settings,
                observer,
            ),
        }
        .map_err(Into::into)
    }

    /// As [`Case::run`] without an observer, stopping as soon as the objective's lower bound
    /// reaches `bound` ([`crate::closed_loop::run_closed_loop_bounded`]).
    pub fn run_bounded(
        &self,
        controller: &mut dyn Controller,
        bound: &CostBound,
    ) -> Result<BoundedRun, ExperimentError> {
        match &self.disturbance {
            None => run_closed_loop_bounded(
                &self.plant,
                &NoDisturbance,
                controller,
                &self.reference,
                &self.settings,
                bound,
            ),
            Some(d) => run_closed_loop_bounded(
                &self.plant,
                d,
                controller,
                &self.reference,
                &self.settings,
                bound,
            ),
        }
        .map_err(Into::into)
    }

    /// Runs the four ANS controllers of `lanes` through the case at once, lane `i` stopping
    /// at `bounds[i]` (`None`: no bound): `auv_sim::run_closed_loop_lanes`, each lane's result
    /// bit for bit [`Case::run_bounded`]'s (or [`Case::run`]'s without a bound) for that
    /// lane's controller. The batch runs in an AVX2 build on CPUs that have it
    /// (`auvlab_simd::avx2_dispatch!`); the results do not depend on it.
    pub fn run_ans_lanes(
        &self,
        lanes: &mut AnsLanes<F64x4>,
        bounds: &[Option<CostBound>],
    ) -> Result<Vec<BoundedRun>, ExperimentError> {
        run_ans_lanes(self, lanes, bounds).map_err(Into::into)
    }

    /// [`Case::run_ans_lanes`] for four ANFSGA controllers: each lane's result bit for bit
    /// [`Case::run_bounded`]'s (or [`Case::run`]'s without a bound) for that lane's
    /// controller, in an AVX2 build on CPUs that have it.
    pub fn run_anfsga_lanes(
        &self,
        lanes: &mut AnfsgaLanes<F64x4>,
        bounds: &[Option<CostBound>],
    ) -> Result<Vec<BoundedRun>, ExperimentError> {
        run_anfsga_lanes(self, lanes, bounds).map_err(Into::into)
    }

    /// Builds controller `name` with `params` and runs it through the case (no observer).
    pub fn evaluate(
        &self,
        name: &str,
        params: Option<&toml::Table>,
    ) -> Result<RunResult, ExperimentError> {
        self.evaluate_params(&ControllerParams::read(
            ControllerKind::parse(name)?,
            params,
        )?)
    }

    /// Builds the controller of typed `params` and runs it through the case (no observer):
    /// the one evaluation path of `auvlab track` and `auvlab tune`.
    pub fn evaluate_params(&self, params: &ControllerParams) -> Result<RunResult, ExperimentError> {
        let mut c = self.controller_with(params)?;
        self.run(c.as_mut(), &mut ())
    }
}

auvlab_simd::avx2_dispatch! {
    /// [`Case::run_ans_lanes`], in the AVX2 build where the CPU has AVX2.
    fn run_ans_lanes(
        case: &Case,
        lanes: &mut AnsLanes<F64x4>,
        bounds: &[Option<CostBound>],
    ) -> Result<Vec<BoundedRun>, auv_sim::SimError> => run_ans_lanes_avx2, run_lanes_portable;
}

auvlab_simd::avx2_dispatch! {
    /// [`Case::run_anfsga_lanes`], in the AVX2 build where the CPU has AVX2.
    fn run_anfsga_lanes(
        case: &Case,
        lanes: &mut AnfsgaLanes<F64x4>,
        bounds: &[Option<CostBound>],
    ) -> Result<Vec<BoundedRun>, auv_sim::SimError> => run_anfsga_lanes_avx2, run_lanes_portable;
}

/// The portable body of [`run_ans_lanes`] and [`run_anfsga_lanes`]: everything it calls
/// inlines into it, so the AVX2 build compiles the whole batched step with AVX2.
#[inline(always)]
fn run_lanes_portable<C: LaneController<F64x4>>(
    case: &Case,
    lanes: &mut C,
    bounds: &[Option<CostBound>],
) -> Result<Vec<BoundedRun>, auv_sim::SimError> {
    match &case.disturbance {
        None => run_closed_loop_lanes(
            &LaneCase {
                plant: &case.plant,
                disturbance: &NoDisturbance,
                reference: &case.reference,
                settings: &case.settings,
            },
            lanes,
            bounds,
        ),
        Some(d) => run_closed_loop_lanes(
            &LaneCase {
                plant: &case.plant,
                disturbance: d,
                reference: &case.reference,
                settings: &case.settings,
            },
            lanes,
            bounds,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_case_is_a_pure_function_of_its_inputs() {
        let a = Case::standard("paper", Some(Preset::Paper), 3).unwrap();
        let b = Case::standard("paper", Some(Preset::Paper), 3).unwrap();
        let ra = a.evaluate("ans", None).unwrap();
        let rb = b.evaluate("ans", None).unwrap();
        assert_eq!(ra.cost().to_bits(), rb.cost().to_bits());
        let other = Case::standard("paper", Some(Preset::Paper), 4).unwrap();
        assert_ne!(other.evaluate("ans", None).unwrap().cost(), ra.cost());
        let e = Case::standard("circle", None, 0).unwrap_err().to_string();
        assert!(e.contains("circle") && e.contains("paper"), "{e}");
    }
}
