//! Garbage on the IPC wire, sans-IO: the frame decoder and the central core must turn any
//! byte stream into frames, a typed error or a closed connection, never a panic, and a
//! central fed garbage on some connections must keep delivering between the others.
#![allow(clippy::unwrap_used)]

use cb3a_ipc::central::{CentralCore, ConnId, Output};
use cb3a_ipc::protocol::builtin_format;
use cb3a_ipc::wire::{ClassId, Frame, FrameDecoder, HEADER_LEN, Header, NO_REF, class, encode_parts};
use cb3a_ipc::{ByteOrder, ProtocolError, Value, WireError, marshal};

use cb3a_test_support::Rng;

// Builtin message ids of CMU IPC 3.9.1 (protocol.rs BUILTINS).
const REGISTER_HANDLER: i32 = 166;
const REGISTER_MESSAGE: i32 = 168;

fn header(intent: i32, class: u16, msg_ref: i32) -> Header {
    Header { parent_ref: NO_REF, intent, class_id: ClassId::little(class), dispatch_ref: NO_REF, msg_ref }
}

fn frame(h: &Header, class_data: &[u8], msg_data: &[u8]) -> Vec<u8> {
    let mut v = Vec::new();
    encode_parts(h, class_data, msg_data, &mut v);
    v
}

fn body(format: &str, fields: Vec<Value>) -> Vec<u8> {
    let mut v = Vec::new();
    marshal(&builtin_format(format), &Value::Struct(fields), ByteOrder::Little, &mut v).unwrap();
    v
}

fn s(v: &str) -> Value {
    Value::String(v.into())
}

fn register(name: &str) -> Vec<u8> {
    let fields = vec![s(name), Value::Int(15), s(cb3a_ipc::protocol::VARCONTENT_FORMAT), s("int")];
    frame(&header(REGISTER_MESSAGE, class::INFORM, 1), &[], &body("{string, int, string, string}", fields))
}

fn subscribe(handler: i64, name: &str) -> Vec<u8> {
    let fields = vec![Value::Int(handler), s(name), s(&format!("HND-{name}"))];
    frame(&header(REGISTER_HANDLER, class::INFORM, 1), &[], &body("{int, string, string}", fields))
}

/// A broadcast of message `id` carrying the 4-byte integer `n` as variable content.
fn publish(id: i32, n: i32) -> Vec<u8> {
    let mut data = Vec::new();
    for v in [4, 4, n] {
        data.extend_from_slice(&v.to_le_bytes());
    }
    frame(&header(id, class::BROADCAST, 2 + n), &[], &data)
}

/// Pushes `bytes` in random chunks and pops frames until the decoder waits or fails.
fn drain(rng: &mut Rng, d: &mut FrameDecoder, bytes: &[u8]) -> (Vec<Frame>, Option<WireError>) {
    let mut frames = Vec::new();
    for piece in bytes.chunks(1 + rng.below(50)) {
        d.push(piece);
        loop {
            match d.next_frame() {
                Ok(Some(f)) => frames.push(f),
                Ok(None) => break,
                Err(e) => return (frames, Some(e)),
            }
        }
    }
    (frames, None)
}

#[test]
fn random_streams_decode_or_fail_typed_never_panic() {
    let mut rng = Rng::new(0x1bc);
    let mut errors = 0;
    for _ in 0..3000 {
        let len = rng.below(400);
        let bytes = rng.bytes(len);
        let mut d = FrameDecoder::new(4096);
        match drain(&mut rng, &mut d, &bytes) {
            (_, Some(_)) => errors += 1,
            // What is left must be exactly what no complete frame could be cut from.
            (_, None) => assert_eq!(d.finish().is_ok(), d.pending() == 0),
        }
    }
    assert!(errors > 1000, "random headers were mostly accepted ({errors} errors)");
}

#[test]
fn every_truncation_waits_and_finish_reports_the_missing_bytes() {
    let frames = [register("M"), subscribe(7, "M"), publish(200, 1)];
    let stream = frames.concat();
    let mut ends = Vec::new();
    let mut end = 0;
    for f in &frames {
        end += f.len();
        ends.push(end);
    }
    for cut in 0..=stream.len() {
        let mut d = FrameDecoder::default();
        d.push(&stream[..cut]);
        let mut got = Vec::new();
        while let Some(f) = d.next_frame().unwrap() {
            got.push(f.encode());
        }
        let complete = ends.iter().filter(|&&e| e <= cut).count();
        assert_eq!(got, frames[..complete], "cut at {cut}");
        let start = if complete == 0 { 0 } else { ends[complete - 1] };
        match d.finish() {
            Ok(()) => assert_eq!(cut, start, "finish accepted a partial frame at {cut}"),
            Err(WireError::Truncated { have, want }) => {
                assert_eq!(have, cut - start, "cut at {cut}");
                if have >= 8 {
                    assert_eq!(want, frames[complete].len(), "cut at {cut}: the header gives the length");
                } else {
                    assert_eq!(want, HEADER_LEN);
                }
            }
            Err(e) => panic!("cut at {cut}: {e}"),
        }
    }
}

#[test]
fn absurd_section_lengths_name_the_field() {
    let good = publish(200, 1);
    for (at, field, value) in [(0, "classTotal", -1i32), (4, "msgTotal", 4097), (0, "classTotal", i32::MIN)] {
        let mut bad = good.clone();
        bad[at..at + 4].copy_from_slice(&value.to_be_bytes());
        let mut d = FrameDecoder::new(4096);
        d.push(&bad);
        match d.next_frame() {
            Err(WireError::AbsurdLength { field: f, value: v, limit }) => {
                assert_eq!((f, v, limit), (field, i64::from(value), 4096));
            }
            other => panic!("{field} = {value}: {other:?}"),
        }
    }
}

/// Feeds `bytes` from `conn`; returns what central wants written or closed.
fn feed(core: &mut CentralCore, conn: ConnId, bytes: &[u8]) -> Vec<Output> {
    let mut out = Vec::new();
    core.receive(conn, bytes, &mut out);
    out
}

/// The frames central sends to `to`.
fn deliveries_to(out: &[Output], to: ConnId) -> Vec<Frame> {
    let mut d = FrameDecoder::default();
    for o in out {
        if let Output::Send { conn, bytes } = o
            && *conn == to
        {
            d.push(bytes);
        }
    }
    std::iter::from_fn(|| d.next_frame().unwrap()).collect()
}

/// The subscriber's acknowledgement of a delivery, which lets central send the next one.
fn ack(dispatch: i32) -> Vec<u8> {
    let h = Header {
        parent_ref: dispatch,
        intent: NO_REF,
        class_id: ClassId::little(class::SUCCESS),
        dispatch_ref: dispatch,
        msg_ref: NO_REF,
    };
    frame(&h, &[], &[])
}

#[test]
fn central_fed_garbage_closes_the_culprits_and_keeps_delivering() {
    let mut core = CentralCore::new(4096);
    let (publ, _) = core.open();
    let (sub, _) = core.open();
    feed(&mut core, publ, &register("M"));
    feed(&mut core, sub, &subscribe(7, "M"));
    // The first user message gets the first user id.
    let m_id = cb3a_ipc::protocol::FIRST_USER_MSG_ID;
    let out = feed(&mut core, publ, &publish(m_id, 1));
    let before = deliveries_to(&out, sub);
    assert_eq!(before.len(), 1, "M is delivered before any garbage: {out:?}");
    feed(&mut core, sub, &ack(before[0].header.msg_ref));
    let session = [register("GARBAGE"), subscribe(9, "GARBAGE"), publish(m_id + 1, 3)].concat();

    let mut rng = Rng::new(42);
    let mut refused = 0;
    for round in 0..400 {
        let (bad, _) = core.open();
        let bytes = if round % 2 == 0 {
            let len = rng.below(300);
            rng.bytes(len)
        } else {
            // A plausible session with a few bytes damaged: gets past the framing.
            let mut b = session.clone();
            for _ in 0..1 + rng.below(3) {
                let at = rng.below(b.len());
                b[at] = rng.next_u64() as u8;
            }
            b
        };
        let mut out = Vec::new();
        for piece in bytes.chunks(1 + rng.below(64)) {
            out.extend(feed(&mut core, bad, piece));
        }
        for o in &out {
            match o {
                Output::Close { conn, error: Some(e) } => {
                    assert_eq!(*conn, bad, "round {round}: garbage closed another connection: {e}");
                    refused += 1;
                }
                Output::Close { conn, error: None } => assert_eq!(*conn, bad, "round {round}"),
                Output::Send { .. } => {}
            }
        }
        let mut out = Vec::new();
        core.closed(bad, &mut out);
        assert_eq!(core.connection_count(), 2, "round {round}: only the good modules remain");
    }
    assert!(refused > 100, "garbage was mostly accepted ({refused} refusals)");

    let out = feed(&mut core, publ, &publish(m_id, 2));
    let after = deliveries_to(&out, sub);
    assert_eq!(after.len(), 1, "the subscriber still gets M: {out:?}");
    assert_eq!(after[0].msg_data[8..], 2i32.to_le_bytes());
    assert!(!out.iter().any(|o| matches!(o, Output::Close { .. })), "{out:?}");
}

#[test]
fn an_unknown_message_id_is_a_protocol_error() {
    let mut core = CentralCore::new(4096);
    let (c, _) = core.open();
    let out = feed(&mut core, c, &publish(12_345, 1));
    assert!(
        out.iter().any(|o| matches!(o, Output::Close { conn, error: Some(ProtocolError::UnknownMessageId { intent: 12_345, .. }) } if *conn == c)),
        "{out:?}"
    );
}
