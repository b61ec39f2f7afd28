//! What the tests of every cb3a crate share, so each rule lives once:
//!
//! - [`fixtures`]: where a conformance fixture is (`$FOM_CORPUS`, `$SCXML_W3C`,
//!   `$CB3A_SHARED`), failing instead of skipping under CI, and the count each suite prints;
//! - [`Rng`]: the one seeded generator, so a failure reproduces from its seed;
//! - [`garbage`]: the one garbage-input loop (seeded mutations of sample inputs, a time or
//!   count budget, panics caught and kept as crash files) behind the plain fuzz runs;
//! - [`memory`]: the peak resident memory of a piece of work;
//! - [`SharedBuf`]: an in-memory writer to capture a log and read it back.
#![forbid(unsafe_code)]

mod capture;
pub mod fixtures;
pub mod garbage;
pub mod memory;
mod rng;

pub use capture::SharedBuf;
pub use rng::Rng;
