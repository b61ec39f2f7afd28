//! Ownership management (1516-2010 chapter 7), per instance attribute: unconditional
//! divestiture, acquisition (granted at once when unowned, else the owners are asked to
//! release), acquisition if available, divestiture if wanted, cancellation and queries.
//! A released attribute goes to the oldest pending acquirer.

use prost::bytes::Bytes;

use super::federation::Federation;
use super::outbox::Outbox;
use crate::callback::Callback;
use crate::error::RtiError;
use crate::types::{AttributeHandle, FederateHandle, ObjectInstanceHandle};

impl Federation {
    fn object_index(&self, h: FederateHandle, object: ObjectInstanceHandle) -> Result<usize, RtiError> {
        self.known_object(h, object)?;
        Ok((object.0 - 1) as usize)
    }

    /// Checks every attribute is defined at the class `h` knows `object` as.
    fn check_defined(
        &self,
        h: FederateHandle,
        object: ObjectInstanceHandle,
        attributes: &[AttributeHandle],
    ) -> Result<(), RtiError> {
        let class = self.known_class(h, object)?;
        self.tables.check_attributes(class, attributes)
    }

    fn owner_of(&self, i: usize, a: AttributeHandle) -> Option<FederateHandle> {
        self.objects.get(i).and_then(Option::as_ref).and_then(|o| o.owner(a))
    }

    /// Hands each released attribute to its oldest pending acquirer (or leaves it
    /// unowned) and notifies the new owners, one callback per owner.
    fn release(&mut self, out: &mut Outbox, i: usize, attributes: &[AttributeHandle]) {
        let Some(Some(o)) = self.objects.get_mut(i) else { return };
        let mut gained: Vec<(FederateHandle, Vec<AttributeHandle>)> = Vec::new();
        for &a in attributes {
            let next = o.acquiring.iter().position(|(x, _)| *x == a).map(|p| o.acquiring.remove(p).1);
            o.divesting.retain(|x| *x != a);
            o.set_owner(a, next);
            if let Some(w) = next {
                match gained.iter_mut().find(|(f, _)| *f == w) {
                    Some((_, list)) => list.push(a),
                    None => gained.push((w, vec![a])),
                }
            }
        }
        let object = o.handle;
        for (w, attributes) in gained {
            let cb =
                Callback::AttributeOwnershipAcquisitionNotification { object, attributes, tag: Bytes::new() };
            self.send_to(out, w, cb);
        }
    }

    pub fn unconditional_divest(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        object: ObjectInstanceHandle,
        attributes: &[AttributeHandle],
    ) -> Result<(), RtiError> {
        let i = self.object_index(h, object)?;
        self.check_defined(h, object, attributes)?;
        for &a in attributes {
            if self.owner_of(i, a) != Some(h) {
                return Err(RtiError::AttributeNotOwned { object, attribute: a });
            }
        }
        self.release(out, i, attributes);
        Ok(())
    }

    /// Divests, of `attributes`, those someone is acquiring; returns them.
    pub fn divest_if_wanted(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        object: ObjectInstanceHandle,
        attributes: &[AttributeHandle],
    ) -> Result<Vec<AttributeHandle>, RtiError> {
        let i = self.object_index(h, object)?;
        self.check_defined(h, object, attributes)?;
        for &a in attributes {
            if self.owner_of(i, a) != Some(h) {
                return Err(RtiError::AttributeNotOwned { object, attribute: a });
            }
        }
        let wanted: Vec<AttributeHandle> = match self.objects.get(i).and_then(Option::as_ref) {
            Some(o) => {
                attributes.iter().copied().filter(|a| o.acquiring.iter().any(|(x, _)| x == a)).collect()
            }
            None => Vec::new(),
        };
        self.release(out, i, &wanted);
        Ok(wanted)
    }

    /// Acquisition: `if_available` takes only unowned attributes (the rest are reported
    /// unavailable); otherwise owned ones are asked for and stay pending.
    pub fn acquire(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        object: ObjectInstanceHandle,
        attributes: &[AttributeHandle],
        tag: Bytes,
        if_available: bool,
    ) -> Result<(), RtiError> {
        let i = self.object_index(h, object)?;
        self.check_defined(h, object, attributes)?;
        let class = self.known_class(h, object)?;
        let published = self.fed(h)?.published.get(&class.0).cloned().unwrap_or_default();
        let Some(Some(o)) = self.objects.get(i) else {
            return Err(RtiError::ObjectInstanceNotKnown { object });
        };
        for &a in attributes {
            if published.is_empty() {
                return Err(RtiError::ObjectClassNotPublished { class });
            }
            if published.binary_search(&a).is_err() {
                return Err(RtiError::AttributeNotPublished { class, attribute: a });
            }
            if o.owner(a) == Some(h) {
                return Err(RtiError::AttributeAlreadyOwned { object, attribute: a });
            }
            if o.acquiring.contains(&(a, h)) {
                return Err(RtiError::AttributeAlreadyBeingAcquired { object, attribute: a });
            }
        }
        // Owners offering an attribute (negotiated divestiture) are asked to confirm;
        // others are asked to release it. Offered attributes count as available.
        type Groups = Vec<(FederateHandle, Vec<AttributeHandle>)>;
        let (mut free, mut asked, mut confirm): (Vec<AttributeHandle>, Groups, Groups) =
            (Vec::new(), Vec::new(), Vec::new());
        let mut unavailable = Vec::new();
        let add = |groups: &mut Groups, w: FederateHandle, a: AttributeHandle| match groups
            .iter_mut()
            .find(|(f, _)| *f == w)
        {
            Some((_, list)) => list.push(a),
            None => groups.push((w, vec![a])),
        };
        for &a in attributes {
            match o.owner(a) {
                None => free.push(a),
                Some(w) if o.divesting.contains(&a) => add(&mut confirm, w, a),
                Some(_) if if_available => unavailable.push(a),
                Some(w) => add(&mut asked, w, a),
            }
        }
        if let Some(Some(o)) = self.objects.get_mut(i) {
            for &a in &free {
                o.set_owner(a, Some(h));
            }
            for (_, list) in asked.iter().chain(&confirm) {
                o.acquiring.extend(list.iter().map(|a| (*a, h)));
            }
        }
        for (w, attributes) in confirm {
            self.send_to(out, w, Callback::RequestDivestitureConfirmation { object, attributes });
        }
        if !free.is_empty() {
            let cb = Callback::AttributeOwnershipAcquisitionNotification {
                object,
                attributes: free,
                tag: tag.clone(),
            };
            self.send_to(out, h, cb);
        }
        if !unavailable.is_empty() {
            self.send_to(out, h, Callback::AttributeOwnershipUnavailable { object, attributes: unavailable });
        }
        for (w, attributes) in asked {
            let cb = Callback::RequestAttributeOwnershipRelease { object, attributes, tag: tag.clone() };
            self.send_to(out, w, cb);
        }
        Ok(())
    }

    pub fn negotiated_divest(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        object: ObjectInstanceHandle,
        attributes: &[AttributeHandle],
        tag: Bytes,
    ) -> Result<(), RtiError> {
        let i = self.object_index(h, object)?;
        self.check_defined(h, object, attributes)?;
        let Some(Some(o)) = self.objects.get(i) else {
            return Err(RtiError::ObjectInstanceNotKnown { object });
        };
        for &a in attributes {
            if o.owner(a) != Some(h) {
                return Err(RtiError::AttributeNotOwned { object, attribute: a });
            }
            if o.divesting.contains(&a) {
                return Err(RtiError::AttributeAlreadyBeingDivested { object, attribute: a });
            }
        }
        let wanted: Vec<AttributeHandle> =
            attributes.iter().copied().filter(|a| o.acquiring.iter().any(|(x, _)| x == a)).collect();
        // Offer to the other federates that know the object, each for what it publishes.
        let mut offers = Vec::new();
        for (f, class) in &o.known_by {
            let Ok(fed) = self.fed(*f) else { continue };
            let Some(published) = fed.published.get(class) else { continue };
            let mine: Vec<AttributeHandle> =
                attributes.iter().copied().filter(|a| published.binary_search(a).is_ok()).collect();
            if !mine.is_empty() && *f != h {
                offers.push((*f, mine));
            }
        }
        if let Some(Some(o)) = self.objects.get_mut(i) {
            o.divesting.extend_from_slice(attributes);
        }
        if !wanted.is_empty() {
            self.send_to(out, h, Callback::RequestDivestitureConfirmation { object, attributes: wanted });
        }
        for (f, attributes) in offers {
            let cb = Callback::RequestAttributeOwnershipAssumption { object, attributes, tag: tag.clone() };
            self.send_to(out, f, cb);
        }
        Ok(())
    }

    /// Checks `attributes` are owned by `h` and offered by it.
    fn check_offered(
        &self,
        h: FederateHandle,
        i: usize,
        object: ObjectInstanceHandle,
        attributes: &[AttributeHandle],
    ) -> Result<(), RtiError> {
        let Some(Some(o)) = self.objects.get(i) else {
            return Err(RtiError::ObjectInstanceNotKnown { object });
        };
        for &a in attributes {
            if o.owner(a) != Some(h) {
                return Err(RtiError::AttributeNotOwned { object, attribute: a });
            }
            if !o.divesting.contains(&a) {
                return Err(RtiError::AttributeDivestitureWasNotRequested { object, attribute: a });
            }
        }
        Ok(())
    }

    pub fn confirm_divestiture(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        object: ObjectInstanceHandle,
        attributes: &[AttributeHandle],
    ) -> Result<(), RtiError> {
        let i = self.object_index(h, object)?;
        self.check_defined(h, object, attributes)?;
        self.check_offered(h, i, object, attributes)?;
        if let Some(Some(o)) = self.objects.get(i) {
            for &a in attributes {
                if !o.acquiring.iter().any(|(x, _)| *x == a) {
                    return Err(RtiError::NoAcquisitionPending { object, attribute: a });
                }
            }
        }
        self.release(out, i, attributes);
        Ok(())
    }

    pub fn cancel_negotiated_divest(
        &mut self,
        h: FederateHandle,
        object: ObjectInstanceHandle,
        attributes: &[AttributeHandle],
    ) -> Result<(), RtiError> {
        let i = self.object_index(h, object)?;
        self.check_defined(h, object, attributes)?;
        self.check_offered(h, i, object, attributes)?;
        if let Some(Some(o)) = self.objects.get_mut(i) {
            o.divesting.retain(|a| !attributes.contains(a));
        }
        Ok(())
    }

    pub fn cancel_acquisition(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        object: ObjectInstanceHandle,
        attributes: &[AttributeHandle],
    ) -> Result<(), RtiError> {
        let i = self.object_index(h, object)?;
        self.check_defined(h, object, attributes)?;
        let Some(Some(o)) = self.objects.get_mut(i) else {
            return Err(RtiError::ObjectInstanceNotKnown { object });
        };
        for &a in attributes {
            if o.owner(a) == Some(h) {
                return Err(RtiError::AttributeAlreadyOwned { object, attribute: a });
            }
            if !o.acquiring.contains(&(a, h)) {
                return Err(RtiError::AttributeAcquisitionWasNotRequested { object, attribute: a });
            }
        }
        o.acquiring.retain(|(a, f)| !(*f == h && attributes.contains(a)));
        let cb = Callback::ConfirmAttributeOwnershipAcquisitionCancellation {
            object,
            attributes: attributes.to_vec(),
        };
        self.send_to(out, h, cb);
        Ok(())
    }

    pub fn query_ownership(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        object: ObjectInstanceHandle,
        attribute: AttributeHandle,
    ) -> Result<(), RtiError> {
        let i = self.object_index(h, object)?;
        self.check_defined(h, object, &[attribute])?;
        let owner = self.owner_of(i, attribute);
        self.send_to(out, h, Callback::InformAttributeOwnership { object, attribute, owner });
        Ok(())
    }

    pub fn is_owned_by(
        &self,
        h: FederateHandle,
        object: ObjectInstanceHandle,
        attribute: AttributeHandle,
    ) -> Result<bool, RtiError> {
        let i = self.object_index(h, object)?;
        self.check_defined(h, object, &[attribute])?;
        Ok(self.owner_of(i, attribute) == Some(h))
    }

    pub fn acquisitions_pending(&self, h: FederateHandle) -> bool {
        self.objects.iter().flatten().any(|o| o.acquiring.iter().any(|(_, f)| *f == h))
    }

    pub fn drop_acquisitions(&mut self, h: FederateHandle) {
        for o in self.objects.iter_mut().flatten() {
            o.acquiring.retain(|(_, f)| *f != h);
        }
    }

    /// Divests everything `h` owns, handing it to pending acquirers.
    pub fn divest_everything(&mut self, out: &mut Outbox, h: FederateHandle) {
        for i in 0..self.objects.len() {
            let owned: Vec<AttributeHandle> = match self.objects.get_mut(i).and_then(Option::as_mut) {
                Some(o) => {
                    if o.deleter == Some(h) {
                        o.deleter = None;
                    }
                    o.owners.iter().filter(|(_, w)| *w == Some(h)).map(|(a, _)| *a).collect()
                }
                None => continue,
            };
            if !owned.is_empty() {
                self.release(out, i, &owned);
            }
        }
    }
}
