//! Grasshopper optimisation algorithm (Saremi, Mirjalili & Lewis 2017).
//!
//! This file is the algorithm as published (eq. (2.7) in [`Goa`]'s step); the O(N²D)
//! social sum runs in [`kernel`], a fast form that is bit for bit the plain pair loop.

mod kernel;

use crate::algorithms::check_positive;
use crate::core::{Best, Context, Population, Solver, SolverState};
use crate::error::{Error, Result};
use kernel::ForceTable;
use serde::{Deserialize, Serialize};

/// How GOA measures the distance between two grasshoppers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum GoaDistance {
    /// As the authors' MATLAB code: coordinates in consecutive pairs `(d, d+1)`, each pair
    /// with its own 2-D distance and unit vector (an odd last coordinate forms a 1-D
    /// block instead of the code's padded dummy coordinate).
    #[default]
    Blocks2,
    /// Euclidean distance over all `D` coordinates (Saremi et al. (2017), eq. (2.7); mealpy).
    Full,
}

/// Grasshopper Optimisation Algorithm, Saremi, Mirjalili & Lewis 2017 (Adv. Eng. Softw.
/// 105:30–47), eq. (2.7):
/// `Y_i = c · Σ_{j≠i} c (u − l)/2 · s(2 + d_ij mod 2) · (x_j − x_i)/d_ij + T̂`,
/// `s(r) = f e^{−r/ℓ} − e^{−r}`, `c = c_max − t (c_max − c_min)/T`, target `T̂` = best so
/// far; clip; always replace (synchronous).
///
/// Defaults as the authors' code: `c_max = 1`, `c_min = 4e−5`, `f = 0.5`, `ℓ = 1.5`,
/// [`GoaDistance::Blocks2`]. mealpy's `OriginalGOA` = `Full`, `gaussian = true`,
/// `greedy = true`, `c_max = 2`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Goa {
    /// `c` at the start.
    pub c_max: f64,
    /// `c` at the last iteration.
    pub c_min: f64,
    /// Attraction intensity `f`.
    pub f: f64,
    /// Attractive length scale `ℓ`.
    pub l: f64,
    /// Distance mode.
    pub distance: GoaDistance,
    /// Multiply the social term componentwise by `N(0,1)` draws (mealpy). Default `false`.
    pub gaussian: bool,
    /// Replace a grasshopper only by a better candidate (mealpy). Default `false`.
    pub greedy: bool,
}

impl Default for Goa {
    fn default() -> Self {
        Self {
            c_max: 1.0,
            c_min: 4e-5,
            f: 0.5,
            l: 1.5,
            distance: GoaDistance::Blocks2,
            gaussian: false,
            greedy: false,
        }
    }
}

impl Goa {
    /// mealpy 3.0.3's `OriginalGOA`: distance over all coordinates, an extra `N(0,1)`
    /// factor per component of the social term, greedy replacement, `c_max = 2`.
    pub fn mealpy() -> Self {
        Self {
            c_max: 2.0,
            distance: GoaDistance::Full,
            gaussian: true,
            greedy: true,
            ..Self::default()
        }
    }
}

/// State of [`Goa`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GoaState {
    /// Current grasshoppers.
    pub pop: Population,
    /// Target (best so far).
    pub best: Best,
    /// `c` of the last iteration.
    pub c: f64,
    social: Vec<f64>,
    cand: Vec<f64>,
    cand_f: Vec<f64>,
    /// Scratch: positions transposed (`D × N`), pair distances and forces.
    xt: Vec<f64>,
    dist: Vec<f64>,
    force: Vec<f64>,
    /// Chebyshev coefficients of `s(2 + m)` (empty: evaluate `s` exactly).
    cheb: Vec<f64>,
}

impl SolverState for GoaState {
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

impl Goa {
    /// The social force `s(r) = f e^{−r/ℓ} − e^{−r}` (Saremi et al. (2017), eq. (2.3)).
    #[inline]
    pub fn s(&self, r: f64) -> f64 {
        self.f * (-r / self.l).exp() - (-r).exp()
    }

    /// The state of a run starting from `pop` (target: its best member; `c = c_max`).
    fn new_state(&self, pop: Population) -> GoaState {
        let (n, d) = (pop.n, pop.d);
        GoaState {
            best: Best::of(&pop),
            c: self.c_max,
            social: vec![0.0; n * d],
            cand: vec![0.0; n * d],
            cand_f: vec![0.0; n],
            xt: vec![0.0; n * d],
            dist: Vec::new(),
            force: Vec::new(),
            cheb: ForceTable::new(self).map_or(Vec::new(), |t| t.c.to_vec()),
            pop,
        }
    }
}

impl Solver for Goa {
    type State = GoaState;

    fn name(&self) -> &'static str {
        "goa"
    }

    fn validate(&self) -> Result<()> {
        for (v, name) in [
            (self.c_max, "Goa.c_max"),
            (self.c_min, "Goa.c_min"),
            (self.f, "Goa.f"),
            (self.l, "Goa.l"),
        ] {
            check_positive(v, name)?;
        }
        if self.c_min > self.c_max {
            return Err(Error::Parameter {
                name: "Goa.c_min",
                value: self.c_min,
                allowed: "c_min <= c_max",
            });
        }
        Ok(())
    }

    fn init(&self, pop: Population, _ctx: &mut Context<'_, '_>) -> GoaState {
        self.new_state(pop)
    }

    /// One iteration of eq. (2.7): `c` from its linear schedule; for every grasshopper the
    /// social sum `S_i = Σ_{j≠i} c (u − l)/2 · s(2 + d_ij mod 2) · (x_j − x_i)/d_ij`
    /// ([`kernel::social_sums`]); the candidate `Y_i = clip(c · S_i + T̂)` (times a
    /// componentwise `N(0,1)` draw with `gaussian`); all candidates evaluated at once; then
    /// every grasshopper replaced (synchronous; with `greedy` only by a better candidate)
    /// and the target `T̂` updated.
    fn step(&self, s: &mut GoaState, ctx: &mut Context<'_, '_>) {
        let (n, d) = (s.pop.n, s.pop.d);
        let c = self.c_max - ctx.progress() * (self.c_max - self.c_min);
        s.c = c;
        let bounds = ctx.eval.bounds();
        let block = match self.distance {
            GoaDistance::Blocks2 => 2,
            GoaDistance::Full => d,
        };
        kernel::social_sums(self, s, c, bounds.lower(), bounds.upper(), block);
        let rng = &mut *ctx.rng;
        for i in 0..n {
            for k in 0..d {
                let z = if self.gaussian { rng.normal() } else { 1.0 };
                s.cand[i * d + k] = c * z * s.social[k * n + i] + s.best.x[k];
            }
            bounds.clip(&mut s.cand[i * d..(i + 1) * d]);
        }
        ctx.eval.evaluate(&s.cand, &mut s.cand_f);
        if self.greedy {
            super::pso::update_pbest(&mut s.pop, &s.cand, &s.cand_f);
        } else {
            std::mem::swap(&mut s.pop.x, &mut s.cand);
            std::mem::swap(&mut s.pop.f, &mut s.cand_f);
        }
        s.best.update(&s.pop.x, &s.pop.f, d);
        if self.greedy {
            s.best.update(&s.cand, &s.cand_f, d);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::{Bounds, Evaluation, FnProblem};
    use crate::{Budget, Executor};

    /// The textbook step: eq. (2.7) with `s` evaluated directly (`exp`) and a plain loop
    /// over every `j ≠ i`; returns the candidates and, per component, `Σ_j |term|` (the
    /// scale of the rounding differences).
    fn textbook_step(
        goa: &Goa,
        x: &[f64],
        n: usize,
        d: usize,
        target: &[f64],
        c: f64,
        b: &Bounds,
    ) -> (Vec<f64>, Vec<f64>) {
        let block = match goa.distance {
            GoaDistance::Blocks2 => 2,
            GoaDistance::Full => d,
        };
        let (mut y, mut scale) = (vec![0.0; n * d], vec![0.0; n * d]);
        for i in 0..n {
            for k0 in (0..d).step_by(block) {
                let k1 = (k0 + block).min(d);
                for j in (0..n).filter(|&j| j != i) {
                    let dij = (k0..k1)
                        .map(|k| (x[j * d + k] - x[i * d + k]).powi(2))
                        .sum::<f64>()
                        .sqrt();
                    for k in k0..k1 {
                        let (l, u) = (b.lower()[k], b.upper()[k]);
                        let term = c * (u - l) / 2.0
                            * goa.s(2.0 + dij % 2.0)
                            * (x[j * d + k] - x[i * d + k])
                            / (dij + f64::EPSILON);
                        y[i * d + k] += term;
                        scale[i * d + k] += term.abs();
                    }
                }
            }
            for k in 0..d {
                y[i * d + k] = c * y[i * d + k] + target[k];
            }
            b.clip(&mut y[i * d..(i + 1) * d]);
        }
        (y, scale)
    }

    /// A whole step of [`Goa`] (through the executor) against the textbook step from the
    /// same population: equal to `1e-13 · c · Σ_j |term|` per component. The differences
    /// are the Chebyshev table (≤ 10⁻¹⁴ of the exponentials' size, `kernel`) and the
    /// summation order (pairs once each, in the kernel), both at rounding level.
    #[test]
    fn a_step_matches_the_textbook_o_n2_d_step() {
        for (goa, n, d) in [
            (Goa::default(), 9, 5),
            (Goa::default(), 12, 4),
            (
                Goa {
                    distance: GoaDistance::Full,
                    ..Goa::default()
                },
                10,
                3,
            ),
        ] {
            let b = Bounds::uniform(d, -4.0, 6.0).unwrap();
            let p = FnProblem::new(b.clone(), |x: &[f64]| {
                x.iter().map(|v| (v - 1.0).powi(2)).sum()
            });
            let mut ex = Executor::new(&p, goa.clone(), n)
                .budget(Budget::Iterations(10))
                .evaluation(Evaluation::Sequential)
                .seed(5);
            let mut run = ex.start().unwrap();
            for _ in 0..3 {
                let before = run.state().pop.x.clone();
                let target = run.state().best_position().to_vec();
                assert!(run.step());
                let c = run.state().c;
                let (want, scale) = textbook_step(&goa, &before, n, d, &target, c, &b);
                let got = &run.state().pop.x;
                for ((g, w), sc) in got.iter().zip(&want).zip(&scale) {
                    assert!(
                        (g - w).abs() <= 1e-13 * c * sc + 1e-15 * w.abs(),
                        "{:?} n {n} d {d}: {g} vs {w}",
                        goa.distance
                    );
                }
                assert_ne!(got, &before);
            }
        }
    }
}
