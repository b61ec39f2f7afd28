//! Shared test harness: a hand-built FOM and a federate wrapper that records callbacks.
#![allow(dead_code, clippy::unwrap_used)]

pub mod child;
pub mod pki;
pub mod raw;

use std::sync::Arc;
use std::time::Duration;

use cb3a_fom::{Attribute, Dialect, InteractionClass, ObjectClass, ObjectModel, Order, Parameter};
use cb3a_rti::*;

fn attr(name: &str, order: Order) -> Attribute {
    Attribute {
        name: name.into(),
        datatype: "HLAopaqueData".into(),
        update_type: Default::default(),
        update_condition: String::new(),
        ownership: String::new(),
        sharing: Default::default(),
        transportation: "HLAreliable".into(),
        order,
        dimensions: Vec::new(),
        semantics: String::new(),
        location: Default::default(),
    }
}

fn class(name: &str, qualified: &str, parent: Option<usize>, attributes: Vec<Attribute>) -> ObjectClass {
    ObjectClass {
        name: name.into(),
        qualified_name: qualified.into(),
        parent,
        sharing: Default::default(),
        semantics: String::new(),
        attributes,
        location: Default::default(),
    }
}

fn interaction(
    name: &str,
    qualified: &str,
    parent: Option<usize>,
    order: Order,
    params: &[&str],
) -> InteractionClass {
    InteractionClass {
        name: name.into(),
        qualified_name: qualified.into(),
        parent,
        sharing: Default::default(),
        transportation: "HLAreliable".into(),
        order,
        dimensions: Vec::new(),
        semantics: String::new(),
        parameters: params
            .iter()
            .map(|p| Parameter {
                name: (*p).into(),
                datatype: "HLAopaqueData".into(),
                semantics: String::new(),
                location: Default::default(),
            })
            .collect(),
        location: Default::default(),
    }
}

/// Vehicle(position TSO, name RO) <- Aircraft(altitude TSO); Ping(seq) RO; Event(data) TSO.
pub fn model() -> Arc<ObjectModel> {
    let mut m = ObjectModel::empty(Dialect::Ieee1516_2010);
    m.object_classes.push(class(
        "HLAobjectRoot",
        "HLAobjectRoot",
        None,
        vec![attr("HLAprivilegeToDeleteObject", Order::Receive)],
    ));
    m.object_classes.push(class(
        "Vehicle",
        "HLAobjectRoot.Vehicle",
        Some(0),
        vec![attr("position", Order::TimeStamp), attr("name", Order::Receive)],
    ));
    m.object_classes.push(class(
        "Aircraft",
        "HLAobjectRoot.Vehicle.Aircraft",
        Some(1),
        vec![attr("altitude", Order::TimeStamp)],
    ));
    m.interaction_classes.push(interaction(
        "HLAinteractionRoot",
        "HLAinteractionRoot",
        None,
        Order::Receive,
        &[],
    ));
    m.interaction_classes.push(interaction(
        "Ping",
        "HLAinteractionRoot.Ping",
        Some(0),
        Order::Receive,
        &["seq"],
    ));
    m.interaction_classes.push(interaction(
        "Event",
        "HLAinteractionRoot.Event",
        Some(0),
        Order::TimeStamp,
        &["data"],
    ));
    Arc::new(m)
}

/// The same FOM as XML (for TCP, where the model must travel as text).
pub const FOM_XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<objectModel xmlns="http://standards.ieee.org/IEEE1516-2010">
  <modelIdentification><name>rti-test</name><type>FOM</type><version>1</version></modelIdentification>
  <objects>
    <objectClass><name>HLAobjectRoot</name>
      <objectClass><name>Vehicle</name><sharing>PublishSubscribe</sharing>
        <attribute><name>position</name><dataType>HLAopaqueData</dataType><updateType>Conditional</updateType><updateCondition>NA</updateCondition><ownership>NoTransfer</ownership><sharing>PublishSubscribe</sharing><transportation>HLAreliable</transportation><order>TimeStamp</order></attribute>
        <attribute><name>name</name><dataType>HLAopaqueData</dataType><updateType>Conditional</updateType><updateCondition>NA</updateCondition><ownership>NoTransfer</ownership><sharing>PublishSubscribe</sharing><transportation>HLAreliable</transportation><order>Receive</order></attribute>
        <objectClass><name>Aircraft</name><sharing>PublishSubscribe</sharing>
          <attribute><name>altitude</name><dataType>HLAopaqueData</dataType><updateType>Conditional</updateType><updateCondition>NA</updateCondition><ownership>NoTransfer</ownership><sharing>PublishSubscribe</sharing><transportation>HLAreliable</transportation><order>TimeStamp</order></attribute>
        </objectClass>
      </objectClass>
    </objectClass>
  </objects>
  <interactions>
    <interactionClass><name>HLAinteractionRoot</name>
      <interactionClass><name>Ping</name><sharing>PublishSubscribe</sharing><transportation>HLAreliable</transportation><order>Receive</order>
        <parameter><name>seq</name><dataType>HLAopaqueData</dataType></parameter>
      </interactionClass>
      <interactionClass><name>Event</name><sharing>PublishSubscribe</sharing><transportation>HLAreliable</transportation><order>TimeStamp</order>
        <parameter><name>data</name><dataType>HLAopaqueData</dataType></parameter>
      </interactionClass>
    </interactionClass>
  </interactions>
</objectModel>
"#;

/// A federate under test: its ambassador plus every callback it has received.
pub struct Fed {
    pub rti: RtiAmbassador,
    pub got: Vec<Callback>,
}

impl Fed {
    pub fn connect(ep: &Endpoint) -> Fed {
        Fed { rti: RtiAmbassador::connect(ep).unwrap(), got: Vec::new() }
    }

    pub fn join(ep: &Endpoint, federation: &str, name: &str) -> Fed {
        let mut f = Fed::connect(ep);
        f.rti.join_federation_execution(name, "test", federation).unwrap();
        f
    }

    /// Polls once (no wait).
    pub fn poll(&mut self) -> usize {
        let got = &mut self.got;
        self.rti.evoke_callbacks(Duration::ZERO, |cb| got.push(cb)).unwrap()
    }

    /// Waits (bounded) until a callback matching `pred` has arrived; returns it.
    pub fn wait(&mut self, pred: impl Fn(&Callback) -> bool) -> Callback {
        if let Some(i) = self.got.iter().position(&pred) {
            return self.got.remove(i);
        }
        let got = &mut self.got;
        self.rti
            .wait_for(Duration::from_secs(10), &pred, |cb| got.push(cb))
            .unwrap()
            .unwrap_or_else(|| panic!("timed out waiting; have {:?}", self.got))
    }

    pub fn wait_grant(&mut self, t: i64) {
        self.wait(|c| matches!(c, Callback::TimeAdvanceGrant { time } if time.0 == t));
    }

    pub fn take(&mut self) -> Vec<Callback> {
        std::mem::take(&mut self.got)
    }

    pub fn grants(&self) -> Vec<i64> {
        self.got
            .iter()
            .filter_map(|c| match c {
                Callback::TimeAdvanceGrant { time } => Some(time.0),
                _ => None,
            })
            .collect()
    }
}

/// Handles of the test FOM as seen by one federate.
pub struct Handles {
    pub vehicle: ObjectClassHandle,
    pub aircraft: ObjectClassHandle,
    pub position: AttributeHandle,
    pub name: AttributeHandle,
    pub altitude: AttributeHandle,
    pub ping: InteractionClassHandle,
    pub seq: ParameterHandle,
    pub event: InteractionClassHandle,
    pub data: ParameterHandle,
}

pub fn handles(rti: &mut RtiAmbassador) -> Handles {
    let vehicle = rti.get_object_class_handle("Vehicle").unwrap();
    let aircraft = rti.get_object_class_handle("HLAobjectRoot.Vehicle.Aircraft").unwrap();
    let ping = rti.get_interaction_class_handle("Ping").unwrap();
    let event = rti.get_interaction_class_handle("HLAinteractionRoot.Event").unwrap();
    Handles {
        vehicle,
        aircraft,
        position: rti.get_attribute_handle(vehicle, "position").unwrap(),
        name: rti.get_attribute_handle(vehicle, "name").unwrap(),
        altitude: rti.get_attribute_handle(aircraft, "altitude").unwrap(),
        ping,
        seq: rti.get_parameter_handle(ping, "seq").unwrap(),
        event,
        data: rti.get_parameter_handle(event, "data").unwrap(),
    }
}

/// In-process RTIs that TCP test servers serve, by server address.
static BACKING: std::sync::Mutex<Vec<(String, InProcessRti)>> = std::sync::Mutex::new(Vec::new());

/// A TCP server on 127.0.0.1:0 over its own in-process RTI (registered for [`create`]).
pub fn tcp_server() -> ServerHandle {
    tcp_server_with(ServerConfig::default())
}

/// As [`tcp_server`] with explicit settings.
pub fn tcp_server_with(config: ServerConfig) -> ServerHandle {
    let rti = InProcessRti::new();
    let s = spawn_server_for("127.0.0.1:0", config, rti.clone()).unwrap();
    BACKING.lock().unwrap().push((s.local_addr().to_string(), rti));
    s
}

/// The in-process RTI behind `ep`: itself, or the one a [`tcp_server`] serves (the newest
/// entry: a port can be reused by a later server once one has stopped).
pub fn backing(ep: &Endpoint) -> Option<InProcessRti> {
    match ep {
        Endpoint::InProcess(rti) => Some(rti.clone()),
        Endpoint::Tcp(addr) | Endpoint::Tls(addr) => {
            BACKING.lock().unwrap().iter().rev().find(|(a, _)| a == addr).map(|(_, rti)| rti.clone())
        }
        Endpoint::Fedpro(_) | Endpoint::Fedpros(_) => None,
    }
}

/// A healthy federate keeps being served: a synchronization point it registers is announced.
pub fn still_served(good: &mut Fed, label: &str) {
    good.rti.register_federation_synchronization_point(label, b"", None).unwrap();
    good.wait(|c| matches!(c, Callback::AnnounceSynchronizationPoint { label: l, .. } if l == label));
}

/// Creates `name` on `ep` from the hand-built model: directly in-process, or through the
/// in-process RTI behind a [`tcp_server`]; otherwise as XML over TCP.
pub fn create(ep: &Endpoint, name: &str, options: FederationOptions) {
    match backing(ep).map(|rti| Endpoint::in_process(&rti)) {
        Some(local) => {
            let mut a = RtiAmbassador::connect(&local).unwrap();
            a.create_federation_execution_with_model(name, model(), options).unwrap();
            a.disconnect().unwrap();
        }
        None => {
            let mut a = RtiAmbassador::connect(ep).unwrap();
            a.create_federation_execution_with(name, &[FomModule::new("rti-test.xml", FOM_XML)], options)
                .unwrap();
            a.disconnect().unwrap();
        }
    }
}

pub fn bytes(b: &[u8]) -> prost::bytes::Bytes {
    prost::bytes::Bytes::copy_from_slice(b)
}

pub fn t(us: i64) -> LogicalTime {
    LogicalTime(us)
}

pub fn la(us: i64) -> LogicalTimeInterval {
    LogicalTimeInterval(us)
}
