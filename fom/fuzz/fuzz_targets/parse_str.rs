//! `cargo +nightly fuzz run parse_str` (from fom/): any text, any outcome but a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data)
        && let Ok(module) = cb3a_fom::parse_str(text, "fuzz")
    {
        let _ = cb3a_fom::merge(&[cb3a_fom::standard_mim(), module]);
    }
});
