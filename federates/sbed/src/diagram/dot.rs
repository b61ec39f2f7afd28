//! Graphviz DOT output: compound and parallel states become clusters, so `dot -Tsvg` draws the
//! nesting; edges to a cluster end on its initial point (`lhead`).

use std::fmt::Write;

use super::{internal_reactions, trigger_label};
use crate::model::{Chart, StateKind};

fn quote(s: &str) -> String {
    format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\"").replace('\n', "\\n"))
}

fn is_cluster(chart: &Chart, s: usize) -> bool {
    matches!(chart.kind(s), Some(StateKind::Compound | StateKind::Parallel | StateKind::Root))
}

/// The node an edge to or from state `s` attaches to.
fn anchor(chart: &Chart, s: usize) -> String {
    let id = chart.state(s).map_or("", |n| &*n.id);
    if is_cluster(chart, s) { format!("__anchor_{id}") } else { id.to_owned() }
}

/// The chart as a Graphviz `digraph`, deterministic for a given chart.
pub fn diagram_dot(chart: &Chart) -> String {
    let mut out = String::new();
    let name = chart.name().unwrap_or("statechart");
    let _ = writeln!(out, "digraph {} {{", quote(name));
    let _ = writeln!(
        out,
        "  compound=true;\n  node [shape=box, style=rounded, fontname=Helvetica, fontsize=11];"
    );
    let _ = writeln!(out, "  edge [fontname=Helvetica, fontsize=9];");
    write_state(chart, 0, 1, &mut out);
    for t in &chart.transitions {
        if t.is_default || t.targets.is_empty() {
            continue;
        }
        for &target in &t.targets {
            let mut attrs = vec![format!("label={}", quote(&trigger_label(t)))];
            if is_cluster(chart, t.source) && !chart.is_descendant(target, t.source) {
                attrs.push(format!("ltail={}", quote(&format!("cluster_{}", id_of(chart, t.source)))));
            }
            if is_cluster(chart, target) && target != t.source && !chart.is_descendant(t.source, target) {
                attrs.push(format!("lhead={}", quote(&format!("cluster_{}", id_of(chart, target)))));
            }
            if t.internal {
                attrs.push("style=dashed".into());
            }
            let _ = writeln!(
                out,
                "  {} -> {} [{}];",
                quote(&anchor(chart, t.source)),
                quote(&anchor(chart, target)),
                attrs.join(", ")
            );
        }
    }
    out.push_str("}\n");
    out
}

fn id_of(chart: &Chart, s: usize) -> String {
    chart.state(s).map(|n| n.id.to_string()).unwrap_or_default()
}

fn write_state(chart: &Chart, s: usize, depth: usize, out: &mut String) {
    let Some(node) = chart.state(s) else { return };
    let pad = "  ".repeat(depth);
    let reactions = internal_reactions(chart, s);
    match node.kind {
        StateKind::Atomic => {
            let mut label = node.id.to_string();
            for r in &reactions {
                label.push('\n');
                label.push_str(r);
            }
            let _ = writeln!(out, "{pad}{} [label={}];", quote(&node.id), quote(&label));
        }
        StateKind::Final => {
            let _ = writeln!(
                out,
                "{pad}{} [shape=doublecircle, label=\"\", xlabel={}, width=0.25];",
                quote(&node.id),
                quote(&node.id)
            );
        }
        StateKind::History { deep } => {
            let _ = writeln!(
                out,
                "{pad}{} [shape=circle, label={}, width=0.3];",
                quote(&node.id),
                quote(if deep { "H*" } else { "H" })
            );
            if let Some(t) = node.initial.and_then(|t| chart.transitions.get(t)) {
                for &target in &t.targets {
                    let _ = writeln!(
                        out,
                        "{pad}{} -> {} [style=dotted];",
                        quote(&node.id),
                        quote(&anchor(chart, target))
                    );
                }
            }
        }
        StateKind::Compound | StateKind::Parallel | StateKind::Root => {
            let inner = "  ".repeat(depth + 1);
            if node.kind != StateKind::Root {
                let mut label = node.id.to_string();
                for r in &reactions {
                    label.push('\n');
                    label.push_str(r);
                }
                let style = if node.kind == StateKind::Parallel { "rounded,dashed" } else { "rounded" };
                let _ = writeln!(out, "{pad}subgraph {} {{", quote(&format!("cluster_{}", node.id)));
                let _ = writeln!(out, "{inner}label={}; style={}; labeljust=l;", quote(&label), quote(style));
            }
            let anchor_id = anchor(chart, s);
            if node.kind == StateKind::Parallel {
                let _ = writeln!(out, "{inner}{} [shape=point, style=invis];", quote(&anchor_id));
            } else {
                let _ = writeln!(out, "{inner}{} [shape=point, width=0.12, label=\"\"];", quote(&anchor_id));
                if let Some(t) = node.initial.and_then(|t| chart.transitions.get(t)) {
                    for &target in &t.targets {
                        let _ = writeln!(
                            out,
                            "{inner}{} -> {};",
                            quote(&anchor_id),
                            quote(&anchor(chart, target))
                        );
                    }
                }
            }
            for &c in &node.children {
                write_state(chart, c, depth + 1, out);
            }
            if node.kind != StateKind::Root {
                let _ = writeln!(out, "{pad}}}");
            }
        }
    }
}
