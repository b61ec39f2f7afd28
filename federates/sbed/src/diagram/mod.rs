//! Pictures of a chart: SVG (laid out and drawn here) and Graphviz DOT (laid out by `dot`).

mod dot;
mod svg;

pub use dot::diagram_dot;
pub use svg::diagram_svg;

use crate::model::{Chart, Transition};

/// `event [cond]` as UML writes a transition trigger and guard.
fn trigger_label(t: &Transition) -> String {
    let mut label = t.event_text.as_deref().unwrap_or_default().to_owned();
    if let Some(c) = &t.cond {
        if !label.is_empty() {
            label.push(' ');
        }
        label.push_str(&format!("[{}]", c.text));
    }
    label
}

/// Lines listing a state's targetless transitions (UML internal reactions `event [cond] /`).
fn internal_reactions(chart: &Chart, s: usize) -> Vec<String> {
    let Some(node) = chart.state(s) else { return Vec::new() };
    node.transitions
        .iter()
        .filter_map(|&t| chart.transitions.get(t))
        .filter(|t| t.targets.is_empty())
        .map(|t| format!("{} /", trigger_label(t)))
        .collect()
}
