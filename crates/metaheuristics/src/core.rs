//! The solver trait, the population container and the shared helpers.

use crate::error::Result;
use crate::problem::{Bounds, Evaluator};
use crate::rng::Rng;
use serde::{Deserialize, Serialize};

/// `N` points of `R^D` (row-major) with their costs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Population {
    /// Number of agents `N`.
    pub n: usize,
    /// Dimension `D`.
    pub d: usize,
    /// Positions, row `i` is `x[i*d..(i+1)*d]`.
    pub x: Vec<f64>,
    /// Costs (`+∞` for NaN or not yet evaluated).
    pub f: Vec<f64>,
}

impl Population {
    /// `n` agents at the origin with cost `+∞`.
    pub fn zeros(n: usize, d: usize) -> Self {
        Self {
            n,
            d,
            x: vec![0.0; n * d],
            f: vec![f64::INFINITY; n],
        }
    }

    /// Row `i`.
    #[inline]
    pub fn row(&self, i: usize) -> &[f64] {
        &self.x[i * self.d..(i + 1) * self.d]
    }

    /// Row `i`, mutable.
    #[inline]
    pub fn row_mut(&mut self, i: usize) -> &mut [f64] {
        &mut self.x[i * self.d..(i + 1) * self.d]
    }

    /// Index of the lowest cost (ties: lowest index).
    pub fn argmin(&self) -> usize {
        argmin(&self.f)
    }

    /// Mean, standard deviation (population form), min and max of the costs.
    pub fn cost_stats(&self) -> (f64, f64, f64, f64) {
        let n = self.f.len() as f64;
        let mean = self.f.iter().sum::<f64>() / n;
        let var = if mean.is_finite() {
            self.f.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n
        } else {
            f64::NAN
        };
        let min = self.f.iter().copied().fold(f64::INFINITY, f64::min);
        let max = self.f.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (mean, var.sqrt(), min, max)
    }
}

/// Index of the smallest value (total order, ties to the lowest index).
#[inline]
pub fn argmin(f: &[f64]) -> usize {
    let mut best = 0;
    for (i, v) in f.iter().enumerate().skip(1) {
        if v.total_cmp(&f[best]).is_lt() {
            best = i;
        }
    }
    best
}

/// Fills `order` with `0..n` sorted by ascending cost (stable: ties by index).
pub fn sort_indices(f: &[f64], order: &mut Vec<usize>) {
    order.clear();
    order.extend(0..f.len());
    order.sort_by(|&a, &b| f[a].total_cmp(&f[b]));
}

/// The best point evaluated so far.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Best {
    /// Position.
    pub x: Vec<f64>,
    /// Cost.
    pub f: f64,
}

impl Best {
    /// The best row of `pop`.
    pub fn of(pop: &Population) -> Self {
        let i = pop.argmin();
        Self {
            x: pop.row(i).to_vec(),
            f: pop.f[i],
        }
    }

    /// Replaces the best by any strictly better row of `(x, f)` (scanned in index order).
    #[inline]
    pub fn update(&mut self, x: &[f64], f: &[f64], d: usize) -> bool {
        let i = argmin(f);
        if f[i] < self.f {
            self.f = f[i];
            self.x.copy_from_slice(&x[i * d..(i + 1) * d]);
            true
        } else {
            false
        }
    }
}

/// What a solver sees of the run during one iteration.
pub struct Context<'r, 'p> {
    /// The run's random-number generator (the only source of randomness).
    pub rng: &'r mut Rng,
    /// The counted, NaN-safe evaluator.
    pub eval: &'r mut Evaluator<'p>,
    /// Index of the iteration being performed, `1..=max_iterations`.
    pub iteration: usize,
    /// Planned number of iterations `T` (drives the parameter schedules).
    pub max_iterations: usize,
}

impl Context<'_, '_> {
    /// Fraction `t / T` of the schedule elapsed at this iteration (`1/T ..= 1`).
    #[inline]
    pub fn progress(&self) -> f64 {
        (self.iteration as f64 / self.max_iterations as f64).min(1.0)
    }

    /// The search box.
    #[inline]
    pub fn bounds(&self) -> &Bounds {
        self.eval.bounds()
    }
}

/// Read access every algorithm state provides.
pub trait SolverState {
    /// The best position found so far.
    fn best_position(&self) -> &[f64];
    /// Its cost.
    fn best_cost(&self) -> f64;
    /// The current population (positions and costs) for statistics.
    fn population(&self) -> &Population;
}

/// One metaheuristic: a parameter struct implements this; its state is a separate type.
///
/// The executor draws and evaluates the initial population, calls [`Solver::init`] once and
/// then [`Solver::step`] once per iteration. A step must (a) draw all its random numbers
/// and build all candidates sequentially from the population at the start of the
/// iteration, (b) evaluate them with **one** call to [`Evaluator::evaluate`] (parallel),
/// (c) update the state sequentially in index order — so that results are bit-identical
/// for any number of threads.
pub trait Solver: Sync {
    /// The algorithm's state (population, memories, buffers).
    type State: SolverState + Clone + Send;

    /// Short name (e.g. `"gwo"`).
    fn name(&self) -> &'static str;

    /// Smallest population the algorithm works with.
    fn min_population(&self) -> usize {
        1
    }

    /// Checks the parameters (ranges are named in the error).
    fn validate(&self) -> Result<()> {
        Ok(())
    }

    /// Objective evaluations one iteration uses with population `n`.
    fn evaluations_per_iteration(&self, n: usize) -> usize {
        n
    }

    /// Builds the state from the evaluated initial population.
    fn init(&self, initial: Population, ctx: &mut Context<'_, '_>) -> Self::State;

    /// Performs one iteration.
    fn step(&self, state: &mut Self::State, ctx: &mut Context<'_, '_>);
}

/// The larger of two bounds (`+∞` if either is; never NaN for non-NaN inputs).
#[inline]
pub(crate) fn max_bound(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

/// A bound `b` for the Metropolis test `accept(f) = Δ ≤ 0 ∨ u < exp(−Δ/τ)`,
/// `Δ = f − f_old` (in floating point exactly as [`crate::HgwoSa`] evaluates it): every
/// cost `f ≥ b` is rejected, so a candidate evaluated with bound `b` that reports a lower
/// bound `v ≥ b` is rejected as its exact cost would be. `+∞` (evaluate exactly) when no
/// such bound can be given safely (`f_old` or `τ` not finite, `τ < 1e-200`, `u = 0`).
///
/// Derivation (`docs/metaheuristics.md`, "Bound-aware evaluation"): with
/// `q = ln u − 10⁻¹²`, `δ = (−q)·τ·(1 + 10⁻¹²)` and
/// `b = max(f_old + δ(1 + 2⁻³⁰) + |f_old|·2⁻⁵⁰, next_up(f_old))`, every `f ≥ b` has
/// `fl(f − f_old) ≥ δ > 0` (the margins exceed the rounding of the two sums), hence
/// `fl(−Δ/τ) < q`, and `exp` (error < 1 ulp) of anything below `q` is below `u` (the 10⁻¹²
/// margin exceeds the errors of `ln` and `exp` by three orders of magnitude).
pub(crate) fn metropolis_bound(f_old: f64, u: f64, temperature: f64) -> f64 {
    const INF: f64 = f64::INFINITY;
    if !(f_old.is_finite() && u > 0.0 && temperature.is_finite() && temperature >= 1e-200) {
        return INF;
    }
    let ln_u = u.ln();
    if ln_u.is_nan() || ln_u >= 0.0 {
        return INF;
    }
    let q = ln_u - 1e-12;
    let delta = (-q) * temperature * (1.0 + 1e-12);
    let b = f_old + delta * (1.0 + 2f64.powi(-30)) + f_old.abs() * 2f64.powi(-50);
    if !b.is_finite() {
        return INF;
    }
    max_bound(b, f_old.next_up())
}

/// Componentwise clip of every row of `x` (length multiple of `D`) into the box.
#[inline]
pub fn clip_rows(bounds: &Bounds, x: &mut [f64]) {
    let d = bounds.dim();
    for row in x.chunks_exact_mut(d) {
        bounds.clip(row);
    }
}

/// Midpoint repair (L-SHADE/JADE rule): a component below `l` becomes `(prev + l)/2`,
/// above `u` becomes `(prev + u)/2`, where `prev` is the agent's previous position.
#[inline]
pub fn midpoint_repair(bounds: &Bounds, y: &mut [f64], prev: &[f64]) {
    // Branch-free (vectorisable) selects; the same values as the rule above.
    let (lower, upper) = (bounds.lower(), bounds.upper());
    for (((v, &p), &l), &u) in y.iter_mut().zip(prev).zip(lower).zip(upper) {
        let below = 0.5 * (p + l);
        let above = 0.5 * (p + u);
        let r = if *v < l {
            below
        } else if *v > u {
            above
        } else {
            *v
        };
        *v = if v.is_nan() { p } else { r };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Metropolis test exactly as `HgwoSa::step` evaluates it.
    fn accept(f: f64, f_old: f64, u: f64, t: f64) -> bool {
        let delta = f - f_old;
        delta <= 0.0 || u < (-delta / t).exp()
    }

    #[test]
    fn every_cost_past_the_metropolis_bound_is_rejected() {
        let mut r = Rng::seed_from_u64(9);
        let olds = [0.0, 1e-300, 3.7, 11.678654853100301, 1e5, 1.9e5, 1e300];
        for _ in 0..200_000 {
            let f_old = if r.uniform() < 0.3 {
                olds[r.below(olds.len())]
            } else {
                10f64.powf(r.range(-5.0, 6.0))
            };
            let u = match r.below(10) {
                0 => 1.0 - f64::EPSILON,
                1 => f64::EPSILON,
                _ => r.uniform(),
            };
            let t = 10f64.powf(r.range(-199.0, 6.0));
            let b = metropolis_bound(f_old, u, t);
            if b.is_infinite() {
                assert!(u == 0.0 || t < 1e-200 || !(f_old + t * 40.0).is_finite());
                continue;
            }
            assert!(b > f_old);
            // The bound itself, the next floats and a spread above it are all rejected.
            let mut f = b;
            for _ in 0..4 {
                assert!(
                    !accept(f, f_old, u, t),
                    "f {f} old {f_old} u {u} t {t} b {b}"
                );
                f = f.next_up();
            }
            for k in 0..8 {
                let f = b + (b - f_old) * (k as f64) * 0.37;
                assert!(
                    !accept(f, f_old, u, t),
                    "f {f} old {f_old} u {u} t {t} b {b}"
                );
            }
            // And it is not far above the exact threshold f_old + τ(−ln u): by the margins,
            // 1e-12·τ (which dominates for u near 1), a relative 1e-9 and 2⁻⁵⁰|f_old|.
            let exact = f_old + t * (-u.ln());
            assert!(
                b <= exact + 2e-12 * t + 1e-9 * (b - f_old) + 4e-15 * f_old.abs() + 1e-300,
                "{b} vs {exact}"
            );
        }
        assert!(metropolis_bound(f64::INFINITY, 0.5, 1.0).is_infinite());
        assert!(metropolis_bound(1.0, 0.0, 1.0).is_infinite());
        assert!(metropolis_bound(1.0, 0.5, 0.0).is_infinite());
        assert!(metropolis_bound(1.0, 0.5, f64::INFINITY).is_infinite());
    }

    #[test]
    fn repairs_match_their_reference_rules() {
        let b = Bounds::new(vec![-1.0, 0.5, -3.0], vec![1.0, 2.0, -2.0]).unwrap();
        let mut r = Rng::seed_from_u64(2);
        for _ in 0..20_000 {
            let mut y: Vec<f64> = (0..3).map(|_| r.range(-5.0, 5.0)).collect();
            if r.uniform() < 0.1 {
                y[r.below(3)] = f64::NAN;
            }
            let prev: Vec<f64> = (0..3)
                .map(|k| r.range(b.lower()[k], b.upper()[k]))
                .collect();
            // Midpoint repair, branchy reference.
            let mut want = y.clone();
            for (k, v) in want.iter_mut().enumerate() {
                let (l, u) = (b.lower()[k], b.upper()[k]);
                if v.is_nan() {
                    *v = prev[k];
                } else if *v < l {
                    *v = 0.5 * (prev[k] + l);
                } else if *v > u {
                    *v = 0.5 * (prev[k] + u);
                }
            }
            let mut got = y.clone();
            midpoint_repair(&b, &mut got, &prev);
            assert_eq!(
                got.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                want.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
            );
            // Clip: clamp, NaN to the centre.
            let mut got = y.clone();
            b.clip(&mut got);
            for k in 0..3 {
                let (l, u) = (b.lower()[k], b.upper()[k]);
                let want = if y[k].is_nan() {
                    0.5 * (l + u)
                } else {
                    y[k].max(l).min(u)
                };
                assert_eq!(got[k].to_bits(), want.to_bits());
            }
        }
    }
}
