//! The Python client package (`clients/python`, installed with `pip install
//! ./clients/python`) passes its own tests against `cb3a rti`: federation services,
//! encodings, the generated protobuf module being current, and a Python operator whose
//! override the Rust SBED acts on. Under `CI=true` a missing python3 or package fails.
#![allow(clippy::unwrap_used)]

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_cb3a");
const TESTS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/clients/python/tests");

fn ci() -> bool {
    std::env::var("CI").as_deref() == Ok("true")
}

#[test]
fn the_python_client_package_passes_its_tests_against_cb3a_rti() {
    let probe = Command::new("python3").args(["-c", "import cb3a_client, google.protobuf"]).output();
    match probe {
        Ok(o) if o.status.success() => {}
        other => {
            let why = match other {
                Ok(o) => String::from_utf8_lossy(&o.stderr).into_owned(),
                Err(e) => format!("python3: {e}"),
            };
            assert!(!ci(), "the Python client is not installed (pip install ./clients/python): {why}");
            eprintln!("python client tests skipped: {why}");
            return;
        }
    }
    let out = Command::new("python3")
        .args(["-m", "unittest", "discover", "-v", "-s", TESTS, "-t", TESTS])
        .env("CB3A_BIN", BIN)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    // unittest reports on stderr: "Ran N tests", then OK or FAILED.
    let ran = err.lines().find(|l| l.starts_with("Ran ")).unwrap_or("no test ran");
    println!("python client: {ran}");
    assert!(out.status.success(), "python client tests failed:\n{err}");
    assert!(!err.contains("skipped") || !ci(), "tests skipped under CI:\n{err}");
    assert!(ran.starts_with("Ran ") && !ran.starts_with("Ran 0 "), "{err}");
}
