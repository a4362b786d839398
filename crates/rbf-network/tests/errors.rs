//! Bad input is rejected with an error that names the field and its allowed range.

use rbf_network::{AdaptationLaw, Error, GaussianGrid, GridAxis, RbfNetwork, ScatteredGaussians};

fn msg<T: std::fmt::Debug>(r: Result<T, Error>) -> (String, String) {
    let e = r.expect_err("must be rejected");
    (e.field(), e.to_string())
}

#[test]
fn grid_axis_errors_name_the_field() {
    let cases: [(Result<GridAxis, Error>, &str); 7] = [
        (GridAxis::new(-1.0, 1.0, 0, 0.5), "n"),
        (GridAxis::new(1.0, 1.0, 3, 0.5), "hi"),
        (GridAxis::new(1.0, -1.0, 1, 0.5), "hi"),
        (GridAxis::new(f64::NAN, 1.0, 3, 0.5), "lo"),
        (GridAxis::new(-1.0, 1.0, 3, 0.0), "width"),
        (GridAxis::new(-1.0, 1.0, 3, -2.0), "width"),
        (GridAxis::new(-1.0, 1.0, 3, f64::INFINITY), "width"),
    ];
    for (r, field) in cases {
        let (f, m) = msg(r);
        assert_eq!(f, field, "{m}");
        assert!(
            m.contains(&format!("`{field}`")) && m.contains("allowed"),
            "{m}"
        );
    }
    assert!(
        GridAxis::new(0.3, 0.3, 1, 0.5).is_ok(),
        "single centre, lo = hi"
    );
}

#[test]
fn grid_errors_name_the_axis() {
    let (f, m) = msg(GaussianGrid::from_specs(&[
        (-1.0, 1.0, 5, 0.5),
        (-1.0, 1.0, 5, -0.5),
    ]));
    assert_eq!(f, "axes[1].width", "{m}");
    assert!(m.contains("> 0"), "{m}");
    let (f, _) = msg(GaussianGrid::from_specs(&[(0.0, 0.0, 2, 0.5)]));
    assert_eq!(f, "axes[0].hi");
    let (f, _) = msg(GaussianGrid::from_specs(&[]));
    assert_eq!(f, "axes");
    let (f, _) = msg(GaussianGrid::uniform(9, -1.0, 1.0, 20, 0.5));
    assert_eq!(f, "axes");
}

#[test]
fn scattered_errors_name_the_field() {
    let c = vec![vec![0.0, 0.0], vec![1.0, 0.0]];
    assert_eq!(msg(ScatteredGaussians::new(&[], &[1.0])).0, "centres");
    assert_eq!(
        msg(ScatteredGaussians::new(&[vec![]], &[1.0])).0,
        "centres[0]"
    );
    assert_eq!(
        msg(ScatteredGaussians::new(
            &[vec![0.0], vec![0.0, 1.0]],
            &[1.0]
        ))
        .0,
        "centres[i]"
    );
    assert_eq!(
        msg(ScatteredGaussians::new(&c, &[1.0, 1.0, 1.0])).0,
        "widths"
    );
    assert_eq!(msg(ScatteredGaussians::new(&c, &[1.0, 0.0])).0, "widths[1]");
    assert_eq!(
        msg(ScatteredGaussians::new(&[vec![0.0, f64::NAN]], &[1.0])).0,
        "centres[0]"
    );
    assert_eq!(
        msg(ScatteredGaussians::from_flat(2, vec![0.0; 3], &[1.0])).0,
        "centres"
    );
}

#[test]
fn law_errors_name_the_field() {
    assert_eq!(msg(AdaptationLaw::new(-1.0, 0.0, 1.0)).0, "gamma");
    assert_eq!(msg(AdaptationLaw::new(f64::NAN, 0.0, 1.0)).0, "gamma");
    assert_eq!(msg(AdaptationLaw::new(1.0, -1e-3, 1.0)).0, "sigma");
    assert_eq!(msg(AdaptationLaw::new(1.0, 0.0, 0.0)).0, "w_max");
    assert_eq!(msg(AdaptationLaw::new(1.0, 0.0, f64::NAN)).0, "w_max");
    assert!(AdaptationLaw::new(0.0, 0.0, f64::INFINITY).is_ok());
}

#[test]
fn network_call_errors_name_the_field_and_leave_state_alone() {
    let mut net = RbfNetwork::new(GaussianGrid::uniform(2, -1.0, 1.0, 5, 0.5).unwrap()).unwrap();
    let law = AdaptationLaw::default();
    net.set_weights(&[1.0; 25]).unwrap();
    assert_eq!(msg(net.evaluate(&[0.0])).0, "x");
    assert_eq!(msg(net.evaluate(&[0.0, f64::NAN])).0, "x[1]");
    // After a failed evaluate, adapt refuses (stale activations).
    assert_eq!(net.adapt(0.1, 0.01, &law), Err(Error::NoActivations));
    net.evaluate(&[0.0, 0.0]).unwrap();
    assert_eq!(msg(net.adapt(f64::NAN, 0.01, &law)).0, "s");
    assert_eq!(msg(net.adapt(0.1, -0.01, &law)).0, "dt");
    assert_eq!(net.weights(), &[1.0; 25][..], "unchanged on error");
    assert_eq!(msg(net.set_weights(&[1.0; 3])).0, "weights");
    let mut w = [0.0; 25];
    w[7] = f64::INFINITY;
    assert_eq!(msg(net.set_weights(&w)).0, "weights[7]");
    assert_eq!(msg(net.gradient(&[0.0, 0.0], &mut [0.0; 3])).0, "out");
    assert_eq!(msg(net.activations(&[0.0, 0.0], &mut [0.0; 24])).0, "out");
    let mut c = [0.0; 2];
    assert_eq!(msg(net.basis().node_centre(25, &mut c)).0, "node");
    net.basis().node_centre(24, &mut c).unwrap();
    assert_eq!(c, [1.0, 1.0]);
    net.basis().node_centre(1, &mut c).unwrap();
    assert_eq!(c, [-1.0, -0.5], "row-major, last input fastest");
}
