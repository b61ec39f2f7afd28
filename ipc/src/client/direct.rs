//! Direct mode on the client side, what the C library does when central (`central -c`, or
//! ours with `--direct`) says `direct = 1` in the newModuleConnect reply:
//!
//! - the module listens on a port of its own, the first free one from 8000 on every
//!   interface, and on the Unix socket `/tmp/x_ipc/<port>`, as the C library does, and
//!   reports the port with `x_ipc_directResMsg {int port, string module}`;
//! - a publisher reaches a subscriber whose reported host is this machine's name through
//!   that Unix socket (TCP if it cannot), any other over TCP;
//! - publishers connect to it and write plain frames: class 15, intent = this module's
//!   handler id, no class data, the VARCONTENT body. No acknowledgement goes back;
//! - to publish a message whose id central reports negated, the module asks
//!   `x_ipc_directMsgQuery` for its handlers (host, port, handler id), registers a handler
//!   for `V_watch_<name>` to hear when that list changes, and writes to each handler. If
//!   some handler cannot be reached that way (no port: a module that does not listen; or
//!   a failed connection), the message goes to central under the negated id instead and
//!   central delivers it to every handler.
//!
//! - queries go the same way: class 3 to the responder's port, whose reply (class 11,
//!   intent -4, our msgRef) comes back on that connection; a query that reaches us on a
//!   publisher's connection is answered there.
//!
//! A subscriber that dies costs its publishers only that peer: the failed write is
//! logged, the peer is dropped, and central's next `V_watch_` list confirms it left.

use std::collections::VecDeque;

use foldhash::{HashMap, HashMapExt};
use std::io::{ErrorKind, Read, Write};
use std::net::{Ipv4Addr, SocketAddr};
use std::time::Duration;

use mio::net::{TcpListener, UnixListener};
use mio::{Events, Interest, Poll, Token};
use tracing::{debug, info, warn};

use crate::error::IpcError;
use crate::sockets::{PolledStream, SocketFile, Stream};
use crate::value::Value;
use crate::wire::{Frame, FrameDecoder, class};

/// Frames read from publishers and not yet handled beyond which reading pauses (the rest
/// waits in the kernel, and TCP slows the publishers): bounded memory however fast they
/// write (this many frames, plus at most two largest frames' bytes per publisher).
/// `listen` drains again before it waits, so nothing is left behind.
const MAX_WAITING_FRAMES: usize = 4096;

const LISTENER: Token = Token(0);
const CENTRAL: Token = Token(1);
const UNIX_LISTENER: Token = Token(2);
const FIRST_PEER: usize = 3;
/// Where the C library starts looking for a free port to listen on.
const FIRST_DIRECT_PORT: u16 = 8000;

/// One handler of a message, as directMsgQuery and `V_watch_` report it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Handler {
    pub handler_id: i32,
    /// -1: the module does not listen; it gets the message through central.
    pub port: i32,
    pub host: String,
    pub module: String,
}

/// Decodes a `DIRECT_INFO_FORMAT` value (the directMsgQuery reply or a `V_watch_` body).
pub(super) fn handler_list(v: &Value) -> Vec<Handler> {
    let Value::Struct(fs) = v else { return Vec::new() };
    let Some(Value::Array(items)) = fs.get(1) else { return Vec::new() };
    items
        .iter()
        .filter_map(|h| match h {
            Value::Struct(hf) => match &hf[..] {
                [Value::Int(hid), _, _, Value::Int(port), Value::String(host), Value::String(module)] => {
                    Some(Handler {
                        handler_id: i32::try_from(*hid).ok()?,
                        port: i32::try_from(*port).unwrap_or(-1),
                        host: host.clone(),
                        module: module.clone(),
                    })
                }
                _ => None,
            },
            _ => None,
        })
        .collect()
}

/// What this module knows about one message it publishes directly.
#[derive(Debug)]
struct Route {
    handlers: Vec<Handler>,
}

/// An outgoing connection to a subscriber, keyed by its host and port.
#[derive(Debug)]
enum Peer {
    Connected(Stream),
    /// Connecting or writing failed; not retried until central's list names it again.
    Failed,
}

/// A publisher connected to us.
struct Inbound {
    stream: PolledStream,
    /// The publisher's address, or "unix", for logs.
    addr: String,
    decoder: FrameDecoder,
}

/// Direct-mode state of a [`super::Module`].
pub(super) struct Direct {
    poll: Poll,
    events: Events,
    listener: TcpListener,
    /// `/tmp/x_ipc/<port>` and its file (removed with this), unless it could not be bound.
    unix: Option<(UnixListener, SocketFile)>,
    port: u16,
    /// A second handle on the connection to central, kept only so `poll` watches it.
    _central: PolledStream,
    inbound: HashMap<Token, Inbound>,
    next_token: usize,
    /// Frames from publishers (and direct askers), with the connection each came on,
    /// waiting for `listen` to handle them.
    pub frames: VecDeque<(Frame, usize)>,
    routes: HashMap<String, Route>,
    peers: HashMap<(String, i32), Peer>,
    /// Handler ids of this module's subscriptions: what a publisher's frame may name.
    pub accepted: Vec<i32>,
    max_section: usize,
    io_timeout: Duration,
    read_buf: Vec<u8>,
}

impl std::fmt::Debug for Direct {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Direct").field("port", &self.port).field("routes", &self.routes).finish()
    }
}

impl Direct {
    /// Listens on the first free port from 8000 of every interface (publishers on other
    /// machines connect by our host name) and on its Unix socket, and watches `central`
    /// beside them. A Unix socket that cannot be bound is a warning: TCP still serves.
    pub fn listen(central: &Stream, max_section: usize, io_timeout: Duration) -> Result<Direct, IpcError> {
        let mut listener = bind_first_free(FIRST_DIRECT_PORT)?;
        let port = listener.local_addr().map_err(|source| IpcError::DirectListen { source })?.port();
        let poll = Poll::new()?;
        poll.registry().register(&mut listener, LISTENER, Interest::READABLE)?;
        let dir = std::path::Path::new(crate::sockets::SOCKET_DIR);
        let unix = match crate::sockets::bind_unix(dir, port) {
            Ok((mut l, file)) => {
                poll.registry().register(&mut l, UNIX_LISTENER, Interest::READABLE)?;
                Some((l, file))
            }
            Err(e) => {
                let path = crate::sockets::socket_path(dir, port);
                warn!(path = %path.display(), error = %e, "cannot listen for direct connections on the Unix socket; TCP only");
                None
            }
        };
        // The clone shares the socket with the module's own handle; epoll only watches it.
        let mut central = central.try_clone_polled()?;
        poll.registry().register(&mut central, CENTRAL, Interest::READABLE)?;
        debug!(port, unix = unix.is_some(), "listening for direct connections");
        Ok(Direct {
            poll,
            events: Events::with_capacity(64),
            listener,
            unix,
            port,
            _central: central,
            inbound: HashMap::new(),
            next_token: FIRST_PEER,
            frames: VecDeque::new(),
            routes: HashMap::new(),
            peers: HashMap::new(),
            accepted: Vec::new(),
            max_section,
            io_timeout,
            read_buf: vec![0; 64 * 1024],
        })
    }

    pub fn port(&self) -> u16 {
        self.port
    }

    /// Waits up to `timeout` for central or a publisher to have bytes (or a publisher
    /// to connect). Readiness is edge-triggered, so the caller drains every source (see
    /// [`Direct::drain`]) before it waits again.
    pub fn wait(&mut self, timeout: Duration) -> Result<(), IpcError> {
        match self.poll.poll(&mut self.events, Some(timeout)) {
            Ok(()) => Ok(()),
            Err(e) if e.kind() == ErrorKind::Interrupted => Ok(()),
            Err(e) => Err(IpcError::Io(e)),
        }
    }

    /// Accepts waiting publishers and reads what they sent, to [`Direct::frames`].
    /// Returns true if anything came.
    pub fn drain(&mut self) -> bool {
        let mut got = false;
        loop {
            match self.listener.accept() {
                Ok((stream, addr)) => {
                    let _ = stream.set_nodelay(true);
                    got |= self.add_inbound(PolledStream::Tcp(stream), addr.to_string());
                }
                Err(e) if e.kind() == ErrorKind::WouldBlock => break,
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => {
                    warn!(error = %e, "accepting a direct connection failed");
                    break;
                }
            }
        }
        while let Some((l, _)) = &self.unix {
            match l.accept() {
                Ok((stream, _)) => got |= self.add_inbound(PolledStream::Unix(stream), "unix".into()),
                Err(e) if e.kind() == ErrorKind::WouldBlock => break,
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => {
                    warn!(error = %e, "accepting a direct connection on the Unix socket failed");
                    break;
                }
            }
        }
        let tokens: Vec<Token> = self.inbound.keys().copied().collect();
        for t in tokens {
            got |= self.read_peer(t);
        }
        got
    }

    fn add_inbound(&mut self, mut stream: PolledStream, addr: String) -> bool {
        let token = Token(self.next_token);
        self.next_token += 1;
        if let Err(e) = self.poll.registry().register(&mut stream, token, Interest::READABLE) {
            warn!(%addr, error = %e, "cannot watch a publisher's direct connection; dropping it");
            return false;
        }
        debug!(%addr, "publisher connected directly");
        let decoder = FrameDecoder::new(self.max_section);
        self.inbound.insert(token, Inbound { stream, addr, decoder });
        true
    }

    /// Reads one publisher until it would block; a publisher that hangs up or sends
    /// something that is not a delivery for one of our handlers is dropped (logged).
    fn read_peer(&mut self, token: Token) -> bool {
        let mut got = false;
        let Some(p) = self.inbound.get_mut(&token) else { return false };
        let ended = loop {
            // Room for one whole frame of the largest size accepted, no more.
            let full = p.decoder.pending() > 2 * self.max_section + crate::wire::HEADER_LEN;
            if self.frames.len() >= MAX_WAITING_FRAMES || full {
                break None;
            }
            match p.stream.read(&mut self.read_buf) {
                Ok(0) => break Some(None),
                Ok(n) => p.decoder.push(self.read_buf.get(..n).unwrap_or_default()),
                Err(e) if e.kind() == ErrorKind::WouldBlock => break None,
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => break Some(Some(e.to_string())),
            }
        };
        // Everything complete is decoded (the read above bounded it), so a publisher
        // that hung up leaves nothing behind in its decoder.
        let bad = loop {
            match p.decoder.next_frame() {
                Ok(Some(f))
                    if matches!(f.header.class_id.class, class::BROADCAST | class::QUERY)
                        && self.accepted.contains(&f.header.intent) =>
                {
                    self.frames.push_back((f, token.0));
                    got = true;
                }
                Ok(Some(f)) => {
                    break Some(format!(
                        "a frame of class {} for handler {}, which this module does not have",
                        f.header.class_id.class, f.header.intent
                    ));
                }
                Ok(None) => break None,
                Err(e) => break Some(e.to_string()),
            }
        };
        let addr = &p.addr;
        match (bad, ended) {
            (Some(what), _) => warn!(%addr, "direct connection from a publisher sent {what}; closing it"),
            (None, Some(Some(e))) => warn!(%addr, error = %e, "direct connection from a publisher failed"),
            (None, Some(None)) => {
                if let Err(e) = p.decoder.finish() {
                    warn!(%addr, error = %e, "a publisher's direct connection ended inside a frame");
                }
                debug!(%addr, "publisher closed its direct connection");
            }
            (None, None) => return got,
        }
        if let Some(mut p) = self.inbound.remove(&token) {
            let _ = self.poll.registry().deregister(&mut p.stream);
        }
        got
    }

    /// Answers a direct query on the connection it came on (`peer`); an asker that has
    /// gone costs only a warning.
    pub fn reply_to(&mut self, peer: usize, bytes: &[u8]) {
        let Some(p) = self.inbound.get_mut(&Token(peer)) else {
            warn!("the module that asked directly has gone; its reply is dropped");
            return;
        };
        let deadline = std::time::Instant::now() + self.io_timeout;
        let mut at = 0;
        while at < bytes.len() {
            match p.stream.write(bytes.get(at..).unwrap_or_default()) {
                Ok(0) => break,
                Ok(n) => at += n,
                // The socket is non-blocking (it is polled); a reply rarely fills it.
                Err(e) if e.kind() == ErrorKind::WouldBlock && std::time::Instant::now() < deadline => {
                    std::thread::sleep(Duration::from_millis(1));
                }
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => {
                    warn!(addr = %p.addr, error = %e, "answering a direct query failed; dropping that asker");
                    break;
                }
            }
        }
    }

    /// Sends a query frame to `h` and waits (up to the module's reply timeout) for its
    /// reply on that connection: class 11, intent -4, our msgRef.
    pub fn ask(&mut self, h: &Handler, frame: &[u8], msg_ref: i32) -> Result<Frame, IpcError> {
        if !self.send_to(h, frame) {
            return Err(IpcError::Unexpected(format!(
                "cannot reach module {:?} at {}:{} directly to ask it",
                h.module, h.host, h.port
            )));
        }
        let Some(Peer::Connected(s)) = self.peers.get_mut(&(h.host.clone(), h.port)) else {
            return Err(IpcError::Disconnected);
        };
        s.set_read_timeout(Some(self.io_timeout))?;
        let mut decoder = FrameDecoder::new(self.max_section);
        loop {
            while let Some(f) = decoder.next_frame()? {
                if f.header.class_id.class == class::REPLY && f.header.msg_ref == msg_ref {
                    return Ok(f);
                }
            }
            match s.read(&mut self.read_buf) {
                Ok(0) => return Err(IpcError::Disconnected),
                Ok(n) => decoder.push(self.read_buf.get(..n).unwrap_or_default()),
                Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {
                    return Err(IpcError::NoReply { what: "a direct query's reply", after: self.io_timeout });
                }
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => return Err(IpcError::Io(e)),
            }
        }
    }

    /// Handlers of `name` if this module already publishes it directly.
    pub fn route(&self, name: &str) -> Option<&[Handler]> {
        self.routes.get(name).map(|r| &r.handlers[..])
    }

    /// Takes central's (new) list of `name`'s handlers; connections to subscribers no
    /// longer on any list are closed, failed ones on the new list may be tried again.
    pub fn set_handlers(&mut self, name: &str, handlers: Vec<Handler>) {
        if let Some(old) = self.routes.get(name) {
            for h in handlers.iter().filter(|h| !old.handlers.contains(h)) {
                info!(message = name, module = %h.module, host = %h.host, port = h.port, "subscriber joined");
            }
            for h in old.handlers.iter().filter(|h| !handlers.contains(h)) {
                info!(message = name, module = %h.module, "subscriber left");
            }
        }
        for h in &handlers {
            if let Some(Peer::Failed) = self.peers.get(&(h.host.clone(), h.port)) {
                self.peers.remove(&(h.host.clone(), h.port));
            }
        }
        self.routes.insert(name.to_string(), Route { handlers });
        let routes = &self.routes;
        self.peers.retain(|(host, port), _| {
            routes.values().any(|r| r.handlers.iter().any(|h| h.host == *host && h.port == *port))
        });
    }

    /// True unless `h` has no port or this module failed to reach it since central last
    /// listed it.
    pub fn reachable(&self, h: &Handler) -> bool {
        h.port >= 0 && !matches!(self.peers.get(&(h.host.clone(), h.port)), Some(Peer::Failed))
    }

    /// Writes one frame to the subscriber at `host:port`, connecting first if needed.
    /// Failures are logged and drop only that peer; returns whether it was written.
    pub fn send_to(&mut self, h: &Handler, frame: &[u8]) -> bool {
        let key = (h.host.clone(), h.port);
        if !self.peers.contains_key(&key) {
            let peer = match connect(&h.host, h.port, self.io_timeout) {
                Ok(s) => {
                    debug!(module = %h.module, host = %h.host, port = h.port, "direct connection to subscriber");
                    Peer::Connected(s)
                }
                Err(e) => {
                    warn!(
                        module = %h.module, host = %h.host, port = h.port, error = %e,
                        "cannot connect to a subscriber directly (peers are reached by the host name they report); skipping it until central lists it again"
                    );
                    Peer::Failed
                }
            };
            self.peers.insert(key.clone(), peer);
        }
        let Some(Peer::Connected(s)) = self.peers.get_mut(&key) else { return false };
        match s.write_all(frame) {
            Ok(()) => true,
            Err(e) => {
                warn!(
                    module = %h.module, host = %h.host, port = h.port, error = %e,
                    "writing to a subscriber failed (it left or stopped reading); dropping it"
                );
                self.peers.insert(key, Peer::Failed);
                false
            }
        }
    }
}

/// The first port from `first` on which a listener binds on every interface.
fn bind_first_free(first: u16) -> Result<TcpListener, IpcError> {
    let mut last = None;
    for port in first..=u16::MAX {
        match TcpListener::bind(SocketAddr::from((Ipv4Addr::UNSPECIFIED, port))) {
            Ok(l) => return Ok(l),
            Err(e) if e.kind() == ErrorKind::AddrInUse => last = Some(e),
            Err(source) => return Err(IpcError::DirectListen { source }),
        }
    }
    let source = last.unwrap_or_else(|| std::io::Error::other("no port to try"));
    Err(IpcError::DirectListen { source })
}

/// Connects to a subscriber the C library's way: its Unix socket first when its host is
/// this machine's name, else (or if that fails) TCP.
fn connect(host: &str, port: i32, timeout: Duration) -> std::io::Result<Stream> {
    let port = u16::try_from(port).map_err(|_| std::io::Error::other(format!("bad port {port}")))?;
    let s = Stream::connect(host, port, crate::sockets::is_this_host(host), Some(timeout))?;
    // A subscriber that stops reading must not hang its publisher forever.
    s.set_write_timeout(Some(timeout))?;
    Ok(s)
}

impl super::Module {
    /// Publishes a marshalled body (VARCONTENT envelope or fixed-length bytes) of message
    /// `name`, whose id central gave as `id`: through central, or in direct mode (a
    /// negative id) straight to each handler that listens.
    pub(super) fn send_broadcast(&mut self, name: &str, id: i32, body: &[u8]) -> Result<(), IpcError> {
        if id >= 0 {
            return self.send(id, class::BROADCAST, body);
        }
        let handlers = match self.direct.as_ref().and_then(|d| d.route(name)) {
            Some(h) => h.to_vec(),
            None if self.direct.is_some() => self.start_direct_route(name)?,
            // A module that does not listen publishes everything through central.
            None => Vec::new(),
        };
        let msg_ref = self.next_ref();
        let Some(d) = self.direct.as_mut().filter(|d| handlers.iter().all(|h| d.reachable(h))) else {
            // Some handler cannot be reached directly: like the C library, send this one
            // through central, which hands it to every handler (so none gets it twice).
            return self.send(id, class::BROADCAST, body);
        };
        let mut frame = Vec::with_capacity(crate::wire::HEADER_LEN + body.len());
        for h in &handlers {
            let header = crate::wire::Header {
                parent_ref: crate::wire::NO_REF,
                intent: h.handler_id,
                class_id: crate::wire::ClassId::little(class::BROADCAST),
                dispatch_ref: crate::wire::NO_REF,
                msg_ref,
            };
            frame.clear();
            crate::wire::encode_parts(&header, &[], body, &mut frame);
            d.send_to(h, &frame);
        }
        Ok(())
    }

    /// `IPC_queryResponse` in direct mode: the query goes straight to the message's
    /// first handler (central's first in its list), the reply comes back on that
    /// connection. A handler without a port is asked through central.
    pub(super) fn query_direct(
        &mut self,
        name: &str,
        id: i32,
        body: &[u8],
    ) -> Result<crate::wire::Frame, IpcError> {
        let handlers = match self.direct.as_ref().and_then(|d| d.route(name)) {
            Some(h) => h.to_vec(),
            None => self.start_direct_route(name)?,
        };
        let target =
            handlers.first().filter(|h| self.direct.as_ref().is_some_and(|d| d.reachable(h))).cloned();
        let Some(h) = target else {
            return self.query_id(id.checked_abs().unwrap_or(id), body);
        };
        let msg_ref = self.next_ref();
        let header = crate::wire::Header {
            parent_ref: crate::wire::NO_REF,
            intent: h.handler_id,
            class_id: crate::wire::ClassId::little(class::QUERY),
            dispatch_ref: crate::wire::NO_REF,
            msg_ref,
        };
        let mut frame = Vec::with_capacity(crate::wire::HEADER_LEN + body.len());
        crate::wire::encode_parts(&header, &[], body, &mut frame);
        match &mut self.direct {
            Some(d) => d.ask(&h, &frame, msg_ref),
            None => Err(IpcError::Disconnected),
        }
    }

    /// First direct publish of `name`: asks central who handles it and watches that list.
    fn start_direct_route(&mut self, name: &str) -> Result<Vec<Handler>, IpcError> {
        let handlers = self.handler_entries(name)?;
        let watch = format!("{}{name}", crate::protocol::names::WATCH_PREFIX);
        self.add_watch(&watch, super::Sink::DirectWatch(name.to_string()))?;
        if let Some(d) = &mut self.direct {
            d.set_handlers(name, handlers.clone());
        }
        Ok(handlers)
    }

    /// `listen` in direct mode: central and every publisher's connection at once.
    pub(super) fn listen_direct(&mut self, timeout: Duration) -> Result<super::Listen, IpcError> {
        let deadline = std::time::Instant::now() + timeout;
        loop {
            let handled = self.batch(Self::handle_ready)?;
            if handled > 0 {
                return Ok(super::Listen::Handled(handled));
            }
            // Drain every source before waiting: readiness is edge-triggered.
            let mut got = false;
            loop {
                let n = self.read_some(Some(Duration::ZERO))?;
                if n == 0 {
                    break;
                }
                let b = self.read_buf.get(..n).unwrap_or_default().to_vec();
                self.decoder.push(&b);
                got = true;
            }
            if let Some(d) = &mut self.direct {
                got |= d.drain();
            }
            if got {
                continue;
            }
            let left = deadline.saturating_duration_since(std::time::Instant::now());
            if left.is_zero() {
                return Ok(super::Listen::Timeout);
            }
            if let Some(d) = &mut self.direct {
                d.wait(left)?;
            }
        }
    }
}
