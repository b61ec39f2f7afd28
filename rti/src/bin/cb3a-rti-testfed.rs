//! A small federate run as a separate process by the RTI's tests (and usable by hand):
//!
//! `cb3a-rti-testfed ENDPOINT FEDERATION NAME`
//!
//! Joins, registers one `Vehicle`, becomes time regulating (lookahead 10 µs, never
//! advancing, so it holds constrained federates back until it leaves), prints `READY <object handle>`, then echoes every `Ping` interaction as an update of
//! its object's `position` (payload = the `seq` parameter). A `seq` of `quit` resigns and
//! exits 0. The same code works for `inproc` and `tcp://HOST:PORT`.

use std::process::ExitCode;
use std::time::Duration;

use cb3a_rti::{Callback, LogicalTimeInterval, ResignAction, RtiAmbassador, RtiError};

fn run(endpoint: &str, federation: &str, name: &str) -> Result<(), RtiError> {
    let mut rti = RtiAmbassador::connect_str(endpoint)?;
    rti.join_federation_execution(name, "testfed", federation)?;
    let vehicle = rti.get_object_class_handle("Vehicle")?;
    let position = rti.get_attribute_handle(vehicle, "position")?;
    let ping = rti.get_interaction_class_handle("Ping")?;
    let seq = rti.get_parameter_handle(ping, "seq")?;
    rti.publish_object_class_attributes(vehicle, &[position])?;
    rti.subscribe_interaction_class(ping)?;
    let object = rti.register_object_instance(vehicle)?;
    rti.enable_time_regulation(LogicalTimeInterval(10))?;
    println!("READY {}", object.0);
    loop {
        let mut pings = Vec::new();
        rti.evoke_callbacks(Duration::from_millis(100), |cb| {
            if let Callback::ReceiveInteraction { parameters, .. } = cb {
                pings.extend(parameters.into_iter().filter(|(p, _)| *p == seq).map(|(_, v)| v));
            }
        })?;
        for payload in pings {
            if &payload[..] == b"quit" {
                rti.resign_federation_execution(ResignAction::DeleteObjects)?;
                return Ok(());
            }
            rti.update_attribute_values(object, vec![(position, payload)], b"echo", None)?;
        }
        rti.flush()?;
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let [_, endpoint, federation, name] = args.as_slice() else {
        eprintln!("usage: cb3a-rti-testfed ENDPOINT FEDERATION NAME");
        return ExitCode::from(2);
    };
    match run(endpoint, federation, name) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("cb3a-rti-testfed: {e}");
            ExitCode::FAILURE
        }
    }
}
