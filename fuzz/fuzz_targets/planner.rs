//! The planner on arbitrary maps, starts, methods, parameters and faults, driven through the
//! stepping API; `run_checked` panics the fuzzer on any broken invariant (no panic inside,
//! no collision, no wall entered, sensing true, termination within the round limit, a true
//! stop reason).
#![no_main]

use libfuzzer_sys::fuzz_target;
use mazeswarm_tests::arbitrary::{Case, run_checked};

fuzz_target!(|data: &[u8]| {
    let case = Case::from_bytes(data);
    if let Err(e) = run_checked(&case) {
        panic!("{e}: {case:?}");
    }
});
