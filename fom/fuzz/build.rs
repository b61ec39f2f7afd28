//! Generates the typed code of the awkward test FOM (identifier hazards and `Tree`, a record
//! holding a variable array of itself) for the `generated_decode` target.

fn main() {
    let fom = concat!(env!("CARGO_MANIFEST_DIR"), "/../../codegen/tests/corpus-compile/fom/awkward.xml");
    if let Err(e) = cb3a_codegen::Config::new().fom_module(fom).out_name("awkward").quiet_mim(true).generate() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}
