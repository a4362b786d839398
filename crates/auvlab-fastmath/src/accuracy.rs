//! The accuracy harness every kernel's test uses: a seeded sampler over a kernel's documented
//! range (uniform and log-uniform, subnormals included), the range's edge points, and the
//! worst absolute, relative and ulp errors against a reference function.
//!
//! Test support, not used by the kernels; public so that the tests of the crates that use
//! the kernels (and their own fast paths) draw arguments the same way.
//!
//! ```
//! use auvlab_fastmath::accuracy::{Domain, measure};
//! use auvlab_fastmath::{EXP_ARG_MIN, exp_nonpositive};
//! let stats = measure(Domain::new(EXP_ARG_MIN, 0.0), 1, 10_000, exp_nonpositive, f64::exp);
//! assert!(stats.max_rel <= 2.3e-16, "{stats}");
//! ```

use std::fmt;

/// A seeded SplitMix64 generator (Steele, Lea & Flood, *Fast splittable pseudorandom number
/// generators*, OOPSLA 2014): small, fast, and the same sequence on every platform.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Sampler {
    state: u64,
}

impl Sampler {
    /// A generator started from `seed`.
    pub const fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A uniform double in [0, 1) (53 random bits).
    #[inline]
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform double in [lo, hi) (lo + (hi − lo)·u).
    #[inline]
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// A uniform double in [−1, 1).
    #[inline]
    pub fn signed_unit(&mut self) -> f64 {
        self.uniform(-1.0, 1.0)
    }

    /// A double in [lo, hi] (finite, lo ≤ hi) that covers the whole range: with probability
    /// ½ uniform on [lo, hi), otherwise with a binary exponent uniform from the subnormals up
    /// to the range's largest magnitude (every binade equally likely, random mantissa) and a
    /// sign the range allows. Uniform sampling alone would almost never draw |x| < 1e-3 from
    /// [−1e5, 1e5].
    pub fn spread(&mut self, lo: f64, hi: f64) -> f64 {
        debug_assert!(lo.is_finite() && hi.is_finite() && lo <= hi);
        if self.next_u64() & 1 == 0 {
            return self.uniform(lo, hi).clamp(lo, hi);
        }
        let max = lo.abs().max(hi.abs());
        let top = max.to_bits() >> 52 & 0x7ff;
        loop {
            let bits = self.next_u64();
            let exponent = (bits >> 52) % (top + 1);
            let magnitude = f64::from_bits(exponent << 52 | (bits & ((1u64 << 52) - 1)));
            let negative = if lo >= 0.0 {
                false
            } else if hi <= 0.0 {
                true
            } else {
                bits & (1 << 63) != 0
            };
            let x = if negative { -magnitude } else { magnitude };
            if (lo..=hi).contains(&x) {
                return x;
            }
        }
    }
}

/// The distance between two doubles in units in the last place: the number of representable
/// doubles from one to the other (0 for equal values, +0 and −0 included). u64::MAX when
/// exactly one of them is NaN, 0 when both are.
pub fn ulp_distance(a: f64, b: f64) -> u64 {
    match (a.is_nan(), b.is_nan()) {
        (true, true) => return 0,
        (true, false) | (false, true) => return u64::MAX,
        _ => {}
    }
    // Map the sign-magnitude bit patterns onto one monotonic integer line.
    let ordered = |x: f64| {
        let b = x.to_bits() as i64;
        if b < 0 { i64::MIN - b } else { b }
    };
    (i128::from(ordered(a)) - i128::from(ordered(b))).unsigned_abs() as u64
}

/// The edge points of [lo, hi] that every kernel's test evaluates besides its samples: the
/// range ends, ±0, the smallest subnormal, the smallest normal and 1 (each sign the range
/// allows).
pub fn edge_points(lo: f64, hi: f64) -> Vec<f64> {
    let small = [0.0, f64::from_bits(1), f64::MIN_POSITIVE, 1.0];
    let mut v = vec![lo, hi];
    for s in small {
        for x in [s, -s] {
            if (lo..=hi).contains(&x) {
                v.push(x);
            }
        }
    }
    v
}

/// The worst errors of a kernel against a reference, with the arguments where they occur.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorStats {
    /// Arguments evaluated.
    pub samples: usize,
    /// Largest |got − want|.
    pub max_abs: f64,
    /// The argument of `max_abs`.
    pub max_abs_at: f64,
    /// Largest |got − want| / |want| (want ≠ 0; a non-zero result where 0 is wanted counts
    /// as infinite).
    pub max_rel: f64,
    /// The argument of `max_rel`.
    pub max_rel_at: f64,
    /// Largest [`ulp_distance`].
    pub max_ulp: u64,
    /// The argument of `max_ulp`.
    pub max_ulp_at: f64,
    /// Relative and ulp errors are recorded where |want| ≥ `rel_floor`.
    pub rel_floor: f64,
}

impl Default for ErrorStats {
    fn default() -> Self {
        Self::with_rel_floor(0.0)
    }
}

impl ErrorStats {
    /// No evaluation yet; relative and ulp errors will be recorded where |want| ≥ `rel_floor`.
    pub fn with_rel_floor(rel_floor: f64) -> Self {
        Self {
            samples: 0,
            max_abs: 0.0,
            max_abs_at: f64::NAN,
            max_rel: 0.0,
            max_rel_at: f64::NAN,
            max_ulp: 0,
            max_ulp_at: f64::NAN,
            rel_floor,
        }
    }

    /// Records one evaluation at `x`. A NaN where a number is wanted (or the reverse) counts
    /// as an infinite error; NaN where NaN is wanted as none.
    pub fn record(&mut self, x: f64, got: f64, want: f64) {
        self.samples += 1;
        let (abs, rel) = match (got.is_nan(), want.is_nan()) {
            (true, true) => (0.0, 0.0),
            (false, false) if got == want => (0.0, 0.0),
            (false, false) => {
                let abs = (got - want).abs();
                let rel = if want == 0.0 {
                    f64::INFINITY
                } else {
                    abs / want.abs()
                };
                (abs, rel)
            }
            _ => (f64::INFINITY, f64::INFINITY),
        };
        let ulp = ulp_distance(got, want);
        if abs > self.max_abs {
            (self.max_abs, self.max_abs_at) = (abs, x);
        }
        if want.abs() < self.rel_floor {
            return;
        }
        if rel > self.max_rel {
            (self.max_rel, self.max_rel_at) = (rel, x);
        }
        if ulp > self.max_ulp {
            (self.max_ulp, self.max_ulp_at) = (ulp, x);
        }
    }
}

impl fmt::Display for ErrorStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} arguments: abs {:e} (x = {:e}), rel {:e} (x = {:e}), {} ulp (x = {:e})",
            self.samples,
            self.max_abs,
            self.max_abs_at,
            self.max_rel,
            self.max_rel_at,
            self.max_ulp,
            self.max_ulp_at
        )
    }
}

/// A kernel's documented range [lo, hi] and the smallest |reference| at which relative and
/// ulp errors are recorded (0: everywhere). A sine's relative error near its zeros measures
/// how many digits of π the reduction carries, not the kernel; its absolute error is
/// recorded everywhere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Domain {
    /// Smallest argument.
    pub lo: f64,
    /// Largest argument.
    pub hi: f64,
    /// Relative and ulp errors are recorded where |reference| ≥ `rel_floor`.
    pub rel_floor: f64,
}

impl Domain {
    /// [lo, hi], relative and ulp errors recorded everywhere.
    pub const fn new(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            hi,
            rel_floor: 0.0,
        }
    }

    /// The same range, relative and ulp errors recorded where |reference| ≥ `floor`.
    pub const fn with_rel_floor(self, floor: f64) -> Self {
        Self {
            rel_floor: floor,
            ..self
        }
    }
}

/// The errors of `kernel` against `reference` at the [`edge_points`] of the domain and at
/// `samples` arguments drawn by [`Sampler::spread`] from `Sampler::new(seed)`.
pub fn measure(
    domain: Domain,
    seed: u64,
    samples: usize,
    kernel: impl FnMut(f64) -> f64,
    reference: impl FnMut(f64) -> f64,
) -> ErrorStats {
    let mut rng = Sampler::new(seed);
    let draws = (0..samples).map(move |_| rng.spread(domain.lo, domain.hi));
    let points = edge_points(domain.lo, domain.hi).into_iter().chain(draws);
    measure_points(domain, points, kernel, reference)
}

/// The errors of `kernel` against `reference` at the given arguments (adversarial points:
/// the doubles nearest the zeros of a sine, say), under the domain's relative floor.
pub fn measure_points(
    domain: Domain,
    points: impl IntoIterator<Item = f64>,
    mut kernel: impl FnMut(f64) -> f64,
    mut reference: impl FnMut(f64) -> f64,
) -> ErrorStats {
    let mut stats = ErrorStats::with_rel_floor(domain.rel_floor);
    for x in points {
        stats.record(x, kernel(x), reference(x));
    }
    stats
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ulp_distance_counts_representable_doubles() {
        assert_eq!(ulp_distance(1.0, 1.0), 0);
        assert_eq!(ulp_distance(0.0, -0.0), 0);
        assert_eq!(ulp_distance(1.0, 1.0 + f64::EPSILON), 1);
        assert_eq!(ulp_distance(1.0, 1.0 - f64::EPSILON / 2.0), 1);
        assert_eq!(ulp_distance(f64::from_bits(1), -f64::from_bits(1)), 2);
        assert_eq!(ulp_distance(f64::MAX, f64::INFINITY), 1);
        assert_eq!(ulp_distance(f64::NAN, 1.0), u64::MAX);
        assert_eq!(ulp_distance(f64::NAN, f64::NAN), 0);
    }

    #[test]
    fn spread_stays_in_range_and_reaches_the_subnormals() {
        let mut rng = Sampler::new(7);
        let (mut tiny, mut subnormal, mut big) = (0, 0, 0);
        for _ in 0..100_000 {
            let x = rng.spread(-708.0, 0.0);
            assert!((-708.0..=0.0).contains(&x), "{x}");
            tiny += usize::from(x.abs() < 1e-3);
            subnormal += usize::from(x != 0.0 && x.abs() < f64::MIN_POSITIVE);
            big += usize::from(x < -354.0);
        }
        // About ½·(1 − 1/1033) of the log-uniform half is below 1e-3, ½·1/1033 subnormal.
        assert!(
            tiny > 45_000 && subnormal > 20 && big > 20_000,
            "{tiny} {subnormal} {big}"
        );
        let mut a = Sampler::new(3);
        let mut b = Sampler::new(3);
        assert!((0..100).all(|_| a.next_u64() == b.next_u64()));
        assert!((0..1000).all(|_| (0.0..1.0).contains(&a.unit())));
    }

    #[test]
    fn stats_find_the_worst_argument() {
        let d = Domain::new(-1.0, 1.0);
        let s = measure(d, 1, 1000, |x| x + if x > 0.5 { 1e-3 } else { 0.0 }, |x| x);
        assert_eq!(s.samples, 1000 + edge_points(-1.0, 1.0).len());
        assert!(s.max_abs == 1e-3 || (s.max_abs - 1e-3).abs() < 1e-15);
        assert!(s.max_abs_at > 0.5);
        let unit = Domain::new(0.0, 1.0);
        let nan = measure(unit, 1, 10, |_| f64::NAN, |x| x);
        assert_eq!(nan.max_ulp, u64::MAX);
        assert!(nan.max_abs.is_infinite());
        assert_eq!(measure(unit, 1, 10, |x| x, |x| x).max_ulp, 0);
        // Below the floor only the absolute error counts.
        let floored = measure_points(unit.with_rel_floor(0.5), [0.1, 0.9], |x| x * 1.5, |x| x);
        assert_eq!(
            (floored.max_abs, floored.max_abs_at),
            (0.9 * 1.5 - 0.9, 0.9)
        );
        assert_eq!(floored.max_rel_at, 0.9);
    }
}
