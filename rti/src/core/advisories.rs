//! Relevance advisories: which of a federate's registrations, interactions and updates
//! someone else cares about, told as it changes (1516-2010 5.10-5.13, 6.20-6.21).
//!
//! After every declaration or object change the core recomputes what is relevant for the
//! federates whose switch is on and sends the difference to what it told them last. A
//! federation with no switch on pays one `is_empty` check. The switches start off (the
//! 1516-2010 FDD defaults turn the class and interaction ones on): federates written
//! before the advisories existed keep exactly the callbacks they had.

use std::collections::BTreeSet;

use super::extras::AdvisorySwitch;
use super::federation::Federation;
use super::outbox::Outbox;
use crate::callback::Callback;
use crate::types::{
    AttributeHandle, FederateHandle, InteractionClassHandle, ObjectClassHandle, ObjectInstanceHandle,
};

impl Federation {
    fn switch_on(&self, h: FederateHandle, s: AdvisorySwitch) -> bool {
        self.extras.switches.contains(&(h, s))
    }

    /// Whether some federate other than `h` actively subscribes to `class` or a class above.
    fn registration_relevant(&self, h: FederateHandle, class: u32) -> bool {
        self.federates.iter().flatten().filter(|g| g.handle != h).any(|g| {
            self.subscribed_class_for(g, class)
                .is_some_and(|c| !self.extras.passive_classes.contains(&(g.handle, c)))
        })
    }

    fn interaction_relevant(&self, h: FederateHandle, class: u32) -> bool {
        self.federates.iter().flatten().filter(|g| g.handle != h).any(|g| {
            self.subscribed_interaction_for(g, class)
                .is_some_and(|c| !self.extras.passive_interactions.contains(&(g.handle, c)))
        })
    }

    /// Sends every advisory whose answer changed since it was last told.
    pub(crate) fn refresh_advisories(&mut self, out: &mut Outbox) {
        if self.extras.switches.is_empty() {
            return;
        }
        let mut calls: Vec<(FederateHandle, Callback)> = Vec::new();
        let mut registration = BTreeSet::new();
        let mut interactions = BTreeSet::new();
        let mut updates = BTreeSet::new();
        for f in self.federates.iter().flatten() {
            let h = f.handle;
            if self.switch_on(h, AdvisorySwitch::ObjectClassRelevance) {
                for &class in f.published.keys() {
                    if self.registration_relevant(h, class) {
                        registration.insert((h, class));
                    }
                }
            }
            if self.switch_on(h, AdvisorySwitch::InteractionRelevance) {
                for &class in &f.published_interactions {
                    if self.interaction_relevant(h, class) {
                        interactions.insert((h, class));
                    }
                }
            }
        }
        let attribute_switch: BTreeSet<FederateHandle> = self
            .extras
            .switches
            .iter()
            .filter(|(_, s)| *s == AdvisorySwitch::AttributeRelevance)
            .map(|(f, _)| *f)
            .collect();
        if !attribute_switch.is_empty() {
            for o in self.objects.iter().flatten() {
                for &(a, owner) in &o.owners {
                    let Some(owner) = owner.filter(|w| attribute_switch.contains(w)) else { continue };
                    let wanted = o.known_by.iter().any(|&(g, c)| {
                        g != owner
                            && self.fed(g).is_ok_and(|g| {
                                g.subscribed.get(&c).is_some_and(|s| s.binary_search(&a).is_ok())
                            })
                    });
                    if wanted {
                        updates.insert((owner, o.handle.0, a));
                    }
                }
            }
        }
        let told = &self.extras;
        for &(h, c) in registration.difference(&told.registration_on) {
            calls.push((h, Callback::StartRegistrationForObjectClass { class: ObjectClassHandle(c) }));
        }
        for &(h, c) in told.registration_on.difference(&registration) {
            calls.push((h, Callback::StopRegistrationForObjectClass { class: ObjectClassHandle(c) }));
        }
        for &(h, c) in interactions.difference(&told.interactions_on) {
            calls.push((h, Callback::TurnInteractionsOn { class: InteractionClassHandle(c) }));
        }
        for &(h, c) in told.interactions_on.difference(&interactions) {
            calls.push((h, Callback::TurnInteractionsOff { class: InteractionClassHandle(c) }));
        }
        let on: Vec<_> = updates.difference(&told.updates_on).copied().collect();
        let off: Vec<_> = told.updates_on.difference(&updates).copied().collect();
        for (list, turn_on) in [(on, true), (off, false)] {
            for ((h, object), attributes) in group(&list) {
                let object = ObjectInstanceHandle(object);
                let cb = if turn_on {
                    Callback::TurnUpdatesOnForObjectInstance { object, attributes }
                } else {
                    Callback::TurnUpdatesOffForObjectInstance { object, attributes }
                };
                calls.push((h, cb));
            }
        }
        self.extras.registration_on = registration;
        self.extras.interactions_on = interactions;
        self.extras.updates_on = updates;
        for (h, cb) in calls {
            self.send_to(out, h, cb);
        }
    }
}

/// (owner, object, attribute) triples, sorted, as one attribute list per (owner, object).
fn group(
    list: &[(FederateHandle, u64, AttributeHandle)],
) -> Vec<((FederateHandle, u64), Vec<AttributeHandle>)> {
    let mut out: Vec<((FederateHandle, u64), Vec<AttributeHandle>)> = Vec::new();
    for &(h, o, a) in list {
        match out.last_mut() {
            Some((k, attrs)) if *k == (h, o) => attrs.push(a),
            _ => out.push(((h, o), vec![a])),
        }
    }
    out
}
