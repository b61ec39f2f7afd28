//! `RtiAmbassador` over `fedpro://`: a cb3a federate speaking the Federate Protocol to
//! cb3a's server, in one federation with a native (in-process) federate.
#![allow(clippy::unwrap_used)]

mod fedpro_support;

use std::time::Duration;

use cb3a_rti::fedpro::FedproConfig;
use cb3a_rti::*;
use fedpro_support::*;

/// The next callback matching `pred`; the others are kept, in order, in `seen`.
fn next_seen(
    a: &mut RtiAmbassador,
    seen: &mut Vec<Callback>,
    what: &str,
    mut pred: impl FnMut(&Callback) -> bool,
) -> Callback {
    a.wait_for(Duration::from_secs(20), &mut pred, |cb| seen.push(cb))
        .unwrap()
        .unwrap_or_else(|| panic!("no {what}"))
}

fn next(a: &mut RtiAmbassador, what: &str, pred: impl FnMut(&Callback) -> bool) -> Callback {
    next_seen(a, &mut Vec::new(), what, pred)
}

#[test]
fn a_fedpro_federate_and_a_native_federate_share_objects_interactions_and_time() {
    let rti = InProcessRti::new();
    let server = fedpro_server(&rti, FedproConfig::default());
    let endpoint: Endpoint = format!("fedpro://{}", server.local_addr()).parse().unwrap();
    assert_eq!(endpoint.to_string(), format!("fedpro://{}", server.local_addr()));

    let mut remote = RtiAmbassador::connect(&endpoint).unwrap();
    remote.create_federation_execution("Mixed", &[lock_step_fom()]).unwrap();
    let again = remote.create_federation_execution("Mixed", &[lock_step_fom()]);
    assert!(
        matches!(again, Err(RtiError::FederationExecutionAlreadyExists { ref name }) if name == "Mixed"),
        "{again:?}"
    );
    let list = remote.list_federation_executions().unwrap();
    assert_eq!(list.len(), 1);
    assert_eq!((list[0].name.as_str(), list[0].time_implementation.as_str()), ("Mixed", "HLAinteger64Time"));

    let mut native = RtiAmbassador::connect(&Endpoint::in_process(&rti)).unwrap();
    native.join_federation_execution("native", "rust", "Mixed").unwrap();
    let r = remote.join_federation_execution("remote", "rust", "Mixed").unwrap();
    assert_eq!(remote.federate_handle(), Some(r));

    let probe = remote.get_object_class_handle("Probe").unwrap();
    assert_eq!(native.get_object_class_handle("HLAobjectRoot.Probe").unwrap(), probe);
    let seq = remote.get_attribute_handle(probe, "Seq").unwrap();
    assert_eq!(remote.get_attribute_name(probe, seq).unwrap(), "Seq");
    let mark = remote.get_interaction_class_handle("Mark").unwrap();
    let mark_seq = remote.get_parameter_handle(mark, "Seq").unwrap();

    for a in [&mut remote, &mut native] {
        a.publish_object_class_attributes(probe, &[seq]).unwrap();
        a.subscribe_object_class_attributes(probe, &[seq]).unwrap();
        a.publish_interaction_class(mark).unwrap();
        a.subscribe_interaction_class(mark).unwrap();
        a.enable_time_regulation(LogicalTimeInterval(10)).unwrap();
        next(a, "regulation", |cb| matches!(cb, Callback::TimeRegulationEnabled { .. }));
        a.enable_time_constrained().unwrap();
        next(a, "constrained", |cb| matches!(cb, Callback::TimeConstrainedEnabled { .. }));
    }
    let mine = remote.register_object_instance(probe).unwrap();
    let theirs = native.register_object_instance(probe).unwrap();
    assert_eq!(
        remote.get_object_instance_name(mine).unwrap(),
        native.get_object_instance_name(mine).unwrap()
    );

    let mut native_seen = Vec::new();
    for step in 1..=5i64 {
        let t = LogicalTime(step * 10);
        remote
            .update_attribute_values(mine, vec![(seq, step.to_be_bytes().to_vec().into())], b"r", Some(t))
            .unwrap();
        native
            .update_attribute_values(
                theirs,
                vec![(seq, (-step).to_be_bytes().to_vec().into())],
                b"n",
                Some(t),
            )
            .unwrap();
        remote
            .send_interaction(mark, vec![(mark_seq, step.to_be_bytes().to_vec().into())], b"", Some(t))
            .unwrap();
        remote.time_advance_request(t).unwrap();
        native.time_advance_request(t).unwrap();
        for (a, from, value, tag) in [(&mut remote, theirs, -step, b"n"), (&mut native, mine, step, b"r")] {
            let mut seen = Vec::new();
            let cb = next_seen(a, &mut seen, "a reflection", |cb| {
                matches!(cb, Callback::ReflectAttributeValues { .. })
            });
            let Callback::ReflectAttributeValues { object, values, time, order, tag: got, .. } = cb else {
                unreachable!()
            };
            assert_eq!((object, time, order), (from, Some(t), OrderType::TimeStamp));
            assert_eq!(values, vec![(seq, value.to_be_bytes().to_vec().into())]);
            assert_eq!(&got[..], tag);
            next_seen(
                a,
                &mut seen,
                "the grant",
                |cb| matches!(cb, Callback::TimeAdvanceGrant { time } if *time == t),
            );
            if tag == b"r" {
                native_seen.extend(seen);
            }
        }
    }
    assert_eq!(remote.query_logical_time().unwrap(), LogicalTime(50));
    assert_eq!(remote.query_lookahead().unwrap(), LogicalTimeInterval(10));
    let marks: Vec<(Option<LogicalTime>, Vec<u8>)> = native_seen
        .iter()
        .filter_map(|cb| match cb {
            Callback::ReceiveInteraction { class, parameters, time, .. } if *class == mark => {
                Some((*time, parameters[0].1.to_vec()))
            }
            _ => None,
        })
        .collect();
    let want: Vec<_> = (1..=5i64).map(|s| (Some(LogicalTime(s * 10)), s.to_be_bytes().to_vec())).collect();
    assert_eq!(marks, want, "the remote federate's interactions, at their timestamps");

    remote.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
    // The native federate is constrained: the removal comes with its next grant.
    native.time_advance_request(LogicalTime(60)).unwrap();
    next(
        &mut native,
        "removal of the remote federate's object",
        |cb| matches!(cb, Callback::RemoveObjectInstance { object, .. } if *object == mine),
    );
    let refused = remote.destroy_federation_execution("Mixed");
    assert!(matches!(refused, Err(RtiError::FederatesCurrentlyJoined { .. })), "{refused:?}");
    native.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
    remote.destroy_federation_execution("Mixed").unwrap();
    remote.disconnect().unwrap();
}

#[test]
fn listing_federations_over_fedpro_counts_their_members() {
    let rti = InProcessRti::new();
    let server = fedpro_server(&rti, FedproConfig::default());
    let endpoint = Endpoint::Fedpro(server.local_addr().to_string());
    let mut remote = RtiAmbassador::connect(&endpoint).unwrap();
    remote.create_federation_execution("Counted", &[lock_step_fom()]).unwrap();
    remote.create_federation_execution("Empty", &[lock_step_fom()]).unwrap();
    let counts = |a: &mut RtiAmbassador| {
        let mut l: Vec<(String, u32)> =
            a.list_federation_executions().unwrap().into_iter().map(|f| (f.name, f.federate_count)).collect();
        l.sort();
        l
    };
    assert_eq!(counts(&mut remote), [("Counted".to_string(), 0), ("Empty".to_string(), 0)]);
    let mut native = RtiAmbassador::connect(&Endpoint::in_process(&rti)).unwrap();
    native.join_federation_execution("native", "rust", "Counted").unwrap();
    let mut other = RtiAmbassador::connect(&endpoint).unwrap();
    other.join_federation_execution("other", "rust", "Counted").unwrap();
    // Native and Federate Protocol members alike, as the in-process list reports them.
    assert_eq!(counts(&mut remote), [("Counted".to_string(), 2), ("Empty".to_string(), 0)]);
    assert_eq!(counts(&mut remote), counts(&mut native));
    other.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
    assert_eq!(counts(&mut remote), [("Counted".to_string(), 1), ("Empty".to_string(), 0)]);
}
