//! `cargo +nightly fuzz run generated_decode` (from fom/): arbitrary bytes decoded by the
//! generated code of the awkward test FOM, its recursive `Tree` first among them. Any outcome
//! but a panic, a stack overflow or a runaway allocation; whatever decodes re-encodes to
//! bytes that decode and re-encode to themselves.
#![no_main]

use cb3a_fom::codec::HlaCodec;
use libfuzzer_sys::fuzz_target;

mod awkward {
    cb3a_fom::include_fom!("awkward");
}

use awkward::types::{RangeEnum, Tree, ValueVariant, Vehicle};

fn canonical<T: HlaCodec>(bytes: &[u8]) {
    if let Ok(value) = T::from_hla_bytes(bytes) {
        let again = value.to_hla_bytes();
        let reread = T::from_hla_bytes(&again).expect("re-encoded bytes decode");
        assert_eq!(reread.to_hla_bytes(), again, "encoding is not a fixpoint");
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&pick, bytes)) = data.split_first() else { return };
    match pick % 4 {
        0 => canonical::<Tree>(bytes),
        1 => canonical::<ValueVariant>(bytes),
        2 => canonical::<Vehicle>(bytes),
        _ => canonical::<RangeEnum>(bytes),
    }
});
