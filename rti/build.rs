//! Compiles the RTI's protobuf schemas with protox (pure Rust, no `protoc` needed):
//! `proto/cb3a_rti.proto` (the native protocol) and `proto/fedpro/fedpro.proto` (the
//! HLA 4 Federate Protocol subset).

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("cargo:rerun-if-changed=proto/cb3a_rti.proto");
    println!("cargo:rerun-if-changed=proto/fedpro/fedpro.proto");
    let fds = protox::compile(["proto/cb3a_rti.proto"], ["proto"])?;
    prost_build::Config::new().bytes(["."]).compile_fds(fds)?;
    let fds = protox::compile(["fedpro.proto"], ["proto/fedpro"])?;
    prost_build::Config::new().bytes(["."]).compile_fds(fds)?;
    Ok(())
}
