//! The lane batch against the same runs one by one, as the fastest of many interleaved
//! repetitions (robust on a shared machine, where the median moves with the load): four 20-s
//! disturbed ANS runs of case 1 (`paper` preset, seed 101) near the tuned defaults, on the
//! dispatched path and on the portable one. Prints milliseconds per run-equivalent and the
//! ratios.
//!
//! `cargo run --release -p auvlab-benches --example lanes_min [-- REPETITIONS]`

use auvlab_benches::{ans_controllers, population_near_defaults};
use auvlab_simd::{F64x4, Real};
use disturbances::Preset;
use experiments::{Case, TunableSpace};
use smc_controller::{AnsController, AnsLanes};
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let reps: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("REPETITIONS: a positive integer"))
        .unwrap_or(30);
    let case = Case::standard("paper", Some(Preset::Paper), 101).expect("case");
    let space = TunableSpace::of("ans").expect("space");
    let xs = population_near_defaults(&space, F64x4::LANES, 0.1, 3);
    let controllers = ans_controllers(&case, &space, &xs);
    let refs: Vec<&AnsController> = controllers.iter().collect();
    let time = |f: &mut dyn FnMut()| {
        let t = Instant::now();
        f();
        t.elapsed().as_secs_f64()
    };
    let (mut lanes, mut portable, mut one) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
    for _ in 0..reps {
        lanes = lanes.min(time(&mut || {
            let mut l = AnsLanes::<F64x4>::new(&refs).expect("lanes");
            black_box(case.run_ans_lanes(&mut l, &[None; 4]).expect("batch"));
        }));
        auvlab_simd::force_portable(true);
        portable = portable.min(time(&mut || {
            let mut l = AnsLanes::<F64x4>::new(&refs).expect("lanes");
            black_box(case.run_ans_lanes(&mut l, &[None; 4]).expect("batch"));
        }));
        auvlab_simd::force_portable(false);
        one = one.min(time(&mut || {
            for c in &controllers {
                black_box(case.run(&mut c.clone(), &mut ()).expect("run"));
            }
        }));
    }
    let per_run = |t: f64| 1e3 * t / F64x4::LANES as f64;
    println!(
        "fastest of {reps}, ms per 20-s run: one by one {:.3}, lanes (dispatched, AVX2 {}) {:.3}, lanes (portable) {:.3}",
        per_run(one),
        auvlab_simd::cpu_has_avx2(),
        per_run(lanes),
        per_run(portable)
    );
    println!(
        "speed-up of the lanes: dispatched {:.2}x, portable {:.2}x",
        one / lanes,
        one / portable
    );
}
