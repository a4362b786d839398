//! Grasshopper optimisation algorithm (Saremi, Mirjalili & Lewis 2017).

use crate::core::{Best, Context, Population, Solver, SolverState};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// How GOA measures the distance between two grasshoppers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum GoaDistance {
    /// As the authors' MATLAB code: coordinates in consecutive pairs `(d, d+1)`, each pair
    /// with its own 2-D distance and unit vector (an odd last coordinate forms a 1-D
    /// block instead of the code's padded dummy coordinate).
    #[default]
    Blocks2,
    /// Euclidean distance over all `D` coordinates (the paper's eq. 2.7; mealpy).
    Full,
}

/// Grasshopper Optimisation Algorithm, Saremi, Mirjalili & Lewis 2017 (Adv. Eng. Softw.
/// 105:30–47), eq. 2.7:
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
    /// The social force `s(r) = f e^{−r/ℓ} − e^{−r}` (eq. 2.3).
    #[inline]
    pub fn s(&self, r: f64) -> f64 {
        self.f * (-r / self.l).exp() - (-r).exp()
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
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::Parameter {
                    name,
                    value: v,
                    allowed: "a finite number > 0",
                });
            }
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
        let (n, d) = (pop.n, pop.d);
        GoaState {
            best: Best::of(&pop),
            c: self.c_max,
            social: vec![0.0; n * d],
            cand: vec![0.0; n * d],
            cand_f: vec![0.0; n],
            pop,
        }
    }

    fn step(&self, s: &mut GoaState, ctx: &mut Context<'_, '_>) {
        let (n, d) = (s.pop.n, s.pop.d);
        let c = self.c_max - ctx.progress() * (self.c_max - self.c_min);
        s.c = c;
        let bounds = ctx.eval.bounds();
        let (lo, hi) = (bounds.lower(), bounds.upper());
        s.social.fill(0.0);
        let block = match self.distance {
            GoaDistance::Blocks2 => 2,
            GoaDistance::Full => d,
        };
        // Pairwise terms, each pair once: s(·) is symmetric and the unit vector antisymmetric.
        for i in 0..n {
            for j in i + 1..n {
                let mut k0 = 0;
                while k0 < d {
                    let k1 = (k0 + block).min(d);
                    let mut dist2 = 0.0;
                    for k in k0..k1 {
                        let diff = s.pop.x[j * d + k] - s.pop.x[i * d + k];
                        dist2 += diff * diff;
                    }
                    let dist = dist2.sqrt();
                    let force = self.s(2.0 + dist % 2.0) / (dist + f64::EPSILON);
                    for k in k0..k1 {
                        let diff = s.pop.x[j * d + k] - s.pop.x[i * d + k];
                        let term = c * 0.5 * (hi[k] - lo[k]) * force * diff;
                        s.social[i * d + k] += term;
                        s.social[j * d + k] -= term;
                    }
                    k0 = k1;
                }
            }
        }
        let rng = &mut *ctx.rng;
        for i in 0..n {
            for k in 0..d {
                let z = if self.gaussian { rng.normal() } else { 1.0 };
                s.cand[i * d + k] = c * z * s.social[i * d + k] + s.best.x[k];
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
