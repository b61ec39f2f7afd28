//! The TCP driver for [`CentralCore`]: one thread, one `mio` poll loop over the listener
//! and every connection, like the real central's `select` loop. All protocol decisions
//! stay in the core; this file only moves bytes and closes sockets the core gives up on.
//!
//! Why a poll loop and not a task per connection: central's work per message is a few
//! microseconds, so its cost is the wake-ups and system calls around it. Here a routed
//! message costs one `epoll_wait` shared by every socket that became ready, one `read` per
//! ready socket (a short read means it is drained), and one `write` per destination per
//! turn of the loop, however many frames the turn produced for it.

use std::io::{ErrorKind, Read, Write};
use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;

use foldhash::{HashMap, HashMapExt};
use mio::net::{TcpListener, UnixListener};
use mio::{Events, Interest, Poll, Token, Waker};
use tracing::{debug, info, warn};

use super::core::{CentralCore, ConnId, Output};
use crate::error::ProtocolError;
use crate::sockets::{PolledStream, SocketFile};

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
    /// Direct mode, like the real `central -c`: modules that listen get publications
    /// straight from their publishers (see the `direct` module of the core).
    pub direct: bool,
    /// Also listen on `<dir>/<port>` (default `/tmp/x_ipc`, where the real central's
    /// socket is and where the C library looks); `None`: TCP only.
    pub unix_dir: Option<std::path::PathBuf>,
}

impl Default for CentralConfig {
    fn default() -> Self {
        CentralConfig {
            addr: SocketAddr::V4(SocketAddrV4::new(Ipv4Addr::LOCALHOST, DEFAULT_PORT)),
            max_section: crate::wire::DEFAULT_MAX_SECTION,
            max_queued_bytes: super::DEFAULT_MAX_QUEUED_BYTES,
            direct: false,
            unix_dir: Some(crate::sockets::SOCKET_DIR.into()),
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
    unix_path: Option<std::path::PathBuf>,
    /// `/proc/<pid>/task/<tid>/stat` of central's thread, for CPU accounting.
    thread_stat: Arc<std::sync::OnceLock<std::path::PathBuf>>,
    stop: Arc<AtomicBool>,
    waker: Arc<Waker>,
    thread: Option<JoinHandle<()>>,
}

impl CentralHandle {
    /// The address actually bound.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// The Unix socket central also listens on, if it could bind one.
    pub fn unix_path(&self) -> Option<&std::path::Path> {
        self.unix_path.as_deref()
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
        self.stop.store(true, Ordering::SeqCst);
        let _ = self.waker.wake();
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

const LISTENER: Token = Token(usize::MAX - 1);
const UNIX_LISTENER: Token = Token(usize::MAX - 2);
const WAKER: Token = Token(usize::MAX);
/// One read takes at most this much; a read that fills it is followed by another.
const READ_CHUNK: usize = 64 * 1024;

/// Binds `config.addr` (and, like the real central, `<unix_dir>/<port>`) and serves CMU
/// IPC clients on a background thread. A Unix socket that cannot be bound is a warning:
/// TCP still serves. `cb3a ipc central --port N` calls
/// `start(&CentralConfig::on_port(N))` then `wait()`.
pub fn start(config: &CentralConfig) -> std::io::Result<CentralHandle> {
    let std_listener = std::net::TcpListener::bind(config.addr)?;
    std_listener.set_nonblocking(true)?;
    let addr = std_listener.local_addr()?;
    let mut listener = TcpListener::from_std(std_listener);
    let poll = Poll::new()?;
    poll.registry().register(&mut listener, LISTENER, Interest::READABLE)?;
    // After the TCP bind, as the real central: a live central on this port would have
    // made that fail, so a file at the path is a dead one's.
    let unix = match &config.unix_dir {
        None => None,
        Some(dir) => match crate::sockets::bind_unix(dir, addr.port()) {
            Ok((mut l, file)) => {
                poll.registry().register(&mut l, UNIX_LISTENER, Interest::READABLE)?;
                Some((l, file))
            }
            Err(e) => {
                let path = crate::sockets::socket_path(dir, addr.port());
                warn!(path = %path.display(), error = %e, "cannot listen on the Unix socket; serving TCP only");
                None
            }
        },
    };
    let unix_path = unix.as_ref().map(|(_, f)| f.path().to_path_buf());
    let waker = Arc::new(Waker::new(poll.registry(), WAKER)?);
    let stop = Arc::new(AtomicBool::new(false));
    let thread_stat = Arc::new(std::sync::OnceLock::new());
    let stat_slot = thread_stat.clone();
    let driver = Driver {
        poll,
        listener,
        unix,
        core: CentralCore::new(config.max_section)
            .with_max_queued_bytes(config.max_queued_bytes)
            .with_direct(config.direct),
        max_queued: config.max_queued_bytes,
        conns: HashMap::new(),
        dirty: Vec::new(),
        dirty_spare: Vec::new(),
        outs: Vec::new(),
        outs_spare: Vec::new(),
        read_buf: vec![0u8; READ_CHUNK],
    };
    let stopping = stop.clone();
    let unix_shown = unix_path.as_ref().map_or_else(|| "none".to_string(), |p| p.display().to_string());
    let thread =
        std::thread::Builder::new().name(format!("ipc-central-{}", addr.port())).spawn(move || {
            if let Ok(me) = std::fs::read_link("/proc/thread-self") {
                let _ = stat_slot.set(std::path::Path::new("/proc").join(me).join("stat"));
            }
            info!(%addr, unix = %unix_shown, "IPC central listening");
            driver.run(&stopping);
            info!(%addr, "IPC central stopped");
        })?;
    Ok(CentralHandle { addr, unix_path, thread_stat, stop, waker, thread: Some(thread) })
}

/// One client connection's socket side.
struct Conn {
    stream: PolledStream,
    /// Bytes for the module not yet written; `out[sent..]` is what is left.
    out: Vec<u8>,
    sent: usize,
    /// Registered for writability (only while the socket refused bytes).
    want_write: bool,
    /// The stream ended or the core closed it: write what is left, then drop it.
    closing: bool,
    /// In `Driver::dirty`: has bytes to write or a close to carry out this turn.
    dirty: bool,
}

impl Conn {
    fn unsent(&self) -> usize {
        self.out.len() - self.sent
    }
}

struct Driver {
    poll: Poll,
    listener: TcpListener,
    /// The Unix socket and its file (removed when the driver stops).
    unix: Option<(UnixListener, SocketFile)>,
    core: CentralCore,
    max_queued: usize,
    conns: HashMap<ConnId, Conn>,
    /// Connections to flush (or close) at the end of this turn.
    dirty: Vec<ConnId>,
    dirty_spare: Vec<ConnId>,
    /// Scratch for the core's outputs, reused.
    outs: Vec<Output>,
    outs_spare: Vec<Output>,
    read_buf: Vec<u8>,
}

fn token(conn: ConnId) -> Token {
    Token(conn as usize)
}

impl Driver {
    fn run(mut self, stop: &AtomicBool) {
        let mut events = Events::with_capacity(256);
        loop {
            if let Err(e) = self.poll.poll(&mut events, None) {
                if e.kind() == ErrorKind::Interrupted {
                    continue;
                }
                warn!(error = %e, "central's poll failed; stopping");
                return;
            }
            for ev in events.iter() {
                match ev.token() {
                    WAKER => {}
                    LISTENER => self.accept_tcp(),
                    UNIX_LISTENER => self.accept_unix(),
                    Token(t) => {
                        let conn = t as ConnId;
                        if ev.is_readable() || ev.is_read_closed() || ev.is_error() {
                            // A hang-up that came with the bytes raises no edge of its own:
                            // read on to the end of the stream then.
                            self.read(conn, ev.is_read_closed() || ev.is_error());
                        }
                        if ev.is_writable() {
                            self.mark(conn);
                        }
                    }
                }
            }
            if stop.load(Ordering::SeqCst) {
                return;
            }
            self.flush_dirty();
        }
    }

    fn mark(&mut self, conn: ConnId) {
        if let Some(c) = self.conns.get_mut(&conn)
            && !c.dirty
        {
            c.dirty = true;
            self.dirty.push(conn);
        }
    }

    fn accept_tcp(&mut self) {
        loop {
            match self.listener.accept() {
                Ok((stream, peer)) => {
                    let _ = stream.set_nodelay(true);
                    self.add_conn(PolledStream::Tcp(stream), &peer.to_string());
                }
                Err(e) if e.kind() == ErrorKind::WouldBlock => return,
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => {
                    // Out of descriptors, typically: the connection waits in the backlog.
                    warn!(error = %e, "accept failed");
                    return;
                }
            }
        }
    }

    fn accept_unix(&mut self) {
        loop {
            let Some((listener, _)) = &self.unix else { return };
            match listener.accept() {
                Ok((stream, _)) => self.add_conn(PolledStream::Unix(stream), "unix"),
                Err(e) if e.kind() == ErrorKind::WouldBlock => return,
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => {
                    warn!(error = %e, "accept on the Unix socket failed");
                    return;
                }
            }
        }
    }

    fn add_conn(&mut self, mut stream: PolledStream, peer: &str) {
        let (conn, boot) = self.core.open();
        if let Err(e) = self.poll.registry().register(&mut stream, token(conn), Interest::READABLE) {
            warn!(error = %e, peer, "cannot watch a new connection; dropping it");
            self.core.closed(conn, &mut self.outs);
            self.route();
            return;
        }
        debug!(conn, peer, "accepted");
        let c = Conn { stream, out: boot, sent: 0, want_write: false, closing: false, dirty: false };
        self.conns.insert(conn, c);
        self.mark(conn);
    }

    /// Reads until the socket is drained (a short read says so: readiness is edge
    /// triggered, and new bytes raise a new edge), or with `to_end` until the stream ends,
    /// and feeds the core.
    fn read(&mut self, conn: ConnId, to_end: bool) {
        loop {
            let Some(c) = self.conns.get_mut(&conn) else { return };
            if c.closing {
                return;
            }
            match c.stream.read(&mut self.read_buf) {
                Ok(0) => return self.ended(conn),
                Ok(n) => {
                    let bytes = self.read_buf.get(..n).unwrap_or_default();
                    self.core.receive(conn, bytes, &mut self.outs);
                    self.route();
                    if n < self.read_buf.len() && !to_end {
                        return;
                    }
                }
                Err(e) if e.kind() == ErrorKind::WouldBlock => return,
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => {
                    debug!(conn, error = %e, "read failed");
                    return self.ended(conn);
                }
            }
        }
    }

    /// The module hung up (or its socket failed): its subscriptions go; what was queued
    /// for it is still written if it takes it.
    fn ended(&mut self, conn: ConnId) {
        self.core.closed(conn, &mut self.outs);
        if let Some(c) = self.conns.get_mut(&conn) {
            c.closing = true;
        }
        self.mark(conn);
        self.route();
    }

    /// Carries out the core's outputs: bytes are appended to their connection's buffer
    /// (written at the end of the turn), closes are marked.
    fn route(&mut self) {
        while !self.outs.is_empty() {
            // Swapped with a spare rather than taken, so neither vector is reallocated.
            let mut batch = std::mem::take(&mut self.outs_spare);
            std::mem::swap(&mut batch, &mut self.outs);
            for o in batch.drain(..) {
                match o {
                    Output::Send { conn, bytes } => {
                        if let Some(c) = self.conns.get_mut(&conn)
                            && !c.closing
                        {
                            c.out.extend_from_slice(&bytes);
                            self.mark(conn);
                        }
                        self.core.recycle(bytes);
                    }
                    Output::Close { conn, error } => {
                        debug!(conn, ?error, "closing connection");
                        // A module that stopped reading would never take the rest.
                        if matches!(error, Some(ProtocolError::StoppedReading { .. })) {
                            self.drop_conn(conn);
                        } else if let Some(c) = self.conns.get_mut(&conn) {
                            c.closing = true;
                            self.mark(conn);
                        }
                    }
                }
            }
            self.outs_spare = batch;
        }
    }

    fn flush_dirty(&mut self) {
        // Flushing may close a module that stopped reading, which gives the others more
        // to write (the broadcast variable changes): loop until nothing is dirty.
        while !self.dirty.is_empty() {
            // Swapped with a spare rather than taken: taking left an empty vector that
            // grew again on every turn of the loop (callgrind).
            let mut dirty = std::mem::take(&mut self.dirty_spare);
            std::mem::swap(&mut dirty, &mut self.dirty);
            for conn in dirty.drain(..) {
                if let Some(c) = self.conns.get_mut(&conn) {
                    c.dirty = false;
                    self.flush(conn);
                }
            }
            self.dirty_spare = dirty;
        }
    }

    fn flush(&mut self, conn: ConnId) {
        let Some(c) = self.conns.get_mut(&conn) else { return };
        while c.sent < c.out.len() {
            match c.stream.write(c.out.get(c.sent..).unwrap_or_default()) {
                Ok(0) => break,
                Ok(n) => c.sent += n,
                Err(e) if e.kind() == ErrorKind::WouldBlock => break,
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => {
                    // The peer is gone; the read side sees it too, but do not wait for that.
                    debug!(conn, error = %e, "write failed");
                    self.core.closed(conn, &mut self.outs);
                    self.drop_conn(conn);
                    self.route();
                    return;
                }
            }
        }
        if c.sent == c.out.len() {
            c.out.clear();
            c.sent = 0;
            if c.closing {
                self.drop_conn(conn);
                return;
            }
        } else if c.unsent() > self.max_queued {
            warn!(
                conn,
                limit = self.max_queued,
                "stopped reading: its unsent bytes passed the bound; closing this connection"
            );
            self.core.closed(conn, &mut self.outs);
            self.drop_conn(conn);
            self.route();
            return;
        } else if c.sent > READ_CHUNK {
            c.out.drain(..c.sent);
            c.sent = 0;
        }
        let want_write = c.unsent() > 0;
        if want_write != c.want_write {
            let interest =
                if want_write { Interest::READABLE | Interest::WRITABLE } else { Interest::READABLE };
            if let Err(e) = self.poll.registry().reregister(&mut c.stream, token(conn), interest) {
                warn!(conn, error = %e, "cannot watch a connection; closing it");
                self.core.closed(conn, &mut self.outs);
                self.drop_conn(conn);
                self.route();
                return;
            }
            c.want_write = want_write;
        }
    }

    /// Closes the socket now, unsent bytes dropped.
    fn drop_conn(&mut self, conn: ConnId) {
        if let Some(mut c) = self.conns.remove(&conn) {
            let _ = self.poll.registry().deregister(&mut c.stream);
            debug!(conn, "connection finished");
        }
    }
}
