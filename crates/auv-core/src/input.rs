//! Inputs to the vehicle: actuators, or a generalised 6-DOF force, through one type.

use crate::Tau;
use auvlab_simd::{Mask as _, Real};
use nalgebra::SVector;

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
///
/// Generic over the lane type (`f64`, or four runs' forces in `auvlab_simd::F64x4`, one
/// limit for all): the branch is a select per lane, so every lane is the `f64` result.
#[inline(always)]
pub fn saturate_direction<T: Real>(tau: &SVector<T, 6>, tau_max: &Tau) -> (SVector<T, 6>, T) {
    // The fold of f64::max from 0 in axis order.
    let mut rho = T::zero();
    for i in 0..6 {
        rho = rho.max(tau[i].abs() / T::splat(tau_max[i]));
    }
    let over = rho.gt(T::one());
    let scaled = if over.any() {
        SVector::from_fn(|i, _| T::select(over, tau[i] / rho, tau[i]))
    } else {
        *tau
    };
    (scaled, rho)
}

/// A controller's last step on its demand (`docs/controllers.md#the-law-step-by-step`, step 8):
/// [`saturate_direction`], and a non-finite demand replaced by τ = 0 and flagged as saturated
/// (so the controller's adaptive states freeze on it). Returns (τ, ρ, saturated).
///
/// Generic over the lane type as [`saturate_direction`]; `saturated` is a mask (a `bool` at
/// `T = f64`), set in every lane whose demand was scaled or replaced.
#[inline(always)]
pub fn saturate_demand<T: Real>(tau: &SVector<T, 6>, tau_max: &Tau) -> (SVector<T, 6>, T, T::Mask) {
    let (scaled, rho) = saturate_direction(tau, tau_max);
    let mut finite = rho.is_finite();
    for v in scaled.iter() {
        finite = finite & v.is_finite();
    }
    let tau = SVector::from_fn(|i, _| T::select(finite, scaled[i], T::zero()));
    (tau, rho, !finite | rho.gt(T::one()))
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

    /// Lanes of [`saturate_demand`] are the scalar function, bit for bit: lanes inside the
    /// limits, over them, and non-finite side by side.
    #[test]
    fn saturate_demand_lanes_are_scalar() {
        use auvlab_simd::{F64x4, Mask as _, Real as _};
        let lim = Tau::new(300.0, 600.0, 600.0, 20.0, 100.0, 200.0);
        let demands = [
            Tau::new(1.0, -2.0, 3.0, 0.5, 1.0, 2.0),
            Tau::new(600.0, 300.0, 0.0, 0.0, 0.0, 0.0),
            Tau::new(f64::NAN, 1.0, 0.0, 0.0, 0.0, 0.0),
            Tau::new(-0.0, 0.0, -0.0, 20.0, -100.0, 200.0),
            Tau::new(f64::INFINITY, 1.0, 0.0, 0.0, 0.0, 0.0),
            Tau::new(1e300, -1e300, 1e300, 1e300, 1e300, 1e300),
            Tau::new(300.0000001, 0.0, 0.0, -20.0, 0.0, 0.0),
            Tau::new(0.0, 0.0, 0.0, 0.0, f64::NEG_INFINITY, f64::NAN),
        ];
        for w in demands.windows(4) {
            let lanes = SVector::<F64x4, 6>::from_fn(|j, _| F64x4::from_fn(|i| w[i][j]));
            let (tau, rho, sat) = saturate_demand(&lanes, &lim);
            let (tau_d, rho_d) = saturate_direction(&lanes, &lim);
            for (i, d) in w.iter().enumerate() {
                let (want, want_rho, want_sat) = saturate_demand(d, &lim);
                let (want_d, _) = saturate_direction(d, &lim);
                assert_eq!(rho.lane(i).to_bits(), want_rho.to_bits(), "{d}");
                assert_eq!(rho_d.lane(i).to_bits(), want_rho.to_bits(), "{d}");
                assert_eq!(sat.lane(i), want_sat, "{d}");
                for j in 0..6 {
                    assert_eq!(tau[j].lane(i).to_bits(), want[j].to_bits(), "{d}");
                    assert_eq!(tau_d[j].lane(i).to_bits(), want_d[j].to_bits(), "{d}");
                }
            }
        }
    }
}
