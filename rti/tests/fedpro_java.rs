//! Java federates on Pitch's reference Federate Protocol client (`$CB3A_SHARED/fedpro/lib`)
//! against cb3a's Federate Protocol server, in one federation with Rust federates.
//! Under CI a missing javac or client jar fails these tests.
#![allow(clippy::unwrap_used)]

mod fedpro_support;

use std::time::{Duration, Instant};

use cb3a_rti::fedpro::FedproConfig;
use cb3a_rti::*;
use fedpro_support::*;

const LONG: Duration = Duration::from_secs(60);

/// Joins `federation` once a Java federate has created it.
fn join_when_created(a: &mut RtiAmbassador, name: &str, federation: &str) -> FederateHandle {
    let deadline = Instant::now() + LONG;
    loop {
        match a.join_federation_execution(name, "rust", federation) {
            Ok(h) => return h,
            Err(RtiError::FederationExecutionDoesNotExist { .. }) if Instant::now() < deadline => {
                std::thread::sleep(Duration::from_millis(20));
            }
            Err(e) => panic!("join {federation}: {e}"),
        }
    }
}

/// Waits for a callback matching `pred`, keeping the others in `log`.
fn wait(
    a: &mut RtiAmbassador,
    log: &mut Vec<Callback>,
    what: &str,
    pred: impl FnMut(&Callback) -> bool,
) -> Callback {
    match a.wait_for(LONG, pred, |cb| log.push(cb)).unwrap() {
        Some(cb) => cb,
        None => panic!("no {what}; callbacks seen: {log:?}"),
    }
}

#[test]
fn java_chat_federate_and_rust_federate_exchange_messages_in_one_federation() {
    let Some(java) = Java::compile(&["ChatPeer.java"]) else { return };
    let rti = InProcessRti::new();
    let server = fedpro_server(&rti, FedproConfig::default());
    let fom = java.fedpro.join("reference/Chat-evolved.xml");
    let count = 3;
    let peer = java.spawn(
        "ChatPeer",
        &[server.local_addr().to_string(), fom.display().to_string(), "java".into(), count.to_string()],
        &[],
    );

    let mut a = RtiAmbassador::connect(&Endpoint::in_process(&rti)).unwrap();
    join_when_created(&mut a, "rust", "ChatRoom");
    let communication = a.get_interaction_class_handle("Communication").unwrap();
    let text = a.get_parameter_handle(communication, "Message").unwrap();
    let sender = a.get_parameter_handle(communication, "Sender").unwrap();
    let participant = a.get_object_class_handle("Participant").unwrap();
    let name = a.get_attribute_handle(participant, "Name").unwrap();
    a.subscribe_interaction_class(communication).unwrap();
    a.publish_interaction_class(communication).unwrap();
    a.subscribe_object_class_attributes(participant, &[name]).unwrap();
    a.publish_object_class_attributes(participant, &[name]).unwrap();

    let mut log = Vec::new();
    let found = wait(
        &mut a,
        &mut log,
        "discovery of the Java participant",
        |cb| matches!(cb, Callback::DiscoverObjectInstance { name, .. } if name == "java"),
    );
    let Callback::DiscoverObjectInstance { object: java_object, .. } = found else { unreachable!() };
    let reflected = wait(
        &mut a,
        &mut log,
        "the Java participant's name",
        |cb| matches!(cb, Callback::ReflectAttributeValues { object, .. } if *object == java_object),
    );
    let Callback::ReflectAttributeValues { values, .. } = reflected else { unreachable!() };
    assert_eq!(values.len(), 1);
    assert_eq!(values[0].0, name);
    assert_eq!(
        decode_unicode_string(&values[0].1).as_deref(),
        Some("java"),
        "HLAunicodeString as Java encoded it"
    );

    a.reserve_object_instance_name("rust").unwrap();
    wait(&mut a, &mut log, "the name reservation", |cb| {
        matches!(cb, Callback::ObjectInstanceNameReservationSucceeded { .. })
    });
    let me = a.register_object_instance_with_name(participant, "rust").unwrap();
    a.update_attribute_values(me, vec![(name, unicode_string("rust").into())], b"", None).unwrap();
    for i in 0..count {
        let params = vec![
            (text, unicode_string(&format!("hello {i} from Rust")).into()),
            (sender, unicode_string("rust").into()),
        ];
        a.send_interaction(communication, params, b"", None).unwrap();
    }
    a.flush().unwrap();

    let mut messages = Vec::new();
    while messages.len() < count {
        let cb = wait(&mut a, &mut log, "a message from Java", |cb| {
            matches!(cb, Callback::ReceiveInteraction { .. })
        });
        let Callback::ReceiveInteraction { class, parameters, producer, .. } = cb else { unreachable!() };
        assert_eq!(class, communication);
        assert_ne!(Some(producer), a.federate_handle());
        let get =
            |h| parameters.iter().find(|(p, _)| *p == h).and_then(|(_, v)| decode_unicode_string(v)).unwrap();
        messages.push(format!("{}: {}", get(sender), get(text)));
    }
    let expected: Vec<String> = (0..count).map(|i| format!("java: hello {i} from Java, ünïcode")).collect();
    assert_eq!(messages, expected);

    // Java resigns with DELETE_OBJECTS_THEN_DIVEST: its participant goes away.
    wait(
        &mut a,
        &mut log,
        "removal of the Java participant",
        |cb| matches!(cb, Callback::RemoveObjectInstance { object, .. } if *object == java_object),
    );
    let lines = peer.finish(LONG);
    let received: Vec<&String> = lines.iter().filter(|l| l.starts_with("RECEIVED")).collect();
    let want: Vec<String> = (0..count).map(|i| format!("RECEIVED rust: hello {i} from Rust")).collect();
    assert_eq!(received, want.iter().collect::<Vec<_>>(), "Java printed:\n{}", lines.join("\n"));
    assert!(lines.contains(&"DISCOVERED rust".to_string()), "{lines:?}");
    assert!(lines.contains(&"REFLECTED rust".to_string()), "{lines:?}");
    assert!(lines.contains(&"DESTROY refused: FederatesCurrentlyJoined".to_string()), "{lines:?}");
    assert_eq!(lines.last().map(String::as_str), Some("DONE"));

    a.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
    a.destroy_federation_execution("ChatRoom").unwrap();
}
