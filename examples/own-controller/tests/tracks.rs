//! The controller of one's own, run through auvlab's public closed loop, tracks.

use disturbances::Preset;
use experiments::RunResult;

/// Settled (after the trajectory's settling time) RMS errors: position (m) and attitude (rad).
fn settled(r: &RunResult) -> [f64; 6] {
    assert!(!r.diverged, "diverged: {:?}", r.reason);
    assert!(r.cost().is_finite() && r.cost() > 0.0, "cost {}", r.cost());
    r.metrics
        .rms_error
        .expect("the run is longer than the settling time")
}

#[test]
fn the_nominal_pd_tracks_the_straight_line() {
    let rms = settled(&own_controller::run("straight", 1.5, None).expect("the run is set up"));
    for (i, e) in rms.iter().enumerate() {
        let (e, limit) = if i < 3 {
            (*e, 0.01)
        } else {
            (e.to_degrees(), 0.5)
        };
        assert!(
            e < limit,
            "settled RMS error of {} = {e}",
            auv_core::DOF_NAMES[i]
        );
    }
}

#[test]
fn the_nominal_pd_holds_the_straight_line_on_the_disturbed_plant() {
    // The `paper` preset's current, waves and ±20 % model error act on the plant; the
    // controller keeps the nominal model. Position stays within decimetres; roll, with its
    // 10-N·m limit and no integral action, is where the plain PD is weakest (about 7°).
    let r = own_controller::run("straight", 1.5, Some((Preset::Paper, 1))).expect("set up");
    let rms = settled(&r);
    for (i, e) in rms.iter().enumerate().take(3) {
        assert!(
            *e < 0.25,
            "settled RMS error of {} = {e} m",
            auv_core::DOF_NAMES[i]
        );
    }
}

#[test]
fn a_higher_bandwidth_tracks_more_tightly() {
    let slow = own_controller::run("paper", 0.5, None).expect("the run is set up");
    let fast = own_controller::run("paper", 1.5, None).expect("the run is set up");
    let pos = |r: &RunResult| {
        let e = settled(r);
        e[0].hypot(e[1]).hypot(e[2])
    };
    assert!(pos(&fast) < pos(&slow), "{} !< {}", pos(&fast), pos(&slow));
}
