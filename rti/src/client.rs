//! The TCP client transport, driven entirely by the caller's thread: requests are written
//! from an explicit output buffer, and the socket is read only inside calls and evokes.
//! No reader thread means no extra thread wake-up on the round trip, and callbacks
//! queue in the kernel until the federate evokes them (the HLA "evoked" model).

use std::collections::VecDeque;
use std::io::{ErrorKind, Read, Write};
use std::net::{TcpStream, ToSocketAddrs};
use std::time::{Duration, Instant};

use crate::callback::Callback;
use crate::core::{Reply, Request};
use crate::error::RtiError;
use crate::tls::client::Transport;
use crate::wire::{self, FrameReader, PROTOCOL_VERSION, encode_frame, pb};

/// How long a blocking call waits for its response before giving up.
const CALL_TIMEOUT: Duration = Duration::from_secs(60);
/// Pipelined messages are pushed out once this many bytes are buffered.
const FLUSH_AT: usize = 64 * 1024;
/// Read timeout while waiting for a response (the call's own deadline is checked between).
const READ_SLICE: Duration = Duration::from_secs(1);
/// Service named in a late error whose request is no longer remembered.
const PIPELINED: &str = "update_attribute_values/send_interaction (pipelined)";
/// How many pipelined requests are remembered to name the one a late error belongs to.
const REMEMBERED: usize = 4096;

/// The socket's current read mode; switched only when it must change (each switch is a syscall).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    NonBlocking,
    Blocking(Duration),
}

#[derive(Debug)]
pub(crate) struct TcpLink {
    stream: Transport,
    mode: Mode,
    out: Vec<u8>,
    next_id: u64,
    reader: FrameReader,
    chunk: Vec<u8>,
    callbacks: VecDeque<Callback>,
    response: Option<pb::Response>,
    deferred: VecDeque<RtiError>,
    /// Pipelined requests sent so far on this connection, and the services of the last
    /// [`REMEMBERED`] of them by their count: a failure names its request by that count.
    pipelined: u64,
    recent: VecDeque<(u64, &'static str)>,
    closed: Option<String>,
    /// Protocol version of the server's `Welcome`, until `connect` takes it.
    welcome: Option<u32>,
}

fn failed(reason: impl Into<String>) -> RtiError {
    RtiError::ConnectionFailed { reason: reason.into() }
}

/// A TCP connection to the first address of `addr` that answers, with Nagle off: the
/// native and the Federate Protocol clients both start from it.
pub(crate) fn open_stream(addr: &str) -> Result<TcpStream, RtiError> {
    let addrs: Vec<_> =
        addr.to_socket_addrs().map_err(|e| failed(format!("cannot resolve {addr}: {e}")))?.collect();
    let mut last = format!("no address for {addr}");
    for a in addrs {
        match TcpStream::connect_timeout(&a, Duration::from_secs(10)) {
            Ok(stream) => {
                stream.set_nodelay(true).map_err(|e| failed(format!("TCP_NODELAY: {e}")))?;
                return Ok(stream);
            }
            Err(e) => last = format!("connect to {a}: {e}"),
        }
    }
    Err(failed(last))
}

impl TcpLink {
    /// Connects to `addr`, over TLS if `tls`, and says Hello.
    pub fn connect(addr: &str, tls: bool) -> Result<TcpLink, RtiError> {
        let stream = Transport::open(addr, tls)?;
        let mut link = TcpLink {
            stream,
            mode: Mode::Blocking(Duration::ZERO),

            out: Vec::with_capacity(FLUSH_AT * 2),
            next_id: 1,
            reader: FrameReader::new(wire::DEFAULT_MAX_FRAME),
            chunk: vec![0u8; 256 * 1024],
            callbacks: VecDeque::new(),
            response: None,
            deferred: VecDeque::new(),
            pipelined: 0,
            recent: VecDeque::new(),
            closed: None,
            welcome: None,
        };
        let hello = pb::ClientFrame {
            id: 0,
            body: Some(pb::client_frame::Body::Hello(pb::Hello {
                protocol_version: PROTOCOL_VERSION,
                client_name: format!("cb3a-rti {}", env!("CARGO_PKG_VERSION")),
                secret: crate::secret::client_secret(),
            })),
        };
        encode_frame(&hello, &mut link.out);
        link.flush()?;
        let deadline = Instant::now() + Duration::from_secs(10);
        while link.welcome.is_none() {
            if Instant::now() >= deadline {
                return Err(failed("no Welcome from the server within 10 s"));
            }
            link.read_some(READ_SLICE)?;
        }
        match link.welcome.take() {
            Some(v) if v == PROTOCOL_VERSION => Ok(link),
            v => Err(failed(format!("server speaks protocol {v:?}"))),
        }
    }

    fn set_mode(&mut self, mode: Mode) -> Result<(), RtiError> {
        if self.mode == mode {
            return Ok(());
        }
        let r = match mode {
            Mode::NonBlocking => self.stream.set_nonblocking(true),
            Mode::Blocking(d) => self
                .stream
                .set_nonblocking(false)
                .and_then(|()| self.stream.set_read_timeout(Some(d.max(Duration::from_micros(1))))),
        };
        r.map_err(|e| failed(format!("socket mode: {e}")))?;
        self.mode = mode;
        Ok(())
    }

    /// Reads what is available, waiting up to `wait` (zero: do not wait). False if nothing came.
    fn read_some(&mut self, wait: Duration) -> Result<bool, RtiError> {
        if let Some(reason) = &self.closed {
            return Err(failed(format!("connection lost: {reason}")));
        }
        if wait.is_zero() {
            self.set_mode(Mode::NonBlocking)?;
        } else {
            // Waits are rounded up to a power of two milliseconds so that shrinking
            // remainders of one deadline reuse the socket setting (each change is a syscall).
            let ms = u64::try_from(wait.as_millis()).unwrap_or(u64::MAX).max(1).next_power_of_two();
            self.set_mode(Mode::Blocking(Duration::from_millis(ms)))?;
        }
        match self.stream.read(&mut self.chunk) {
            Ok(0) => {
                self.closed = Some("closed by the RTI".into());
                Err(failed("connection lost: closed by the RTI"))
            }
            Ok(n) => {
                self.reader.push(self.chunk.get(..n).unwrap_or(&[]));
                self.decode()?;
                Ok(true)
            }
            Err(e)
                if matches!(
                    e.kind(),
                    ErrorKind::WouldBlock | ErrorKind::TimedOut | ErrorKind::Interrupted
                ) =>
            {
                Ok(false)
            }
            Err(e) => {
                self.closed = Some(e.to_string());
                Err(failed(format!("connection lost: {e}")))
            }
        }
    }

    /// Files every complete frame: callbacks queue, responses are kept, late errors deferred.
    fn decode(&mut self) -> Result<(), RtiError> {
        loop {
            let frame = match self.reader.next::<pb::ServerFrame>() {
                Ok(Some(f)) => f,
                Ok(None) => return Ok(()),
                Err(e) => {
                    self.closed = Some(e.to_string());
                    return Err(failed(format!("bad frame from the RTI: {e}")));
                }
            };
            match frame.body {
                Some(pb::server_frame::Body::Callback(cb)) => match wire::callback_from_pb(cb) {
                    Some(cb) => self.callbacks.push_back(cb),
                    None => return Err(failed("callback frame without a body")),
                },
                Some(pb::server_frame::Body::Response(r)) if r.id == 0 => {
                    if let Some(pb::response::Result::Error(e)) = r.result {
                        let service = self.service_of(r.pipelined_seq);
                        self.deferred.push_back(wire::error_from_pb(e, service));
                    }
                }
                Some(pb::server_frame::Body::Response(r)) => self.response = Some(r),
                Some(pb::server_frame::Body::Welcome(w)) if self.welcome.is_none() && self.next_id == 1 => {
                    self.welcome = Some(w.protocol_version);
                }
                Some(pb::server_frame::Body::Refused(r)) => {
                    self.closed = Some(r.reason.clone());
                    return Err(failed(format!("refused: {}", r.reason)));
                }
                _ => return Err(failed("unexpected frame from the RTI")),
            }
        }
    }

    /// The service of the `seq`-th pipelined request, if still remembered.
    fn service_of(&self, seq: u64) -> &'static str {
        let found = self.recent.binary_search_by_key(&seq, |(n, _)| *n).ok();
        found.and_then(|i| self.recent.get(i)).map_or(PIPELINED, |(_, s)| *s)
    }

    fn take_deferred(&mut self) -> Result<(), RtiError> {
        match self.deferred.pop_front() {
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
        // Writes block: a full socket buffer drains because the server reads independently.
        // Any blocking read timeout will do (it does not affect writes).
        if self.mode == Mode::NonBlocking {
            self.set_mode(Mode::Blocking(READ_SLICE))?;
        }
        let r = self.stream.write_all(&self.out);
        self.out.clear();
        r.map_err(|e| failed(format!("sending to the RTI: {e}")))
    }

    /// A request with a response; waits for it, queueing callbacks that arrive first.
    pub fn call(&mut self, req: Request) -> Result<Reply, RtiError> {
        self.take_deferred()?;
        let service = req.service();
        let id = self.next_id;
        self.next_id += 1;
        self.push(id, req)?;
        self.flush()?;
        let deadline = Instant::now() + CALL_TIMEOUT;
        let resp = loop {
            if let Some(r) = self.response.take() {
                if r.id == id {
                    break r;
                }
                continue;
            }
            let now = Instant::now();
            if now >= deadline {
                return Err(RtiError::RTIinternalError(format!(
                    "no response to {service} within {CALL_TIMEOUT:?}"
                )));
            }
            self.read_some(READ_SLICE)?;
        };
        match resp.result {
            Some(pb::response::Result::Error(e)) => Err(wire::error_from_pb(e, service)),
            Some(r) => wire::reply_from_pb(r).ok_or_else(|| RtiError::RTIinternalError("empty reply".into())),
            None => Err(RtiError::RTIinternalError(format!("response to {service} without a result"))),
        }
    }

    /// A pipelined request: buffered, no response unless it fails.
    pub fn cast(&mut self, req: Request) -> Result<(), RtiError> {
        self.take_deferred()?;
        self.pipelined += 1;
        if self.recent.len() == REMEMBERED {
            self.recent.pop_front();
        }
        self.recent.push_back((self.pipelined, req.service()));
        self.push(0, req)?;
        if self.out.len() >= FLUSH_AT {
            self.flush()?;
        }
        Ok(())
    }

    pub fn fetch(&mut self, into: &mut VecDeque<Callback>, max_wait: Duration) -> Result<(), RtiError> {
        self.flush()?;
        self.take_deferred()?;
        if self.callbacks.is_empty() {
            if max_wait.is_zero() {
                // Take whatever is already in the kernel buffer without waiting.
                while self.read_some(Duration::ZERO)? {}
            } else {
                // A blocking read returns at once when data is there: no mode switch needed.
                let deadline = Instant::now() + max_wait;
                let mut slice = max_wait;
                while self.callbacks.is_empty() && !slice.is_zero() {
                    self.take_deferred()?;
                    self.read_some(slice)?;
                    slice = deadline.saturating_duration_since(Instant::now());
                }
            }
        }
        self.take_deferred()?;
        if into.is_empty() {
            std::mem::swap(&mut self.callbacks, into);
        } else {
            into.extend(self.callbacks.drain(..));
        }
        Ok(())
    }

    pub fn disconnect(&mut self) {
        let _ = self.flush();
        self.stream.shutdown();
        self.closed = Some("disconnected".into());
    }
}
