//! What both MPC controllers share: the control instants and the hold between them, the
//! offset-free correction d̂, the shifted warm start, the last applied input.

use super::QpsoMpcParams;
use super::horizon::{HorizonProblem, NONFINITE_COST, check_tau_max};
use crate::BaselineError;
use auv_core::{ControlInput, ControlOutput, Measurement, Nu, Reference, Tau, saturate_direction};
use auv_dynamics::Remus;

/// What the last control instants computed, for logs, tests and benches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MpcDiagnostics {
    /// Control instants (re-plans) since the last reset.
    pub instants: u64,
    /// Optimum cost J(z*) of the last instant (NaN before the first).
    pub last_cost: f64,
    /// Lowest cost among the seeds of the last instant (shifted previous optimum,
    /// computed-torque plan; NaN before the first instant or without seeds).
    pub last_seed_cost: f64,
    /// Nominal-model rollouts of the last instant.
    pub last_rollouts: u64,
    /// Rollouts since the last reset.
    pub rollouts: u64,
    /// The correction d̂ (body acceleration) in use.
    pub d_hat: Nu,
    /// Instants whose solver failed (the controller then applied its best seed).
    pub failures: u64,
    /// Instants whose applied input touched the box |τ| ≤ τ_max on some axis.
    pub saturated_instants: u64,
}

impl Default for MpcDiagnostics {
    fn default() -> Self {
        Self {
            instants: 0,
            last_cost: f64::NAN,
            last_seed_cost: f64::NAN,
            last_rollouts: 0,
            rollouts: 0,
            d_hat: Nu::zeros(),
            failures: 0,
            saturated_instants: 0,
        }
    }
}

/// What a horizon solver returns to the loop: the plan, its cost, the best seed's cost
/// and the rollouts spent.
pub(crate) type Solved = (Vec<f64>, f64, f64, u64);

/// The receding-horizon loop around a horizon solver.
#[derive(Debug, Clone)]
pub(crate) struct MpcLoop {
    pub params: QpsoMpcParams,
    pub model: Remus,
    pub tau_max: Tau,
    pub step: f64,
    pub d_hat: Nu,
    /// Bound of |d̂| per axis: the acceleration authority Σ_j |M₀⁻¹|_ij τ_max,j.
    d_max: Nu,
    nu_pred: Option<Nu>,
    next_instant: Option<f64>,
    held: ControlOutput,
    pub tau_prev: Tau,
    pub previous: Option<Vec<f64>>,
    pub diag: MpcDiagnostics,
}

impl MpcLoop {
    pub fn new(
        params: QpsoMpcParams,
        nominal: &Remus,
        step: f64,
        tau_max: Tau,
    ) -> Result<Self, BaselineError> {
        params.validate()?;
        check_tau_max(&tau_max)?;
        if !(step.is_finite() && step > 0.0) {
            return Err(BaselineError::invalid(
                "step",
                step,
                "must be finite and > 0 (s)",
            ));
        }
        let ratio = params.sample_time / step;
        if ratio.round() < 1.0 || (ratio - ratio.round()).abs() > 1e-6 * ratio {
            return Err(BaselineError::invalid(
                "sample_time",
                params.sample_time,
                format!("must be a positive integer multiple of the step ({step} s)"),
            ));
        }
        let d_max = nominal.mass_matrix_inv().abs() * tau_max;
        Ok(Self {
            params,
            model: nominal.clone(),
            tau_max,
            step,
            d_hat: Nu::zeros(),
            d_max,
            nu_pred: None,
            next_instant: None,
            held: ControlOutput {
                input: ControlInput::Generalized(Tau::zeros()),
                saturated: false,
            },
            tau_prev: Tau::zeros(),
            previous: None,
            diag: MpcDiagnostics::default(),
        })
    }

    pub fn reset(&mut self) {
        self.d_hat = Nu::zeros();
        self.nu_pred = None;
        self.next_instant = None;
        self.held = ControlOutput {
            input: ControlInput::Generalized(Tau::zeros()),
            saturated: false,
        };
        self.tau_prev = Tau::zeros();
        self.previous = None;
        self.diag = MpcDiagnostics::default();
    }

    /// `true` when `t` is a control instant: the first call, and then every T_s (with half
    /// a closed-loop step of tolerance for the rounding of t = k·h).
    pub fn due(&self, t: f64) -> bool {
        match self.next_instant {
            None => true,
            Some(next) => t >= next - 0.5 * self.step,
        }
    }

    pub fn held(&self) -> ControlOutput {
        self.held
    }

    /// The feedback correction (`docs/baselines.md#1-qpso-mpc-what-it-is`) at a control instant:
    /// d̂ ← d̂ + α_d (ν_k − ν̂_{k|k−1}) / T_s (a non-finite result resets d̂ to 0).
    pub fn correct(&mut self, measured: &Measurement) {
        if !self.params.offset_free {
            return;
        }
        if let Some(pred) = self.nu_pred {
            let step = (measured.nu - pred) * (self.params.alpha_d / self.params.sample_time);
            self.d_hat += step;
            if !self.d_hat.iter().all(|v| v.is_finite()) {
                self.d_hat = Nu::zeros();
            }
            self.d_hat = self.d_hat.zip_map(&self.d_max, |d, m| d.clamp(-m, m));
        }
        self.diag.d_hat = self.d_hat;
    }

    /// Discards the correction (after a plan whose every candidate diverged: d̂ is then
    /// the likeliest culprit).
    pub fn discard_correction(&mut self) {
        self.d_hat = Nu::zeros();
        self.nu_pred = None;
        self.diag.d_hat = self.d_hat;
        self.diag.failures += 1;
    }

    /// The horizon problem at this instant (current d̂ and last applied input).
    pub fn problem(
        &self,
        t: f64,
        measured: &Measurement,
        reference: &dyn Reference,
    ) -> Result<HorizonProblem<'_>, BaselineError> {
        HorizonProblem::new(
            &self.params,
            &self.model,
            &self.tau_max,
            t,
            measured,
            reference,
            &self.d_hat,
            &self.tau_prev,
        )
    }

    /// One control instant: correction, horizon problem, `solve` (on failure: the better
    /// seed; if every candidate diverged with d̂ ≠ 0: d̂ discarded and one re-solve), then
    /// [`MpcLoop::commit`].
    pub fn run_instant<F>(
        &mut self,
        t: f64,
        measured: &Measurement,
        reference: &dyn Reference,
        solve: F,
    ) -> ControlOutput
    where
        F: Fn(&HorizonProblem<'_>, Option<&[f64]>, &QpsoMpcParams) -> Result<Solved, BaselineError>,
    {
        self.correct(measured);
        let mut spent = 0;
        for attempt in 0..2 {
            let mut failed = false;
            let (z, cost, seed_cost, rollouts, nu_pred) = {
                let Ok(problem) = self.problem(t, measured, reference) else {
                    // Unreachable: the settings were validated at construction.
                    return self.held;
                };
                let previous = self.previous.as_deref();
                let (z, cost, seed_cost, rollouts) = match solve(&problem, previous, &self.params) {
                    Ok(s) => s,
                    Err(_) => {
                        failed = true;
                        let z = super::linear::initial_plan(&problem, &self.params, previous);
                        let c = problem.cost_of(&z);
                        (z, c, c, 4)
                    }
                };
                let tau0 = saturate_direction(&HorizonProblem::block(&z, 0), &self.tau_max).0;
                let x1 = problem.predict_one(&tau0);
                let nu = Nu::new(x1[0], x1[1], x1[2], x1[3], x1[4], x1[5]);
                (z, cost, seed_cost, rollouts + 1, nu)
            };
            spent += rollouts;
            self.diag.failures += failed as u64;
            if attempt == 0 && cost >= NONFINITE_COST && self.d_hat != Nu::zeros() {
                self.discard_correction();
                continue;
            }
            return self.commit(t, z, nu_pred, cost, seed_cost, spent);
        }
        unreachable!("the second attempt always commits")
    }

    /// Applies the first block of `solution` (saturated direction-preservingly at τ_max:
    /// a no-op inside the box) and holds it until the next instant. `predicted_nu` is the
    /// one-step prediction under that input (for the next correction).
    pub fn commit(
        &mut self,
        t: f64,
        solution: Vec<f64>,
        predicted_nu: Nu,
        cost: f64,
        seed_cost: f64,
        rollouts: u64,
    ) -> ControlOutput {
        let raw = HorizonProblem::block(&solution, 0);
        let (tau, rho) = saturate_direction(&raw, &self.tau_max);
        // The box is the constraint; "saturated" = the input sits on it on some axis.
        let saturated = rho >= 1.0 - 1e-9;
        self.held = ControlOutput {
            input: ControlInput::Generalized(tau),
            saturated,
        };
        self.tau_prev = tau;
        self.nu_pred = if predicted_nu.iter().all(|v| v.is_finite()) {
            Some(predicted_nu)
        } else {
            None
        };
        self.previous = Some(solution);
        self.next_instant = Some(t + self.params.sample_time);
        let d = &mut self.diag;
        d.instants += 1;
        d.last_cost = cost;
        d.last_seed_cost = seed_cost;
        d.last_rollouts = rollouts;
        d.rollouts += rollouts;
        d.saturated_instants += saturated as u64;
        self.held
    }
}
