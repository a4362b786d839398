//! Inertia-weight particle swarm optimisation.

use crate::algorithms::{check_nonnegative, check_positive};
use crate::core::{Best, Context, Population, Solver, SolverState};
use crate::error::Result;
use serde::{Deserialize, Serialize};

/// What happens to a particle component that leaves the box.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum PsoBoundary {
    /// Clip the position and zero that velocity component ("absorbing" wall).
    #[default]
    Absorb,
    /// Redraw the component uniformly in its interval, velocity unchanged (mealpy).
    Random,
}

/// PSO with a linearly decreasing inertia weight (Kennedy & Eberhart 1995; Shi &
/// Eberhart 1998): `v ← w_t v + c1 r1 (p − x) + c2 r2 (g − x)`, `|v| ≤ v_max = κ(u − l)`,
/// `x ← x + v`, `w_t = w_max − (w_max − w_min) t/T`; synchronous global best.
///
/// Defaults: `w` 0.9 → 0.4, `c1 = c2 = 2`, `κ = 0.2`, `v⁰ = 0`, absorbing walls,
/// `greedy = false` (a particle always moves; mealpy's `OriginalPSO` moves it only when the
/// new position is better — set `greedy = true`, `w_max = w_min = 0.4`,
/// `c1 = c2 = 2.05`, `v_init_frac = 0.5`, a loose `v_max_frac` and [`PsoBoundary::Random`]
/// to match it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Pso {
    /// Inertia weight at `t = 0`.
    pub w_max: f64,
    /// Inertia weight at `t = T`.
    pub w_min: f64,
    /// Cognitive coefficient.
    pub c1: f64,
    /// Social coefficient.
    pub c2: f64,
    /// Velocity clamp as a fraction of the range.
    pub v_max_frac: f64,
    /// Initial velocities `v⁰ ~ U(−κ₀(u − l), κ₀(u − l))`; 0 (default) = start at rest.
    pub v_init_frac: f64,
    /// Boundary rule.
    pub boundary: PsoBoundary,
    /// Move a particle only to a better position (mealpy). Default `false`.
    pub greedy: bool,
}

impl Default for Pso {
    fn default() -> Self {
        Self {
            w_max: 0.9,
            w_min: 0.4,
            c1: 2.0,
            c2: 2.0,
            v_max_frac: 0.2,
            v_init_frac: 0.0,
            boundary: PsoBoundary::Absorb,
            greedy: false,
        }
    }
}

impl Pso {
    /// mealpy 3.0.3's `OriginalPSO`: greedy moves, constant `w = 0.4`, `c1 = c2 = 2.05`,
    /// `v⁰ ~ U(±0.5 (u − l))`, out-of-box components redrawn (mealpy has no velocity clamp;
    /// a clamp of one full range is used here).
    pub fn mealpy() -> Self {
        Self {
            w_max: 0.4,
            w_min: 0.4,
            c1: 2.05,
            c2: 2.05,
            v_max_frac: 1.0,
            v_init_frac: 0.5,
            boundary: PsoBoundary::Random,
            greedy: true,
        }
    }
}

/// State of [`Pso`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PsoState {
    /// Current positions and their costs.
    pub pop: Population,
    /// Velocities (N × D).
    pub v: Vec<f64>,
    /// Personal bests.
    pub pbest: Population,
    /// Global best.
    pub best: Best,
    /// Inertia weight of the last iteration.
    pub w: f64,
    cand: Vec<f64>,
    /// The candidates' costs (scratch of one step, not checkpointed: with bound-aware
    /// evaluation a discarded candidate's slot may hold a lower bound).
    #[serde(skip)]
    cand_f: Vec<f64>,
    rand: Vec<f64>,
    /// Per-candidate evaluation bounds (scratch of one step).
    #[serde(skip)]
    bound: Vec<f64>,
}

impl SolverState for PsoState {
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

/// Updates personal bests from `(x, f)` rows and returns nothing; shared with QPSO.
pub(crate) fn update_pbest(pbest: &mut Population, x: &[f64], f: &[f64]) {
    let d = pbest.d;
    for i in 0..pbest.n {
        if f[i] < pbest.f[i] {
            pbest.f[i] = f[i];
            pbest.x[i * d..(i + 1) * d].copy_from_slice(&x[i * d..(i + 1) * d]);
        }
    }
}

impl Solver for Pso {
    type State = PsoState;

    fn name(&self) -> &'static str {
        "pso"
    }

    fn validate(&self) -> Result<()> {
        for (v, name) in [
            (self.w_max, "Pso.w_max"),
            (self.w_min, "Pso.w_min"),
            (self.c1, "Pso.c1"),
            (self.c2, "Pso.c2"),
        ] {
            check_nonnegative(v, name)?;
        }
        check_nonnegative(self.v_init_frac, "Pso.v_init_frac")?;
        check_positive(self.v_max_frac, "Pso.v_max_frac")
    }

    fn init(&self, pop: Population, ctx: &mut Context<'_, '_>) -> PsoState {
        let (n, d) = (pop.n, pop.d);
        let mut v = vec![0.0; n * d];
        if self.v_init_frac > 0.0 {
            let b = ctx.eval.bounds();
            for (j, v) in v.iter_mut().enumerate() {
                let h = self.v_init_frac * (b.upper()[j % d] - b.lower()[j % d]);
                *v = ctx.rng.range(-h, h);
            }
        }
        PsoState {
            best: Best::of(&pop),
            v,
            pbest: pop.clone(),
            w: self.w_max,
            cand: vec![0.0; n * d],
            cand_f: vec![0.0; n],
            rand: vec![0.0; 2 * n * d + d],
            bound: vec![f64::INFINITY; n],
            pop,
        }
    }

    fn step(&self, s: &mut PsoState, ctx: &mut Context<'_, '_>) {
        let (n, d) = (s.pop.n, s.pop.d);
        s.w = self.w_max - (self.w_max - self.w_min) * ctx.progress();
        let bounds = ctx.eval.bounds();
        let (lo, hi) = (bounds.lower(), bounds.upper());
        let rng = &mut *ctx.rng;
        // r1 for the whole population, then r2 (2ND uniforms in one call), then the D
        // velocity limits v_max,k = frac·(u_k − l_k) of this step.
        let m = 2 * n * d;
        s.rand.resize(m + d, 0.0);
        let (rand, vmax) = s.rand.split_at_mut(m);
        rng.fill_uniform(rand);
        for ((vm, &l), &u) in vmax.iter_mut().zip(lo).zip(hi) {
            *vm = self.v_max_frac * (u - l);
        }
        let (r1, r2) = rand.split_at(n * d);
        let vmax = &*vmax;
        let (w, c1, c2) = (s.w, self.c1, self.c2);
        let g = &s.best.x[..d];
        let mut outside = 0usize;
        for (((((x, p), v), y), r1), r2) in s
            .pop
            .x
            .chunks_exact(d)
            .zip(s.pbest.x.chunks_exact(d))
            .zip(s.v.chunks_exact_mut(d))
            .zip(s.cand.chunks_exact_mut(d))
            .zip(r1.chunks_exact(d))
            .zip(r2.chunks_exact(d))
        {
            // Branch-free, so it runs in vector pairs: the compare-selects clamp exactly as
            // `f64::clamp` (NaN stays NaN), and the out-of-box test counts without `&&`.
            for k in 0..d {
                let vm = vmax[k];
                let raw = w * v[k] + c1 * r1[k] * (p[k] - x[k]) + c2 * r2[k] * (g[k] - x[k]);
                let vk = if raw < -vm { -vm } else { raw };
                let vk = if vk > vm { vm } else { vk };
                let yk = x[k] + vk;
                outside += usize::from(!((yk >= lo[k]) & (yk <= hi[k])));
                v[k] = vk;
                y[k] = yk;
            }
        }
        if outside > 0 {
            // The rare components that left the box, in index order.
            for (y, v) in s.cand.chunks_exact_mut(d).zip(s.v.chunks_exact_mut(d)) {
                for k in 0..d {
                    let yk = y[k];
                    if !(yk >= lo[k] && yk <= hi[k]) {
                        match self.boundary {
                            PsoBoundary::Absorb => {
                                y[k] = if yk.is_nan() {
                                    0.5 * (lo[k] + hi[k])
                                } else {
                                    yk.clamp(lo[k], hi[k])
                                };
                                v[k] = 0.0;
                            }
                            PsoBoundary::Random => y[k] = rng.range(lo[k], hi[k]),
                        }
                    }
                }
            }
        }
        // Bounds: a position's cost matters for the personal best only below it (and the
        // global best is the best personal best). Greedy moves keep the old position
        // unless the new one is better, so their bound is the particle's own cost; without
        // them every cost enters the population and is bounded only when the population's
        // costs are not needed (docs/metaheuristics.md, "Bound-aware evaluation").
        s.cand_f.resize(n, 0.0);
        s.bound.resize(n, f64::INFINITY);
        let population_needed = ctx.eval.population_costs_needed();
        for i in 0..n {
            s.bound[i] = if self.greedy {
                s.pop.f[i].max(s.pbest.f[i])
            } else if population_needed {
                f64::INFINITY
            } else {
                s.pbest.f[i]
            };
        }
        ctx.eval.evaluate_bounded(&s.cand, &s.bound, &mut s.cand_f);
        update_pbest(&mut s.pbest, &s.cand, &s.cand_f);
        if self.greedy {
            update_pbest(&mut s.pop, &s.cand, &s.cand_f);
        } else {
            s.pop.x.copy_from_slice(&s.cand);
            s.pop.f.copy_from_slice(&s.cand_f);
        }
        s.best.update(&s.pbest.x, &s.pbest.f, d);
    }
}
