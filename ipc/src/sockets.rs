//! The two transports CMU IPC uses, TCP and Unix domain sockets, as the real 3.9.1 library
//! and central use them (learned with `strace -f -e trace=network` of real C modules
//! against the real `central`):
//!
//! - central listens on TCP `0.0.0.0:<port>` and on the Unix socket `/tmp/x_ipc/<port>`
//!   (it creates `/tmp/x_ipc/` with mode 0777, unlinks the path before binding, and
//!   unlinks it again when it stops);
//! - a module connects through the Unix socket first when central's host is this machine's
//!   own name (`CENTRALHOST=vm:1381` on host `vm`, or `CENTRALHOST` unset); for
//!   `localhost` or an address it goes straight to TCP. A failed Unix connect falls back
//!   to TCP;
//! - in direct mode a module listens on the first free TCP port from 8000 and on
//!   `/tmp/x_ipc/<that port>`; a publisher reaches a subscriber whose reported host is its
//!   own name through that Unix socket.
//!
//! [`Stream`] (blocking, for the client) and [`PolledStream`] (for `mio` loops) hide which
//! of the two a connection is.

use std::io::{Read, Write};
use std::net::{TcpStream, ToSocketAddrs};
use std::os::unix::net::UnixStream;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::Duration;

use mio::event::Source;
use mio::{Interest, Registry, Token};

/// Where the real library and central keep their Unix sockets (`UNIX_SOCKET_NAME`).
pub const SOCKET_DIR: &str = "/tmp/x_ipc";

/// `dir/<port>`: the Unix socket of whatever listens on TCP `port` on this machine.
pub fn socket_path(dir: &Path, port: u16) -> PathBuf {
    dir.join(port.to_string())
}

/// This machine's host name, as `gethostname` gives it (what the C library compares a
/// central's or a peer's host with).
pub fn this_host() -> Option<&'static str> {
    static NAME: OnceLock<Option<String>> = OnceLock::new();
    NAME.get_or_init(|| {
        let name = std::fs::read_to_string("/proc/sys/kernel/hostname").ok()?;
        let name = name.trim();
        (!name.is_empty()).then(|| name.to_string())
    })
    .as_deref()
}

/// True when `host` names this machine the way the C library recognizes it: its own
/// host name, exactly (not `localhost`, not an address).
pub fn is_this_host(host: &str) -> bool {
    this_host().is_some_and(|me| me == host)
}

/// A Unix socket file bound by this process; removed when dropped.
#[derive(Debug)]
pub struct SocketFile {
    path: PathBuf,
}

impl SocketFile {
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for SocketFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// Binds `dir/<port>` as the real central does: the directory is created world-writable
/// (every user's modules share it), and a file already there is unlinked first. Call it
/// only after TCP `port` was bound: then nothing alive on this machine owns that path,
/// and the file is a dead process's leftover.
pub fn bind_unix(dir: &Path, port: u16) -> std::io::Result<(mio::net::UnixListener, SocketFile)> {
    if !dir.is_dir() {
        std::fs::create_dir_all(dir)?;
        use std::os::unix::fs::PermissionsExt;
        // Best effort, like the real central's `umask(0); mkdir(0777)`.
        let _ = std::fs::set_permissions(dir, std::fs::Permissions::from_mode(0o777));
    }
    let path = socket_path(dir, port);
    match std::fs::remove_file(&path) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(e),
    }
    let listener = mio::net::UnixListener::bind(&path)?;
    Ok((listener, SocketFile { path }))
}

/// A blocking connection, TCP or Unix.
#[derive(Debug)]
pub enum Stream {
    Tcp(TcpStream),
    Unix(UnixStream),
}

impl Stream {
    /// Connects to `host:port`: through `/tmp/x_ipc/<port>` first when `local` (the C
    /// library's rule: `host` is this machine's name), then over TCP. `timeout` bounds
    /// each TCP connect (`None`: the system's).
    pub fn connect(host: &str, port: u16, local: bool, timeout: Option<Duration>) -> std::io::Result<Stream> {
        if local && let Ok(s) = UnixStream::connect(socket_path(Path::new(SOCKET_DIR), port)) {
            return Ok(Stream::Unix(s));
        }
        let mut last = std::io::Error::other(format!("host name {host:?} resolves to no address"));
        for addr in (host, port).to_socket_addrs()? {
            let r = match timeout {
                Some(t) => TcpStream::connect_timeout(&addr, t),
                None => TcpStream::connect(addr),
            };
            match r {
                Ok(s) => {
                    s.set_nodelay(true)?;
                    return Ok(Stream::Tcp(s));
                }
                Err(e) => last = e,
            }
        }
        Err(last)
    }

    /// True for a Unix domain socket.
    pub fn is_unix(&self) -> bool {
        matches!(self, Stream::Unix(_))
    }

    pub fn set_nonblocking(&self, on: bool) -> std::io::Result<()> {
        match self {
            Stream::Tcp(s) => s.set_nonblocking(on),
            Stream::Unix(s) => s.set_nonblocking(on),
        }
    }

    pub fn set_read_timeout(&self, t: Option<Duration>) -> std::io::Result<()> {
        match self {
            Stream::Tcp(s) => s.set_read_timeout(t),
            Stream::Unix(s) => s.set_read_timeout(t),
        }
    }

    pub fn set_write_timeout(&self, t: Option<Duration>) -> std::io::Result<()> {
        match self {
            Stream::Tcp(s) => s.set_write_timeout(t),
            Stream::Unix(s) => s.set_write_timeout(t),
        }
    }

    pub fn shutdown_write(&self) -> std::io::Result<()> {
        match self {
            Stream::Tcp(s) => s.shutdown(std::net::Shutdown::Write),
            Stream::Unix(s) => s.shutdown(std::net::Shutdown::Write),
        }
    }

    /// A second handle on the same socket, for a `mio` poll to watch.
    pub fn try_clone_polled(&self) -> std::io::Result<PolledStream> {
        Ok(match self {
            Stream::Tcp(s) => PolledStream::Tcp(mio::net::TcpStream::from_std(s.try_clone()?)),
            Stream::Unix(s) => PolledStream::Unix(mio::net::UnixStream::from_std(s.try_clone()?)),
        })
    }
}

impl Read for Stream {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        match self {
            Stream::Tcp(s) => s.read(buf),
            Stream::Unix(s) => s.read(buf),
        }
    }
}

impl Write for Stream {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self {
            Stream::Tcp(s) => s.write(buf),
            Stream::Unix(s) => s.write(buf),
        }
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// A non-blocking connection watched by a `mio` poll, TCP or Unix.
#[derive(Debug)]
pub enum PolledStream {
    Tcp(mio::net::TcpStream),
    Unix(mio::net::UnixStream),
}

impl Read for PolledStream {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        match self {
            PolledStream::Tcp(s) => s.read(buf),
            PolledStream::Unix(s) => s.read(buf),
        }
    }
}

impl Write for PolledStream {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self {
            PolledStream::Tcp(s) => s.write(buf),
            PolledStream::Unix(s) => s.write(buf),
        }
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Source for PolledStream {
    fn register(&mut self, registry: &Registry, token: Token, interests: Interest) -> std::io::Result<()> {
        match self {
            PolledStream::Tcp(s) => s.register(registry, token, interests),
            PolledStream::Unix(s) => s.register(registry, token, interests),
        }
    }
    fn reregister(&mut self, registry: &Registry, token: Token, interests: Interest) -> std::io::Result<()> {
        match self {
            PolledStream::Tcp(s) => s.reregister(registry, token, interests),
            PolledStream::Unix(s) => s.reregister(registry, token, interests),
        }
    }
    fn deregister(&mut self, registry: &Registry) -> std::io::Result<()> {
        match self {
            PolledStream::Tcp(s) => s.deregister(registry),
            PolledStream::Unix(s) => s.deregister(registry),
        }
    }
}
