//! Choosing what to do: the optimal enabled transition set, conflict resolution, transition
//! domains and exit sets (SCXML 1.0 Appendix D: selectTransitions, removeConflictingTransitions,
//! computeExitSet, getTransitionDomain, findLCCA, getEffectiveTargetStates).

use std::collections::BTreeSet;

use super::Interpreter;
use crate::model::StateKind;

/// Does the event name match a normalised descriptor? `error` matches `error` and
/// `error.execution` but not `errors`; `*` matches everything.
pub(crate) fn descriptor_matches(descriptor: &str, name: &str) -> bool {
    descriptor == "*"
        || name == descriptor
        || (name.len() > descriptor.len()
            && name.starts_with(descriptor)
            && name.as_bytes().get(descriptor.len()) == Some(&b'.'))
}

impl Interpreter {
    /// The optimal enabled transition set for `event` (None: eventless transitions). Walks the
    /// configuration and the parent links in place: this runs at least twice per event.
    pub(super) fn select_transitions(&mut self, event: Option<&str>) -> Vec<usize> {
        let chart = &self.chart;
        let mut enabled: Vec<usize> = Vec::new();
        // A guard that fails to evaluate is false; its error is raised once all are chosen
        // (guards cannot see the queues it goes to), so the configuration is walked in place.
        let mut errors = Vec::new();
        for &s in self.config.iter().filter(|&&s| self.is_atomic(s)) {
            let mut state = Some(s);
            'search: while let Some(at) = state {
                let Some(node) = chart.state(at) else { break };
                state = node.parent;
                for &t in &node.transitions {
                    let Some(tx) = chart.transitions.get(t) else { continue };
                    let event_ok = match event {
                        None => tx.events.is_empty(),
                        Some(name) => tx.events.iter().any(|d| descriptor_matches(d, name)),
                    };
                    if !event_ok {
                        continue;
                    }
                    match self.guard_holds(t) {
                        Ok(true) => {
                            if !enabled.contains(&t) {
                                enabled.push(t);
                            }
                            break 'search;
                        }
                        Ok(false) => {}
                        Err(message) => errors.push(message),
                    }
                }
            }
        }
        for message in errors {
            self.raise_error(message);
        }
        if enabled.len() < 2 {
            return enabled;
        }
        self.remove_conflicts(enabled)
    }

    /// Two transitions conflict when their exit sets intersect; the one whose source is a
    /// descendant wins, otherwise the earlier (document order of the active atomic state) wins.
    fn remove_conflicts(&self, enabled: Vec<usize>) -> Vec<usize> {
        let mut filtered: Vec<usize> = Vec::new();
        for t1 in enabled {
            let exit1 = self.exit_set(&[t1]);
            let mut preempted = false;
            let mut to_remove = Vec::new();
            for &t2 in &filtered {
                if !exit1.is_disjoint(&self.exit_set(&[t2])) {
                    let (s1, s2) = (self.source(t1), self.source(t2));
                    if self.chart.is_descendant(s1, s2) {
                        to_remove.push(t2);
                    } else {
                        preempted = true;
                        break;
                    }
                }
            }
            if !preempted {
                filtered.retain(|t| !to_remove.contains(t));
                filtered.push(t1);
            }
        }
        filtered
    }

    fn source(&self, t: usize) -> usize {
        self.chart.transitions.get(t).map_or(0, |t| t.source)
    }

    pub(super) fn targets(&self, t: usize) -> Vec<usize> {
        self.target_slice(t).to_vec()
    }

    pub(super) fn target_slice(&self, t: usize) -> &[usize] {
        self.chart.transitions.get(t).map_or(&[], |t| t.targets.as_slice())
    }

    pub(super) fn exit_set(&self, transitions: &[usize]) -> BTreeSet<usize> {
        let mut out = BTreeSet::new();
        for &t in transitions {
            if self.target_slice(t).is_empty() {
                continue;
            }
            if let Some(domain) = self.domain(t) {
                out.extend(self.config.iter().copied().filter(|&s| self.chart.is_descendant(s, domain)));
            }
        }
        out
    }

    pub(super) fn domain(&self, t: usize) -> Option<usize> {
        let tstates = self.effective_targets(t);
        if tstates.is_empty() {
            return None;
        }
        let tx = self.chart.transitions.get(t)?;
        let source = tx.source;
        let compound_source = matches!(self.kind(source), StateKind::Compound | StateKind::Root);
        if tx.internal && compound_source && tstates.iter().all(|&s| self.chart.is_descendant(s, source)) {
            return Some(source);
        }
        let mut list = vec![source];
        list.extend(tstates);
        Some(self.lcca(&list))
    }

    /// The least common compound ancestor (the root counts as compound).
    fn lcca(&self, states: &[usize]) -> usize {
        let Some((&head, rest)) = states.split_first() else { return 0 };
        for anc in self.proper_ancestors(head, None) {
            if !matches!(self.kind(anc), StateKind::Compound | StateKind::Root) {
                continue;
            }
            if rest.iter().all(|&s| self.chart.is_descendant(s, anc)) {
                return anc;
            }
        }
        0
    }

    /// Targets with history pseudo-states replaced by what they stand for.
    pub(super) fn effective_targets(&self, t: usize) -> BTreeSet<usize> {
        let mut out = BTreeSet::new();
        let mut stack = self.targets(t);
        let mut seen = BTreeSet::new();
        while let Some(s) = stack.pop() {
            if !matches!(self.kind(s), StateKind::History { .. }) {
                out.insert(s);
                continue;
            }
            if !seen.insert(s) {
                continue;
            }
            match self.history.get(&s) {
                Some(stored) => out.extend(stored.iter().copied()),
                None => {
                    if let Some(d) = self.chart.state(s).and_then(|n| n.initial) {
                        stack.extend(self.targets(d));
                    }
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::descriptor_matches;

    #[test]
    fn descriptors_match_by_token_prefix() {
        assert!(descriptor_matches("error", "error.execution"));
        assert!(descriptor_matches("error.execution", "error.execution"));
        assert!(!descriptor_matches("error", "errors"));
        assert!(!descriptor_matches("error.execution", "error"));
        assert!(descriptor_matches("*", "anything.at.all"));
    }
}
