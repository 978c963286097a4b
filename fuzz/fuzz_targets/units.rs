//! The units parser on arbitrary text: finite values or errors with messages, and the three
//! entry points agree.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = flexhelix_cli::fuzz::units_parse(data);
});
