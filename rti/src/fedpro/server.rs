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

use super::calls::{self, Answer, Call};
use super::encoding::{Fault, TimeImpl};
use super::header::{DEFAULT_MAX_PACKET, Header, MessageReader};
use super::session::{self, Inbound, Opening, PROTOCOL_VERSION, Session};
use super::{callbacks, pb};
use crate::core::{ConnId, Core, FomSource, Reply, Request, load_fom};
use crate::error::RtiError;
use crate::inproc::InProcessRti;
use crate::types::FederationOptions;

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
    /// Serve TLS instead of plain TCP (`fedpros://` clients), see [`crate::tls`].
    pub tls: Option<crate::tls::ServerTls>,
}

impl Default for FedproConfig {
    fn default() -> Self {
        FedproConfig {
            max_packet: DEFAULT_MAX_PACKET,
            resume_buffer: 4096,
            session_timeout: Duration::from_secs(180),
            handshake_timeout: Duration::from_secs(10),
            max_unsent: 64 * 1024 * 1024,
            tls: None,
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

    fn send(&self, mut buf: Vec<u8>) {
        if self.queued.load(Ordering::Acquire) == 0 {
            match self.socket.try_write(&buf) {
                Ok(n) if n == buf.len() => return,
                Ok(n) => {
                    buf.drain(..n);
                }
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {}
                // The reading task sees the failure and detaches the connection.
                Err(_) => return,
            }
        }
        self.queued.fetch_add(buf.len(), Ordering::AcqRel);
        let _ = self.queue.send(buf);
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

struct Slot {
    session: Session,
    /// The core connection, between connect and disconnect.
    conn: Option<ConnId>,
    /// The time implementation of the joined federation.
    time: TimeImpl,
    link: Option<Link>,
    heard: Instant,
    out: Vec<u8>,
}

#[derive(Default)]
struct State {
    sessions: BTreeMap<u64, Slot>,
    /// Time implementation of every federation created through this server.
    times: HashMap<String, TimeImpl>,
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

    fn time_of(&self, federation: &str) -> TimeImpl {
        self.times.get(federation).copied().unwrap_or_default()
    }
}

struct Hub {
    rti: InProcessRti,
    state: Mutex<State>,
    config: FedproConfig,
}

type Locked<'a> = (std::sync::MutexGuard<'a, Core>, std::sync::MutexGuard<'a, State>);

impl Hub {
    fn lock(&self) -> Result<Locked<'_>, String> {
        let core = self.rti.lock_core().map_err(|e| e.to_string())?;
        let state =
            self.state.lock().map_err(|_| "Federate Protocol session table lock poisoned".to_string())?;
        Ok((core, state))
    }

    fn lock_state(&self) -> Result<std::sync::MutexGuard<'_, State>, String> {
        self.state.lock().map_err(|_| "Federate Protocol session table lock poisoned".to_string())
    }

    /// Sends what every attached session has pending, then wakes the native side.
    fn flush(&self, core: &mut Core, state: &mut State) {
        let mut stalled = Vec::new();
        for (&id, slot) in state.sessions.iter_mut() {
            let Some(link) = &slot.link else {
                slot.out.clear();
                continue;
            };
            if let Some(conn) = slot.conn {
                while let Some(cb) = core.pop_callback(conn) {
                    if let Some(pb) = callbacks::to_pb(cb, slot.time) {
                        slot.session.send_callback(&pb, &mut slot.out);
                    }
                }
            }
            if !slot.out.is_empty() {
                let fresh = Vec::with_capacity(slot.out.len());
                link.outlet.send(std::mem::replace(&mut slot.out, fresh));
            }
            if link.outlet.unsent() > self.config.max_unsent {
                stalled.push(id);
            }
        }
        for id in stalled {
            let reason =
                format!("more than {} bytes unsent: the federate stopped reading", self.config.max_unsent);
            end_session(core, state, id, &reason);
        }
    }
}

/// Ends session `id`: resigns its federate (automatic resign directive), closes its connection.
fn end_session(core: &mut Core, state: &mut State, id: u64, reason: &str) {
    let Some(mut slot) = state.sessions.remove(&id) else { return };
    tracing::info!(session = id, %reason, "Federate Protocol session ended");
    if let Some(conn) = slot.conn.take() {
        core.disconnect(conn);
    }
    if let Some(mut link) = slot.link.take() {
        if !slot.out.is_empty() {
            link.outlet.send(std::mem::take(&mut slot.out));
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
                waker.flush(&mut core, &mut state);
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
            reaper.flush(&mut core, &mut state);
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
    let stream = match &hub.config.tls {
        None => stream,
        Some(tls) => {
            let (handshake, stall) = (hub.config.handshake_timeout, hub.config.handshake_timeout);
            tls.terminate(stream, handshake, stall, &[]).await?
        }
    };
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
            outlet.send(out);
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
            outlet.send(out);
            slot.heard = Instant::now();
            slot.link = Some(Link { generation, outlet, kill: Some(kill_tx) });
            if status != session::resume_status::OK {
                let reason = format!("resume refused with status {status}: messages it needs are gone");
                end_session(&mut core, &mut state, session_id, &reason);
                return Err(reason);
            }
            tracing::info!(session = session_id, "Federate Protocol session resumed");
            hub.flush(&mut core, &mut state);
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
            Ok(Some((header, payload))) => {
                if let Err(reason) = on_message(&hub, id, header, payload).await {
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

/// Applies one message of session `id`. `Err`: the session has been ended for that reason.
async fn on_message(hub: &Hub, id: u64, header: Header, payload: Bytes) -> Result<(), String> {
    // Phase 1, under the session table only: the session layer and call decoding.
    let (seq, call, answer) = {
        let mut state = hub.lock_state()?;
        let Some(slot) = state.sessions.get_mut(&id) else { return Err("session ended".into()) };
        slot.heard = Instant::now();
        let mut out = std::mem::take(&mut slot.out);
        let received = slot.session.receive(&header, payload, &mut out);
        slot.out = out;
        let time = slot.time;
        match received {
            Err(e) => {
                drop(state);
                let reason = e.to_string();
                let (mut core, mut state) = hub.lock()?;
                end_session(&mut core, &mut state, id, &reason);
                return Err(reason);
            }
            Ok(None)
            | Ok(Some(Inbound::CallbackResponse {
                response:
                    pb::CallbackResponse {
                        callback_response: Some(pb::callback_response::CallbackResponse::CallbackSucceeded(_)),
                    },
                ..
            })) => {
                flush_one(&mut state, id);
                return Ok(());
            }
            Ok(Some(Inbound::CallbackResponse { to, response })) => {
                tracing::warn!(session = id, callback = to, ?response, "federate reported a failed callback");
                return Ok(());
            }
            Ok(Some(Inbound::Terminate)) => {
                drop(state);
                let (mut core, mut state) = hub.lock()?;
                end_session(&mut core, &mut state, id, "TERMINATE_SESSION");
                drop((core, state));
                hub.rti.notify_from_fedpro();
                return Ok(());
            }
            Ok(Some(Inbound::Call { seq, request })) => match calls::decode(request, time) {
                Ok((call, answer)) => (seq, Ok(call), answer),
                Err(f) => (seq, Err(f), Answer::Disconnect),
            },
        }
    };
    // FOM modules are parsed off the runtime thread and outside the core lock.
    let call = match call {
        Ok(Call::Create { name, modules, time }) => match parse_fom(modules).await {
            Ok(model) => Ok(Prepared::Create { name, model, time }),
            Err(f) => Err(f),
        },
        Ok(Call::Join { federate_name, federate_type, federation, modules }) => {
            // Parsed here so a broken module is refused before the core lock is taken;
            // the core merges the modules' text into the federation's FOM.
            match if modules.is_empty() { Ok(()) } else { parse_fom(modules.clone()).await.map(|_| ()) } {
                Ok(()) => Ok(Prepared::Join { federate_name, federate_type, federation, modules }),
                Err(f) => Err(f),
            }
        }
        Ok(Call::Connect) => Ok(Prepared::Connect),
        Ok(Call::Disconnect) => Ok(Prepared::Disconnect),
        Ok(Call::ListFederations) => Ok(Prepared::List),
        Ok(Call::Core(r)) => Ok(Prepared::Core(r)),
        Ok(Call::Accept) => Ok(Prepared::Accept),
        Err(f) => Err(f),
    };
    // Phase 2, under the core lock: run it, answer, send every session's callbacks.
    let (mut core, mut state) = hub.lock()?;
    let (response, extra) = match call {
        Ok(p) => execute(&mut core, &mut state, id, p, answer),
        Err(f) => (calls::fault_response(&f), None),
    };
    if let Some(slot) = state.sessions.get_mut(&id) {
        slot.session.send_call_response(seq, &response, &mut slot.out);
        if let Some(cb) = extra {
            slot.session.send_callback(&cb, &mut slot.out);
        }
    }
    hub.flush(&mut core, &mut state);
    drop((core, state));
    hub.rti.notify_from_fedpro();
    Ok(())
}

/// Sends what session `id` wrote (heartbeat responses) without touching the core.
fn flush_one(state: &mut State, id: u64) {
    if let Some(slot) = state.sessions.get_mut(&id)
        && !slot.out.is_empty()
    {
        let out = std::mem::take(&mut slot.out);
        if let Some(link) = &slot.link {
            link.outlet.send(out);
        }
    }
}

async fn parse_fom(modules: Vec<crate::types::FomModule>) -> Result<Arc<cb3a_fom::ObjectModel>, Fault> {
    match tokio::task::spawn_blocking(move || load_fom(&modules)).await {
        Ok(Ok(model)) => Ok(model),
        Ok(Err(e)) => Err(e.into()),
        Err(e) => Err(Fault::new("RTIinternalError", format!("FOM parser failed: {e}"))),
    }
}

/// A decoded call with its FOM already parsed.
enum Prepared {
    Connect,
    Disconnect,
    Create {
        name: String,
        model: Arc<cb3a_fom::ObjectModel>,
        time: TimeImpl,
    },
    Join {
        federate_name: String,
        federate_type: String,
        federation: String,
        modules: Vec<crate::types::FomModule>,
    },
    List,
    Core(Request),
    Accept,
}

fn execute(
    core: &mut Core,
    state: &mut State,
    id: u64,
    call: Prepared,
    answer: Answer,
) -> (pb::CallResponse, Option<pb::CallbackRequest>) {
    let result = run(core, state, id, call, answer);
    let time = state.sessions.get(&id).map(|s| s.time).unwrap_or_default();
    match result {
        Ok((reply, extra)) => (calls::respond(answer, reply, time), extra),
        Err(f) => (calls::fault_response(&f), None),
    }
}

type Outcome = Result<(Reply, Option<pb::CallbackRequest>), Fault>;

fn run(core: &mut Core, state: &mut State, id: u64, call: Prepared, _answer: Answer) -> Outcome {
    let Some(slot) = state.sessions.get_mut(&id) else {
        return Err(Fault::new("RTIinternalError", "session ended"));
    };
    let not_connected = |service| Fault::from(RtiError::NotConnected { service });
    match call {
        Prepared::Connect => {
            if slot.conn.is_some() {
                return Err(RtiError::AlreadyConnected.into());
            }
            slot.conn = Some(core.connect());
            Ok((Reply::Done, None))
        }
        Prepared::Disconnect => {
            let conn = slot.conn.ok_or_else(|| not_connected("disconnect"))?;
            if core.federate_of(conn).is_some() {
                return Err(RtiError::FederateIsExecutionMember.into());
            }
            core.disconnect(conn);
            slot.conn = None;
            Ok((Reply::Done, None))
        }
        Prepared::Create { name, model, time } => {
            let conn = slot.conn.ok_or_else(|| not_connected("create_federation_execution"))?;
            let req = Request::CreateFederationExecution {
                name: name.clone(),
                fom: FomSource::Model(model),
                options: FederationOptions::default(),
            };
            let reply = core.handle(conn, req)?;
            state.times.insert(name, time);
            Ok((reply, None))
        }
        Prepared::Join { federate_name, federate_type, federation, modules } => {
            let conn = slot.conn.ok_or_else(|| not_connected("join_federation_execution"))?;
            // The RTI names a federate that joins without a name.
            let federate_name = if federate_name.is_empty() {
                format!("{federate_type}-{:x}", id & 0xffff_ffff)
            } else {
                federate_name
            };
            let time = state.times.get(&federation).copied().unwrap_or_default();
            let req = Request::JoinFederationExecution {
                federate_name,
                federate_type,
                federation,
                additional_fom_modules: modules,
            };
            let reply = core.handle(conn, req)?;
            slot.time = time;
            Ok((reply, None))
        }
        Prepared::List => {
            let conn = slot.conn.ok_or_else(|| not_connected("list_federation_executions"))?;
            let Reply::Federations(list) = core.handle(conn, Request::ListFederationExecutions)? else {
                return Err(Fault::new("RTIinternalError", "list_federation_executions gave no list"));
            };
            let report = callbacks::report_federations(list, |n| state.time_of(n));
            Ok((Reply::Done, Some(report)))
        }
        Prepared::Core(req) => {
            let conn = slot.conn.ok_or_else(|| not_connected(req.service()))?;
            let destroyed = match &req {
                Request::DestroyFederationExecution { name } => Some(name.clone()),
                _ => None,
            };
            let reply = core.handle(conn, req)?;
            if let Some(name) = destroyed {
                state.times.remove(&name);
            }
            Ok((reply, None))
        }
        Prepared::Accept => {
            slot.conn.ok_or_else(|| not_connected("enable_asynchronous_delivery"))?;
            Ok((Reply::Done, None))
        }
    }
}
