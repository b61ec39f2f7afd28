//! The typed layer with structs shaped like `cb3a-codegen` output (written by hand here,
//! so this test does not depend on the generator).
#![allow(clippy::unwrap_used)]

mod util;

use cb3a_fom::codec::DecodeError;
use cb3a_fom::typed::{HlaAttributeUpdate, HlaInteractionClass, HlaObjectClass, unknown_index};
use cb3a_rti::*;
use util::*;

#[derive(Debug, Clone, Default, PartialEq)]
struct Vehicle {
    position: Vec<u8>,
    name: Vec<u8>,
}

#[derive(Debug, Clone, Default, PartialEq)]
struct VehicleUpdate {
    position: Option<Vec<u8>>,
    name: Option<Vec<u8>>,
}

impl HlaAttributeUpdate for VehicleUpdate {
    fn encode_attributes(&self, out: &mut Vec<(usize, Vec<u8>)>) {
        if let Some(p) = &self.position {
            out.push((0, p.clone()));
        }
        if let Some(n) = &self.name {
            out.push((1, n.clone()));
        }
    }

    fn decode_attribute(&mut self, index: usize, bytes: &[u8]) -> Result<(), DecodeError> {
        match index {
            0 if bytes.len() == 3 => self.position = Some(bytes.to_vec()),
            0 => return Err(DecodeError::TrailingBytes { at: 3, count: bytes.len().saturating_sub(3) }),
            1 => self.name = Some(bytes.to_vec()),
            i => return Err(unknown_index("Vehicle", "attribute", i)),
        }
        Ok(())
    }

    fn is_empty(&self) -> bool {
        self.position.is_none() && self.name.is_none()
    }
}

impl HlaObjectClass for Vehicle {
    const CLASS_NAME: &'static str = "HLAobjectRoot.Vehicle";
    const ATTRIBUTE_NAMES: &'static [&'static str] = &["position", "name"];
    type Update = VehicleUpdate;

    fn to_update(&self) -> VehicleUpdate {
        VehicleUpdate { position: Some(self.position.clone()), name: Some(self.name.clone()) }
    }

    fn apply(&mut self, u: &VehicleUpdate) {
        if let Some(p) = &u.position {
            self.position = p.clone();
        }
        if let Some(n) = &u.name {
            self.name = n.clone();
        }
    }
}

#[derive(Debug, Clone, Default, PartialEq)]
struct Ping {
    seq: Vec<u8>,
}

impl HlaInteractionClass for Ping {
    const CLASS_NAME: &'static str = "HLAinteractionRoot.Ping";
    const PARAMETER_NAMES: &'static [&'static str] = &["seq"];

    fn encode_parameters(&self, out: &mut Vec<(usize, Vec<u8>)>) {
        out.push((0, self.seq.clone()));
    }

    fn decode_parameters(values: &[(usize, &[u8])]) -> Result<Self, DecodeError> {
        let mut p = Ping::default();
        for &(i, b) in values {
            match i {
                0 => p.seq = b.to_vec(),
                i => return Err(unknown_index("Ping", "parameter", i)),
            }
        }
        Ok(p)
    }
}

#[derive(Debug, Clone, Default)]
struct Missing;

impl HlaInteractionClass for Missing {
    const CLASS_NAME: &'static str = "HLAinteractionRoot.Missing";
    const PARAMETER_NAMES: &'static [&'static str] = &[];
    fn encode_parameters(&self, _: &mut Vec<(usize, Vec<u8>)>) {}
    fn decode_parameters(_: &[(usize, &[u8])]) -> Result<Self, DecodeError> {
        Ok(Missing)
    }
}

#[test]
fn typed_register_update_reflect_and_interactions() {
    let ep = Endpoint::in_process(&InProcessRti::new());
    create(&ep, "typed", FederationOptions::default());
    let mut a = Fed::join(&ep, "typed", "a");
    let mut b = Fed::join(&ep, "typed", "b");
    let va = a.rti.bind_object_class::<Vehicle>().unwrap();
    let vb = b.rti.bind_object_class::<Vehicle>().unwrap();
    a.rti.publish_object_class(&va).unwrap();
    b.rti.subscribe_object_class(&vb).unwrap();
    let obj = a.rti.register(&va).unwrap();
    b.wait(|c| matches!(c, Callback::DiscoverObjectInstance { .. }));
    let full = Vehicle { position: b"xyz".to_vec(), name: b"uav".to_vec() };
    a.rti.update(&va, obj, &full.to_update(), b"", None).unwrap();
    let r = b.wait(|c| matches!(c, Callback::ReflectAttributeValues { .. }));
    let Callback::ReflectAttributeValues { values, .. } = r else { unreachable!() };
    let mut mirror = Vehicle::default();
    mirror.apply(&vb.decode(&values).unwrap());
    assert_eq!(mirror, full);
    // A partial update carries only what is present.
    a.rti
        .update(&va, obj, &VehicleUpdate { name: Some(b"new".to_vec()), ..Default::default() }, b"", None)
        .unwrap();
    let r = b.wait(|c| matches!(c, Callback::ReflectAttributeValues { .. }));
    let Callback::ReflectAttributeValues { values, .. } = r else { unreachable!() };
    assert_eq!(values.len(), 1);
    mirror.apply(&vb.decode(&values).unwrap());
    assert_eq!(mirror.name, b"new");
    // Bytes that do not decode are a typed error naming the class.
    a.rti.update_attribute_values(obj, vec![(va.attributes[0], bytes(b"toolong"))], b"", None).unwrap();
    let r = b.wait(|c| matches!(c, Callback::ReflectAttributeValues { .. }));
    let Callback::ReflectAttributeValues { values, .. } = r else { unreachable!() };
    let e = vb.decode(&values).unwrap_err();
    assert!(
        matches!(&e, RtiError::CouldNotDecode { class, .. } if class == "HLAobjectRoot.Vehicle"),
        "{e:?}"
    );

    let pa = a.rti.bind_interaction_class::<Ping>().unwrap();
    let pb = b.rti.bind_interaction_class::<Ping>().unwrap();
    a.rti.publish_interaction_class(pa.class).unwrap();
    b.rti.subscribe_interaction_class(pb.class).unwrap();
    a.rti.send(&pa, &Ping { seq: b"42".to_vec() }, b"", None).unwrap();
    let r = b.wait(|c| matches!(c, Callback::ReceiveInteraction { .. }));
    let Callback::ReceiveInteraction { parameters, .. } = r else { unreachable!() };
    assert_eq!(pb.decode(&parameters).unwrap(), Ping { seq: b"42".to_vec() });

    let e = a.rti.bind_interaction_class::<Missing>().unwrap_err();
    assert_eq!(e.hla_name(), "NameNotFound");
}
