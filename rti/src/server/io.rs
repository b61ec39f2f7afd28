//! Socket I/O of one connection: reads through a per-thread scratch buffer (an idle
//! connection holds no read buffer of its own), and a bounded outlet for what the peer
//! has not taken yet, which also tells every connection when to stop reading
//! (back-pressure).

use std::cell::RefCell;
use std::io::ErrorKind;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

use tokio::net::tcp::{OwnedReadHalf, OwnedWriteHalf};
use tokio::sync::{Notify, mpsc, watch};

use crate::wire::FrameReader;

/// Bytes taken from the socket per read.
const SCRATCH: usize = 256 * 1024;

thread_local! {
    static SCRATCH_BUF: RefCell<Vec<u8>> = RefCell::new(vec![0u8; SCRATCH]);
}

/// Waits for bytes and moves what is there into `reader`. Zero at end of stream.
pub(super) async fn read_some(rd: &OwnedReadHalf, reader: &mut FrameReader) -> std::io::Result<usize> {
    loop {
        rd.readable().await?;
        let r = SCRATCH_BUF.with(|s| {
            let mut s = s.borrow_mut();
            let n = rd.try_read(&mut s)?;
            reader.push(s.get(..n).unwrap_or(&[]));
            Ok::<_, std::io::Error>(n)
        });
        match r {
            Err(e) if e.kind() == ErrorKind::WouldBlock => continue,
            other => return other,
        }
    }
}

/// How many connections lag behind (have more than half their send bound waiting). While
/// any does, the others' requests are not read, so producers slow to the pace of the
/// slowest consumer that still makes progress instead of filling the server's memory.
#[derive(Clone)]
pub(super) struct Pressure {
    lagging: Arc<watch::Sender<usize>>,
    /// Bytes waiting in every connection's outlet together.
    queued: Arc<AtomicUsize>,
}

impl Pressure {
    pub(super) fn new() -> Pressure {
        Pressure { lagging: Arc::new(watch::channel(0).0), queued: Arc::new(AtomicUsize::new(0)) }
    }

    /// Bytes queued for connections that have not taken them yet, all together.
    pub(super) fn queued(&self) -> usize {
        self.queued.load(Ordering::Acquire)
    }

    /// For a reading task: changes whenever the count does.
    pub(super) fn watch(&self) -> watch::Receiver<usize> {
        self.lagging.subscribe()
    }
}

/// One connection's place in [`Pressure`]: flips its flag exactly once per crossing, so
/// the count stays balanced whoever (outlet, writer, drop) sees the crossing.
#[derive(Clone)]
pub(super) struct Lag {
    flag: Arc<AtomicBool>,
    pressure: Pressure,
}

/// Takes `n` from a byte count without wrapping below zero.
fn release(count: &AtomicUsize, n: usize) -> usize {
    let before = count.fetch_update(Ordering::AcqRel, Ordering::Acquire, |c| Some(c.saturating_sub(n)));
    before.unwrap_or(0).saturating_sub(n)
}

impl Lag {
    fn set(&self, lagging: bool) {
        if self.flag.swap(lagging, Ordering::AcqRel) != lagging {
            self.pressure.lagging.send_modify(|n| {
                *n = if lagging { *n + 1 } else { n.saturating_sub(1) };
            });
        }
    }

    /// Whether this connection is one of those lagging behind.
    pub(super) fn is_lagging(&self) -> bool {
        self.flag.load(Ordering::Acquire)
    }
}

/// Where the server sends a connection's bytes: straight into the socket when nothing is
/// queued (saving a task hop on every round trip), else behind the queued bytes, up to a
/// bound.
pub(super) struct Outlet {
    socket: Arc<OwnedWriteHalf>,
    queue: mpsc::UnboundedSender<Vec<u8>>,
    /// Bytes handed to the writer task and not yet written.
    queued: Arc<AtomicUsize>,
    bound: usize,
    lag: Lag,
    cancel: Arc<Notify>,
}

impl Outlet {
    /// An outlet, its place in `pressure`, and the writer task that drains it (to be spawned).
    pub(super) fn new(
        socket: OwnedWriteHalf,
        bound: usize,
        stall: Duration,
        pressure: &Pressure,
    ) -> (Outlet, Lag, impl std::future::Future<Output = ()> + use<>) {
        let (tx, rx) = mpsc::unbounded_channel();
        let socket = Arc::new(socket);
        let queued = Arc::new(AtomicUsize::new(0));
        let cancel = Arc::new(Notify::new());
        let lag = Lag { flag: Arc::new(AtomicBool::new(false)), pressure: pressure.clone() };
        let writer =
            Writer { wr: socket.clone(), queued: queued.clone(), lag: lag.clone(), high: bound / 2, stall };
        let task = writer.run(rx, cancel.clone());
        (Outlet { socket, queue: tx, queued, bound, lag: lag.clone(), cancel }, lag, task)
    }

    /// Sends `buf`, or says why the connection cannot take it: it fell too far behind,
    /// or its writer gave up on it.
    pub(super) fn send(&self, buf: Vec<u8>) -> Result<(), String> {
        let mut rest = buf;
        let queued = self.queued.load(Ordering::Acquire);
        if queued == 0 {
            match self.socket.try_write(&rest) {
                Ok(n) if n == rest.len() => return Ok(()),
                Ok(n) => {
                    rest.drain(..n);
                }
                Err(e) if e.kind() == ErrorKind::WouldBlock => {}
                // The reader side sees the failure and closes the connection.
                Err(_) => return Ok(()),
            }
        }
        let total = queued + rest.len();
        if total > self.bound {
            return Err(format!(
                "the federate is not reading: more than {} bytes wait for it (send_queue_bytes)",
                self.bound
            ));
        }
        let n = rest.len();
        self.queued.fetch_add(n, Ordering::AcqRel);
        self.lag.pressure.queued.fetch_add(n, Ordering::AcqRel);
        if self.queue.send(rest).is_err() {
            release(&self.queued, n);
            release(&self.lag.pressure.queued, n);
            return Err("its socket took nothing for too long".to_string());
        }
        if total > self.bound / 2 {
            self.lag.set(true);
        }
        Ok(())
    }

    /// Stops the writer now, dropping what waits.
    pub(super) fn abort(&self) {
        self.cancel.notify_one();
    }
}

impl Drop for Outlet {
    fn drop(&mut self) {
        self.lag.set(false);
    }
}

/// Writes what could not be written directly (the socket was full), in order.
struct Writer {
    wr: Arc<OwnedWriteHalf>,
    queued: Arc<AtomicUsize>,
    lag: Lag,
    /// Above this many queued bytes the connection lags.
    high: usize,
    /// A lagging or closed connection that takes no byte for this long is given up.
    stall: Duration,
}

impl Writer {
    async fn run(self, mut rx: mpsc::UnboundedReceiver<Vec<u8>>, cancel: Arc<Notify>) {
        self.drain(&mut rx, &cancel).await;
        // What was not written is dropped: closed first, so nothing more can be queued
        // behind the count taken here.
        rx.close();
        while rx.try_recv().is_ok() {}
        let left = self.queued.swap(0, Ordering::AcqRel);
        release(&self.lag.pressure.queued, left);
        self.lag.set(false);
        // Dropping the last handle on the write half shuts it down.
    }

    async fn drain(&self, rx: &mut mpsc::UnboundedReceiver<Vec<u8>>, cancel: &Notify) {
        loop {
            let buf = tokio::select! {
                b = rx.recv() => match b { Some(b) => b, None => return },
                () = cancel.notified() => return,
            };
            let mut off = 0;
            while off < buf.len() {
                tokio::select! {
                    r = tokio::time::timeout(self.stall, self.wr.writable()) => match r {
                        Ok(Ok(())) => {}
                        Ok(Err(_)) => return,
                        // Not lagging and still open: memory is bounded by `high`, so
                        // keep waiting. A closed connection's leftovers get `stall` at
                        // most, so a peer that half-closes and stops reading cannot hold
                        // a socket after its slot is given back.
                        Err(_) if !self.lag.is_lagging() && !rx.is_closed() => continue,
                        Err(_) => {
                            tracing::warn!(stall = ?self.stall, "lagging RTI connection took no bytes; giving up on it");
                            return;
                        }
                    },
                    () = cancel.notified() => return,
                }
                match self.wr.try_write(buf.get(off..).unwrap_or(&[])) {
                    Ok(n) => off += n,
                    Err(e) if e.kind() == ErrorKind::WouldBlock => {}
                    Err(_) => return,
                }
            }
            let left = release(&self.queued, buf.len());
            release(&self.lag.pressure.queued, buf.len());
            if left <= self.high {
                self.lag.set(false);
            }
        }
    }
}
