//! Runs Prestero's REMUS open loop for 20 s with the rudder and stern plane deflected and
//! prints the final state and the speed of the integrator.
//!
//! `cargo run --release -p auv-dynamics --example open_loop [steps]`

use auv_core::{Eta, Nu, Rk4};
use auv_dynamics::{QuaternionForm, Remus, VehicleState};

fn main() {
    let steps: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(2000);
    let model = Remus::prestero();
    let input = model.actuators(0.1745, -0.0873);
    let s0 = VehicleState::new(Eta::zeros(), Nu::new(1.5, 0.0, 0.0, 0.0, 0.0, 0.0));
    let rk4 = Rk4::new(0.01).expect("valid step");
    let form = QuaternionForm(&model);
    let start = std::time::Instant::now();
    let mut x = s0.to_quaternion_vector();
    for k in 0..steps {
        x = rk4.step(&form, k as f64 * 0.01, &x, &input);
    }
    let elapsed = start.elapsed();
    let s = VehicleState::from_quaternion_vector(&x, None);
    println!(
        "after {steps} steps ({:.2} s simulated):",
        steps as f64 * 0.01
    );
    println!("  eta = {:?}", s.eta.as_slice());
    println!("  nu  = {:?}", s.nu.as_slice());
    println!(
        "  {:.1} ns per RK4 step (wall clock, this run)",
        elapsed.as_nanos() as f64 / steps as f64
    );
}
