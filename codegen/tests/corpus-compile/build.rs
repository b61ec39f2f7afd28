//! Generates one module per FOM. The awkward small FOM shipped here and the project's UAVSim
//! FOM are always generated;
//! RPR FOM 2.0, the MIM alone and NETN+RPR only when FOM_CORPUS names the corpus (relative
//! paths are taken from the workspace root, as CI sets `FOM_CORPUS=../shared/foms`).

use std::path::Path;

const RPR: &str = "rpr2.0-siso/annexB-informative/RPR_FOM_v2.0_1516-2010.xml";
const NETN: &str = "netn/merged-1516-2010/NETN-Merged-With-RPR.xml";
/// The merged NETN file uses datatypes (`EpochTime`, ...) that its companion defines.
const NETN_MIM: &str = "netn/merged-1516-2010/NETN-MIM.xml";

fn main() {
    println!("cargo:rustc-check-cfg=cfg(fom_corpus)");
    println!("cargo:rerun-if-env-changed=FOM_CORPUS");
    println!("cargo:rerun-if-env-changed=CI");
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    if let Err(e) = run(here) {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run(here: &Path) -> Result<(), cb3a_codegen::CodegenError> {
    cb3a_codegen::Config::new().fom_module(here.join("fom/awkward.xml")).out_name("awkward").generate()?;
    // The project's own FOM lives in the repository: always generated.
    cb3a_codegen::Config::new()
        .fom_module(here.join("../../../federations/uavsim/UAVSim.xml"))
        .out_name("uavsim")
        .quiet_mim(true)
        .generate()?;
    // Unset under CI, or set to nothing, fails the build (cb3a_test_support::fixtures).
    let workspace = here.join("../../..");
    let Some(corpus) =
        cb3a_test_support::fixtures::fixture("FOM_CORPUS", &workspace, "the RPR, MIM and NETN modules")
    else {
        println!(
            "cargo:warning=FOM_CORPUS is not set: only the awkward test FOM and UAVSim are generated (set FOM_CORPUS=../shared/foms for RPR, MIM and NETN)"
        );
        return Ok(());
    };
    cb3a_codegen::Config::new().fom_module(corpus.join(RPR)).out_name("rpr").generate()?;
    cb3a_codegen::Config::new().out_name("mim").generate()?;
    cb3a_codegen::Config::new()
        .fom_module(corpus.join(NETN_MIM))
        .fom_module(corpus.join(NETN))
        .out_name("netn")
        .generate()?;
    println!("cargo:rustc-cfg=fom_corpus");
    Ok(())
}
