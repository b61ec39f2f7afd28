//! Load benchmark: many federates over loopback TCP, each updating its share of the
//! federation's objects at a fixed rate and reflecting everyone else's
//! (`cb3a bench rti-load`).
//!
//! Every federate runs on its own thread against one TCP server in this process. A
//! federate owns `objects / federates` objects (the remainder to the first ones) and
//! updates each of them once per tick at `rate_hz`; it subscribes to the class, so each
//! update should reach every other federate. In the time-managed variant every federate
//! is regulating (lookahead one tick) and constrained, stamps its updates one tick ahead
//! on a timestamp-order attribute and asks for the next tick after each one; the updates
//! are delivered in timestamp order before the grant. Reported per run: reflections
//! received against expected (loss), achieved update and reflection rates, latency from
//! the send to its reflection (p50/p99/max), the process's peak RSS during the run
//! (server and federates share it) and its CPU time per reflection.

use std::fmt;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock};
use std::thread;
use std::time::{Duration, Instant};

use prost::bytes::Bytes;

use crate::ambassador::RtiAmbassador;
use crate::callback::Callback;
use crate::endpoint::Endpoint;
use crate::error::RtiError;
use crate::inproc::InProcessRti;
use crate::server::{ServerConfig, spawn_server_for};
use crate::types::{FomModule, LogicalTime, LogicalTimeInterval};

/// One run's settings.
#[derive(Debug, Clone)]
pub struct LoadConfig {
    pub federates: usize,
    /// Objects in the whole federation, split over the federates.
    pub objects: usize,
    pub rate_hz: f64,
    pub seconds: f64,
    pub time_managed: bool,
    /// Bytes per update (at least 16: tick and send time).
    pub payload: usize,
}

/// One run's figures.
#[derive(Debug, Clone)]
pub struct LoadRun {
    pub config: LoadConfig,
    pub updates_sent: u64,
    pub reflections_expected: u64,
    pub reflections_received: u64,
    /// From the first tick to the last federate's last tick.
    pub send_seconds: f64,
    pub p50_us: f64,
    pub p99_us: f64,
    pub max_us: f64,
    /// Peak resident set of this process during the run (server and federates), KiB.
    pub peak_rss_kib: Option<u64>,
    /// CPU time of this process over the run, seconds.
    pub cpu_seconds: Option<f64>,
}

impl LoadRun {
    pub fn lost(&self) -> u64 {
        self.reflections_expected.saturating_sub(self.reflections_received)
    }

    pub fn updates_per_second(&self) -> f64 {
        self.updates_sent as f64 / self.send_seconds.max(1e-9)
    }

    pub fn reflections_per_second(&self) -> f64 {
        self.reflections_received as f64 / self.send_seconds.max(1e-9)
    }

    /// CPU microseconds per reflection received.
    pub fn cpu_us_per_reflection(&self) -> Option<f64> {
        self.cpu_seconds.map(|c| c * 1e6 / (self.reflections_received.max(1) as f64))
    }
}

/// Runs of several federate counts (and both variants), printed as one table.
#[derive(Debug, Clone, Default)]
pub struct LoadReport {
    pub runs: Vec<LoadRun>,
}

impl fmt::Display for LoadReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "load over loopback TCP (RSS and CPU are the whole process: server and federates)\n  {:<6} {:>4} {:>6} {:>5} {:>10} {:>11} {:>9} {:>10} {:>11} {:>8} {:>9} {:>9} {:>9} {:>10}",
            "mode",
            "feds",
            "objs",
            "Hz",
            "updates",
            "reflections",
            "lost",
            "upd/s",
            "refl/s",
            "p50 ms",
            "p99 ms",
            "max ms",
            "RSS MiB",
            "CPU us/refl"
        )?;
        let base = self
            .runs
            .iter()
            .find(|r| r.config.federates == self.runs.iter().map(|r| r.config.federates).min().unwrap_or(0));
        for r in &self.runs {
            let c = &r.config;
            let opt = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.1}"));
            writeln!(
                f,
                "  {:<6} {:>4} {:>6} {:>5} {:>10} {:>11} {:>9} {:>10.0} {:>11.0} {:>8.2} {:>9.2} {:>9.2} {:>9} {:>10}",
                if c.time_managed { "tso" } else { "ro" },
                c.federates,
                c.objects,
                c.rate_hz,
                r.updates_sent,
                r.reflections_received,
                r.lost(),
                r.updates_per_second(),
                r.reflections_per_second(),
                r.p50_us / 1e3,
                r.p99_us / 1e3,
                r.max_us / 1e3,
                opt(r.peak_rss_kib.map(|k| k as f64 / 1024.0)),
                opt(r.cpu_us_per_reflection()),
            )?;
        }
        if let Some(b) = base.and_then(|b| b.cpu_us_per_reflection().map(|c| (b.config.federates, c))) {
            write!(f, "  CPU per reflection relative to {} federates:", b.0)?;
            for r in &self.runs {
                if let Some(c) = r.cpu_us_per_reflection() {
                    let mode = if r.config.time_managed { "tso" } else { "ro" };
                    write!(f, " {mode}/{}={:.2}", r.config.federates, c / b.1.max(1e-9))?;
                }
            }
            writeln!(f)?;
        }
        Ok(())
    }
}

/// `Thing.ro` (receive order) and `Thing.tso` (timestamp order).
const LOAD_FOM: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<objectModel xmlns="http://standards.ieee.org/IEEE1516-2010">
  <modelIdentification><name>load-bench</name><type>FOM</type><version>1</version></modelIdentification>
  <objects><objectClass><name>HLAobjectRoot</name>
    <objectClass><name>Thing</name><sharing>PublishSubscribe</sharing>
      <attribute><name>ro</name><dataType>HLAopaqueData</dataType><updateType>Conditional</updateType><updateCondition>NA</updateCondition><ownership>NoTransfer</ownership><sharing>PublishSubscribe</sharing><transportation>HLAreliable</transportation><order>Receive</order></attribute>
      <attribute><name>tso</name><dataType>HLAopaqueData</dataType><updateType>Conditional</updateType><updateCondition>NA</updateCondition><ownership>NoTransfer</ownership><sharing>PublishSubscribe</sharing><transportation>HLAreliable</transportation><order>TimeStamp</order></attribute>
    </objectClass>
  </objectClass></objects>
</objectModel>
"#;

/// Latency histogram: 1 us buckets below 10 ms, 100 us buckets up to 10 s.
struct Histogram(Vec<u32>);

const FINE: u64 = 10_000;
const COARSE: u64 = 100;
const BUCKETS: usize = (FINE + (10_000_000 - FINE) / COARSE + 1) as usize;

impl Histogram {
    fn new() -> Self {
        Histogram(vec![0; BUCKETS])
    }

    fn add(&mut self, us: u64) {
        let i = if us < FINE { us } else { FINE + (us - FINE) / COARSE };
        let i = (i as usize).min(BUCKETS - 1);
        if let Some(b) = self.0.get_mut(i) {
            *b += 1;
        }
    }

    fn merge(&mut self, other: &Histogram) {
        for (a, b) in self.0.iter_mut().zip(&other.0) {
            *a += b;
        }
    }

    fn value(i: usize) -> f64 {
        let i = i as u64;
        if i < FINE { i as f64 } else { (FINE + (i - FINE) * COARSE) as f64 }
    }

    fn quantile(&self, q: f64) -> f64 {
        let total: u64 = self.0.iter().map(|&c| u64::from(c)).sum();
        if total == 0 {
            return 0.0;
        }
        let want = ((total as f64) * q).ceil().max(1.0) as u64;
        let mut seen = 0u64;
        for (i, &c) in self.0.iter().enumerate() {
            seen += u64::from(c);
            if seen >= want {
                return Histogram::value(i);
            }
        }
        Histogram::value(BUCKETS - 1)
    }

    fn max(&self) -> f64 {
        self.0.iter().rposition(|&c| c > 0).map_or(0.0, Histogram::value)
    }
}

/// What all federate threads of a run share.
struct Shared {
    epoch: Instant,
    ready: AtomicUsize,
    start: OnceLock<Instant>,
    done: AtomicUsize,
    sent: AtomicU64,
    last_tick_at: AtomicU64,
    failed: AtomicBool,
}

struct FedResult {
    sent: u64,
    received: u64,
    hist: Histogram,
}

fn read_proc(path: &str) -> Option<String> {
    std::fs::read_to_string(path).ok()
}

fn rss_kib() -> Option<u64> {
    let status = read_proc("/proc/self/status")?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// User plus system CPU time of this process, seconds (clock ticks at 100 Hz).
fn cpu_seconds() -> Option<f64> {
    let stat = read_proc("/proc/self/stat")?;
    let after = stat.rsplit_once(')')?.1;
    let fields: Vec<&str> = after.split_whitespace().collect();
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

fn federate(
    ep: Endpoint,
    cfg: LoadConfig,
    index: usize,
    mine: usize,
    shared: Arc<Shared>,
) -> Result<FedResult, RtiError> {
    let mut rti = RtiAmbassador::connect(&ep)?;
    rti.join_federation_execution(&format!("load{index}"), "load", "load")?;
    let class = rti.get_object_class_handle("Thing")?;
    let attr = rti.get_attribute_handle(class, if cfg.time_managed { "tso" } else { "ro" })?;
    rti.publish_object_class_attributes(class, &[attr])?;
    rti.subscribe_object_class_attributes(class, &[attr])?;
    let period = Duration::from_secs_f64(1.0 / cfg.rate_hz);
    let step = (period.as_micros() as i64).max(1);
    let objects = (0..mine).map(|_| rti.register_object_instance(class)).collect::<Result<Vec<_>, _>>()?;
    let others = cfg.objects - mine;
    let mut discovered = 0usize;
    let deadline = Instant::now() + Duration::from_secs(120);
    while discovered < others && Instant::now() < deadline {
        rti.evoke_callbacks(Duration::from_millis(20), |cb| {
            discovered += usize::from(matches!(cb, Callback::DiscoverObjectInstance { .. }))
        })?;
    }
    // Time management after discovery: nothing but its own enable callbacks can arrive
    // while a federate waits for them.
    if cfg.time_managed {
        rti.enable_time_regulation(LogicalTimeInterval(step))?;
        rti.wait_for(
            Duration::from_secs(60),
            |c| matches!(c, Callback::TimeRegulationEnabled { .. }),
            |_| {},
        )?;
        rti.enable_time_constrained()?;
        rti.wait_for(
            Duration::from_secs(60),
            |c| matches!(c, Callback::TimeConstrainedEnabled { .. }),
            |_| {},
        )?;
    }
    shared.ready.fetch_add(1, Ordering::SeqCst);
    while shared.ready.load(Ordering::SeqCst) < cfg.federates && !shared.failed.load(Ordering::SeqCst) {
        rti.evoke_callbacks(Duration::from_millis(5), |_| {})?;
    }
    let start = *shared.start.get_or_init(|| Instant::now() + Duration::from_millis(200));
    let ticks = (cfg.seconds * cfg.rate_hz).round() as u64;
    let mut hist = Histogram::new();
    let mut received = 0u64;
    let epoch = shared.epoch;
    let on_cb = |cb: Callback, hist: &mut Histogram, received: &mut u64, granted: &mut Option<i64>| match cb {
        Callback::ReflectAttributeValues { values, .. } => {
            *received += 1;
            if let Some(sent) = values.first().and_then(|(_, v)| v.get(8..16)).and_then(|b| b.try_into().ok())
            {
                let now = epoch.elapsed().as_nanos() as u64;
                hist.add(now.saturating_sub(u64::from_le_bytes(sent)) / 1_000);
            }
        }
        Callback::TimeAdvanceGrant { time } => *granted = Some(time.0),
        _ => {}
    };
    let mut payload = vec![0u8; cfg.payload.max(16)];
    let mut granted = None;
    let mut sent = 0u64;
    for k in 0..ticks {
        let due = start + period * (k as u32);
        loop {
            let now = Instant::now();
            if now >= due {
                break;
            }
            rti.evoke_callbacks(due - now, |cb| on_cb(cb, &mut hist, &mut received, &mut granted))?;
        }
        let time = cfg.time_managed.then(|| LogicalTime((k as i64 + 1) * step));
        for &o in &objects {
            payload[0..8].copy_from_slice(&k.to_le_bytes());
            let now = epoch.elapsed().as_nanos() as u64;
            payload[8..16].copy_from_slice(&now.to_le_bytes());
            rti.update_attribute_values(o, vec![(attr, Bytes::copy_from_slice(&payload))], b"", time)?;
            sent += 1;
        }
        rti.flush()?;
        if cfg.time_managed {
            let next = (k as i64 + 1) * step;
            rti.time_advance_request(LogicalTime(next))?;
            let wait_until = Instant::now() + Duration::from_secs(60);
            while granted != Some(next) && Instant::now() < wait_until {
                rti.evoke_callbacks(Duration::from_millis(50), |cb| {
                    on_cb(cb, &mut hist, &mut received, &mut granted)
                })?;
            }
        }
    }
    let finished = epoch.elapsed().as_nanos() as u64;
    shared.last_tick_at.fetch_max(finished, Ordering::SeqCst);
    shared.sent.fetch_add(sent, Ordering::SeqCst);
    shared.done.fetch_add(1, Ordering::SeqCst);
    // Keep reading until everyone has sent and everything expected arrived (or 30 s).
    let deadline = Instant::now() + Duration::from_secs(30);
    loop {
        let all_done = shared.done.load(Ordering::SeqCst) >= cfg.federates;
        let expected = shared.sent.load(Ordering::SeqCst).saturating_sub(sent);
        if (all_done && received >= expected) || Instant::now() > deadline {
            break;
        }
        rti.evoke_callbacks(Duration::from_millis(20), |cb| {
            on_cb(cb, &mut hist, &mut received, &mut granted)
        })?;
    }
    // Stay joined until every federate has counted, so no resign removes objects early.
    shared.ready.fetch_add(1, Ordering::SeqCst);
    while shared.ready.load(Ordering::SeqCst) < 2 * cfg.federates && Instant::now() < deadline {
        rti.evoke_callbacks(Duration::from_millis(20), |_| {})?;
    }
    Ok(FedResult { sent, received, hist })
}

/// One run: a fresh server and federation, `cfg.federates` federate threads.
pub fn run_load(cfg: &LoadConfig) -> Result<LoadRun, RtiError> {
    let rti = InProcessRti::new();
    let server = spawn_server_for("127.0.0.1:0", ServerConfig::default(), rti.clone())?;
    let ep = server.endpoint();
    let mut admin = RtiAmbassador::connect(&Endpoint::in_process(&rti))?;
    admin.create_federation_execution("load", &[FomModule::new("load-bench.xml", LOAD_FOM)])?;
    let shared = Arc::new(Shared {
        epoch: Instant::now(),
        ready: AtomicUsize::new(0),
        start: OnceLock::new(),
        done: AtomicUsize::new(0),
        sent: AtomicU64::new(0),
        last_tick_at: AtomicU64::new(0),
        failed: AtomicBool::new(false),
    });
    let n = cfg.federates.max(1);
    let cpu0 = cpu_seconds();
    let sampling = Arc::new(AtomicBool::new(true));
    let sampler = {
        let sampling = sampling.clone();
        thread::spawn(move || {
            let mut peak = rss_kib();
            while sampling.load(Ordering::SeqCst) {
                thread::sleep(Duration::from_millis(100));
                peak = peak.max(rss_kib());
            }
            peak
        })
    };
    let mut handles = Vec::with_capacity(n);
    for i in 0..n {
        let mine = cfg.objects / n + usize::from(i < cfg.objects % n);
        let (ep, cfg, shared) = (ep.clone(), cfg.clone(), shared.clone());
        let h = thread::Builder::new()
            .name(format!("load{i}"))
            .spawn(move || {
                let r = federate(ep, cfg, i, mine, shared.clone());
                if r.is_err() {
                    shared.failed.store(true, Ordering::SeqCst);
                }
                r
            })
            .map_err(|e| RtiError::RTIinternalError(format!("cannot start a federate thread: {e}")))?;
        handles.push(h);
    }
    let mut hist = Histogram::new();
    let (mut sent, mut received, mut first_error) = (0u64, 0u64, None);
    for h in handles {
        match h.join() {
            Ok(Ok(r)) => {
                sent += r.sent;
                received += r.received;
                hist.merge(&r.hist);
            }
            Ok(Err(e)) => first_error = first_error.or(Some(e)),
            Err(_) => {
                first_error =
                    first_error.or(Some(RtiError::RTIinternalError("a federate thread panicked".into())))
            }
        }
    }
    sampling.store(false, Ordering::SeqCst);
    let peak_rss_kib = sampler.join().ok().flatten();
    if let Some(e) = first_error {
        return Err(e);
    }
    let cpu_seconds = cpu_seconds().zip(cpu0).map(|(b, a)| b - a);
    let start = shared.start.get().copied().unwrap_or(shared.epoch);
    let begin = start.saturating_duration_since(shared.epoch).as_nanos() as u64;
    let send_seconds = shared.last_tick_at.load(Ordering::SeqCst).saturating_sub(begin) as f64 / 1e9;
    let per_object_updates = sent;
    Ok(LoadRun {
        config: cfg.clone(),
        updates_sent: sent,
        reflections_expected: per_object_updates * (n as u64 - 1),
        reflections_received: received,
        send_seconds,
        p50_us: hist.quantile(0.50),
        p99_us: hist.quantile(0.99),
        max_us: hist.max(),
        peak_rss_kib,
        cpu_seconds,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tiny_run_of_each_variant_loses_nothing() {
        for time_managed in [false, true] {
            let cfg = LoadConfig {
                federates: 3,
                objects: 7,
                rate_hz: 50.0,
                seconds: 0.2,
                time_managed,
                payload: 32,
            };
            let r = run_load(&cfg).unwrap();
            assert_eq!(r.updates_sent, 7 * 10, "{r:?}");
            assert_eq!(r.reflections_expected, 7 * 10 * 2);
            assert_eq!(r.lost(), 0, "{r:?}");
            assert!(r.p99_us > 0.0);
            let report = LoadReport { runs: vec![r] }.to_string();
            assert!(report.contains(if time_managed { "tso" } else { "ro" }), "{report}");
        }
    }

    #[test]
    fn histogram_quantiles() {
        let mut h = Histogram::new();
        for us in 1..=100 {
            h.add(us);
        }
        h.add(50_000);
        assert_eq!(h.quantile(0.5), 51.0);
        assert_eq!(h.max(), 50_000.0);
    }
}
