//! A federate in another language: `tests/foreign/gps_federate.py`, standard-library Python
//! written from docs/protocol.md alone, publishes GPSENSOR updates through `cb3a rti`, and a
//! Rust federate decodes them with the structs generated from the same FOM. This is the
//! README's claim that the TCP protocol and the IEEE 1516.2 value encoding are enough to
//! plug in a federate without cb3a's code.
#![allow(clippy::unwrap_used)]

use std::collections::HashMap;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use cb3a_federates::messages::{Message, MessageKind};
use cb3a_rti::{AttributeHandle, Callback, FomModule, ResignAction, RtiAmbassador};

mod common;

use common::{Guard, start_rti};

const SCRIPT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/foreign/gps_federate.py");
const FOM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/federations/uavsim/UAVSim.xml");
const FEDERATION: &str = "foreign";
const UPDATES: usize = 20;

fn python_available() -> bool {
    Command::new("python3")
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// The Python federate's stdout and stderr, for failure messages.
fn output_of(dir: &Path) -> String {
    let read = |name: &str| std::fs::read_to_string(dir.join(name)).unwrap_or_default();
    format!("--- stdout\n{}--- stderr\n{}", read("py.out"), read("py.err"))
}

/// What the Python script sends in update `i` (the same f64 operations, so equal bits).
fn expected(i: usize) -> (f64, f64, f64) {
    let i = i as f64;
    (45.0 + i * 0.001, -75.0 - i * 0.002, 100.0 + i)
}

#[test]
fn a_python_federate_publishes_gps_updates_that_rust_decodes() {
    if !python_available() {
        // Under CI a missing interpreter is a failure, never a pass by skipping.
        assert!(std::env::var("CI").as_deref() != Ok("true"), "python3 is not on PATH (CI=true)");
        eprintln!("python3 not on PATH: skipping the foreign-federate test");
        return;
    }
    let (_rti, addr) = start_rti(&[]);
    let fom_text = std::fs::read_to_string(FOM).unwrap();

    let mut amb = RtiAmbassador::connect_str(&addr).unwrap();
    amb.create_federation_execution(FEDERATION, &[FomModule::new("UAVSim.xml", fom_text)]).unwrap();
    amb.join_federation_execution("rust-listener", "Listener", FEDERATION).unwrap();
    let class = amb.get_object_class_handle(MessageKind::Gps.fom_class()).unwrap();
    let names = ["Latitude", "Longitude", "Altitude"];
    let handles: Vec<AttributeHandle> =
        names.iter().map(|n| amb.get_attribute_handle(class, n).unwrap()).collect();
    amb.subscribe_object_class_attributes(class, &handles).unwrap();
    // Reflected handles map to the generated struct's field indices through the RTI's names.
    let mut index_of: HashMap<AttributeHandle, usize> = HashMap::new();
    for &h in &handles {
        let name = amb.get_attribute_name(class, h).unwrap();
        let index = MessageKind::Gps.field_names().iter().position(|f| *f == name);
        index_of.insert(h, index.unwrap_or_else(|| panic!("{name} is not a GPSENSOR field")));
    }

    let dir = tempfile::tempdir().unwrap();
    let mut py = Guard(
        Command::new("python3")
            .arg(SCRIPT)
            .args([addr.as_str(), FEDERATION, FOM, &UPDATES.to_string()])
            .stdout(std::fs::File::create(dir.path().join("py.out")).unwrap())
            .stderr(std::fs::File::create(dir.path().join("py.err")).unwrap())
            .spawn()
            .unwrap(),
    );

    let mut fixes = Vec::new();
    let mut discovered = None;
    let deadline = Instant::now() + Duration::from_secs(30);
    while fixes.len() < UPDATES {
        assert!(
            Instant::now() < deadline,
            "only {} of {UPDATES} reflections within 30 s:\n{}",
            fixes.len(),
            output_of(dir.path())
        );
        let mut batch = Vec::new();
        amb.evoke_callbacks(Duration::from_millis(200), |cb| batch.push(cb)).unwrap();
        for cb in batch {
            match cb {
                Callback::DiscoverObjectInstance { object, class: known_as, .. } => {
                    assert_eq!(known_as, class, "discovered as another class");
                    discovered = Some(object);
                }
                Callback::ReflectAttributeValues { object, values, .. } => {
                    assert_eq!(Some(object), discovered, "reflection of an undiscovered object");
                    let pairs: Vec<(usize, &[u8])> =
                        values.iter().map(|(h, v)| (index_of[h], v.as_ref())).collect();
                    match MessageKind::Gps.decode(&pairs, None).unwrap() {
                        Message::Gps(g) => fixes.push((g.latitude, g.longitude, g.altitude)),
                        other => panic!("GPSENSOR decoded as {:?}", other.kind()),
                    }
                }
                _ => {}
            }
        }
        if let Ok(Some(status)) = py.0.try_wait() {
            // Exited: whatever it sent is already queued at the RTI; one more round drains it.
            if !status.success() {
                panic!("python federate failed ({status}):\n{}", output_of(dir.path()));
            }
        }
    }

    let expected: Vec<(f64, f64, f64)> = (0..UPDATES).map(expected).collect();
    assert_eq!(fixes, expected, "decoded GPS fixes differ from what Python sent, or arrived out of order");

    let exit_deadline = Instant::now() + Duration::from_secs(30);
    let status = loop {
        if let Some(s) = py.0.try_wait().unwrap() {
            break s;
        }
        assert!(Instant::now() < exit_deadline, "python federate still running:\n{}", output_of(dir.path()));
        std::thread::sleep(Duration::from_millis(20));
    };
    assert!(status.success(), "python federate exited with {status}:\n{}", output_of(dir.path()));
    let out = output_of(dir.path());
    assert!(out.contains("resigned"), "python federate did not report its resignation:\n{out}");

    amb.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
}
