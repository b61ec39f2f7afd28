//! `cb3a bench ipc --real-central PATH`: our central and the real CMU IPC `central`
//! measured in the same run, with the same client, on loopback: routed round trip,
//! one-way messages per second at the subscriber, and central's CPU per routed message
//! (time on CPU of central's thread or process, from `/proc`, over the throughput
//! phase). Bodies are 100 bytes (`{int, double, string}` with an 84-byte string).
//!
//! Both centrals run for the whole comparison and are measured in alternating rounds
//! (ours first in even rounds, the real one first in odd ones), so a change in the
//! machine's load during the run falls on both rather than on whichever went second.
//! Routed, a relay ([`crate::bench_relay`]: read a frame, write it on, no protocol) is
//! measured in the same rounds: the floor of the transport under any central. Both
//! centrals listen on TCP and on `/tmp/x_ipc/<port>`, and the client takes the Unix socket
//! when given this machine's name, so the table is measured over each transport.

use std::fmt;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use crate::bench::{ipc_round_trips, ipc_throughput, percentile_of, us};
use crate::bench_relay::Relay;
use crate::central::{self, CentralConfig};
use crate::error::IpcError;

/// Text of the 100-byte body: 4 (int) + 8 (double) + 4 (length) + 84.
const TEXT_100: &str = "cb3a-bench-100-byte-body-cb3a-bench-100-byte-body-cb3a-bench-100-byte-body-cb3a-benc";

/// How much to measure.
#[derive(Debug, Clone)]
pub struct CompareConfig {
    pub round_trips: usize,
    pub warmup: usize,
    /// Messages of one throughput burst (each round sends one): the publisher outruns the
    /// subscriber, so a burst this long builds a queue in central, as a fast sensor does.
    pub throughput_messages: usize,
    /// Alternating rounds; the round trips are split over them.
    pub rounds: usize,
    /// Both centrals in direct mode (ours `--direct`, the real one `-c`): publishers
    /// write straight to subscribers, so the figures are the clients' and the loopback's.
    pub direct: bool,
    /// Measure over the Unix sockets too (clients given this machine's name).
    pub unix: bool,
}

impl Default for CompareConfig {
    fn default() -> Self {
        CompareConfig {
            round_trips: 5_000,
            warmup: 500,
            throughput_messages: 50_000,
            rounds: 3,
            direct: false,
            unix: true,
        }
    }
}

/// One central's figures.
#[derive(Debug, Clone)]
pub struct CentralFigures {
    pub name: &'static str,
    pub rtt_median: Option<Duration>,
    pub rtt_p99: Option<Duration>,
    pub msgs_per_sec: f64,
    /// Central CPU time per routed message; `None` if `/proc` could not tell.
    pub cpu_per_msg: Option<Duration>,
    /// The same with the subscriber at `IPC_setCapacity(WIDE_CAPACITY)`: what central
    /// does when the subscriber's acknowledgement no longer paces every message.
    pub wide_msgs_per_sec: f64,
    pub wide_cpu_per_msg: Option<Duration>,
    /// Central CPU per routed message during the round trips (two per round trip, each
    /// arriving alone): the pattern the relay's CPU figure is measured in.
    pub rtt_cpu_per_msg: Option<Duration>,
}

/// Subscriber capacity of the second throughput figure.
pub const WIDE_CAPACITY: usize = 64;

/// The relay's figures: the least a central can cost on the transport.
#[derive(Debug, Clone)]
pub struct RelayFigures {
    pub rtt_median: Option<Duration>,
    pub rtt_p99: Option<Duration>,
    /// One-way frames per second (nothing paces them: compare with capacity 64).
    pub msgs_per_sec: f64,
    /// Relay CPU per frame that arrived alone (the ping-pong): one wake, read and write,
    /// the floor of a capacity-1 delivery's cost to central.
    pub cpu_per_msg: Option<Duration>,
    /// Relay CPU per frame over the one-way bursts (reads then carry several frames).
    pub burst_cpu_per_msg: Option<Duration>,
}

/// One transport's table.
#[derive(Debug, Clone)]
pub struct TransportFigures {
    /// "TCP" or "Unix".
    pub transport: &'static str,
    pub ours: CentralFigures,
    pub real: CentralFigures,
    /// Routed mode only.
    pub relay: Option<RelayFigures>,
}

#[derive(Debug, Clone)]
pub struct CompareReport {
    /// TCP first, then Unix when measured.
    pub transports: Vec<TransportFigures>,
    /// Measured in direct mode ([`CompareConfig::direct`]).
    pub direct: bool,
}

/// Time on CPU, in nanoseconds, of the thread or process whose `/proc/.../stat` is given:
/// the first field of the `schedstat` beside it, or else user + system clock ticks of
/// `stat` (fields 14 and 15, 10 ms resolution).
fn cpu_ns(stat: &Path) -> Option<u64> {
    if let Some(ns) = std::fs::read_to_string(stat.with_file_name("schedstat"))
        .ok()
        .and_then(|t| t.split_whitespace().next()?.parse::<u64>().ok())
    {
        return Some(ns);
    }
    let text = std::fs::read_to_string(stat).ok()?;
    // The command name may contain spaces; fields count from after its ')'.
    let rest = text.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = f.get(11)?.parse::<u64>().ok()? + f.get(12)?.parse::<u64>().ok()?;
    // Linux's user-visible clock tick (`USER_HZ`) is 100 on every mainstream architecture.
    Some(ticks * 10_000_000)
}

/// What one central accumulates over the rounds.
struct Tally {
    name: &'static str,
    addr: String,
    stat: Option<std::path::PathBuf>,
    rtt: Vec<Duration>,
    rates: Vec<f64>,
    cpu_ns: Option<u64>,
    wide_rates: Vec<f64>,
    wide_cpu_ns: Option<u64>,
    messages: usize,
    rtt_cpu_ns: Option<u64>,
    rtt_messages: usize,
    /// Direct mode: no capacity-64 figure (central no longer paces deliveries).
    direct: bool,
}

/// Adds the CPU time between two readings to a running sum (`None` once unknown).
fn add_cpu(sum: Option<u64>, before: Option<u64>, after: Option<u64>) -> Option<u64> {
    match (sum, before, after) {
        (Some(sum), Some(b), Some(a)) if a >= b => Some(sum + (a - b)),
        _ => None,
    }
}

fn per_msg(ns: Option<u64>, messages: usize) -> Option<Duration> {
    ns.filter(|_| messages > 0).map(|ns| Duration::from_nanos(ns / messages as u64))
}

fn median(rates: &mut [f64]) -> f64 {
    rates.sort_by(f64::total_cmp);
    rates.get(rates.len() / 2).copied().unwrap_or_default()
}

impl Tally {
    fn new(name: &'static str, addr: String, stat: Option<std::path::PathBuf>, direct: bool) -> Self {
        Tally {
            name,
            addr,
            stat,
            rtt: Vec::new(),
            rates: Vec::new(),
            cpu_ns: Some(0),
            wide_rates: Vec::new(),
            wide_cpu_ns: Some(0),
            messages: 0,
            rtt_cpu_ns: Some(0),
            rtt_messages: 0,
            direct,
        }
    }

    fn round(&mut self, round_trips: usize, warmup: usize, messages: usize) -> Result<(), IpcError> {
        let before = self.stat.as_deref().and_then(cpu_ns);
        let rtt = ipc_round_trips(&self.addr, round_trips + warmup, TEXT_100)?;
        let after = self.stat.as_deref().and_then(cpu_ns);
        self.rtt_cpu_ns = add_cpu(self.rtt_cpu_ns, before, after);
        self.rtt_messages += 2 * rtt.len();
        self.rtt.extend(rtt.get(warmup.min(rtt.len())..).unwrap_or_default());
        let before = self.stat.as_deref().and_then(cpu_ns);
        self.rates.push(ipc_throughput(&self.addr, messages, TEXT_100, None)?);
        let after = self.stat.as_deref().and_then(cpu_ns);
        self.cpu_ns = add_cpu(self.cpu_ns, before, after);
        self.messages += messages;
        if self.direct {
            return Ok(());
        }
        let before = self.stat.as_deref().and_then(cpu_ns);
        self.wide_rates.push(ipc_throughput(&self.addr, messages, TEXT_100, Some(WIDE_CAPACITY))?);
        let after = self.stat.as_deref().and_then(cpu_ns);
        self.wide_cpu_ns = add_cpu(self.wide_cpu_ns, before, after);
        Ok(())
    }

    fn figures(mut self) -> CentralFigures {
        self.rtt.sort_unstable();
        CentralFigures {
            name: self.name,
            rtt_median: percentile_of(&self.rtt, 0.5),
            rtt_p99: percentile_of(&self.rtt, 0.99),
            msgs_per_sec: median(&mut self.rates),
            cpu_per_msg: per_msg(self.cpu_ns, self.messages),
            wide_msgs_per_sec: median(&mut self.wide_rates),
            wide_cpu_per_msg: per_msg(self.wide_cpu_ns, self.messages),
            rtt_cpu_per_msg: per_msg(self.rtt_cpu_ns, self.rtt_messages),
        }
    }
}

/// What the relay accumulates over the rounds, on one transport.
struct RelayTally {
    unix: bool,
    rtt: Vec<Duration>,
    rates: Vec<f64>,
    cpu_ns: Option<u64>,
    frames: usize,
    burst_cpu_ns: Option<u64>,
    messages: usize,
}

impl RelayTally {
    fn new(unix: bool) -> Self {
        RelayTally {
            unix,
            rtt: Vec::new(),
            rates: Vec::new(),
            cpu_ns: Some(0),
            frames: 0,
            burst_cpu_ns: Some(0),
            messages: 0,
        }
    }

    fn round(
        &mut self,
        relay: &Relay,
        round_trips: usize,
        warmup: usize,
        messages: usize,
    ) -> Result<(), IpcError> {
        let stat = relay.thread_stat();
        let before = stat.and_then(cpu_ns);
        let rtt = relay.round_trips(self.unix, round_trips + warmup)?;
        let after = stat.and_then(cpu_ns);
        self.cpu_ns = add_cpu(self.cpu_ns, before, after);
        self.frames += 2 * rtt.len();
        self.rtt.extend(rtt.get(warmup.min(rtt.len())..).unwrap_or_default());
        let before = stat.and_then(cpu_ns);
        self.rates.push(relay.throughput(self.unix, messages)?);
        let after = stat.and_then(cpu_ns);
        self.burst_cpu_ns = add_cpu(self.burst_cpu_ns, before, after);
        self.messages += messages;
        Ok(())
    }

    fn figures(mut self) -> RelayFigures {
        self.rtt.sort_unstable();
        RelayFigures {
            rtt_median: percentile_of(&self.rtt, 0.5),
            rtt_p99: percentile_of(&self.rtt, 0.99),
            msgs_per_sec: median(&mut self.rates),
            cpu_per_msg: per_msg(self.cpu_ns, self.frames),
            burst_cpu_per_msg: per_msg(self.burst_cpu_ns, self.messages),
        }
    }
}

/// The real central as a child process, stopped on drop.
struct RealCentral(Child);

impl Drop for RealCentral {
    fn drop(&mut self) {
        terminate(&mut self.0);
    }
}

/// Stops a real `central` process: SIGTERM first, on which it removes its Unix socket file
/// `/tmp/x_ipc/<port>` (a SIGKILL leaves one behind per run), SIGKILL if it has not exited
/// within two seconds.
pub fn terminate(child: &mut Child) {
    let asked = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    let deadline = Instant::now() + Duration::from_secs(2);
    while asked && Instant::now() < deadline {
        if let Ok(Some(_)) = child.try_wait() {
            return;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let _ = child.kill();
    let _ = child.wait();
}

fn listening(port: u16) -> bool {
    let Ok(table) = std::fs::read_to_string("/proc/net/tcp") else { return false };
    let want = format!(":{port:04X}");
    table.lines().skip(1).any(|l| {
        let f: Vec<&str> = l.split_whitespace().collect();
        f.len() > 3 && f[1].ends_with(&want) && f[3] == "0A"
    })
}

/// Measures our central (in this process) and the real `central` binary at `real`.
pub fn compare(real: &Path, cfg: &CompareConfig) -> Result<CompareReport, IpcError> {
    let ours = central::start(&CentralConfig { direct: cfg.direct, ..CentralConfig::on_port(0) })?;

    let port = std::net::TcpListener::bind("127.0.0.1:0")?.local_addr()?.port();
    let child = Command::new(real)
        .arg(format!("-p{port}"))
        .args(["-u", "-s", "-lx"])
        .args(cfg.direct.then_some("-c"))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .map_err(|e| IpcError::Unexpected(format!("cannot start {}: {e}", real.display())))?;
    let real_central = RealCentral(child);
    let t = Instant::now();
    // Watch for the socket rather than probing it: the real central drops the next
    // module after a connection that closes at once.
    while !listening(port) {
        if t.elapsed() > Duration::from_secs(10) {
            return Err(IpcError::Unexpected(format!("{} did not listen on port {port}", real.display())));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let stat = std::path::PathBuf::from(format!("/proc/{}/stat", real_central.0.id()));
    let real_stat = Some(stat);

    // The same centrals by this machine's name: the client then takes their Unix sockets.
    let host = crate::sockets::this_host().filter(|_| cfg.unix);
    let mut transports: Vec<(&'static str, Tally, Tally, Option<RelayTally>)> = vec![(
        "TCP",
        Tally::new("ours", ours.addr().to_string(), ours.thread_stat(), cfg.direct),
        Tally::new("real", format!("127.0.0.1:{port}"), real_stat.clone(), cfg.direct),
        (!cfg.direct).then(|| RelayTally::new(false)),
    )];
    if let Some(host) = host {
        transports.push((
            "Unix",
            Tally::new("ours", format!("{host}:{}", ours.addr().port()), ours.thread_stat(), cfg.direct),
            Tally::new("real", format!("{host}:{port}"), real_stat, cfg.direct),
            (!cfg.direct).then(|| RelayTally::new(true)),
        ));
    }
    let relay = if cfg.direct { None } else { Some(Relay::start()?) };

    let rounds = cfg.rounds.max(1);
    let (trips, messages) = (cfg.round_trips.div_ceil(rounds), cfg.throughput_messages);
    // Each round warms its fresh connections up again.
    let warmup = cfg.warmup / rounds;
    for r in 0..rounds {
        for (_, ours_t, real_t, relay_t) in &mut transports {
            // Ours, real, relay in even rounds; the reverse in odd ones.
            let mut order = [0, 1, 2];
            if r % 2 == 1 {
                order.reverse();
            }
            for which in order {
                match (which, &relay, relay_t.as_mut()) {
                    (0, _, _) => ours_t.round(trips, warmup, messages)?,
                    (1, _, _) => real_t.round(trips, warmup, messages)?,
                    (_, Some(relay), Some(t)) => t.round(relay, trips, warmup, messages)?,
                    _ => {}
                }
            }
        }
    }
    drop(ours);
    let transports = transports
        .into_iter()
        .map(|(transport, ours, real, relay)| TransportFigures {
            transport,
            ours: ours.figures(),
            real: real.figures(),
            relay: relay.map(RelayTally::figures),
        })
        .collect();
    Ok(CompareReport { transports, direct: cfg.direct })
}

fn ratio(a: Option<f64>, b: Option<f64>) -> String {
    match (a, b) {
        (Some(a), Some(b)) if b > 0.0 => format!("{:.2}x", a / b),
        _ => "-".into(),
    }
}

impl fmt::Display for CompareReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, t) in self.transports.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            t.write(f, self.direct)?;
        }
        Ok(())
    }
}

impl TransportFigures {
    fn write(&self, f: &mut fmt::Formatter<'_>, direct: bool) -> fmt::Result {
        let mode = if direct { "direct mode (ours --direct, real -c)" } else { "routed" };
        writeln!(
            f,
            "CMU IPC centrals, {mode}, over {} (loopback), same run in alternating rounds, same client, 100-byte bodies",
            self.transport
        )?;
        writeln!(
            f,
            "{:<8} {:>11} {:>9} {:>12} {:>14}",
            "central", "RTT med µs", "p99 µs", "msg/s", "CPU µs/msg"
        )?;
        for c in [&self.real, &self.ours] {
            writeln!(
                f,
                "{:<8} {:>11} {:>9} {:>12.0} {:>14}",
                c.name,
                us(c.rtt_median),
                us(c.rtt_p99),
                c.msgs_per_sec,
                us(c.cpu_per_msg)
            )?;
        }
        if let Some(r) = &self.relay {
            writeln!(
                f,
                "{:<8} {:>11} {:>9} {:>12.0} {:>14}",
                "relay",
                us(r.rtt_median),
                us(r.rtt_p99),
                r.msgs_per_sec,
                us(r.cpu_per_msg)
            )?;
        }
        let secs = |d: Option<Duration>| d.map(|d| d.as_secs_f64());
        if direct {
            // Central only answers lookups here: the figures are the clients' own.
            return writeln!(
                f,
                "ours/real, direct: RTT {}, throughput {} (central's CPU is idle during the bursts)",
                ratio(secs(self.ours.rtt_median), secs(self.real.rtt_median)),
                ratio(Some(self.ours.msgs_per_sec), Some(self.real.msgs_per_sec)),
            );
        }
        writeln!(
            f,
            "ours/real: RTT {} (target <= 0.70x), throughput {} (target >= 2x), CPU/msg {} (target <= 0.50x)",
            ratio(secs(self.ours.rtt_median), secs(self.real.rtt_median)),
            ratio(Some(self.ours.msgs_per_sec), Some(self.real.msgs_per_sec)),
            ratio(secs(self.ours.cpu_per_msg), secs(self.real.cpu_per_msg)),
        )?;
        if let Some(r) = &self.relay {
            writeln!(
                f,
                "relay row: read a frame, write it on, clients writing and reading raw frames; its msg/s \
                 is one-way and unpaced, its CPU per frame arriving alone. Over the relay: RTT ours {} real {}",
                ratio(secs(self.ours.rtt_median), secs(r.rtt_median)),
                ratio(secs(self.real.rtt_median), secs(r.rtt_median)),
            )?;
            writeln!(
                f,
                "CPU µs per message arriving alone (the round trips): real {}, ours {}, relay {}; \
                 over the relay: ours {} real {}",
                us(self.real.rtt_cpu_per_msg),
                us(self.ours.rtt_cpu_per_msg),
                us(r.cpu_per_msg),
                ratio(secs(self.ours.rtt_cpu_per_msg), secs(r.cpu_per_msg)),
                ratio(secs(self.real.rtt_cpu_per_msg), secs(r.cpu_per_msg)),
            )?;
        }
        writeln!(
            f,
            "subscriber at IPC_setCapacity({WIDE_CAPACITY}) (no acknowledgement per message): \
             msg/s real {:.0}, ours {:.0} ({}); CPU µs/msg real {}, ours {} ({})",
            self.real.wide_msgs_per_sec,
            self.ours.wide_msgs_per_sec,
            ratio(Some(self.ours.wide_msgs_per_sec), Some(self.real.wide_msgs_per_sec)),
            us(self.real.wide_cpu_per_msg),
            us(self.ours.wide_cpu_per_msg),
            ratio(secs(self.ours.wide_cpu_per_msg), secs(self.real.wide_cpu_per_msg)),
        )?;
        match &self.relay {
            Some(r) => writeln!(
                f,
                "relay one-way bursts (nothing paces them): {:.0} frames/s, CPU µs/frame {}",
                r.msgs_per_sec,
                us(r.burst_cpu_per_msg)
            ),
            None => Ok(()),
        }
    }
}
