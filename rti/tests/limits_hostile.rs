//! The hostile mix: random bytes, 2 GB length prefixes, 2,000 idle connections,
//! slow-loris, wrong-order calls and a stopped reader, all at once against a federation
//! of two honest federates in lock step. The honest ones lose nothing and see nothing out
//! of order; the server's memory is reported and bounded; their rate is reported against
//! a phase of the same run without attackers.
//!
//! The server is a child process (`cb3a-rti-testserver`) under `prlimit`, so its memory
//! is its own and the idle connections fit its descriptor table.
#![allow(clippy::unwrap_used)]

mod util;

use std::io::{ErrorKind, Read, Write};
use std::net::TcpStream;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use cb3a_rti::wire::{PROTOCOL_VERSION, encode_frame, pb};
use cb3a_rti::*;
use cb3a_test_support::Rng;
use util::child::{ChildServer, child_server};
use util::*;

/// Each phase (quiet, then attacked). CI runs the release build, which takes the full 60 s.
const PHASE: Duration =
    if cfg!(debug_assertions) { Duration::from_secs(15) } else { Duration::from_secs(60) };
const PINGS_PER_STEP: u32 = 20;
const IDLE_CONNECTIONS: usize = 2_000;
const SLOW_LORIS: usize = 50;
/// Marks the publisher's last ping.
const END: u32 = u32::MAX;
/// How long an honest federate waits for one grant (a stopped reader may hold the
/// publishers back for the server's `write_stall_timeout`, 5 s by default).
const GRANT_WAIT: Duration = Duration::from_secs(60);

/// What the honest pair did in one phase.
struct Honest {
    steps: u64,
    pings: u64,
    elapsed: Duration,
}

fn wait_for(f: &mut Fed, pred: impl Fn(&Callback) -> bool, what: &str) {
    let got = &mut f.got;
    let hit = f.rti.wait_for(GRANT_WAIT, &pred, |cb| got.push(cb)).unwrap();
    assert!(hit.is_some(), "honest federate: no {what} within {GRANT_WAIT:?}");
}

fn time_managed(f: &mut Fed) {
    f.rti.enable_time_regulation(la(10)).unwrap();
    wait_for(f, |c| matches!(c, Callback::TimeRegulationEnabled { .. }), "regulation");
    f.rti.enable_time_constrained().unwrap();
    wait_for(f, |c| matches!(c, Callback::TimeConstrainedEnabled { .. }), "constrained");
}

fn advance(f: &mut Fed, step: u64) {
    let to = i64::try_from(step * 10).unwrap();
    f.rti.time_advance_request(t(to)).unwrap();
    wait_for(f, |c| matches!(c, Callback::TimeAdvanceGrant { time } if time.0 == to), "grant");
}

/// A publisher sends `PINGS_PER_STEP` numbered pings per time step for `phase`, then an
/// end mark; the subscriber checks every step that it has all of them, in order.
fn honest_pair(ep: &Endpoint, federation: &str, phase: Duration) -> Honest {
    // The subscriber is regulating before the publisher asks, and advances only once the
    // publisher regulates too (else it would run ahead alone).
    let (ready_tx, ready) = std::sync::mpsc::channel();
    let (go, go_rx) = std::sync::mpsc::channel();
    let sub_ep = ep.clone();
    let sub_federation = federation.to_string();
    let subscriber = std::thread::spawn(move || {
        let mut b = Fed::join(&sub_ep, &sub_federation, "subscriber");
        let h = handles(&mut b.rti);
        b.rti.subscribe_interaction_class(h.ping).unwrap();
        time_managed(&mut b);
        ready_tx.send(()).unwrap();
        go_rx.recv_timeout(GRANT_WAIT).unwrap();
        let mut next = 0u32;
        for step in 1.. {
            advance(&mut b, step);
            for cb in b.take() {
                if let Callback::ReceiveInteraction { parameters, .. } = cb {
                    let seq = u32::from_be_bytes(parameters[0].1.as_ref().try_into().unwrap());
                    if seq == END {
                        b.rti.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
                        return next;
                    }
                    assert_eq!(
                        seq, next,
                        "honest subscriber: ping {seq} where {next} was due (loss or reorder)"
                    );
                    next += 1;
                }
            }
        }
        unreachable!()
    });
    let mut a = Fed::join(ep, federation, "publisher");
    let h = handles(&mut a.rti);
    a.rti.publish_interaction_class(h.ping).unwrap();
    ready.recv_timeout(GRANT_WAIT).unwrap();
    time_managed(&mut a);
    go.send(()).unwrap();
    let start = Instant::now();
    let mut seq = 0u32;
    let mut step = 0u64;
    while start.elapsed() < phase {
        for _ in 0..PINGS_PER_STEP {
            a.rti.send_interaction(h.ping, vec![(h.seq, bytes(&seq.to_be_bytes()))], b"", None).unwrap();
            seq += 1;
        }
        step += 1;
        advance(&mut a, step);
    }
    let elapsed = start.elapsed();
    a.rti.send_interaction(h.ping, vec![(h.seq, bytes(&END.to_be_bytes()))], b"", None).unwrap();
    a.rti.time_advance_request(t(i64::try_from((step + 1) * 10).unwrap())).unwrap();
    let received = subscriber.join().unwrap();
    assert_eq!(received, seq, "honest subscriber got {received} of {seq} pings");
    a.rti.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
    Honest { steps: step, pings: u64::from(seq), elapsed }
}

/// The attackers, each on its own thread until `stop`; each counts what it did.
struct Attack {
    stop: Arc<AtomicBool>,
    threads: Vec<(&'static str, JoinHandle<u64>)>,
    idle_open: Arc<AtomicUsize>,
}

fn frame(body: pb::client_frame::Body, id: u64) -> Vec<u8> {
    let mut out = Vec::new();
    encode_frame(&pb::ClientFrame { id, body: Some(body) }, &mut out);
    out
}

fn hello() -> Vec<u8> {
    frame(
        pb::client_frame::Body::Hello(pb::Hello {
            protocol_version: PROTOCOL_VERSION,
            client_name: "attacker".into(),
            secret: String::new(),
        }),
        0,
    )
}

fn open(addr: &str) -> Option<TcpStream> {
    let s = TcpStream::connect_timeout(&addr.parse().ok()?, Duration::from_secs(2)).ok()?;
    s.set_read_timeout(Some(Duration::from_secs(2))).ok()?;
    s.set_write_timeout(Some(Duration::from_secs(2))).ok()?;
    Some(s)
}

/// Reads until the server closes (or `wait` passes); true if it closed.
fn closed_within(s: &mut TcpStream, wait: Duration) -> bool {
    let deadline = Instant::now() + wait;
    let mut sink = [0u8; 4096];
    while let Some(left) = deadline.checked_duration_since(Instant::now()).filter(|d| !d.is_zero()) {
        let _ = s.set_read_timeout(Some(left));
        match s.read(&mut sink) {
            Ok(0) => return true,
            Ok(_) => {}
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {}
            Err(_) => return true,
        }
    }
    false
}

/// A connection after a completed `Hello`.
fn welcomed(addr: &str) -> Option<TcpStream> {
    let mut s = open(addr)?;
    s.write_all(&hello()).ok()?;
    let mut buf = [0u8; 256];
    let n = s.read(&mut buf).ok()?;
    (n > 0).then_some(s)
}

impl Attack {
    fn start(addr: &str, ep: &Endpoint, federation: &str) -> Attack {
        let stop = Arc::new(AtomicBool::new(false));
        let idle_open = Arc::new(AtomicUsize::new(0));
        let mut threads = Vec::new();
        let mut spawn = |name: &'static str, f: Box<dyn FnOnce(&AtomicBool) -> u64 + Send>| {
            let stop = stop.clone();
            threads.push((name, std::thread::spawn(move || f(&stop))));
        };
        let a = addr.to_string();
        spawn("random-bytes connections", Box::new(move |stop| random_bytes(&a, stop)));
        let a = addr.to_string();
        spawn("2 GB length prefixes", Box::new(move |stop| huge_prefixes(&a, stop)));
        let a = addr.to_string();
        let open_count = idle_open.clone();
        spawn("idle connections (re)opened", Box::new(move |stop| idle_pool(&a, stop, &open_count)));
        let a = addr.to_string();
        spawn("slow-loris bytes", Box::new(move |stop| slow_loris(&a, stop)));
        let a = addr.to_string();
        spawn("wrong-order calls", Box::new(move |stop| wrong_order(&a, stop)));
        let (e, fed) = (ep.clone(), federation.to_string());
        spawn("stopped readers joined", Box::new(move |stop| stopped_readers(&e, &fed, stop)));
        Attack { stop, threads, idle_open }
    }

    fn finish(self) -> Vec<(&'static str, u64)> {
        self.stop.store(true, Ordering::Relaxed);
        self.threads.into_iter().map(|(name, t)| (name, t.join().unwrap())).collect()
    }
}

/// Connections that send seeded random bytes (half of them after a valid `Hello`).
fn random_bytes(addr: &str, stop: &AtomicBool) -> u64 {
    let mut rng = Rng::new(0x4057_11e5);
    let mut n = 0;
    while !stop.load(Ordering::Relaxed) {
        let Some(mut s) = open(addr) else { continue };
        if rng.one_in(2) {
            let _ = s.write_all(&hello());
        }
        let len = 1 + rng.below(4096);
        let _ = s.write_all(&rng.bytes(len));
        closed_within(&mut s, Duration::from_millis(20));
        n += 1;
    }
    n
}

/// Frames announcing 2 GB, followed by 64 KiB of the promised body.
fn huge_prefixes(addr: &str, stop: &AtomicBool) -> u64 {
    let mut n = 0;
    // Varint of 2^31.
    let mut prefix = vec![0x80, 0x80, 0x80, 0x80, 0x08];
    prefix.extend(std::iter::repeat_n(0x5a, 64 * 1024));
    while !stop.load(Ordering::Relaxed) {
        let Some(mut s) = open(addr) else { continue };
        let _ = s.write_all(&hello());
        let _ = s.write_all(&prefix);
        closed_within(&mut s, Duration::from_millis(500));
        n += 1;
        std::thread::sleep(Duration::from_millis(5));
    }
    n
}

/// Keeps `IDLE_CONNECTIONS` connections open after `Hello`, reopening those the server
/// closes (at its idle timeout).
fn idle_pool(addr: &str, stop: &AtomicBool, open_now: &AtomicUsize) -> u64 {
    let mut pool: Vec<Option<TcpStream>> = (0..IDLE_CONNECTIONS).map(|_| None).collect();
    let mut opened = 0;
    let mut sink = [0u8; 64];
    while !stop.load(Ordering::Relaxed) {
        for slot in pool.iter_mut() {
            let alive = slot.as_mut().is_some_and(|s| match s.read(&mut sink) {
                Ok(0) => false,
                Ok(_) => true,
                Err(e) => e.kind() == ErrorKind::WouldBlock,
            });
            if !alive {
                *slot = welcomed(addr).filter(|s| s.set_nonblocking(true).is_ok());
                opened += u64::from(slot.is_some());
            }
            if stop.load(Ordering::Relaxed) {
                break;
            }
        }
        open_now.store(pool.iter().filter(|s| s.is_some()).count(), Ordering::Relaxed);
        std::thread::sleep(Duration::from_millis(500));
    }
    opened
}

/// Connections that start a 100-byte frame and send one byte of it per second.
fn slow_loris(addr: &str, stop: &AtomicBool) -> u64 {
    let mut conns: Vec<Option<TcpStream>> = (0..SLOW_LORIS).map(|_| None).collect();
    let mut sent = 0;
    while !stop.load(Ordering::Relaxed) {
        for slot in conns.iter_mut() {
            let ok = slot.as_mut().is_some_and(|s| s.write_all(&[0x01]).is_ok());
            if ok {
                sent += 1;
            } else {
                *slot = welcomed(addr).and_then(|mut s| s.write_all(&[100]).ok().map(|()| s));
            }
        }
        std::thread::sleep(Duration::from_secs(1));
    }
    sent
}

/// Calls in the wrong order or state: before joining, a second `Hello`, updates of
/// objects that do not exist, time requests without a federation.
fn wrong_order(addr: &str, stop: &AtomicBool) -> u64 {
    use pb::client_frame::Body;
    let mut rng = Rng::new(0x0bad_0de5);
    let mut n = 0;
    let mut id = 1;
    while !stop.load(Ordering::Relaxed) {
        let Some(mut s) = welcomed(addr) else { continue };
        while !stop.load(Ordering::Relaxed) {
            let body = match rng.below(7) {
                0 => Body::PublishInteractionClass(7),
                1 => Body::SubscribeInteractionClass(99),
                2 => Body::EnableTimeRegulation(10),
                3 => Body::ResignFederationExecution(pb::ResignFederationExecution::default()),
                4 => Body::GetObjectInstanceName(12345),
                5 => Body::UpdateAttributeValues(pb::UpdateAttributeValues::default()),
                _ => Body::ListFederationExecutions(pb::Empty {}),
            };
            id += 1;
            if s.write_all(&frame(body, id)).is_err() || closed_within(&mut s, Duration::from_millis(2)) {
                break;
            }
            n += 1;
            std::thread::sleep(Duration::from_millis(1));
        }
    }
    n
}

/// Federates that join the honest federation, subscribe to its pings and never read.
/// A new one joins every 8 s; the server gives up on each once it lags.
fn stopped_readers(ep: &Endpoint, federation: &str, stop: &AtomicBool) -> u64 {
    let mut held: Vec<RtiAmbassador> = Vec::new();
    let mut n = 0;
    let mut last = Instant::now() - Duration::from_secs(60);
    while !stop.load(Ordering::Relaxed) {
        if last.elapsed() >= Duration::from_secs(8) {
            last = Instant::now();
            let joined = RtiAmbassador::connect(ep).and_then(|mut r| {
                r.join_federation_execution(&format!("stopped-{n}"), "attacker", federation)?;
                let ping = r.get_interaction_class_handle("Ping")?;
                r.subscribe_interaction_class(ping)?;
                Ok(r)
            });
            if let Ok(r) = joined {
                held.push(r);
                n += 1;
            }
            if held.len() > 3 {
                held.remove(0);
            }
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    n
}

/// Samples the server's resident memory until stopped; returns the peak.
struct RssPeak {
    stop: Arc<AtomicBool>,
    peak: Arc<AtomicU64>,
    thread: JoinHandle<()>,
}

impl RssPeak {
    fn start(server: &ChildServer) -> RssPeak {
        let pid = server.child.id();
        let stop = Arc::new(AtomicBool::new(false));
        let peak = Arc::new(AtomicU64::new(0));
        let (s, p) = (stop.clone(), peak.clone());
        let thread = std::thread::spawn(move || {
            while !s.load(Ordering::Relaxed) {
                if let Some(rss) = rss_of(pid) {
                    p.fetch_max(rss, Ordering::Relaxed);
                }
                std::thread::sleep(Duration::from_millis(50));
            }
        });
        RssPeak { stop, peak, thread }
    }

    fn finish(self) -> u64 {
        self.stop.store(true, Ordering::Relaxed);
        self.thread.join().unwrap();
        self.peak.load(Ordering::Relaxed)
    }
}

fn rss_of(pid: u32) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    Some(line.split_whitespace().nth(1)?.parse::<u64>().ok()? * 1024)
}

/// The server may hold, beyond its quiet level: one stopped reader's send bound (the
/// others are given up before another lags), the kernel-side and per-task state of every
/// connection, and slack for the allocator. Without the limits it held gigabytes.
fn rss_bound(quiet: u64) -> u64 {
    let limits = ServerLimits::default();
    let per_connection = 32 * 1024;
    let connections = (IDLE_CONNECTIONS + SLOW_LORIS + 100) as u64;
    quiet + limits.send_queue_bytes as u64 + connections * per_connection + (64 << 20)
}

#[test]
fn honest_federates_lose_nothing_under_the_hostile_mix_and_server_memory_stays_bounded() {
    // 2,000 idle connections plus the rest need more descriptors than the usual 1,024.
    let Some(mut server) = child_server(4096, 3000) else { return };
    let ep: Endpoint = format!("tcp://{}", server.addr).parse().unwrap();
    create(&ep, "quiet", FederationOptions::default());
    create(&ep, "hostile", FederationOptions::default());

    let peak = RssPeak::start(&server);
    let quiet = honest_pair(&ep, "quiet", PHASE);
    let quiet_rss = peak.finish();

    let attack = Attack::start(&server.addr, &ep, "hostile");
    // The attack is fully under way (the idle pool filled) before the honest pair starts.
    let deadline = Instant::now() + Duration::from_secs(120);
    while attack.idle_open.load(Ordering::Relaxed) < IDLE_CONNECTIONS * 9 / 10 {
        assert!(Instant::now() < deadline, "the idle pool never filled");
        std::thread::sleep(Duration::from_millis(100));
    }
    let peak = RssPeak::start(&server);
    let attacked = honest_pair(&ep, "hostile", PHASE);
    let idle_at_end = attack.idle_open.load(Ordering::Relaxed);
    let attacked_rss = peak.finish();
    let counts = attack.finish();
    assert!(server.child.try_wait().unwrap().is_none(), "the server exited under attack");

    let rate = |h: &Honest| h.pings as f64 / h.elapsed.as_secs_f64();
    let ratio = rate(&attacked) / rate(&quiet);
    println!(
        "hostile mix, {PHASE:?} per phase ({} build):",
        if cfg!(debug_assertions) { "debug" } else { "release" }
    );
    println!(
        "  quiet:    {} steps, {} pings, {:.0} pings/s, server peak RSS {} MB",
        quiet.steps,
        quiet.pings,
        rate(&quiet),
        quiet_rss >> 20
    );
    println!(
        "  attacked: {} steps, {} pings, {:.0} pings/s, server peak RSS {} MB, {idle_at_end} idle connections open",
        attacked.steps,
        attacked.pings,
        rate(&attacked),
        attacked_rss >> 20
    );
    for (name, n) in &counts {
        println!("  attacker: {n} {name}");
    }
    println!("  honest rate attacked / quiet: {ratio:.2}; no loss, no reorder");
    let bound = rss_bound(quiet_rss);
    assert!(
        attacked_rss < bound,
        "server RSS {} MB under attack, bound {} MB",
        attacked_rss >> 20,
        bound >> 20
    );
    for (name, n) in &counts {
        assert!(*n > 0, "attacker {name} did nothing");
    }
    assert!(attacked.steps > 0, "the honest pair made no progress under attack");
}
