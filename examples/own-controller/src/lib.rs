//! A controller of one's own on auvlab's REMUS model, written against the public traits only:
//! a PD law in the earth frame, made linear by the nominal model it is given.
//!
//! With e = η_d − η (angles wrapped), ė = η̇_d − J(η)ν and a desired earth-frame acceleration
//!
//! ```text
//! a = η̈_d + K_d ė + K_p e,   ν̇_d = J(η)⁻¹ (a − J̇(η, ν) ν),   τ = M₀ ν̇_d − f₀(ν, η)
//! ```
//!
//! where M₀ is the nominal mass matrix and f₀ = −C(ν)ν − D(ν)ν − g(η) the nominal free forces,
//! both from any [`NominalModel`] (REMUS here; a user's own vehicle model works the same way).
//! On the nominal plant every degree of freedom then sees a critically damped PD of bandwidth
//! ω; the mismatch of a real plant is left to the feedback. τ is clipped axis by axis at the
//! vehicle's force limits (a direction-preserving saturation would let the 10-N·m roll limit
//! shrink every other axis with it).

use auv_core::{
    Attitude, ControlInput, ControlOutput, Controller, Measurement, NominalModel, Reference, Tau,
    TauLimits, tracking_error,
};
use disturbances::Preset;
use experiments::{Case, RunResult};

/// The nominal-model PD controller of the module docs, generic over the vehicle model.
#[derive(Debug, Clone)]
pub struct NominalPd<M: NominalModel> {
    model: M,
    kp: f64,
    kd: f64,
    period: f64,
    tau_max: TauLimits,
}

impl<M: NominalModel> NominalPd<M> {
    /// A controller on the nominal `model` with bandwidth `omega` (rad/s), control period
    /// `period` (s) and per-axis force limits `tau_max`.
    pub fn new(model: M, omega: f64, period: f64, tau_max: TauLimits) -> Self {
        Self {
            model,
            kp: omega * omega,
            kd: 2.0 * omega,
            period,
            tau_max,
        }
    }
}

impl<M: NominalModel> Controller for NominalPd<M> {
    fn name(&self) -> &str {
        "nominal-pd"
    }

    fn period(&self) -> f64 {
        self.period
    }

    fn reset(&mut self) {}

    fn control(
        &mut self,
        t: f64,
        measured: &Measurement,
        reference: &dyn Reference,
    ) -> ControlOutput {
        let d = reference.at(t);
        let (eta, nu) = (&measured.eta, &measured.nu);
        let att = Attitude::new(eta[3], eta[4], eta[5]);
        let rates = att.earth_rates(nu);
        let e = tracking_error(&d.eta, eta);
        let a = d.eta_ddot + (d.eta_dot - rates.eta_dot) * self.kd + e * self.kp;
        let nu_dot = att.j_inv(&(a - att.j_dot_nu(&rates.v, &rates.w, &rates.ang)));
        let raw: Tau =
            self.model.mass_matrix() * nu_dot - self.model.free_forces(nu, &att.gravity_body());
        let limits = self.tau_max.as_tau();
        let tau = raw.zip_map(limits, |f, m| f.clamp(-m, m));
        ControlOutput {
            input: ControlInput::Generalized(tau),
            saturated: tau != raw,
        }
    }
}

/// Runs [`NominalPd`] with bandwidth `omega` on the named trajectory (`paper`, `straight`,
/// `spiral`) on Prestero's REMUS 100 with the trajectory's default settings and the vehicle's
/// default force limits. Undisturbed without `disturbances`; with `(preset, seed)` the plant
/// gets that preset's current, waves and parametric error while the controller keeps the
/// nominal model (auvlab's [`Case`] draws the realisation, as for its own controllers).
pub fn run(
    trajectory: &str,
    omega: f64,
    disturbances: Option<(Preset, u64)>,
) -> Result<RunResult, experiments::Error> {
    let (preset, seed) = disturbances.map_or((None, 0), |(p, s)| (Some(p), s));
    let case = Case::standard(trajectory, preset, seed)?;
    let limits = TauLimits::new(case.tau_max)?;
    let period = case.settings.control_period();
    let mut controller = NominalPd::new(&case.nominal, omega, period, limits);
    case.run(&mut controller, &mut ())
}
