//! Central: the sans-IO routing core ([`CentralCore`]) and its TCP driver ([`start`]).

mod core;
mod dispatch;
mod tcp;

pub use self::core::{CentralCore, ConnId, DEFAULT_MAX_QUEUED_BYTES, Output};
pub use tcp::{CentralConfig, CentralHandle, DEFAULT_PORT, start};
