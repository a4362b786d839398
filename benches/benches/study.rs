//! The study runner's real path: a small population study (ANS on case 1 under the `paper`
//! disturbances, IGWO at N = 10, 4 replicates × 10 iterations, held-out evaluation included)
//! executed from scratch into a folder with 1 and with 2 worker threads. The ratio of the two
//! medians is the runner's parallel speed-up (target ≥ 1.8× on 2 cores); `docs/studies.md`.

use criterion::{Criterion, criterion_group, criterion_main};
use experiments::study::tuning::{PopulationStudy, TuningBase};
use experiments::study::{Executor, Provenance};
use metaheuristics::study::Algorithm;

fn bench(c: &mut Criterion) {
    let mut base = TuningBase::paper(1);
    base.replicates = 4;
    base.iterations = 10;
    let study = PopulationStudy::new(base, vec![Algorithm::Igwo], vec![10]).expect("study");
    let dir = std::env::temp_dir().join(format!("auvlab-bench-study-{}", std::process::id()));
    let provenance = Provenance {
        program: "bench".into(),
        git_revision: None,
        command: "bench".into(),
    };
    let mut g = c.benchmark_group("study");
    g.sample_size(10);
    for jobs in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(jobs)
            .build()
            .expect("pool");
        g.bench_function(
            format!("population igwo N=10, 4 runs x 10 iterations, jobs {jobs}"),
            |b| {
                b.iter(|| {
                    let _ = std::fs::remove_dir_all(&dir);
                    pool.install(|| Executor::new(&study, &dir, provenance.clone()).run())
                        .expect("study")
                })
            },
        );
    }
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, bench);
criterion_main!(benches);
