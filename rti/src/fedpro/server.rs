//! The Federate Protocol server: a tokio driver around the sans-IO [`Session`]s and the
//! shared core, beside the native server (same [`InProcessRti`], so federates of both
//! protocols share federations).
//!
//! Per TCP connection one task reads messages; each is applied at once under the core
//! lock, then every session's pending callbacks are sent. Sessions outlive their
//! connection: a dropped one waits for a RESUME_REQUEST until it has been silent for
//! [`FedproConfig::session_timeout`], then its federate is resigned with its automatic
//! resign directive.

use std::collections::{BTreeMap, HashMap};
use std::hash::{BuildHasher, Hasher};
use std::net::SocketAddr;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use prost::bytes::Bytes;
use tokio::io::AsyncReadExt;
use tokio::net::tcp::{OwnedReadHalf, OwnedWriteHalf};
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::{mpsc, oneshot};

use super::callbacks;
use super::dispatch;
use super::encoding::TimeImpl;
use super::header::{DEFAULT_MAX_PACKET, Header, MessageReader};
use super::session::{self, Opening, PROTOCOL_VERSION, Session};
use crate::core::{ConnId, Core};
use crate::error::RtiError;
use crate::inproc::InProcessRti;

/// Federate Protocol server settings.
#[derive(Debug, Clone)]
pub struct FedproConfig {
    /// Largest accepted message, header included; a larger one ends that session.
    pub max_packet: usize,
    /// Call responses and callbacks kept per session until the federate acknowledges
    /// them, for a resume; a session that falls further behind cannot resume.
    pub resume_buffer: usize,
    /// A session that sends nothing (no call, callback response or heartbeat) for this
    /// long is ended and its federate resigned. The Java client heartbeats after 60 s idle.
    pub session_timeout: Duration,
    /// How long a new connection may take to send NEW_SESSION or RESUME_REQUEST.
    pub handshake_timeout: Duration,
    /// Bytes queued for a federate that does not read before its session is ended.
    pub max_unsent: usize,
}

impl Default for FedproConfig {
    fn default() -> Self {
        FedproConfig {
            max_packet: DEFAULT_MAX_PACKET,
            resume_buffer: 4096,
            session_timeout: Duration::from_secs(180),
            handshake_timeout: Duration::from_secs(10),
            max_unsent: 64 * 1024 * 1024,
        }
    }
}

/// The IANA port of the HLA Federate Protocol over TCP.
pub const DEFAULT_PORT: u16 = 15164;

/// Bytes for one connection: straight into the socket while nothing waits, else queued
/// for a writer task (a hop saved on every round trip).
struct Outlet {
    socket: Arc<OwnedWriteHalf>,
    queue: mpsc::UnboundedSender<Vec<u8>>,
    queued: Arc<AtomicUsize>,
}

impl Outlet {
    fn new(socket: OwnedWriteHalf) -> Outlet {
        let (tx, rx) = mpsc::unbounded_channel();
        let socket = Arc::new(socket);
        let queued = Arc::new(AtomicUsize::new(0));
        tokio::spawn(write_queued(socket.clone(), rx, queued.clone()));
        Outlet { socket, queue: tx, queued }
    }

    /// Sends and empties `buf` (keeping its capacity when the socket takes it all).
    fn send(&self, buf: &mut Vec<u8>) {
        if buf.is_empty() {
            return;
        }
        if self.queued.load(Ordering::Acquire) == 0 {
            match self.socket.try_write(buf) {
                Ok(n) if n == buf.len() => {
                    buf.clear();
                    return;
                }
                Ok(n) => {
                    buf.drain(..n);
                }
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {}
                // The reading task sees the failure and detaches the connection.
                Err(_) => {
                    buf.clear();
                    return;
                }
            }
        }
        let rest = std::mem::take(buf);
        self.queued.fetch_add(rest.len(), Ordering::AcqRel);
        let _ = self.queue.send(rest);
    }

    fn unsent(&self) -> usize {
        self.queued.load(Ordering::Acquire)
    }
}

async fn write_queued(
    wr: Arc<OwnedWriteHalf>,
    mut rx: mpsc::UnboundedReceiver<Vec<u8>>,
    queued: Arc<AtomicUsize>,
) {
    while let Some(buf) = rx.recv().await {
        let mut off = 0;
        while off < buf.len() {
            if wr.writable().await.is_err() {
                return;
            }
            match wr.try_write(buf.get(off..).unwrap_or(&[])) {
                Ok(n) => off += n,
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {}
                Err(_) => return,
            }
        }
        queued.fetch_sub(buf.len(), Ordering::AcqRel);
    }
}

/// The connection a session currently runs on.
struct Link {
    generation: u64,
    outlet: Outlet,
    kill: Option<oneshot::Sender<()>>,
}

pub(super) struct Slot {
    pub(super) session: Session,
    /// The core connection, between connect and disconnect.
    pub(super) conn: Option<ConnId>,
    /// The time implementation of the joined federation.
    pub(super) time: TimeImpl,
    link: Option<Link>,
    /// When the federate last sent anything (the session timeout runs from it).
    pub(super) heard: Instant,
    /// Bytes written by the session layer, sent at the next flush.
    pub(super) out: Vec<u8>,
}

#[derive(Default)]
pub(super) struct State {
    pub(super) sessions: BTreeMap<u64, Slot>,
    /// Time implementation of every federation created through this server.
    pub(super) times: HashMap<String, TimeImpl>,
    generation: u64,
    ids: std::collections::hash_map::RandomState,
    counter: u64,
}

impl State {
    /// Session ids are unguessable, so one client cannot resume another's session.
    fn new_session_id(&mut self) -> u64 {
        loop {
            self.counter += 1;
            let mut h = self.ids.build_hasher();
            h.write_u64(self.counter);
            let id = h.finish();
            if id != 0 && !self.sessions.contains_key(&id) {
                return id;
            }
        }
    }

    pub(super) fn time_of(&self, federation: &str) -> TimeImpl {
        self.times.get(federation).copied().unwrap_or_default()
    }
}

pub(super) struct Hub {
    pub(super) rti: InProcessRti,
    state: Mutex<State>,
    config: FedproConfig,
}

pub(super) type Locked<'a> = (std::sync::MutexGuard<'a, Core>, std::sync::MutexGuard<'a, State>);

impl Hub {
    pub(super) fn lock(&self) -> Result<Locked<'_>, String> {
        let core = self.rti.lock_core().map_err(|e| e.to_string())?;
        let state =
            self.state.lock().map_err(|_| "Federate Protocol session table lock poisoned".to_string())?;
        Ok((core, state))
    }

    fn lock_state(&self) -> Result<std::sync::MutexGuard<'_, State>, String> {
        self.state.lock().map_err(|_| "Federate Protocol session table lock poisoned".to_string())
    }

    /// Sends what every attached session has pending: its callbacks from the core and
    /// what its session layer wrote. `caller`'s own answers go last, so the federates its
    /// call was for get their callbacks one write sooner.
    pub(super) fn flush(&self, core: &mut Core, state: &mut State, caller: Option<u64>) {
        let mut stalled = Vec::new();
        for (&id, slot) in state.sessions.iter_mut() {
            if Some(id) != caller && !flush_slot(core, slot, self.config.max_unsent) {
                stalled.push(id);
            }
        }
        if let Some(id) = caller
            && let Some(slot) = state.sessions.get_mut(&id)
            && !flush_slot(core, slot, self.config.max_unsent)
        {
            stalled.push(id);
        }
        for id in stalled {
            let reason =
                format!("more than {} bytes unsent: the federate stopped reading", self.config.max_unsent);
            end_session(core, state, id, &reason);
        }
    }
}

/// Sends one session's pending bytes; false if its federate has fallen too far behind.
fn flush_slot(core: &mut Core, slot: &mut Slot, max_unsent: usize) -> bool {
    let Some(link) = &slot.link else {
        // Detached: what it was sent is kept in the session for a resume.
        slot.out.clear();
        return true;
    };
    if let Some(conn) = slot.conn {
        while let Some(cb) = core.pop_callback(conn) {
            if let Some(pb) = callbacks::to_pb(cb, slot.time) {
                slot.session.send_callback(&pb, &mut slot.out);
            }
        }
    }
    link.outlet.send(&mut slot.out);
    link.outlet.unsent() <= max_unsent
}

/// Ends session `id`: resigns its federate (automatic resign directive), closes its connection.
pub(super) fn end_session(core: &mut Core, state: &mut State, id: u64, reason: &str) {
    let Some(mut slot) = state.sessions.remove(&id) else { return };
    tracing::info!(session = id, %reason, "Federate Protocol session ended");
    if let Some(conn) = slot.conn.take() {
        core.disconnect(conn);
    }
    if let Some(mut link) = slot.link.take() {
        if !slot.out.is_empty() {
            link.outlet.send(&mut slot.out);
        }
        if let Some(k) = link.kill.take() {
            let _ = k.send(());
        }
    }
}

/// A running Federate Protocol server; dropping it (or [`FedproServer::shutdown`]) stops it.
#[derive(Debug)]
pub struct FedproServer {
    addr: SocketAddr,
    stop: Option<oneshot::Sender<()>>,
    thread: Option<JoinHandle<()>>,
}

impl FedproServer {
    /// The bound address.
    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }

    /// Stops the server and waits for its thread; its sessions' federates are resigned.
    pub fn shutdown(mut self) {
        self.stop_now();
    }

    fn stop_now(&mut self) {
        if let Some(s) = self.stop.take() {
            let _ = s.send(());
        }
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for FedproServer {
    fn drop(&mut self) {
        self.stop_now();
    }
}

/// Binds `addr` and serves the Federate Protocol for `rti` on a background thread.
pub fn spawn_fedpro_server(
    addr: &str,
    config: FedproConfig,
    rti: InProcessRti,
) -> Result<FedproServer, RtiError> {
    let wake = rti.attach_fedpro().ok_or_else(|| {
        RtiError::RTIinternalError("this RTI is already served over the Federate Protocol".into())
    })?;
    let std_listener = std::net::TcpListener::bind(addr)
        .map_err(|e| RtiError::ConnectionFailed { reason: format!("bind {addr}: {e}") })?;
    std_listener.set_nonblocking(true).map_err(|e| RtiError::ConnectionFailed { reason: e.to_string() })?;
    let local =
        std_listener.local_addr().map_err(|e| RtiError::ConnectionFailed { reason: e.to_string() })?;
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(|e| RtiError::RTIinternalError(format!("tokio runtime: {e}")))?;
    let (stop_tx, stop_rx) = oneshot::channel::<()>();
    let hub = Arc::new(Hub { rti, state: Mutex::new(State::default()), config });
    let thread = std::thread::Builder::new()
        .name("cb3a-fedpro-server".into())
        .spawn(move || {
            rt.block_on(async move {
                let listener = match TcpListener::from_std(std_listener) {
                    Ok(l) => l,
                    Err(e) => {
                        tracing::error!(error = %e, "Federate Protocol listener");
                        return;
                    }
                };
                tokio::select! {
                    () = serve(listener, hub.clone(), wake) => {}
                    _ = stop_rx => {}
                }
                if let Ok((mut core, mut state)) = hub.lock() {
                    let ids: Vec<u64> = state.sessions.keys().copied().collect();
                    for id in ids {
                        end_session(&mut core, &mut state, id, "server shut down");
                    }
                }
                hub.rti.notify_from_fedpro();
            });
        })
        .map_err(|e| RtiError::RTIinternalError(format!("spawning the Federate Protocol thread: {e}")))?;
    Ok(FedproServer { addr: local, stop: Some(stop_tx), thread: Some(thread) })
}

async fn serve(listener: TcpListener, hub: Arc<Hub>, wake: Arc<tokio::sync::Notify>) {
    let waker = hub.clone();
    tokio::spawn(async move {
        loop {
            // Native or in-process federates queued callbacks for our sessions.
            wake.notified().await;
            if let Ok((mut core, mut state)) = waker.lock() {
                waker.flush(&mut core, &mut state, None);
            }
        }
    });
    let reaper = hub.clone();
    tokio::spawn(async move {
        let period =
            (reaper.config.session_timeout / 4).clamp(Duration::from_millis(20), Duration::from_secs(1));
        let mut tick = tokio::time::interval(period);
        loop {
            tick.tick().await;
            let Ok((mut core, mut state)) = reaper.lock() else { continue };
            let timeout = reaper.config.session_timeout;
            let silent: Vec<u64> = state
                .sessions
                .iter()
                .filter(|(_, s)| s.heard.elapsed() > timeout)
                .map(|(&id, _)| id)
                .collect();
            if silent.is_empty() {
                continue;
            }
            for id in silent {
                let reason = format!("silent for more than {} ms (session timeout)", timeout.as_millis());
                end_session(&mut core, &mut state, id, &reason);
            }
            reaper.flush(&mut core, &mut state, None);
            drop((core, state));
            reaper.rti.notify_from_fedpro();
        }
    });
    loop {
        let (stream, peer) = match listener.accept().await {
            Ok(x) => x,
            Err(e) => {
                tracing::warn!(error = %e, "Federate Protocol accept");
                tokio::time::sleep(Duration::from_millis(50)).await;
                continue;
            }
        };
        let hub = hub.clone();
        tokio::spawn(async move {
            if let Err(reason) = connection(stream, hub).await {
                tracing::warn!(%peer, %reason, "Federate Protocol connection closed");
            }
        });
    }
}

/// Most messages applied under one lock: a long burst still lets the other sessions in.
const MAX_BATCH: usize = 1024;

/// `first` and the whole messages already read after it. A bad header stays in `reader`,
/// so the next read reports it after this batch is applied.
fn take_batch(first: (Header, Bytes), reader: &mut MessageReader) -> Vec<(Header, Bytes)> {
    let mut batch = vec![first];
    while batch.len() < MAX_BATCH {
        match reader.next_message() {
            Ok(Some(m)) => batch.push(m),
            Ok(None) | Err(_) => break,
        }
    }
    batch
}

/// Reads the next message, waiting for bytes as needed; `Ok(None)` at end of stream.
async fn read_message(
    rd: &mut OwnedReadHalf,
    reader: &mut MessageReader,
    chunk: &mut [u8],
) -> Result<Option<(Header, Bytes)>, String> {
    loop {
        if let Some(m) = reader.next_message().map_err(|e| e.to_string())? {
            return Ok(Some(m));
        }
        let n = rd.read(chunk).await.map_err(|e| e.to_string())?;
        if n == 0 {
            return Ok(None);
        }
        reader.push(chunk.get(..n).unwrap_or(&[]));
    }
}

async fn connection(stream: TcpStream, hub: Arc<Hub>) -> Result<(), String> {
    stream.set_nodelay(true).map_err(|e| format!("TCP_NODELAY: {e}"))?;
    let (mut rd, wr) = stream.into_split();
    let mut reader = MessageReader::new(hub.config.max_packet);
    let mut chunk = vec![0u8; 64 * 1024];
    let first =
        tokio::time::timeout(hub.config.handshake_timeout, read_message(&mut rd, &mut reader, &mut chunk))
            .await
            .map_err(|_| "no NEW_SESSION or RESUME_REQUEST within the handshake timeout".to_string())??
            .ok_or("closed before opening a session")?;
    let opening = session::opening(&first.0, &first.1).map_err(|e| format!("first message: {e}"))?;
    let (kill_tx, mut kill_rx) = oneshot::channel();
    let (id, generation) = match opening {
        Opening::New { version } if version != PROTOCOL_VERSION => {
            let mut buf = Vec::new();
            session::refuse_new_session(session::new_session_status::UNSUPPORTED_PROTOCOL_VERSION, &mut buf);
            let _ = wr.try_write(&buf);
            return Err(format!(
                "protocol version {version} refused (this server speaks {PROTOCOL_VERSION})"
            ));
        }
        Opening::New { .. } => {
            let mut state = hub.lock_state()?;
            let id = state.new_session_id();
            state.generation += 1;
            let generation = state.generation;
            let mut out = Vec::new();
            let session = Session::start(id, hub.config.resume_buffer, &mut out);
            let outlet = Outlet::new(wr);
            outlet.send(&mut out);
            let link = Link { generation, outlet, kill: Some(kill_tx) };
            let slot = Slot {
                session,
                conn: None,
                time: TimeImpl::default(),
                link: Some(link),
                heard: Instant::now(),
                out: Vec::new(),
            };
            state.sessions.insert(id, slot);
            tracing::info!(session = id, "Federate Protocol session started");
            (id, generation)
        }
        Opening::Resume { session_id, last_received_rti, oldest_available_federate } => {
            let (mut core, mut state) = hub.lock()?;
            state.generation += 1;
            let generation = state.generation;
            let Some(slot) = state.sessions.get_mut(&session_id) else {
                let mut buf = Vec::new();
                session::refuse_resume(session_id, &mut buf);
                let _ = wr.try_write(&buf);
                return Err(format!("RESUME_REQUEST for unknown session {session_id}"));
            };
            if let Some(mut old) = slot.link.take()
                && let Some(k) = old.kill.take()
            {
                let _ = k.send(());
            }
            let mut out = Vec::new();
            let status = slot.session.resume(last_received_rti, oldest_available_federate, &mut out);
            let outlet = Outlet::new(wr);
            outlet.send(&mut out);
            slot.heard = Instant::now();
            slot.link = Some(Link { generation, outlet, kill: Some(kill_tx) });
            if status != session::resume_status::OK {
                let reason = format!("resume refused with status {status}: messages it needs are gone");
                end_session(&mut core, &mut state, session_id, &reason);
                return Err(reason);
            }
            tracing::info!(session = session_id, "Federate Protocol session resumed");
            hub.flush(&mut core, &mut state, Some(session_id));
            drop((core, state));
            hub.rti.notify_from_fedpro();
            (session_id, generation)
        }
    };
    let result = loop {
        let next = tokio::select! {
            m = read_message(&mut rd, &mut reader, &mut chunk) => m,
            _ = &mut kill_rx => break Ok(()),
        };
        match next {
            Ok(Some(first)) => {
                let batch = take_batch(first, &mut reader);
                reader.release_if_empty();
                if let Err(reason) = dispatch::on_messages(&hub, id, batch).await {
                    break Err(reason);
                }
            }
            Ok(None) => break Err("connection closed without TERMINATE_SESSION".to_string()),
            Err(reason) => {
                // A bad header: this session is over.
                if let Ok((mut core, mut state)) = hub.lock() {
                    end_session(&mut core, &mut state, id, &reason);
                }
                break Err(reason);
            }
        }
    };
    // Detach (not end) the session if this connection still carries it: it may resume.
    if let Ok(mut state) = hub.lock_state()
        && let Some(slot) = state.sessions.get_mut(&id)
        && slot.link.as_ref().is_some_and(|l| l.generation == generation)
    {
        slot.link = None;
        tracing::info!(session = id, "Federate Protocol connection lost; the session waits for a resume");
    }
    result
}
