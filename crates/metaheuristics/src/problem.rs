//! Problems: box-bounded continuous objectives evaluated a population at a time.

use crate::error::{Error, Result};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// A box `[lower, upper]` in `R^D`, every component finite with `lower < upper`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bounds {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl Bounds {
    /// Checked constructor: errors name the component and the rule broken.
    pub fn new(lower: Vec<f64>, upper: Vec<f64>) -> Result<Self> {
        if lower.len() != upper.len() {
            return Err(Error::BoundsLengthMismatch {
                lower: lower.len(),
                upper: upper.len(),
            });
        }
        if lower.is_empty() {
            return Err(Error::EmptyBounds);
        }
        for (index, (&l, &u)) in lower.iter().zip(&upper).enumerate() {
            if !l.is_finite() || !u.is_finite() || !(u - l).is_finite() {
                return Err(Error::NonFiniteBound {
                    index,
                    lower: l,
                    upper: u,
                });
            }
            if l >= u {
                return Err(Error::InvertedBound {
                    index,
                    lower: l,
                    upper: u,
                });
            }
        }
        Ok(Self { lower, upper })
    }

    /// The same interval `[lo, hi]` in every one of `dim` components.
    pub fn uniform(dim: usize, lo: f64, hi: f64) -> Result<Self> {
        Self::new(vec![lo; dim], vec![hi; dim])
    }

    /// Dimension `D`.
    #[inline]
    pub fn dim(&self) -> usize {
        self.lower.len()
    }

    /// Lower bounds.
    #[inline]
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// Upper bounds.
    #[inline]
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// Whether `x` lies in the closed box.
    pub fn contains(&self, x: &[f64]) -> bool {
        x.len() == self.dim()
            && x.iter()
                .zip(self.lower.iter().zip(&self.upper))
                .all(|(&v, (&l, &u))| v >= l && v <= u)
    }

    /// Clips `x` into the box componentwise; NaN components go to the box centre.
    #[inline]
    pub fn clip(&self, x: &mut [f64]) {
        // Branch-free (vectorisable): clamp by two compare-selects (one `maxpd`/`minpd`
        // each: unlike `f64::max` they need no NaN fix-up), then the centre for NaN.
        for ((v, &l), &u) in x.iter_mut().zip(&self.lower).zip(&self.upper) {
            let c = if *v > l { *v } else { l };
            let c = if c < u { c } else { u };
            *v = if v.is_nan() { 0.5 * (l + u) } else { c };
        }
    }
}

/// A box-bounded continuous objective to be **minimised**.
///
/// Implement [`Problem::bounds`] and [`Problem::cost`]; the executor calls
/// [`Problem::cost_batch`] once per iteration with the whole population (row-major,
/// `N × D`), which by default evaluates the rows in parallel with rayon when asked to,
/// writing `out[i]` for row `i` (so the result never depends on the thread count).
/// Override `cost_batch` to batch differently (SIMD, GPU, a process pool).
///
/// A cost that is NaN is treated as `+∞` by the executor (documented treatment: a
/// diverging simulation is the worst possible candidate; it can never become the best).
///
/// ```
/// use metaheuristics::{Bounds, Problem};
/// struct Quadratic { bounds: Bounds }
/// impl Problem for Quadratic {
///     fn bounds(&self) -> &Bounds { &self.bounds }
///     fn cost(&self, x: &[f64]) -> f64 { x.iter().map(|v| v * v).sum() }
/// }
/// let p = Quadratic { bounds: Bounds::uniform(3, -1.0, 1.0).unwrap() };
/// assert_eq!(p.cost(&[0.0, 0.0, 1.0]), 1.0);
/// ```
pub trait Problem: Sync {
    /// The search box; its length is the dimension.
    fn bounds(&self) -> &Bounds;

    /// Cost of one point `x` (`x.len() == self.bounds().dim()`, `x` inside the box).
    fn cost(&self, x: &[f64]) -> f64;

    /// Costs of the rows of `xs` (`xs.len() == out.len() * D`) into `out`.
    fn cost_batch(&self, xs: &[f64], out: &mut [f64], parallel: bool) {
        let d = self.bounds().dim();
        if parallel && out.len() > 1 {
            xs.par_chunks_exact(d)
                .zip(out.par_iter_mut())
                .for_each(|(x, o)| *o = self.cost(x));
        } else {
            for (x, o) in xs.chunks_exact(d).zip(out.iter_mut()) {
                *o = self.cost(x);
            }
        }
    }
}

impl<P: Problem + ?Sized> Problem for &P {
    fn bounds(&self) -> &Bounds {
        (**self).bounds()
    }
    fn cost(&self, x: &[f64]) -> f64 {
        (**self).cost(x)
    }
    fn cost_batch(&self, xs: &[f64], out: &mut [f64], parallel: bool) {
        (**self).cost_batch(xs, out, parallel)
    }
}

/// A [`Problem`] made of a box and a closure.
pub struct FnProblem<F> {
    bounds: Bounds,
    f: F,
}

impl<F: Fn(&[f64]) -> f64 + Sync> FnProblem<F> {
    /// Wraps the closure `f` over `bounds`.
    pub fn new(bounds: Bounds, f: F) -> Self {
        Self { bounds, f }
    }
}

impl<F: Fn(&[f64]) -> f64 + Sync> Problem for FnProblem<F> {
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }
    fn cost(&self, x: &[f64]) -> f64 {
        (self.f)(x)
    }
}

/// How the executor evaluates a population.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Evaluation {
    /// In the calling thread (lowest overhead: cheap objectives, tight loops such as MPC).
    Sequential,
    /// With rayon on the current pool (for expensive objectives such as closed-loop
    /// simulations) **when the objective is expensive enough to gain from it**: the
    /// first batch of a run (the initial population) is evaluated sequentially and timed;
    /// if one evaluation took less than [`Evaluation::PARALLEL_THRESHOLD`] on average the
    /// run stays sequential (a rayon dispatch costs several µs, more than a whole cheap
    /// benchmark population), otherwise every later batch uses rayon.
    /// Results are identical to `Sequential` either way.
    #[default]
    Parallel,
}

impl Evaluation {
    /// Below this cost of one evaluation, [`Evaluation::Parallel`] evaluates sequentially.
    pub const PARALLEL_THRESHOLD: std::time::Duration = std::time::Duration::from_micros(20);
}

/// Counts evaluations and maps NaN to `+∞`; handed to solvers by the executor.
#[derive(Clone)]
pub struct Evaluator<'a> {
    problem: &'a dyn Problem,
    evaluations: u64,
    /// `Some(parallel)` once the first evaluation has been timed.
    parallel: Option<bool>,
}

impl<'a> Evaluator<'a> {
    /// An evaluator over `problem`.
    pub fn new(problem: &'a dyn Problem, mode: Evaluation) -> Self {
        Self {
            problem,
            evaluations: 0,
            parallel: (mode == Evaluation::Sequential).then_some(false),
        }
    }

    /// Whether populations are evaluated with rayon (`None`: not decided yet, i.e.
    /// [`Evaluation::Parallel`] before the first evaluation).
    pub fn is_parallel(&self) -> Option<bool> {
        self.parallel
    }

    /// Evaluations made so far.
    #[inline]
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    pub(crate) fn set_evaluations(&mut self, n: u64) {
        self.evaluations = n;
    }

    /// The problem's box.
    #[inline]
    pub fn bounds(&self) -> &Bounds {
        self.problem.bounds()
    }

    /// Evaluates the rows of `xs` into `out` (NaN ⇒ `+∞`) and counts them.
    pub fn evaluate(&mut self, xs: &[f64], out: &mut [f64]) {
        debug_assert_eq!(xs.len(), out.len() * self.problem.bounds().dim());
        match self.parallel {
            Some(parallel) => self.problem.cost_batch(xs, out, parallel),
            None => {
                // The first batch (the initial population) is evaluated sequentially and
                // timed to decide whether rayon pays (see `Evaluation::Parallel`).
                let t = std::time::Instant::now();
                self.problem.cost_batch(xs, out, false);
                let per = t.elapsed() / out.len().max(1) as u32;
                self.parallel = Some(per >= Evaluation::PARALLEL_THRESHOLD);
            }
        }
        for o in out.iter_mut() {
            if o.is_nan() {
                *o = f64::INFINITY;
            }
        }
        self.evaluations += out.len() as u64;
    }
}
