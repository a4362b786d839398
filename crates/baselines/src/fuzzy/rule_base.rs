//! Rule bases over one or two inputs: product t-norm, singleton consequents and
//! centre-average defuzzification.

use super::{
    COVERAGE_THRESHOLD, MAX_INPUTS, MAX_RULES, MAX_SETS, Partition, RULE_COVERAGE_SAMPLES,
    fuzzy_err,
};
use crate::BaselineError;
use auvlab_simd::Real;

/// One rule as written by a user: the set of each input by name, and the singleton
/// consequent. "IF x₁ is `sets[0]` AND x₂ is `sets[1]` THEN y = `consequent`".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rule<'a, const D: usize> {
    /// The antecedent set of each input, by name.
    pub sets: [&'a str; D],
    /// The singleton consequent.
    pub consequent: f64,
}

/// Normalised firing strengths ξᵣ of one evaluation (entries ≥ `len` are 0), on the stack,
/// one value per lane of `T` (`f64`: one evaluation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Firing<T = f64> {
    /// ξᵣ = μᵣ/Σμ, summing to 1 over the rules.
    pub xi: [T; MAX_RULES],
    /// Number of rules.
    pub len: usize,
}

impl<T: Real> Firing<T> {
    /// The rules' strengths as a slice.
    pub fn as_slice(&self) -> &[T] {
        &self.xi[..self.len]
    }

    /// Centre-average defuzzification θᵀξ with consequents `theta` (the first `len` used),
    /// summed in rule order from −0 (as `Iterator::sum` of `f64`).
    #[inline(always)]
    pub fn weighted(&self, theta: &[T; MAX_RULES]) -> T {
        weighted(&theta[..self.len], &self.xi[..self.len])
    }
}

/// Centre-average defuzzification θᵀξ of the strengths `xi` with consequents `theta`,
/// summed in rule order from −0 (as `Iterator::sum` of `f64`), lane by lane.
#[inline(always)]
pub(crate) fn weighted<T: Real>(theta: &[T], xi: &[T]) -> T {
    theta
        .iter()
        .zip(xi)
        .fold(T::splat(-0.0), |acc, (&t, &x)| acc + t * x)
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

    /// Unnormalised firing μᵣ(x) = Πₐ μ_{d, set(r, d)}(x_d) (product t-norm) of every rule
    /// into `w[..len]`, lane by lane, and its sum.
    #[inline(always)]
    fn raw_firing_into<T: Real>(&self, x: [T; D], w: &mut [T]) -> T {
        let mu: [[T; MAX_SETS]; D] = std::array::from_fn(|d| self.inputs[d].memberships(x[d]));
        let mut total = T::zero();
        for (r, w) in w.iter_mut().enumerate().take(self.n_rules) {
            let mut m = T::one();
            for d in 0..D {
                m *= mu[d][self.antecedents[r][d] as usize];
            }
            *w = m;
            total += m;
        }
        total
    }

    /// Unnormalised firing and its sum (the coverage check's).
    fn raw_firing(&self, x: [f64; D]) -> ([f64; MAX_RULES], f64) {
        let mut w = [0.0; MAX_RULES];
        let total = self.raw_firing_into(x, &mut w);
        (w, total)
    }

    /// The normalised firing strengths ξ(x) of every rule into `xi[..len]` (`xi` holds at
    /// least [`RuleBase::len`] values), lane by lane: [`RuleBase::firing`] without the
    /// array it returns.
    #[inline(always)]
    pub fn firing_into<T: Real>(&self, x: [T; D], xi: &mut [T]) {
        let total = self.raw_firing_into(x, xi);
        let inv = T::one() / total;
        for v in xi.iter_mut().take(self.n_rules) {
            *v *= inv;
        }
    }

    /// Normalised firing strengths ξ(x) (centre-average defuzzification's weights), lane by
    /// lane. Each input is clamped to its partition's range; a validated rule base then has
    /// Σμ ≥ ε^D, so ξ is finite for every finite input. A non-finite input gives NaN
    /// strengths (the controllers reject non-finite demands).
    #[inline(always)]
    pub fn firing<T: Real>(&self, x: [T; D]) -> Firing<T> {
        let mut xi = [T::zero(); MAX_RULES];
        self.firing_into(x, &mut xi);
        Firing {
            xi,
            len: self.n_rules,
        }
    }

    /// The rule base's output with its own consequents: Σᵣ θᵣ ξᵣ(x), lane by lane (summed
    /// in rule order from −0, as [`Firing::weighted`]).
    #[inline(always)]
    pub fn output<T: Real>(&self, x: [T; D]) -> T {
        // One input has at most MAX_SETS rules (their antecedents differ).
        let mut small = [T::zero(); MAX_SETS];
        let mut large;
        let xi: &mut [T] = if self.n_rules <= MAX_SETS {
            &mut small
        } else {
            large = [T::zero(); MAX_RULES];
            &mut large
        };
        self.firing_into(x, xi);
        self.consequents[..self.n_rules]
            .iter()
            .zip(xi.iter())
            .fold(T::splat(-0.0), |acc, (&t, &x)| acc + T::splat(t) * x)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fuzzy::Shape;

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

    proptest::proptest! {
        /// On a full grid over two validated partitions, anywhere (inside the input box or
        /// far outside it, where inputs are clamped): the normalised firing strengths are
        /// non-negative and sum to 1, and the centre-average output lies between the
        /// smallest and the largest consequent.
        #[test]
        fn firing_is_a_convex_combination(
            triangular in proptest::bool::ANY,
            sets in (2usize..=5, 2usize..=5),
            width in 1.0f64..2.5,
            theta in proptest::collection::vec(-10.0f64..10.0, MAX_SETS * MAX_SETS),
            x in (-4.0f64..4.0, -4.0f64..4.0),
        ) {
            let shape = if triangular { Shape::Triangular } else { Shape::Gaussian };
            let part = |name: &str, n: usize| {
                let spacing = 2.0 / (n - 1) as f64;
                Partition::uniform(name, shape, n, (-1.0, 1.0), Some(width * spacing))
            };
            let (a, b) = (part("a", sets.0).unwrap(), part("b", sets.1).unwrap());
            let rb = RuleBase::grid([a, b], |[i, j]| theta[i * MAX_SETS + j]).unwrap();
            let f = rb.firing([x.0, x.1]);
            let sum: f64 = f.as_slice().iter().sum();
            proptest::prop_assert!((sum - 1.0).abs() < 1e-12, "Σξ = {sum}");
            proptest::prop_assert!(f.as_slice().iter().all(|&v| v >= 0.0));
            let used = &rb.consequents()[..rb.len()];
            let lo = used.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = used.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let y = rb.output([x.0, x.1]);
            let slack = 1e-12 * (1.0 + lo.abs().max(hi.abs()));
            proptest::prop_assert!(
                y >= lo - slack && y <= hi + slack,
                "y = {y} outside [{lo}, {hi}]"
            );
        }
    }
}
