//! The checks behind auvlab's fuzz targets: every file parser of the command line — scenario
//! files (`auvlab simulate --scenario`), vehicle files (`--vehicle`, a scenario's `vehicle`)
//! and controller parameter and tune files (`track --params`, `compare --params`) — takes
//! arbitrary bytes without panicking, and whatever it accepts runs without writing a
//! non-finite number.

use auv_core::{ActuatorCommand, ControlInput, NoDisturbance, Tau};
use auv_dynamics::sim::{DEFAULT_PITCH_LIMIT, RunTiming, simulate_open_loop_streamed};
use auv_dynamics::{Remus, RemusParams, VehicleState};
use std::ops::ControlFlow;

// The CLI's scenario reader, compiled as it is (the CLI is a binary crate).
#[path = "../../crates/auvlab/src/scenario.rs"]
#[allow(dead_code, missing_docs)]
mod scenario;

/// Largest run the targets simulate (steps): longer valid runs are slow, not wrong.
const MAX_STEPS: usize = 5_000;

fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

/// A scenario file: parse, validate, resolve its disturbances and, for short runs, simulate
/// it; every row the run emits must be finite.
pub fn scenario(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let Ok(mut file) = scenario::ScenarioFile::parse(text, "fuzz") else {
        return;
    };
    // A path would read a file of this machine; vehicle files are the `vehicle` target's.
    file.vehicle = None;
    let Ok(s) = file.build(None) else { return };
    let Ok(spec) = s.disturbances.resolve() else {
        return;
    };
    let Ok((n, _)) = s.timing.steps() else { return };
    if n > MAX_STEPS {
        return;
    }
    let Ok(run) = spec.realise(s.model.params(), s.timing.duration) else {
        return;
    };
    let Ok(plant) = Remus::new(run.plant.clone()).and_then(|m| m.with_limits(*s.model.limits()))
    else {
        return;
    };
    let _ = simulate_open_loop_streamed(
        &plant,
        &run.disturbance,
        &s.initial,
        &s.input,
        &s.timing,
        DEFAULT_PITCH_LIMIT,
        |row| {
            assert!(row.state.is_finite(), "a non-finite row at t = {}", row.t);
            ControlFlow::Continue(())
        },
    );
}

/// A vehicle file: parse and validate it, build the model, and run it open loop for 2 s
/// with Prestero's propeller; every row must be finite.
pub fn vehicle(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let Ok(params) = RemusParams::from_toml_str(text) else {
        return;
    };
    let input = ControlInput::Actuators(ActuatorCommand {
        rudder: 0.1,
        stern_plane: -0.05,
        thrust: params.xprop,
        torque: params.kprop,
    });
    let Ok(model) = Remus::new(params) else {
        return;
    };
    let timing = RunTiming {
        duration: 2.0,
        step: 0.01,
        output_interval: 0.1,
    };
    let start = VehicleState::new([0.0; 6].into(), [1.5, 0.0, 0.0, 0.0, 0.0, 0.0].into());
    let _ = simulate_open_loop_streamed(
        &model,
        &NoDisturbance,
        &start,
        &input,
        &timing,
        DEFAULT_PITCH_LIMIT,
        |row| {
            assert!(row.state.is_finite(), "a non-finite row at t = {}", row.t);
            ControlFlow::Continue(())
        },
    );
}

/// A parameter or tune file: read as every controller's parameters; each controller that
/// accepts them is built, and the fast ones run a 1-s closed loop whose cost must be finite.
pub fn params(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let Ok(table) = toml::from_str::<toml::Table>(text) else {
        return;
    };
    let nominal = Remus::prestero();
    let tau_max = Tau::from_row_slice(&[300.0, 8000.0, 1000.0, 10.0, 200.0, 200.0]);
    let mut spec = experiments::CaseSpec::standard("paper", None);
    spec.duration = Some(1.0);
    let case = spec.build(0).expect("the standard case builds");
    for name in experiments::controllers::CONTROLLER_NAMES {
        let _ = experiments::controllers::resolved_params(name, Some(&table));
        if experiments::controllers::build(name, Some(&table), &nominal, 0.01, tau_max).is_err() {
            continue;
        }
        // The predictive controllers take a QP or a swarm per step: built, not run.
        if name.ends_with("mpc") {
            continue;
        }
        let mut c = case
            .controller(name, Some(&table))
            .expect("accepted once, accepted again");
        let r = case.run(c.as_mut(), &mut ()).expect("a valid case runs");
        assert!(r.cost().is_finite(), "{name}: cost {}", r.cost());
    }
}
