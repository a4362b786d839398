//! A fuzzy partition of one input, validated to cover its declared range.

use super::{COVERAGE_SAMPLES, COVERAGE_THRESHOLD, MAX_SETS, Shape, fuzzy_err, gaussian, triangle};
use crate::BaselineError;
use auvlab_simd::{Mask as _, Real};

/// Conventional names of a partition of `n` sets (NB, NS, ZE, PS, PB for 5; NB … PB for 7;
/// `A0`, `A1`, … otherwise).
pub fn default_set_names(n: usize) -> Vec<String> {
    let named: &[&str] = match n {
        1 => &["ZE"],
        3 => &["N", "ZE", "P"],
        5 => &["NB", "NS", "ZE", "PS", "PB"],
        7 => &["NB", "NM", "NS", "ZE", "PS", "PM", "PB"],
        _ => &[],
    };
    if named.is_empty() {
        (0..n).map(|k| format!("A{k}")).collect()
    } else {
        named.iter().map(|s| s.to_string()).collect()
    }
}

/// A fuzzy partition of one input: up to [`MAX_SETS`] named sets of one [`Shape`] and the
/// input range they must cover (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Partition {
    input: String,
    shape: Shape,
    n: usize,
    centres: [f64; MAX_SETS],
    widths: [f64; MAX_SETS],
    lo: f64,
    hi: f64,
    names: Vec<String>,
}

impl Partition {
    /// A partition of input `input` (the name used in error messages) with sets of `shape`
    /// at `centres` with `widths`, named `names` (None: [`default_set_names`]), covering
    /// `range` = (lo, hi). Errors ([`BaselineError::Fuzzy`]) name the part at fault:
    /// `{input}.centres`, `{input}.widths[k]`, `{input}.range`, `{input}.names`.
    pub fn new(
        input: &str,
        shape: Shape,
        centres: &[f64],
        widths: &[f64],
        range: (f64, f64),
        names: Option<&[&str]>,
    ) -> Result<Self, BaselineError> {
        let n = centres.len();
        if n == 0 {
            return Err(fuzzy_err(
                format!("{input}.centres"),
                "a partition needs at least one set",
            ));
        }
        if n > MAX_SETS {
            return Err(fuzzy_err(
                format!("{input}.centres"),
                format!("{n} sets; at most {MAX_SETS} are supported"),
            ));
        }
        if widths.len() != n {
            return Err(fuzzy_err(
                format!("{input}.widths"),
                format!("{} widths for {n} sets", widths.len()),
            ));
        }
        for (k, &c) in centres.iter().enumerate() {
            if !c.is_finite() {
                return Err(fuzzy_err(
                    format!("{input}.centres[{k}]"),
                    format!("centre {c} is not finite"),
                ));
            }
            if k > 0 && c <= centres[k - 1] {
                return Err(fuzzy_err(
                    format!("{input}.centres[{k}]"),
                    format!(
                        "centres must be strictly increasing ({} then {c})",
                        centres[k - 1]
                    ),
                ));
            }
        }
        for (k, &w) in widths.iter().enumerate() {
            if !(w.is_finite() && w > 0.0) {
                return Err(fuzzy_err(
                    format!("{input}.widths[{k}]"),
                    format!("width {w} must be finite and > 0"),
                ));
            }
        }
        let (lo, hi) = range;
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(fuzzy_err(
                format!("{input}.range"),
                format!("range [{lo}, {hi}] must be finite with lo < hi"),
            ));
        }
        let names: Vec<String> = match names {
            None => default_set_names(n),
            Some(v) => {
                if v.len() != n {
                    return Err(fuzzy_err(
                        format!("{input}.names"),
                        format!("{} names for {n} sets", v.len()),
                    ));
                }
                for (k, name) in v.iter().enumerate() {
                    if v[..k].contains(name) {
                        return Err(fuzzy_err(
                            format!("{input}.names[{k}]"),
                            format!("set name `{name}` is used twice"),
                        ));
                    }
                }
                v.iter().map(|s| s.to_string()).collect()
            }
        };
        let mut p = Self {
            input: input.to_string(),
            shape,
            n,
            centres: [0.0; MAX_SETS],
            widths: [1.0; MAX_SETS],
            lo,
            hi,
            names,
        };
        p.centres[..n].copy_from_slice(centres);
        p.widths[..n].copy_from_slice(widths);
        let (min, at) = p.min_coverage();
        if min < COVERAGE_THRESHOLD {
            return Err(fuzzy_err(
                format!("{input}.range"),
                format!(
                    "the sets do not cover the input range [{lo}, {hi}]: total membership \
                     {min:.3e} at x = {at:.4} is below the threshold {COVERAGE_THRESHOLD}"
                ),
            ));
        }
        Ok(p)
    }

    /// `n` sets of `shape` with centres evenly spaced on [lo, hi] (the declared range) and
    /// width `width` (Gaussian σ); for [`Shape::Triangular`], `width` = None gives the half
    /// base equal to the spacing (a partition of unity).
    pub fn uniform(
        input: &str,
        shape: Shape,
        n: usize,
        (lo, hi): (f64, f64),
        width: Option<f64>,
    ) -> Result<Self, BaselineError> {
        let spacing = if n > 1 {
            (hi - lo) / (n - 1) as f64
        } else {
            hi - lo
        };
        let centres: Vec<f64> = (0..n)
            .map(|k| {
                if n > 1 {
                    lo + spacing * k as f64
                } else {
                    0.5 * (lo + hi)
                }
            })
            .collect();
        let w = width.unwrap_or(spacing);
        Self::new(input, shape, &centres, &vec![w; n], (lo, hi), None)
    }

    /// The same sets with another declared range (checked for coverage again).
    pub fn with_range(&self, range: (f64, f64)) -> Result<Self, BaselineError> {
        let names: Vec<&str> = self.names.iter().map(String::as_str).collect();
        Self::new(
            &self.input,
            self.shape,
            self.centres(),
            self.widths(),
            range,
            Some(&names),
        )
    }

    /// The input's name.
    pub fn input(&self) -> &str {
        &self.input
    }

    /// Number of sets.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always `false` (a partition has at least one set).
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The shape.
    pub fn shape(&self) -> Shape {
        self.shape
    }

    /// The centres.
    pub fn centres(&self) -> &[f64] {
        &self.centres[..self.n]
    }

    /// The widths.
    pub fn widths(&self) -> &[f64] {
        &self.widths[..self.n]
    }

    /// The declared input range (lo, hi).
    pub fn range(&self) -> (f64, f64) {
        (self.lo, self.hi)
    }

    /// The set names.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Index of the set called `name`.
    pub fn set_index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Memberships μₖ(x) of every set (entries ≥ [`Partition::len`] are 0), lane by lane.
    /// `x` is clamped to the declared range first.
    #[inline(always)]
    pub fn memberships<T: Real>(&self, x: T) -> [T; MAX_SETS] {
        let x = x.clamp(self.lo, self.hi);
        let mut mu = [T::zero(); MAX_SETS];
        let last = self.n - 1;
        for (k, m) in mu.iter_mut().enumerate().take(self.n) {
            let (c, w) = (self.centres[k], self.widths[k]);
            *m = match self.shape {
                Shape::Gaussian => gaussian(x, c, w),
                Shape::Triangular => {
                    // The shoulders: 1 left of the first centre and right of the last.
                    let c = T::splat(c);
                    let left = if k == 0 {
                        x.le(c)
                    } else {
                        T::Mask::splat(false)
                    };
                    let right = if k == last {
                        x.ge(c)
                    } else {
                        T::Mask::splat(false)
                    };
                    T::select(left | right, T::one(), triangle(x, self.centres[k], w))
                }
            };
        }
        mu
    }

    /// The smallest total membership over the declared range and where it occurs (sampled
    /// at [`COVERAGE_SAMPLES`] + 1 evenly spaced points, the centres and the midpoints).
    pub fn min_coverage(&self) -> (f64, f64) {
        let total = |x: f64| self.memberships(x)[..self.n].iter().sum::<f64>();
        let (lo, hi) = (self.lo, self.hi);
        let mut worst = (f64::INFINITY, lo);
        let mut check = |x: f64| {
            if (lo..=hi).contains(&x) {
                let t = total(x);
                if t.is_nan() || t < worst.0 {
                    worst = (t, x);
                }
            }
        };
        for i in 0..=COVERAGE_SAMPLES {
            check(lo + (hi - lo) * i as f64 / COVERAGE_SAMPLES as f64);
        }
        for k in 0..self.n {
            check(self.centres[k]);
            if k + 1 < self.n {
                check(0.5 * (self.centres[k] + self.centres[k + 1]));
            }
        }
        worst
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_partitions_are_rejected_with_the_part_named() {
        let err = |r: Result<Partition, BaselineError>| match r.unwrap_err() {
            BaselineError::Fuzzy { field, message } => format!("{field}: {message}"),
            e => panic!("unexpected {e}"),
        };
        let g = Shape::Gaussian;
        let e = err(Partition::new("e", g, &[], &[], (-1.0, 1.0), None));
        assert!(
            e.starts_with("e.centres") && e.contains("at least one"),
            "{e}"
        );
        let e = err(Partition::new(
            "e",
            g,
            &[0.0, -1.0],
            &[0.5, 0.5],
            (-1.0, 1.0),
            None,
        ));
        assert!(
            e.starts_with("e.centres[1]") && e.contains("increasing"),
            "{e}"
        );
        let e = err(Partition::new(
            "e",
            g,
            &[0.0, f64::NAN],
            &[0.5, 0.5],
            (-1.0, 1.0),
            None,
        ));
        assert!(e.starts_with("e.centres[1]"), "{e}");
        for w in [0.0, -0.3, f64::INFINITY, f64::NAN] {
            let e = err(Partition::new(
                "e",
                g,
                &[-1.0, 1.0],
                &[0.5, w],
                (-1.0, 1.0),
                None,
            ));
            assert!(e.starts_with("e.widths[1]") && e.contains("> 0"), "{e}");
        }
        // Narrow Gaussians leave gaps between their centres: not a cover.
        let e = err(Partition::uniform("e", g, 5, (-1.0, 1.0), Some(0.05)));
        assert!(e.starts_with("e.range") && e.contains("cover"), "{e}");
        // Wide enough sets, but a declared range far beyond the outer centres.
        let p = Partition::uniform("e", g, 5, (-1.0, 1.0), Some(0.35)).unwrap();
        let e = err(p.with_range((-3.0, 3.0)));
        assert!(e.starts_with("e.range") && e.contains("[-3, 3]"), "{e}");
        // Triangles narrower than the spacing leave gaps too.
        let e = err(Partition::new(
            "s",
            Shape::Triangular,
            &[-1.0, 0.0, 1.0],
            &[0.4, 0.4, 0.4],
            (-1.0, 1.0),
            None,
        ));
        assert!(e.starts_with("s.range"), "{e}");
        // The standard-form ANFSMC partition covers ±1.5 (0.36 at the edge).
        assert!(p.with_range((-1.5, 1.5)).is_ok());
    }

    /// A partition of `n` sets of `shape` on centres spread over [lo, hi] (the gaps drawn
    /// from `gaps`), each width `spread` times its spacing: from clear gaps (rejected) to
    /// wide overlaps (accepted).
    fn drawn(
        shape: Shape,
        gaps: &[f64],
        spread: f64,
        (lo, hi): (f64, f64),
    ) -> Result<Partition, BaselineError> {
        let total: f64 = gaps.iter().sum();
        let mut centres = Vec::with_capacity(gaps.len());
        let mut at = lo;
        for g in gaps {
            centres.push(at);
            at += (hi - lo) * g / total;
        }
        let spacing = (hi - lo) / gaps.len().max(2) as f64;
        let widths: Vec<f64> = centres.iter().map(|_| spread * spacing).collect();
        Partition::new("x", shape, &centres, &widths, (lo, hi), None)
    }

    proptest::proptest! {
        /// A partition that passes validation covers its whole declared range, not only
        /// the points the validation samples: Σₖ μₖ(x) ≥ COVERAGE_THRESHOLD everywhere.
        #[test]
        fn a_validated_partition_covers_its_range(
            triangular in proptest::bool::ANY,
            gaps in proptest::collection::vec(0.2f64..1.0, 1..=MAX_SETS),
            spread in 0.3f64..3.0,
            lo in -5.0f64..0.0,
            len in 0.1f64..10.0,
            ts in proptest::collection::vec(0.0f64..=1.0, 64),
        ) {
            let shape = if triangular { Shape::Triangular } else { Shape::Gaussian };
            let range = (lo, lo + len);
            if let Ok(p) = drawn(shape, &gaps, spread, range) {
                for t in ts {
                    let x = range.0 + t * len;
                    let total: f64 = p.memberships(x)[..p.len()].iter().sum();
                    proptest::prop_assert!(
                        total >= COVERAGE_THRESHOLD,
                        "total membership {total} at x = {x} in {range:?}"
                    );
                }
            }
        }
    }
}
