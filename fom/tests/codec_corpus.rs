//! Every datatype of every FOM in `$FOM_CORPUS` compiles to a codec, or is refused with a
//! typed error naming it; the default value of each compiled datatype survives
//! encode/decode; garbage never makes a real datatype's decoder panic.
#![allow(clippy::unwrap_used)]

mod common;

use std::path::{Path, PathBuf};

use cb3a_fom::codec::{CodecBuilder, PlanError};
use cb3a_fom::{ObjectModel, parse_file, standard_mim};

/// The monolithic RPR FOM 2.0: self-contained, so every datatype must compile.
const RPR_2010: &str = "rpr2.0-siso/annexB-informative/RPR_FOM_v2.0_1516-2010.xml";

/// Negative fixtures of Portico whose defect is in a datatype definition.
const EXPECTED_REFUSALS: &[&str] = &[
    "portico/resources/test-data/fom/ieee1516e/datatypes/datatypes.xml: datatype `RangeArray`: \
     HLAfixedArray needs a fixed cardinality, dimension 1 is Range(2, 5)",
    "portico/resources/test-data/fom/ieee1516e/datatypes/enumeratedRepresentationNotABasicType.xml: \
     datatype `WaiterTasks`: representation `HLAhandleList` is not an integer type",
];

fn xml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            xml_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "xml") {
            out.push(p);
        }
    }
}

/// What happened to the datatypes of one file.
#[derive(Default)]
struct Tally {
    compiled: usize,
    /// Datatypes using a datatype of another module (no defect of the file itself).
    unresolved: usize,
    refused: Vec<String>,
    round_trip_failures: Vec<String>,
}

fn check_model(module: &ObjectModel, federation: &ObjectModel, tally: &mut Tally) {
    let mut builder = CodecBuilder::new(federation);
    for dt in &module.datatypes {
        let codec = match builder.codec(dt.name()) {
            Ok(codec) => codec,
            Err(PlanError::Unknown { .. }) => {
                tally.unresolved += 1;
                continue;
            }
            Err(e @ (PlanError::Recursive { .. } | PlanError::Invalid { .. })) => {
                tally.refused.push(e.to_string());
                continue;
            }
        };
        tally.compiled += 1;
        for garbage in [[0xffu8; 64], [0x00; 64], [0x7f; 64]] {
            let _ = codec.decode(&garbage);
        }
        let value = codec.default_value();
        let Ok(bytes) = codec.encode(&value) else {
            tally.round_trip_failures.push(format!("{}: default does not encode", dt.name()));
            continue;
        };
        let back = codec.decode(&bytes);
        // Custom-encoded parts take the rest of the value, so only standard types promise an
        // exact round trip.
        if back.as_ref() != Ok(&value) && !codec.has_opaque_parts() {
            tally.round_trip_failures.push(format!("{}: {back:?}", dt.name()));
        }
    }
}

/// The module's datatypes plus the MIM's it does not redefine. (Not `merge`: how modules
/// combine is the merge tests' business; this test is about encoding what each file declares.)
fn with_mim_datatypes(module: &ObjectModel, mim: &ObjectModel) -> ObjectModel {
    let mut m = module.clone();
    let extra: Vec<_> =
        mim.datatypes.iter().filter(|d| module.datatype(d.name()).is_none()).cloned().collect();
    m.datatypes.extend(extra);
    m.reindex();
    m
}

#[test]
fn every_corpus_datatype_compiles_or_is_refused_by_name() {
    let Some(dir) = common::corpus() else { return };
    let mut files = Vec::new();
    xml_files(&dir, &mut files);
    let mim = standard_mim();
    let (mut parsed, mut compiled, mut unresolved) = (0, 0, 0);
    let (mut refused, mut failures) = (Vec::new(), Vec::new());
    for file in &files {
        // Files the parser rejects are the parser tests' business.
        let Ok(module) = parse_file(file) else { continue };
        parsed += 1;
        let mut tally = Tally::default();
        check_model(&module, &with_mim_datatypes(&module, &mim), &mut tally);
        let name = file.strip_prefix(&dir).unwrap_or(file).display().to_string().replace('\\', "/");
        if name == RPR_2010 {
            assert_eq!((tally.unresolved, &tally.refused), (0, &vec![]), "{name}: every datatype compiles");
            assert!(tally.compiled > 250, "{name}: only {} datatypes", tally.compiled);
        }
        compiled += tally.compiled;
        unresolved += tally.unresolved;
        refused.extend(tally.refused.into_iter().map(|r| format!("{name}: {r}")));
        failures.extend(tally.round_trip_failures.into_iter().map(|f| format!("{name}: {f}")));
    }
    eprintln!(
        "{parsed} of {} files parsed; {compiled} datatypes compiled, {unresolved} use other modules' types",
        files.len()
    );
    cb3a_test_support::fixtures::ran("FOM corpus codecs", parsed, "FOM files");
    assert!(failures.is_empty(), "round trips failed:\n{}", failures.join("\n"));
    // The only definitions refused are Portico's deliberately broken ones.
    assert_eq!(refused, EXPECTED_REFUSALS, "refused datatypes");
}
