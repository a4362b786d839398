//! [`Remus`] as the nominal model of the model-based controllers ([`NominalModel`]).

use crate::Remus;
use auv_core::{Mat6, NominalModel, Nu, Tau, Vec3};

/// The REMUS model with its own parameters as a controller's nominal model: M₀ = M_s of
/// Prestero's (2001) eq. (A.1) (rigid body plus added mass) and the zero-current free forces
/// [`Remus::free_forces`].
impl NominalModel for Remus {
    #[inline]
    fn mass_matrix(&self) -> &Mat6 {
        Remus::mass_matrix(self)
    }

    #[inline]
    fn mass_matrix_inv(&self) -> &Mat6 {
        Remus::mass_matrix_inv(self)
    }

    #[inline]
    fn free_forces(&self, nu: &Nu, gravity_body: &Vec3) -> Tau {
        Remus::free_forces(self, nu, gravity_body)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use auv_core::Eta;

    #[test]
    fn the_trait_is_the_model() {
        let m = Remus::prestero();
        let n: &dyn NominalModel = &m;
        assert_eq!(n.mass_matrix(), Remus::mass_matrix(&m));
        assert_eq!(n.mass_matrix_inv(), Remus::mass_matrix_inv(&m));
        let nu = Nu::new(1.4, 0.1, -0.05, 0.02, -0.03, 0.1);
        let gb = Vec3::new(0.1, -0.2, 0.97);
        assert_eq!(n.free_forces(&nu, &gb), Remus::free_forces(&m, &nu, &gb));
        // G₀ at rest, level: only the net buoyancy acts (J̇ν = 0).
        let g = n.lumped_g(&Eta::zeros(), &Nu::zeros());
        let a = Remus::mass_matrix_inv(&m) * Remus::free_forces(&m, &Nu::zeros(), &Vec3::z());
        assert!((g - a).amax() < 1e-15);
    }
}
