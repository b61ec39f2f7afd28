//! The IPC rows of `cb3a bench wrappers`: routed round trip and subscriber throughput
//! through our central over loopback, beside a raw TCP ping-pong measured in the same run.
//!
//! Messages are `{int, double, string "hello-uav"}`: 33 bytes of body, 61 on the wire with
//! the header, as in the measurements of the real CMU IPC.

use std::fmt;
use std::io::{Read, Write};
use std::net::{TcpListener, TcpStream};
use std::time::{Duration, Instant};

use crate::central::{self, CentralConfig};
use crate::client::Module;
use crate::error::IpcError;
use crate::value::Value;
use crate::wire::HEADER_LEN;

const FORMAT: &str = "{int, double, string}";

/// How much to measure. The defaults finish in a few seconds.
#[derive(Debug, Clone)]
pub struct BenchConfig {
    pub round_trips: usize,
    pub warmup: usize,
    pub throughput_messages: usize,
    /// Throughput is measured this many times and the median reported (the machine's
    /// load swings single runs a lot).
    pub throughput_runs: usize,
    /// Central to use: `None` starts a private one on a free loopback port.
    pub central: Option<String>,
}

impl Default for BenchConfig {
    fn default() -> Self {
        BenchConfig {
            round_trips: 5_000,
            warmup: 500,
            throughput_messages: 50_000,
            throughput_runs: 3,
            central: None,
        }
    }
}

/// One measured row.
#[derive(Debug, Clone)]
pub struct BenchRow {
    pub name: String,
    /// Bytes of one message on the wire (header included).
    pub wire_bytes: usize,
    pub median: Option<Duration>,
    pub p99: Option<Duration>,
    pub msgs_per_sec: Option<f64>,
}

#[derive(Debug, Clone)]
pub struct BenchReport {
    pub rows: Vec<BenchRow>,
    /// Raw TCP round-trip median, the floor the ratios are relative to.
    pub floor: Duration,
}

/// `{int, double, string}` with the given text: body = 16 + text bytes.
pub(crate) fn sample_with(i: i64, text: &str) -> Value {
    Value::Struct(vec![Value::Int(i), Value::Double(i as f64), Value::String(text.into())])
}

fn percentile(sorted: &[Duration], p: f64) -> Option<Duration> {
    if sorted.is_empty() {
        return None;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted.get(i.min(sorted.len() - 1)).copied()
}

/// Runs all IPC rows.
pub fn run(cfg: &BenchConfig) -> Result<BenchReport, IpcError> {
    let wire = HEADER_LEN + 33;
    let raw = raw_tcp_round_trips(cfg.round_trips + cfg.warmup, wire)?;
    let raw = raw.get(cfg.warmup.min(raw.len())..).unwrap_or_default().to_vec();
    let mut raw_sorted = raw;
    raw_sorted.sort_unstable();
    let floor = percentile(&raw_sorted, 0.5).unwrap_or_default();

    let private = match &cfg.central {
        Some(_) => None,
        None => Some(central::start(&CentralConfig::on_port(0))?),
    };
    let addr = match (&cfg.central, &private) {
        (Some(a), _) => a.clone(),
        (None, Some(h)) => h.addr().to_string(),
        (None, None) => unreachable!("a private central is started when none is given"),
    };
    let mut rtt = ipc_round_trips(&addr, cfg.round_trips + cfg.warmup, "hello-uav")?;
    let mut rtt = rtt.split_off(cfg.warmup.min(rtt.len()));
    rtt.sort_unstable();
    let mut rates = Vec::new();
    for _ in 0..cfg.throughput_runs.max(1) {
        rates.push(ipc_throughput(&addr, cfg.throughput_messages, "hello-uav", None)?);
    }
    rates.sort_by(f64::total_cmp);
    let rate = rates.get(rates.len() / 2).copied().unwrap_or_default();
    Ok(BenchReport {
        floor,
        rows: vec![
            BenchRow {
                name: "raw TCP ping-pong (floor)".into(),
                wire_bytes: wire,
                median: Some(floor),
                p99: percentile(&raw_sorted, 0.99),
                msgs_per_sec: None,
            },
            BenchRow {
                name: "IPC routed round trip".into(),
                wire_bytes: wire,
                median: percentile(&rtt, 0.5),
                p99: percentile(&rtt, 0.99),
                msgs_per_sec: None,
            },
            BenchRow {
                name: "IPC routed to subscriber".into(),
                wire_bytes: wire,
                median: None,
                p99: None,
                msgs_per_sec: Some(rate),
            },
        ],
    })
}

fn raw_tcp_round_trips(n: usize, size: usize) -> Result<Vec<Duration>, IpcError> {
    let listener = TcpListener::bind("127.0.0.1:0")?;
    let ping = TcpStream::connect(listener.local_addr()?)?;
    let (pong, _) = listener.accept()?;
    ping.set_nodelay(true)?;
    pong.set_nodelay(true)?;
    echo_round_trips(ping, pong, size, n)
}

/// `n` timed round trips of `size` bytes: written on `ping`, echoed back on `pong` by a
/// thread, read again on `ping`. How the floor rows (raw TCP, the relay) are measured.
pub(crate) fn echo_round_trips<P, Q>(
    mut ping: P,
    mut pong: Q,
    size: usize,
    n: usize,
) -> Result<Vec<Duration>, IpcError>
where
    P: Read + Write,
    Q: Read + Write + Send + 'static,
{
    let echo = std::thread::spawn(move || -> std::io::Result<()> {
        let mut buf = vec![0u8; size];
        for _ in 0..n {
            pong.read_exact(&mut buf)?;
            pong.write_all(&buf)?;
        }
        Ok(())
    });
    let mut buf = vec![7u8; size];
    let mut times = Vec::with_capacity(n);
    for _ in 0..n {
        let t = Instant::now();
        ping.write_all(&buf)?;
        ping.read_exact(&mut buf)?;
        times.push(t.elapsed());
    }
    echo.join().map_err(|_| IpcError::Unexpected("echo thread panicked".into()))??;
    Ok(times)
}

pub(crate) fn ipc_round_trips(addr: &str, n: usize, text: &str) -> Result<Vec<Duration>, IpcError> {
    let mut pinger = Module::connect("bench-ping", addr)?;
    pinger.define_msg("BENCH_PING", FORMAT)?;
    pinger.define_msg("BENCH_PONG", FORMAT)?;
    pinger.subscribe_queued("BENCH_PONG")?;
    let mut ponger = Module::connect("bench-pong", addr)?;
    ponger.define_msg("BENCH_PING", FORMAT)?;
    ponger.define_msg("BENCH_PONG", FORMAT)?;
    ponger.subscribe_queued("BENCH_PING")?;
    // Subscriptions are Informs on other connections: wait until central has both.
    wait_for_handlers(&mut pinger, &["BENCH_PING", "BENCH_PONG"])?;
    let echo = std::thread::spawn(move || -> Result<(), IpcError> {
        let mut done = 0;
        while done < n {
            ponger.listen(Duration::from_secs(5))?;
            while let Some(m) = ponger.take_message() {
                ponger.publish_raw("BENCH_PONG", &m.data)?;
                done += 1;
            }
        }
        ponger.disconnect()
    });
    let mut times = Vec::with_capacity(n);
    for i in 0..n {
        let t = Instant::now();
        pinger.publish("BENCH_PING", &sample_with(i as i64, text))?;
        loop {
            if pinger.take_message().is_some() {
                break;
            }
            if pinger.listen(Duration::from_secs(5))? == crate::client::Listen::Timeout {
                return Err(IpcError::Unexpected(format!("no pong for ping {i}")));
            }
        }
        times.push(t.elapsed());
    }
    echo.join().map_err(|_| IpcError::Unexpected("pong thread panicked".into()))??;
    pinger.disconnect()?;
    Ok(times)
}

/// One-way messages per second at a subscriber; `capacity` is its `IPC_setCapacity`
/// (`None`: central's default, one unacknowledged message at a time).
pub(crate) fn ipc_throughput(
    addr: &str,
    n: usize,
    text: &str,
    capacity: Option<usize>,
) -> Result<f64, IpcError> {
    let mut sub = Module::connect("bench-sink", addr)?;
    if let Some(c) = capacity {
        sub.set_capacity(c)?;
    }
    sub.define_msg("BENCH_BULK", FORMAT)?;
    sub.subscribe_queued("BENCH_BULK")?;
    let mut blast = Module::connect("bench-blast", addr)?;
    blast.define_msg("BENCH_BULK", FORMAT)?;
    wait_for_handlers(&mut blast, &["BENCH_BULK"])?;
    let start = Instant::now();
    let text = text.to_string();
    let sender = std::thread::spawn(move || -> Result<(), IpcError> {
        for i in 0..n {
            blast.publish("BENCH_BULK", &sample_with(i as i64, &text))?;
        }
        blast.disconnect()
    });
    let mut got = 0;
    while got < n {
        if sub.listen(Duration::from_secs(5))? == crate::client::Listen::Timeout {
            return Err(IpcError::Unexpected(format!("subscriber stalled after {got} of {n}")));
        }
        while sub.take_message().is_some() {
            got += 1;
        }
    }
    let secs = start.elapsed().as_secs_f64();
    sender.join().map_err(|_| IpcError::Unexpected("publisher thread panicked".into()))??;
    sub.disconnect()?;
    Ok(n as f64 / secs.max(1e-9))
}

/// Waits (up to 10 s) until central reports a handler for each message.
fn wait_for_handlers(m: &mut Module, names: &[&str]) -> Result<(), IpcError> {
    let t = Instant::now();
    for name in names {
        while m.num_handlers(name)? == 0 {
            if t.elapsed() > Duration::from_secs(10) {
                return Err(IpcError::Unexpected(format!("nobody subscribed to {name} within 10 s")));
            }
            m.listen(Duration::from_millis(5))?;
        }
    }
    Ok(())
}

pub(crate) fn percentile_of(sorted: &[Duration], p: f64) -> Option<Duration> {
    percentile(sorted, p)
}

pub(crate) fn us(d: Option<Duration>) -> String {
    d.map_or_else(|| "-".into(), |d| format!("{:.1}", d.as_secs_f64() * 1e6))
}

impl fmt::Display for BenchReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{:<28} {:>6} {:>11} {:>9} {:>10} {:>12}",
            "middleware", "bytes", "median µs", "p99 µs", "x floor", "msg/s"
        )?;
        let floor = self.floor.as_secs_f64();
        for r in &self.rows {
            // Cost relative to raw TCP: latency / floor RTT, or, for throughput, the time per
            // message / floor RTT (one-at-a-time delivery needs one exchange per message).
            let ratio = match (r.median, r.msgs_per_sec) {
                (Some(m), _) if floor > 0.0 => format!("{:.2}", m.as_secs_f64() / floor),
                (None, Some(rate)) if floor > 0.0 && rate > 0.0 => format!("{:.2}", 1.0 / rate / floor),
                _ => "-".into(),
            };
            let rate = r.msgs_per_sec.map_or_else(|| "-".into(), |v| format!("{v:.0}"));
            writeln!(
                f,
                "{:<28} {:>6} {:>11} {:>9} {:>10} {:>12}",
                r.name,
                r.wire_bytes,
                us(r.median),
                us(r.p99),
                ratio,
                rate
            )?;
        }
        Ok(())
    }
}
