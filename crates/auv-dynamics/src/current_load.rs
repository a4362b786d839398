//! The equivalent current load of a vehicle: what an ocean current adds to its force sums.

use crate::model::{BodyCurrent, Remus, body_current};
use auv_core::{Environment, Nu, Tau, VehicleSnapshot};

impl Remus {
    /// The *equivalent* current force D_oc (for diagnostics only): the difference between
    /// the hydrodynamic forces at the relative velocity ν_r = ν − ν_c plus the added-mass
    /// term M_A ν̇_c, and the hydrodynamic forces at ν, i.e. what the current adds to the
    /// right-hand side of M_s ν̇ = ΣF. Paper eq. (3) written this way is not circular. (The
    /// change of fin lift with u_r is not included.)
    pub fn equivalent_current_force(&self, vehicle: &VehicleSnapshot, env: &Environment) -> Tau {
        let nu = &vehicle.nu;
        let BodyCurrent { nu_r, nuc_dot, .. } = body_current(nu, &vehicle.rotation, env);
        let nuc_dot6 = Nu::new(nuc_dot.x, nuc_dot.y, nuc_dot.z, 0.0, 0.0, 0.0);
        self.hydrodynamic(&nu_r) + self.added_mass() * nuc_dot6 - self.hydrodynamic(nu)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use auv_core::{Mat3, Vec3};

    fn snapshot(psi: f64, nu: [f64; 6]) -> VehicleSnapshot {
        let (s, c) = psi.sin_cos();
        VehicleSnapshot {
            position: Vec3::zeros(),
            rotation: Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
            nu: Nu::from_column_slice(&nu),
        }
    }

    #[test]
    fn equivalent_current_force_vanishes_without_current() {
        let model = Remus::prestero();
        let v = snapshot(0.4, [1.5, 0.1, 0.05, 0.01, 0.02, 0.03]);
        let f = model.equivalent_current_force(&v, &Environment::CALM);
        assert_eq!(f, Tau::zeros());
        // A current equal to the vehicle's own velocity cancels all hydrodynamic forces at
        // zero rotation.
        let still = snapshot(0.4, [1.5, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let env = Environment {
            current: still.rotation * Vec3::new(1.5, 0.0, 0.0),
            ..Environment::CALM
        };
        let f = model.equivalent_current_force(&still, &env);
        let expect = -model.hydrodynamic(&still.nu);
        assert!(
            (f - expect).norm() < 1e-9 * (1.0 + expect.norm()),
            "{f} vs {expect}"
        );
    }
}
