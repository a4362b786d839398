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

use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};

/// Whether the AVX2 kernels run: this CPU has AVX2 and the portable path is not forced
/// (always `false` off x86-64).
///
/// The portable path is forced for the whole process by the environment variable
/// `AUVLAB_PORTABLE=1` (read once, at the first call), and at run time by
/// [`force_portable`]. Results do not depend on which path runs (above); CI runs the
/// test suite both ways (`docs/testing.md`).
#[inline]
pub fn avx2_available() -> bool {
    !FORCED_PORTABLE.load(Ordering::Relaxed) && !portable_env() && cpu_has_avx2()
}

/// Whether this CPU has AVX2, whatever the switches say (always `false` off x86-64).
#[inline]
pub fn cpu_has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Forces the portable code path in this process (`true`) or restores the run-time
/// dispatch (`false`). For tests that run both paths in one process (the golden tests);
/// a forced path applies to every thread, so such tests must not run beside tests that
/// compare the two paths through the dispatch.
#[doc(hidden)]
pub fn force_portable(on: bool) {
    FORCED_PORTABLE.store(on, Ordering::Relaxed);
}

static FORCED_PORTABLE: AtomicBool = AtomicBool::new(false);

/// `AUVLAB_PORTABLE=1` in the environment, read once.
#[inline]
fn portable_env() -> bool {
    static PORTABLE: OnceLock<bool> = OnceLock::new();
    *PORTABLE.get_or_init(|| std::env::var_os("AUVLAB_PORTABLE").is_some_and(|v| v == "1"))
}
