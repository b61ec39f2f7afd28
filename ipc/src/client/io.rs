//! The socket side of [`Module`]: framed writes, reads with the listen/reply deadlines,
//! and waiting for a query's reply while keeping deliveries that arrive meanwhile.

use std::io::{ErrorKind, Read, Write};
use std::time::{Duration, Instant};

use super::{Module, ReadMode, Transport};
use crate::error::IpcError;
use crate::wire::{ClassId, Frame, Header, NO_REF, QUERY_REPLY_INTENT, class, encode_parts};

impl Module {
    pub(super) fn next_ref(&mut self) -> i32 {
        self.msg_ref += 1;
        self.msg_ref
    }

    pub(super) fn send(&mut self, intent: i32, cls: u16, body: &[u8]) -> Result<(), IpcError> {
        let msg_ref = self.next_ref();
        let h = Header {
            parent_ref: NO_REF,
            intent,
            class_id: ClassId::little(cls),
            dispatch_ref: NO_REF,
            msg_ref,
        };
        self.write_frame(&h, body)
    }

    pub(super) fn write_frame(&mut self, h: &Header, body: &[u8]) -> Result<(), IpcError> {
        self.write_frame_with_class(h, &[], body)
    }

    pub(super) fn write_frame_with_class(
        &mut self,
        h: &Header,
        class_data: &[u8],
        body: &[u8],
    ) -> Result<(), IpcError> {
        encode_parts(h, class_data, body, &mut self.write_buf);
        if self.holding { Ok(()) } else { self.flush() }
    }

    /// Runs `f` with writes held, then sends everything it produced in one write: the
    /// messages of a step, say, reach central together instead of waking it once each.
    /// A read inside `f` (a query's reply) sends what is held first.
    pub fn batch<R>(&mut self, f: impl FnOnce(&mut Self) -> Result<R, IpcError>) -> Result<R, IpcError> {
        let outer = std::mem::replace(&mut self.holding, true);
        let r = f(self);
        self.holding = outer;
        if outer {
            return r;
        }
        let flushed = self.flush();
        let r = r?;
        flushed.map(|()| r)
    }

    /// Writes every held frame.
    pub(super) fn flush(&mut self) -> Result<(), IpcError> {
        let stream = match &mut self.stream {
            Transport::Socket(s) => s,
            Transport::Local(port) => {
                let r = port.write(&self.write_buf);
                self.write_buf.clear();
                return r;
            }
        };
        let mut at = 0;
        let r = loop {
            if at >= self.write_buf.len() {
                break Ok(());
            }
            match stream.write(self.write_buf.get(at..).unwrap_or_default()) {
                Ok(0) => break Err(IpcError::Disconnected),
                Ok(n) => at += n,
                // After `listen(ZERO)` the socket is non-blocking; a full send buffer
                // then means: block until central takes the rest.
                Err(e) if e.kind() == ErrorKind::WouldBlock => {
                    if let Err(e) = stream.set_nonblocking(false).and_then(|()| stream.set_read_timeout(None))
                    {
                        break Err(IpcError::Io(e));
                    }
                    self.mode = ReadMode::Blocking(None);
                }
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) if matches!(e.kind(), ErrorKind::BrokenPipe | ErrorKind::ConnectionReset) => {
                    break Err(IpcError::Disconnected);
                }
                Err(e) => break Err(IpcError::Io(e)),
            }
        };
        self.write_buf.clear();
        r
    }

    /// Sends a query and waits for its reply; deliveries arriving meanwhile are kept for
    /// the next [`Module::listen`].
    pub(super) fn query_id(&mut self, intent: i32, body: &[u8]) -> Result<Frame, IpcError> {
        self.send(intent, class::QUERY, body)?;
        let want = self.msg_ref;
        let asked = Instant::now();
        loop {
            while let Some(f) = self.decoder.next_frame()? {
                if f.header.intent == QUERY_REPLY_INTENT && f.header.msg_ref == want {
                    return Ok(f);
                }
                self.stash.push_back(f);
            }
            let n = self.read_for_reply("a query reply", asked)?;
            let b = self.read_buf.get(..n).unwrap_or_default().to_vec();
            self.decoder.push(&b);
        }
    }

    /// Reads while waiting for central to answer; gives up after the reply timeout.
    pub(super) fn read_for_reply(&mut self, what: &'static str, since: Instant) -> Result<usize, IpcError> {
        loop {
            let left = match self.reply_timeout {
                None => None,
                Some(t) => {
                    let left = t.saturating_sub(since.elapsed());
                    if left.is_zero() {
                        return Err(IpcError::NoReply { what, after: t });
                    }
                    Some(left)
                }
            };
            let n = self.read_some(left)?;
            if n > 0 {
                return Ok(n);
            }
        }
    }

    /// Reads once. `None` blocks; `Some(d)` waits at most `d` and returns 0 on timeout.
    pub(super) fn read_some(&mut self, timeout: Option<Duration>) -> Result<usize, IpcError> {
        // What waits to be written may be what the peer must answer before we hear more.
        if !self.write_buf.is_empty() {
            self.flush()?;
        }
        let stream = match &mut self.stream {
            Transport::Socket(s) => s,
            Transport::Local(port) => return port.read(&mut self.read_buf, timeout),
        };
        let want = match timeout {
            Some(d) if d.is_zero() => ReadMode::NonBlocking,
            // A timeout already set that ends at most 2 ms past the wanted one is kept
            // (IPC_listen has millisecond resolution); callers loop until their deadline.
            Some(d) => match self.mode {
                ReadMode::Blocking(Some(cur)) if cur <= d + Duration::from_millis(2) && cur * 2 >= d => {
                    self.mode
                }
                _ => ReadMode::Blocking(Some(d)),
            },
            None => ReadMode::Blocking(None),
        };
        if want != self.mode {
            match want {
                ReadMode::NonBlocking => stream.set_nonblocking(true)?,
                ReadMode::Blocking(t) => {
                    if self.mode == ReadMode::NonBlocking {
                        stream.set_nonblocking(false)?;
                    }
                    stream.set_read_timeout(t)?;
                }
            }
            self.mode = want;
        }
        match stream.read(&mut self.read_buf) {
            Ok(0) => {
                self.decoder.finish()?;
                Err(IpcError::Disconnected)
            }
            Ok(n) => Ok(n),
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => Ok(0),
            Err(e) if e.kind() == ErrorKind::ConnectionReset => Err(IpcError::Disconnected),
            Err(e) => Err(IpcError::Io(e)),
        }
    }
}
