//! I-GWO with dimension learning-based hunting (Nadimi-Shahraki, Taghian & Mirjalili 2021).

use super::gwo::{Leaders, gwo_move};
use crate::algorithms::check_positive;
use crate::core::{Best, Context, Population, Solver, SolverState, midpoint_repair};
use crate::error::Result;
use crate::rng::unit_to_index;
use serde::{Deserialize, Serialize};

/// Improved GWO with dimension learning-based hunting, Nadimi-Shahraki, Taghian &
/// Mirjalili 2021 (Expert Syst. Appl. 166:113917).
///
/// Per iteration and wolf `i`: a GWO candidate `G_i` (Nadimi-Shahraki et al. (2021), eq. (11),
/// `a = 2 − 2(t−1)/T`, leaders = best three of the current population) and a DLH candidate
/// `H_{i,d} = X_{i,d} + r·(X_{n,d} − X_{π(i),d})` (Nadimi-Shahraki et al. (2021),
/// eqs. (12)–(13)) where `n` is drawn per dimension from the neighbourhood
/// `{j : ‖X_i − X_j‖ ≤ ‖X_i − G_i‖}` (Nadimi-Shahraki et al. (2021), eq. (12)) and `π` is a
/// random permutation; both repaired by the midpoint rule; the better of the two replaces
/// `X_i` only if it improves it (Nadimi-Shahraki et al. (2021), eqs. (14)–(15)). **2N
/// evaluations per iteration.**
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IgwoDlh {
    /// Start value of `a` (2).
    pub a_start: f64,
}

impl Default for IgwoDlh {
    fn default() -> Self {
        Self { a_start: 2.0 }
    }
}

/// State of [`IgwoDlh`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IgwoDlhState {
    /// Current wolves.
    pub pop: Population,
    /// α, β, δ of the current population.
    pub leaders: Leaders,
    /// Best so far.
    pub best: Best,
    /// `[G_1..G_N, H_1..H_N]` candidates (2N × D).
    cand: Vec<f64>,
    /// The candidates' costs (scratch of one step, not checkpointed: with bound-aware
    /// evaluation a discarded candidate's slot holds a lower bound).
    #[serde(skip)]
    cand_f: Vec<f64>,
    /// Per-candidate evaluation bounds (scratch of one step).
    #[serde(skip)]
    bound: Vec<f64>,
    dist: Vec<f64>,
    perm: Vec<usize>,
    nbh: Vec<usize>,
    order: Vec<usize>,
    rand: Vec<f64>,
    /// The DLH uniforms (kept apart from the GWO ones so neither buffer is resized).
    #[serde(default)]
    rand_dlh: Vec<f64>,
}

impl SolverState for IgwoDlhState {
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

fn dist2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

impl Solver for IgwoDlh {
    type State = IgwoDlhState;

    fn name(&self) -> &'static str {
        "igwo-dlh"
    }

    fn min_population(&self) -> usize {
        3
    }

    fn validate(&self) -> Result<()> {
        check_positive(self.a_start, "IgwoDlh.a_start")
    }

    fn evaluations_per_iteration(&self, n: usize) -> usize {
        2 * n
    }

    fn init(&self, pop: Population, _ctx: &mut Context<'_, '_>) -> IgwoDlhState {
        let (n, d) = (pop.n, pop.d);
        IgwoDlhState {
            best: Best::of(&pop),
            leaders: Leaders::empty(d),
            cand: vec![0.0; 2 * n * d],
            cand_f: vec![0.0; 2 * n],
            bound: vec![f64::INFINITY; 2 * n],
            dist: vec![0.0; n * n],
            perm: (0..n).collect(),
            nbh: Vec::with_capacity(n),
            order: Vec::with_capacity(n),
            rand: Vec::with_capacity(6 * n * d + 3 * d),
            rand_dlh: vec![0.0; 2 * n * d],
            pop,
        }
    }

    fn step(&self, s: &mut IgwoDlhState, ctx: &mut Context<'_, '_>) {
        let (n, d) = (s.pop.n, s.pop.d);
        let t0 = (ctx.iteration - 1) as f64 / ctx.max_iterations as f64;
        let a = self.a_start * (1.0 - t0);
        s.leaders.set_from_top3(&s.pop, &mut s.order);
        let (g, h) = s.cand.split_at_mut(n * d);
        gwo_move(&s.pop, &s.leaders, a, ctx.rng, &mut s.rand, g, None);
        let bounds = ctx.eval.bounds();
        for i in 0..n {
            midpoint_repair(bounds, &mut g[i * d..(i + 1) * d], s.pop.row(i));
        }
        for i in 0..n {
            for j in i..n {
                let v = dist2(s.pop.row(i), s.pop.row(j));
                s.dist[i * n + j] = v;
                s.dist[j * n + i] = v;
            }
        }
        ctx.rng.shuffle(&mut s.perm);
        // Per wolf and dimension: one uniform picks the neighbour, one is `r`.
        s.rand_dlh.resize(2 * n * d, 0.0);
        ctx.rng.fill_uniform(&mut s.rand_dlh);
        for i in 0..n {
            let xi = s.pop.row(i);
            let r2 = dist2(xi, &g[i * d..(i + 1) * d]);
            s.nbh.clear();
            s.nbh.extend((0..n).filter(|&j| s.dist[i * n + j] <= r2));
            let xp = s.pop.row(s.perm[i]);
            let (pick, r) = s.rand_dlh[2 * i * d..2 * (i + 1) * d].split_at(d);
            let hi = &mut h[i * d..(i + 1) * d];
            let m = s.nbh.len();
            for k in 0..d {
                let nb = s.nbh[unit_to_index(pick[k], m)];
                hi[k] = xi[k] + r[k] * (s.pop.x[nb * d + k] - xp[k]);
            }
            midpoint_repair(bounds, hi, xi);
        }
        // Bounds: both candidates of wolf i are discarded unless one beats the wolf's own
        // (exact) cost; the better of two costs at least that bound is discarded whichever
        // it is, so a lower bound decides as the exact cost would.
        s.cand_f.resize(2 * n, 0.0);
        s.bound.resize(2 * n, f64::INFINITY);
        for i in 0..n {
            s.bound[i] = s.pop.f[i];
            s.bound[n + i] = s.pop.f[i];
        }
        ctx.eval.evaluate_bounded(&s.cand, &s.bound, &mut s.cand_f);
        for i in 0..n {
            let (fg, fh) = (s.cand_f[i], s.cand_f[n + i]);
            let w = if fg < fh { i } else { n + i };
            if s.cand_f[w] < s.pop.f[i] {
                s.pop.f[i] = s.cand_f[w];
                s.pop.x[i * d..(i + 1) * d].copy_from_slice(&s.cand[w * d..(w + 1) * d]);
            }
        }
        s.best.update(&s.pop.x, &s.pop.f, d);
    }
}
