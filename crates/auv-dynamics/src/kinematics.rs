//! Re-exports of the vehicle-independent kinematics, which live in [`auv_core::kinematics`].
//!
//! The functions moved to `auv-core` (they are Fossen's kinematics, not REMUS): this module
//! keeps the paths that code outside this crate already imports. New code should import
//! from [`auv_core::kinematics`]. `tracking_error_fast` is the former name of
//! [`auv_core::tracking_error`], which is now that one implementation.

pub use auv_core::kinematics::{
    euler_from_rotation, j_dot, j_inverse, j_matrix, rotation_from_quaternion, rotation_zyx,
};

/// Re-export of [`auv_core::tracking_error`] under its former name (one function, not a
/// second implementation).
pub use auv_core::tracking_error as tracking_error_fast;

#[doc(hidden)]
pub use auv_core::kinematics::fast_sin_cos;
