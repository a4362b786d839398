//! Branch-free floating-point kernels for auvlab's hot loops, and the one accuracy harness
//! their tests share.
//!
//! Each kernel is straight-line IEEE arithmetic in a fixed order (no FMA, no table, no
//! CPU-feature dispatch), so its result depends only on its argument: never on the CPU, the
//! thread count or the lane of an array a value sits in. Each reduces its argument with the
//! same 1.5·2⁵² rounding, written once in this crate.
//!
//! * [`sin_cos`]: scalar (sin x, cos x), fdlibm's kernels, for attitude trigonometry, and
//!   [`sin_cos_lanes`], the same kernel over any lane type;
//! * [`sin_lanes`] (with [`sin_std_lanes`] beyond its range): sin of a fixed-size array,
//!   for the per-component wave and uncertainty sums;
//! * [`exp2_neg_lanes`]: 2^u, u ≤ 0, of a fixed-size array, for depth attenuation;
//! * [`exp_nonpositive`]: scalar e^x, x ≤ 0, fdlibm's kernel, for Gaussian factors;
//! * [`accuracy`]: the seeded sampler and error statistics every kernel's test uses;
//! * [`Real`]: the lane type (`f64`, or four runs in [`F64x4`]) over which the kernels that
//!   the lane-batched closed loop calls are written once ([`exp_nonpositive`]); the
//!   simulation code re-exports it through `auvlab-simd`.
//!
//! # Accuracy
//!
//! Measured by `tests/accuracy.rs` with [`accuracy::measure`]: the range's edge points and
//! 10⁶ seeded arguments spread over the whole documented range (half uniform, half
//! log-uniform down to the subnormals), against `f64` (the platform's libm) and against the
//! `libm` crate (a port of FreeBSD's msun); the same bounds hold for both and are asserted.
//! The sine rows also cover the doubles nearest every multiple of π/2 in the range and their
//! neighbours. Absolute error is taken everywhere; relative and ulp error where the result
//! is at least 1e-3 in magnitude for a sine or cosine (near the zeros of large arguments
//! the relative error measures the digits of π the reduction carries, not the polynomial:
//! there the absolute error stays below 1e-21 for [`sin_cos`] and below 5e-16 for
//! [`sin_lanes`]) and everywhere for the exponentials.
//!
//! | kernel | range | max abs error | max rel error | max ulp |
//! |---|---|---|---|---|
//! | [`sin_cos`], sine | \|x\| ≤ 1e5 | 1.2e-16 | 2.3e-16 | 1 |
//! | [`sin_cos`], cosine | \|x\| ≤ 1e5 | 1.2e-16 | 2.3e-16 | 1 |
//! | [`sin_lanes`] | \|x\| ≤ 6.5e6 | 5.6e-16 | 5.6e-16 | 5 |
//! | [`exp_nonpositive`] | [−708, 0] | 1.2e-16 | 2.3e-16 | 1 |
//! | [`exp2_neg_lanes`] | [−1020, 0] | 5.6e-16 | 9.3e-16 | 6 |
//!
//! Behaviour outside the ranges and at NaN, ±∞, ±0 and subnormals is given in each
//! kernel's documentation and asserted by the same test file.
//!
//! # Where a fast kernel may be used
//!
//! A kernel here replaces a `std` call only in a loop that a benchmark shows to be hot, only
//! within its documented range (the caller checks the range, or the kernel falls back to
//! `std`), and only where a test pins the caller's result to a plainly written `std`
//! version. One quantity is computed by one function everywhere it is computed, so that two
//! controllers or a controller and its reference do not differ at rounding. The plain
//! versions that document a model stay on `std` (the vehicle's explicit force sums, test
//! oracles). See `docs/fastmath.md` for the callers.
//!
//! The one fast kernel outside this crate is `metaheuristics::benchmarks::cos_2pi` (cos 2πx
//! for the benchmark functions, with its own copy of the 1.5·2⁵² rounding): the optimiser
//! crate stands apart from the simulation and reaches this crate only through the dispatch
//! leaf `auvlab-simd`.
pub mod accuracy;
mod exp;
mod lanes;
mod real;
mod sin_cos;

pub use exp::{EXP_ARG_MIN, exp_nonpositive};
pub use lanes::{EXP2_ARG_MIN, SIN_LANES_ARG_MAX, exp2_neg_lanes, sin_lanes, sin_std_lanes};
pub use real::{F64x4, Mask, Mask4, Real};
pub use sin_cos::{SIN_COS_ARG_MAX, sin_cos, sin_cos_lanes};

/// 1.5·2⁵²: for |y| < 2⁵¹, y + 1.5·2⁵² is rounded (to nearest, ties to even) to an integer n,
/// held in two's complement in the low mantissa bits of the sum, and (y + 1.5·2⁵²) − 1.5·2⁵²
/// is n exactly.
const ROUND: f64 = 6_755_399_441_055_744.0;

/// (n, bits) for n = round(y), |y| < 2⁵¹: n as a double and the bit pattern of y + 1.5·2⁵²,
/// whose low bits hold n in two's complement. The reduction step of every kernel here.
#[inline(always)]
fn round_to_int(y: f64) -> (f64, u64) {
    let t = y + ROUND;
    (t - ROUND, t.to_bits())
}
