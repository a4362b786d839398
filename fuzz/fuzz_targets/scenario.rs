//! Fuzz target: the scenario parser ([`auvlab_fuzz::scenario`]).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| auvlab_fuzz::scenario(data));
