//! Who is in the federation, learnt from the RTI's MOM: one `HLAmanager.HLAfederate`
//! object per joined federate, discovered when it joins and removed when it resigns or its
//! connection drops. The start barrier waits for every expected member here; a member
//! whose object disappears is gone.

use std::collections::{BTreeMap, BTreeSet};
use std::time::Instant;

use cb3a_fom::codec::Decoder;
use cb3a_fom::codec::support::decode_unicode_string;
use cb3a_rti::{
    AttributeHandle, FederateHandle, ObjectClassHandle, ObjectInstanceHandle, RtiAmbassador, RtiError,
};

const FEDERATE_CLASS: &str = "HLAmanager.HLAfederate";

#[derive(Debug)]
pub(super) struct Peers {
    class: ObjectClassHandle,
    name_attr: AttributeHandle,
    handle_attr: AttributeHandle,
    /// Every member of the mission, this one included.
    expected: BTreeSet<String>,
    /// Discovered `HLAfederate` objects and, once reflected, whom they stand for.
    objects: BTreeMap<ObjectInstanceHandle, Option<(String, FederateHandle)>>,
    /// Expected members whose object was removed.
    lost: Vec<String>,
    since: Instant,
}

impl Peers {
    /// Subscribes to the `HLAfederate` objects' name and handle.
    pub fn subscribe(amb: &mut RtiAmbassador, expected: BTreeSet<String>) -> Result<Peers, RtiError> {
        let class = amb.get_object_class_handle(FEDERATE_CLASS)?;
        let name_attr = amb.get_attribute_handle(class, "HLAfederateName")?;
        let handle_attr = amb.get_attribute_handle(class, "HLAfederateHandle")?;
        amb.subscribe_object_class_attributes(class, &[name_attr, handle_attr])?;
        Ok(Peers {
            class,
            name_attr,
            handle_attr,
            expected,
            objects: BTreeMap::new(),
            lost: Vec::new(),
            since: Instant::now(),
        })
    }

    /// A discovery: when it is a federate's MOM object, asks the RTI for its name and
    /// handle (the RTI reflects them at once). Returns whether the object was one.
    pub fn discovered(
        &mut self,
        amb: &mut RtiAmbassador,
        object: ObjectInstanceHandle,
        class: ObjectClassHandle,
    ) -> Result<bool, RtiError> {
        if class != self.class {
            return Ok(false);
        }
        self.objects.insert(object, None);
        amb.request_attribute_value_update(object, &[self.name_attr, self.handle_attr], b"peers")?;
        Ok(true)
    }

    /// A reflection: records whom a MOM object stands for. Returns whether it was one.
    pub fn reflected(
        &mut self,
        object: ObjectInstanceHandle,
        values: &[(AttributeHandle, prost::bytes::Bytes)],
    ) -> bool {
        let Some(slot) = self.objects.get_mut(&object) else { return false };
        let get = |a: AttributeHandle| values.iter().find(|(x, _)| *x == a).map(|(_, v)| v.as_ref());
        let name = get(self.name_attr).and_then(|v| {
            let mut dec = Decoder::new(v);
            decode_unicode_string(&mut dec).ok()
        });
        let handle = get(self.handle_attr).and_then(decode_handle);
        match (name, handle, slot.as_ref()) {
            (Some(n), Some(h), _) => *slot = Some((n, h)),
            (Some(n), None, Some((_, h))) => *slot = Some((n, *h)),
            (None, Some(h), Some((n, _))) => *slot = Some((n.clone(), h)),
            _ => {}
        }
        true
    }

    /// A removal: an expected member whose object goes has left the federation.
    /// Returns whether the object was a MOM one.
    pub fn removed(&mut self, object: ObjectInstanceHandle) -> bool {
        let Some(slot) = self.objects.remove(&object) else { return false };
        if let Some((name, _)) = slot.filter(|(n, _)| self.expected.contains(n)) {
            self.lost.push(name);
        }
        true
    }

    /// Expected members not seen joined yet, by name.
    pub fn missing(&self) -> Vec<String> {
        let seen: BTreeSet<&str> = self.objects.values().flatten().map(|(n, _)| n.as_str()).collect();
        self.expected.iter().filter(|n| !seen.contains(n.as_str())).cloned().collect()
    }

    /// Handles of the expected members (all of them once [`Self::missing`] is empty).
    pub fn handles(&self) -> Vec<FederateHandle> {
        self.objects.values().flatten().filter(|(n, _)| self.expected.contains(n)).map(|(_, h)| *h).collect()
    }

    /// Members that left, in the order their objects were removed.
    pub fn lost(&self) -> &[String] {
        &self.lost
    }

    /// Seconds since the barrier started waiting.
    pub fn waited_secs(&self) -> f64 {
        self.since.elapsed().as_secs_f64()
    }
}

/// An `HLAhandle` of a 4-octet federate handle.
fn decode_handle(v: &[u8]) -> Option<FederateHandle> {
    let mut dec = Decoder::new(v);
    let n = dec.get_count(1).ok()?;
    let raw: [u8; 4] = dec.take(n).ok()?.try_into().ok()?;
    Some(FederateHandle(u32::from_be_bytes(raw)))
}
