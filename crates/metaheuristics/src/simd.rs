//! Run-time CPU dispatch for the crate's lane-parallel kernels.
//!
//! The workspace is built for baseline x86-64 (SSE2: two `f64` or `u64` lanes per vector
//! operation), so that its binaries run on every x86-64 CPU. Five kernels that are pure
//! lane-parallel arithmetic run twice as wide on CPUs with AVX2: the random-number
//! generator's bulk fill and refill ([`crate::rng::Rng`]), GOA's Clenshaw recurrence over
//! the agent pairs, the benchmark functions ([`crate::benchmarks::Function::eval`]) and the
//! GWO family's move. Each is an `#[inline(always)]` portable function plus a
//! `#[target_feature(enable = "avx2")]` wrapper that calls it (so its body is compiled again
//! with AVX2); the entry point calls the wrapper when [`avx2_available`] (detected once and
//! cached by the standard library), the portable function otherwise. Calling the wrapper
//! is the workspace's only `unsafe`: five call sites, each right after the check and with
//! its SAFETY comment (the wrapper's one precondition is AVX2 support). A generic "run
//! this closure with AVX2" helper does not work: the closure is not inlined into the AVX2
//! function and runs at baseline (measured, `docs/metaheuristics.md`).
//!
//! **Results do not depend on the path.** The kernels are integer arithmetic (xoshiro),
//! exact conversions, IEEE additions, subtractions, multiplications, divisions and square
//! roots in a fixed order, and calls of the same library functions (`exp`, `cos`): Rust
//! never contracts `a * b + c` into a fused multiply-add and never reorders floating-point
//! operations, and only AVX2 (not FMA) is enabled, so each lane computes the same correctly
//! rounded values as the portable code. Tests compare both paths bit for bit
//! (`rng::tests::avx2_path_equals_portable`, `goa::tests::lockstep_equals_pairwise`).

/// Whether this CPU has AVX2 (always `false` off x86-64).
#[inline]
pub fn avx2_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}
