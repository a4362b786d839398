//! Controllers that run several closed loops at once, one per lane of a lane type.

use crate::ReferencePoint;
use auvlab_simd::Real;
use nalgebra::SVector;

/// A controller whose control step advances `T::LANES` independent controllers at once
/// (`auvlab_simd::F64x4`: four candidates of a tuning population), each lane computing bit
/// for bit what its own [`crate::Controller`] computes on that lane's measurement.
///
/// The reference point is shared: the lanes of a batch run the same case at the same time.
pub trait LaneController<T: Real> {
    /// The control period (s), shared by all lanes.
    fn period(&self) -> f64;

    /// One control step of every lane at time `t`: the measured pose η and body velocity ν
    /// per lane, the reference point at `t`. Returns the body force τ (saturated by the
    /// controller's own limits) and, per lane, whether the controller saturated it.
    fn control_lanes(
        &mut self,
        t: f64,
        eta: &SVector<T, 6>,
        nu: &SVector<T, 6>,
        reference: &ReferencePoint,
    ) -> (SVector<T, 6>, T::Mask);
}
