//! The RTI's scenario suite (the same as in-process and over native TCP) with every
//! federate an `RtiAmbassador` on `fedpro://`: the Federate Protocol client and server
//! together carry each service the way the core answers it.
//!
//! Left out: the scenarios that compare errors field by field or federate counts
//! (`federation_management`, `handle_lookups`, `objects_and_interactions`, `object_names`,
//! `resign_actions`, `time_errors`). The Federate Protocol carries an exception as its
//! name and a text only, and `reportFederationExecutions` has no federate count, so the
//! client cannot rebuild those fields (docs/fedpro.md, "Differences").
#![allow(clippy::unwrap_used)]

mod scenarios;
mod util;

use cb3a_rti::fedpro::{FedproConfig, FedproServer, spawn_fedpro_server};
use cb3a_rti::*;

fn server() -> (FedproServer, Endpoint) {
    let s = spawn_fedpro_server("127.0.0.1:0", FedproConfig::default(), InProcessRti::new()).unwrap();
    let ep = Endpoint::Fedpro(s.local_addr().to_string());
    (s, ep)
}

macro_rules! over_fedpro {
    ($($name:ident),* $(,)?) => {$(
        #[test]
        fn $name() {
            let (_server, ep) = server();
            scenarios::$name(&ep);
        }
    )*};
}

over_fedpro!(sync_points, time_management, tso_order, next_message_request, ro_held_until_grant);
