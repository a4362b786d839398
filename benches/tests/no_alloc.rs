//! The hot paths allocate nothing: a counting global allocator around one RK4 step and one
//! derivative of each state form.
#![allow(unsafe_code)] // a GlobalAlloc wrapper is unsafe by definition; it only counts.

use auv_core::{Dynamics, Eta, Nu, Rk4};
use auv_dynamics::{EulerForm, QuaternionForm, Remus, VehicleState};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards every call to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn rk4_steps_do_not_allocate() {
    let model = Remus::prestero();
    let input = model.actuators(0.1, -0.05);
    let s = VehicleState::new(
        Eta::new(0.0, 0.0, 1.0, 0.1, -0.2, 0.3),
        Nu::new(1.5, 0.1, 0.0, 0.1, 0.0, 0.1),
    );
    let (mut xe, mut xq) = (s.to_euler_vector(), s.to_quaternion_vector());
    let rk4 = Rk4::new(0.01).unwrap();
    let before = ALLOCS.load(Ordering::SeqCst);
    for k in 0..100 {
        let t = k as f64 * 0.01;
        xe = rk4.step(&EulerForm(&model), t, &xe, &input);
        xq = rk4.step(&QuaternionForm(&model), t, &xq, &input);
        let _ = EulerForm(&model).derivative(t, &xe, &input);
    }
    let after = ALLOCS.load(Ordering::SeqCst);
    assert!(xe.iter().chain(xq.iter()).all(|v| v.is_finite()));
    assert_eq!(after - before, 0, "allocations inside RK4 steps");
}
