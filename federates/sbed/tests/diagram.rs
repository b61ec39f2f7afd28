//! The diagrams show the model: every state, nesting, pseudo-states and labelled transitions.
#![allow(clippy::unwrap_used)]

use cb3a_sbed::{diagram_dot, diagram_svg, load_str};

const CHART: &str = r#"<scxml xmlns="http://www.w3.org/2005/07/scxml" name="Demo" initial="P">
  <state id="P" initial="A">
    <history id="Hs"><transition target="A"/></history>
    <history id="Hd" type="deep"><transition target="A"/></history>
    <state id="A"><transition event="go" cond="x &gt; 1" target="B"/></state>
    <state id="B"><transition event="tick"/></state>
    <transition event="leave" target="Done"/>
  </state>
  <parallel id="Par"><state id="R1"/><state id="R2"/></parallel>
  <final id="Done"/>
</scxml>"#;

#[test]
fn svg_draws_boxes_pseudo_states_and_labels() {
    let chart = load_str(CHART, "demo.scxml").unwrap();
    let svg = diagram_svg(&chart);
    assert!(svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""));
    assert!(svg.trim_end().ends_with("</svg>"));
    for id in ["P", "A", "B", "Par", "R1", "R2", "Done", "Demo"] {
        assert!(svg.contains(&format!(">{id}</text>")), "state {id} is drawn");
    }
    // Rounded boxes: P, Par (compound/parallel) and A, B, R1, R2 (atomic).
    assert_eq!(svg.matches(r#"rx="14""#).count(), 2);
    assert_eq!(svg.matches(r#"rx="10""#).count(), 4);
    assert!(svg.contains(">H</text>") && svg.contains(">H*</text>"), "history circles");
    assert!(svg.contains(r##"r="7" fill="#333""##), "final state's inner disc");
    assert!(svg.contains("go [x &gt; 1]"), "transition label with escaped guard");
    assert!(svg.contains("tick /"), "targetless transition listed in its state");
    assert!(svg.contains("stroke-dasharray=\"6,4\""), "parallel regions separated");
    assert_eq!(svg, diagram_svg(&chart), "deterministic");
}

#[test]
fn dot_uses_clusters_for_compound_states() {
    let chart = load_str(CHART, "demo.scxml").unwrap();
    let dot = diagram_dot(&chart);
    assert!(dot.starts_with("digraph \"Demo\" {"));
    assert!(dot.contains("subgraph \"cluster_P\""));
    assert!(dot.contains("subgraph \"cluster_Par\""));
    assert!(dot.contains("\"A\" -> \"B\" [label=\"go [x > 1]\"]"));
    assert!(dot.contains("\"__anchor_P\" -> \"Done\" [label=\"leave\", ltail=\"cluster_P\"]"));
    assert!(dot.contains("\"Hd\" [shape=circle, label=\"H*\""));
    assert!(dot.contains("\"Done\" [shape=doublecircle"));
}
