//! Run-time CPU dispatch for the crate's lane-parallel kernels.
//!
//! The workspace is built for baseline x86-64 (SSE2: two `f64` or `u64` lanes per vector
//! operation), so that its binaries run on every x86-64 CPU. Five kernels that are pure
//! lane-parallel arithmetic run twice as wide on CPUs with AVX2: the random-number
//! generator's bulk fill and refill ([`crate::rng::Rng`]), GOA's Clenshaw recurrence over
//! the agent pairs, the benchmark functions ([`crate::benchmarks::Function::eval`]) and the
//! GWO family's move. Each is an `#[inline(always)]` portable function and one
//! [`avx2_dispatch!`] invocation, which defines the entry point and a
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

/// Defines a kernel's entry point and its AVX2 build from its portable function.
///
/// ```text
/// avx2_dispatch! {
///     /// Doc of the entry point.
///     pub fn entry(&mut self, out: &mut [f64]) => entry_avx2, entry_portable;
/// }
/// #[inline(always)]
/// fn entry_portable(&mut self, out: &mut [f64]) { … }
/// ```
///
/// expands to the entry point `entry`, which calls `entry_avx2` when [`avx2_available`] and
/// `entry_portable` otherwise, and to `entry_avx2`, a `#[target_feature(enable = "avx2")]`
/// function whose body is the call of `entry_portable` (which must be `#[inline(always)]`,
/// so that its body is compiled again with AVX2). The receiver may be `self`, `&self`,
/// `&mut self` or none (a free function); parameters are `name: Type`.
///
/// This is the crate's one `unsafe` (see the module documentation): calling a
/// `#[target_feature]` function is `unsafe` because its precondition is the CPU feature.
/// The call is made only right after [`avx2_available`] returned `true`, which implies the
/// CPU has AVX2, and the function's body is safe code.
macro_rules! avx2_dispatch {
    (@emit [$($m:meta)*] $vis:vis $name:ident [$($sig:tt)*] [$($ret:ty)?]
        $avx2:ident $portable:ident [$($arg:ident),*] [$($recv:tt)*]) => {
        $(#[$m])*
        $vis fn $name($($sig)*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            if $crate::simd::avx2_available() {
                // SAFETY: the wrapper's only precondition is AVX2 support, which
                // `avx2_available` has just confirmed; its body is safe code
                // (`metaheuristics::simd::avx2_dispatch`).
                #[allow(unsafe_code)]
                return unsafe { $($recv)* $avx2($($arg),*) };
            }
            $($recv)* $portable($($arg),*)
        }

        #[doc = concat!("[`", stringify!($portable), "`] compiled with AVX2 (`avx2_dispatch!`).")]
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2")]
        fn $avx2($($sig)*) $(-> $ret)? {
            $($recv)* $portable($($arg),*)
        }
    };
    ($(#[$m:meta])* $vis:vis fn $name:ident(&mut $s:ident $(, $a:ident : $t:ty)* $(,)?)
        $(-> $ret:ty)? => $avx2:ident, $portable:ident;) => {
        $crate::simd::avx2_dispatch!(@emit [$($m)*] $vis $name [&mut $s $(, $a: $t)*] [$($ret)?]
            $avx2 $portable [$($a),*] [$s.]);
    };
    ($(#[$m:meta])* $vis:vis fn $name:ident(&$s:ident $(, $a:ident : $t:ty)* $(,)?)
        $(-> $ret:ty)? => $avx2:ident, $portable:ident;) => {
        $crate::simd::avx2_dispatch!(@emit [$($m)*] $vis $name [&$s $(, $a: $t)*] [$($ret)?]
            $avx2 $portable [$($a),*] [$s.]);
    };
    ($(#[$m:meta])* $vis:vis fn $name:ident($($a:ident : $t:ty),* $(,)?)
        $(-> $ret:ty)? => $avx2:ident, $portable:ident;) => {
        $crate::simd::avx2_dispatch!(@emit [$($m)*] $vis $name [$($a: $t),*] [$($ret)?]
            $avx2 $portable [$($a),*] []);
    };
    ($(#[$m:meta])* $vis:vis fn $name:ident($s:ident $(, $a:ident : $t:ty)* $(,)?)
        $(-> $ret:ty)? => $avx2:ident, $portable:ident;) => {
        $crate::simd::avx2_dispatch!(@emit [$($m)*] $vis $name [$s $(, $a: $t)*] [$($ret)?]
            $avx2 $portable [$($a),*] [$s.]);
    };
}
pub(crate) use avx2_dispatch;
