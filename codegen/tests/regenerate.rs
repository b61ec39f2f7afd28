//! The user's loop: a crate generates its structs from a FOM in build.rs; add a class to the
//! FOM, rebuild, and the new struct is there and round-trips. Runs a real nested
//! `cargo build --offline` on a temporary crate (its dependencies compiled once into a
//! shared directory under this crate's target dir).
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::Command;

const NEW_CLASS: &str = r#"
      <objectClass>
        <name>WaypointReached</name>
        <sharing>PublishSubscribe</sharing>
        <semantics>Added by the regenerate test.</semantics>
        <attribute>
          <name>Index</name>
          <dataType>HLAinteger32BE</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>On change</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Which waypoint.</semantics>
        </attribute>
        <attribute>
          <name>Label</name>
          <dataType>HLAunicodeString</dataType>
          <updateType>Conditional</updateType>
          <updateCondition>On change</updateCondition>
          <ownership>NoTransfer</ownership>
          <sharing>PublishSubscribe</sharing>
          <transportation>HLAreliable</transportation>
          <order>Receive</order>
          <semantics>Its name.</semantics>
        </attribute>
      </objectClass>
"#;

const MAIN_BEFORE: &str = r#"mod fom {
    cb3a_fom::include_fom!("fom");
}
fn main() {
    println!("classes: {}", <fom::objects::Vehicle as cb3a_fom::typed::HlaObjectClass>::CLASS_NAME);
}
"#;

const MAIN_AFTER: &str = r#"mod fom {
    cb3a_fom::include_fom!("fom");
}
use cb3a_fom::typed::{HlaAttributeUpdate, HlaObjectClass};
fn main() {
    let sent = fom::objects::WaypointReached { index: 7, label: "WP7".to_string(), ..Default::default() };
    let mut wire = Vec::new();
    sent.to_update().encode_attributes(&mut wire);
    let pairs: Vec<(usize, &[u8])> = wire.iter().map(|(i, b)| (*i, b.as_slice())).collect();
    let update = fom::objects::WaypointReachedUpdate::decode_attributes(&pairs).expect("decodes");
    let mut received = fom::objects::WaypointReached::default();
    received.apply(&update);
    assert_eq!(received, sent);
    println!("{} index={} label={}", fom::objects::WaypointReached::CLASS_NAME, received.index, received.label);
}
"#;

fn cargo_build(dir: &Path, target: &Path) -> std::process::Output {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    Command::new(cargo)
        .args(["build", "--offline", "--quiet"])
        .current_dir(dir)
        .env("CARGO_TARGET_DIR", target)
        .output()
        .unwrap()
}

fn shared_target() -> PathBuf {
    // Tests run from target/<profile>/deps/<test>; keep the nested build beside them.
    let exe = std::env::current_exe().unwrap();
    let base = exe.ancestors().nth(3).map(Path::to_path_buf).unwrap_or_else(std::env::temp_dir);
    base.join("regenerate-shared")
}

#[test]
fn adding_a_class_to_the_fom_and_rebuilding_gives_its_struct() {
    let started = std::time::Instant::now();
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let fom_crate = here.join("../fom").canonicalize().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let fom = std::fs::read_to_string(here.join("tests/corpus-compile/fom/awkward.xml")).unwrap();
    std::fs::write(dir.join("fom.xml"), &fom).unwrap();
    std::fs::write(
        dir.join("Cargo.toml"),
        format!(
            "[package]\nname = \"regen-probe\"\nversion = \"0.1.0\"\nedition = \"2024\"\n\n\
             [dependencies]\ncb3a-fom = {{ path = {:?} }}\n\n[build-dependencies]\ncb3a-codegen = {{ path = {:?} }}\n\n\
             [workspace]\n",
            fom_crate.display().to_string(),
            here.display().to_string()
        ),
    )
    .unwrap();
    std::fs::write(
        dir.join("build.rs"),
        "fn main() {\n    if let Err(e) = cb3a_codegen::Config::new().fom_module(\"fom.xml\").out_name(\"fom\").generate() {\n        \
         eprintln!(\"{e}\");\n        std::process::exit(1);\n    }\n}\n",
    )
    .unwrap();
    std::fs::create_dir_all(dir.join("src")).unwrap();
    std::fs::write(dir.join("src/main.rs"), MAIN_BEFORE).unwrap();
    let target = shared_target();

    let first = cargo_build(dir, &target);
    assert!(first.status.success(), "first build failed:\n{}", String::from_utf8_lossy(&first.stderr));

    // The edit a user makes: a new class under HLAobjectRoot, and code that uses it.
    let marker = "    </objectClass>\n  </objects>";
    assert!(fom.contains(marker), "test FOM layout changed");
    std::fs::write(dir.join("fom.xml"), fom.replacen(marker, &format!("{NEW_CLASS}{marker}"), 1)).unwrap();
    std::fs::write(dir.join("src/main.rs"), MAIN_AFTER).unwrap();
    let second = cargo_build(dir, &target);
    assert!(second.status.success(), "rebuild failed:\n{}", String::from_utf8_lossy(&second.stderr));

    let exe = target.join("debug/regen-probe");
    let run = Command::new(&exe).output().unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert_eq!(
        String::from_utf8_lossy(&run.stdout).trim(),
        "HLAobjectRoot.WaypointReached index=7 label=WP7"
    );
    eprintln!("regenerate loop took {:.1} s", started.elapsed().as_secs_f64());
}
