//! Slime mould algorithm (Li, Chen, Wang, Heidari & Mirjalili 2020).

use crate::core::{Best, Context, Population, Solver, SolverState, sort_indices};
use crate::error::{Error, Result};
use crate::rng::unit_to_index;
use serde::{Deserialize, Serialize};

/// Slime Mould Algorithm, Li et al. 2020 (Future Gener. Comput. Syst. 111:300–323), as the
/// authors' MATLAB code (`OriginalSMA`-like, always replace).
///
/// * weights (Li et al. (2020), eq. (2.5)): `W_i = 1 ± r ⊙ log10(ρ_i + 1)`,
///   `ρ_i = (F_i − bF)/(wF − bF)` of the
///   current population (`ρ = 0` when `wF = bF`, `ρ = 1` for an infinite cost); `+` for the
///   best half (1-based rank `k ≤ N/2`), `−` for the rest;
/// * `a = artanh(1 − t/T)`, `b = 1 − t/T`, `p_i = tanh|F_i − DF|` (DF = best so far);
/// * with probability `z` an agent is redrawn uniformly in the box; otherwise per
///   dimension: with probability `p_i`, `Y = X_b + vb·(W·X_A − X_B)` (`vb ~ U(−a, a)`, `A, B`
///   uniform over all agents, per dimension), else `Y = vc·X` (`vc ~ U(−b, b)`) (Li et al. (2020),
///   eq. (2.7));
/// * clip, evaluate, replace.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Sma {
    /// Probability of a uniform restart of an agent (paper: 0.03).
    pub z: f64,
    /// Replace an agent only by a better candidate (mealpy `DevSMA`). Default `false`.
    pub greedy: bool,
}

impl Default for Sma {
    fn default() -> Self {
        Self {
            z: 0.03,
            greedy: false,
        }
    }
}

/// State of [`Sma`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SmaState {
    /// Current slime moulds.
    pub pop: Population,
    /// Best so far (`X_b`, `DF`).
    pub best: Best,
    /// Weights `W` of the last iteration (N × D, at the agents' own indices).
    pub weights: Vec<f64>,
    /// `a` and `b` of the last iteration.
    pub ab: (f64, f64),
    cand: Vec<f64>,
    cand_f: Vec<f64>,
    order: Vec<usize>,
    rand: Vec<f64>,
}

impl SolverState for SmaState {
    fn best_position(&self) -> &[f64] {
        &self.best.x
    }
    fn best_cost(&self) -> f64 {
        self.best.f
    }
    fn population(&self) -> &Population {
        &self.pop
    }
}

/// The SMA weights of Li et al. (2020), eq. (2.5), for costs `f` into `w` (`N × D`), using `r` for
/// the draws.
pub fn sma_weights(
    f: &[f64],
    d: usize,
    order: &mut Vec<usize>,
    w: &mut [f64],
    rng: &mut crate::rng::Rng,
) {
    let n = f.len();
    sort_indices(f, order);
    let bf = f[order[0]];
    let wf = f[order[n - 1]];
    let spread = wf - bf;
    for (rank, &i) in order.iter().enumerate() {
        let rho = if !f[i].is_finite() {
            1.0
        } else if spread.is_finite() && spread > 0.0 {
            ((f[i] - bf) / spread).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let l = (rho + 1.0).log10();
        let sign = if 2 * (rank + 1) <= n { 1.0 } else { -1.0 };
        let wi = &mut w[i * d..(i + 1) * d];
        rng.fill_uniform(wi);
        for v in wi.iter_mut() {
            *v = 1.0 + sign * *v * l;
        }
    }
}

impl Solver for Sma {
    type State = SmaState;

    fn name(&self) -> &'static str {
        "sma"
    }

    fn min_population(&self) -> usize {
        2
    }

    fn validate(&self) -> Result<()> {
        if !(0.0..=1.0).contains(&self.z) {
            return Err(Error::Parameter {
                name: "Sma.z",
                value: self.z,
                allowed: "0 <= z <= 1",
            });
        }
        Ok(())
    }

    fn init(&self, pop: Population, _ctx: &mut Context<'_, '_>) -> SmaState {
        let (n, d) = (pop.n, pop.d);
        SmaState {
            best: Best::of(&pop),
            weights: vec![1.0; n * d],
            ab: (f64::INFINITY, 1.0),
            cand: vec![0.0; n * d],
            cand_f: vec![0.0; n],
            order: Vec::with_capacity(n),
            rand: vec![0.0; n * (4 * d + 1)],
            pop,
        }
    }

    fn step(&self, s: &mut SmaState, ctx: &mut Context<'_, '_>) {
        let (n, d) = (s.pop.n, s.pop.d);
        sma_weights(&s.pop.f, d, &mut s.order, &mut s.weights, ctx.rng);
        let tt = 1.0 - ctx.progress();
        let a = tt.atanh();
        let b = tt;
        s.ab = (a, b);
        let bounds = ctx.eval.bounds();
        let (lo, hi) = (bounds.lower(), bounds.upper());
        // Per agent `4D + 1` uniforms in one block: the restart draw, then per dimension
        // the branch draw, the coefficient draw (`vb` or `vc`, whichever branch is taken;
        // also the restart position) and the two agent picks `A`, `B`.
        let per = 4 * d + 1;
        s.rand.resize(n * per, 0.0);
        ctx.rng.fill_uniform(&mut s.rand);
        let xb = &s.best.x[..d];
        for i in 0..n {
            let y = &mut s.cand[i * d..(i + 1) * d];
            let r = &s.rand[i * per..(i + 1) * per];
            let (branch, r) = r[1..].split_at(d);
            let (coef, r) = r.split_at(d);
            let (pick_a, pick_b) = r.split_at(d);
            if s.rand[i * per] < self.z {
                for k in 0..d {
                    y[k] = lo[k] + (hi[k] - lo[k]) * coef[k];
                }
                continue;
            }
            let diff = (s.pop.f[i] - s.best.f).abs();
            let p = if diff.is_nan() { 1.0 } else { diff.tanh() };
            let xi = &s.pop.x[i * d..(i + 1) * d];
            let wi = &s.weights[i * d..(i + 1) * d];
            for k in 0..d {
                y[k] = if branch[k] < p {
                    let vb = -a + 2.0 * a * coef[k];
                    let ia = unit_to_index(pick_a[k], n);
                    let ib = unit_to_index(pick_b[k], n);
                    xb[k] + vb * (wi[k] * s.pop.x[ia * d + k] - s.pop.x[ib * d + k])
                } else {
                    (-b + 2.0 * b * coef[k]) * xi[k]
                };
            }
            bounds.clip(y);
        }
        ctx.eval.evaluate(&s.cand, &mut s.cand_f);
        if self.greedy {
            for i in 0..n {
                if s.cand_f[i] < s.pop.f[i] {
                    s.pop.f[i] = s.cand_f[i];
                    s.pop.x[i * d..(i + 1) * d].copy_from_slice(&s.cand[i * d..(i + 1) * d]);
                }
            }
        } else {
            std::mem::swap(&mut s.pop.x, &mut s.cand);
            std::mem::swap(&mut s.pop.f, &mut s.cand_f);
        }
        s.best.update(&s.pop.x, &s.pop.f, d);
    }
}
