#![allow(dead_code)]
//! Helpers shared by the integration tests.

use auv_core::{Mat3, Nu, Vec3, VehicleSnapshot};

/// A vehicle at NED `pos` with heading `psi` (level), moving at body velocity `nu`.
pub fn snapshot(pos: [f64; 3], psi: f64, nu: [f64; 6]) -> VehicleSnapshot {
    let (s, c) = psi.sin_cos();
    VehicleSnapshot {
        position: Vec3::new(pos[0], pos[1], pos[2]),
        rotation: Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
        nu: Nu::from_column_slice(&nu),
    }
}

/// Sample mean and (population) variance.
pub fn mean_var(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / n;
    (m, v)
}
