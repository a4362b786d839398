//! auvlab-stats against scipy 1.17.1 (and numpy, statsmodels, mpmath) on fixed data.
//!
//! `fixtures/scipy.json` holds the data sets and the reference answers; it is written by
//! `fixtures/make_fixtures.py` (`python3 crates/auvlab-stats/fixtures/make_fixtures.py`)
//! and committed, so this test needs no Python.
//!
//! Tolerances (relative): `1e-9` for statistics and exact / permutation p-values, `1e-7`
//! for p-values from the normal and chi-square approximations. In practice everything
//! agrees to ~1e-13 or better.
//!
//! Cases that are *not* compared with scipy, and why:
//! * the bootstrap: scipy and this crate use different random generators, so the
//!   intervals agree only to within Monte Carlo error (see [`bootstrap_agrees_with_scipy`]);
//! * all-zero Wilcoxon differences with more than 13 pairs, and Friedman designs in which
//!   every block is fully tied: scipy returns NaN, this crate returns statistic 0 and
//!   p-value 1 (unit tests in the crate cover them). The all-zero case with 5 pairs, where
//!   scipy returns p = 1, is in the fixture and matches.

use std::cell::RefCell;
use std::collections::BTreeMap;

use auvlab_stats::{
    Friedman, Method, bootstrap_ci, bootstrap_mean_ci, bootstrap_paired_ci, describe,
    enhancement_percent, friedman, friedman_pairwise, holm, mann_whitney_u, mean_difference,
    nemenyi_critical_difference, quantile, studentized_range_cdf, studentized_range_quantile,
    wilcoxon_signed_rank,
};
use serde::Deserialize;
use statrs::distribution::{ContinuousCDF, Normal};

const EXACT: f64 = 1e-9;
const APPROX: f64 = 1e-7;

#[derive(Deserialize)]
struct Fixtures {
    versions: BTreeMap<String, String>,
    describe: Vec<DescribeCase>,
    wilcoxon: Vec<TwoSampleCase>,
    mann_whitney: Vec<TwoSampleCase>,
    friedman: Vec<FriedmanCase>,
    studentized_range_quantile: Vec<QuantileCase>,
    studentized_range_cdf: Vec<CdfCase>,
    nemenyi: Vec<NemenyiCase>,
    holm: Vec<HolmCase>,
    bootstrap: Vec<BootstrapCase>,
    index_stream: IndexStream,
}

#[derive(Deserialize)]
struct DescribeCase {
    name: String,
    x: Vec<f64>,
    checksum: u64,
    mean: f64,
    sd: f64,
    bits: BTreeMap<String, u64>,
}

#[derive(Deserialize)]
struct TwoSampleCase {
    name: String,
    x: Vec<f64>,
    y: Vec<f64>,
    checksum: u64,
    statistic: f64,
    p_value: f64,
    method: String,
}

#[derive(Deserialize)]
struct PairCase {
    i: usize,
    j: usize,
    z: f64,
    p_value: f64,
    p_holm: f64,
    nemenyi_significant_05: bool,
}

#[derive(Deserialize)]
struct FriedmanCase {
    name: String,
    blocks: Vec<Vec<f64>>,
    checksum: u64,
    statistic: f64,
    p_value: f64,
    mean_ranks: Vec<f64>,
    critical_difference: f64,
    pairwise: Vec<PairCase>,
}

#[derive(Deserialize)]
struct QuantileCase {
    k: usize,
    p: f64,
    q: f64,
}

#[derive(Deserialize)]
struct CdfCase {
    k: usize,
    q: f64,
    scipy: f64,
    mpmath: f64,
}

#[derive(Deserialize)]
struct NemenyiCase {
    k: usize,
    n: usize,
    alpha: f64,
    cd: f64,
}

#[derive(Deserialize)]
struct HolmCase {
    p: Vec<f64>,
    adjusted: Vec<f64>,
}

#[derive(Deserialize)]
struct BootstrapCase {
    name: String,
    x: Vec<f64>,
    y: Option<Vec<f64>>,
    checksum: u64,
    level: f64,
    resamples: usize,
    statistic: String,
    estimate: f64,
    low: f64,
    high: f64,
    standard_error: f64,
}

#[derive(Deserialize)]
struct IndexStream {
    seed: u64,
    n: usize,
    draws: Vec<usize>,
}

fn fixtures() -> Fixtures {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/scipy.json");
    let text = std::fs::read_to_string(path).expect("fixtures/scipy.json is committed");
    serde_json::from_str(&text).expect("fixtures/scipy.json parses")
}

/// The script's fold of the data's bit patterns (`checksum` in make_fixtures.py).
fn checksum<'a>(values: impl IntoIterator<Item = &'a f64>) -> u64 {
    values.into_iter().fold(0xCBF2_9CE4_8422_2325, |h, v| {
        (h ^ v.to_bits()).wrapping_mul(0x0000_0100_0000_01B3)
    })
}

/// Fails unless the data were parsed into exactly the doubles the script used.
#[track_caller]
fn same_data<'a>(name: &str, values: impl IntoIterator<Item = &'a f64>, want: u64) {
    assert_eq!(
        checksum(values),
        want,
        "{name}: data not read back bit-exactly"
    );
}

/// `|got − want| ≤ rel·|want|` (absolute `rel` when `want = 0`).
#[track_caller]
fn close(got: f64, want: f64, rel: f64, what: &str) {
    let err = (got - want).abs();
    let bound = if want == 0.0 { rel } else { rel * want.abs() };
    assert!(
        err <= bound,
        "{what}: got {got:e}, scipy {want:e} (rel. error {:e}, allowed {rel:e})",
        err / want.abs().max(f64::MIN_POSITIVE)
    );
}

fn method_name(m: Method) -> String {
    serde_json::to_value(m)
        .unwrap()
        .as_str()
        .unwrap()
        .to_owned()
}

fn p_tolerance(method: Method) -> f64 {
    match method {
        Method::Exact | Method::Permutation => EXACT,
        Method::Normal => APPROX,
    }
}

#[test]
fn fixtures_record_the_scipy_version() {
    let f = fixtures();
    assert_eq!(f.versions["scipy"], "1.17.1");
    assert!(f.versions.contains_key("numpy") && f.versions.contains_key("statsmodels"));
}

#[test]
fn describe_matches_numpy() {
    for c in fixtures().describe {
        let name = &c.name;
        same_data(name, &c.x, c.checksum);
        let d = describe(&c.x).unwrap();
        assert_eq!(d.n, c.x.len());
        close(d.mean, c.mean, 1e-14, &format!("{name} mean"));
        close(d.sd, c.sd, 1e-9, &format!("{name} sd"));
        // Same interpolation arithmetic as numpy: bit-identical.
        let mut sorted = c.x.clone();
        sorted.sort_by(f64::total_cmp);
        for (key, &want) in &c.bits {
            let got = match key.as_str() {
                "median" => d.median,
                "q1" => d.q1,
                "q3" => d.q3,
                "min" => d.min,
                "max" => d.max,
                other => {
                    let p = other.strip_prefix("quantile_").expect("known key");
                    quantile(&sorted, p.parse().unwrap())
                }
            };
            assert_eq!(
                got.to_bits(),
                want,
                "{name} {key}: {got} vs {}",
                f64::from_bits(want)
            );
        }
    }
}

#[test]
fn wilcoxon_matches_scipy() {
    let cases = fixtures().wilcoxon;
    assert!(cases.len() >= 20);
    for c in cases {
        let name = &c.name;
        same_data(name, c.x.iter().chain(&c.y), c.checksum);
        let r = wilcoxon_signed_rank(&c.x, &c.y).unwrap();
        assert_eq!(method_name(r.method), c.method, "{name} method");
        close(
            r.statistic,
            c.statistic,
            EXACT,
            &format!("{name} statistic"),
        );
        close(
            r.p_value,
            c.p_value,
            p_tolerance(r.method),
            &format!("{name} p"),
        );
    }
}

#[test]
fn mann_whitney_matches_scipy() {
    for c in fixtures().mann_whitney {
        let name = &c.name;
        same_data(name, c.x.iter().chain(&c.y), c.checksum);
        let r = mann_whitney_u(&c.x, &c.y).unwrap();
        assert_eq!(method_name(r.method), c.method, "{name} method");
        close(
            r.statistic,
            c.statistic,
            EXACT,
            &format!("{name} statistic"),
        );
        close(
            r.p_value,
            c.p_value,
            p_tolerance(r.method),
            &format!("{name} p"),
        );
    }
}

#[test]
fn friedman_matches_scipy() {
    let cases = fixtures().friedman;
    let shapes: Vec<(usize, usize)> = cases
        .iter()
        .map(|c| (c.blocks[0].len(), c.blocks.len()))
        .collect();
    for shape in [(3, 5), (3, 30), (7, 5), (7, 30)] {
        assert!(shapes.contains(&shape), "fixture lacks k, N = {shape:?}");
    }
    for c in cases {
        let name = &c.name;
        same_data(name, c.blocks.iter().flatten(), c.checksum);
        let f = friedman(&c.blocks).unwrap();
        assert_eq!(
            (f.blocks, f.treatments),
            (c.blocks.len(), c.blocks[0].len())
        );
        close(
            f.statistic,
            c.statistic,
            EXACT,
            &format!("{name} statistic"),
        );
        close(f.p_value, c.p_value, APPROX, &format!("{name} p"));
        assert_eq!(f.mean_ranks.len(), c.mean_ranks.len());
        for (g, w) in f.mean_ranks.iter().zip(&c.mean_ranks) {
            close(*g, *w, 1e-14, &format!("{name} mean rank"));
        }
    }
}

#[test]
fn friedman_pairwise_matches_scipy_and_statsmodels() {
    for c in fixtures().friedman {
        let f: Friedman = friedman(&c.blocks).unwrap();
        let name = &c.name;
        let cd = nemenyi_critical_difference(f.treatments, f.blocks, 0.05);
        close(cd, c.critical_difference, EXACT, &format!("{name} CD"));
        let pairs = friedman_pairwise(&f);
        assert_eq!(pairs.len(), c.pairwise.len());
        for (g, w) in pairs.iter().zip(&c.pairwise) {
            let what = format!("{name} ({}, {})", w.i, w.j);
            assert_eq!((g.i, g.j), (w.i, w.j), "{what}");
            close(g.z, w.z, 1e-12, &format!("{what} z"));
            close(g.p_value, w.p_value, APPROX, &format!("{what} p"));
            close(g.p_holm, w.p_holm, APPROX, &format!("{what} Holm"));
            assert_eq!(g.nemenyi_significant_05, w.nemenyi_significant_05, "{what}");
        }
    }
}

#[test]
fn studentized_range_quantile_matches_scipy() {
    for c in fixtures().studentized_range_quantile {
        let q = studentized_range_quantile(c.p, c.k);
        close(q, c.q, EXACT, &format!("Q_{}({}, inf)", c.p, c.k));
    }
}

#[test]
fn studentized_range_cdf_matches_scipy_and_mpmath() {
    for c in fixtures().studentized_range_cdf {
        let p = studentized_range_cdf(c.q, c.k);
        let what = format!("P(Q <= {}; k = {})", c.q, c.k);
        // Absolute accuracy ~1e-10 was asked for; the quadrature does much better.
        assert!(
            (p - c.mpmath).abs() < 1e-13,
            "{what}: {p} vs mpmath {}",
            c.mpmath
        );
        assert!(
            (p - c.scipy).abs() < 1e-13,
            "{what}: {p} vs scipy {}",
            c.scipy
        );
        if c.scipy > 1e-6 {
            close(p, c.scipy, EXACT, &what);
        }
    }
}

#[test]
fn nemenyi_critical_difference_matches_scipy() {
    for c in fixtures().nemenyi {
        let cd = nemenyi_critical_difference(c.k, c.n, c.alpha);
        close(
            cd,
            c.cd,
            EXACT,
            &format!("CD(k={}, N={}, a={})", c.k, c.n, c.alpha),
        );
    }
}

#[test]
fn holm_matches_statsmodels() {
    for c in fixtures().holm {
        let adj = holm(&c.p);
        assert_eq!(adj.len(), c.adjusted.len());
        for (g, w) in adj.iter().zip(&c.adjusted) {
            close(*g, *w, 1e-15, &format!("holm({:?})", c.p));
        }
    }
}

/// The percentile interval from 10 000 resamples against scipy's from its own 10 000
/// resamples. The generators differ, so each endpoint carries Monte Carlo error: the
/// `α`-quantile of `B` draws from a distribution with density `f` has standard error
/// `sqrt(α(1−α)/B) / f(q_α)`; for the (near-normal) bootstrap distribution of a mean,
/// `f(q_α) = φ(z_α)/SE`, giving `0.0267·SE` at `α = 0.025` and `B = 10 000`, where SE is
/// the bootstrap standard error scipy reports. Two independent estimates differ with
/// standard deviation `√2` times that; the test allows 6 of those standard deviations
/// (`≈ 0.23·SE` at 95 %), a bound a correct implementation exceeds with probability
/// ~2e-9, while any systematic error (wrong quantile, off-by-one resampling, biased
/// indices, unpaired resampling) of a tenth of the interval's half-width or more fails.
#[test]
fn bootstrap_agrees_with_scipy() {
    let normal = Normal::standard();
    for c in fixtures().bootstrap {
        let name = &c.name;
        same_data(name, c.x.iter().chain(c.y.iter().flatten()), c.checksum);
        let seed = 0x5EED_0000 + c.x.len() as u64;
        let r = match c.statistic.as_str() {
            "mean" => bootstrap_mean_ci(&c.x, c.level, c.resamples, seed).unwrap(),
            "mean_difference" => {
                let y = c.y.as_ref().unwrap();
                bootstrap_paired_ci(&c.x, y, c.level, c.resamples, seed, mean_difference).unwrap()
            }
            "enhancement_percent" => {
                let y = c.y.as_ref().unwrap();
                bootstrap_paired_ci(&c.x, y, c.level, c.resamples, seed, enhancement_percent)
                    .unwrap()
            }
            other => panic!("unknown statistic {other}"),
        };
        close(r.estimate, c.estimate, 1e-9, &format!("{name} estimate"));
        assert_eq!(r.level, c.level);
        let alpha = (1.0 - c.level) / 2.0;
        let z = normal.inverse_cdf(1.0 - alpha);
        let density = (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt();
        let sd_one = (alpha * (1.0 - alpha) / c.resamples as f64).sqrt() / density;
        let tol = 6.0 * std::f64::consts::SQRT_2 * sd_one * c.standard_error;
        assert!(
            (r.low - c.low).abs() < tol && (r.high - c.high).abs() < tol,
            "{name}: [{}, {}] vs scipy [{}, {}], tolerance {tol:e}",
            r.low,
            r.high,
            c.low,
            c.high
        );
        assert!(r.low < r.estimate && r.estimate < r.high, "{name}");
    }
}

#[test]
fn bootstrap_is_deterministic_for_a_seed() {
    let c = &fixtures().bootstrap[0];
    let a = bootstrap_mean_ci(&c.x, 0.95, 2_000, 99).unwrap();
    let b = bootstrap_mean_ci(&c.x, 0.95, 2_000, 99).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.low.to_bits(), b.low.to_bits());
    let other = bootstrap_mean_ci(&c.x, 0.95, 2_000, 100).unwrap();
    assert_ne!((a.low, a.high), (other.low, other.high));
}

/// The first resamples' indices equal the ones an independent Python implementation of
/// SplitMix64 → xoshiro256++ → Lemire's reduction draws (fixture `index_stream`): the
/// index stream is fully specified, hence the same on every machine.
#[test]
fn bootstrap_index_stream_matches_reference() {
    let s = fixtures().index_stream;
    let x: Vec<f64> = (0..s.n).map(|i| i as f64).collect();
    let seen = RefCell::new(Vec::new());
    let per_resample = s.draws.len().div_ceil(s.n);
    bootstrap_ci(&x, 0.9, per_resample, s.seed, |r| {
        seen.borrow_mut().push(r.to_vec());
        0.0
    })
    .unwrap();
    // Call 0 is the original data (the estimate); then one call per resample.
    let drawn: Vec<usize> = seen.borrow()[1..]
        .iter()
        .flatten()
        .map(|&v| v as usize)
        .take(s.draws.len())
        .collect();
    assert_eq!(drawn, s.draws);
}

/// The interval's width scales as `1/√n`: `width·√n / sd` is about `2·1.96` whatever `n`.
#[test]
fn bootstrap_width_shrinks_as_inverse_sqrt_n() {
    let cases = fixtures().bootstrap;
    let scaled: Vec<f64> = ["mean_n25_95", "mean_n100_95", "mean_n400_95"]
        .iter()
        .map(|name| {
            let c = cases.iter().find(|c| c.name == *name).unwrap();
            let r = bootstrap_mean_ci(&c.x, 0.95, c.resamples, 7).unwrap();
            let sd = describe(&c.x).unwrap().sd;
            (r.high - r.low) * (c.x.len() as f64).sqrt() / sd
        })
        .collect();
    for s in &scaled {
        // 2·1.96·sqrt((n−1)/n): 3.84 at n = 25, 3.92 at n = 400; ±10 % Monte Carlo slack.
        assert!((3.5..4.3).contains(s), "{scaled:?}");
    }
}
