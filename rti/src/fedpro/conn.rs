//! One Federate Protocol connection: its opening message (a new session or a resume),
//! then its messages read in batches under the server's
//! [`ServerLimits`](crate::server::ServerLimits) (read deadlines, the shared budget for
//! partial messages), and the outlet its session's bytes leave through.

use std::io::ErrorKind;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use prost::bytes::Bytes;
use tokio::io::AsyncReadExt;
use tokio::net::TcpStream;
use tokio::net::tcp::{OwnedReadHalf, OwnedWriteHalf};
use tokio::sync::{mpsc, oneshot};

use super::dispatch;
use super::encoding::TimeImpl;
use super::header::{Header, MessageReader};
use super::server::{Hub, Link, Slot, end_session};
use super::session::{self, Opening, PROTOCOL_VERSION, Session};
use crate::server::{FrameBudget, ReadDeadlines};

/// Bytes for one connection: straight into the socket while nothing waits, else queued
/// for a writer task (a hop saved on every round trip). The session is ended by the
/// server once more than `ServerLimits::send_queue_bytes` wait here.
pub(super) struct Outlet {
    socket: Arc<OwnedWriteHalf>,
    queue: mpsc::UnboundedSender<Vec<u8>>,
    queued: Arc<AtomicUsize>,
}

impl Outlet {
    /// An outlet and its writer task. Once the outlet is dropped (its session ended or
    /// moved to another connection), the writer gives up on bytes the peer does not take
    /// within `stall`, so a federate that stopped reading cannot hold them.
    pub(super) fn new(socket: OwnedWriteHalf, stall: Duration) -> Outlet {
        let (tx, rx) = mpsc::unbounded_channel();
        let socket = Arc::new(socket);
        let queued = Arc::new(AtomicUsize::new(0));
        tokio::spawn(write_queued(socket.clone(), rx, queued.clone(), stall));
        Outlet { socket, queue: tx, queued }
    }

    /// Sends and empties `buf` (keeping its capacity when the socket takes it all).
    pub(super) fn send(&self, buf: &mut Vec<u8>) {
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
                Err(e) if e.kind() == ErrorKind::WouldBlock => {}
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

    /// Bytes handed over and not yet taken by the peer.
    pub(super) fn unsent(&self) -> usize {
        self.queued.load(Ordering::Acquire)
    }
}

async fn write_queued(
    wr: Arc<OwnedWriteHalf>,
    mut rx: mpsc::UnboundedReceiver<Vec<u8>>,
    queued: Arc<AtomicUsize>,
    stall: Duration,
) {
    while let Some(buf) = rx.recv().await {
        let mut off = 0;
        while off < buf.len() {
            match tokio::time::timeout(stall, wr.writable()).await {
                Ok(Ok(())) => {}
                Ok(Err(_)) => return,
                // Still the session's outlet: its bound is watched by the server.
                Err(_) if !rx.is_closed() => continue,
                Err(_) => {
                    tracing::warn!(?stall, "Federate Protocol peer took no bytes; giving up on it");
                    return;
                }
            }
            match wr.try_write(buf.get(off..).unwrap_or(&[])) {
                Ok(n) => off += n,
                Err(e) if e.kind() == ErrorKind::WouldBlock => {}
                Err(_) => return,
            }
        }
        queued.fetch_sub(buf.len(), Ordering::AcqRel);
    }
}

/// Most messages applied under one lock: a long burst still lets the other sessions in.
const MAX_BATCH: usize = 1024;
/// Bytes taken from the socket per read.
const CHUNK: usize = 64 * 1024;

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

/// The reading side of a connection under the server's limits.
struct Inbox {
    rd: OwnedReadHalf,
    reader: MessageReader,
    chunk: Vec<u8>,
    charge: crate::server::FrameCharge,
    deadlines: ReadDeadlines,
}

impl Inbox {
    /// Reads once into the message reader; false at end of stream. Partial messages are
    /// charged to the shared budget.
    async fn read(&mut self) -> Result<bool, String> {
        let n = self.rd.read(&mut self.chunk).await.map_err(|e| e.to_string())?;
        if n == 0 {
            return Ok(false);
        }
        let now = Instant::now();
        self.deadlines.received(now);
        self.reader.push(self.chunk.get(..n).unwrap_or(&[]));
        Ok(true)
    }

    /// After taking messages: what is left is a partial message; charge it, give memory
    /// back, and say whether one just began (its deadline must be armed).
    fn settle(&mut self) -> Result<bool, String> {
        let pending = self.reader.buffered();
        self.charge.set(pending).map_err(|e| e.to_string())?;
        self.reader.release_if_empty();
        Ok(self.deadlines.partial(pending > 0, Instant::now()))
    }

    /// The next message of the opening, within `timeout`.
    async fn first(&mut self, timeout: Duration) -> Result<(Header, Bytes), String> {
        let wait = async {
            loop {
                if let Some(m) = self.reader.next_message().map_err(|e| e.to_string())? {
                    return Ok(m);
                }
                self.settle()?;
                if !self.read().await? {
                    return Err("closed before opening a session".to_string());
                }
            }
        };
        tokio::time::timeout(timeout, wait)
            .await
            .map_err(|_| "no NEW_SESSION or RESUME_REQUEST within the handshake timeout".to_string())?
    }
}

/// Serves one accepted connection until it closes or its session ends.
pub(super) async fn connection(stream: TcpStream, hub: Arc<Hub>, budget: FrameBudget) -> Result<(), String> {
    let limits = &hub.config.limits;
    // Over TLS the session runs on the plain end of a relay (`crate::tls`), so every limit
    // below applies to it unchanged.
    let stream = match &hub.config.tls {
        None => stream,
        Some(tls) => tls.terminate(stream, limits.handshake_timeout, limits.write_stall_timeout, &[]).await?,
    };
    stream.set_nodelay(true).map_err(|e| format!("TCP_NODELAY: {e}"))?;
    let (rd, wr) = stream.into_split();
    let mut inbox = Inbox {
        rd,
        reader: MessageReader::new(limits.max_frame),
        chunk: vec![0u8; CHUNK],
        charge: budget.charge(),
        deadlines: ReadDeadlines::new(limits, Instant::now()),
    };
    let first = inbox.first(limits.handshake_timeout).await?;
    let (kill_tx, kill_rx) = oneshot::channel();
    let (id, generation) = open(&hub, first, wr, kill_tx)?;
    let result = serve_session(&hub, id, &mut inbox, kill_rx).await;
    if let Err(reason) = &result
        && reason.starts_with(ENDING)
        && let Ok((mut core, mut state)) = hub.lock()
    {
        end_session(&mut core, &mut state, id, reason);
    }
    hub.detach(id, generation);
    result
}

/// Errors that end the session, not only this connection (a bad header, a timeout).
const ENDING: &str = "ends the session: ";

async fn serve_session(
    hub: &Hub,
    id: u64,
    inbox: &mut Inbox,
    mut kill: oneshot::Receiver<()>,
) -> Result<(), String> {
    let timer = tokio::time::sleep_until(inbox.deadlines.next_check(Instant::now()).into());
    tokio::pin!(timer);
    loop {
        match inbox.reader.next_message() {
            Ok(Some(first)) => {
                let batch = take_batch(first, &mut inbox.reader);
                dispatch::on_messages(hub, id, batch).await?;
                continue;
            }
            Ok(None) => {}
            Err(e) => return Err(format!("{ENDING}{e}")),
        }
        if inbox.settle().map_err(|e| format!("{ENDING}{e}"))? {
            let at = inbox.deadlines.next_check(Instant::now());
            if at < timer.deadline().into_std() {
                timer.as_mut().reset(at.into());
            }
        }
        tokio::select! {
            r = inbox.read() => {
                if !r? {
                    return Err("connection closed without TERMINATE_SESSION".to_string());
                }
            }
            _ = &mut kill => return Ok(()),
            () = &mut timer => {
                let now = Instant::now();
                // A session that connected to the RTI is timed by its heartbeats
                // (the session timeout); one that never did, by the idle timeout.
                let connected = hub.is_connected(id);
                inbox.deadlines.expired(connected, now).map_err(|e| format!("{ENDING}{e}"))?;
                timer.as_mut().reset(inbox.deadlines.next_check(now).into());
            }
        }
    }
}

/// Starts or resumes the session the first message asks for, on this connection.
fn open(
    hub: &Hub,
    (header, payload): (Header, Bytes),
    wr: OwnedWriteHalf,
    kill: oneshot::Sender<()>,
) -> Result<(u64, u64), String> {
    let limits = &hub.config.limits;
    let opening = session::opening(&header, &payload).map_err(|e| format!("first message: {e}"))?;
    match opening {
        Opening::New { version } if version != PROTOCOL_VERSION => {
            let mut buf = Vec::new();
            session::refuse_new_session(session::new_session_status::UNSUPPORTED_PROTOCOL_VERSION, &mut buf);
            let _ = wr.try_write(&buf);
            Err(format!("protocol version {version} refused (this server speaks {PROTOCOL_VERSION})"))
        }
        Opening::New { .. } => {
            let mut state = hub.lock_state()?;
            if state.sessions.len() >= limits.max_connections {
                let mut buf = Vec::new();
                session::refuse_new_session(session::new_session_status::OUT_OF_RESOURCES, &mut buf);
                let _ = wr.try_write(&buf);
                return Err(format!(
                    "NEW_SESSION refused: {} sessions open (max_connections)",
                    state.sessions.len()
                ));
            }
            let id = state.new_session_id();
            state.generation += 1;
            let generation = state.generation;
            let mut out = Vec::new();
            let session = Session::start(id, hub.config.resume_buffer, &mut out);
            let outlet = Outlet::new(wr, limits.write_stall_timeout);
            outlet.send(&mut out);
            let slot = Slot {
                session,
                conn: None,
                time: TimeImpl::default(),
                link: Some(Link { generation, outlet, kill: Some(kill) }),
                heard: Instant::now(),
                out: Vec::new(),
            };
            state.sessions.insert(id, slot);
            tracing::info!(session = id, "Federate Protocol session started");
            Ok((id, generation))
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
            let outlet = Outlet::new(wr, limits.write_stall_timeout);
            outlet.send(&mut out);
            slot.heard = Instant::now();
            slot.link = Some(Link { generation, outlet, kill: Some(kill) });
            if status != session::resume_status::OK {
                let reason = format!("resume refused with status {status}: messages it needs are gone");
                end_session(&mut core, &mut state, session_id, &reason);
                return Err(reason);
            }
            tracing::info!(session = session_id, "Federate Protocol session resumed");
            hub.flush(&mut core, &mut state, Some(session_id));
            drop((core, state));
            hub.rti.notify_from_fedpro();
            Ok((session_id, generation))
        }
    }
}
