//! Pictures of a chart: SVG (drawn here) and Graphviz DOT.

mod dot;
mod svg;

pub use dot::diagram_dot;
pub use svg::diagram_svg;
