//! A case file (and, after a NUL byte, the polyline CSV it may name) through parse, problem,
//! solve, report, summary and profile: no panic, clean errors, finite numbers.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = flexhelix_cli::fuzz::case_and_solve(data);
});
