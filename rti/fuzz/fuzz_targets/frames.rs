//! `cargo +nightly fuzz run frames` (from rti/): a client byte stream cut into frames and
//! converted to requests exactly as the TCP server does, in chunks the first byte chooses.
//! Any outcome but a panic or a runaway allocation.
#![no_main]

use cb3a_rti::wire::{FrameReader, pb, request_from_pb};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&chunk, stream)) = data.split_first() else { return };
    let chunk = usize::from(chunk).max(1);
    // A small maximum so oversized announcements are reached quickly.
    let mut reader = FrameReader::new(4096);
    for piece in stream.chunks(chunk) {
        reader.push(piece);
        loop {
            match reader.next::<pb::ClientFrame>() {
                Ok(Some(frame)) => {
                    if let Some(body) = frame.body {
                        let _ = request_from_pb(body);
                    }
                }
                Ok(None) => break,
                Err(_) => return,
            }
        }
    }
});
