//! Real-coded genetic algorithm.

use crate::algorithms::check_nonnegative;
use crate::core::{Best, Context, Population, Solver, SolverState, sort_indices};
use crate::error::{Error, Result};
use crate::rng::{Rng, UnitThreshold};
use serde::{Deserialize, Serialize};

/// Crossover operator.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Crossover {
    /// Simulated binary crossover (Deb & Agrawal 1995) with distribution index `eta`,
    /// applied gene by gene with probability 1/2 (as in NSGA-II's `realcross`).
    Sbx {
        /// Distribution index `η_c` (larger = children closer to parents).
        eta: f64,
    },
    /// Blend crossover BLX-α (Eshelman & Schaffer 1993): `c_d ~ U(min − αI, max + αI)`.
    Blend {
        /// `α` (0.5 usual).
        alpha: f64,
    },
}

/// Mutation operator (applied per gene with probability `p_m`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Mutation {
    /// Polynomial mutation (Deb & Goyal 1996) with distribution index `eta`.
    Polynomial {
        /// Distribution index `η_m`.
        eta: f64,
    },
    /// Gaussian mutation `c += σ_t (u − l) N(0,1)` with `σ_t = σ_0 (1 − t/T)`.
    Gaussian {
        /// `σ_0` as a fraction of the range.
        sigma0: f64,
    },
}

/// Real-coded generational GA with elitism.
///
/// Per generation: the `E` best survive unchanged; `N − E` children are made from
/// parent pairs chosen by `k`-tournament (with replacement); each pair is crossed with
/// probability `p_c` (else copied), every gene mutated with probability `p_m`, then
/// clipped to the box. So a generation costs `N − E` evaluations.
///
/// Defaults (the seed paper states none): tournament of `k = 3` (binary tournament was
/// measurably too weak a selection pressure for `N ≈ 25` and a few hundred generations;
/// see `docs/metaheuristics.md`), SBX `η_c = 20`, `p_c = 0.9`, polynomial mutation `η_m = 20`, `p_m = 1/D`,
/// `E = ⌈0.05 N⌉` (MATLAB `ga`'s `EliteCount`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Ga {
    /// Tournament size `k ≥ 1`.
    pub tournament: usize,
    /// Crossover probability.
    pub crossover_prob: f64,
    /// Crossover operator.
    pub crossover: Crossover,
    /// Per-gene mutation probability; `None` = `1/D`.
    pub mutation_prob: Option<f64>,
    /// Mutation operator.
    pub mutation: Mutation,
    /// Number of elites; `None` = `⌈0.05 N⌉`.
    pub elites: Option<usize>,
}

impl Default for Ga {
    fn default() -> Self {
        Self {
            tournament: 3,
            crossover_prob: 0.9,
            crossover: Crossover::Sbx { eta: 20.0 },
            mutation_prob: None,
            mutation: Mutation::Polynomial { eta: 20.0 },
            elites: None,
        }
    }
}

impl Ga {
    /// Number of elites for population `n` (at least 1, at most `n − 1`).
    pub fn elite_count(&self, n: usize) -> usize {
        self.elites
            .unwrap_or_else(|| (0.05 * n as f64).ceil() as usize)
            .clamp(1, n.saturating_sub(1).max(1))
    }
}

/// State of [`Ga`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaState {
    /// Current generation.
    pub pop: Population,
    /// Best so far.
    pub best: Best,
    next: Population,
    children: Vec<f64>,
    children_f: Vec<f64>,
    order: Vec<usize>,
}

impl SolverState for GaState {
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

fn tournament(f: &[f64], k: usize, rng: &mut Rng) -> usize {
    let mut best = rng.below(f.len());
    for _ in 1..k {
        let c = rng.below(f.len());
        if f[c] < f[best] || (f[c] == f[best] && c < best) {
            best = c;
        }
    }
    best
}

fn check_prob(v: f64, name: &'static str) -> Result<()> {
    if !(0.0..=1.0).contains(&v) {
        return Err(Error::Parameter {
            name,
            value: v,
            allowed: "a probability in [0, 1]",
        });
    }
    Ok(())
}

impl Solver for Ga {
    type State = GaState;

    fn name(&self) -> &'static str {
        "ga"
    }

    fn min_population(&self) -> usize {
        2
    }

    fn validate(&self) -> Result<()> {
        if self.tournament == 0 {
            return Err(Error::Parameter {
                name: "Ga.tournament",
                value: 0.0,
                allowed: "an integer >= 1",
            });
        }
        check_prob(self.crossover_prob, "Ga.crossover_prob")?;
        if let Some(p) = self.mutation_prob {
            check_prob(p, "Ga.mutation_prob")?;
        }
        match self.crossover {
            Crossover::Sbx { eta } => check_nonnegative(eta, "Ga.crossover.eta")?,
            Crossover::Blend { alpha } => check_nonnegative(alpha, "Ga.crossover.alpha")?,
        }
        match self.mutation {
            Mutation::Polynomial { eta } => check_nonnegative(eta, "Ga.mutation.eta")?,
            Mutation::Gaussian { sigma0 } => check_nonnegative(sigma0, "Ga.mutation.sigma0")?,
        }
        Ok(())
    }

    fn evaluations_per_iteration(&self, n: usize) -> usize {
        n - self.elite_count(n)
    }

    fn init(&self, pop: Population, _ctx: &mut Context<'_, '_>) -> GaState {
        let (n, d) = (pop.n, pop.d);
        let m = n - self.elite_count(n);
        GaState {
            best: Best::of(&pop),
            next: pop.clone(),
            children: vec![0.0; m * d],
            children_f: vec![0.0; m],
            order: Vec::with_capacity(n),
            pop,
        }
    }

    fn step(&self, s: &mut GaState, ctx: &mut Context<'_, '_>) {
        let (n, d) = (s.pop.n, s.pop.d);
        let e = self.elite_count(n);
        let m = n - e;
        let pm = self.mutation_prob.unwrap_or(1.0 / d as f64);
        let progress = ctx.progress();
        let bounds = ctx.eval.bounds();
        let (lo, hi) = (bounds.lower(), bounds.upper());
        let rng = &mut *ctx.rng;
        // Loop invariants hoisted (the same values as computed in place).
        let sbx_exp = match self.crossover {
            Crossover::Sbx { eta } => 1.0 / (eta + 1.0),
            Crossover::Blend { .. } => 0.0,
        };
        let pm_exp = match self.mutation {
            Mutation::Polynomial { eta } => 1.0 / (eta + 1.0),
            Mutation::Gaussian { .. } => 0.0,
        };
        // `f64::clamp` without its argument check (lo ≤ hi holds for a validated box): the
        // same value, NaN included.
        let clamp = |y: f64, l: f64, u: f64| {
            let c = if y < l { l } else { y };
            if c > u { u } else { c }
        };
        // The Bernoulli draws on the integer bits (`Rng::uniform_below`: the same outcomes).
        let (p_cross, p_half, p_mut) = (
            UnitThreshold::new(self.crossover_prob),
            UnitThreshold::new(0.5),
            UnitThreshold::new(pm),
        );
        let mut c = 0;
        while c < m {
            let p1 = tournament(&s.pop.f, self.tournament, rng);
            let p2 = tournament(&s.pop.f, self.tournament, rng);
            let two = c + 1 < m;
            let cross = rng.uniform_below(p_cross);
            let (x1, x2) = (&s.pop.x[p1 * d..][..d], &s.pop.x[p2 * d..][..d]);
            let (child1, rest) = s.children[c * d..].split_at_mut(d);
            let mut child2 = if two { Some(&mut rest[..d]) } else { None };
            for k in 0..d {
                let (a, b) = (x1[k], x2[k]);
                let (mut y1, mut y2) = (a, b);
                if cross {
                    match self.crossover {
                        Crossover::Sbx { .. } => {
                            if rng.uniform_below(p_half) {
                                let u = rng.uniform();
                                let beta = if u <= 0.5 {
                                    (2.0 * u).powf(sbx_exp)
                                } else {
                                    (1.0 / (2.0 * (1.0 - u))).powf(sbx_exp)
                                };
                                y1 = 0.5 * ((1.0 + beta) * a + (1.0 - beta) * b);
                                y2 = 0.5 * ((1.0 - beta) * a + (1.0 + beta) * b);
                            }
                        }
                        Crossover::Blend { alpha } => {
                            let (mn, mx) = (a.min(b), a.max(b));
                            let i = mx - mn;
                            y1 = rng.range(mn - alpha * i, mx + alpha * i);
                            y2 = rng.range(mn - alpha * i, mx + alpha * i);
                        }
                    }
                }
                let range = hi[k] - lo[k];
                for y in [&mut y1, &mut y2] {
                    if rng.uniform_below(p_mut) {
                        match self.mutation {
                            Mutation::Polynomial { .. } => {
                                let u = rng.uniform();
                                let delta = if u < 0.5 {
                                    (2.0 * u).powf(pm_exp) - 1.0
                                } else {
                                    1.0 - (2.0 * (1.0 - u)).powf(pm_exp)
                                };
                                *y += delta * range;
                            }
                            Mutation::Gaussian { sigma0 } => {
                                *y += sigma0 * (1.0 - progress) * range * rng.normal();
                            }
                        }
                    }
                }
                child1[k] = clamp(y1, lo[k], hi[k]);
                if let Some(ch2) = child2.as_deref_mut() {
                    ch2[k] = clamp(y2, lo[k], hi[k]);
                }
            }
            c += 2;
        }
        ctx.eval.evaluate(&s.children, &mut s.children_f);
        sort_indices(&s.pop.f, &mut s.order);
        for (slot, &i) in s.order.iter().take(e).enumerate() {
            s.next.f[slot] = s.pop.f[i];
            s.next.x[slot * d..(slot + 1) * d].copy_from_slice(s.pop.row(i));
        }
        s.next.f[e..].copy_from_slice(&s.children_f);
        s.next.x[e * d..].copy_from_slice(&s.children);
        std::mem::swap(&mut s.pop, &mut s.next);
        s.best.update(&s.children, &s.children_f, d);
    }
}
