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

/// The result of a bound-aware evaluation ([`Problem::cost_bounded`]).
///
/// `AtLeast(v)` says that the exact cost is at least `v`, and is only returned when
/// `v >= bound`: the evaluation stopped as soon as it could prove that the candidate does
/// not beat the bound it was given. A solver that compares the value with a threshold no
/// larger than the bound therefore reaches the same decision with `v` as with the exact
/// cost (`docs/metaheuristics.md`, "Bound-aware evaluation").
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Evaluated {
    /// The exact cost.
    Exact(f64),
    /// A lower bound of the cost that has reached the bound asked for.
    AtLeast(f64),
}

impl Evaluated {
    /// The cost, or the lower bound.
    #[inline]
    pub fn value(self) -> f64 {
        match self {
            Evaluated::Exact(v) | Evaluated::AtLeast(v) => v,
        }
    }

    /// Whether the value is the exact cost.
    #[inline]
    pub fn is_exact(self) -> bool {
        matches!(self, Evaluated::Exact(_))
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
/// **Bound-aware evaluation.** Many decisions of an optimiser only need to know whether a
/// candidate beats a threshold known before it is evaluated (a personal best, the third
/// leader of a grey-wolf pack). Solvers pass such a bound per candidate; an objective that
/// can prove early that its cost will be at least the bound (a closed-loop cost that only
/// grows along the run) overrides [`Problem::cost_bounded`] to stop there and return
/// [`Evaluated::AtLeast`]. The default evaluates exactly, so every objective works
/// unchanged.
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

    /// Cost of `x`, or a proof that it is at least `bound`: `Exact(f)` with the exact cost
    /// `f` (whatever its relation to `bound`), or `AtLeast(v)` with `bound <= v <= f`. An
    /// infinite or NaN `bound` asks for the exact cost. The default is `Exact(self.cost(x))`.
    fn cost_bounded(&self, x: &[f64], bound: f64) -> Evaluated {
        let _ = bound;
        Evaluated::Exact(self.cost(x))
    }

    /// [`Problem::cost_bounded`] of the rows of `xs` with the bounds `bounds` (one per row)
    /// into `out` (`xs.len() == out.len() * D`, `bounds.len() == out.len()`), in parallel
    /// with rayon when `parallel` (each result written to its own index).
    fn cost_batch_bounded(
        &self,
        xs: &[f64],
        bounds: &[f64],
        out: &mut [Evaluated],
        parallel: bool,
    ) {
        row_by_row_bounded(self, xs, bounds, out, parallel);
    }

    /// Costs of the rows of `xs` (`xs.len() == out.len() * D`) into `out`.
    fn cost_batch(&self, xs: &[f64], out: &mut [f64], parallel: bool) {
        row_by_row(self, xs, out, parallel);
    }
}

/// The default [`Problem::cost_batch`]: [`Problem::cost`] of each row of `xs` into `out`, in
/// parallel with rayon when `parallel` (each result written to its own index). For an
/// override that batches some problems and falls back to this for the rest.
pub fn row_by_row<P: Problem + ?Sized>(problem: &P, xs: &[f64], out: &mut [f64], parallel: bool) {
    let d = problem.bounds().dim();
    if parallel && out.len() > 1 {
        xs.par_chunks_exact(d)
            .zip(out.par_iter_mut())
            .for_each(|(x, o)| *o = problem.cost(x));
    } else {
        for (x, o) in xs.chunks_exact(d).zip(out.iter_mut()) {
            *o = problem.cost(x);
        }
    }
}

/// The default [`Problem::cost_batch_bounded`]: [`Problem::cost_bounded`] of each row of `xs`
/// with its bound into `out`, in parallel with rayon when `parallel`.
pub fn row_by_row_bounded<P: Problem + ?Sized>(
    problem: &P,
    xs: &[f64],
    bounds: &[f64],
    out: &mut [Evaluated],
    parallel: bool,
) {
    let d = problem.bounds().dim();
    if parallel && out.len() > 1 {
        xs.par_chunks_exact(d)
            .zip(bounds.par_iter())
            .zip(out.par_iter_mut())
            .for_each(|((x, &b), o)| *o = problem.cost_bounded(x, b));
    } else {
        for ((x, &b), o) in xs.chunks_exact(d).zip(bounds).zip(out.iter_mut()) {
            *o = problem.cost_bounded(x, b);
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
    fn cost_bounded(&self, x: &[f64], bound: f64) -> Evaluated {
        (**self).cost_bounded(x, bound)
    }
    fn cost_batch_bounded(
        &self,
        xs: &[f64],
        bounds: &[f64],
        out: &mut [Evaluated],
        parallel: bool,
    ) {
        (**self).cost_batch_bounded(xs, bounds, out, parallel)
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
///
/// Solvers evaluate with [`Evaluator::evaluate`] (exact costs) or
/// [`Evaluator::evaluate_bounded`] (a bound per candidate: the value written is the exact
/// cost or a lower bound that reached the bound, see [`Evaluated`]). Whether bounds are
/// used at all, and whether the population's costs must stay exact for the statistics of
/// [`crate::IterationRecord`] and for checkpoints, is the executor's decision
/// ([`Evaluator::population_costs_needed`]).
#[derive(Clone)]
pub struct Evaluator<'a> {
    problem: &'a dyn Problem,
    evaluations: u64,
    /// `Some(parallel)` once the first evaluation has been timed.
    parallel: Option<bool>,
    /// Bounds are passed on to the problem (`false`: every evaluation is exact).
    bound_aware: bool,
    /// Every cost stored in a population must be exact.
    population_exact: bool,
    /// Evaluations that returned [`Evaluated::AtLeast`].
    stopped: u64,
    scratch: Vec<Evaluated>,
}

impl<'a> Evaluator<'a> {
    /// An evaluator over `problem`.
    pub fn new(problem: &'a dyn Problem, mode: Evaluation) -> Self {
        Self {
            problem,
            evaluations: 0,
            parallel: (mode == Evaluation::Sequential).then_some(false),
            bound_aware: true,
            population_exact: true,
            stopped: 0,
            scratch: Vec::new(),
        }
    }

    /// Sets whether bounds reach the problem (`false`: [`Evaluator::evaluate_bounded`] is
    /// [`Evaluator::evaluate`]) and whether population costs must stay exact.
    pub fn set_bounds_policy(&mut self, bound_aware: bool, population_exact: bool) {
        self.bound_aware = bound_aware;
        self.population_exact = population_exact;
    }

    /// Whether every cost a solver stores in its population (and so in
    /// [`crate::IterationRecord`]'s statistics and in checkpoints) must be exact. When
    /// `true`, a solver may ask for a bound only on candidates whose cost is discarded
    /// unless it beats the bound (a greedy replacement, a rejected Metropolis move); when
    /// `false`, also on candidates whose cost only feeds those statistics.
    #[inline]
    pub fn population_costs_needed(&self) -> bool {
        self.population_exact
    }

    /// Evaluations so far that stopped at their bound ([`Evaluated::AtLeast`]).
    #[inline]
    pub fn stopped_evaluations(&self) -> u64 {
        self.stopped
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

    /// Evaluates the rows of `xs` into `out` with one bound per row (`bounds[i]`, `+∞` for
    /// an exact cost): `out[i]` is the exact cost (NaN ⇒ `+∞`) or, when the problem could
    /// prove that the cost is at least `bounds[i]`, a lower bound `>= bounds[i]`. Counts
    /// them as evaluations. Without bound-aware evaluation (or before the first batch has
    /// decided on parallelism) this is [`Evaluator::evaluate`].
    pub fn evaluate_bounded(&mut self, xs: &[f64], bounds: &[f64], out: &mut [f64]) {
        debug_assert_eq!(bounds.len(), out.len());
        let Some(parallel) = self.parallel.filter(|_| self.bound_aware) else {
            self.evaluate(xs, out);
            return;
        };
        if bounds.iter().all(|b| b.is_nan() || *b == f64::INFINITY) {
            self.evaluate(xs, out);
            return;
        }
        debug_assert_eq!(xs.len(), out.len() * self.problem.bounds().dim());
        self.scratch.clear();
        self.scratch.resize(out.len(), Evaluated::Exact(0.0));
        self.problem
            .cost_batch_bounded(xs, bounds, &mut self.scratch, parallel);
        for ((o, e), &b) in out.iter_mut().zip(&self.scratch).zip(bounds) {
            match *e {
                Evaluated::Exact(v) => *o = if v.is_nan() { f64::INFINITY } else { v },
                Evaluated::AtLeast(v) => {
                    debug_assert!(v >= b, "a lower bound {v} below its bound {b}");
                    *o = if v.is_nan() { f64::INFINITY } else { v };
                    self.stopped += 1;
                }
            }
        }
        self.evaluations += out.len() as u64;
    }
}
