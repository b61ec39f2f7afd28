//! Dispatch ids and per-module delivery queues.
//!
//! Central gives every message it handles a dispatch id from one pool shared by all
//! connections. Freed ids are reused last-freed-first: with that rule our ids follow the
//! captured central's exactly (deliveries 2, 0, 1 to the subscriber, 2 to the publisher).

use std::collections::VecDeque;

use crate::wire::ClassId;

#[derive(Debug, Default)]
pub struct DispatchPool {
    free: Vec<i32>,
    next: i32,
}

impl DispatchPool {
    pub fn alloc(&mut self) -> i32 {
        self.free.pop().unwrap_or_else(|| {
            self.next += 1;
            self.next - 1
        })
    }

    pub fn release(&mut self, id: i32) {
        self.free.push(id);
    }
}

/// A message waiting for (or in) delivery to one module.
#[derive(Debug, Clone)]
pub struct Pending {
    pub dispatch: i32,
    pub name: std::sync::Arc<str>,
    pub handler_id: i32,
    pub class_id: ClassId,
    pub body: std::sync::Arc<[u8]>,
    /// For a query: the asking connection and the msgRef its reply must carry.
    pub reply_to: Option<(u64, i32)>,
}

/// A query delivered to a responder, waiting for its class-11 reply.
#[derive(Debug, Clone, Copy)]
pub struct InFlight {
    pub asker: u64,
    pub asker_ref: i32,
    pub responder: u64,
}

/// One module's queue: central sends a module at most `capacity` messages at a time and
/// waits for a SuccessClass acknowledgement (or, for a query, the reply) of one before
/// sending the next. The capacity is 1 unless the module called `IPC_setCapacity`.
#[derive(Debug)]
pub struct ModuleQueue {
    pub outstanding: Vec<i32>,
    pub waiting: VecDeque<Pending>,
    pub capacity: usize,
    /// The outstanding message is a first delivery (it names its message): nothing else
    /// goes to the module until it is handled.
    pub alone: bool,
    /// Bytes of the bodies in `waiting` (what a module that stops reading costs central).
    pub waiting_bytes: usize,
}

impl Default for ModuleQueue {
    fn default() -> Self {
        ModuleQueue {
            outstanding: Vec::new(),
            waiting: VecDeque::new(),
            capacity: 1,
            alone: false,
            waiting_bytes: 0,
        }
    }
}

impl ModuleQueue {
    /// True when a message may go to the module now; `named` = the module already knows
    /// the message's name (otherwise the delivery must be the only one outstanding).
    pub fn can_send(&self, named: bool) -> bool {
        if self.alone {
            return false;
        }
        if named { self.outstanding.len() < self.capacity } else { self.outstanding.is_empty() }
    }

    /// Marks `dispatch` handled; false if it was not outstanding.
    pub fn complete(&mut self, dispatch: i32) -> bool {
        match self.outstanding.iter().position(|d| *d == dispatch) {
            Some(i) => {
                self.outstanding.swap_remove(i);
                if self.outstanding.is_empty() {
                    self.alone = false;
                }
                true
            }
            None => false,
        }
    }

    /// Queues `p`; if `limit` is set and more than `limit` messages of that name would be
    /// waiting, the oldest one is dropped (`IPC_setMsgQueueLength`/limitPending) and its
    /// dispatch id returned for release.
    pub fn enqueue(&mut self, p: Pending, limit: Option<usize>) -> Option<i32> {
        let name = p.name.clone();
        self.waiting_bytes += p.body.len();
        self.waiting.push_back(p);
        let limit = limit?;
        let count = self.waiting.iter().filter(|q| q.name == name).count();
        if count > limit {
            let pos = self.waiting.iter().position(|q| q.name == name)?;
            let dropped = self.waiting.remove(pos)?;
            self.waiting_bytes -= dropped.body.len();
            return Some(dropped.dispatch);
        }
        None
    }

    /// Takes the next waiting message.
    pub fn pop(&mut self) -> Option<Pending> {
        let p = self.waiting.pop_front()?;
        self.waiting_bytes -= p.body.len();
        Some(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pool_reuses_last_freed_first() {
        let mut p = DispatchPool::default();
        let (a, b, c) = (p.alloc(), p.alloc(), p.alloc());
        assert_eq!((a, b, c), (0, 1, 2));
        p.release(b);
        p.release(a);
        p.release(c);
        assert_eq!((p.alloc(), p.alloc(), p.alloc(), p.alloc()), (2, 0, 1, 3));
    }

    #[test]
    fn limit_drops_the_oldest_of_that_name_only() {
        let mk = |d: i32, n: &str| Pending {
            dispatch: d,
            name: n.into(),
            handler_id: 1,
            class_id: ClassId::little(15),
            body: Vec::new().into(),
            reply_to: None,
        };
        let mut q = ModuleQueue::default();
        assert_eq!(q.enqueue(mk(1, "A"), Some(1)), None);
        assert_eq!(q.enqueue(mk(2, "B"), Some(1)), None);
        assert_eq!(q.enqueue(mk(3, "A"), Some(1)), Some(1));
        let left: Vec<i32> = q.waiting.iter().map(|p| p.dispatch).collect();
        assert_eq!(left, vec![2, 3]);
    }
}
