//! Quantum-behaved particle swarm optimisation (Sun, Feng & Xu 2004; Sun, Xu & Feng 2004).

use super::pso::update_pbest;
use crate::core::{Best, Context, Population, Solver, SolverState};
use crate::error::{Error, Result};
use crate::rng::{u64_to_unit, u64_to_unit_open0};
use serde::{Deserialize, Serialize};

/// QPSO in its mean-best form (Sun, Xu & Feng 2004, IEEE CIS):
/// `M = mean_i P_i`, `p = φ P_i + (1 − φ) G` (φ ~ U(0,1) per dimension),
/// `x = p ± β_t |M − x| ln(1/u)` (`u ∈ (0,1]`, sign ±1 with probability ½), clip,
/// greedy personal bests, synchronous global best.
/// `β_t = β_end + (β_start − β_end)(T − t)/T` (1.0 → 0.5, the usual linear schedule).
///
/// Small-budget tight loops (MPC): run it with [`crate::Evaluation::Sequential`] and pass
/// the previous solution with [`crate::Executor::initial_positions`] (warm start).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Qpso {
    /// Contraction–expansion coefficient at `t = 0` (1.0).
    pub beta_start: f64,
    /// Contraction–expansion coefficient at `t = T` (0.5).
    pub beta_end: f64,
}

impl Default for Qpso {
    fn default() -> Self {
        Self {
            beta_start: 1.0,
            beta_end: 0.5,
        }
    }
}

/// State of [`Qpso`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QpsoState {
    /// Current positions and costs.
    pub pop: Population,
    /// Personal bests.
    pub pbest: Population,
    /// Global best.
    pub best: Best,
    /// β of the last iteration.
    pub beta: f64,
    mbest: Vec<f64>,
    cand: Vec<f64>,
    /// The candidates' costs (scratch of one step, not checkpointed: with bound-aware
    /// evaluation a discarded candidate's slot may hold a lower bound).
    #[serde(skip)]
    cand_f: Vec<f64>,
    bits: Vec<u64>,
    /// Per-candidate evaluation bounds (scratch of one step).
    #[serde(skip)]
    bound: Vec<f64>,
}

impl SolverState for QpsoState {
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

impl Solver for Qpso {
    type State = QpsoState;

    fn name(&self) -> &'static str {
        "qpso"
    }

    fn validate(&self) -> Result<()> {
        // Sun et al. 2012 (Evol. Comput. 20(3)): a particle converges only for β < e^γ ≈ 1.781.
        let limit = 0.577_215_664_901_532_9_f64.exp();
        for (v, name) in [
            (self.beta_start, "Qpso.beta_start"),
            (self.beta_end, "Qpso.beta_end"),
        ] {
            if !(v > 0.0 && v < limit) {
                return Err(Error::Parameter {
                    name,
                    value: v,
                    allowed: "0 < beta < e^gamma = 1.781 (Sun et al. 2012)",
                });
            }
        }
        Ok(())
    }

    fn init(&self, pop: Population, _ctx: &mut Context<'_, '_>) -> QpsoState {
        let (n, d) = (pop.n, pop.d);
        QpsoState {
            best: Best::of(&pop),
            pbest: pop.clone(),
            beta: self.beta_start,
            mbest: vec![0.0; d],
            cand: vec![0.0; n * d],
            cand_f: vec![0.0; n],
            bits: vec![0; 2 * n * d],
            bound: vec![f64::INFINITY; n],
            pop,
        }
    }

    fn step(&self, s: &mut QpsoState, ctx: &mut Context<'_, '_>) {
        let (n, d) = (s.pop.n, s.pop.d);
        s.beta = self.beta_end + (self.beta_start - self.beta_end) * (1.0 - ctx.progress());
        s.mbest.fill(0.0);
        for i in 0..n {
            for k in 0..d {
                s.mbest[k] += s.pbest.x[i * d + k];
            }
        }
        for m in &mut s.mbest {
            *m /= n as f64;
        }
        let bounds = ctx.eval.bounds();
        // Two words per particle and dimension: φ from the first; `u` from the top 52 bits
        // of the second and the sign from its lowest bit (independent bits, so the same
        // distribution as three separate draws).
        s.bits.resize(2 * n * d, 0);
        ctx.rng.fill_u64(&mut s.bits);
        let beta = s.beta;
        for i in 0..n {
            let row = i * d..(i + 1) * d;
            let (pb, x, y) = (
                &s.pbest.x[row.clone()],
                &s.pop.x[row.clone()],
                &mut s.cand[row],
            );
            let w = &s.bits[2 * i * d..2 * (i + 1) * d];
            let g = &s.best.x[..d];
            let m = &s.mbest[..d];
            for k in 0..d {
                let phi = u64_to_unit(w[2 * k]);
                let p = phi * pb[k] + (1.0 - phi) * g[k];
                let u = u64_to_unit_open0(w[2 * k + 1]);
                let step = beta * (m[k] - x[k]).abs() * (1.0 / u).ln();
                y[k] = if w[2 * k + 1] & 1 == 0 {
                    p + step
                } else {
                    p - step
                };
            }
            bounds.clip(y);
        }
        // Bounds: as PSO without greedy moves, a cost matters only below the personal best
        // unless the population's costs are needed.
        s.cand_f.resize(n, 0.0);
        s.bound.resize(n, f64::INFINITY);
        if ctx.eval.population_costs_needed() {
            s.bound.fill(f64::INFINITY);
        } else {
            s.bound.copy_from_slice(&s.pbest.f);
        }
        ctx.eval.evaluate_bounded(&s.cand, &s.bound, &mut s.cand_f);
        s.pop.x.copy_from_slice(&s.cand);
        s.pop.f.copy_from_slice(&s.cand_f);
        update_pbest(&mut s.pbest, &s.cand, &s.cand_f);
        s.best.update(&s.pbest.x, &s.pbest.f, d);
    }
}
