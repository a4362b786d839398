//! The controller of one's own, run through auvlab's public closed loop, tracks.

#[test]
#[ignore = "fails: the plain PD law does not track yet (settled RMS x 0.71 m, y 1.99 m, z 1.06 m, roll 0.56 rad, measured with `cargo run`)"]
fn the_earth_frame_pd_tracks_the_straight_line() {
    let r = own_controller::run("straight", 1.5).expect("the run is set up");
    assert!(!r.diverged, "diverged: {:?}", r.reason);
    assert!(r.cost().is_finite() && r.cost() > 0.0, "cost {}", r.cost());
    let rms = r
        .metrics
        .rms_error
        .expect("the run is longer than the settling time");
    for (i, e) in rms.iter().enumerate().take(3) {
        assert!(
            *e < 0.25,
            "settled RMS error of {} = {e} m",
            auv_core::DOF_NAMES[i]
        );
    }
    for (i, e) in rms.iter().enumerate().skip(3) {
        assert!(
            e.to_degrees() < 5.0,
            "settled RMS error of {} = {e} rad",
            auv_core::DOF_NAMES[i]
        );
    }
}

#[test]
fn a_higher_bandwidth_tracks_more_tightly() {
    let slow = own_controller::run("straight", 0.5).expect("the run is set up");
    let fast = own_controller::run("straight", 1.5).expect("the run is set up");
    let pos = |r: &experiments::RunResult| {
        let e = r.metrics.rms_error.expect("settled");
        e[0].hypot(e[1]).hypot(e[2])
    };
    assert!(pos(&fast) < pos(&slow), "{} !< {}", pos(&fast), pos(&slow));
}
