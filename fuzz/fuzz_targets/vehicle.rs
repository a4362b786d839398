//! Fuzz target: the vehicle parser ([`auvlab_fuzz::vehicle`]).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| auvlab_fuzz::vehicle(data));
