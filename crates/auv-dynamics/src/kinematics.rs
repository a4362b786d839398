//! Re-exports of the vehicle-independent kinematics, which live in [`auv_core::kinematics`].
//!
//! The functions moved to `auv-core` (they are Fossen's kinematics, not REMUS): this module
//! keeps the paths that code outside this crate already imports. New code should import
//! from [`auv_core::kinematics`]. The one tracking error is
//! [`auv_core::tracking_error`].

pub use auv_core::kinematics::{
    euler_from_rotation, j_dot, j_inverse, j_matrix, rotation_from_quaternion, rotation_zyx,
};
