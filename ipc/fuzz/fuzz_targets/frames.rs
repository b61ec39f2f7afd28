//! `cargo +nightly fuzz run frames` (from ipc/): a byte stream from one module into the
//! central core (frame decoding, builtin-message unmarshalling, registration, routing),
//! in chunks the first byte chooses, beside a second, well-behaved connection. Any outcome
//! but a panic; the other connection is never closed by the fuzzed one's bytes.
#![no_main]

use cb3a_ipc::central::{CentralCore, Output};
use cb3a_ipc::wire::FrameDecoder;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&chunk, stream)) = data.split_first() else { return };
    let chunk = usize::from(chunk).max(1);

    // The decoder alone, as clients use it on central's replies.
    let mut decoder = FrameDecoder::new(1 << 16);
    'decode: for piece in stream.chunks(chunk) {
        decoder.push(piece);
        loop {
            match decoder.next_frame() {
                Ok(Some(_)) => {}
                Ok(None) => break,
                Err(_) => break 'decode,
            }
        }
    }
    let _ = decoder.finish();

    // The whole central core.
    let mut core = CentralCore::new(1 << 16);
    let (bystander, _) = core.open();
    let (fuzzed, _) = core.open();
    let mut out = Vec::new();
    for piece in stream.chunks(chunk) {
        core.receive(fuzzed, piece, &mut out);
    }
    core.closed(fuzzed, &mut out);
    for o in &out {
        if let Output::Close { conn, .. } = o {
            assert_ne!(*conn, bystander, "the fuzzed connection closed another one");
        }
    }
    assert_eq!(core.connection_count(), 1);
});
