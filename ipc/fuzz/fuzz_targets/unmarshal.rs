//! `cargo +nightly fuzz run unmarshal` (from ipc/): the input is a format string, a NUL,
//! then a body. Any format that parses is used to unmarshal the body in both byte orders;
//! what unmarshals must marshal back to as many bytes, which read back the same. Any other
//! outcome but a panic is fine.
#![no_main]

use cb3a_ipc::{ByteOrder, marshal_to_vec, parse_format, unmarshal};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some(nul) = data.iter().position(|&b| b == 0) else { return };
    let (text, body) = (&data[..nul], &data[nul + 1..]);
    let Ok(text) = std::str::from_utf8(text) else { return };
    let Ok(format) = parse_format(text) else { return };
    for order in [ByteOrder::Little, ByteOrder::Big] {
        if let Ok(value) = unmarshal(&format, body, order) {
            // Not byte-identical: the filler byte after an empty string is read whatever it is
            // (C IPC sends 'Z', or 0 for a NULL char*) and written back as 'Z'. So: same length,
            // and the canonical bytes read back to the same canonical bytes (NaN-safe).
            let again = marshal_to_vec(&format, &value, order).expect("an unmarshalled value marshals");
            assert_eq!(again.len(), body.len(), "format {text:?}, {order:?}");
            let reread = unmarshal(&format, &again, order).expect("marshalled bytes unmarshal");
            let canonical = marshal_to_vec(&format, &reread, order).expect("re-read value marshals");
            assert_eq!(canonical, again, "format {text:?}, {order:?}");
        }
    }
});
