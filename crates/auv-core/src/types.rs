//! Fixed-size vector and matrix aliases in Fossen's notation.
//!
//! Frames: NED earth frame {n} (x north, y east, z down) and body frame {b} (x forward,
//! y starboard, z down). Euler angles are ZYX (yaw–pitch–roll).

use nalgebra::{Matrix3, Matrix6, SVector, Vector3, Vector6};

/// 3-vector of `f64`.
pub type Vec3 = Vector3<f64>;
/// 6-vector of `f64`.
pub type Vec6 = Vector6<f64>;
/// 3×3 matrix of `f64`.
pub type Mat3 = Matrix3<f64>;
/// 6×6 matrix of `f64`.
pub type Mat6 = Matrix6<f64>;
/// Earth-fixed pose η = [x, y, z, φ, θ, ψ] (m, rad).
pub type Eta = Vector6<f64>;
/// Body-fixed velocity ν = [u, v, w, p, q, r] (m/s, rad/s).
pub type Nu = Vector6<f64>;
/// Generalised force τ = [X, Y, Z, K, M, N] (N, N·m), body frame unless stated otherwise.
pub type Tau = Vector6<f64>;
/// 12-vector, e.g. a stacked (ν, η) state.
pub type Vec12 = SVector<f64, 12>;
/// 6-vector of a lane type `T` (`auvlab_simd::Real`): η, ν or τ of `T::LANES` runs
/// ([`Vec6`] at `T = f64`).
pub type Vec6Of<T> = Vector6<T>;
/// 6×6 matrix of a lane type `T` ([`Mat6`] at `T = f64`).
pub type Mat6Of<T> = Matrix6<T>;

/// Names of the six degrees of freedom, in the order of η (and of τ: X, Y, Z, K, M, N).
pub const DOF_NAMES: [&str; 6] = ["x", "y", "z", "phi", "theta", "psi"];
/// Names of the six body velocities, in the order of ν.
pub const NU_NAMES: [&str; 6] = ["u", "v", "w", "p", "q", "r"];
