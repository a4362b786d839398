//! # metaheuristics
//!
//! Population metaheuristics — GWO, the seed paper's IGWO (HGWO-SA reconstruction), the
//! dimension-learning I-GWO, SMA, a real-coded GA, inertia-weight PSO, GOA and QPSO —
//! behind one optimiser API in the style of `argmin`:
//!
//! * a [`Problem`] is a box-bounded continuous objective evaluated a population at a time
//!   (rayon-parallel by default), with evaluations counted and NaN treated as `+∞`;
//! * a [`Solver`] is one parameter struct per algorithm (defaults from the original
//!   papers) with its own state struct; [`Solver::step`] advances one iteration;
//! * the [`Executor`] owns the loop, the [`Budget`] (iterations or evaluations),
//!   termination, [`Observer`]s and [`Checkpoint`]s, and returns an [`OptResult`].
//!
//! Every run is seeded ([`rng::Rng`]: xoshiro256++ lanes seeded by ChaCha8) and bit-identical whatever the number of
//! threads: an iteration draws all its random numbers and builds all candidates
//! sequentially, evaluates them in parallel into index-addressed slots, and then updates
//! its state sequentially in index order.
//!
//! ```
//! use metaheuristics::{Bounds, Budget, Evaluation, Executor, FnProblem, Qpso};
//! let p = FnProblem::new(Bounds::uniform(4, -5.0, 5.0).unwrap(), |x: &[f64]| {
//!     x.iter().map(|v| (v - 1.0).powi(2)).sum()
//! });
//! let r = Executor::new(&p, Qpso::default(), 20)
//!     .budget(Budget::Evaluations(2_000))
//!     .evaluation(Evaluation::Sequential)
//!     .initial_positions(vec![vec![0.9; 4]]) // warm start
//!     .seed(1)
//!     .run()
//!     .unwrap();
//! assert!(r.best_cost < 1e-6);
//! ```
//!
//! See `docs/metaheuristics.md` for the equations, the defaults, where public
//! implementations differ, and the comparison with mealpy/niapy.

// Numerical kernels index several parallel arrays with the same loop variable.
#![allow(clippy::needless_range_loop)]

pub mod algorithms;
pub mod benchmarks;
mod core;
mod error;
mod executor;
mod problem;
pub mod rng;
pub mod simd;
pub mod study;

pub use crate::algorithms::ga::{Crossover, Ga, GaState, Mutation};
pub use crate::algorithms::goa::{Goa, GoaDistance, GoaState};
pub use crate::algorithms::gwo::{Gwo, GwoState, HgwoSa, LeaderMode, Leaders};
pub use crate::algorithms::igwo_dlh::{IgwoDlh, IgwoDlhState};
pub use crate::algorithms::pso::{Pso, PsoBoundary, PsoState};
pub use crate::algorithms::qpso::{Qpso, QpsoState};
pub use crate::algorithms::random_search::{RandomSearch, RandomSearchState};
pub use crate::algorithms::sma::{Sma, SmaState, sma_weights};
pub use crate::core::{
    Best, Context, Population, Solver, SolverState, argmin, clip_rows, midpoint_repair,
    sort_indices,
};
pub use crate::error::{Error, Result, Source};
pub use crate::executor::{
    BestSoFar, Budget, Checkpoint, Control, Executor, HistoryObserver, IterationRecord, Observer,
    OptResult, Run, Termination,
};
pub use crate::problem::{
    Bounds, Evaluated, Evaluation, Evaluator, FnProblem, Problem, row_by_row, row_by_row_bounded,
};
