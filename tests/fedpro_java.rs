//! A Java monitor on the reference Federate Protocol client joins a running GeoSurv II
//! mission (`cb3a run --rti tcp://...` against `cb3a rti`) through `cb3a rti`'s Federate
//! Protocol port, subscribes to GPSENSOR and decodes every attribute; a native Rust
//! subscriber records the bytes the Rust GPS federate sent. The Java values are those
//! bytes exactly, reflection for reflection. Under CI a missing javac or client fails.
#![allow(clippy::unwrap_used)]

#[path = "../rti/tests/fedpro_support/mod.rs"]
mod fedpro_support;

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use cb3a_rti::*;
use fedpro_support::Java;

mod common;

use common::{BIN, Guard, MISSION, start_rti_with_fedpro};

const ATTRIBUTES: [&str; 6] = ["Longitude", "Latitude", "Altitude", "Heading", "GroundSpeed", "Track"];

/// A line as the Java monitor prints it, from raw HLAfloat64BE attribute values.
fn gps_line(values: &[(AttributeHandle, prost::bytes::Bytes)], handles: &[AttributeHandle]) -> String {
    let mut line = String::from("GPS");
    for (name, h) in ATTRIBUTES.iter().zip(handles) {
        match values.iter().find(|(a, _)| a == h) {
            Some((_, v)) => {
                let bits = u64::from_be_bytes(v[..].try_into().expect("HLAfloat64BE is 8 bytes"));
                line.push_str(&format!(" {name}={bits:x}"));
            }
            None => line.push_str(&format!(" {name}=absent")),
        }
    }
    line
}

/// The Java line without the decimal renderings (Java and Rust print doubles differently).
fn bits_only(java: &str) -> String {
    java.split(' ').map(|f| f.split(':').next().unwrap_or(f)).collect::<Vec<_>>().join(" ")
}

#[test]
fn a_java_monitor_decodes_the_running_missions_gpsensor_exactly_as_the_rust_federate_sent_it() {
    let java_dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("rti/tests/java");
    let Some(java) = Java::compile_in(&java_dir, &["GpsMonitor.java"]) else { return };
    let (_rti, native, fedpro) = start_rti_with_fedpro();
    let fedpro = fedpro.trim_start_matches("fedpro://").to_string();

    let mut monitor = java.spawn("GpsMonitor", &[fedpro], &[]);
    // The monitor polls for the mission's federation; the mission starts now.
    let mut mission = Guard(
        Command::new(BIN)
            .args(["run", MISSION, "--rti", &native, "--quiet"])
            .stdout(Stdio::piped())
            .spawn()
            .unwrap(),
    );

    // The Rust subscriber: joins the same federation over the native protocol.
    let mut sub = RtiAmbassador::connect_str(&native).unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    let federation = loop {
        let list = sub.list_federation_executions().unwrap();
        if let Some(f) = list.into_iter().find(|f| f.name.starts_with("UAVSim_")) {
            break f.name;
        }
        assert!(Instant::now() < deadline, "the mission created no federation");
        std::thread::sleep(Duration::from_millis(20));
    };
    sub.join_federation_execution("rust-gps-recorder", "monitor", &federation).unwrap();
    let gps = sub.get_object_class_handle("GPSENSOR").unwrap();
    let handles: Vec<AttributeHandle> =
        ATTRIBUTES.iter().map(|a| sub.get_attribute_handle(gps, a).unwrap()).collect();
    sub.subscribe_object_class_attributes(gps, &handles).unwrap();
    monitor.expect_line("JOINED UAVSim_", Duration::from_secs(60));

    let mut rust_lines = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(300);
    while mission.0.try_wait().unwrap().is_none() {
        assert!(Instant::now() < deadline, "the mission did not finish");
        sub.evoke_callbacks(Duration::from_millis(50), |cb| {
            if let Callback::ReflectAttributeValues { values, .. } = cb {
                rust_lines.push(gps_line(&values, &handles));
            }
        })
        .unwrap();
    }
    assert!(mission.0.wait().unwrap().success(), "the mission failed");
    // Let the last reflections reach both subscribers.
    sub.evoke_callbacks(Duration::from_millis(500), |cb| {
        if let Callback::ReflectAttributeValues { values, .. } = cb {
            rust_lines.push(gps_line(&values, &handles));
        }
    })
    .unwrap();
    std::thread::sleep(Duration::from_millis(500));
    monitor.kill();
    let java_lines: Vec<String> =
        monitor.drain().into_iter().filter(|l| l.starts_with("GPS")).map(|l| bits_only(&l)).collect();

    println!(
        "Java monitor decoded {} GPSENSOR reflections, the Rust recorder {}",
        java_lines.len(),
        rust_lines.len()
    );
    assert!(java_lines.len() >= 50, "the monitor saw the mission's GPS: {} lines", java_lines.len());
    // Both joined the running mission at slightly different moments: the Java reflections
    // are a contiguous run of the Rust ones, value for value.
    let first = rust_lines.iter().position(|l| *l == java_lines[0]);
    let Some(start) = first else {
        panic!("the monitor's first sample is not one the Rust federate sent: {}", java_lines[0])
    };
    let overlap = java_lines.len().min(rust_lines.len() - start);
    assert!(overlap >= 50, "overlap of {overlap} reflections");
    assert_eq!(&java_lines[..overlap], &rust_lines[start..start + overlap]);
    assert!(
        java_lines.iter().all(|l| !l.contains("absent") && !l.contains("undecodable")),
        "{:?}",
        java_lines[0]
    );
}
