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

mod membership;
mod partition;
mod rule_base;

pub use membership::{Shape, gaussian, triangle};
pub use partition::{Partition, default_set_names};
pub(crate) use rule_base::weighted;
pub use rule_base::{Firing, Rule, RuleBase};

use crate::BaselineError;

/// Largest number of sets in one partition (the 7 sets NB … PB of the switching rule base).
pub const MAX_SETS: usize = 7;
/// Largest number of inputs of a rule base.
pub const MAX_INPUTS: usize = 2;
/// Largest number of rules (a full 7 × 7 grid).
pub const MAX_RULES: usize = MAX_SETS * MAX_SETS;
/// Coverage threshold ε: a partition must give every point of its declared range a total
/// membership Σₖ μₖ(x) ≥ ε, and a rule base every point of its input box a total firing
/// Σᵣ μᵣ(x) ≥ ε^D (D inputs). ε = 0.25 admits the standard-form partitions (the 5 Gaussians of width
/// 0.35 on centres {−1, …, 1} give 0.36 at ±1.5, the edge of the ANFSMC input range) and
/// rejects partitions with gaps, where the normalisation ξ = μ/Σμ would divide by almost
/// nothing and the output jump between distant consequents.
pub const COVERAGE_THRESHOLD: f64 = 0.25;
/// Points (plus the centres and the midpoints between centres) at which coverage is checked.
const COVERAGE_SAMPLES: usize = 2000;
/// Grid points per input at which a rule base's coverage is checked.
const RULE_COVERAGE_SAMPLES: usize = 201;

fn fuzzy_err(field: impl Into<String>, message: impl Into<String>) -> BaselineError {
    BaselineError::Fuzzy {
        field: field.into(),
        message: message.into(),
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
///
/// Built and validated once per process (every ANFSGA controller's settings hold one).
pub fn switching_rule_base() -> RuleBase<1> {
    static BASE: std::sync::LazyLock<RuleBase<1>> = std::sync::LazyLock::new(|| {
        let p = Partition::uniform("s_over_phi", Shape::Triangular, 7, (-1.0, 1.0), None)
            .expect("the switching partition is valid");
        let centres: Vec<f64> = p.centres().to_vec();
        RuleBase::grid([p], |[k]| centres[k]).expect("the switching rule base is valid")
    });
    BASE.clone()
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
}
