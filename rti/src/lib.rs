//! cb3a-rti: a lightweight HLA 1516-2010 style Run-Time Infrastructure.
#![cfg_attr(test, allow(clippy::unwrap_used))]

mod ambassador;
pub mod bench;
mod callback;
mod client;
pub mod core;
mod endpoint;
mod error;
mod inproc;
mod server;
mod typed;
mod types;
pub mod wire;

pub use ambassador::RtiAmbassador;
pub use callback::Callback;
pub use endpoint::Endpoint;
pub use error::RtiError;
pub use inproc::InProcessRti;
pub use server::{
    ServerConfig, ServerHandle, run_server, serve, serve_rti, spawn_server, spawn_server_for,
    spawn_server_with,
};
pub use typed::{InteractionClassBinding, ObjectClassBinding};
pub use types::*;
