//! What an integrator needs from a state: linear combinations and element access.

use auvlab_simd::Real;
use nalgebra::SVector;

/// A state that the stages of an integrator can combine: `self + a·x`.
///
/// Implemented for every nalgebra `SVector<T, N>` of a lane type `T` ([`auvlab_simd::Real`]:
/// `f64` for one run, `F64x4` for four in lanes), so that [`crate::Rk4::stages`] is one code
/// for both; in each lane it computes what it computes for `f64`.
pub trait AddScaled: Copy {
    /// `self + a·x`.
    fn add_scaled(&self, a: f64, x: &Self) -> Self;
}

/// A state that integrators can combine linearly and check.
///
/// Implemented for every nalgebra `SVector<f64, N>`; a model with a structured state
/// (for example pose as a quaternion) implements it (and [`AddScaled`]) for its own `Copy`
/// type.
pub trait StateVector: AddScaled {
    /// The components, for error norms and finiteness checks.
    fn components(&self) -> &[f64];
    /// `true` when every component is finite.
    #[inline]
    fn is_finite(&self) -> bool {
        self.components().iter().all(|c| c.is_finite())
    }
}

impl<T: Real, const N: usize> AddScaled for SVector<T, N> {
    #[inline(always)]
    fn add_scaled(&self, a: f64, x: &Self) -> Self {
        self + x * T::splat(a)
    }
}

impl<const N: usize> StateVector for SVector<f64, N> {
    #[inline]
    fn components(&self) -> &[f64] {
        self.as_slice()
    }
}
