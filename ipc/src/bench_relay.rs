//! The floor under any central, for `cb3a bench ipc`: a relay thread that reads what one
//! connection of a pair sends and writes it to the other, nothing else (one `epoll_wait`,
//! one `read`, one `write` per message that arrives alone), on the same transports the
//! centrals serve (loopback TCP and a Unix socket). Its clients write and read whole
//! frames of the size a routed 100-byte message has on the wire, so what it measures is
//! the loopback, the scheduler and one hand-off thread: what no central can undercut.

use std::io::{ErrorKind, Read, Write};
use std::net::{Ipv4Addr, SocketAddr};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use mio::net::{TcpListener, UnixListener};
use mio::{Events, Interest, Poll, Token, Waker};

use crate::error::IpcError;
use crate::sockets::{PolledStream, Stream};

/// Bytes of one routed 100-byte message: header, VARCONTENT envelope, body.
pub const FRAME: usize = crate::wire::HEADER_LEN + 8 + 100;

const TCP: Token = Token(0);
const UNIX: Token = Token(1);
const WAKE: Token = Token(2);
const FIRST_CONN: usize = 3;

/// A running relay; dropping it stops the thread and removes its socket file.
pub struct Relay {
    tcp: SocketAddr,
    unix: PathBuf,
    stat: Option<PathBuf>,
    stop: Arc<AtomicBool>,
    waker: Arc<Waker>,
    thread: Option<JoinHandle<()>>,
}

/// One relayed connection; connections are paired in accept order (0 with 1, 2 with 3).
struct Conn {
    stream: PolledStream,
    /// Bytes for this connection its socket has not taken yet.
    out: Vec<u8>,
    want_write: bool,
}

impl Relay {
    pub fn start() -> Result<Relay, IpcError> {
        let poll = Poll::new()?;
        let mut tcp = TcpListener::bind(SocketAddr::from((Ipv4Addr::LOCALHOST, 0)))?;
        let tcp_addr = tcp.local_addr()?;
        let unix_path =
            std::env::temp_dir().join(format!("cb3a-relay-{}-{}", std::process::id(), tcp_addr.port()));
        let _ = std::fs::remove_file(&unix_path);
        let mut unix = UnixListener::bind(&unix_path)?;
        poll.registry().register(&mut tcp, TCP, Interest::READABLE)?;
        poll.registry().register(&mut unix, UNIX, Interest::READABLE)?;
        let waker = Arc::new(Waker::new(poll.registry(), WAKE)?);
        let stop = Arc::new(AtomicBool::new(false));
        let (stat_tx, stat_rx) = std::sync::mpsc::channel();
        let stopping = stop.clone();
        let thread = std::thread::Builder::new().name("ipc-bench-relay".into()).spawn(move || {
            let me = std::fs::read_link("/proc/thread-self").ok();
            let _ = stat_tx.send(me.map(|p| std::path::Path::new("/proc").join(p).join("stat")));
            relay_loop(poll, tcp, unix, &stopping);
        })?;
        let stat = stat_rx.recv_timeout(Duration::from_secs(5)).ok().flatten();
        Ok(Relay { tcp: tcp_addr, unix: unix_path, stat, stop, waker, thread: Some(thread) })
    }

    /// `/proc/.../stat` of the relay thread, for its CPU time.
    pub fn thread_stat(&self) -> Option<&std::path::Path> {
        self.stat.as_deref()
    }

    /// A new connection to the relay; the next one made is its partner.
    pub fn connect(&self, unix: bool) -> Result<Stream, IpcError> {
        Ok(if unix {
            Stream::Unix(std::os::unix::net::UnixStream::connect(&self.unix)?)
        } else {
            let s = std::net::TcpStream::connect(self.tcp)?;
            s.set_nodelay(true)?;
            Stream::Tcp(s)
        })
    }

    /// `n` round trips of one frame each, through the relay and back.
    pub fn round_trips(&self, unix: bool, n: usize) -> Result<Vec<Duration>, IpcError> {
        let ping = self.connect(unix)?;
        let pong = self.connect(unix)?;
        crate::bench::echo_round_trips(ping, pong, FRAME, n)
    }

    /// Frames per second from a publisher writing `n` frames (one write each, as a
    /// client's publish) through the relay to a reader.
    pub fn throughput(&self, unix: bool, n: usize) -> Result<f64, IpcError> {
        let mut publisher = self.connect(unix)?;
        let mut reader = self.connect(unix)?;
        let start = Instant::now();
        let sender = std::thread::spawn(move || -> std::io::Result<()> {
            let frame = [7u8; FRAME];
            for _ in 0..n {
                publisher.write_all(&frame)?;
            }
            Ok(())
        });
        let mut buf = vec![0u8; 64 * 1024];
        let mut left = n * FRAME;
        while left > 0 {
            let got = reader.read(&mut buf)?;
            if got == 0 {
                return Err(IpcError::Unexpected(format!("relay ended {left} bytes short")));
            }
            left = left.saturating_sub(got);
        }
        let secs = start.elapsed().as_secs_f64();
        sender.join().map_err(|_| IpcError::Unexpected("relay publisher thread panicked".into()))??;
        Ok(n as f64 / secs.max(1e-9))
    }
}

impl Drop for Relay {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        let _ = self.waker.wake();
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
        let _ = std::fs::remove_file(&self.unix);
    }
}

fn relay_loop(mut poll: Poll, tcp: TcpListener, unix: UnixListener, stop: &AtomicBool) {
    let mut events = Events::with_capacity(64);
    let mut conns: Vec<Option<Conn>> = Vec::new();
    let mut buf = vec![0u8; 64 * 1024];
    while !stop.load(Ordering::SeqCst) {
        if let Err(e) = poll.poll(&mut events, None) {
            if e.kind() == ErrorKind::Interrupted {
                continue;
            }
            return;
        }
        for ev in events.iter() {
            match ev.token() {
                WAKE => {}
                TCP => {
                    while let Ok((s, _)) = tcp.accept() {
                        let _ = s.set_nodelay(true);
                        add(&poll, &mut conns, PolledStream::Tcp(s));
                    }
                }
                UNIX => {
                    while let Ok((s, _)) = unix.accept() {
                        add(&poll, &mut conns, PolledStream::Unix(s));
                    }
                }
                Token(t) => {
                    let i = t - FIRST_CONN;
                    if ev.is_writable() {
                        flush(&poll, &mut conns, i);
                    }
                    if ev.is_readable() || ev.is_read_closed() {
                        forward(&poll, &mut conns, i, &mut buf);
                    }
                }
            }
        }
    }
}

fn add(poll: &Poll, conns: &mut Vec<Option<Conn>>, mut stream: PolledStream) {
    let token = Token(FIRST_CONN + conns.len());
    if poll.registry().register(&mut stream, token, Interest::READABLE).is_ok() {
        conns.push(Some(Conn { stream, out: Vec::new(), want_write: false }));
    } else {
        conns.push(None);
    }
}

/// Reads connection `i` until it would block, writing each chunk to its partner.
fn forward(poll: &Poll, conns: &mut [Option<Conn>], i: usize, buf: &mut [u8]) {
    loop {
        let Some(Some(c)) = conns.get_mut(i) else { return };
        match c.stream.read(buf) {
            Ok(0) => return close(poll, conns, i),
            Ok(n) => {
                if let Some(Some(p)) = conns.get_mut(i ^ 1) {
                    p.out.extend_from_slice(buf.get(..n).unwrap_or_default());
                }
                flush(poll, conns, i ^ 1);
            }
            Err(e) if e.kind() == ErrorKind::WouldBlock => return,
            Err(e) if e.kind() == ErrorKind::Interrupted => {}
            Err(_) => return close(poll, conns, i),
        }
    }
}

fn close(poll: &Poll, conns: &mut [Option<Conn>], i: usize) {
    if let Some(mut c) = conns.get_mut(i).and_then(Option::take) {
        let _ = poll.registry().deregister(&mut c.stream);
    }
}

/// Writes what waits for connection `i`; what its socket refuses waits for writability.
fn flush(poll: &Poll, conns: &mut [Option<Conn>], i: usize) {
    let Some(Some(c)) = conns.get_mut(i) else { return };
    let mut at = 0;
    while at < c.out.len() {
        match c.stream.write(c.out.get(at..).unwrap_or_default()) {
            Ok(0) => break,
            Ok(n) => at += n,
            Err(e) if e.kind() == ErrorKind::Interrupted => {}
            Err(_) => break,
        }
    }
    c.out.drain(..at);
    let want = !c.out.is_empty();
    if want != c.want_write {
        let interest = if want { Interest::READABLE | Interest::WRITABLE } else { Interest::READABLE };
        let _ = poll.registry().reregister(&mut c.stream, Token(FIRST_CONN + i), interest);
        c.want_write = want;
    }
}
