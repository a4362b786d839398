//! The crate's accuracy table, asserted: every kernel against `f64` (std) and against the
//! `libm` crate over its whole documented range, with the same harness
//! (`auvlab_fastmath::accuracy`), and the table in the crate docs and in `docs/fastmath.md`
//! checked to print exactly the bounds asserted here.

use auvlab_fastmath::accuracy::{Domain, ErrorStats, measure, measure_points};
use auvlab_fastmath::{
    EXP_ARG_MIN, EXP2_ARG_MIN, SIN_COS_ARG_MAX, SIN_LANES_ARG_MAX, exp_nonpositive, exp2_neg_lanes,
    sin_cos, sin_lanes,
};
use std::f64::consts::PI;

/// Seeded arguments per kernel and reference.
const SAMPLES: usize = 1_000_000;
/// A sine's relative and ulp errors are recorded where |sin x| ≥ this.
const SINE_FLOOR: f64 = 1e-3;

/// One row of the accuracy table.
struct Row {
    /// The row's first cell, as the docs print it (without the rustdoc link brackets).
    label: &'static str,
    domain: Domain,
    kernel: fn(f64) -> f64,
    std: fn(f64) -> f64,
    libm: fn(f64) -> f64,
    /// Adversarial arguments: the doubles nearest the zeros of a sine and their neighbours.
    zeros_of: Option<f64>,
    max_abs: f64,
    max_rel: f64,
    max_ulp: u64,
}

const ROWS: [Row; 5] = [
    Row {
        label: "`sin_cos`, sine",
        domain: Domain::new(-SIN_COS_ARG_MAX, SIN_COS_ARG_MAX).with_rel_floor(SINE_FLOOR),
        kernel: |x| sin_cos(x).0,
        std: f64::sin,
        libm: libm::sin,
        zeros_of: Some(PI),
        max_abs: 1.2e-16,
        max_rel: 2.3e-16,
        max_ulp: 1,
    },
    Row {
        label: "`sin_cos`, cosine",
        domain: Domain::new(-SIN_COS_ARG_MAX, SIN_COS_ARG_MAX).with_rel_floor(SINE_FLOOR),
        kernel: |x| sin_cos(x).1,
        std: f64::cos,
        libm: libm::cos,
        zeros_of: Some(PI),
        max_abs: 1.2e-16,
        max_rel: 2.3e-16,
        max_ulp: 1,
    },
    Row {
        label: "`sin_lanes`",
        domain: Domain::new(-SIN_LANES_ARG_MAX, SIN_LANES_ARG_MAX).with_rel_floor(SINE_FLOOR),
        kernel: |x| sin_lanes([x])[0],
        std: f64::sin,
        libm: libm::sin,
        zeros_of: Some(PI),
        max_abs: 5.6e-16,
        max_rel: 5.6e-16,
        max_ulp: 5,
    },
    Row {
        label: "`exp_nonpositive`",
        domain: Domain::new(EXP_ARG_MIN, 0.0),
        kernel: exp_nonpositive,
        std: f64::exp,
        libm: libm::exp,
        zeros_of: None,
        max_abs: 1.2e-16,
        max_rel: 2.3e-16,
        max_ulp: 1,
    },
    Row {
        label: "`exp2_neg_lanes`",
        domain: Domain::new(EXP2_ARG_MIN, 0.0),
        kernel: |u| exp2_neg_lanes([u])[0],
        std: f64::exp2,
        libm: libm::exp2,
        zeros_of: None,
        max_abs: 5.6e-16,
        max_rel: 9.3e-16,
        max_ulp: 6,
    },
];

/// The doubles nearest k·period/2 (the zeros of sin and of cos together), their two
/// neighbours and their negatives, over the domain.
fn near_zeros(period: f64, domain: Domain) -> impl Iterator<Item = f64> {
    let half = 0.5 * period;
    let n = (domain.hi / half) as i64;
    (0..=n).flat_map(move |k| {
        let x = k as f64 * half;
        [x, x.next_up(), x.next_down(), -x]
    })
}

fn check(row: &Row, reference: &str, f: fn(f64) -> f64, seed: u64) -> ErrorStats {
    let mut s = measure(row.domain, seed, SAMPLES, row.kernel, f);
    eprintln!("{} against {reference}: {s}", row.label);
    assert!(s.max_abs <= row.max_abs, "{}: {s}", row.label);
    assert!(s.max_rel <= row.max_rel, "{}: {s}", row.label);
    assert!(s.max_ulp <= row.max_ulp, "{}: {s}", row.label);
    if let Some(period) = row.zeros_of {
        let z = measure_points(row.domain, near_zeros(period, row.domain), row.kernel, f);
        eprintln!("{} near the zeros against {reference}: {z}", row.label);
        assert!(z.max_abs <= row.max_abs, "{} near zeros: {z}", row.label);
        assert!(z.max_rel <= row.max_rel, "{} near zeros: {z}", row.label);
        assert!(z.max_ulp <= row.max_ulp, "{} near zeros: {z}", row.label);
        s.samples += z.samples;
    }
    s
}

#[test]
fn every_kernel_meets_its_table_row() {
    for (i, row) in ROWS.iter().enumerate() {
        let seed = 0x5eed_0000 + i as u64;
        check(row, "std", row.std, seed);
        check(row, "libm", row.libm, seed);
    }
}

/// The table the crate docs and docs/fastmath.md print is the one asserted above.
#[test]
fn documented_table_is_the_asserted_one() {
    let docs = [
        ("src/lib.rs", include_str!("../src/lib.rs")),
        (
            "docs/fastmath.md",
            include_str!("../../../docs/fastmath.md"),
        ),
    ];
    for (file, text) in docs {
        for row in &ROWS {
            let cells = format!(
                "| {:e} | {:e} | {} |",
                row.max_abs, row.max_rel, row.max_ulp
            );
            let label = format!("| {} |", row.label);
            let rows: Vec<String> = text
                .lines()
                .map(|l| l.replace(['[', ']'], ""))
                .filter(|l| l.starts_with(&label) || l.starts_with(&format!("//! {label}")))
                .collect();
            assert!(
                rows.iter().any(|l| l.contains(&cells)),
                "{file}: no row {label} holding {cells}: {rows:?}"
            );
        }
    }
}

#[test]
fn edge_cases_behave_as_documented() {
    // sin_cos: +0 for the sine of ±0, (x, 1) for subnormals, std beyond the range.
    assert_eq!(sin_cos(0.0), (0.0, 1.0));
    assert_eq!(sin_cos(-0.0).0.to_bits(), 0.0f64.to_bits());
    let tiny = f64::from_bits(1);
    assert_eq!(sin_cos(tiny), (tiny, 1.0));
    assert_eq!(sin_cos(-tiny), (-tiny, 1.0));
    for x in [
        SIN_COS_ARG_MAX.next_up(),
        -2e5,
        1e300,
        f64::MAX,
        f64::INFINITY,
    ] {
        let (s, c) = sin_cos(x);
        let (s0, c0) = x.sin_cos();
        assert_eq!(
            (s.to_bits(), c.to_bits()),
            (s0.to_bits(), c0.to_bits()),
            "{x}"
        );
    }
    assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::NAN).1.is_nan());
    assert!(sin_cos(f64::NEG_INFINITY).0.is_nan());
    // sin_lanes: keeps the sign of zero and returns subnormals unchanged; NaN and ±∞ give
    // NaN; beyond the range it is not even bounded (callers route to sin_std_lanes).
    let v = sin_lanes([0.0, -0.0, tiny, -tiny, f64::NAN, f64::INFINITY, 1e300]);
    assert_eq!(v[0].to_bits(), 0.0f64.to_bits());
    assert_eq!(v[1].to_bits(), (-0.0f64).to_bits());
    assert_eq!((v[2], v[3]), (tiny, -tiny));
    assert!(v[4].is_nan() && v[5].is_nan());
    assert!(
        v[6].abs() > 1.0,
        "the unbounded case the docs warn of: {}",
        v[6]
    );
    assert_eq!(
        auvlab_fastmath::sin_std_lanes([1e300, 3.0]),
        [1e300f64.sin(), 3f64.sin()]
    );
    // exp_nonpositive: 1 at ±0, subnormals and positive arguments; 0 below the range.
    for x in [0.0, -0.0, -tiny, 3.0, f64::INFINITY] {
        assert_eq!(exp_nonpositive(x), 1.0, "{x}");
    }
    for x in [EXP_ARG_MIN.next_down(), -1e300, f64::NEG_INFINITY] {
        assert_eq!(exp_nonpositive(x), 0.0, "{x}");
    }
    assert!(exp_nonpositive(EXP_ARG_MIN) > 0.0);
    assert!(exp_nonpositive(f64::NAN).is_nan());
    // Exact at the reduction points k·ln 2 up to the rounding of the argument.
    for k in 0..1020 {
        let x = -(k as f64) * std::f64::consts::LN_2;
        let rel = (exp_nonpositive(x) - x.exp()).abs() / x.exp();
        assert!(rel <= 2.3e-16, "k = {k}: {rel:e}");
    }
    // exp2_neg_lanes: 1 at ±0 and subnormals, exact powers of two at the integers.
    assert_eq!(exp2_neg_lanes([0.0, -0.0, -tiny]), [1.0; 3]);
    for k in 0..=1020 {
        let u = -(k as f64);
        assert_eq!(exp2_neg_lanes([u])[0], u.exp2(), "2^{u}");
    }
}

#[test]
fn lanes_do_not_depend_on_their_position() {
    for k in 0..1000 {
        let k = k as f64;
        let x = [
            k * 0.731 - 300.0,
            k * 17.3,
            -k * 3.1,
            k * 1e-3,
            k * -1234.5,
            k * PI,
        ];
        let v = sin_lanes(x);
        let u = x.map(|x| -(x.abs() % 1020.0));
        let w = exp2_neg_lanes(u);
        for j in 0..x.len() {
            assert_eq!(v[j].to_bits(), sin_lanes([x[j]])[0].to_bits());
            assert_eq!(w[j].to_bits(), exp2_neg_lanes([u[j]])[0].to_bits());
        }
    }
}
