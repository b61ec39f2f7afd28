//! Resource limits of an RTI server, and the small accounting tools a driver needs to keep
//! them: connection slots, a shared budget for partial frames, accept back-off, and the
//! per-connection read deadlines. Nothing here knows the protocol, so any TCP driver of
//! the RTI (the native one, a Federate Protocol server) can enforce the same limits.

use std::io;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// Every bound an RTI server keeps, in one place. The defaults let a federation of a few
/// hundred federates run unhindered while one hostile or stuck peer cannot take the
/// server's memory, file descriptors or attention from the others.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ServerLimits {
    /// Largest accepted frame in bytes; a bigger one closes that connection. Memory for a
    /// frame is taken as its bytes arrive, never up front from the announced length.
    pub max_frame: usize,
    /// Bytes the server may hold for one connection that has not read them yet. Past half
    /// of it the connection *lags*: the server stops reading the other connections until
    /// it catches up, so publishers slow to the pace of the slowest subscriber that still
    /// reads (TCP back-pressure) instead of filling the server's memory. A consumer that
    /// reaches the bound is disconnected and its federate resigned (with its automatic
    /// resign directive).
    pub send_queue_bytes: usize,
    /// A lagging connection that takes no byte for this long is disconnected and resigned
    /// (and a closed one with bytes left is given up, freeing its socket):
    /// a federate that stopped reading holds the others back for at most this long.
    pub write_stall_timeout: Duration,
    /// Open connections served at once (including ones still in the handshake). Further
    /// connections get `Refused` and are closed. Keep it below the process's file
    /// descriptor limit.
    pub max_connections: usize,
    /// Federates joined to one federation execution at once; a join beyond it fails.
    pub max_federates_per_federation: u32,
    /// How long a new connection may take to complete `Hello`.
    pub handshake_timeout: Duration,
    /// A connection that has not joined a federation and sends nothing for this long is
    /// closed.
    pub idle_timeout: Duration,
    /// The same for a joined federate, if set. Off by default: a federate waiting for a
    /// time advance grant legitimately sends nothing for as long as the others compute, and
    /// the client sends no heartbeat. A lost peer is still noticed when TCP reports it.
    pub joined_idle_timeout: Option<Duration>,
    /// Once a frame has begun, the rest of it must arrive within this time (slow-loris).
    pub frame_timeout: Duration,
    /// Bytes held in incomplete frames across all connections. The connection whose bytes
    /// would exceed it is closed.
    pub partial_frame_bytes: usize,
    /// First pause after a failing `accept()` (out of file descriptors, say); doubled on
    /// each further failure up to `accept_backoff_max`, reset by a success.
    pub accept_backoff_min: Duration,
    /// Longest pause between `accept()` retries.
    pub accept_backoff_max: Duration,
}

impl Default for ServerLimits {
    fn default() -> Self {
        ServerLimits {
            max_frame: crate::wire::DEFAULT_MAX_FRAME,
            send_queue_bytes: 64 * 1024 * 1024,
            write_stall_timeout: Duration::from_secs(5),
            max_connections: 900,
            max_federates_per_federation: 256,
            handshake_timeout: Duration::from_secs(10),
            idle_timeout: Duration::from_secs(60),
            joined_idle_timeout: None,
            frame_timeout: Duration::from_secs(30),
            partial_frame_bytes: 256 * 1024 * 1024,
            accept_backoff_min: Duration::from_millis(5),
            accept_backoff_max: Duration::from_secs(1),
        }
    }
}

/// Counts open connections against [`ServerLimits::max_connections`].
#[derive(Debug, Clone)]
pub struct ConnectionSlots {
    open: Arc<AtomicUsize>,
    max: usize,
}

/// One taken connection slot, given back when dropped.
#[derive(Debug)]
pub struct Slot {
    open: Arc<AtomicUsize>,
}

impl ConnectionSlots {
    pub fn new(max: usize) -> Self {
        ConnectionSlots { open: Arc::new(AtomicUsize::new(0)), max }
    }

    /// A slot, or `None` when `max` connections are open.
    pub fn try_take(&self) -> Option<Slot> {
        self.open
            .fetch_update(Ordering::AcqRel, Ordering::Acquire, |n| (n < self.max).then_some(n + 1))
            .ok()
            .map(|_| Slot { open: self.open.clone() })
    }

    /// Connections open now.
    pub fn open(&self) -> usize {
        self.open.load(Ordering::Acquire)
    }
}

impl Drop for Slot {
    fn drop(&mut self) {
        self.open.fetch_sub(1, Ordering::AcqRel);
    }
}

/// The shared budget of [`ServerLimits::partial_frame_bytes`].
#[derive(Debug, Clone)]
pub struct FrameBudget {
    held: Arc<AtomicUsize>,
    cap: usize,
}

/// What one connection holds of the budget; returned when dropped.
#[derive(Debug)]
pub struct FrameCharge {
    held: Arc<AtomicUsize>,
    cap: usize,
    mine: usize,
}

/// The budget is spent: the connection asking for more must be closed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("partial frames of all connections would hold more than {cap} bytes")]
pub struct BudgetExceeded {
    pub cap: usize,
}

impl FrameBudget {
    pub fn new(cap: usize) -> Self {
        FrameBudget { held: Arc::new(AtomicUsize::new(0)), cap }
    }

    /// A connection's account, holding nothing yet.
    pub fn charge(&self) -> FrameCharge {
        FrameCharge { held: self.held.clone(), cap: self.cap, mine: 0 }
    }

    /// Bytes held in partial frames now, across connections.
    pub fn held(&self) -> usize {
        self.held.load(Ordering::Acquire)
    }
}

impl FrameCharge {
    /// Records that this connection now holds `bytes` of partial frame.
    pub fn set(&mut self, bytes: usize) -> Result<(), BudgetExceeded> {
        if bytes <= self.mine {
            self.held.fetch_sub(self.mine - bytes, Ordering::AcqRel);
            self.mine = bytes;
            return Ok(());
        }
        let more = bytes - self.mine;
        let cap = self.cap;
        self.held
            .fetch_update(Ordering::AcqRel, Ordering::Acquire, |h| {
                h.checked_add(more).filter(|&total| total <= cap)
            })
            .map_err(|_| BudgetExceeded { cap })?;
        self.mine = bytes;
        Ok(())
    }
}

impl Drop for FrameCharge {
    fn drop(&mut self) {
        self.held.fetch_sub(self.mine, Ordering::AcqRel);
    }
}

/// What a failed `accept()` means for the server.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AcceptFailure {
    /// Out of file descriptors or kernel memory: retry later; connections already open
    /// keep being served.
    Exhausted,
    /// One connection failed during accept (reset, aborted): retry at once.
    Transient,
    /// The listening socket itself is broken: the server cannot serve any more.
    Fatal,
}

impl AcceptFailure {
    pub fn of(e: &io::Error) -> Self {
        // Linux errno values; on other systems every error is retried.
        const EBADF: i32 = 9;
        const ENOMEM: i32 = 12;
        const EFAULT: i32 = 14;
        const ENFILE: i32 = 23;
        const EMFILE: i32 = 24;
        const EINVAL: i32 = 22;
        const ENOTSOCK: i32 = 88;
        const EOPNOTSUPP: i32 = 95;
        const ENOBUFS: i32 = 105;
        match e.raw_os_error() {
            Some(ENFILE | EMFILE | ENOBUFS | ENOMEM) => AcceptFailure::Exhausted,
            Some(EBADF | EFAULT | EINVAL | ENOTSOCK | EOPNOTSUPP) if cfg!(target_os = "linux") => {
                AcceptFailure::Fatal
            }
            _ => AcceptFailure::Transient,
        }
    }
}

/// Exponential back-off between failing `accept()` calls.
#[derive(Debug, Clone)]
pub struct AcceptBackoff {
    min: Duration,
    max: Duration,
    next: Duration,
}

impl AcceptBackoff {
    pub fn new(limits: &ServerLimits) -> Self {
        let min = limits.accept_backoff_min.max(Duration::from_millis(1));
        AcceptBackoff { min, max: limits.accept_backoff_max.max(min), next: min }
    }

    /// The pause before the next retry.
    pub fn failed(&mut self) -> Duration {
        let d = self.next;
        self.next = (self.next * 2).min(self.max);
        d
    }

    pub fn succeeded(&mut self) {
        self.next = self.min;
    }
}

/// When a connection's reading side gives up waiting. Reads only record the time
/// (cheap); the driver asks for the deadline when its timer fires or a frame begins.
#[derive(Debug, Clone)]
pub struct ReadDeadlines {
    idle: Duration,
    joined_idle: Option<Duration>,
    frame: Duration,
    last_byte: Instant,
    frame_started: Option<Instant>,
}

/// Why [`ReadDeadlines::expired`] closes a connection.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum ReadTimeout {
    #[error("no complete frame within {0:?} of its first byte")]
    Frame(Duration),
    #[error("idle for {0:?}")]
    Idle(Duration),
}

impl ReadDeadlines {
    pub fn new(limits: &ServerLimits, now: Instant) -> Self {
        ReadDeadlines {
            idle: limits.idle_timeout,
            joined_idle: limits.joined_idle_timeout,
            frame: limits.frame_timeout,
            last_byte: now,
            frame_started: None,
        }
    }

    /// Bytes arrived at `now`.
    pub fn received(&mut self, now: Instant) {
        self.last_byte = now;
    }

    /// After decoding: whether a partial frame is pending. True when one just began.
    pub fn partial(&mut self, pending: bool, now: Instant) -> bool {
        match (pending, self.frame_started) {
            (true, None) => {
                self.frame_started = Some(now);
                true
            }
            (false, _) => {
                self.frame_started = None;
                false
            }
            (true, Some(_)) => false,
        }
    }

    /// The earliest moment something may expire, whether or not the connection has joined
    /// (it may join or resign at any time); at that moment [`ReadDeadlines::expired`]
    /// decides. A joined federate exempt from the idle timeout is looked at again one idle
    /// period after `now`.
    pub fn next_check(&self, now: Instant) -> Instant {
        let idle = self.joined_idle.map_or(self.idle, |j| j.min(self.idle));
        let mut at = self.last_byte + idle;
        if at <= now {
            at = now + idle;
        }
        match self.frame_started {
            Some(t) => at.min(t + self.frame),
            None => at,
        }
    }

    /// Whether the connection must be closed at `now`.
    pub fn expired(&self, joined: bool, now: Instant) -> Result<(), ReadTimeout> {
        if let Some(t) = self.frame_started
            && now >= t + self.frame
        {
            return Err(ReadTimeout::Frame(self.frame));
        }
        let idle = if joined { self.joined_idle } else { Some(self.idle) };
        match idle {
            Some(d) if now >= self.last_byte + d => Err(ReadTimeout::Idle(d)),
            _ => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slots_refuse_past_the_maximum_and_come_back() {
        let s = ConnectionSlots::new(2);
        let a = s.try_take().unwrap();
        let _b = s.try_take().unwrap();
        assert!(s.try_take().is_none());
        drop(a);
        assert!(s.try_take().is_some());
    }

    #[test]
    fn budget_is_shared_and_returned() {
        let b = FrameBudget::new(100);
        let mut x = b.charge();
        let mut y = b.charge();
        x.set(60).unwrap();
        assert_eq!(y.set(50), Err(BudgetExceeded { cap: 100 }));
        y.set(40).unwrap();
        x.set(10).unwrap();
        y.set(90).unwrap();
        drop(y);
        assert_eq!(b.held(), 10);
    }

    #[test]
    fn backoff_doubles_to_its_maximum_and_resets() {
        let l = ServerLimits {
            accept_backoff_min: Duration::from_millis(10),
            accept_backoff_max: Duration::from_millis(35),
            ..ServerLimits::default()
        };
        let mut b = AcceptBackoff::new(&l);
        let got: Vec<_> = (0..4).map(|_| b.failed().as_millis()).collect();
        assert_eq!(got, [10, 20, 35, 35]);
        b.succeeded();
        assert_eq!(b.failed().as_millis(), 10);
    }

    #[test]
    fn fd_exhaustion_is_retried_and_a_broken_listener_is_fatal() {
        assert_eq!(AcceptFailure::of(&io::Error::from_raw_os_error(24)), AcceptFailure::Exhausted);
        assert_eq!(AcceptFailure::of(&io::Error::from_raw_os_error(103)), AcceptFailure::Transient);
        if cfg!(target_os = "linux") {
            assert_eq!(AcceptFailure::of(&io::Error::from_raw_os_error(9)), AcceptFailure::Fatal);
        }
    }

    #[test]
    fn deadlines_for_partial_frames_and_idle_connections() {
        let l = ServerLimits {
            idle_timeout: Duration::from_secs(10),
            frame_timeout: Duration::from_secs(3),
            ..ServerLimits::default()
        };
        let t0 = Instant::now();
        let s = |n| t0 + Duration::from_secs(n);
        let mut d = ReadDeadlines::new(&l, t0);
        assert!(d.partial(true, s(1)));
        d.received(s(2));
        assert!(!d.partial(true, s(2)));
        assert_eq!(d.next_check(s(2)), s(4));
        assert_eq!(d.expired(false, s(4)), Err(ReadTimeout::Frame(Duration::from_secs(3))));
        d.partial(false, s(2));
        assert_eq!(d.expired(false, s(4)), Ok(()));
        assert_eq!(d.expired(false, s(12)), Err(ReadTimeout::Idle(Duration::from_secs(10))));
        // Joined, without a joined idle timeout: only a time to look again.
        assert_eq!(d.expired(true, s(1000)), Ok(()));
        assert_eq!(d.next_check(s(3)), s(12));
        assert_eq!(d.next_check(s(1000)), s(1010));
    }
}
