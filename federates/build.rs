//! Generates the typed UAVSim messages from the federation's FOM: edit
//! `federations/uavsim/UAVSim.xml`, rebuild, and the structs follow.
fn main() {
    if let Err(err) = cb3a_codegen::Config::new()
        .fom_module("../federations/uavsim/UAVSim.xml")
        .out_name("uavsim")
        .quiet_mim(true)
        .generate()
    {
        // A broken FOM must stop the build with its file:line:col, not with a panic trace.
        println!("cargo:warning=UAVSim FOM: {err}");
        std::process::exit(1);
    }
}
