//! Uniform random search: the baseline every metaheuristic must beat.

use crate::core::{Best, Context, Population, Solver, SolverState};
use serde::{Deserialize, Serialize};

/// Draws `N` uniform points in the box per iteration and keeps the best.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RandomSearch;

/// State of [`RandomSearch`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RandomSearchState {
    /// The last sample.
    pub pop: Population,
    /// Best so far.
    pub best: Best,
    /// Per-candidate evaluation bounds (scratch of one step).
    #[serde(skip)]
    bound: Vec<f64>,
}

impl SolverState for RandomSearchState {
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

impl Solver for RandomSearch {
    type State = RandomSearchState;

    fn name(&self) -> &'static str {
        "random"
    }

    fn init(&self, pop: Population, _ctx: &mut Context<'_, '_>) -> RandomSearchState {
        RandomSearchState {
            best: Best::of(&pop),
            bound: vec![f64::INFINITY; pop.n],
            pop,
        }
    }

    fn step(&self, s: &mut RandomSearchState, ctx: &mut Context<'_, '_>) {
        let d = s.pop.d;
        let b = ctx.eval.bounds();
        for (j, x) in s.pop.x.iter_mut().enumerate() {
            *x = ctx.rng.range(b.lower()[j % d], b.upper()[j % d]);
        }
        // Bound: only a sample better than the best so far matters, unless the
        // population's costs (the last sample's) are needed.
        let bound = if ctx.eval.population_costs_needed() {
            f64::INFINITY
        } else {
            s.best.f
        };
        s.bound.clear();
        s.bound.resize(s.pop.n, bound);
        ctx.eval.evaluate_bounded(&s.pop.x, &s.bound, &mut s.pop.f);
        s.best.update(&s.pop.x, &s.pop.f, d);
    }
}
