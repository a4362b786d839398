//! auvlab's lane type and its run-time CPU dispatch.
//!
//! * [`Real`]: the scalar type of the code that simulates closed loops. `f64` is one run;
//!   [`F64x4`] is four independent runs in the lanes of one value, every operation applied
//!   lane by lane. The model, the integrator and the ANS controller are written once over
//!   `T: Real`; the one-run path is that code at `T = f64`, so a lane computes exactly what
//!   the one run computes: the same IEEE operations in the same order (Rust never contracts
//!   `a * b + c` into a fused multiply-add, and only AVX2, not FMA, is ever enabled).
//!   Branches become masks ([`Real::select`]); the few library functions a step needs
//!   (`atan2`, `asin`) are called lane by lane with [`Real::map`], so they are the same calls.
//! * [`avx2_dispatch!`]: a kernel's portable function compiled a second time with AVX2 and
//!   chosen at run time. The workspace builds for baseline x86-64 (SSE2: two `f64` per
//!   instruction), so its binaries run on every x86-64 CPU; inside an AVX2 build of a kernel
//!   an [`F64x4`] operation is one 256-bit instruction.
//!
//! Why not simba's `WideF64x4` (nalgebra's own SIMD scalar, the one rapier uses): `wide`
//! picks its `f64x4` implementation when it is compiled (`#[cfg(target_feature = "avx")]`),
//! so in a baseline build it is two SSE2 halves even inside a `#[target_feature(enable =
//! "avx2")]` function, and run-time dispatch gains nothing; and `SimdRealField` asks for the
//! whole transcendental surface (`sin`, `atan2`, …) that our kernels do not use and whose
//! bits would have to match `f64`'s. [`F64x4`] is a plain `[f64; 4]` with element-wise
//! `#[inline(always)]` operations: LLVM packs them into SSE2 pairs at baseline and into
//! single AVX instructions in an AVX2 build. It implements `num_traits::{Zero, One}`, so
//! nalgebra's static matrices and their products (`Matrix3<F64x4>`, `SVector<F64x4, 13>`)
//! take it as their scalar, with the same summation order as for `f64`.
//!
//! # Run-time dispatch
//!
//! Each dispatched kernel is an `#[inline(always)]` portable function and one
//! [`avx2_dispatch!`] invocation, which defines the entry point and a
//! `#[target_feature(enable = "avx2")]` wrapper that calls the portable function (so its
//! body is compiled again with AVX2); the entry point calls the wrapper when
//! [`avx2_available`], the portable function otherwise. Calling the wrapper is the
//! workspace's only `unsafe`, written once in the macro with its SAFETY argument. A
//! generic "run this closure with AVX2" helper does not work: the closure is not inlined
//! into the AVX2 function and runs at baseline (`docs/metaheuristics.md` §6).
//!
//! **Results do not depend on the path.** The kernels are integer arithmetic, exact
//! conversions, IEEE additions, subtractions, multiplications, divisions and square roots
//! in a fixed order, and calls of the same library functions: each lane computes the same
//! correctly rounded values as the portable code. Tests compare both paths bit for bit
//! (`docs/testing.md`); [`force_portable`] switches the whole process to the portable path.

pub use auvlab_fastmath::{F64x4, Mask, Mask4, Real};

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
#[macro_export]
macro_rules! avx2_dispatch {
    (@emit [$($m:meta)*] $vis:vis $name:ident [$($sig:tt)*] [$($ret:ty)?]
        $avx2:ident $portable:ident [$($arg:ident),*] [$($recv:tt)*]) => {
        $(#[$m])*
        $vis fn $name($($sig)*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            if $crate::avx2_available() {
                // SAFETY: the wrapper's only precondition is AVX2 support, which
                // `avx2_available` has just confirmed; its body is safe code
                // (`auvlab_simd::avx2_dispatch`).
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
        $crate::avx2_dispatch!(@emit [$($m)*] $vis $name [&mut $s $(, $a: $t)*] [$($ret)?]
            $avx2 $portable [$($a),*] [$s.]);
    };
    ($(#[$m:meta])* $vis:vis fn $name:ident(&$s:ident $(, $a:ident : $t:ty)* $(,)?)
        $(-> $ret:ty)? => $avx2:ident, $portable:ident;) => {
        $crate::avx2_dispatch!(@emit [$($m)*] $vis $name [&$s $(, $a: $t)*] [$($ret)?]
            $avx2 $portable [$($a),*] [$s.]);
    };
    ($(#[$m:meta])* $vis:vis fn $name:ident($($a:ident : $t:ty),* $(,)?)
        $(-> $ret:ty)? => $avx2:ident, $portable:ident;) => {
        $crate::avx2_dispatch!(@emit [$($m)*] $vis $name [$($a: $t),*] [$($ret)?]
            $avx2 $portable [$($a),*] []);
    };
    ($(#[$m:meta])* $vis:vis fn $name:ident($s:ident $(, $a:ident : $t:ty)* $(,)?)
        $(-> $ret:ty)? => $avx2:ident, $portable:ident;) => {
        $crate::avx2_dispatch!(@emit [$($m)*] $vis $name [$s $(, $a: $t)*] [$($ret)?]
            $avx2 $portable [$($a),*] [$s.]);
    };
}
