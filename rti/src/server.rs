//! The TCP server: per-connection tasks on one thread read frames and apply them to the
//! core at once (one at a time, in arrival order); bytes go straight into the sockets, with
//! a writer task per connection only for what a full socket could not take.

use std::collections::BTreeMap;
use std::net::SocketAddr;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::thread::JoinHandle;
use std::time::Duration;

use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::tcp::{OwnedReadHalf, OwnedWriteHalf};
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::{mpsc, oneshot};

use crate::core::{ConnId, Core, FomSource, Request, load_fom};
use crate::endpoint::Endpoint;
use crate::error::RtiError;
use crate::inproc::InProcessRti;
use crate::wire::{self, DEFAULT_MAX_FRAME, FrameReader, PROTOCOL_VERSION, encode_frame, pb};

/// Server settings.
#[derive(Debug, Clone)]
pub struct ServerConfig {
    /// Largest accepted frame in bytes; a bigger one closes that connection.
    pub max_frame: usize,
    /// How long a new connection may take to send `Hello`.
    pub handshake_timeout: Duration,
    /// Name sent in `Welcome`.
    pub name: String,
}

impl Default for ServerConfig {
    fn default() -> Self {
        ServerConfig {
            max_frame: DEFAULT_MAX_FRAME,
            handshake_timeout: Duration::from_secs(10),
            name: format!("cb3a-rti {}", env!("CARGO_PKG_VERSION")),
        }
    }
}

enum Event {
    Open { writer: Outlet, kill: oneshot::Sender<()>, reply: oneshot::Sender<ConnId> },
    Frames(ConnId, Vec<Inbound>),
    Close(ConnId, String),
}

/// A decoded frame, ready for the actor.
enum Inbound {
    Request(u64, Request),
    /// Failed before reaching the core (a FOM that does not parse): answer with this error.
    Failed(u64, RtiError),
    /// Not a valid request: the connection is closed with this reason.
    Malformed(String),
}

/// Decodes one frame. FOM modules are parsed here, on a blocking thread, so a large or
/// bad FOM never stalls the actor that serves everyone else.
async fn inbound(frame: pb::ClientFrame) -> Inbound {
    let id = frame.id;
    let req = match frame.body {
        None => return Inbound::Malformed("frame without a body".into()),
        Some(body) => match wire::request_from_pb(body) {
            Ok(r) => r,
            Err(reason) => return Inbound::Malformed(reason),
        },
    };
    match req {
        Request::CreateFederationExecution { name, fom: FomSource::Modules(mods), options } => {
            match tokio::task::spawn_blocking(move || load_fom(&mods)).await {
                Ok(Ok(model)) => Inbound::Request(
                    id,
                    Request::CreateFederationExecution { name, fom: FomSource::Model(model), options },
                ),
                Ok(Err(e)) => Inbound::Failed(id, e),
                Err(e) => Inbound::Failed(id, RtiError::RTIinternalError(format!("FOM parser failed: {e}"))),
            }
        }
        other => Inbound::Request(id, other),
    }
}

/// Serves a fresh RTI on `listener` until the task is dropped.
pub async fn serve(listener: TcpListener, config: ServerConfig) -> Result<(), RtiError> {
    serve_rti(listener, config, InProcessRti::new()).await
}

/// Serves `rti` on `listener`: TCP federates join the same federations as the
/// in-process federates of `rti`. One server per RTI.
pub async fn serve_rti(
    listener: TcpListener,
    config: ServerConfig,
    rti: InProcessRti,
) -> Result<(), RtiError> {
    let wake = rti
        .attach_server()
        .ok_or_else(|| RtiError::RTIinternalError("this in-process RTI is already served over TCP".into()))?;
    let tx = Hub { inner: Arc::new(HubInner { rti, peers: std::sync::Mutex::new(BTreeMap::new()) }) };
    let hub = tx.clone();
    tokio::spawn(async move {
        loop {
            // In-process federates queued callbacks for remote ones.
            wake.notified().await;
            hub.process(None);
        }
    });
    loop {
        let (stream, peer) = listener
            .accept()
            .await
            .map_err(|e| RtiError::ConnectionFailed { reason: format!("accept: {e}") })?;
        let tx = tx.clone();
        let config = config.clone();
        tokio::spawn(async move {
            if let Err(reason) = connection(stream, tx, &config).await {
                tracing::warn!(%peer, %reason, "closing RTI connection");
            }
        });
    }
}

async fn connection(stream: TcpStream, tx: Hub, config: &ServerConfig) -> Result<(), String> {
    stream.set_nodelay(true).map_err(|e| format!("TCP_NODELAY: {e}"))?;
    let (mut rd, mut wr) = stream.into_split();
    let mut reader = FrameReader::new(config.max_frame);
    let mut chunk = vec![0u8; 256 * 1024];
    let hello = tokio::time::timeout(config.handshake_timeout, async {
        loop {
            if let Some(f) = reader.next::<pb::ClientFrame>().map_err(|e| e.to_string())? {
                return Ok::<_, String>(f);
            }
            let n = rd.read(&mut chunk).await.map_err(|e| e.to_string())?;
            if n == 0 {
                return Err("closed before Hello".to_string());
            }
            reader.push(chunk.get(..n).unwrap_or(&[]));
        }
    })
    .await
    .map_err(|_| "no Hello within the handshake timeout".to_string())??;
    let refusal = match hello.body {
        Some(pb::client_frame::Body::Hello(h)) if h.protocol_version == PROTOCOL_VERSION => None,
        Some(pb::client_frame::Body::Hello(h)) => Some(format!(
            "protocol version {} not supported (server speaks {PROTOCOL_VERSION})",
            h.protocol_version
        )),
        _ => Some("the first frame must be Hello".to_string()),
    };
    if let Some(reason) = refusal {
        let mut buf = Vec::new();
        let refused = pb::Refused { reason: reason.clone() };
        encode_frame(&pb::ServerFrame { body: Some(pb::server_frame::Body::Refused(refused)) }, &mut buf);
        let _ = wr.write_all(&buf).await;
        let _ = wr.shutdown().await;
        return Err(reason);
    }
    let mut buf = Vec::new();
    let welcome = pb::Welcome { protocol_version: PROTOCOL_VERSION, server_name: config.name.clone() };
    encode_frame(&pb::ServerFrame { body: Some(pb::server_frame::Body::Welcome(welcome)) }, &mut buf);
    wr.write_all(&buf).await.map_err(|e| e.to_string())?;

    let (wtx, wrx) = mpsc::unbounded_channel();
    let wr = Arc::new(wr);
    let queued = Arc::new(AtomicUsize::new(0));
    let outlet = Outlet { socket: wr.clone(), queue: wtx, queued: queued.clone() };
    let (kill_tx, kill_rx) = oneshot::channel();
    let (reply_tx, reply_rx) = oneshot::channel();
    tx.send(Event::Open { writer: outlet, kill: kill_tx, reply: reply_tx })
        .map_err(|_| "RTI stopped".to_string())?;
    let conn = reply_rx.await.map_err(|_| "RTI stopped".to_string())?;
    tokio::spawn(writer(wr, wrx, queued));
    let result = read_frames(rd, reader, chunk, conn, &tx, kill_rx).await;
    let reason = match &result {
        Ok(()) => "connection closed".to_string(),
        Err(r) => r.clone(),
    };
    let _ = tx.send(Event::Close(conn, reason));
    result
}

async fn read_frames(
    mut rd: OwnedReadHalf,
    mut reader: FrameReader,
    mut chunk: Vec<u8>,
    conn: ConnId,
    tx: &Hub,
    mut kill: oneshot::Receiver<()>,
) -> Result<(), String> {
    loop {
        let mut frames = Vec::new();
        loop {
            match reader.next::<pb::ClientFrame>() {
                Ok(Some(f)) => {
                    let item = inbound(f).await;
                    let bad = matches!(item, Inbound::Malformed(_));
                    frames.push(item);
                    if bad {
                        // The actor closes the connection when it reaches this item.
                        let _ = tx.send(Event::Frames(conn, frames));
                        return Ok(());
                    }
                }
                Ok(None) => break,
                Err(e) => {
                    if !frames.is_empty() {
                        let _ = tx.send(Event::Frames(conn, frames));
                    }
                    return Err(e.to_string());
                }
            }
        }
        if !frames.is_empty() {
            tx.send(Event::Frames(conn, frames)).map_err(|_| "RTI stopped".to_string())?;
        }
        tokio::select! {
            r = rd.read(&mut chunk) => match r {
                Ok(0) => return Ok(()),
                Ok(n) => reader.push(chunk.get(..n).unwrap_or(&[])),
                Err(e) => return Err(e.to_string()),
            },
            _ = &mut kill => return Err("closed by the RTI after a protocol error".to_string()),
        }
    }
}

/// Writes what the actor could not write directly (the socket was full), in order.
async fn writer(wr: Arc<OwnedWriteHalf>, mut rx: mpsc::UnboundedReceiver<Vec<u8>>, queued: Arc<AtomicUsize>) {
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
    // Dropping the last handle on the write half shuts it down.
}

/// Where the actor sends a connection's bytes: straight into the socket when nothing is
/// queued (saving a task hop on every round trip), else behind the queued bytes.
struct Outlet {
    socket: Arc<OwnedWriteHalf>,
    queue: mpsc::UnboundedSender<Vec<u8>>,
    /// Bytes handed to the writer task and not yet written.
    queued: Arc<AtomicUsize>,
}

impl Outlet {
    fn send(&self, buf: Vec<u8>) {
        let mut rest = buf;
        if self.queued.load(Ordering::Acquire) == 0 {
            match self.socket.try_write(&rest) {
                Ok(n) if n == rest.len() => return,
                Ok(n) => {
                    rest.drain(..n);
                }
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {}
                // The reader side will see the failure and close the connection.
                Err(_) => return,
            }
        }
        self.queued.fetch_add(rest.len(), Ordering::AcqRel);
        let _ = self.queue.send(rest);
    }
}

struct Peer {
    writer: Outlet,
    kill: Option<oneshot::Sender<()>>,
    out: Vec<u8>,
    /// Pipelined (id 0) requests received so far: a failure reports its count.
    pipelined: u64,
}

/// The server's state: the RTI and the open connections. Every event is applied at once
/// by the task that produced it (all tasks share one thread), under the core lock, so
/// requests still take effect one at a time in arrival order, without a hop to another task.
#[derive(Clone)]
struct Hub {
    inner: Arc<HubInner>,
}

struct HubInner {
    rti: InProcessRti,
    peers: std::sync::Mutex<BTreeMap<ConnId, Peer>>,
}

impl Hub {
    fn send(&self, ev: Event) -> Result<(), ()> {
        self.process(Some(ev));
        Ok(())
    }

    /// Applies `ev`, then sends every callback the core queued for a remote federate.
    fn process(&self, ev: Option<Event>) {
        let Ok(mut guard) = self.inner.rti.lock_core() else {
            tracing::error!("in-process RTI lock poisoned; the server cannot serve");
            return;
        };
        let Ok(mut peers) = self.inner.peers.lock() else {
            tracing::error!("server connection table lock poisoned");
            return;
        };
        let core = &mut *guard;
        if let Some(ev) = ev {
            handle_event(core, &mut peers, ev);
        }
        for conn in core.take_dirty() {
            let Some(peer) = peers.get_mut(&conn) else { continue };
            while let Some(cb) = core.pop_callback(conn) {
                let frame = pb::ServerFrame {
                    body: Some(pb::server_frame::Body::Callback(wire::callback_to_pb(cb))),
                };
                encode_frame(&frame, &mut peer.out);
            }
        }
        drop(guard);
        self.inner.rti.notify_local();
        for peer in peers.values_mut() {
            if !peer.out.is_empty() {
                // Keep a buffer of the same size for the next round: no regrowth by doubling.
                let fresh = Vec::with_capacity(peer.out.len());
                peer.writer.send(std::mem::replace(&mut peer.out, fresh));
            }
        }
    }
}

fn handle_event(core: &mut Core, peers: &mut BTreeMap<ConnId, Peer>, ev: Event) {
    match ev {
        Event::Open { writer, kill, reply } => {
            let conn = core.connect();
            peers.insert(conn, Peer { writer, kill: Some(kill), out: Vec::new(), pipelined: 0 });
            if reply.send(conn).is_err() {
                core.disconnect(conn);
                peers.remove(&conn);
            }
        }
        Event::Close(conn, reason) => {
            if peers.remove(&conn).is_some() {
                tracing::info!(conn = conn.0, %reason, "RTI connection closed; resigning its federate");
                core.disconnect(conn);
            }
        }
        Event::Frames(conn, frames) => {
            for item in frames {
                if !peers.contains_key(&conn) {
                    return;
                }
                let (id, result) = match item {
                    Inbound::Request(id, req) => (id, core.handle(conn, req)),
                    Inbound::Failed(id, e) => (id, Err(e)),
                    Inbound::Malformed(reason) => {
                        tracing::warn!(conn = conn.0, %reason, "protocol error; closing the connection");
                        if let Some(mut p) = peers.remove(&conn) {
                            if !p.out.is_empty() {
                                p.writer.send(std::mem::take(&mut p.out));
                            }
                            if let Some(k) = p.kill.take() {
                                let _ = k.send(());
                            }
                        }
                        core.disconnect(conn);
                        return;
                    }
                };
                let mut pipelined_seq = 0;
                if id == 0
                    && let Some(p) = peers.get_mut(&conn)
                {
                    p.pipelined += 1;
                    pipelined_seq = p.pipelined;
                }
                if id == 0 && result.is_ok() {
                    continue;
                }
                let result = match result {
                    Ok(r) => wire::reply_to_pb(r),
                    Err(e) => pb::response::Result::Error(wire::error_to_pb(&e)),
                };
                if let Some(p) = peers.get_mut(&conn) {
                    // Callbacks queued before this reply must go out first.
                    while let Some(cb) = core.pop_callback(conn) {
                        let frame = pb::ServerFrame {
                            body: Some(pb::server_frame::Body::Callback(wire::callback_to_pb(cb))),
                        };
                        encode_frame(&frame, &mut p.out);
                    }
                    let frame = pb::ServerFrame {
                        body: Some(pb::server_frame::Body::Response(pb::Response {
                            id,
                            result: Some(result),
                            pipelined_seq,
                        })),
                    };
                    encode_frame(&frame, &mut p.out);
                }
            }
        }
    }
}

/// A server running on its own thread; dropping it (or [`ServerHandle::shutdown`]) stops it.
#[derive(Debug)]
pub struct ServerHandle {
    addr: SocketAddr,
    stop: Option<oneshot::Sender<()>>,
    thread: Option<JoinHandle<()>>,
}

impl ServerHandle {
    /// The bound address (useful after binding port 0).
    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }

    /// The endpoint federates connect to.
    pub fn endpoint(&self) -> Endpoint {
        Endpoint::Tcp(self.addr.to_string())
    }

    /// Stops the server and waits for its thread.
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

impl Drop for ServerHandle {
    fn drop(&mut self) {
        self.stop_now();
    }
}

/// Binds `addr` (e.g. `127.0.0.1:0`) and serves on a background thread.
pub fn spawn_server(addr: &str) -> Result<ServerHandle, RtiError> {
    spawn_server_with(addr, ServerConfig::default())
}

/// As [`spawn_server`] with explicit settings.
pub fn spawn_server_with(addr: &str, config: ServerConfig) -> Result<ServerHandle, RtiError> {
    spawn_server_for(addr, config, InProcessRti::new())
}

/// Serves an existing in-process RTI over TCP too (mixed local and remote federates).
pub fn spawn_server_for(
    addr: &str,
    config: ServerConfig,
    rti: InProcessRti,
) -> Result<ServerHandle, RtiError> {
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
    let thread = std::thread::Builder::new()
        .name("cb3a-rti-server".into())
        .spawn(move || {
            rt.block_on(async move {
                let listener = match TcpListener::from_std(std_listener) {
                    Ok(l) => l,
                    Err(e) => {
                        tracing::error!(error = %e, "RTI listener");
                        return;
                    }
                };
                tokio::select! {
                    r = serve_rti(listener, config, rti) => if let Err(e) = r { tracing::error!(error = %e, "RTI server stopped") },
                    _ = stop_rx => {}
                }
            });
        })
        .map_err(|e| RtiError::RTIinternalError(format!("spawning the server thread: {e}")))?;
    Ok(ServerHandle { addr: local, stop: Some(stop_tx), thread: Some(thread) })
}

/// Serves on `addr` on the calling thread until the process ends (`cb3a rti --listen ADDR`).
pub fn run_server(addr: &str, config: ServerConfig) -> Result<(), RtiError> {
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(|e| RtiError::RTIinternalError(format!("tokio runtime: {e}")))?;
    rt.block_on(async move {
        let listener = TcpListener::bind(addr)
            .await
            .map_err(|e| RtiError::ConnectionFailed { reason: format!("bind {addr}: {e}") })?;
        if let Ok(a) = listener.local_addr() {
            tracing::info!(addr = %a, "RTI listening");
        }
        serve(listener, config).await
    })
}
