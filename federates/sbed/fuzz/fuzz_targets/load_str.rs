//! `cargo +nightly fuzz run load_str` (from federates/sbed/): any text loads as a chart or
//! fails with a position inside it; never a panic. Seed the corpus with the GeoSurv II chart
//! (`mkdir -p corpus/load_str && cp ../../../federations/uavsim/geosurv2.scxml corpus/load_str/`)
//! so mutations start from a real chart instead of from nothing.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    // `<data src>` may make the loader read a file relative to the working directory: reads
    // only, so harmless; the name just has to be a file name, not a path.
    if let Err(err) = cb3a_sbed::load_str(text, "fuzz.scxml")
        && let Some((line, col)) = err.position()
    {
        // One past the last line is where "unexpected end of document" is reported.
        assert!(line >= 1 && line <= text.lines().count() + 1 && col >= 1, "{err}");
    }
});
