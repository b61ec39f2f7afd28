//! parse_str never panics: on every truncation of real files, on seeded byte mutations of
//! FOM-like text, and on random strings (proptest). Errors are fine; panics are not.
#![allow(clippy::unwrap_used)]

mod common;

use cb3a_test_support::Rng;
use proptest::prelude::*;

const SEEDS: &[&str] = &[
    r#"<objectModel DTDversion="1516.2" name="M"><objects><objectClass name="HLAobjectRoot"><attribute name="a" dataType="HLAinteger32BE" order="TimeStamp"/><objectClass name="B" sharing="Publish"/></objectClass></objects><dataTypes><arrayDataTypes><arrayData name="A" dataType="HLAbyte" cardinality="4,(1..4),Dynamic" encoding="HLAfixedArray"/></arrayDataTypes></dataTypes></objectModel>"#,
    "<objectModel xmlns=\"http://standards.ieee.org/IEEE1516-2010\"><dataTypes><variantRecordDataTypes><variantRecordData><name>V</name><discriminant>D</discriminant><dataType>E</dataType><alternative><enumerator>[A .. B], C</enumerator><name>x</name><dataType>NA</dataType></alternative></variantRecordData></variantRecordDataTypes><enumeratedDataTypes><enumeratedData><name>E</name><representation>HLAoctet</representation><enumerator><name>A</name><value>1</value><value>2</value></enumerator></enumeratedData></enumeratedDataTypes></dataTypes></objectModel>",
    ";; fed\n(FED (Federation x) (spaces (space S (dimension d)))\n (objects (class ObjectRoot (attribute privilegeToDelete reliable timestamp S)))\n (interactions (class InteractionRoot best_effort receive (parameter p))))",
];

const ALPHABET: &[u8] = b"<>/=\"'()[].,;&#x \n\tabcHLA0123-:!?";

fn mutate(seed: &str, rng: &mut Rng) -> String {
    let mut bytes = seed.as_bytes().to_vec();
    for _ in 0..1 + rng.below(6) {
        let at = rng.below(bytes.len().max(1));
        let letter = rng.pick(ALPHABET).copied().unwrap_or(b' ');
        match rng.below(3) {
            0 if !bytes.is_empty() => {
                bytes.remove(at.min(bytes.len() - 1));
            }
            1 => bytes.insert(at.min(bytes.len()), letter),
            _ if !bytes.is_empty() => {
                let i = at.min(bytes.len() - 1);
                bytes[i] = letter;
            }
            _ => {}
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

#[test]
fn seeds_parse_and_mutations_never_panic() {
    for seed in SEEDS {
        cb3a_fom::parse_str(seed, "seed").unwrap_or_else(|e| panic!("{e}"));
    }
    let mut rng = Rng::new(0x5eed_cb3a);
    for round in 0..3000 {
        let seed = SEEDS[round % SEEDS.len()];
        let text = mutate(seed, &mut rng);
        if let Ok(m) = cb3a_fom::parse_str(&text, "mutant") {
            let _ = cb3a_fom::merge(&[cb3a_fom::standard_mim(), m]);
        }
    }
}

#[test]
fn truncations_of_real_files_never_panic() {
    let Some(root) = common::corpus() else { return };
    for file in [
        "portico/resources/test-data/fom/ieee1516e/restaurant/RestaurantProcesses.xml",
        "certi/test/InteractiveFederate/1516-2000/Certi-Test-02.xml",
        "portico/resources/test-data/fom/testfom.fed",
    ] {
        let text = std::fs::read_to_string(root.join(file)).unwrap();
        let full = cb3a_fom::parse_str(&text, file);
        assert!(full.is_ok(), "{file}: {full:?}");
        let step = (text.len() / 400).max(1);
        for cut in (0..text.len()).step_by(step) {
            let Some(prefix) = text.get(..cut) else { continue };
            // A cut file is broken unless the cut falls after the root's end.
            if let Err(e) = cb3a_fom::parse_str(prefix, file) {
                assert!(e.location.line >= 1, "{e}");
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    #[test]
    fn arbitrary_text_never_panics(s in "(<[a-zA-Z]{0,12}( [a-z]{1,6}=\"[^\"]{0,8}\")*/?>|</[a-zA-Z]{0,12}>|[ -~\n]{0,16}|\\(|\\)|;;)*") {
        let _ = cb3a_fom::parse_str(&s, "prop");
    }

    #[test]
    fn wrapped_garbage_in_an_object_model_never_panics(inner in "[ -~\n]{0,200}") {
        let text = format!("<objectModel><dataTypes><arrayDataTypes><arrayData><name>A</name><dataType>HLAbyte</dataType><cardinality>{inner}</cardinality></arrayData></arrayDataTypes></dataTypes></objectModel>");
        let _ = cb3a_fom::parse_str(&text, "prop");
    }
}
