//! A CMU IPC 3.9.1 wire-compatible publish/subscribe middleware.
//!
//! - [`wire`]: frame header and incremental decoder;
//! - [`mod@format`] and [`value`]: format strings and the packed marshaller;
//! - [`central::CentralCore`]: central as a sans-IO state machine, driven over TCP by
//!   [`central::start`];
//! - [`native`]: typed structs straight to the packed bytes (the runtime of the code
//!   `cb3a fom gen --ipc` generates);
//! - [`client::Module`]: the blocking client (connect, define, subscribe, publish, listen);
//! - [`embedded`] and [`local`]: the `"inproc"` address, central's core inside the process,
//!   driven on the modules' own threads;
//! - [`sockets`]: TCP and the Unix sockets `/tmp/x_ipc/<port>`, as the real library
//!   chooses between them;
//! - [`mod@bench`]: the routed round-trip and throughput benchmark.
#![cfg_attr(test, allow(clippy::unwrap_used))]

pub mod bench;
pub mod bench_centrals;
pub mod bench_relay;
pub mod central;
pub mod client;
pub mod embedded;
pub mod error;
pub mod format;
pub mod local;
pub mod native;
pub mod protocol;
pub mod sockets;
pub mod value;
pub mod wire;

pub use central::{CentralConfig, CentralHandle, start as start_central};
pub use client::{Listen, Message, Module, ModuleOptions};
pub use error::{FormatError, IpcError, MarshalError, ProtocolError, WireError};
pub use format::{Format, FormatRegistry, Prim, parse_format};
pub use value::{Value, marshal, marshal_to_vec, unmarshal};
pub use wire::ByteOrder;
