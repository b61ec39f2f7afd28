//! The TCP client transport: a blocking writer with an explicit output buffer, and a
//! reader thread that files responses by correlation id and queues callbacks.

use std::collections::{BTreeMap, VecDeque};
use std::io::{Read, Write};
use std::net::{Shutdown, TcpStream, ToSocketAddrs};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crate::callback::Callback;
use crate::core::{Reply, Request};
use crate::error::RtiError;
use crate::wire::{self, FrameReader, PROTOCOL_VERSION, encode_frame, pb};

/// How long a blocking call waits for its response before giving up.
const CALL_TIMEOUT: Duration = Duration::from_secs(60);
/// Pipelined messages are pushed out once this many bytes are buffered.
const FLUSH_AT: usize = 64 * 1024;
/// Service named in errors of pipelined requests reported late.
const PIPELINED: &str = "update_attribute_values/send_interaction (pipelined)";

#[derive(Debug, Default)]
struct Inbox {
    callbacks: VecDeque<Callback>,
    responses: BTreeMap<u64, pb::Response>,
    deferred: VecDeque<RtiError>,
    closed: Option<String>,
}

#[derive(Debug, Default)]
struct Shared {
    inbox: Mutex<Inbox>,
    ready: Condvar,
}

impl Shared {
    fn lock(&self) -> Result<MutexGuard<'_, Inbox>, RtiError> {
        self.inbox.lock().map_err(|_| RtiError::RTIinternalError("client inbox lock poisoned".into()))
    }
}

#[derive(Debug)]
pub(crate) struct TcpLink {
    stream: TcpStream,
    out: Vec<u8>,
    next_id: u64,
    shared: Arc<Shared>,
    reader: Option<JoinHandle<()>>,
}

fn failed(reason: impl Into<String>) -> RtiError {
    RtiError::ConnectionFailed { reason: reason.into() }
}

impl TcpLink {
    pub fn connect(addr: &str) -> Result<TcpLink, RtiError> {
        let addrs: Vec<_> =
            addr.to_socket_addrs().map_err(|e| failed(format!("cannot resolve {addr}: {e}")))?.collect();
        let mut last = format!("no address for {addr}");
        let mut stream = None;
        for a in addrs {
            match TcpStream::connect_timeout(&a, Duration::from_secs(10)) {
                Ok(s) => {
                    stream = Some(s);
                    break;
                }
                Err(e) => last = format!("connect to {a}: {e}"),
            }
        }
        let mut stream = stream.ok_or_else(|| failed(last))?;
        stream.set_nodelay(true).map_err(|e| failed(format!("TCP_NODELAY: {e}")))?;
        let mut buf = Vec::new();
        let hello = pb::ClientFrame {
            id: 0,
            body: Some(pb::client_frame::Body::Hello(pb::Hello {
                protocol_version: PROTOCOL_VERSION,
                client_name: format!("cb3a-rti {}", env!("CARGO_PKG_VERSION")),
            })),
        };
        encode_frame(&hello, &mut buf);
        stream.write_all(&buf).map_err(|e| failed(format!("sending Hello: {e}")))?;
        stream.set_read_timeout(Some(Duration::from_secs(10))).map_err(|e| failed(e.to_string()))?;
        let mut reader = FrameReader::new(wire::DEFAULT_MAX_FRAME);
        let mut chunk = [0u8; 4096];
        let welcome = loop {
            if let Some(frame) = reader.next::<pb::ServerFrame>().map_err(|e| failed(e.to_string()))? {
                break frame;
            }
            let n = stream.read(&mut chunk).map_err(|e| failed(format!("waiting for Welcome: {e}")))?;
            if n == 0 {
                return Err(failed("server closed the connection during the handshake"));
            }
            reader.push(chunk.get(..n).unwrap_or(&[]));
        };
        match welcome.body {
            Some(pb::server_frame::Body::Welcome(w)) if w.protocol_version == PROTOCOL_VERSION => {}
            Some(pb::server_frame::Body::Welcome(w)) => {
                return Err(failed(format!("server speaks protocol {}", w.protocol_version)));
            }
            Some(pb::server_frame::Body::Refused(r)) => return Err(failed(format!("refused: {}", r.reason))),
            _ => return Err(failed("server did not answer Hello with Welcome")),
        }
        stream.set_read_timeout(None).map_err(|e| failed(e.to_string()))?;
        let shared = Arc::new(Shared::default());
        let read_half = stream.try_clone().map_err(|e| failed(e.to_string()))?;
        let sh = shared.clone();
        let thread = std::thread::Builder::new()
            .name("cb3a-rti-client".into())
            .spawn(move || read_loop(read_half, reader, &sh))
            .map_err(|e| failed(format!("spawning the reader thread: {e}")))?;
        Ok(TcpLink {
            stream,
            out: Vec::with_capacity(FLUSH_AT * 2),
            next_id: 1,
            shared,
            reader: Some(thread),
        })
    }

    fn take_deferred(&self) -> Result<(), RtiError> {
        let mut inbox = self.shared.lock()?;
        match inbox.deferred.pop_front() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    fn push(&mut self, id: u64, req: Request) -> Result<(), RtiError> {
        let body = wire::request_to_pb(req)?;
        encode_frame(&pb::ClientFrame { id, body: Some(body) }, &mut self.out);
        Ok(())
    }

    pub fn flush(&mut self) -> Result<(), RtiError> {
        if self.out.is_empty() {
            return Ok(());
        }
        let r = self.stream.write_all(&self.out);
        self.out.clear();
        r.map_err(|e| failed(format!("sending to the RTI: {e}")))
    }

    /// A request with a response; waits for it.
    pub fn call(&mut self, req: Request) -> Result<Reply, RtiError> {
        self.take_deferred()?;
        let service = req.service();
        let id = self.next_id;
        self.next_id += 1;
        self.push(id, req)?;
        self.flush()?;
        let deadline = Instant::now() + CALL_TIMEOUT;
        let mut inbox = self.shared.lock()?;
        let resp = loop {
            if let Some(r) = inbox.responses.remove(&id) {
                break r;
            }
            if let Some(reason) = &inbox.closed {
                return Err(failed(format!("connection lost: {reason}")));
            }
            let now = Instant::now();
            if now >= deadline {
                return Err(RtiError::RTIinternalError(format!(
                    "no response to {service} within {CALL_TIMEOUT:?}"
                )));
            }
            inbox = match self.shared.ready.wait_timeout(inbox, deadline - now) {
                Ok((g, _)) => g,
                Err(_) => return Err(RtiError::RTIinternalError("client inbox lock poisoned".into())),
            };
        };
        drop(inbox);
        match resp.result {
            Some(pb::response::Result::Error(e)) => Err(wire::error_from_pb(e, service)),
            Some(r) => wire::reply_from_pb(r).ok_or_else(|| RtiError::RTIinternalError("empty reply".into())),
            None => Err(RtiError::RTIinternalError(format!("response to {service} without a result"))),
        }
    }

    /// A pipelined request: buffered, no response unless it fails.
    pub fn cast(&mut self, req: Request) -> Result<(), RtiError> {
        self.take_deferred()?;
        self.push(0, req)?;
        if self.out.len() >= FLUSH_AT {
            self.flush()?;
        }
        Ok(())
    }

    pub fn fetch(&mut self, into: &mut VecDeque<Callback>, max_wait: Duration) -> Result<(), RtiError> {
        self.flush()?;
        let deadline = Instant::now() + max_wait;
        let mut inbox = self.shared.lock()?;
        loop {
            if let Some(e) = inbox.deferred.pop_front() {
                return Err(e);
            }
            if !inbox.callbacks.is_empty() {
                if into.is_empty() {
                    std::mem::swap(&mut inbox.callbacks, into);
                } else {
                    into.extend(inbox.callbacks.drain(..));
                }
                return Ok(());
            }
            if let Some(reason) = &inbox.closed {
                return Err(failed(format!("connection lost: {reason}")));
            }
            let now = Instant::now();
            if now >= deadline {
                return Ok(());
            }
            inbox = match self.shared.ready.wait_timeout(inbox, deadline - now) {
                Ok((g, _)) => g,
                Err(_) => return Err(RtiError::RTIinternalError("client inbox lock poisoned".into())),
            };
        }
    }

    pub fn disconnect(&mut self) {
        let _ = self.flush();
        let _ = self.stream.shutdown(Shutdown::Both);
        if let Some(t) = self.reader.take() {
            let _ = t.join();
        }
    }
}

fn read_loop(mut stream: TcpStream, mut reader: FrameReader, shared: &Shared) {
    let mut chunk = vec![0u8; 256 * 1024];
    let mut callbacks = Vec::new();
    let mut responses = Vec::new();
    let reason = 'outer: loop {
        loop {
            match reader.next::<pb::ServerFrame>() {
                Ok(Some(frame)) => match frame.body {
                    Some(pb::server_frame::Body::Callback(cb)) => match wire::callback_from_pb(cb) {
                        Some(cb) => callbacks.push(cb),
                        None => break 'outer "callback frame without a body".to_string(),
                    },
                    Some(pb::server_frame::Body::Response(r)) => responses.push(r),
                    Some(pb::server_frame::Body::Refused(r)) => {
                        break 'outer format!("refused: {}", r.reason);
                    }
                    _ => break 'outer "unexpected frame from the server".to_string(),
                },
                Ok(None) => break,
                Err(e) => break 'outer e.to_string(),
            }
        }
        if !callbacks.is_empty() || !responses.is_empty() {
            let Ok(mut inbox) = shared.inbox.lock() else { return };
            inbox.callbacks.extend(callbacks.drain(..));
            for r in responses.drain(..) {
                if r.id == 0 {
                    if let Some(pb::response::Result::Error(e)) = r.result {
                        inbox.deferred.push_back(wire::error_from_pb(e, PIPELINED));
                    }
                } else {
                    inbox.responses.insert(r.id, r);
                }
            }
            drop(inbox);
            shared.ready.notify_all();
        }
        match stream.read(&mut chunk) {
            Ok(0) => break "closed by the RTI".to_string(),
            Ok(n) => reader.push(chunk.get(..n).unwrap_or(&[])),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => break e.to_string(),
        }
    };
    if let Ok(mut inbox) = shared.inbox.lock() {
        inbox.closed = Some(reason);
    }
    shared.ready.notify_all();
}
