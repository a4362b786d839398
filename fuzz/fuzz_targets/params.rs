//! Fuzz target: the params parser ([`auvlab_fuzz::params`]).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| auvlab_fuzz::params(data));
