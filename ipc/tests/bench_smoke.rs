//! The benchmark entry point the CLI calls produces its three rows (tiny counts; the
//! figures themselves come from `cargo bench -p cb3a-ipc --bench ipc`).
#![allow(clippy::unwrap_used)]

use cb3a_ipc::bench::{BenchConfig, run};

#[test]
fn bench_runs_and_reports_every_row() {
    let cfg = BenchConfig {
        round_trips: 50,
        warmup: 5,
        throughput_messages: 500,
        throughput_runs: 1,
        central: None,
    };
    let r = run(&cfg).unwrap();
    assert_eq!(r.rows.len(), 3);
    assert!(r.rows.iter().all(|row| row.wire_bytes == 61));
    for row in &r.rows[..2] {
        assert!(row.p99.unwrap() >= row.median.unwrap(), "{}: p99 below median", row.name);
    }
    assert!(r.rows[2].msgs_per_sec.unwrap() > 0.0);
    let text = r.to_string();
    assert!(text.contains("IPC routed round trip") && text.contains("raw TCP"), "{text}");
}

mod common;

#[test]
fn both_centrals_are_measured_in_one_run() {
    let Some(dir) = common::cmu::cmu_dir("both_centrals_are_measured_in_one_run") else { return };
    let cfg = cb3a_ipc::bench_centrals::CompareConfig {
        round_trips: 50,
        warmup: 5,
        throughput_messages: 2000,
        rounds: 2,
        direct: false,
        unix: true,
    };
    let r = cb3a_ipc::bench_centrals::compare(&dir.join("bin/central"), &cfg).unwrap();
    let names: Vec<&str> = r.transports.iter().map(|t| t.transport).collect();
    assert_eq!(names, ["TCP", "Unix"], "both transports, TCP first");
    for t in &r.transports {
        for c in [&t.ours, &t.real] {
            assert!(c.rtt_p99.unwrap() >= c.rtt_median.unwrap(), "{} {}", t.transport, c.name);
            assert!(c.msgs_per_sec > 0.0, "{} {}", t.transport, c.name);
            assert!(c.cpu_per_msg.is_some(), "{} {}: no CPU figure from /proc", t.transport, c.name);
            assert!(c.wide_msgs_per_sec > 0.0, "{} {}", t.transport, c.name);
            assert!(c.wide_cpu_per_msg.is_some(), "{} {}: no CPU figure at capacity 64", t.transport, c.name);
            assert!(
                c.rtt_cpu_per_msg.is_some(),
                "{} {}: no CPU figure for the round trips",
                t.transport,
                c.name
            );
        }
        let relay = t.relay.as_ref().expect("routed tables have a relay row");
        assert!(relay.rtt_p99.unwrap() >= relay.rtt_median.unwrap(), "{}", t.transport);
        assert!(relay.msgs_per_sec > 0.0 && relay.cpu_per_msg.is_some(), "{}", t.transport);
    }
    let text = r.to_string();
    assert!(text.contains("ours/real: RTT") && text.contains("real "), "{text}");
    assert!(text.contains("over TCP") && text.contains("over Unix"), "{text}");
    assert!(text.contains("\nrelay ") && text.contains("Over the relay: RTT"), "{text}");
    assert!(text.contains("IPC_setCapacity(64)"), "{text}");
}

#[test]
fn both_centrals_are_measured_in_direct_mode_too() {
    let Some(dir) = common::cmu::cmu_dir("both_centrals_are_measured_in_direct_mode_too") else { return };
    let cfg = cb3a_ipc::bench_centrals::CompareConfig {
        round_trips: 50,
        warmup: 5,
        throughput_messages: 2000,
        rounds: 2,
        direct: true,
        unix: false,
    };
    let r = cb3a_ipc::bench_centrals::compare(&dir.join("bin/central"), &cfg).unwrap();
    assert_eq!(r.transports.len(), 1);
    for c in [&r.transports[0].ours, &r.transports[0].real] {
        assert!(c.rtt_p99.unwrap() >= c.rtt_median.unwrap(), "{}", c.name);
        assert!(c.msgs_per_sec > 0.0, "{}", c.name);
    }
    assert!(r.transports[0].relay.is_none(), "central is off the data path: no relay row");
    let text = r.to_string();
    assert!(text.contains("direct mode") && text.contains("ours/real, direct: RTT"), "{text}");
}
