//! A federate that stops reading while others flood it holds them back only until the
//! server gives up on it (`write_stall_timeout`), and is resigned: the server's memory
//! stays bounded, and the federates that do read keep their rate.
#![allow(clippy::unwrap_used)]

mod util;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use cb3a_rti::*;
use util::*;

/// Enough for the flood to outlast the stall timeout many times over in either build.
const UPDATES: usize = if cfg!(debug_assertions) { 20_000 } else { 50_000 };
const PAYLOAD: usize = 4096;
const QUEUE_BOUND: usize = 8 * 1024 * 1024;
const STALL: Duration = Duration::from_millis(150);

/// Resident memory of this process (the server runs in it), in bytes.
fn rss() -> usize {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let line = status.lines().find(|l| l.starts_with("VmRSS:")).unwrap();
    let kb: usize = line.split_whitespace().nth(1).unwrap().parse().unwrap();
    kb * 1024
}

/// Samples [`rss`] until stopped; returns the peak.
struct RssPeak {
    stop: Arc<AtomicBool>,
    peak: Arc<AtomicUsize>,
    thread: std::thread::JoinHandle<()>,
}

impl RssPeak {
    fn start() -> RssPeak {
        let stop = Arc::new(AtomicBool::new(false));
        let peak = Arc::new(AtomicUsize::new(rss()));
        let (s, p) = (stop.clone(), peak.clone());
        let thread = std::thread::spawn(move || {
            while !s.load(Ordering::Relaxed) {
                p.fetch_max(rss(), Ordering::Relaxed);
                std::thread::sleep(Duration::from_millis(10));
            }
        });
        RssPeak { stop, peak, thread }
    }

    fn finish(self) -> usize {
        self.stop.store(true, Ordering::Relaxed);
        self.thread.join().unwrap();
        self.peak.load(Ordering::Relaxed).max(rss())
    }
}

/// A subscriber on its own thread that takes every reflect; returns the time from the
/// first to the last of `UPDATES`.
fn reader(
    ep: Endpoint,
    name: &'static str,
    ready: std::sync::mpsc::Sender<()>,
) -> std::thread::JoinHandle<Duration> {
    std::thread::spawn(move || {
        let mut f = Fed::join(&ep, "f", name);
        let h = handles(&mut f.rti);
        f.rti.subscribe_object_class_attributes(h.vehicle, &[h.position]).unwrap();
        ready.send(()).unwrap();
        let mut n = 0;
        let mut first = None;
        let deadline = Instant::now() + Duration::from_secs(120);
        while n < UPDATES {
            assert!(Instant::now() < deadline, "{name}: only {n} of {UPDATES} reflects");
            f.rti
                .evoke_callbacks(Duration::from_millis(100), |cb| {
                    if matches!(cb, Callback::ReflectAttributeValues { .. }) {
                        first.get_or_insert_with(Instant::now);
                        n += 1;
                    }
                })
                .unwrap();
        }
        first.unwrap().elapsed()
    })
}

struct Run {
    /// How long the reading subscriber took for all updates.
    reader_time: Duration,
    /// Peak resident memory above the level before the flood.
    rss_growth: usize,
    /// Federates left in the federation once the readers are done (their threads resign;
    /// the stopped reader's ambassador is still open then).
    federates_after: u32,
}

/// One publisher floods two subscribers; the second reads too, or stops reading.
fn run(second_stops: bool) -> Run {
    let limits =
        ServerLimits { send_queue_bytes: QUEUE_BOUND, write_stall_timeout: STALL, ..ServerLimits::default() };
    let s = tcp_server_with(ServerConfig { limits, ..ServerConfig::default() });
    let ep = s.endpoint();
    create(&ep, "f", FederationOptions::default());
    let mut publisher = Fed::join(&ep, "f", "publisher");
    let h = handles(&mut publisher.rti);
    publisher.rti.publish_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    let (tx, ready) = std::sync::mpsc::channel();
    let fast = reader(ep.clone(), "fast", tx.clone());
    let mut stopped = None;
    let other = if second_stops {
        let mut f = Fed::join(&ep, "f", "stopped");
        f.rti.subscribe_object_class_attributes(h.vehicle, &[h.position]).unwrap();
        stopped = Some(f);
        None
    } else {
        Some(reader(ep.clone(), "second", tx.clone()))
    };
    let readers = if second_stops { 1 } else { 2 };
    for _ in 0..readers {
        ready.recv_timeout(Duration::from_secs(10)).unwrap();
    }
    let object = publisher.rti.register_object_instance(h.vehicle).unwrap();
    let before = rss();
    let peak = RssPeak::start();
    let payload = bytes(&[7u8; PAYLOAD]);
    for _ in 0..UPDATES {
        publisher
            .rti
            .update_attribute_values(object, vec![(h.position, payload.clone())], b"", None)
            .unwrap();
    }
    publisher.rti.flush().unwrap();
    let reader_time = fast.join().unwrap();
    if let Some(o) = other {
        o.join().unwrap();
    }
    let rss_growth = peak.finish().saturating_sub(before);
    // The stopped reader is resigned once its writes stall past the timeout, which on a loaded
    // machine may come after the fast reader is done: wait for it, within a bound.
    let members = |p: &mut Fed| {
        p.rti
            .list_federation_executions()
            .unwrap()
            .iter()
            .find(|f| f.name == "f")
            .map_or(0, |f| f.federate_count)
    };
    let deadline = Instant::now() + Duration::from_secs(10);
    let mut federates_after = members(&mut publisher);
    while second_stops && federates_after > 1 && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(50));
        federates_after = members(&mut publisher);
    }
    if let Some(mut f) = stopped {
        // Its connection was closed by the RTI: the next call says so.
        let e = f
            .rti
            .evoke_callbacks(Duration::from_secs(5), |_| {})
            .and_then(|_| f.rti.list_federation_executions().map(|_| 0));
        assert!(e.is_err(), "the stopped reader is still connected");
    }
    Run { reader_time, rss_growth, federates_after }
}

/// Ratio of the reading federate's rate with a stopped peer to its rate with a reading
/// peer, from the fastest run of each.
fn rate_ratio(baseline: &[Run], attacked: &[Run]) -> f64 {
    let best = |v: &[Run]| v.iter().map(|r| r.reader_time).min().unwrap().as_secs_f64();
    best(baseline) / best(attacked)
}

#[test]
fn a_reader_that_stops_is_resigned_memory_stays_bounded_and_the_others_keep_their_rate() {
    let mut baseline = Vec::new();
    let mut attacked = Vec::new();
    // Interleaved rounds, best of each: a loaded machine only ever slows a run down, so
    // more rounds (at most five) are taken only while the ratio is not yet clear.
    for round in 0..5 {
        baseline.push(run(false));
        attacked.push(run(true));
        if round >= 1 && rate_ratio(&baseline, &attacked) >= 0.8 {
            break;
        }
    }
    let flood = UPDATES * PAYLOAD;
    for a in &attacked {
        assert_eq!(a.federates_after, 1, "the stopped reader was not resigned");
        // Without the bound the server would hold most of the flood for the stopped reader.
        assert!(
            a.rss_growth < flood / 3,
            "server memory grew by {} MB for a {} MB flood (bound {} MB)",
            a.rss_growth >> 20,
            flood >> 20,
            QUEUE_BOUND >> 20
        );
    }
    let times = |v: &[Run]| v.iter().map(|r| r.reader_time).collect::<Vec<_>>();
    let ratio = rate_ratio(&baseline, &attacked);
    println!(
        "reader rate with a stopped peer / with a reading peer: {ratio:.2} (times {:?} vs {:?} for {UPDATES} \
         updates of {PAYLOAD} B); peak RSS growth {} MB with the stopped peer",
        times(&attacked),
        times(&baseline),
        attacked.iter().map(|r| r.rss_growth).max().unwrap() >> 20
    );
    assert!(ratio >= 0.8, "the reading federate slowed to {ratio:.2} of its rate");
}
