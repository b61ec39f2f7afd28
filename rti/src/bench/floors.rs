//! The floors of a benchmark run: the same traffic without the RTI (a bare queue, raw
//! loopback TCP, and a byte-copying relay), measured in the same run so that RTI figures
//! read as ratios that survive a loaded or slow machine.

use std::io::{Read, Write};
use std::net::{TcpListener, TcpStream};
use std::time::{Duration, Instant};

use prost::bytes::Bytes;

use super::{BenchConfig, Latency, Throughput, stats, warm_up_loops};
use crate::error::RtiError;
use crate::types::AttributeHandle;

fn io(e: std::io::Error) -> RtiError {
    RtiError::RTIinternalError(format!("raw TCP bench: {e}"))
}

/// A raw TCP ping-pong of 100-byte messages on loopback: the floor for the RTI's round trip.
pub(super) fn raw_tcp_latency(cfg: &BenchConfig) -> Result<Latency, RtiError> {
    let listener = TcpListener::bind("127.0.0.1:0").map_err(io)?;
    let addr = listener.local_addr().map_err(io)?;
    let pings = cfg.pings;
    let echo = std::thread::spawn(move || -> std::io::Result<()> {
        let (mut s, _) = listener.accept()?;
        s.set_nodelay(true)?;
        let mut buf = [0u8; 100];
        for _ in 0..pings {
            s.read_exact(&mut buf)?;
            s.write_all(&buf)?;
        }
        Ok(())
    });
    let mut s = TcpStream::connect(addr).map_err(io)?;
    s.set_nodelay(true).map_err(io)?;
    s.set_read_timeout(Some(Duration::from_secs(5))).map_err(io)?;
    let mut buf = [7u8; 100];
    let mut samples = Vec::with_capacity(pings);
    for _ in 0..pings {
        let t0 = Instant::now();
        s.write_all(&buf).map_err(io)?;
        s.read_exact(&mut buf).map_err(io)?;
        samples.push(t0.elapsed().as_secs_f64() * 1e6);
    }
    echo.join().map_err(|_| RtiError::RTIinternalError("raw echo thread panicked".into()))?.map_err(io)?;
    Ok(stats("raw tcp", samples))
}

/// The in-memory floor: the same payloads through a bare queue, no RTI.
pub(super) fn raw_queue_throughput(cfg: &BenchConfig, payload: usize) -> Throughput {
    let bytes = Bytes::from(vec![0xA5u8; payload]);
    let mut q: std::collections::VecDeque<Vec<(AttributeHandle, Bytes)>> = std::collections::VecDeque::new();
    let mut run = |loops: usize| {
        let mut got = 0u64;
        for _ in 0..loops {
            for _ in 0..cfg.objects {
                q.push_back(vec![(AttributeHandle(0), bytes.clone())]);
            }
            while let Some(v) = q.pop_front() {
                got += std::hint::black_box(v).len() as u64;
            }
        }
        got
    };
    run(warm_up_loops(cfg));
    let start = Instant::now();
    let got = run(cfg.loops);
    Throughput { transport: "raw queue", payload, reflections: got, seconds: start.elapsed().as_secs_f64() }
}

/// The TCP floor: length-prefixed messages of the payload size streamed over loopback,
/// written in the same 64 KiB batches the client uses.
pub(super) fn raw_tcp_throughput(cfg: &BenchConfig, payload: usize) -> Result<Throughput, RtiError> {
    let listener = TcpListener::bind("127.0.0.1:0").map_err(io)?;
    let addr = listener.local_addr().map_err(io)?;
    let count = (cfg.tcp_loops * cfg.objects) as u64;
    let frame = payload + 4;
    let sink = std::thread::spawn(move || -> std::io::Result<(u64, Instant)> {
        let (mut s, _) = listener.accept()?;
        let mut buf = vec![0u8; 256 * 1024];
        let mut total = 0u64;
        let want = count * frame as u64;
        while total < want {
            let n = s.read(&mut buf)?;
            if n == 0 {
                break;
            }
            total += n as u64;
        }
        Ok((total / frame as u64, Instant::now()))
    });
    let mut s = TcpStream::connect(addr).map_err(io)?;
    s.set_nodelay(true).map_err(io)?;
    let mut msg = (payload as u32).to_be_bytes().to_vec();
    msg.extend(std::iter::repeat_n(0xA5u8, payload));
    let mut out = Vec::with_capacity(128 * 1024);
    let start = Instant::now();
    for _ in 0..count {
        out.extend_from_slice(&msg);
        if out.len() >= 64 * 1024 {
            s.write_all(&out).map_err(io)?;
            out.clear();
        }
    }
    s.write_all(&out).map_err(io)?;
    let (got, end) =
        sink.join().map_err(|_| RtiError::RTIinternalError("raw sink panicked".into()))?.map_err(io)?;
    Ok(Throughput {
        transport: "raw tcp",
        payload,
        reflections: got,
        seconds: end.duration_since(start).as_secs_f64(),
    })
}

/// The raw ping-pong through a relay: a client and an echo connect to a relay whose two
/// threads copy bytes from one socket to the other, as an RTI server forwards frames.
pub(super) fn raw_relay_latency(cfg: &BenchConfig) -> Result<Latency, RtiError> {
    let listener = TcpListener::bind("127.0.0.1:0").map_err(io)?;
    let addr = listener.local_addr().map_err(io)?;
    let relay = std::thread::spawn(move || -> std::io::Result<()> {
        let (a, _) = listener.accept()?;
        let (b, _) = listener.accept()?;
        a.set_nodelay(true)?;
        b.set_nodelay(true)?;
        let (a2, b2) = (a.try_clone()?, b.try_clone()?);
        let back = std::thread::spawn(move || copy(b2, a2));
        copy(a, b)?;
        back.join().map_err(|_| std::io::Error::other("relay thread panicked"))?
    });
    let mut client = TcpStream::connect(addr).map_err(io)?;
    let mut echo = TcpStream::connect(addr).map_err(io)?;
    for s in [&client, &echo] {
        s.set_nodelay(true).map_err(io)?;
        s.set_read_timeout(Some(Duration::from_secs(5))).map_err(io)?;
    }
    let pings = cfg.pings;
    let echoer = std::thread::spawn(move || -> std::io::Result<()> {
        let mut buf = [0u8; 100];
        for _ in 0..pings {
            echo.read_exact(&mut buf)?;
            echo.write_all(&buf)?;
        }
        Ok(())
    });
    let mut buf = [7u8; 100];
    let mut samples = Vec::with_capacity(pings);
    for _ in 0..pings {
        let t0 = Instant::now();
        client.write_all(&buf).map_err(io)?;
        client.read_exact(&mut buf).map_err(io)?;
        samples.push(t0.elapsed().as_secs_f64() * 1e6);
    }
    echoer
        .join()
        .map_err(|_| RtiError::RTIinternalError("relay echo thread panicked".into()))?
        .map_err(io)?;
    // Closing the client ends the relay: EOF on one side shuts the other down.
    drop(client);
    relay.join().map_err(|_| RtiError::RTIinternalError("relay thread panicked".into()))?.map_err(io)?;
    Ok(stats("raw relay", samples))
}

/// Copies `from` to `to` until EOF, then shuts `to` down so the far side sees EOF too.
fn copy(mut from: TcpStream, mut to: TcpStream) -> std::io::Result<()> {
    let mut buf = [0u8; 4096];
    loop {
        let n = from.read(&mut buf)?;
        let Some(chunk) = buf.get(..n).filter(|c| !c.is_empty()) else {
            return to.shutdown(std::net::Shutdown::Write);
        };
        to.write_all(chunk)?;
    }
}
