//! Times one ANS control step, scalar (`AnsController::control`) and four lanes
//! (`AnsLanes<F64x4>::control`, on the portable and on the dispatched AVX2 path), in one process, and prints a hash of the
//! scalar commands of a fixed measurement sequence in several settings (so two builds can
//! be compared bit for bit).
//!
//! `cargo run --release -p smc-controller --example ans_step_timing`

use auv_core::Vec6Of;
use auv_core::{ControlInput, Controller, Eta, Measurement, Nu, Reference, ReferencePoint, Tau};
use auv_dynamics::Remus;
use auv_sim::testing::{At, TestRng};
use auvlab_simd::{F64x4, Real};
use smc_controller::{AnsController, AnsLanes, AnsParams, AnsSettings, RbfInputs, RobustTerm};
use std::hint::black_box;
use std::time::Instant;

/// A moving reference point (analytic, cheap).
struct Moving;
impl Reference for Moving {
    fn at(&self, t: f64) -> ReferencePoint {
        let (s, c) = (0.3 * t).sin_cos();
        ReferencePoint {
            eta: Eta::new(t, 2.0 * s, 0.5 * c, 0.05 * s, -0.1 * c, 0.2 * t),
            eta_dot: Eta::new(1.0, 0.6 * c, -0.15 * s, 0.015 * c, 0.03 * s, 0.2),
            eta_ddot: Eta::new(0.0, -0.18 * s, -0.045 * c, -0.0045 * s, 0.009 * c, 0.0),
        }
    }
    fn duration(&self) -> f64 {
        100.0
    }
    fn name(&self) -> &str {
        "moving"
    }
}

fn measurements(n: usize, seed: u64, wild: bool) -> Vec<Measurement> {
    let mut st = TestRng(seed);
    (0..n)
        .map(|k| {
            let t = 0.01 * k as f64;
            let rp = Moving.at(t);
            let amp = if wild { 0.3 } else { 0.02 };
            let mut eta = rp.eta + Eta::from_fn(|_, _| amp * st.sym());
            if wild {
                eta[5] += 3.0 * st.sym();
            }
            let mut nu = Nu::from_fn(|i, _| if i < 3 { 1.5 } else { 0.5 } * amp * st.sym());
            nu[0] += 1.0;
            if wild && k % 97 == 13 {
                eta[4] = f64::NAN;
            }
            if wild && k % 89 == 7 {
                nu[1] = 1e200;
            }
            Measurement { eta, nu }
        })
        .collect()
}

fn fnv(h: &mut u64, bits: u64) {
    for b in bits.to_le_bytes() {
        *h ^= b as u64;
        *h = h.wrapping_mul(0x100_0000_01b3);
    }
}

fn run_hash(settings: AnsSettings, wild: bool) -> u64 {
    let remus = Remus::prestero();
    let mut c = AnsController::new(AnsParams::default(), settings, &remus).unwrap();
    let ms = measurements(3000, 0x9e37_79b9_7f4a_7c15, wild);
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for (k, m) in ms.iter().enumerate() {
        let out = c.control(0.01 * k as f64, m, &Moving);
        let ControlInput::Generalized(tau) = out.input else {
            unreachable!()
        };
        for v in tau.iter() {
            fnv(&mut h, v.to_bits());
        }
        fnv(&mut h, out.saturated as u64);
        let d = c.diagnostics();
        for v in d.s.iter().chain(&d.f_hat).chain(&d.beta) {
            fnv(&mut h, v.to_bits());
        }
        fnv(&mut h, d.rho.to_bits());
    }
    h
}

fn main() {
    let base = AnsSettings::new(0.01, Tau::new(300.0, 600.0, 600.0, 20.0, 100.0, 200.0));
    let mut variants: Vec<(&str, AnsSettings, bool)> = vec![
        ("body-state", base.clone(), false),
        ("body-state-wild", base.clone(), true),
        (
            "sliding-rate",
            base.clone().with_rbf_inputs(RbfInputs::SlidingRate),
            false,
        ),
        (
            "sliding-rate-wild",
            base.clone().with_rbf_inputs(RbfInputs::SlidingRate),
            true,
        ),
        (
            "errors",
            base.clone().with_rbf_inputs(RbfInputs::Errors),
            false,
        ),
        (
            "unlimited",
            AnsSettings::new(0.01, Tau::repeat(f64::INFINITY)),
            true,
        ),
    ];
    let mut s = base.clone();
    s.robust = RobustTerm::BoundaryLayer { thickness: 0.3 };
    variants.push(("boundary-layer", s, false));
    let mut s = base.clone();
    s.rbf = false;
    variants.push(("no-rbf", s, false));
    let mut s = base.clone();
    s.nominal_feedforward = true;
    variants.push(("feedforward", s.clone(), false));
    variants.push(("feedforward-wild", s, true));
    let mut s = base.clone();
    s.tau_max = Tau::repeat(5.0);
    s.w_max = 0.5;
    variants.push(("tight", s, true));
    for (name, s, wild) in variants {
        println!("hash {name:16} {:016x}", run_hash(s, wild));
    }

    // Timing: default settings, REMUS force limits, a sequence that does not saturate often.
    let remus = Remus::prestero();
    let mut c = AnsController::new(AnsParams::default(), base, &remus).unwrap();
    let ms = measurements(4096, 42, false);
    // A constant reference point (timing: no trigonometry in the reference).
    let fixed = At(Moving.at(1.0));
    let mut best = f64::INFINITY;
    for _ in 0..15 {
        c.reset();
        let n = 100_000;
        let t0 = Instant::now();
        for k in 0..n {
            let out = c.control(0.01 * (k % 4096) as f64, &ms[k % 4096], &fixed);
            black_box(out);
        }
        best = best.min(t0.elapsed().as_secs_f64() / n as f64 * 1e9);
    }
    println!("scalar AnsController::control: {best:.1} ns/step (best of 15 × 100k)");

    // Four lanes of the same controller on four measurement sequences.
    c.reset();
    let mut lanes = AnsLanes::<F64x4>::new(&[&c, &c, &c, &c]).unwrap();
    let seqs: Vec<Vec<Measurement>> = (0..4).map(|i| measurements(4096, 42 + i, false)).collect();
    let packed: Vec<(Vec6Of<F64x4>, Vec6Of<F64x4>)> = (0..4096)
        .map(|k| {
            let eta = Vec6Of::<F64x4>::from_fn(|r, _| F64x4::from_fn(|i| seqs[i][k].eta[r]));
            let nu = Vec6Of::<F64x4>::from_fn(|r, _| F64x4::from_fn(|i| seqs[i][k].nu[r]));
            (eta, nu)
        })
        .collect();
    let rp = fixed.0;
    for (path, portable) in [("portable", true), ("dispatched", false)] {
        auvlab_simd::force_portable(portable);
        let mut best_lanes = f64::INFINITY;
        for _ in 0..15 {
            lanes.reset();
            let n = 50_000;
            best_lanes = best_lanes.min(lane_steps(&mut lanes, &packed, &rp, n) / n as f64 * 1e9);
        }
        println!(
            "AnsLanes<F64x4>::control, {path} (AVX2 {}): {best_lanes:.1} ns per 4-lane step \
             ({:.1} ns per lane; {:.2}x the scalar step per lane)",
            auvlab_simd::avx2_available(),
            best_lanes / 4.0,
            best / (best_lanes / 4.0)
        );
    }
}

auvlab_simd::avx2_dispatch! {
    /// `n` lane steps over the packed measurements; returns the seconds taken.
    fn lane_steps(
        lanes: &mut AnsLanes<F64x4>,
        packed: &[(Vec6Of<F64x4>, Vec6Of<F64x4>)],
        rp: &ReferencePoint,
        n: usize,
    ) -> f64 => lane_steps_avx2, lane_steps_portable;
}

#[inline(always)]
fn lane_steps_portable(
    lanes: &mut AnsLanes<F64x4>,
    packed: &[(Vec6Of<F64x4>, Vec6Of<F64x4>)],
    rp: &ReferencePoint,
    n: usize,
) -> f64 {
    let t0 = Instant::now();
    for k in 0..n {
        let (eta, nu) = &packed[k % packed.len()];
        black_box(lanes.control(0.01 * (k % packed.len()) as f64, eta, nu, rp));
    }
    t0.elapsed().as_secs_f64()
}
