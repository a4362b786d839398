//! Fuzzy machinery shared by the two fuzzy sliding-mode baselines (ANFSGA and ANFSMC,
//! `docs/baselines.md#shared-fuzzy-machinery-baselinesfuzzy`), written once:
//!
//! * membership functions: Gaussian, μ(x) = exp(−(x − c)²/(2w²)), and triangular,
//!   μ(x) = max(0, 1 − |x − c|/w), whose outermost sets are *shoulders* (membership 1 beyond
//!   their centre: the switching partition is "saturated beyond ±1");
//! * a [`Partition`] of one input: named sets, validated (non-empty, finite strictly
//!   increasing centres, finite widths > 0) and required to **cover** its declared input range:
//!   at every point of the range the total membership Σₖ μₖ(x) is at least
//!   [`COVERAGE_THRESHOLD`]. An input outside the range is clamped to it before evaluation
//!   (the controller's inputs saturate at the edge of the partition), so a validated
//!   partition never produces an all-zero firing;
//! * a [`RuleBase`] over one or two inputs: rules "IF x₁ is A AND x₂ is B THEN y = θ" with
//!   singleton consequents, product t-norm, and **centre-average defuzzification**
//!   y = Σᵣ θᵣ ξᵣ with normalised firing strengths ξᵣ = μᵣ / Σₚ μₚ (Wang & Mendel 1992; Wang
//!   1994, *Adaptive Fuzzy Systems and Control*, ch. 9). An adaptive controller keeps its own
//!   consequent vector θ and uses [`RuleBase::firing`] (ξ) for both the output and the
//!   gradient of the adaptation law;
//! * the single-input switching rule base of ANFSGA ([`switching_rule_base`]), which equals
//!   sat(x) exactly (tested on a dense grid).
//!
//! Nothing here allocates after construction: memberships and firing strengths live in
//! fixed-size arrays of capacity [`MAX_SETS`] sets per input and [`MAX_RULES`] rules.

use crate::BaselineError;

/// Largest number of sets in one partition (the 7 sets NB … PB of the switching rule base).
pub const MAX_SETS: usize = 7;
/// Largest number of inputs of a rule base.
pub const MAX_INPUTS: usize = 2;
/// Largest number of rules (a full 7 × 7 grid).
pub const MAX_RULES: usize = MAX_SETS * MAX_SETS;
/// Coverage threshold ε: a partition must give every point of its declared range a total
/// membership Σₖ μₖ(x) ≥ ε, and a rule base every point of its input box a total firing
/// Σᵣ μᵣ(x) ≥ ε^D (D inputs). ε = 0.25 admits the standard-form partitions (the 5 Gaussians of
/// width
/// 0.35 on centres {−1, …, 1} give 0.36 at ±1.5, the edge of the ANFSMC input range) and
/// rejects partitions with gaps, where the normalisation ξ = μ/Σμ would divide by almost
/// nothing and the output jump between distant consequents.
pub const COVERAGE_THRESHOLD: f64 = 0.25;
/// Points (plus the centres and the midpoints between centres) at which coverage is checked.
const COVERAGE_SAMPLES: usize = 2000;
/// Grid points per input at which a rule base's coverage is checked.
const RULE_COVERAGE_SAMPLES: usize = 201;

/// The shape of every membership function of a partition.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// μ(x) = exp(−(x − c)²/(2w²)) with w the set's width (standard deviation).
    Gaussian,
    /// μ(x) = max(0, 1 − |x − c|/w) with w the half base; the first and last sets are
    /// shoulders (μ = 1 left of the first centre and right of the last).
    Triangular,
}

/// Gaussian membership exp(−(x − c)²/(2σ²)).
#[inline(always)]
pub fn gaussian(x: f64, centre: f64, sigma: f64) -> f64 {
    let d = (x - centre) / sigma;
    (-0.5 * d * d).exp()
}

/// Triangular membership max(0, 1 − |x − c|/w).
#[inline(always)]
pub fn triangle(x: f64, centre: f64, half_width: f64) -> f64 {
    (1.0 - (x - centre).abs() / half_width).max(0.0)
}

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

fn fuzzy_err(field: impl Into<String>, message: impl Into<String>) -> BaselineError {
    BaselineError::Fuzzy {
        field: field.into(),
        message: message.into(),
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

    /// Memberships μₖ(x) of every set (entries ≥ [`Partition::len`] are 0). `x` is clamped
    /// to the declared range first.
    #[inline]
    pub fn memberships(&self, x: f64) -> [f64; MAX_SETS] {
        let x = x.clamp(self.lo, self.hi);
        let mut mu = [0.0; MAX_SETS];
        let last = self.n - 1;
        for (k, m) in mu.iter_mut().enumerate().take(self.n) {
            let (c, w) = (self.centres[k], self.widths[k]);
            *m = match self.shape {
                Shape::Gaussian => gaussian(x, c, w),
                Shape::Triangular => {
                    if (k == 0 && x <= c) || (k == last && x >= c) {
                        1.0
                    } else {
                        triangle(x, c, w)
                    }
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

/// One rule as written by a user: the set of each input by name, and the singleton
/// consequent. "IF x₁ is `sets[0]` AND x₂ is `sets[1]` THEN y = `consequent`".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rule<'a, const D: usize> {
    /// The antecedent set of each input, by name.
    pub sets: [&'a str; D],
    /// The singleton consequent.
    pub consequent: f64,
}

/// Normalised firing strengths ξᵣ of one evaluation (entries ≥ `len` are 0), on the stack.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Firing {
    /// ξᵣ = μᵣ/Σμ, summing to 1 over the rules.
    pub xi: [f64; MAX_RULES],
    /// Number of rules.
    pub len: usize,
}

impl Firing {
    /// The rules' strengths as a slice.
    pub fn as_slice(&self) -> &[f64] {
        &self.xi[..self.len]
    }

    /// Centre-average defuzzification θᵀξ with consequents `theta` (the first `len` used).
    #[inline]
    pub fn weighted(&self, theta: &[f64; MAX_RULES]) -> f64 {
        theta[..self.len]
            .iter()
            .zip(&self.xi[..self.len])
            .map(|(t, x)| t * x)
            .sum()
    }
}

/// A rule base over `D` ∈ {1, 2} inputs: product t-norm, singleton consequents,
/// centre-average defuzzification (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct RuleBase<const D: usize> {
    inputs: [Partition; D],
    n_rules: usize,
    antecedents: [[u8; D]; MAX_RULES],
    consequents: [f64; MAX_RULES],
}

impl<const D: usize> RuleBase<D> {
    /// A rule base on `inputs` with the given rules. Errors name the part at fault:
    /// `rule_base` (no rule, too many, or an input box left uncovered by the rules),
    /// `rules[i]` (a set name that the input's partition does not have, a repeated
    /// antecedent, a non-finite consequent).
    pub fn new(inputs: [Partition; D], rules: &[Rule<'_, D>]) -> Result<Self, BaselineError> {
        if D == 0 || D > MAX_INPUTS {
            return Err(fuzzy_err(
                "rule_base",
                format!("{D} inputs; a rule base has 1 or {MAX_INPUTS} inputs"),
            ));
        }
        if rules.is_empty() {
            return Err(fuzzy_err("rule_base", "the rule base has no rules"));
        }
        if rules.len() > MAX_RULES {
            return Err(fuzzy_err(
                "rule_base",
                format!("{} rules; at most {MAX_RULES} are supported", rules.len()),
            ));
        }
        let mut antecedents = [[0u8; D]; MAX_RULES];
        let mut consequents = [0.0; MAX_RULES];
        for (i, rule) in rules.iter().enumerate() {
            for d in 0..D {
                let Some(k) = inputs[d].set_index(rule.sets[d]) else {
                    return Err(fuzzy_err(
                        format!("rules[{i}]"),
                        format!(
                            "input `{}` has no set `{}` (its sets are {})",
                            inputs[d].input(),
                            rule.sets[d],
                            inputs[d].names().join(", ")
                        ),
                    ));
                };
                antecedents[i][d] = k as u8;
            }
            if let Some(j) = (0..i).find(|&j| antecedents[j] == antecedents[i]) {
                return Err(fuzzy_err(
                    format!("rules[{i}]"),
                    format!("repeats the antecedent of rules[{j}]"),
                ));
            }
            if !rule.consequent.is_finite() {
                return Err(fuzzy_err(
                    format!("rules[{i}]"),
                    format!("consequent {} is not finite", rule.consequent),
                ));
            }
            consequents[i] = rule.consequent;
        }
        let base = Self {
            inputs,
            n_rules: rules.len(),
            antecedents,
            consequents,
        };
        base.check_coverage()?;
        Ok(base)
    }

    /// The full grid ("product") rule base: one rule per combination of sets, in row-major
    /// order (the last input varies fastest), consequent `consequent(indices)`.
    pub fn grid(
        inputs: [Partition; D],
        consequent: impl Fn([usize; D]) -> f64,
    ) -> Result<Self, BaselineError> {
        let sizes: [usize; D] = std::array::from_fn(|d| inputs[d].len());
        let total: usize = sizes.iter().product();
        let names: Vec<[String; D]> = (0..total)
            .map(|mut flat| {
                let mut idx = [0usize; D];
                for d in (0..D).rev() {
                    idx[d] = flat % sizes[d];
                    flat /= sizes[d];
                }
                std::array::from_fn(|d| inputs[d].names()[idx[d]].clone())
            })
            .collect();
        let rules: Vec<Rule<'_, D>> = names
            .iter()
            .map(|n| {
                let idx: [usize; D] =
                    std::array::from_fn(|d| inputs[d].set_index(&n[d]).unwrap_or(0));
                Rule {
                    sets: std::array::from_fn(|d| n[d].as_str()),
                    consequent: consequent(idx),
                }
            })
            .collect();
        Self::new(inputs.clone(), &rules)
    }

    /// Number of rules.
    pub fn len(&self) -> usize {
        self.n_rules
    }

    /// Always `false` (a rule base has at least one rule).
    pub fn is_empty(&self) -> bool {
        self.n_rules == 0
    }

    /// The input partitions.
    pub fn inputs(&self) -> &[Partition; D] {
        &self.inputs
    }

    /// Set index of each input in rule `r`.
    pub fn antecedent(&self, r: usize) -> [usize; D] {
        self.antecedents[r].map(usize::from)
    }

    /// The consequents the rule base was built with, padded with zeros to [`MAX_RULES`]
    /// (an adaptive controller copies them as its initial θ).
    pub fn consequents(&self) -> &[f64; MAX_RULES] {
        &self.consequents
    }

    /// Unnormalised firing μᵣ(x) = Πₐ μ_{d, set(r, d)}(x_d) (product t-norm) and its sum.
    #[inline]
    fn raw_firing(&self, x: [f64; D]) -> ([f64; MAX_RULES], f64) {
        let mu: [[f64; MAX_SETS]; D] = std::array::from_fn(|d| self.inputs[d].memberships(x[d]));
        let mut w = [0.0; MAX_RULES];
        let mut total = 0.0;
        for r in 0..self.n_rules {
            let mut m = 1.0;
            for d in 0..D {
                m *= mu[d][self.antecedents[r][d] as usize];
            }
            w[r] = m;
            total += m;
        }
        (w, total)
    }

    /// Normalised firing strengths ξ(x) (centre-average defuzzification's weights).
    /// Each input is clamped to its partition's range; a validated rule base then has
    /// Σμ ≥ ε^D, so ξ is finite for every finite input. A non-finite input gives NaN
    /// strengths (the controllers reject non-finite demands).
    #[inline]
    pub fn firing(&self, x: [f64; D]) -> Firing {
        let (mut xi, total) = self.raw_firing(x);
        let inv = 1.0 / total;
        for v in xi.iter_mut().take(self.n_rules) {
            *v *= inv;
        }
        Firing {
            xi,
            len: self.n_rules,
        }
    }

    /// The rule base's output with its own consequents: Σᵣ θᵣ ξᵣ(x).
    #[inline]
    pub fn output(&self, x: [f64; D]) -> f64 {
        self.firing(x).weighted(&self.consequents)
    }

    /// Checks that the rules cover the input box: Σᵣ μᵣ ≥ ε^D on a grid over the ranges.
    fn check_coverage(&self) -> Result<(), BaselineError> {
        // A full grid (every combination present, none repeated) has Σᵣ μᵣ = Πₐ Σₖ μₐₖ ≥ ε^D
        // because every partition covers its range: nothing to sample.
        let combinations: usize = self.inputs.iter().map(Partition::len).product();
        if self.n_rules == combinations {
            return Ok(());
        }
        let n = RULE_COVERAGE_SAMPLES;
        let threshold = COVERAGE_THRESHOLD.powi(D as i32);
        let axis = |d: usize, i: usize| {
            let (lo, hi) = self.inputs[d].range();
            lo + (hi - lo) * i as f64 / (n - 1) as f64
        };
        let total_points = n.pow(D as u32);
        for flat in 0..total_points {
            let mut rest = flat;
            let x: [f64; D] = std::array::from_fn(|d| {
                let i = rest % n;
                rest /= n;
                axis(d, i)
            });
            let (_, total) = self.raw_firing(x);
            if total.is_nan() || total < threshold {
                return Err(fuzzy_err(
                    "rule_base",
                    format!(
                        "the rules leave the inputs near {x:?} uncovered: total firing \
                         {total:.3e} is below {threshold:.3e} (threshold {COVERAGE_THRESHOLD} \
                         per input)"
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The single-input switching rule base of ANFSGA on σ̄ = s/φ: seven uniform
/// triangular sets NB, NM, NS, ZE, PS, PM, PB centred at {−1, −2/3, −1/3, 0, 1/3, 2/3, 1}
/// with half base 1/3 (the outer two saturated beyond ±1), and the rules
/// "IF σ̄ is Xₖ THEN u is Xₖ" with singleton consequents at the same centres.
///
/// The triangles form a partition of unity and the consequents are the centres, so
/// centre-average defuzzification interpolates linearly between them: the output is exactly
/// sat(σ̄) = clamp(σ̄, −1, 1). It is built as a rule base anyway so that nonlinear rule tables
/// can be configured (test `switching_rule_base_is_sat`).
pub fn switching_rule_base() -> RuleBase<1> {
    let p = Partition::uniform("s_over_phi", Shape::Triangular, 7, (-1.0, 1.0), None)
        .expect("the switching partition is valid");
    let centres: Vec<f64> = p.centres().to_vec();
    RuleBase::grid([p], |[k]| centres[k]).expect("the switching rule base is valid")
}

/// The 5 × 5 Gaussian grid of ANFSGA and ANFSMC on two normalised inputs: centres
/// {−1, −0.5, 0, 0.5, 1}, width `sigma`, declared range [−`range`, `range`] on both inputs,
/// consequents `consequent([i, j])`.
pub fn gaussian_grid(
    names: [&str; 2],
    sigma: f64,
    range: f64,
    consequent: impl Fn([usize; 2]) -> f64,
) -> Result<RuleBase<2>, BaselineError> {
    let centres = [-1.0, -0.5, 0.0, 0.5, 1.0];
    let widths = [sigma; 5];
    let make = |name: &str| {
        Partition::new(
            name,
            Shape::Gaussian,
            &centres,
            &widths,
            (-range, range),
            None,
        )
    };
    RuleBase::grid([make(names[0])?, make(names[1])?], consequent)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sat(x: f64) -> f64 {
        x.clamp(-1.0, 1.0)
    }

    #[test]
    fn switching_rule_base_is_sat() {
        let rb = switching_rule_base();
        assert_eq!(rb.len(), 7);
        let n = 60_001;
        let mut worst: f64 = 0.0;
        for i in 0..n {
            let x = -3.0 + 6.0 * i as f64 / (n - 1) as f64;
            let y = rb.output([x]);
            worst = worst.max((y - sat(x)).abs());
        }
        assert!(worst < 1e-14, "max |FLC − sat| = {worst}");
        assert!((rb.output([1e300]) - 1.0).abs() < 1e-15);
        assert!((rb.output([-1e300]) + 1.0).abs() < 1e-15);
    }

    #[test]
    fn firing_strengths_are_normalised_and_nonnegative() {
        let rb = gaussian_grid(["e", "edot"], 0.35, 1.0, |_| 0.0).unwrap();
        assert_eq!(rb.len(), 25);
        for &(a, b) in &[(0.0, 0.0), (0.3, -0.9), (5.0, -7.0), (-1.0, 1.0)] {
            let f = rb.firing([a, b]);
            let sum: f64 = f.as_slice().iter().sum();
            assert!((sum - 1.0).abs() < 1e-14, "{sum}");
            assert!(f.as_slice().iter().all(|&v| v >= 0.0 && v.is_finite()));
        }
        // A far-out input is clamped: same as the edge, and finite (no 0/0).
        assert_eq!(rb.firing([1e6, 0.0]), rb.firing([1.0, 0.0]));
        // Centre-average of consequents equal to the first input's centre: at a centre the
        // output is that centre (symmetric neighbours cancel).
        let rb = gaussian_grid(["a", "b"], 0.35, 1.5, |[i, _]| -1.0 + 0.5 * i as f64).unwrap();
        assert!(rb.output([0.0, 0.3]).abs() < 1e-15);
        assert!(rb.output([0.5, 0.0]) > 0.3 && rb.output([0.5, 0.0]) < 0.5);
    }

    #[test]
    fn product_t_norm() {
        let p = Partition::uniform("a", Shape::Gaussian, 3, (-1.0, 1.0), Some(0.6)).unwrap();
        let q = Partition::uniform("b", Shape::Gaussian, 3, (-1.0, 1.0), Some(0.6)).unwrap();
        let rb = RuleBase::grid([p.clone(), q.clone()], |_| 0.0).unwrap();
        let (x, y) = (0.2, -0.7);
        let (mp, mq) = (p.memberships(x), q.memberships(y));
        let total: f64 = mp[..3].iter().sum::<f64>() * mq[..3].iter().sum::<f64>();
        let f = rb.firing([x, y]);
        for r in 0..9 {
            let [i, j] = rb.antecedent(r);
            assert!((f.xi[r] - mp[i] * mq[j] / total).abs() < 1e-15);
        }
    }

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

    #[test]
    fn bad_rule_bases_are_rejected() {
        let p = || Partition::uniform("s", Shape::Triangular, 3, (-1.0, 1.0), None).unwrap();
        let e = RuleBase::<1>::new([p()], &[]).unwrap_err().to_string();
        assert!(e.contains("rule_base") && e.contains("no rules"), "{e}");
        let e = RuleBase::new(
            [p()],
            &[
                Rule {
                    sets: ["N"],
                    consequent: -1.0,
                },
                Rule {
                    sets: ["XX"],
                    consequent: 1.0,
                },
            ],
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("rules[1]") && e.contains("XX") && e.contains("N, ZE, P"),
            "{e}"
        );
        let e = RuleBase::new(
            [p()],
            &[
                Rule {
                    sets: ["N"],
                    consequent: -1.0,
                },
                Rule {
                    sets: ["N"],
                    consequent: 1.0,
                },
            ],
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("rules[1]") && e.contains("repeats"), "{e}");
        // Rules that leave part of the input range without any firing rule.
        let e = RuleBase::new(
            [p()],
            &[Rule {
                sets: ["N"],
                consequent: -1.0,
            }],
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("rule_base") && e.contains("uncovered"), "{e}");
        let e = RuleBase::new(
            [p()],
            &[
                Rule {
                    sets: ["N"],
                    consequent: f64::NAN,
                },
                Rule {
                    sets: ["ZE"],
                    consequent: 0.0,
                },
                Rule {
                    sets: ["P"],
                    consequent: 1.0,
                },
            ],
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("rules[0]") && e.contains("finite"), "{e}");
    }

    #[test]
    fn a_nonlinear_switching_table_can_be_configured() {
        // A cubic-looking table: same sets, other consequents; still monotone and bounded.
        let p = Partition::uniform("s", Shape::Triangular, 7, (-1.0, 1.0), None).unwrap();
        let c: Vec<f64> = p.centres().iter().map(|x| x * x * x).collect();
        let rb = RuleBase::grid([p], |[k]| c[k]).unwrap();
        assert!((rb.output([1.0 / 3.0]) - 1.0 / 27.0).abs() < 1e-15);
        assert_eq!(rb.output([2.0]), 1.0);
    }
}
