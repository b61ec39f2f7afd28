//! The CB3A / UAVSim federates.
#![cfg_attr(test, allow(clippy::unwrap_used))]

pub mod models;
