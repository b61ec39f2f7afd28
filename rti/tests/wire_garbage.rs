//! Garbage on the RTI's TCP protocol: the frame reader and the request conversion the server
//! runs on every frame must turn any byte stream into messages or typed errors, never a
//! panic, and a server fed garbage must keep serving the federates that behave.
#![allow(clippy::unwrap_used)]

use std::io::{Read, Write};
use std::net::{Shutdown, TcpStream};
use std::time::Duration;

use cb3a_rti::wire::{FrameError, FrameReader, PROTOCOL_VERSION, encode_frame, pb, request_from_pb};
use cb3a_rti::*;
use prost::Message;

use cb3a_test_support::Rng;

/// Feeds `bytes` in random chunks and decodes until the reader needs more or fails; every
/// decoded body also goes through the server's request conversion. Returns the outcome.
fn drain(rng: &mut Rng, bytes: &[u8], max: usize) -> (usize, Option<FrameError>) {
    let mut reader = FrameReader::new(max);
    let mut frames = 0;
    let mut rest = bytes;
    while !rest.is_empty() {
        let n = (1 + rng.below(64)).min(rest.len());
        reader.push(&rest[..n]);
        rest = &rest[n..];
        loop {
            match reader.next::<pb::ClientFrame>() {
                Ok(Some(frame)) => {
                    frames += 1;
                    if let Some(body) = frame.body
                        && let Err(reason) = request_from_pb(body)
                    {
                        assert!(!reason.is_empty(), "a refused request must say why");
                    }
                }
                Ok(None) => break,
                Err(e) => return (frames, Some(e)),
            }
        }
    }
    (frames, None)
}

fn sample_frames() -> Vec<pb::ClientFrame> {
    use pb::client_frame::Body;
    vec![
        pb::ClientFrame {
            id: 0,
            body: Some(Body::Hello(pb::Hello {
                protocol_version: PROTOCOL_VERSION,
                client_name: "g".into(),
                secret: String::new(),
            })),
        },
        pb::ClientFrame {
            id: 1,
            body: Some(Body::JoinFederationExecution(pb::JoinFederationExecution {
                federate_name: "a".into(),
                federate_type: "t".into(),
                federation: "f".into(),
                additional_fom_modules: vec![],
            })),
        },
        pb::ClientFrame {
            id: 2,
            body: Some(Body::UpdateAttributeValues(pb::UpdateAttributeValues {
                object: 1,
                values: vec![pb::HandleValue { handle: 2, value: vec![1, 2, 3].into() }],
                tag: Default::default(),
                time: Some(1000),
            })),
        },
    ]
}

#[test]
fn random_streams_decode_or_fail_typed_never_panic() {
    let mut rng = Rng::new(0x5eed);
    let mut failures = 0;
    for _ in 0..3000 {
        let len = rng.below(300);
        let garbage = rng.bytes(len);
        if drain(&mut rng, &garbage, 1024).1.is_some() {
            failures += 1;
        }
    }
    assert!(failures > 1000, "garbage was mostly accepted ({failures} failures): the reader checks nothing");
}

#[test]
fn mutated_valid_streams_never_panic() {
    let mut valid = Vec::new();
    for f in sample_frames() {
        encode_frame(&f, &mut valid);
    }
    let mut rng = Rng::new(7);
    for _ in 0..3000 {
        let mut bytes = valid.clone();
        for _ in 0..1 + rng.below(4) {
            let at = rng.below(bytes.len());
            match rng.below(3) {
                0 => bytes[at] ^= 1 << rng.below(8),
                1 => bytes[at] = rng.next_u64() as u8,
                _ => {
                    bytes.remove(at);
                }
            }
        }
        drain(&mut rng, &bytes, 1024);
    }
}

#[test]
fn every_truncation_of_valid_frames_waits_for_more_and_keeps_what_came() {
    let frames = sample_frames();
    let mut valid = Vec::new();
    let mut ends = Vec::new();
    for f in &frames {
        encode_frame(f, &mut valid);
        ends.push(valid.len());
    }
    for cut in 0..valid.len() {
        let mut reader = FrameReader::new(1024);
        reader.push(&valid[..cut]);
        let mut got = Vec::new();
        while let Some(f) = reader.next::<pb::ClientFrame>().unwrap() {
            got.push(f);
        }
        let complete = ends.iter().filter(|&&e| e <= cut).count();
        assert_eq!(got, frames[..complete], "cut at {cut}");
    }
}

#[test]
fn oversized_and_overlong_prefixes_are_typed_errors() {
    for len in [1025u64, 1 << 20, u64::from(u32::MAX), u64::MAX >> 1] {
        let mut prefix = Vec::new();
        prost::encoding::encode_varint(len, &mut prefix);
        let mut reader = FrameReader::new(1024);
        reader.push(&prefix);
        assert_eq!(reader.next::<pb::ClientFrame>(), Err(FrameError::TooLarge { len, max: 1024 }));
    }
    // Eleven continuation bytes, and a tenth byte carrying bits past 64.
    for prefix in [vec![0xff; 11], [vec![0x80; 9], vec![0x02]].concat()] {
        let mut reader = FrameReader::new(1024);
        reader.push(&prefix);
        assert_eq!(reader.next::<pb::ClientFrame>(), Err(FrameError::BadLength), "{prefix:x?}");
    }
}

#[test]
fn random_frame_bodies_convert_to_requests_or_name_the_problem() {
    let mut rng = Rng::new(99);
    for _ in 0..5000 {
        let len = rng.below(80);
        let bytes = rng.bytes(len);
        if let Ok(pb::ClientFrame { body: Some(body), .. }) = pb::ClientFrame::decode(bytes.as_slice())
            && let Err(reason) = request_from_pb(body)
        {
            assert!(!reason.is_empty());
        }
    }
}

/// Reads until the server closes the connection; panics if it does not within the timeout.
fn until_closed(s: &mut TcpStream) {
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    let mut chunk = [0u8; 4096];
    loop {
        match s.read(&mut chunk) {
            Ok(0) => return,
            Ok(_) => {}
            Err(e) if e.kind() == std::io::ErrorKind::ConnectionReset => return,
            Err(e) => panic!("the server kept a garbage connection open: {e}"),
        }
    }
}

#[test]
fn a_server_fed_garbage_keeps_serving_a_good_federate() {
    let limits = ServerLimits { handshake_timeout: Duration::from_secs(2), ..ServerLimits::default() };
    let config = ServerConfig { limits, ..ServerConfig::default() };
    // A prebuilt model cannot cross TCP: the federation is created on the in-process side.
    let rti = InProcessRti::new();
    let mut local = RtiAmbassador::connect(&Endpoint::in_process(&rti)).unwrap();
    local
        .create_federation_execution_with_model("garbage", bench::hperf_model(), FederationOptions::default())
        .unwrap();
    let server = spawn_server_for("127.0.0.1:0", config, rti).unwrap();
    let mut good = RtiAmbassador::connect(&server.endpoint()).unwrap();
    good.join_federation_execution("good", "test", "garbage").unwrap();
    let addr = server.local_addr();
    let mut rng = Rng::new(2026);
    for round in 0..20 {
        let mut s = TcpStream::connect(addr).unwrap();
        if round % 2 == 1 {
            // Past the handshake, so the garbage reaches the request decoder.
            let mut hello = Vec::new();
            encode_frame(&sample_frames()[0], &mut hello);
            s.write_all(&hello).unwrap();
        }
        let len = 1 + rng.below(200);
        // The server may close as soon as it has seen enough garbage: a failed write is fine.
        let _ = s.write_all(&rng.bytes(len));
        let _ = s.shutdown(Shutdown::Write);
        until_closed(&mut s);
        let listed = good.list_federation_executions().unwrap();
        assert!(listed.iter().any(|f| f.name == "garbage"), "round {round}: {listed:?}");
    }
    good.resign_federation_execution(ResignAction::DeleteObjectsThenDivest).unwrap();
    server.shutdown();
}
