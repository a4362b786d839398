//! Criterion benchmarks of auvlab hot paths; see `benches/`.
