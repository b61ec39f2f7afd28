//! The TCP driver for [`CentralCore`]: one thread running a single-threaded tokio
//! runtime, one task per connection reading and one writing. All protocol decisions stay
//! in the core; this file only moves bytes and closes sockets the core gives up on.

use std::collections::HashMap;
use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4};
use std::sync::{Arc, Mutex, PoisonError};
use std::thread::JoinHandle;

use tokio::net::{TcpListener, TcpStream};
use tokio::sync::{Notify, oneshot};
use tracing::{debug, info, warn};

use super::core::{CentralCore, ConnId, Output};

/// IPC's reserved port (`SERVER_PORT` in `tcaInternal.h`).
pub const DEFAULT_PORT: u16 = 1381;

/// Where and how central listens.
#[derive(Debug, Clone)]
pub struct CentralConfig {
    /// Default `127.0.0.1:1381`; port 0 picks a free port (see [`CentralHandle::addr`]).
    pub addr: SocketAddr,
    /// Largest class-data or message-data section accepted from a client.
    pub max_section: usize,
    /// Bytes that may wait for one module (in central's queue, or unwritten to its socket)
    /// before central disconnects it as a module that stopped reading.
    pub max_queued_bytes: usize,
}

impl Default for CentralConfig {
    fn default() -> Self {
        CentralConfig {
            addr: SocketAddr::V4(SocketAddrV4::new(Ipv4Addr::LOCALHOST, DEFAULT_PORT)),
            max_section: crate::wire::DEFAULT_MAX_SECTION,
            max_queued_bytes: super::DEFAULT_MAX_QUEUED_BYTES,
        }
    }
}

impl CentralConfig {
    /// Loopback on `port`.
    pub fn on_port(port: u16) -> Self {
        CentralConfig {
            addr: SocketAddr::V4(SocketAddrV4::new(Ipv4Addr::LOCALHOST, port)),
            ..Self::default()
        }
    }
}

/// A running central. Dropping it stops central and closes every connection.
#[derive(Debug)]
pub struct CentralHandle {
    addr: SocketAddr,
    /// `/proc/<pid>/task/<tid>/stat` of central's thread, for CPU accounting.
    thread_stat: Arc<std::sync::OnceLock<std::path::PathBuf>>,
    stop: Option<oneshot::Sender<()>>,
    thread: Option<JoinHandle<()>>,
}

impl CentralHandle {
    /// The address actually bound.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// `/proc/<pid>/task/<tid>/stat` of central's thread (Linux), to measure its CPU time.
    pub fn thread_stat(&self) -> Option<std::path::PathBuf> {
        let t = std::time::Instant::now();
        loop {
            if let Some(p) = self.thread_stat.get() {
                return Some(p.clone());
            }
            if t.elapsed() > std::time::Duration::from_secs(1) || self.thread.is_none() {
                return None;
            }
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
    }

    /// Stops central and waits for its thread.
    pub fn stop(mut self) {
        self.shutdown();
    }

    /// Blocks while central runs: for a foreground `cb3a ipc central`, which then lives
    /// until the process is interrupted.
    pub fn wait(mut self) {
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }

    fn shutdown(&mut self) {
        if let Some(s) = self.stop.take() {
            let _ = s.send(());
        }
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for CentralHandle {
    fn drop(&mut self) {
        self.shutdown();
    }
}

/// Binds `config.addr` and serves CMU IPC clients on a background thread.
/// `cb3a ipc central --port N` calls `start(&CentralConfig::on_port(N))` then `wait()`.
pub fn start(config: &CentralConfig) -> std::io::Result<CentralHandle> {
    let std_listener = std::net::TcpListener::bind(config.addr)?;
    std_listener.set_nonblocking(true)?;
    let addr = std_listener.local_addr()?;
    let runtime = tokio::runtime::Builder::new_current_thread().enable_io().build()?;
    let (stop_tx, stop_rx) = oneshot::channel();
    let thread_stat = Arc::new(std::sync::OnceLock::new());
    let stat_slot = thread_stat.clone();
    let (max_section, max_queued) = (config.max_section, config.max_queued_bytes);
    let thread =
        std::thread::Builder::new().name(format!("ipc-central-{}", addr.port())).spawn(move || {
            if let Ok(me) = std::fs::read_link("/proc/thread-self") {
                let _ = stat_slot.set(std::path::Path::new("/proc").join(me).join("stat"));
            }
            runtime.block_on(async move {
                let listener = match TcpListener::from_std(std_listener) {
                    Ok(l) => l,
                    Err(e) => {
                        warn!(error = %e, "central cannot register its listener");
                        return;
                    }
                };
                info!(%addr, "IPC central listening");
                let shared = Arc::new(Mutex::new(Shared {
                    core: CentralCore::new(max_section).with_max_queued_bytes(max_queued),
                    max_queued,
                    writers: HashMap::new(),
                }));
                accept_loop(listener, shared, stop_rx).await;
                info!(%addr, "IPC central stopped");
            });
        })?;
    Ok(CentralHandle { addr, thread_stat, stop: Some(stop_tx), thread: Some(thread) })
}

struct Shared {
    core: CentralCore,
    max_queued: usize,
    writers: HashMap<ConnId, Arc<ConnOut>>,
}

/// The sending side of one connection. Bytes are written straight from the task that
/// produced them when the socket takes them (the common case: no task hop, no copy);
/// whatever does not fit waits in `backlog` for the connection's flush task.
struct ConnOut {
    stream: Arc<TcpStream>,
    backlog: Mutex<Vec<u8>>,
    wake: Notify,
    closing: std::sync::atomic::AtomicBool,
    /// Wakes a flush task stuck on a socket its peer no longer reads.
    aborted: Notify,
    max_backlog: usize,
}

impl ConnOut {
    /// Writes or queues `bytes`; false when the connection's backlog went over its bound
    /// (the peer stopped reading) and it must be closed.
    fn send(&self, bytes: &[u8]) -> bool {
        let mut backlog = self.backlog.lock().unwrap_or_else(PoisonError::into_inner);
        if !backlog.is_empty() {
            backlog.extend_from_slice(bytes);
            return backlog.len() <= self.max_backlog;
        }
        let mut at = 0;
        while at < bytes.len() {
            match self.stream.try_write(bytes.get(at..).unwrap_or_default()) {
                Ok(n) => at += n,
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => break,
                Err(_) => {
                    // The reader sees the same failure and cleans up.
                    return true;
                }
            }
        }
        if at < bytes.len() {
            backlog.extend_from_slice(bytes.get(at..).unwrap_or_default());
            self.wake.notify_one();
        }
        backlog.len() <= self.max_backlog
    }

    fn close(&self) {
        self.closing.store(true, std::sync::atomic::Ordering::SeqCst);
        self.wake.notify_one();
    }

    /// Closes without flushing what the peer did not read.
    fn abort(&self) {
        self.backlog.lock().unwrap_or_else(PoisonError::into_inner).clear();
        self.aborted.notify_one();
        self.close();
    }

    /// Flushes the backlog whenever woken; returns once closing and flushed. The backlog
    /// stays non-empty until written, so `send` keeps appending behind it: order holds.
    async fn flush_task(self: Arc<Self>, reader_done: Arc<Notify>) {
        loop {
            self.wake.notified().await;
            loop {
                let written = {
                    let mut backlog = self.backlog.lock().unwrap_or_else(PoisonError::into_inner);
                    if backlog.is_empty() {
                        break;
                    }
                    match self.stream.try_write(&backlog) {
                        Ok(n) => {
                            backlog.drain(..n);
                            true
                        }
                        Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => false,
                        Err(_) => {
                            reader_done.notify_one();
                            return;
                        }
                    }
                };
                if !written {
                    tokio::select! {
                        r = self.stream.writable() => if r.is_err() {
                            reader_done.notify_one();
                            return;
                        },
                        _ = self.aborted.notified() => {
                            reader_done.notify_one();
                            return;
                        }
                    }
                }
            }
            if self.closing.load(std::sync::atomic::Ordering::SeqCst) {
                reader_done.notify_one();
                return;
            }
        }
    }
}

impl Shared {
    fn dispatch(&mut self, outs: &mut Vec<Output>) {
        // Closing a module that stopped reading produces more outputs (the broadcast
        // variable changes for the others): dispatch until none are left.
        while !outs.is_empty() {
            let batch = std::mem::take(outs);
            for o in batch {
                match o {
                    Output::Send { conn, bytes } => {
                        if let Some(w) = self.writers.get(&conn)
                            && !w.send(&bytes)
                        {
                            warn!(
                                conn,
                                limit = self.max_queued,
                                "stopped reading: its unsent bytes passed the bound; closing this connection"
                            );
                            if let Some(w) = self.writers.remove(&conn) {
                                w.abort();
                            }
                            self.core.closed(conn, outs);
                        }
                    }
                    Output::Close { conn, error } => {
                        debug!(conn, ?error, "closing connection");
                        if let Some(w) = self.writers.remove(&conn) {
                            match error {
                                // A module that stopped reading would never take the rest.
                                Some(crate::error::ProtocolError::StoppedReading { .. }) => w.abort(),
                                _ => w.close(),
                            }
                        }
                    }
                }
            }
        }
    }
}

fn lock(shared: &Mutex<Shared>) -> std::sync::MutexGuard<'_, Shared> {
    // A panic while holding the lock cannot leave the core half-updated in a way that
    // matters more than refusing all further service, so keep serving.
    shared.lock().unwrap_or_else(PoisonError::into_inner)
}

async fn accept_loop(listener: TcpListener, shared: Arc<Mutex<Shared>>, mut stop: oneshot::Receiver<()>) {
    loop {
        tokio::select! {
            _ = &mut stop => return,
            r = listener.accept() => match r {
                Ok((stream, peer)) => {
                    tokio::spawn(serve(stream, peer, shared.clone()));
                }
                Err(e) => warn!(error = %e, "accept failed"),
            },
        }
    }
}

async fn serve(stream: TcpStream, peer: SocketAddr, shared: Arc<Mutex<Shared>>) {
    let _ = stream.set_nodelay(true);
    let stream = Arc::new(stream);
    let out = Arc::new(ConnOut {
        stream: stream.clone(),
        backlog: Mutex::new(Vec::new()),
        wake: Notify::new(),
        closing: std::sync::atomic::AtomicBool::new(false),
        aborted: Notify::new(),
        max_backlog: lock(&shared).max_queued,
    });
    let conn = {
        let mut s = lock(&shared);
        let (conn, boot) = s.core.open();
        out.send(&boot);
        s.writers.insert(conn, out.clone());
        conn
    };
    debug!(conn, %peer, "accepted");
    let done = Arc::new(Notify::new());
    tokio::spawn(out.clone().flush_task(done.clone()));
    let mut buf = vec![0u8; 64 * 1024];
    let mut outs = Vec::new();
    loop {
        tokio::select! {
            _ = done.notified() => break,
            r = stream.readable() => {
                if r.is_err() {
                    break;
                }
                match stream.try_read(&mut buf) {
                    Ok(0) => break,
                    Ok(n) => {
                        let mut s = lock(&shared);
                        s.core.receive(conn, buf.get(..n).unwrap_or_default(), &mut outs);
                        s.dispatch(&mut outs);
                    }
                    Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {}
                    Err(_) => break,
                }
            }
        }
    }
    let mut s = lock(&shared);
    s.core.closed(conn, &mut outs);
    s.dispatch(&mut outs);
    if let Some(w) = s.writers.remove(&conn) {
        w.close();
    }
    debug!(conn, %peer, "connection finished");
}
