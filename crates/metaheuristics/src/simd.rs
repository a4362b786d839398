//! Run-time CPU dispatch for the crate's lane-parallel kernels.
//!
//! The workspace is built for baseline x86-64 (SSE2: two `f64` or `u64` lanes per vector
//! operation), so that its binaries run on every x86-64 CPU. Five kernels that are pure
//! lane-parallel arithmetic run twice as wide on CPUs with AVX2: the random-number
//! generator's bulk fill and refill ([`crate::rng::Rng`]), GOA's Clenshaw recurrence over
//! the agent pairs, the benchmark functions ([`crate::benchmarks::Function::eval`]) and the
//! GWO family's move. Each is an `#[inline(always)]` portable function and one
//! `avx2_dispatch!` invocation (the macro and the switches below live in `auvlab-simd`, a
//! leaf crate shared with the simulation's lane-batched closed loops), which defines the entry point and a
//! `#[target_feature(enable = "avx2")]` wrapper that calls the portable function (so its
//! body is compiled again with AVX2); the entry point calls the wrapper when
//! [`avx2_available`], the portable function otherwise. Calling the wrapper is the
//! workspace's only `unsafe`, written once in the macro with its SAFETY argument. A
//! generic "run this closure with AVX2" helper does not work: the closure is not inlined
//! into the AVX2 function and runs at baseline (`docs/metaheuristics.md` §6).
//!
//! **Results do not depend on the path.** The kernels are integer arithmetic (xoshiro),
//! exact conversions, IEEE additions, subtractions, multiplications, divisions and square
//! roots in a fixed order, and calls of the same library functions (`exp`, `cos`): Rust
//! never contracts `a * b + c` into a fused multiply-add and never reorders floating-point
//! operations, and only AVX2 (not FMA) is enabled, so each lane computes the same correctly
//! rounded values as the portable code. Tests compare both paths bit for bit: one direct
//! test per dispatch site, and the golden tests (`tests/golden.rs`), which run whole
//! optimisations on both paths in one process ([`force_portable`]; `docs/testing.md`).

pub(crate) use auvlab_simd::avx2_dispatch;
pub use auvlab_simd::{avx2_available, cpu_has_avx2, force_portable};
