//! `cb3a bench ipc --real-central PATH`: our central and the real CMU IPC `central`
//! measured in the same run, with the same client, on loopback: routed round trip,
//! one-way messages per second at the subscriber, and central's CPU per routed message
//! (user + system time of central's thread or process, from `/proc`, over the throughput
//! phase). Bodies are 100 bytes (`{int, double, string}` with an 84-byte string).

use std::fmt;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use crate::bench::{ipc_round_trips, ipc_throughput, percentile_of, us};
use crate::central::{self, CentralConfig};
use crate::error::IpcError;

/// Text of the 100-byte body: 4 (int) + 8 (double) + 4 (length) + 84.
const TEXT_100: &str = "cb3a-bench-100-byte-body-cb3a-bench-100-byte-body-cb3a-bench-100-byte-body-cb3a-benc";

/// How much to measure.
#[derive(Debug, Clone)]
pub struct CompareConfig {
    pub round_trips: usize,
    pub warmup: usize,
    pub throughput_messages: usize,
}

impl Default for CompareConfig {
    fn default() -> Self {
        CompareConfig { round_trips: 5_000, warmup: 500, throughput_messages: 50_000 }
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
}

#[derive(Debug, Clone)]
pub struct CompareReport {
    pub ours: CentralFigures,
    pub real: CentralFigures,
}

/// User + system CPU of a `/proc/.../stat` file, in clock ticks (fields 14 and 15).
fn cpu_ticks(stat: &Path) -> Option<u64> {
    let text = std::fs::read_to_string(stat).ok()?;
    // The command name may contain spaces; fields count from after its ')'.
    let rest = text.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    Some(f.get(11)?.parse::<u64>().ok()? + f.get(12)?.parse::<u64>().ok()?)
}

/// Linux's user-visible clock tick (`USER_HZ`), 100 on every mainstream architecture.
const TICKS_PER_SEC: f64 = 100.0;

fn measure(
    name: &'static str,
    addr: &str,
    stat: Option<&Path>,
    cfg: &CompareConfig,
) -> Result<CentralFigures, IpcError> {
    let mut rtt = ipc_round_trips(addr, cfg.round_trips + cfg.warmup, TEXT_100)?;
    let mut rtt = rtt.split_off(cfg.warmup.min(rtt.len()));
    rtt.sort_unstable();
    let before = stat.and_then(cpu_ticks);
    let rate = ipc_throughput(addr, cfg.throughput_messages, TEXT_100)?;
    let after = stat.and_then(cpu_ticks);
    let cpu_per_msg = match (before, after) {
        (Some(b), Some(a)) if a >= b => {
            Some(Duration::from_secs_f64((a - b) as f64 / TICKS_PER_SEC / cfg.throughput_messages as f64))
        }
        _ => None,
    };
    Ok(CentralFigures {
        name,
        rtt_median: percentile_of(&rtt, 0.5),
        rtt_p99: percentile_of(&rtt, 0.99),
        msgs_per_sec: rate,
        cpu_per_msg,
    })
}

/// The real central as a child process, killed on drop.
struct RealCentral(Child);

impl Drop for RealCentral {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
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
    let ours = central::start(&CentralConfig::on_port(0))?;
    let stat = ours.thread_stat();
    let ours_fig = measure("ours", &ours.addr().to_string(), stat.as_deref(), cfg)?;
    drop(ours);

    let port = std::net::TcpListener::bind("127.0.0.1:0")?.local_addr()?.port();
    let child = Command::new(real)
        .arg(format!("-p{port}"))
        .args(["-u", "-s", "-lx"])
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
    let real_fig = measure("real", &format!("127.0.0.1:{port}"), Some(&stat), cfg)?;
    Ok(CompareReport { ours: ours_fig, real: real_fig })
}

fn ratio(a: Option<f64>, b: Option<f64>) -> String {
    match (a, b) {
        (Some(a), Some(b)) if b > 0.0 => format!("{:.2}x", a / b),
        _ => "-".into(),
    }
}

impl fmt::Display for CompareReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "CMU IPC centrals, same run, 100-byte bodies, loopback")?;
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
        let secs = |d: Option<Duration>| d.map(|d| d.as_secs_f64());
        writeln!(
            f,
            "ours/real: RTT {} (target <= 0.70x), throughput {} (target >= 2x), CPU/msg {} (target <= 0.50x)",
            ratio(secs(self.ours.rtt_median), secs(self.real.rtt_median)),
            ratio(Some(self.ours.msgs_per_sec), Some(self.real.msgs_per_sec)),
            ratio(secs(self.ours.cpu_per_msg), secs(self.real.cpu_per_msg)),
        )
    }
}
