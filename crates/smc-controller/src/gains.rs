//! The super-twisting pieces of the ANS law: N₁, N₂ (paper eqs. (19)–(20)) and the gains k₁, k₂
//! built from A, H, K, B (paper eqs. (17)–(18)).

use auvlab_simd::Real;

/// sgn with sgn(0) = 0 (paper eq. (46)); NaN gives 0. Generic over the lane type (`f64`,
/// or lanes of `auvlab_simd::F64x4`): the branches are selects per lane.
#[inline(always)]
pub fn sgn<T: Real>(s: T) -> T {
    let neg = T::select(s.lt(T::zero()), T::splat(-1.0), T::zero());
    T::select(s.gt(T::zero()), T::one(), neg)
}

/// N₁(s) = |s|^½ sgn(s) + s, paper eq. (19).
#[inline(always)]
pub fn n1<T: Real>(s: T) -> T {
    s.abs().sqrt() * sgn(s) + s
}

/// N₂(s) = ½ sgn(s) + κ |s|^½ sgn(s) + s, paper eq. (20) with the coefficient κ of the
/// middle term as a parameter: the paper prints κ = 1/3, but its own paper eq. (45) and the
/// generalised super-twisting proof (Moreno & Osorio) need N₂ = N₁′(s)·N₁(s), which expands to
/// κ = 3/2 (`docs/controllers.md#the-super-twisting-term`, resolution A3). [`N2_COEFFICIENT_PROOF`]
/// is our default.
#[inline(always)]
pub fn n2<T: Real>(s: T, kappa: f64) -> T {
    T::splat(0.5) * sgn(s) + T::splat(kappa) * s.abs().sqrt() * sgn(s) + s
}

/// κ = 3/2: the coefficient of N₂ for which N₂ = N₁′·N₁ (paper eq. (45)).
pub const N2_COEFFICIENT_PROOF: f64 = 1.5;
/// κ = 1/3: the coefficient as printed in paper eq. (20).
pub const N2_COEFFICIENT_PRINTED: f64 = 1.0 / 3.0;

/// Which form of paper eq. (17)'s last term to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GainFormula {
    /// Paper eq. (17) as printed: last term K/B.
    #[default]
    Paper,
    /// The variable-gain super-twisting form of Gonzalez, Moreno & Fridman (2012): 2HK/B.
    Vgsta,
}

/// Upper clamp on k₁ after paper eq. (17) (a tiny H·B makes K²/(4HB) astronomically large).
pub const K1_MAX: f64 = 500.0;
/// Upper clamp on k₂ after paper eq. (18).
pub const K2_MAX: f64 = 2000.0;

/// Super-twisting gains of one DOF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StGains {
    /// k₁ (the paper's W₁ⱼ).
    pub k1: f64,
    /// k₂ (the paper's W₂ⱼ).
    pub k2: f64,
    /// `true` when a clamp bound.
    pub clamped: bool,
}

/// k₁ = A + K²/(4HB) + H/B + 2H + 8H³/B + K/B (paper eq. (17); `Vgsta`: last term 2HK/B) and
/// k₂ = B + 4H² + 2H k₁ (paper eq. (18)), then clamped to [`K1_MAX`], [`K2_MAX`]. Requires
/// A, H, B > 0 and K ≥ 0 (the parameter bounds guarantee it).
pub fn st_gains(a: f64, h: f64, k: f64, b: f64, formula: GainFormula) -> StGains {
    let last = match formula {
        GainFormula::Paper => k / b,
        GainFormula::Vgsta => 2.0 * h * k / b,
    };
    let k1_raw = a + k * k / (4.0 * h * b) + h / b + 2.0 * h + 8.0 * h * h * h / b + last;
    let k1 = k1_raw.min(K1_MAX);
    let k2_raw = b + 4.0 * h * h + 2.0 * h * k1;
    let k2 = k2_raw.min(K2_MAX);
    StGains {
        k1,
        k2,
        clamped: k1 < k1_raw || k2 < k2_raw,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The check values of paper eqs. (17)–(18) (`docs/controllers.md#tests-that-pin-the-law`).
    #[test]
    fn gain_formulas_match_the_check_values() {
        let cases = [
            ((1.0, 0.5, 1.0, 1.0), (5.0, 7.0), (5.0, 7.0)),
            ((1.0, 0.25, 2.0, 1.0), (7.875, 5.1875), (6.875, 4.6875)),
            ((20.0, 0.5, 2.0, 2.0), (23.75, 26.75), (23.75, 26.75)),
            ((0.5, 1.0, 3.0, 2.0), (9.625, 25.25), (11.125, 28.25)),
        ];
        for ((a, h, k, b), paper, vgsta) in cases {
            let p = st_gains(a, h, k, b, GainFormula::Paper);
            let v = st_gains(a, h, k, b, GainFormula::Vgsta);
            assert!(
                (p.k1 - paper.0).abs() < 1e-12 && (p.k2 - paper.1).abs() < 1e-12,
                "{p:?}"
            );
            assert!(
                (v.k1 - vgsta.0).abs() < 1e-12 && (v.k2 - vgsta.1).abs() < 1e-12,
                "{v:?}"
            );
            assert!(!p.clamped);
        }
        assert!(st_gains(1.0, 0.05, 20.0, 0.05, GainFormula::Paper).clamped);
    }

    proptest! {
        /// T4: N₂(s) = N₁′(s)·N₁(s) for s ≠ 0 with κ = 3/2.
        #[test]
        fn n2_is_n1_prime_times_n1(s in -100.0f64..100.0) {
            prop_assume!(s.abs() > 1e-9);
            let n1p = 0.5 / s.abs().sqrt() + 1.0;
            let lhs = n2(s, N2_COEFFICIENT_PROOF);
            prop_assert!((lhs - n1p * n1(s)).abs() <= 1e-12 * lhs.abs().max(1.0));
        }
    }
}
