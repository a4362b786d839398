//! Inputs to the vehicle: actuators, or a generalised 6-DOF force, through one type.

use crate::Tau;

/// Fin and propeller commands (Prestero's actuators).
///
/// Signs (Prestero): +δr (rudder) gives +Y at the tail and a negative yaw moment, turning the
/// vehicle to port; +δs (stern plane) gives −Z at the tail and a negative pitch moment,
/// pitching the nose down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorCommand {
    /// Rudder angle δr (rad), saturated at ±`delta_max`.
    pub rudder: f64,
    /// Stern-plane angle δs (rad), saturated at ±`delta_max`.
    pub stern_plane: f64,
    /// Propeller thrust X_prop (N).
    pub thrust: f64,
    /// Propeller torque K_prop (N·m).
    pub torque: f64,
}

/// The vehicle's input, held over one integration step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ControlInput {
    /// Fins and propeller: τ = [X_prop, Y_uuδr u_r² δr, Z_uuδs u_r² δs, K_prop, M_uuδs u_r² δs,
    /// N_uuδr u_r² δr], with u_r the relative surge speed.
    Actuators(ActuatorCommand),
    /// A generalised body-frame force τ = [X, Y, Z, K, M, N] (the paper's control force of
    /// paper eq. (1)), saturated per axis at ±`tau_max`. It replaces fins and propeller entirely.
    Generalized(Tau),
}

/// Saturation limits of the inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputLimits {
    /// Fin deflection limit (rad), both fins.
    pub delta_max: f64,
    /// Per-axis limit of the generalised force (N, N·m); `f64::INFINITY` means unlimited.
    pub tau_max: Tau,
}

impl InputLimits {
    /// Saturates an input: fins at ±δ_max, generalised forces per axis at ±τ_max.
    #[inline]
    pub fn saturate(&self, input: &ControlInput) -> ControlInput {
        match *input {
            ControlInput::Actuators(a) => ControlInput::Actuators(ActuatorCommand {
                rudder: a.rudder.clamp(-self.delta_max, self.delta_max),
                stern_plane: a.stern_plane.clamp(-self.delta_max, self.delta_max),
                ..a
            }),
            ControlInput::Generalized(t) => ControlInput::Generalized(Tau::from_fn(|i, _| {
                t[i].clamp(-self.tau_max[i], self.tau_max[i])
            })),
        }
    }
}

/// Direction-preserving saturation of a generalised force
/// (`docs/controllers.md#the-law-step-by-step`, step 8):
/// ρ = maxᵢ |τᵢ| / τ_max,i; if ρ > 1 the whole vector is scaled by 1/ρ, so the coupled 6-DOF
/// command keeps its direction (clipping each axis separately would distort it). Returns the
/// (possibly scaled) force and ρ; ρ > 1 means the command was saturated.
#[inline]
pub fn saturate_direction(tau: &Tau, tau_max: &Tau) -> (Tau, f64) {
    let rho = (0..6)
        .map(|i| tau[i].abs() / tau_max[i])
        .fold(0.0, f64::max);
    if rho > 1.0 {
        (tau / rho, rho)
    } else {
        (*tau, rho)
    }
}

/// A controller's last step on its demand (`docs/controllers.md#the-law-step-by-step`, step 8):
/// [`saturate_direction`], and a non-finite demand replaced by τ = 0 and flagged as saturated
/// (so the controller's adaptive states freeze on it). Returns (τ, ρ, saturated).
#[inline]
pub fn saturate_demand(tau: &Tau, tau_max: &Tau) -> (Tau, f64, bool) {
    let (scaled, rho) = saturate_direction(tau, tau_max);
    let finite = rho.is_finite() && scaled.iter().all(|v| v.is_finite());
    if finite {
        (scaled, rho, rho > 1.0)
    } else {
        (Tau::zeros(), rho, true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_non_finite_demand_becomes_zero_and_counts_as_saturated() {
        let lim = Tau::new(300.0, 600.0, 600.0, 20.0, 100.0, 200.0);
        let (t, rho, sat) = saturate_demand(&Tau::new(600.0, 0.0, 0.0, 0.0, 0.0, 0.0), &lim);
        assert_eq!((t[0], rho, sat), (300.0, 2.0, true));
        let (t, _, sat) = saturate_demand(&Tau::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0), &lim);
        assert_eq!((t[0], sat), (1.0, false));
        // NaN hides from the max (ρ stays finite) but not from the guard.
        let (t, _, sat) = saturate_demand(&Tau::new(f64::NAN, 1.0, 0.0, 0.0, 0.0, 0.0), &lim);
        assert_eq!((t, sat), (Tau::zeros(), true));
    }

    #[test]
    fn direction_preserving_saturation_scales_the_whole_vector() {
        let lim = Tau::new(300.0, 600.0, 600.0, 20.0, 100.0, 200.0);
        let (t, rho) = saturate_direction(&Tau::new(600.0, 300.0, 0.0, 0.0, 0.0, 0.0), &lim);
        assert_eq!(rho, 2.0);
        assert_eq!(t, Tau::new(300.0, 150.0, 0.0, 0.0, 0.0, 0.0));
        let inside = Tau::new(1.0, -2.0, 3.0, 0.5, 1.0, 2.0);
        assert_eq!(saturate_direction(&inside, &lim).0, inside);
    }

    #[test]
    fn saturation_clamps_each_axis() {
        let lim = InputLimits {
            delta_max: 0.2,
            tau_max: Tau::new(1.0, 2.0, 3.0, 4.0, 5.0, f64::INFINITY),
        };
        let s = lim.saturate(&ControlInput::Generalized(Tau::new(
            5.0, -5.0, 1.0, -1.0, 9.0, 1e9,
        )));
        assert_eq!(
            s,
            ControlInput::Generalized(Tau::new(1.0, -2.0, 1.0, -1.0, 5.0, 1e9))
        );
        let a = lim.saturate(&ControlInput::Actuators(ActuatorCommand {
            rudder: 0.5,
            stern_plane: -0.5,
            thrust: 3.0,
            torque: -0.5,
        }));
        match a {
            ControlInput::Actuators(a) => {
                assert_eq!((a.rudder, a.stern_plane, a.thrust), (0.2, -0.2, 3.0))
            }
            _ => unreachable!(),
        }
    }
}
