//! A controller of one's own on auvlab's REMUS model: an earth-frame PD law with
//! acceleration feedforward, written against the public traits only.
//!
//! The law: with e = η_d − η (angles wrapped) and ė = η̇_d − J(η)ν,
//!
//! ```text
//! a = η̈_d + K_d ė + K_p e,    τ = M₀ [Rᵀ a₁..₃ ; T⁻¹ a₄..₆]
//! ```
//!
//! (R the body-to-earth rotation, T the Euler-rate matrix, M₀ the nominal mass matrix), so
//! each degree of freedom sees a critically damped PD of bandwidth ω. Unlike a computed
//! torque it does not cancel Coriolis, damping or restoring forces: the feedback absorbs
//! them. τ is saturated direction-preservingly at the vehicle's force limits.

use auv_core::{
    ControlInput, ControlOutput, Controller, Mat3, Mat6, Measurement, Reference, Tau, Vec3,
    saturate_direction, tracking_error,
};
use auv_dynamics::Remus;
use experiments::{ClosedLoopSettings, RunResult, Trajectory, run_closed_loop};

/// Per-axis limits of τ = [X, Y, Z, K, M, N] (N, N·m) this example allows its controller.
pub const TAU_MAX: [f64; 6] = [300.0, 8000.0, 1000.0, 10.0, 200.0, 200.0];

/// The earth-frame PD controller of the module docs.
#[derive(Debug, Clone)]
pub struct EarthPd {
    mass: Mat6,
    kp: f64,
    kd: f64,
    period: f64,
    tau_max: Tau,
}

impl EarthPd {
    /// A controller with nominal mass matrix `mass`, bandwidth `omega` (rad/s) and control
    /// period `period` (s).
    pub fn new(mass: Mat6, omega: f64, period: f64) -> Self {
        Self {
            mass,
            kp: omega * omega,
            kd: 2.0 * omega,
            period,
            tau_max: Tau::from_column_slice(&TAU_MAX),
        }
    }
}

/// R(Θ) (body to earth) and T(Θ) (body rates to Euler rates) and T⁻¹ at η's attitude.
fn kinematics(eta: &auv_core::Eta) -> (Mat3, Mat3, Mat3) {
    let (sf, cf) = eta[3].sin_cos();
    let (st, ct) = eta[4].sin_cos();
    let (sp, cp) = eta[5].sin_cos();
    #[rustfmt::skip]
    let r = Mat3::new(
        cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st,
        sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf,
        -st, ct * sf, ct * cf,
    );
    #[rustfmt::skip]
    let t = Mat3::new(
        1.0, sf * st / ct, cf * st / ct,
        0.0, cf, -sf,
        0.0, sf / ct, cf / ct,
    );
    #[rustfmt::skip]
    let t_inv = Mat3::new(
        1.0, 0.0, -st,
        0.0, cf, ct * sf,
        0.0, -sf, ct * cf,
    );
    (r, t, t_inv)
}

impl Controller for EarthPd {
    fn name(&self) -> &str {
        "earth-pd"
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
        let (r, tm, t_inv) = kinematics(eta);
        let pos_rate = r * Vec3::new(nu[0], nu[1], nu[2]);
        let ang_rate = tm * Vec3::new(nu[3], nu[4], nu[5]);
        let e = tracking_error(&d.eta, eta);
        let mut a = Tau::zeros();
        for i in 0..3 {
            a[i] = d.eta_ddot[i] + self.kd * (d.eta_dot[i] - pos_rate[i]) + self.kp * e[i];
            let j = 3 + i;
            a[j] = d.eta_ddot[j] + self.kd * (d.eta_dot[j] - ang_rate[i]) + self.kp * e[j];
        }
        let lin = r.transpose() * Vec3::new(a[0], a[1], a[2]);
        let ang = t_inv * Vec3::new(a[3], a[4], a[5]);
        let raw = self.mass * Tau::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z);
        let (tau, rho) = saturate_direction(&raw, &self.tau_max);
        ControlOutput {
            input: ControlInput::Generalized(tau),
            saturated: rho > 1.0,
        }
    }
}

/// Runs [`EarthPd`] with bandwidth `omega` on the named trajectory (`paper`, `straight`,
/// `spiral`) on Prestero's REMUS 100, undisturbed, with the trajectory's default settings.
pub fn run(trajectory: &str, omega: f64) -> Result<RunResult, experiments::Error> {
    let plant = Remus::prestero();
    let reference = Trajectory::by_name(trajectory)?;
    let settings = ClosedLoopSettings::for_trajectory(&reference);
    let mut controller = EarthPd::new(*plant.mass_matrix(), omega, settings.control_period());
    Ok(run_closed_loop(
        &plant,
        &auv_core::NoDisturbance,
        &mut controller,
        &reference,
        &settings,
        &mut (),
    )?)
}
