//! The protocol options: the defaults are bit-identical to the code before they existed, and
//! each option changes what it should and nothing else.

use auv_core::{ControlOutput, Controller, Eta, Measurement, Reference};
use disturbances::Preset;
use experiments::closed_loop::control_ratio;
use experiments::{
    Case, MpMode, Protocol, RunResult, StartMode, TraceRecorder, TuneSettings, tune,
};
use metaheuristics::Evaluation;
use metaheuristics::study::Algorithm;
use std::f64::consts::{FRAC_PI_3, FRAC_PI_4, PI};

fn protocol(f: impl FnOnce(&mut Protocol)) -> Protocol {
    let mut p = Protocol::default();
    f(&mut p);
    p
}

fn run(controller: &str, p: &Protocol) -> RunResult {
    Case::standard_with("paper", Some(Preset::Paper), 1, p)
        .unwrap()
        .evaluate(controller, None)
        .unwrap()
}

/// Bits of (cost, ise, iae), `paper` case, `paper` preset, seed 1, embedded defaults. ANS's
/// are recorded from the code before the protocol existed (commit fb7a735). ANFSGA's and
/// ANFSMC's are recorded after every controller was put on the fast sin/cos of
/// `Attitude::new_fast`, which moved them at round-off (ANFSMC by 1 ulp in cost) and
/// regenerated ANFSGA's GA-tuned defaults (`docs/baselines.md`; before: ANFSGA
/// 0x4026cba3e2e9b48d 0x40206c2949d2fb4b 0x40094c9582bf596f, ANFSMC 0x402fbcaa296d4e20
/// 0x4023565341f60ac1 0x401890f8eb67d86f).
const BEFORE: [(&str, u64, u64, u64); 3] = [
    (
        "ans",
        0x4026dfbd8c82c1cb,
        0x4020919bb45b9776,
        0x4009305b57d05aa6,
    ),
    (
        "anfsga",
        0x402a3426ae915020,
        0x40209402236eb894,
        0x4012b2a3cb22d9c4,
    ),
    (
        "anfsmc",
        0x402fbcaa296d4e21,
        0x4023565341f60ac1,
        0x401890f8eb67d872,
    ),
];

#[test]
fn defaults_are_bit_identical_to_before() {
    // The same run through Case::standard, the default protocol, and the protocol's default
    // values given explicitly (control period = the step).
    let explicit = protocol(|p| {
        p.prefilter = 0.5;
        p.start = StartMode::Origin;
        p.mp = MpMode::Offset;
        p.control_period = Some(0.01);
    });
    for (name, cost, ise, iae) in BEFORE {
        let standard = Case::standard("paper", Some(Preset::Paper), 1)
            .unwrap()
            .evaluate(name, None)
            .unwrap();
        for r in [
            &standard,
            &run(name, &Protocol::default()),
            &run(name, &explicit),
        ] {
            let m = &r.metrics;
            assert_eq!(m.cost.to_bits(), cost, "{name}: {}", m.cost);
            assert_eq!(m.ise.to_bits(), ise, "{name}");
            assert_eq!(m.iae.to_bits(), iae, "{name}");
            assert_eq!(m.mp_dof, m.mp_offset_dof);
            assert_eq!(m.mp_mode, MpMode::Offset);
        }
    }
    // The spiral starts on its path: its default start is kept by the default protocol.
    let s = Case::standard("spiral", None, 0).unwrap();
    assert_eq!(s.settings.initial.eta, s.reference.at(0.0).eta);
    assert_eq!(s.protocol, Some(Protocol::default()));
}

#[test]
fn a_short_tuning_run_is_bit_identical_to_before() {
    let mut c = Case::standard("paper", Some(Preset::Paper), 2).unwrap();
    c.settings.duration = 4.0;
    let case = Case::new(
        c.nominal.clone(),
        c.reference,
        c.settings,
        c.tau_max,
        c.preset,
        c.seed,
    )
    .unwrap();
    let s = TuneSettings {
        controller: "ans".into(),
        algorithm: Algorithm::Ga,
        algorithm_params: None,
        population: 6,
        iterations: 3,
        seed: 11,
        evaluation: Evaluation::Sequential,
        warm_start: false,
        checkpoint_every: 0,
    };
    let r = tune(std::slice::from_ref(&case), &s, &mut |_| {}, None, None).unwrap();
    let bits: Vec<u64> = r.optimiser.history.iter().map(|v| v.to_bits()).collect();
    // Recorded from the code before the protocol existed (commit fb7a735).
    assert_eq!(
        bits,
        [
            0x40374d1d3fc21a75,
            0x4036a73a686a08a8,
            0x4036a73a686a08a8,
            0x4036a58b02437688
        ]
    );
    assert_eq!(r.cost.to_bits(), 0x4036a58b02437688);
}

#[test]
fn literal_steps_start_at_the_papers_values() {
    let case = Case::standard_with("paper", None, 0, &protocol(|p| p.prefilter = 0.0)).unwrap();
    let p = case.reference.at(0.0);
    assert_eq!(
        p.eta,
        Eta::new(4.0, 0.0, 1.0, FRAC_PI_3, FRAC_PI_4, PI / 3.5)
    );
    // Only the reference changed: start, Mp and period are the defaults'.
    let d = Case::standard("paper", None, 0).unwrap();
    assert_eq!(case.settings, d.settings);
    assert_ne!(case.reference, d.reference);
    assert_eq!(case.reference.prefilter().tau(), 0.0);
    let a = case.evaluate("ans", None).unwrap();
    let b = d.evaluate("ans", None).unwrap();
    assert_ne!(a.cost(), b.cost());
}

#[test]
fn on_reference_start_has_zero_initial_error() {
    for (traj, prefilter) in [
        ("paper", 0.5),
        ("paper", 0.0),
        ("straight", 0.5),
        ("spiral", 0.5),
    ] {
        let p = protocol(|p| {
            p.start = StartMode::OnReference;
            p.prefilter = prefilter;
        });
        let case = Case::standard_with(traj, None, 0, &p).unwrap();
        let d = Case::standard_with(traj, None, 0, &protocol(|p| p.prefilter = prefilter)).unwrap();
        // Only the initial state changed.
        assert_eq!(case.reference, d.reference);
        assert_eq!(case.settings.with_initial(d.settings.initial), d.settings);
        let r0 = case.reference.at(0.0);
        let x0 = case.settings.initial;
        assert_eq!(x0.eta, r0.eta, "{traj}");
        // η̇(0) = J(η(0)) ν(0) = η̇_d(0).
        let eta_dot = auv_dynamics::kinematics::j_matrix(&x0.eta) * x0.nu;
        assert!((eta_dot - r0.eta_dot).norm() < 1e-12, "{traj}: {eta_dot}");
        let mut trace = TraceRecorder::default();
        let mut c = case.controller("ans", None).unwrap();
        let r = case.run(c.as_mut(), &mut trace).unwrap();
        let row = &trace.rows[0];
        assert_eq!(row.reference.eta - row.state.eta, Eta::zeros(), "{traj}");
        assert_eq!(r.metrics.mp_offset_dof, [0.0; 6], "{traj}");
    }
    // Case 1 from the default start begins 4 m behind in x.
    let d = Case::standard("paper", None, 0).unwrap();
    assert_eq!(d.reference.at(0.0).eta[0] - d.settings.initial.eta[0], 4.0);
}

#[test]
fn the_mp_mode_changes_only_the_mp_term() {
    let base = run("ans", &Protocol::default());
    for mode in [MpMode::Literal, MpMode::Textbook] {
        let r = run("ans", &protocol(|p| p.mp = mode));
        let (m, b) = (&r.metrics, &base.metrics);
        assert_eq!(m.mp_mode, mode);
        // The run is the same: errors, integrals, forces and every Mp diagnostic.
        assert_eq!(m.ise_dof, b.ise_dof);
        assert_eq!(m.iae_dof, b.iae_dof);
        assert_eq!(m.effort_dof, b.effort_dof);
        assert_eq!(m.mp_offset_dof, b.mp_offset_dof);
        assert_eq!(m.mp_literal_dof, b.mp_literal_dof);
        assert_eq!(m.mp_textbook_dof, b.mp_textbook_dof);
        assert_eq!(m.cost_steady, b.cost_steady);
        // The cost takes the chosen Mp.
        let chosen = match mode {
            MpMode::Literal => b.mp_literal_dof,
            _ => b.mp_textbook_dof,
        };
        assert_eq!(m.mp_dof, chosen);
        let j: f64 = (0..6)
            .map(|k| m.ise_dof[k] + m.iae_dof[k] + chosen[k] / 4.0)
            .sum();
        assert_eq!(m.cost.to_bits(), j.to_bits());
        assert_ne!(m.cost, b.cost);
    }
    // Textbook: x and y have no step.
    assert_eq!(base.metrics.mp_textbook_dof[0], 0.0);
    assert_eq!(base.metrics.mp_textbook_dof[1], 0.0);
}

#[test]
fn the_split_of_the_cost_sums_to_it() {
    for p in [
        Protocol::default(),
        protocol(|p| p.mp = MpMode::Literal),
        protocol(|p| p.start = StartMode::OnReference),
        protocol(|p| p.prefilter = 0.0),
    ] {
        for name in ["ans", "anfsmc"] {
            let r = run(name, &p);
            let m = &r.metrics;
            assert!(!r.diverged);
            let sum = m.cost_transient + m.cost_steady;
            assert!(
                (sum - m.cost).abs() <= 1e-12 * m.cost,
                "{sum} vs {}",
                m.cost
            );
            assert!(m.cost_transient > 0.0 && m.cost_steady > 0.0);
        }
    }
}

/// Counts its calls and returns a force that differs at every call.
struct Counting {
    inner: Box<dyn Controller>,
    calls: Vec<f64>,
}

impl Controller for Counting {
    fn name(&self) -> &str {
        "counting"
    }
    fn period(&self) -> f64 {
        self.inner.period()
    }
    fn reset(&mut self) {
        self.inner.reset();
        self.calls.clear();
    }
    fn control(&mut self, t: f64, m: &Measurement, r: &dyn Reference) -> ControlOutput {
        self.calls.push(t);
        self.inner.control(t, m, r)
    }
}

#[test]
fn a_held_controller_changes_its_output_only_every_fifth_step() {
    let p = protocol(|p| p.control_period = Some(0.05));
    let mut c = Case::standard_with("paper", Some(Preset::Paper), 1, &p).unwrap();
    c.settings.duration = 2.0;
    assert_eq!(
        control_ratio(c.settings.control_period, c.settings.step).unwrap(),
        5
    );
    let inner = c.controller("ans", None).unwrap();
    assert_eq!(inner.period(), 0.05, "built with the control period");
    let mut ctrl = Counting {
        inner,
        calls: Vec::new(),
    };
    let mut trace = TraceRecorder::default();
    let r = c.run(&mut ctrl, &mut trace).unwrap();
    assert!(!r.diverged);
    assert_eq!(r.steps, 200);
    assert_eq!(ctrl.calls.len(), 40);
    for (i, &t) in ctrl.calls.iter().enumerate() {
        assert!((t - 0.05 * i as f64).abs() < 1e-12, "call {i} at {t}");
    }
    let rows = &trace.rows[..200];
    let mut changes = 0;
    for k in 1..rows.len() {
        if rows[k].tau != rows[k - 1].tau {
            assert_eq!(k % 5, 0, "the force changed at step {k}");
            changes += 1;
        }
    }
    assert!(changes > 30, "{changes}");
    // A controller built for the step is refused at a 50-ms control period.
    let mut wrong = experiments::controllers::build(
        "ans",
        None,
        &c.nominal,
        0.01,
        experiments::DEFAULT_TAU_MAX,
    )
    .unwrap();
    let e = c.run(wrong.as_mut(), &mut ()).unwrap_err().to_string();
    assert!(e.contains("control period"), "{e}");
    // And a period that is not a whole multiple of the step is refused when preparing.
    let e = Case::standard_with(
        "paper",
        None,
        0,
        &protocol(|p| p.control_period = Some(0.025)),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("control_period") && e.contains("whole multiple"),
        "{e}"
    );
}

#[test]
fn bad_protocols_name_the_field() {
    let e = Case::standard_with("paper", None, 0, &protocol(|p| p.prefilter = -0.5))
        .unwrap_err()
        .to_string();
    assert!(e.contains("prefilter"), "{e}");
}
