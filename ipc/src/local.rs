//! The in-process transport behind the `"inproc"` address: central's sans-IO core
//! ([`CentralCore`]) shared by the modules of this process and driven on their own
//! threads. A module's write runs central's routing for those bytes under one lock and
//! leaves the frames for each recipient in that recipient's inbox; a read takes from its
//! inbox (waiting on a condition variable when it is empty). The frames are byte for byte
//! those a `central` process would send, with the same acknowledgement and capacity
//! rules, but there is no socket, no system call and no hand-off to a central thread:
//! the runner of a one-process federation publishes and the step's messages are already
//! in every subscriber's inbox.

use foldhash::{HashMap, HashSet};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use crate::central::{CentralCore, ConnId, Output};
use crate::error::IpcError;

/// Central's core and every connection's undelivered bytes.
#[derive(Debug, Default)]
struct State {
    core: CentralCore,
    inbox: HashMap<ConnId, Vec<u8>>,
    /// Connections central closed: their inbox drains, then reads say `Disconnected`.
    closed: HashSet<ConnId>,
    out: Vec<Output>,
    /// Readers blocked on the condition variable: without any, routing wakes nobody
    /// (`notify_all` is a system call even when no one waits).
    waiting: usize,
}

/// An in-process central that modules reach with `Module::connect(name, "inproc")`.
#[derive(Debug, Default)]
pub struct LocalCentral {
    state: Mutex<State>,
    /// Signalled whenever bytes land in some inbox or a connection closes.
    arrived: Condvar,
}

impl LocalCentral {
    pub fn new() -> Arc<LocalCentral> {
        Arc::new(LocalCentral::default())
    }

    /// A module's view of central would be lost with a poisoned lock; the state itself
    /// stays consistent (every update is a whole frame), so a panic elsewhere must not
    /// take the other modules down.
    fn lock(&self) -> MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// Opens a connection; its inbox starts with central's bootstrap blob.
    pub(crate) fn open(self: &Arc<Self>) -> LocalPort {
        let mut s = self.lock();
        let (conn, boot) = s.core.open();
        s.inbox.insert(conn, boot);
        LocalPort { hub: Arc::clone(self), conn, open: true }
    }

    /// Number of modules connected.
    pub fn connection_count(&self) -> usize {
        self.lock().core.connection_count()
    }
}

/// Hands central's outputs to their connections' inboxes.
fn dispatch(s: &mut State) -> bool {
    let mut woke = false;
    let outputs = std::mem::take(&mut s.out);
    for o in &outputs {
        match o {
            Output::Send { conn, bytes } => {
                if let Some(q) = s.inbox.get_mut(conn) {
                    q.extend_from_slice(bytes);
                    woke = true;
                }
            }
            Output::Close { conn, .. } => {
                s.closed.insert(*conn);
                woke = true;
            }
        }
    }
    let mut outputs = outputs;
    for o in outputs.drain(..) {
        if let Output::Send { bytes, .. } = o {
            s.core.recycle(bytes);
        }
    }
    s.out = outputs;
    woke
}

/// One module's connection to a [`LocalCentral`].
#[derive(Debug)]
pub(crate) struct LocalPort {
    hub: Arc<LocalCentral>,
    conn: ConnId,
    open: bool,
}

impl LocalPort {
    /// Central receives `bytes` from this module, routing them at once.
    pub(crate) fn write(&mut self, bytes: &[u8]) -> Result<(), IpcError> {
        let mut s = self.hub.lock();
        if !self.open || s.closed.contains(&self.conn) {
            return Err(IpcError::Disconnected);
        }
        let State { core, out, .. } = &mut *s;
        core.receive(self.conn, bytes, out);
        if dispatch(&mut s) && s.waiting > 0 {
            self.hub.arrived.notify_all();
        }
        Ok(())
    }

    /// Takes what waits for this module into `buf`. `None` blocks; `Some(d)` waits at
    /// most `d` and returns 0 on timeout. After central closed the connection (and the
    /// bytes before the close are read) it is `Disconnected`.
    pub(crate) fn read(&mut self, buf: &mut [u8], timeout: Option<Duration>) -> Result<usize, IpcError> {
        let deadline = timeout.map(|d| Instant::now() + d);
        let mut s = self.hub.lock();
        loop {
            if let Some(q) = s.inbox.get_mut(&self.conn)
                && !q.is_empty()
            {
                let n = q.len().min(buf.len());
                buf[..n].copy_from_slice(&q[..n]);
                q.drain(..n);
                return Ok(n);
            }
            if !self.open || s.closed.contains(&self.conn) {
                return Err(IpcError::Disconnected);
            }
            let left = deadline.map(|at| at.saturating_duration_since(Instant::now()));
            if left.is_some_and(|l| l.is_zero()) {
                return Ok(0);
            }
            s.waiting += 1;
            s = match left {
                None => self.hub.arrived.wait(s).unwrap_or_else(std::sync::PoisonError::into_inner),
                Some(left) => {
                    let waited = self.hub.arrived.wait_timeout(s, left);
                    waited.unwrap_or_else(std::sync::PoisonError::into_inner).0
                }
            };
            s.waiting -= 1;
        }
    }

    /// The module hangs up: central drops its subscriptions, as for a closed socket.
    pub(crate) fn close(&mut self) {
        if !std::mem::replace(&mut self.open, false) {
            return;
        }
        let mut s = self.hub.lock();
        let State { core, out, .. } = &mut *s;
        core.closed(self.conn, out);
        s.inbox.remove(&self.conn);
        s.closed.remove(&self.conn);
        if dispatch(&mut s) && s.waiting > 0 {
            self.hub.arrived.notify_all();
        }
    }
}

impl Drop for LocalPort {
    fn drop(&mut self) {
        self.close();
    }
}

#[cfg(test)]
mod tests {
    use std::time::{Duration, Instant};

    use crate::embedded::INPROC;
    use crate::{Listen, Module, Value};

    #[test]
    fn a_module_waiting_in_listen_on_another_thread_wakes_when_a_message_is_routed() {
        let mut sub = Module::connect("local-sub", INPROC).unwrap();
        sub.define_msg("LOCAL_WAKE", "{int, string}").unwrap();
        sub.subscribe_queued("LOCAL_WAKE").unwrap();
        let waiter = std::thread::spawn(move || {
            let t = Instant::now();
            let r = sub.listen(Duration::from_secs(20)).unwrap();
            let m = sub.take_message().map(|m| m.value().unwrap());
            (r, m, t.elapsed())
        });
        std::thread::sleep(Duration::from_millis(100));
        let mut publisher = Module::connect("local-pub", INPROC).unwrap();
        publisher.define_msg("LOCAL_WAKE", "{int, string}").unwrap();
        let v = Value::Struct(vec![Value::Int(5), Value::String("woken".into())]);
        publisher.publish("LOCAL_WAKE", &v).unwrap();
        let (r, m, waited) = waiter.join().unwrap();
        assert_eq!(r, Listen::Handled(1));
        assert_eq!(m, Some(v));
        assert!(waited < Duration::from_secs(10), "listen woke only after {waited:?}");
    }

    #[test]
    fn a_dropped_module_is_gone_from_central_like_a_closed_socket() {
        let mut watcher = Module::connect("local-watcher", INPROC).unwrap();
        watcher.define_msg("LOCAL_GONE", "int").unwrap();
        let mut sub = Module::connect("local-gone", INPROC).unwrap();
        sub.define_msg("LOCAL_GONE", "int").unwrap();
        sub.subscribe_queued("LOCAL_GONE").unwrap();
        assert_eq!(watcher.handlers("LOCAL_GONE").unwrap(), vec!["local-gone".to_string()]);
        drop(sub);
        assert!(watcher.handlers("LOCAL_GONE").unwrap().is_empty());
        // Publishing to nobody is fine, and the publisher's own connection stays up.
        watcher.publish("LOCAL_GONE", &Value::Int(1)).unwrap();
        assert_eq!(watcher.listen(Duration::ZERO).unwrap(), Listen::Timeout);
    }
}
