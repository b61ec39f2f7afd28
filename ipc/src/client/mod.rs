//! The blocking client module: `IPC_connectModule`, `IPC_defineMsg`, `IPC_subscribe`,
//! `IPC_publishData`, `IPC_listen`, `IPC_disconnect`, speaking the same frames, in the same
//! order, as the real 3.9.1 C library (see the replay tests). Socket reads and writes are
//! in the private `io` module.

mod direct;
mod io;
mod queries;

use std::collections::VecDeque;
use std::time::{Duration, Instant};

// foldhash, not SipHash: every publish and delivery looks a message name or id up here.
use foldhash::{HashMap, HashMapExt};

use crate::error::IpcError;
use crate::format::{Format, FormatRegistry};
use crate::protocol::{self, CLASS_BROADCAST, CLASS_INFO_ORDER, VARCONTENT_FORMAT, names};
use crate::value::{Value, marshal, unmarshal, unmarshal_prefix};
use crate::wire::{ByteOrder, ClassId, Frame, FrameDecoder, Header, NO_REF, class};

/// Handler id our client gives the broadcast-variable watch handler; user handlers count
/// down from 198. Central treats handler ids as opaque; these are the values the captured
/// C client happened to use, so our frames match the capture.
const WATCH_HANDLER_ID: i32 = 199;
const FIRST_USER_HANDLER_ID: i32 = 198;

/// Connection options; the defaults are what a real module would send.
#[derive(Debug, Clone)]
pub struct ModuleOptions {
    /// Host name sent in newModuleConnect (default: `$HOSTNAME`, else this machine's name
    /// as the C library sends it, else "localhost"). Direct-mode publishers on this
    /// machine reach a module through its Unix socket only when this is their own name.
    pub host_name: Option<String>,
    /// Number appended to handler names (`HND-<msg><n>`; the C library uses the handler's
    /// address). Default: derived from the process id.
    pub handler_tag: Option<u64>,
    /// Largest frame section accepted from central.
    pub max_section: usize,
    /// How long a query (connect handshake, first publish of a message) waits for
    /// central's reply before failing with [`IpcError::NoReply`]; `None` waits forever
    /// like the C library.
    pub reply_timeout: Option<Duration>,
    /// Listen for publishers when central runs in direct mode (default true, what
    /// `IPC_connectModule` does). False is `IPC_connectNoListen`: everything this module
    /// subscribes to then reaches it through central, and what it publishes goes through
    /// central to every subscriber.
    pub listen_direct: bool,
}

impl Default for ModuleOptions {
    fn default() -> Self {
        ModuleOptions {
            host_name: None,
            handler_tag: None,
            max_section: crate::wire::DEFAULT_MAX_SECTION,
            reply_timeout: Some(Duration::from_secs(30)),
            listen_direct: true,
        }
    }
}

/// A delivered message: the user data (inside the VARCONTENT envelope) in the sender's
/// byte order, plus the format this module defined for it, if any.
#[derive(Debug, Clone)]
pub struct Message {
    pub name: String,
    pub data: Vec<u8>,
    pub byte_order: ByteOrder,
    format: Option<std::sync::Arc<Format>>,
    /// Where a query's answer goes: answer it with [`Module::respond`].
    query: Option<QueryFrom>,
}

/// Who asked a query.
#[derive(Debug, Clone, Copy)]
enum QueryFrom {
    /// Through central, under this dispatch id.
    Central(i32),
    /// Direct mode: an asker connected to us (`peer`), under its own msgRef.
    Direct { peer: usize, msg_ref: i32 },
}

impl Message {
    /// Unmarshals the data with the message's format (`IPC_subscribeData`).
    pub fn value(&self) -> Result<Value, IpcError> {
        let f = self.format.as_ref().ok_or_else(|| IpcError::UndefinedMessage(self.name.clone()))?;
        Ok(unmarshal(f, &self.data, self.byte_order)?)
    }

    /// True if the sender waits for an answer ([`Module::respond`]).
    pub fn is_query(&self) -> bool {
        self.query.is_some()
    }
}

/// What [`Module::listen`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Listen {
    /// This many messages were handled.
    Handled(usize),
    /// Nothing arrived within the timeout (`IPC_Timeout`).
    Timeout,
}

type Callback = Box<dyn FnMut(&Message) + Send>;

enum Sink {
    Callback(Callback),
    Queue,
    Watch,
    /// Direct mode: central's `V_watch_<message>` list of that message's handlers.
    DirectWatch(String),
}

struct Subscription {
    msg: String,
    handler_name: String,
    sink: Sink,
    asked_info: bool,
}

/// How a module reaches central.
enum Transport {
    /// TCP, or the Unix socket `/tmp/x_ipc/<port>` when central is on this machine.
    Socket(crate::sockets::Stream),
    /// The `"inproc"` central, driven on this module's thread ([`crate::local`]).
    Local(crate::local::LocalPort),
}

/// A connected IPC module.
pub struct Module {
    stream: Transport,
    decoder: FrameDecoder,
    name: String,
    msg_ref: i32,
    ids: HashMap<String, i32>,
    defined: HashMap<String, (String, std::sync::Arc<Format>)>,
    /// Messages whose transport is not the VARCONTENT envelope (fixed-length ones), with
    /// their byte length: their data travels as raw bytes.
    fixed: HashMap<String, usize>,
    formats: FormatRegistry,
    subs: HashMap<i32, Subscription>,
    next_handler: i32,
    handler_tag: u64,
    stash: VecDeque<Frame>,
    queued: VecDeque<Message>,
    with_subscribers: Vec<String>,
    read_buf: Vec<u8>,
    /// Frames encoded but not yet written: the socket gets them in one write at the end
    /// of a [`Module::batch`] (or of a `listen`, for its acknowledgements), or before the
    /// module next reads.
    write_buf: Vec<u8>,
    /// Inside a batch: frames wait in `write_buf` instead of being written at once.
    holding: bool,
    /// Socket mode last set, to skip the two syscalls of setting it again.
    mode: ReadMode,
    reply_timeout: Option<Duration>,
    /// Set when central runs in direct mode: our listener and the publishers' connections.
    direct: Option<direct::Direct>,
    max_section: usize,
    listen_direct: bool,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum ReadMode {
    NonBlocking,
    Blocking(Option<Duration>),
}

impl std::fmt::Debug for Module {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Module").field("name", &self.name).field("msg_ref", &self.msg_ref).finish()
    }
}

impl Module {
    /// Connects module `name` to central at `central` (`"host:port"`, or `"inproc"` for
    /// the in-process central, see [`crate::embedded`]).
    pub fn connect(name: &str, central: &str) -> Result<Module, IpcError> {
        Self::connect_with(name, central, &ModuleOptions::default())
    }

    pub fn connect_with(name: &str, central: &str, opts: &ModuleOptions) -> Result<Module, IpcError> {
        if central.trim() == crate::embedded::INPROC {
            let port = crate::embedded::local_central().open();
            return Self::start(Transport::Local(port), name, opts);
        }
        let addr = crate::embedded::resolve(central)?;
        // With CENTRALHOST unset the C library takes central to be on this machine.
        let unset = central.trim().is_empty() && std::env::var_os("CENTRALHOST").is_none();
        let stream = connect_central(&addr, unset)?;
        Self::start(Transport::Socket(stream), name, opts)
    }

    fn start(stream: Transport, name: &str, opts: &ModuleOptions) -> Result<Module, IpcError> {
        let mut m = Module {
            stream,
            decoder: FrameDecoder::new(opts.max_section),
            name: name.to_string(),
            msg_ref: 0,
            ids: HashMap::new(),
            defined: HashMap::new(),
            fixed: HashMap::new(),
            formats: FormatRegistry::new(),
            subs: HashMap::new(),
            next_handler: 0,
            handler_tag: opts
                .handler_tag
                .unwrap_or_else(|| 0x5600_0000_0000 + u64::from(std::process::id()) * 4096),
            stash: VecDeque::new(),
            queued: VecDeque::new(),
            with_subscribers: Vec::new(),
            read_buf: vec![0; 64 * 1024],
            write_buf: Vec::new(),
            holding: false,
            mode: ReadMode::Blocking(None),
            reply_timeout: opts.reply_timeout,
            direct: None,
            max_section: opts.max_section,
            listen_direct: opts.listen_direct,
        };
        let host = opts
            .host_name
            .clone()
            .or_else(|| std::env::var("HOSTNAME").ok())
            .or_else(|| crate::sockets::this_host().map(str::to_string))
            .unwrap_or_else(|| "localhost".to_string());
        m.handshake(&host)?;
        Ok(m)
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    /// True when this module reached central through its Unix socket (`/tmp/x_ipc/<port>`)
    /// rather than TCP.
    pub fn uses_unix_socket(&self) -> bool {
        matches!(&self.stream, Transport::Socket(s) if s.is_unix())
    }

    fn handshake(&mut self, host: &str) -> Result<(), IpcError> {
        // Unframed bootstrap: msgInfo's id and its two formats.
        let mut boot = Vec::new();
        let info_id = loop {
            match protocol::parse_bootstrap(&boot) {
                Ok(Some((id, used))) => {
                    self.decoder.push(boot.get(used..).unwrap_or_default());
                    break id;
                }
                Ok(None) => {
                    let n = self.read_for_reply("the bootstrap blob", Instant::now())?;
                    boot.extend_from_slice(self.read_buf.get(..n).unwrap_or_default());
                }
                Err(reason) => return Err(crate::error::WireError::BadBootstrap { reason }.into()),
            }
        };
        self.ids.insert(names::MSG_INFO.to_string(), info_id);
        let class_info = self.msg_id(names::CLASS_INFO, "")?;
        for c in CLASS_INFO_ORDER {
            self.query_id(class_info, &c.to_le_bytes())?;
        }
        let connect = self.msg_id(names::MODULE_CONNECT, "")?;
        let body =
            self.encode("{string, string}", &[Value::String(self.name.clone()), Value::String(host.into())])?;
        let reply = self.query_id(connect, &body)?;
        let order = reply.header.class_id.data_order;
        // {{major, minor}, direct}: in direct mode the module listens for its publishers.
        let said_direct = matches!(
            unmarshal(&protocol::builtin_format("{{int, int}, boolean}"), &reply.msg_data, order),
            Ok(Value::Struct(fs)) if matches!(fs.get(1), Some(Value::Bool(true)))
        );
        if said_direct
            && self.listen_direct
            && let Transport::Socket(s) = &self.stream
        {
            let timeout = self.reply_timeout.unwrap_or(Duration::from_secs(30));
            let d = direct::Direct::listen(s, self.max_section, timeout)?;
            let res = self.msg_id(names::DIRECT_RES, "")?;
            let body = self
                .encode("{int, string}", &[Value::Int(d.port().into()), Value::String(self.name.clone())])?;
            self.send(res, class::INFORM, &body)?;
            self.direct = Some(d);
        }
        for var in [names::GET_TERMINAL_LOG, names::GET_FILE_LOG, names::GET_TAPPED, names::GET_BROADCAST] {
            let id = self.msg_id(var, "")?;
            let reply = self.query_id(id, &[])?;
            if var == names::GET_BROADCAST {
                self.with_subscribers = decode_string_list(&reply.msg_data, reply.header.class_id.data_order);
            }
        }
        self.subs.insert(
            WATCH_HANDLER_ID,
            Subscription {
                msg: names::WATCH_BROADCAST.into(),
                handler_name: names::WATCH_BROADCAST.into(),
                sink: Sink::Watch,
                asked_info: false,
            },
        );
        let reg = self.msg_id(names::REGISTER_HANDLER, "")?;
        let body = self.encode(
            "{int, string, string}",
            &[
                Value::Int(WATCH_HANDLER_ID.into()),
                Value::String(names::WATCH_BROADCAST.into()),
                Value::String(names::WATCH_BROADCAST.into()),
            ],
        )?;
        self.send(reg, class::INFORM, &body)?;
        let limit = self.msg_id(names::LIMIT_PENDING, "")?;
        let body = self.encode(
            "{string, string, int}",
            &[Value::String(names::BROADCAST_VAR.into()), Value::String(self.name.clone()), Value::Int(1)],
        )?;
        self.send(limit, class::INFORM, &body)?;
        let wait = self.msg_id(names::WAIT, "")?;
        self.query_id(wait, &[])?;
        Ok(())
    }

    fn encode(&self, fmt: &str, fields: &[Value]) -> Result<Vec<u8>, IpcError> {
        let f = protocol::builtin_format(fmt);
        let mut out = Vec::new();
        marshal(&f, &Value::Struct(fields.to_vec()), ByteOrder::Little, &mut out)?;
        Ok(out)
    }

    /// `IPC_defineFormat`: a named format later format strings may use.
    pub fn define_format(&mut self, name: &str, format: &str) -> Result<(), IpcError> {
        self.formats.define(name, format)?;
        Ok(())
    }

    /// `IPC_defineMsg(name, IPC_VARIABLE_LENGTH, format)`. Defining the same message again
    /// with the same format is a no-op, with another format an error.
    pub fn define_msg(&mut self, name: &str, format: &str) -> Result<(), IpcError> {
        let parsed = self.formats.parse(format)?;
        if let Some((existing, _)) = self.defined.get(name) {
            if *existing == format {
                return Ok(());
            }
            return Err(IpcError::Redefined {
                name: name.into(),
                existing: existing.clone(),
                requested: format.into(),
            });
        }
        // Central parses formats without our named ones, so send the expanded spelling
        // when names were used.
        let wire_text =
            if crate::format::parse_format(format).is_ok() { format.to_string() } else { parsed.to_string() };
        let reg = self.msg_id(names::REGISTER_MESSAGE, "")?;
        let body = self.encode(
            "{string, int, string, string}",
            &[
                Value::String(name.into()),
                Value::Int(CLASS_BROADCAST.into()),
                Value::String(VARCONTENT_FORMAT.into()),
                Value::String(wire_text),
            ],
        )?;
        self.send(reg, class::INFORM, &body)?;
        self.defined.insert(name.to_string(), (format.to_string(), std::sync::Arc::new(parsed)));
        Ok(())
    }

    /// `IPC_subscribeData`: `handler` runs inside [`Module::listen`] for each message.
    pub fn subscribe<F>(&mut self, name: &str, handler: F) -> Result<(), IpcError>
    where
        F: FnMut(&Message) + Send + 'static,
    {
        self.add_subscription(name, Sink::Callback(Box::new(handler)))
    }

    /// Subscribes with queued delivery: messages handled by [`Module::listen`] wait for
    /// [`Module::take_message`].
    pub fn subscribe_queued(&mut self, name: &str) -> Result<(), IpcError> {
        self.add_subscription(name, Sink::Queue)
    }

    fn add_subscription(&mut self, name: &str, sink: Sink) -> Result<(), IpcError> {
        let n = self.next_handler;
        let handler_name = format!("HND-{name}{}", self.handler_tag.wrapping_add(n as u64));
        let hid = self.register_handler(name, handler_name, sink)?;
        if let Some(d) = &mut self.direct {
            d.accepted.push(hid);
        }
        Ok(())
    }

    /// Direct mode: a handler for central's `V_watch_<message>` lists, named like the
    /// C library names it (after the watch itself).
    fn add_watch(&mut self, watch: &str, sink: Sink) -> Result<(), IpcError> {
        self.register_handler(watch, watch.to_string(), sink).map(|_| ())
    }

    fn register_handler(&mut self, name: &str, handler_name: String, sink: Sink) -> Result<i32, IpcError> {
        let n = self.next_handler;
        self.next_handler += 1;
        // 198, 197, ... 0, then 200, 201, ...: never the watch id 199 nor the -1 "none".
        let hid = if n <= FIRST_USER_HANDLER_ID { FIRST_USER_HANDLER_ID - n } else { n + 1 };
        let reg = self.msg_id(names::REGISTER_HANDLER, "")?;
        let body = self.encode(
            "{int, string, string}",
            &[Value::Int(hid.into()), Value::String(name.into()), Value::String(handler_name.clone())],
        )?;
        self.send(reg, class::INFORM, &body)?;
        self.subs.insert(hid, Subscription { msg: name.into(), handler_name, sink, asked_info: false });
        Ok(hid)
    }

    /// Whether central runs in direct mode (publishers write straight to subscribers).
    pub fn is_direct(&self) -> bool {
        self.direct.is_some()
    }

    /// Direct mode: the TCP port this module listens on for its publishers.
    pub fn direct_port(&self) -> Option<u16> {
        self.direct.as_ref().map(|d| d.port())
    }

    /// `IPC_publishData`: marshals `value` with the format given to [`Module::define_msg`].
    pub fn publish(&mut self, name: &str, value: &Value) -> Result<(), IpcError> {
        let (_, f) = self.defined.get(name).ok_or_else(|| IpcError::UndefinedMessage(name.into()))?;
        let mut body = vec![0u8; 8];
        marshal(f, value, ByteOrder::Little, &mut body)?;
        self.publish_envelope(name, body)
    }

    /// `IPC_publish(name, len, bytes)`: `data` is already marshalled (little-endian, as
    /// the header will say); it is wrapped in the VARCONTENT envelope.
    pub fn publish_raw(&mut self, name: &str, data: &[u8]) -> Result<(), IpcError> {
        if let Some(&len) = self.fixed.get(name) {
            if data.len() != len {
                return Err(IpcError::FixedLength { name: name.into(), expected: len, found: data.len() });
            }
            let id = self.msg_id(name, "")?;
            return self.send_broadcast(name, id, data);
        }
        let mut body = vec![0u8; 8];
        body.extend_from_slice(data);
        self.publish_envelope(name, body)
    }

    fn publish_envelope(&mut self, name: &str, mut body: Vec<u8>) -> Result<(), IpcError> {
        let len =
            i32::try_from(body.len() - 8).map_err(|_| IpcError::Unexpected("message over 2 GiB".into()))?;
        body[..4].copy_from_slice(&len.to_le_bytes());
        body[4..8].copy_from_slice(&len.to_le_bytes());
        let id = self.msg_id(name, "")?;
        self.send_broadcast(name, id, &body)
    }

    /// Message names central reports as having subscribers (`X_IPC_BROADCAST_MSG_VAR`).
    pub fn messages_with_subscribers(&self) -> &[String] {
        &self.with_subscribers
    }

    /// `IPC_listen(timeout)`: handles every message already waiting, or the first to
    /// arrive within `timeout`; returns [`Listen::Timeout`] if none did. Central's own
    /// watch broadcasts are handled too but not counted.
    pub fn listen(&mut self, timeout: Duration) -> Result<Listen, IpcError> {
        if self.direct.is_some() {
            return self.listen_direct(timeout);
        }
        let deadline = Instant::now() + timeout;
        let mut handled = 0;
        loop {
            // The acknowledgements of everything handled (and what callbacks publish)
            // leave in one write.
            handled += self.batch(Self::handle_ready)?;
            if handled > 0 {
                return Ok(Listen::Handled(handled));
            }
            let left = deadline.saturating_duration_since(Instant::now());
            let n = self.read_some(Some(left))?;
            if n == 0 {
                if left.is_zero() || Instant::now() >= deadline {
                    return Ok(Listen::Timeout);
                }
                continue;
            }
            let b = self.read_buf.get(..n).unwrap_or_default().to_vec();
            self.decoder.push(&b);
        }
    }

    /// The oldest message delivered to a [`Module::subscribe_queued`] subscription.
    pub fn take_message(&mut self) -> Option<Message> {
        self.queued.pop_front()
    }

    /// `IPC_disconnect`: tells central, then closes the socket.
    pub fn disconnect(mut self) -> Result<(), IpcError> {
        let close = self.msg_id(names::CLOSE, "")?;
        self.send(close, class::INFORM, &[])?;
        match &mut self.stream {
            Transport::Socket(s) => {
                let _ = s.shutdown_write();
            }
            Transport::Local(p) => p.close(),
        }
        Ok(())
    }

    fn handle_ready(&mut self) -> Result<usize, IpcError> {
        let mut n = 0;
        loop {
            let (frame, from_peer) = match self.stash.pop_front() {
                Some(f) => (f, None),
                None => match self.decoder.next_frame()? {
                    Some(f) => (f, None),
                    None => match self.direct.as_mut().and_then(|d| d.frames.pop_front()) {
                        Some((f, peer)) => (f, Some(peer)),
                        None => return Ok(n),
                    },
                },
            };
            if self.handle_delivery(frame, from_peer)? {
                n += 1;
            }
        }
    }

    /// Handles one delivery, from central (`from_peer` None: acknowledged) or from a
    /// publisher's direct connection (not acknowledged: the C library sends nothing back
    /// there, except a query's reply).
    fn handle_delivery(&mut self, f: Frame, from_peer: Option<usize>) -> Result<bool, IpcError> {
        let cls = f.header.class_id.class;
        if cls != class::BROADCAST && cls != class::QUERY {
            return Err(IpcError::Unexpected(format!(
                "frame of class {} intent {} outside a query",
                f.header.class_id.class, f.header.intent
            )));
        }
        let hid = f.header.intent;
        let dispatch = f.header.msg_ref;
        let Some(sub) = self.subs.get(&hid) else {
            return Err(IpcError::Unexpected(format!("delivery for unknown handler id {hid}")));
        };
        let msg = sub.msg.clone();
        if !sub.asked_info {
            // Like the C library: look the message up (with our handler name) on its first
            // delivery to this handler.
            let handler_name = sub.handler_name.clone();
            self.msg_id_query(&msg, &handler_name)?;
            if let Some(s) = self.subs.get_mut(&hid) {
                s.asked_info = true;
            }
        }
        let order = f.header.class_id.data_order;
        let watch = matches!(self.subs.get(&hid).map(|s| &s.sink), Some(Sink::Watch | Sink::DirectWatch(_)));
        let data = if watch || self.fixed.contains_key(&msg) {
            f.msg_data
        } else {
            unwrap_varcontent(f.msg_data, order)?
        };
        let query = (cls == class::QUERY).then_some(match from_peer {
            None => QueryFrom::Central(dispatch),
            Some(peer) => QueryFrom::Direct { peer, msg_ref: dispatch },
        });
        let message = Message {
            format: self.defined.get(&msg).map(|(_, f)| f.clone()),
            name: msg,
            data,
            byte_order: order,
            query,
        };
        // The watch message is central's bookkeeping, handled but not counted as one of
        // the user's messages.
        let user = match self.subs.get_mut(&hid).map(|s| &mut s.sink) {
            Some(Sink::Callback(cb)) => {
                cb(&message);
                true
            }
            Some(Sink::Queue) => {
                self.queued.push_back(message);
                true
            }
            Some(Sink::Watch) => {
                self.with_subscribers = decode_string_list(&message.data, order);
                false
            }
            Some(Sink::DirectWatch(of)) => {
                let of = of.clone();
                let list =
                    unmarshal(&protocol::builtin_format(protocol::DIRECT_INFO_FORMAT), &message.data, order)?;
                if let Some(d) = &mut self.direct {
                    d.set_handlers(&of, direct::handler_list(&list));
                }
                false
            }
            None => false,
        };
        // A query is acknowledged by its reply (Module::respond).
        if query.is_none() && from_peer.is_none() {
            self.ack(dispatch)?;
        }
        Ok(user)
    }

    fn ack(&mut self, dispatch: i32) -> Result<(), IpcError> {
        let h = Header {
            parent_ref: dispatch,
            intent: NO_REF,
            class_id: ClassId::little(class::SUCCESS),
            dispatch_ref: dispatch,
            msg_ref: NO_REF,
        };
        self.write_frame(&h, &[])
    }

    /// The id of `name`, asking central the first time.
    fn msg_id(&mut self, name: &str, handler: &str) -> Result<i32, IpcError> {
        if let Some(id) = self.ids.get(name) {
            return Ok(*id);
        }
        self.msg_id_query(name, handler)
    }

    fn msg_id_query(&mut self, name: &str, handler: &str) -> Result<i32, IpcError> {
        let info = self.ids.get(names::MSG_INFO).copied().unwrap_or(NO_REF);
        let body =
            self.encode("{string, string}", &[Value::String(name.into()), Value::String(handler.into())])?;
        let reply = self.query_id(info, &body)?;
        let order = reply.header.class_id.data_order;
        // Only the leading {int id, string name, int class} matters; formats follow.
        let head = protocol::builtin_format("{int, string, int}");
        match reply.msg_data.first() {
            Some(b'Z') => {
                let rest = reply.msg_data.get(1..).unwrap_or_default();
                let (v, used) = unmarshal_prefix(&head, rest, order)?;
                self.learn_transport(name, rest.get(used..).unwrap_or_default(), order);
                match v {
                    Value::Struct(fs) => match fs.first() {
                        Some(Value::Int(id)) => {
                            let id =
                                i32::try_from(*id).map_err(|_| IpcError::Unexpected(format!("id {id}")))?;
                            self.ids.insert(name.to_string(), id);
                            Ok(id)
                        }
                        _ => Err(IpcError::Unexpected("msgInfo reply without id".into())),
                    },
                    _ => Err(IpcError::Unexpected("msgInfo reply not a struct".into())),
                }
            }
            _ => Err(IpcError::UnknownToCentral(name.into())),
        }
    }
}

/// Strips the `{int, <byte:1>}` envelope: length, array count (equal), then the bytes.
/// Connects to central at `addr` (`host:port`) the C library's way: through the Unix
/// socket first when `host` is this machine's name (or `local`), TCP otherwise or if that
/// fails.
fn connect_central(addr: &str, local: bool) -> Result<crate::sockets::Stream, IpcError> {
    let err = |source| IpcError::Connect { addr: addr.to_string(), source };
    let (host, port) = match addr.parse::<std::net::SocketAddr>() {
        Ok(sock) => (sock.ip().to_string(), sock.port()),
        Err(_) => {
            let bad = |reason: String| IpcError::BadAddress { addr: addr.to_string(), reason };
            let (host, port) = addr.rsplit_once(':').ok_or_else(|| bad("no port".into()))?;
            (host.to_string(), port.parse().map_err(|_| bad(format!("bad port {port:?}")))?)
        }
    };
    let local = local || crate::sockets::is_this_host(&host);
    crate::sockets::Stream::connect(&host, port, local, None).map_err(err)
}

fn unwrap_varcontent(mut body: Vec<u8>, order: ByteOrder) -> Result<Vec<u8>, IpcError> {
    let int_at = |at: usize| -> Option<i32> {
        let b: [u8; 4] = body.get(at..at + 4)?.try_into().ok()?;
        Some(match order {
            ByteOrder::Big => i32::from_be_bytes(b),
            ByteOrder::Little => i32::from_le_bytes(b),
        })
    };
    let (len, count) = (int_at(0), int_at(4));
    match (len, count) {
        (Some(l), Some(c)) if l == c && l >= 0 && body.len() == 8 + l as usize => {
            body.drain(..8);
            Ok(body)
        }
        _ => Err(IpcError::Unexpected(format!(
            "delivery body of {} bytes is not a VARCONTENT envelope (length {len:?}, count {count:?})",
            body.len()
        ))),
    }
}

fn decode_string_list(data: &[u8], order: ByteOrder) -> Vec<String> {
    let f = protocol::builtin_format("{int, int, <string:2>}");
    match unmarshal(&f, data, order) {
        Ok(Value::Struct(fs)) => {
            let count = match fs.first() {
                Some(Value::Int(c)) => usize::try_from(*c).unwrap_or(0),
                _ => 0,
            };
            match fs.get(2) {
                Some(Value::Array(items)) => items
                    .iter()
                    .take(count)
                    .filter_map(|v| match v {
                        Value::String(s) => Some(s.clone()),
                        _ => None,
                    })
                    .collect(),
                _ => Vec::new(),
            }
        }
        _ => Vec::new(),
    }
}
