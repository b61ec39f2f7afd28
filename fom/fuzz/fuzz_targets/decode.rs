//! `cargo +nightly fuzz run decode` (from fom/): arbitrary bytes decoded as every datatype
//! of the UAVSim FOM (records, a variable array of records, open enumerations, strings and
//! the MIM's variant records) and of the awkward test FOM (`Tree`, a recursive record). Any outcome but a panic or a runaway allocation; whatever
//! decodes must re-encode to a value that decodes the same (NaN bit patterns aside).
#![no_main]

use std::sync::OnceLock;

use cb3a_fom::codec::{TypeCodec, Value};
use libfuzzer_sys::fuzz_target;

// The FOM is embedded so the target needs no path at run time.
const UAVSIM: &str = include_str!("../../../federations/uavsim/UAVSim.xml");
const AWKWARD: &str = include_str!("../../../codegen/tests/corpus-compile/fom/awkward.xml");

fn codecs() -> &'static [TypeCodec] {
    static CODECS: OnceLock<Vec<TypeCodec>> = OnceLock::new();
    CODECS.get_or_init(|| {
        let mut all = Vec::new();
        for (text, file) in [(UAVSIM, "UAVSim.xml"), (AWKWARD, "awkward.xml")] {
            let module = cb3a_fom::parse_str(text, file).expect("the FOM parses");
            let model = cb3a_fom::merge(&[cb3a_fom::standard_mim(), module]).expect("the FOM merges");
            let mut builder = cb3a_fom::codec::CodecBuilder::new(&model);
            all.extend(model.datatypes.iter().filter_map(|d| builder.codec(d.name()).ok()));
        }
        all
    })
}

fn has_nan(v: &Value) -> bool {
    match v {
        Value::Float(f) => f.is_nan(),
        Value::Array(xs) | Value::Record(xs) => xs.iter().any(has_nan),
        Value::Variant { alternative: Some(a), .. } => has_nan(a),
        _ => false,
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&pick, bytes)) = data.split_first() else { return };
    let all = codecs();
    let codec = &all[usize::from(pick) % all.len()];
    if let Ok(value) = codec.decode(bytes) {
        let again = codec.encode(&value).expect("a decoded value re-encodes");
        if !has_nan(&value) {
            assert_eq!(codec.decode(&again).as_ref(), Ok(&value), "{}", codec.datatype());
        }
    }
});
