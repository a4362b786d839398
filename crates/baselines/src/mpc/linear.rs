//! The linearised-model MPC (`docs/baselines.md#2-the-linear-mpc-clarabel`) with clarabel as the QP
//! solver: the cross-check of what QPSO reaches on the same horizon problem.
//!
//! At a control instant, from an initial plan z̄ (the better of the shifted previous optimum
//! and the computed-torque plan), each SQP iteration
//!
//! 1. linearises the nominal discrete map and the output maps along the trajectory of z̄:
//!    the stacked tracking residuals r(z) (pose errors with wrapped angles, earth-frame rate
//!    errors J(η̂)ν̂ − η̇_d, both scaled) are replaced by r(z̄) + G (z − z̄), with the condensed
//!    sensitivity G = ∂r/∂z by central differences of the rollout (this is the product of
//!    the stage Jacobians A_k, B_k and the output Jacobians, formed without writing them);
//! 2. keeps the input terms exactly (they are quadratic in z);
//! 3. solves the convex QP  min ‖r̄ + G(ζ − ζ̄)‖² + J_u(ζ)  s.t. −1 ≤ ζ ≤ 1 in the
//!    normalised variables ζ = z ⊘ τ_max with clarabel's interior-point method;
//! 4. evaluates the true nonlinear cost at the QP's solution and backtracks (halving the step
//!    towards ζ̄, up to 4 times) until it decreases — a Gauss–Newton SQP with line search.
//!
//! The returned cost is always the nonlinear J(z) of [`HorizonProblem::cost_of`], so it is
//! directly comparable with QPSO's.

use super::QpsoMpcParams;
use super::controller::{InstantSolver, Mpc};
use super::horizon::HorizonProblem;
use crate::BaselineError;
use auv_core::Tau;
use auv_dynamics::Remus;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use nalgebra::{DMatrix, DVector};

/// Central-difference step in normalised input units (a fraction of τ_max).
const FD_STEP: f64 = 1e-5;
/// Backtracking halvings per SQP iteration.
const LINE_SEARCH_STEPS: usize = 4;

/// The result of the linearised solve.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearPlan {
    /// The plan z (absolute forces).
    pub z: Vec<f64>,
    /// Its nonlinear cost J(z).
    pub cost: f64,
    /// The nonlinear cost of the initial plan.
    pub initial_cost: f64,
    /// The QP model's cost at the last QP solution (the linearised prediction of J).
    pub model_cost: f64,
    /// Nominal-model rollouts spent (finite differences and line searches included).
    pub rollouts: u64,
    /// SQP iterations whose QP clarabel solved.
    pub qp_solves: usize,
}

/// Solves the horizon problem by `iterations` SQP iterations from `z0` (see the module
/// docs). Errors: a QP clarabel cannot set up or solve, or a non-finite linearisation.
pub fn solve_linearised(
    problem: &HorizonProblem<'_>,
    z0: &[f64],
    iterations: usize,
) -> Result<LinearPlan, BaselineError> {
    let n = problem.dim();
    let m = 12 * problem.horizon();
    let nc = problem.control_horizon();
    let tau_max = *problem.tau_max();
    let scale: Vec<f64> = (0..n).map(|i| tau_max[i % 6]).collect();
    let to_z = |zeta: &[f64]| -> Vec<f64> { zeta.iter().zip(&scale).map(|(a, s)| a * s).collect() };
    let mut zeta: Vec<f64> = z0
        .iter()
        .zip(&scale)
        .map(|(a, s)| (a / s).clamp(-1.0, 1.0))
        .collect();
    let mut rollouts = 0u64;
    let mut cost = problem.cost_of(&to_z(&zeta));
    rollouts += 1;
    let initial_cost = cost;
    let mut model_cost = f64::NAN;
    let mut qp_solves = 0;

    // The input terms in normalised variables: J_u(ζ) = ζᵀ H_u ζ + g_uᵀ ζ + const, exact.
    // w_u Σ_b Σ_i a_i ζ_bi² + Σ_b Σ_i c_i (ζ_bi − ζ_(b−1)i)², with ζ_(−1) = τ_prev ⊘ τ_max.
    let probe = |f: &dyn Fn(&mut Vec<f64>)| {
        let mut z = vec![0.0; n];
        f(&mut z);
        problem.input_cost(&to_z(&z))
    };
    let c0 = probe(&|_| {});
    let mut h_u = DMatrix::<f64>::zeros(n, n);
    let mut g_u = DVector::<f64>::zeros(n);
    // Exact second-order expansion of a quadratic by probing (3 evaluations per entry pair
    // would be needed in general; the structure is block-tridiagonal, so probe it directly).
    for i in 0..n {
        let fp = probe(&|z| z[i] = 1.0);
        let fm = probe(&|z| z[i] = -1.0);
        h_u[(i, i)] = 0.5 * (fp + fm) - c0;
        g_u[i] = 0.5 * (fp - fm);
    }
    for b in 1..nc {
        for i in 0..6 {
            let (p, q) = (6 * b + i, 6 * (b - 1) + i);
            let fpq = probe(&|z| {
                z[p] = 1.0;
                z[q] = 1.0
            });
            let fp = probe(&|z| z[p] = 1.0);
            let fq = probe(&|z| z[q] = 1.0);
            let off = 0.5 * (fpq - fp - fq + c0);
            h_u[(p, q)] = off;
            h_u[(q, p)] = off;
        }
    }

    let mut r0 = vec![0.0; m];
    let mut rp = vec![0.0; m];
    let mut rm = vec![0.0; m];
    for _ in 0..iterations {
        // 1. Linearise along the current plan.
        let z_bar = to_z(&zeta);
        if !problem.residuals(&z_bar, &mut r0) {
            return Err(BaselineError::Linearisation {
                what: "linearisation point has a non-finite prediction",
            });
        }
        rollouts += 1;
        let mut g = DMatrix::<f64>::zeros(m, n);
        for j in 0..n {
            let mut zp = z_bar.clone();
            let mut zm = z_bar.clone();
            zp[j] += FD_STEP * scale[j];
            zm[j] -= FD_STEP * scale[j];
            let ok = problem.residuals(&zp, &mut rp) & problem.residuals(&zm, &mut rm);
            rollouts += 2;
            if !ok {
                return Err(BaselineError::Linearisation {
                    what: "finite-difference linearisation is not finite",
                });
            }
            for i in 0..m {
                g[(i, j)] = (rp[i] - rm[i]) / (2.0 * FD_STEP);
            }
        }
        // 2. QP: ½ζᵀPζ + qᵀζ with P = 2(GᵀG + H_u), q = 2Gᵀ(r̄ − Gζ̄) + g_u.
        let zb = DVector::from_column_slice(&zeta);
        let rb = DVector::from_column_slice(&r0);
        let gt = g.transpose();
        let p = (&gt * &g + &h_u) * 2.0;
        let q = &gt * (&rb - &g * &zb) * 2.0 + &g_u;
        let sol = solve_box_qp(&p, &q)?;
        qp_solves += 1;
        let lin = &rb + &g * (DVector::from_column_slice(&sol) - &zb);
        model_cost = lin.norm_squared() + problem.input_cost(&to_z(&sol));
        // 3. Line search on the nonlinear cost.
        let mut accepted = false;
        let mut alpha = 1.0;
        for _ in 0..=LINE_SEARCH_STEPS {
            let trial: Vec<f64> = zeta
                .iter()
                .zip(&sol)
                .map(|(a, b)| (a + alpha * (b - a)).clamp(-1.0, 1.0))
                .collect();
            let c = problem.cost_of(&to_z(&trial));
            rollouts += 1;
            if c < cost {
                cost = c;
                zeta = trial;
                accepted = true;
                break;
            }
            alpha *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    Ok(LinearPlan {
        z: to_z(&zeta),
        cost,
        initial_cost,
        model_cost,
        rollouts,
        qp_solves,
    })
}

/// min ½ζᵀPζ + qᵀζ s.t. −1 ≤ ζ ≤ 1, by clarabel (P symmetric positive semidefinite).
fn solve_box_qp(p: &DMatrix<f64>, q: &DVector<f64>) -> Result<Vec<f64>, BaselineError> {
    let n = q.len();
    let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
    for j in 0..n {
        for i in 0..=j {
            let v = 0.5 * (p[(i, j)] + p[(j, i)]);
            if v != 0.0 {
                rows.push(i);
                cols.push(j);
                vals.push(v);
            }
        }
    }
    let pm = CscMatrix::new_from_triplets(n, n, rows, cols, vals);
    let mut ai = Vec::with_capacity(2 * n);
    let mut aj = Vec::with_capacity(2 * n);
    let mut av = Vec::with_capacity(2 * n);
    for i in 0..n {
        ai.extend([i, n + i]);
        aj.extend([i, i]);
        av.extend([1.0, -1.0]);
    }
    let am = CscMatrix::new_from_triplets(2 * n, n, ai, aj, av);
    let b = vec![1.0; 2 * n];
    let cones = [NonnegativeConeT(2 * n)];
    let settings = DefaultSettingsBuilder::default().verbose(false).build()?;
    let mut solver = DefaultSolver::new(&pm, q.as_slice(), &am, &b, &cones, settings)?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(solver
            .solution
            .x
            .iter()
            .map(|v| v.clamp(-1.0, 1.0))
            .collect()),
        s => Err(BaselineError::ClarabelStatus(s)),
    }
}

/// The horizon solver of the linear MPC: from [`initial_plan`], `sqp_iterations` SQP
/// iterations of [`solve_linearised`] (deterministic: no random stream).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SqpSolver;

impl InstantSolver for SqpSolver {
    const NAME: &'static str = "linear-mpc";
    type Plan = LinearPlan;

    fn solve(
        &self,
        problem: &HorizonProblem<'_>,
        params: &QpsoMpcParams,
        previous: Option<&[f64]>,
        _instant: u64,
    ) -> Result<LinearPlan, BaselineError> {
        let z0 = initial_plan(problem, params, previous);
        solve_linearised(problem, &z0, params.sqp_iterations)
    }

    /// The rollouts: the solve's, plus 3 for the seeds of [`initial_plan`].
    fn summary(p: LinearPlan) -> (Vec<f64>, f64, f64, u64) {
        (p.z, p.cost, p.initial_cost, p.rollouts + 3)
    }
}

/// The linear MPC as a controller, `"linear-mpc"`: the same loop as [`crate::mpc::QpsoMpc`]
/// (control instants every `sample_time`, hold, offset-free correction, warm start) with the
/// horizon problem solved by [`SqpSolver`]; [`Mpc::plan`] returns a [`LinearPlan`].
pub type LinearMpc = Mpc<SqpSolver>;

impl LinearMpc {
    /// As [`crate::mpc::QpsoMpc::new`] (no random stream: the method is deterministic).
    pub fn new(
        params: QpsoMpcParams,
        nominal: &Remus,
        step: f64,
        tau_max: Tau,
    ) -> Result<Self, BaselineError> {
        Self::with_solver(params, nominal, step, tau_max, SqpSolver)
    }
}

/// The better (lower nonlinear cost) of the shifted previous optimum and the
/// computed-torque plan; the latter alone at the first instant.
pub fn initial_plan(
    problem: &HorizonProblem<'_>,
    params: &QpsoMpcParams,
    previous: Option<&[f64]>,
) -> Vec<f64> {
    let ct = problem.computed_torque_plan(params.seed_omega);
    match previous {
        Some(prev) => {
            let shifted = problem.shifted(prev);
            if problem.cost_of(&shifted) < problem.cost_of(&ct) {
                shifted
            } else {
                ct
            }
        }
        None => ct,
    }
}
