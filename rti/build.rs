//! Compiles rti/proto/cb3a_rti.proto with protox (pure Rust, no `protoc` needed).

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("cargo:rerun-if-changed=proto/cb3a_rti.proto");
    let fds = protox::compile(["proto/cb3a_rti.proto"], ["proto"])?;
    prost_build::Config::new().bytes(["."]).compile_fds(fds)?;
    Ok(())
}
