//! What an integrator needs from a state: linear combinations and element access.

use nalgebra::SVector;

/// A state that integrators can combine linearly.
///
/// Implemented for every nalgebra `SVector<f64, N>`; a model with a structured state
/// (for example pose as a quaternion) implements it for its own `Copy` type.
pub trait StateVector: Copy {
    /// `self + a·x`.
    fn add_scaled(&self, a: f64, x: &Self) -> Self;
    /// The components, for error norms and finiteness checks.
    fn components(&self) -> &[f64];
    /// `true` when every component is finite.
    #[inline]
    fn is_finite(&self) -> bool {
        self.components().iter().all(|c| c.is_finite())
    }
}

impl<const N: usize> StateVector for SVector<f64, N> {
    #[inline(always)]
    fn add_scaled(&self, a: f64, x: &Self) -> Self {
        self + x * a
    }
    #[inline]
    fn components(&self) -> &[f64] {
        self.as_slice()
    }
}
