//! SVG output with a simple deterministic layout: every compound state lays its children out in a
//! grid inside its rounded rectangle (a parallel state in one row, regions split by dashed lines);
//! transitions are straight or gently bent arrows between box edges, labelled `event [cond]`.

use std::collections::HashMap;
use std::fmt::Write;

use super::{internal_reactions, trigger_label};
use crate::model::{Chart, StateKind};

const PAD: f64 = 16.0;
const GAP: f64 = 96.0;
/// Longer labels are cut (the full text stays in a `<title>` tooltip) so they do not bury boxes.
const MAX_LABEL: usize = 44;
const HEADER: f64 = 24.0;
const LINE: f64 = 14.0;
/// Rough advance of one character at the 11 px font, to size boxes around their text.
const CHAR: f64 = 6.6;
const INITIAL_MARGIN: f64 = 26.0;
const DOT_R: f64 = 5.0;

#[derive(Debug, Clone, Copy, Default)]
struct Rect {
    x: f64,
    y: f64,
    w: f64,
    h: f64,
}

impl Rect {
    fn center(&self) -> (f64, f64) {
        (self.x + self.w / 2.0, self.y + self.h / 2.0)
    }
    /// Where the ray from the centre toward `p` leaves the rectangle.
    fn boundary_toward(&self, p: (f64, f64)) -> (f64, f64) {
        let (cx, cy) = self.center();
        let (dx, dy) = (p.0 - cx, p.1 - cy);
        let tx = if dx.abs() > 1e-9 { (self.w / 2.0) / dx.abs() } else { f64::INFINITY };
        let ty = if dy.abs() > 1e-9 { (self.h / 2.0) / dy.abs() } else { f64::INFINITY };
        let t = tx.min(ty).min(1.0);
        (cx + dx * t, cy + dy * t)
    }
}

fn text_width(s: &str) -> f64 {
    s.chars().count() as f64 * CHAR
}

fn shorten(s: &str) -> String {
    if s.chars().count() <= MAX_LABEL {
        return s.to_owned();
    }
    let mut cut: String = s.chars().take(MAX_LABEL - 1).collect();
    cut.push('…');
    cut
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

struct Layout<'c> {
    chart: &'c Chart,
    /// Size of each state, then (after `place`) its absolute rectangle.
    rects: Vec<Rect>,
    /// Offset of each child inside its parent.
    offsets: Vec<(f64, f64)>,
}

impl Layout<'_> {
    fn kind(&self, s: usize) -> StateKind {
        self.chart.kind(s).unwrap_or(StateKind::Atomic)
    }

    fn header(&self, s: usize) -> f64 {
        if self.kind(s) == StateKind::Root {
            return if self.chart.name().is_some() { HEADER } else { 0.0 };
        }
        HEADER + LINE * internal_reactions(self.chart, s).len() as f64
    }

    fn measure(&mut self, s: usize) -> (f64, f64) {
        let Some(node) = self.chart.state(s) else { return (0.0, 0.0) };
        let reactions: Vec<String> = internal_reactions(self.chart, s).iter().map(|r| shorten(r)).collect();
        let widest = reactions.iter().map(|r| text_width(r)).fold(text_width(&node.id), f64::max);
        let size = match node.kind {
            StateKind::Atomic => ((widest + 24.0).max(90.0), 34.0 + LINE * reactions.len() as f64),
            StateKind::Final => ((text_width(&node.id) + 8.0).max(30.0), 40.0),
            StateKind::History { .. } => (26.0, 26.0),
            StateKind::Compound | StateKind::Parallel | StateKind::Root => {
                let children = node.children.clone();
                let sizes: Vec<(f64, f64)> = children.iter().map(|&c| self.measure(c)).collect();
                let n = children.len().max(1);
                let cols =
                    if node.kind == StateKind::Parallel { n } else { (n as f64).sqrt().ceil() as usize };
                let rows = n.div_ceil(cols);
                let mut col_w = vec![0.0_f64; cols];
                let mut row_h = vec![0.0_f64; rows];
                for (i, (w, h)) in sizes.iter().enumerate() {
                    if let Some(c) = col_w.get_mut(i % cols) {
                        *c = c.max(*w);
                    }
                    if let Some(r) = row_h.get_mut(i / cols) {
                        *r = r.max(*h);
                    }
                }
                let left = if node.initial.is_some() { INITIAL_MARGIN } else { 0.0 };
                let header = self.header(s);
                for (i, (&c, (w, _))) in children.iter().zip(&sizes).enumerate() {
                    let (col, row) = (i % cols, i / cols);
                    let x0: f64 = col_w.iter().take(col).sum::<f64>() + GAP * col as f64;
                    let y0: f64 = row_h.iter().take(row).sum::<f64>() + GAP * row as f64;
                    let cell_w = col_w.get(col).copied().unwrap_or(*w);
                    if let Some(o) = self.offsets.get_mut(c) {
                        *o = (PAD + left + x0 + (cell_w - w) / 2.0, header + PAD + y0);
                    }
                }
                let inner_w = col_w.iter().sum::<f64>() + GAP * (cols.saturating_sub(1)) as f64;
                let inner_h = row_h.iter().sum::<f64>() + GAP * (rows.saturating_sub(1)) as f64;
                let title = if node.kind == StateKind::Root {
                    text_width(self.chart.name().unwrap_or(""))
                } else {
                    widest
                };
                ((2.0 * PAD + left + inner_w).max(title + 2.0 * PAD), header + 2.0 * PAD + inner_h)
            }
        };
        if let Some(r) = self.rects.get_mut(s) {
            r.w = size.0;
            r.h = size.1;
        }
        size
    }

    fn place(&mut self, s: usize, x: f64, y: f64) {
        if let Some(r) = self.rects.get_mut(s) {
            r.x = x;
            r.y = y;
        }
        let children = self.chart.state(s).map(|n| n.children.clone()).unwrap_or_default();
        for c in children {
            let (dx, dy) = self.offsets.get(c).copied().unwrap_or_default();
            self.place(c, x + dx, y + dy);
        }
    }

    fn rect(&self, s: usize) -> Rect {
        self.rects.get(s).copied().unwrap_or_default()
    }

    fn initial_dot(&self, s: usize) -> (f64, f64) {
        let r = self.rect(s);
        (r.x + PAD + DOT_R, r.y + self.header(s) + PAD + DOT_R + 4.0)
    }
}

/// Draws the chart as a standalone SVG document, deterministic for a given chart.
pub fn diagram_svg(chart: &Chart) -> String {
    let n = chart.states.len();
    let mut layout = Layout { chart, rects: vec![Rect::default(); n], offsets: vec![(0.0, 0.0); n] };
    let (w, h) = layout.measure(0);
    layout.place(0, 10.0, 10.0);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{:.0}" viewBox="0 0 {:.0} {:.0}" font-family="Helvetica, Arial, sans-serif" font-size="11">"#,
        w + 20.0,
        h + 20.0,
        w + 20.0,
        h + 20.0
    );
    out.push_str(concat!(
        r#"<defs><marker id="arrow" viewBox="0 0 10 10" refX="10" refY="5" markerWidth="8" markerHeight="8" orient="auto">"#,
        r##"<path d="M0,0 L10,5 L0,10 z" fill="#333"/></marker></defs>"##,
        "\n",
        r#"<rect width="100%" height="100%" fill="white"/>"#,
        "\n"
    ));
    let mut names = String::new();
    for s in 0..n {
        draw_state(&layout, s, &mut out, &mut names);
    }
    let mut labels = String::new();
    draw_transitions(&layout, &mut out, &mut labels);
    out.push_str(&labels);
    out.push_str(&names);
    out.push_str("</svg>\n");
    out
}

/// Boxes go to `out`; state names go to `names`, drawn last so no arrow label hides them.
fn draw_state(l: &Layout<'_>, s: usize, out: &mut String, names: &mut String) {
    let Some(node) = l.chart.state(s) else { return };
    let r = l.rect(s);
    let (cx, cy) = r.center();
    let reactions: Vec<String> = internal_reactions(l.chart, s).iter().map(|r| shorten(r)).collect();
    match node.kind {
        StateKind::Root => {
            if let Some(name) = l.chart.name() {
                let _ = writeln!(
                    out,
                    r#"<text x="{:.1}" y="{:.1}" font-weight="bold" font-size="13">{}</text>"#,
                    r.x + PAD,
                    r.y + 16.0,
                    esc(name)
                );
            }
        }
        StateKind::Atomic => {
            let _ = writeln!(
                out,
                r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" rx="10" fill="#fffbe6" stroke="#333"/>"##,
                r.x, r.y, r.w, r.h
            );
            let _ = writeln!(
                names,
                r#"<text x="{cx:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
                r.y + 21.0,
                esc(&node.id)
            );
            for (i, line) in reactions.iter().enumerate() {
                let _ = writeln!(
                    out,
                    r##"<text x="{cx:.1}" y="{:.1}" text-anchor="middle" font-size="9" fill="#555">{}</text>"##,
                    r.y + 35.0 + LINE * i as f64,
                    esc(line)
                );
            }
        }
        StateKind::Final => {
            let cy = r.y + 11.0;
            let _ = writeln!(
                out,
                r##"<circle cx="{cx:.1}" cy="{cy:.1}" r="11" fill="white" stroke="#333"/><circle cx="{cx:.1}" cy="{cy:.1}" r="7" fill="#333"/>"##
            );
            let _ = writeln!(
                names,
                r#"<text x="{cx:.1}" y="{:.1}" text-anchor="middle" font-size="10">{}</text>"#,
                r.y + 36.0,
                esc(&node.id)
            );
        }
        StateKind::History { deep } => {
            let _ =
                writeln!(out, r##"<circle cx="{cx:.1}" cy="{cy:.1}" r="12" fill="white" stroke="#333"/>"##);
            let _ = writeln!(
                out,
                r#"<text x="{cx:.1}" y="{:.1}" text-anchor="middle" font-weight="bold">{}</text>"#,
                cy + 4.0,
                if deep { "H*" } else { "H" }
            );
        }
        StateKind::Compound | StateKind::Parallel => {
            let fill = if node.kind == StateKind::Parallel { "#eef6ff" } else { "#f4f4f4" };
            let _ = writeln!(
                out,
                r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" rx="14" fill="{fill}" stroke="#333"/>"##,
                r.x, r.y, r.w, r.h
            );
            let _ = writeln!(
                names,
                r#"<text x="{:.1}" y="{:.1}" font-weight="bold">{}</text>"#,
                r.x + 12.0,
                r.y + 16.0,
                esc(&node.id)
            );
            for (i, line) in reactions.iter().enumerate() {
                let _ = writeln!(
                    out,
                    r##"<text x="{:.1}" y="{:.1}" font-size="9" fill="#555">{}</text>"##,
                    r.x + 12.0,
                    r.y + 30.0 + LINE * i as f64,
                    esc(line)
                );
            }
            if node.kind == StateKind::Parallel {
                // Dashed separators midway between regions.
                for pair in node.children.windows(2) {
                    let (a, b) = (l.rect(pair[0]), l.rect(pair[1]));
                    let x = (a.x + a.w + b.x) / 2.0;
                    let _ = writeln!(
                        out,
                        r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="#333" stroke-dasharray="6,4"/>"##,
                        r.y + l.header(s),
                        r.y + r.h - 4.0
                    );
                }
            }
        }
    }
    if matches!(node.kind, StateKind::Compound | StateKind::Root)
        && let Some(t) = node.initial.and_then(|t| l.chart.transitions.get(t))
    {
        let dot = l.initial_dot(s);
        let _ = writeln!(out, r##"<circle cx="{:.1}" cy="{:.1}" r="{DOT_R}" fill="#333"/>"##, dot.0, dot.1);
        for &target in &t.targets {
            let end = l.rect(target).boundary_toward(dot);
            let _ = writeln!(
                out,
                r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#333" marker-end="url(#arrow)"/>"##,
                dot.0, dot.1, end.0, end.1
            );
        }
    }
    if let (StateKind::History { .. }, Some(t)) =
        (node.kind, node.initial.and_then(|t| l.chart.transitions.get(t)))
    {
        for &target in &t.targets {
            let start = r.boundary_toward(l.rect(target).center());
            let end = l.rect(target).boundary_toward(r.center());
            let _ = writeln!(
                out,
                r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#777" stroke-dasharray="3,3" marker-end="url(#arrow)"/>"##,
                start.0, start.1, end.0, end.1
            );
        }
    }
}

fn draw_transitions(l: &Layout<'_>, out: &mut String, labels: &mut String) {
    let mut seen: HashMap<(usize, usize), usize> = HashMap::new();
    for t in &l.chart.transitions {
        if t.is_default || t.targets.is_empty() {
            continue;
        }
        let label = trigger_label(t);
        for &target in &t.targets {
            let (src, dst) = (l.rect(t.source), l.rect(target));
            let key = (t.source.min(target), t.source.max(target));
            let k = *seen.entry(key).and_modify(|k| *k += 1).or_insert(0);
            let dash = if t.internal { r#" stroke-dasharray="5,3""# } else { "" };
            if t.source == target {
                let (x, y) = (src.x + src.w, src.y + src.h / 2.0);
                let reach = 28.0 + 12.0 * k as f64;
                let _ = writeln!(
                    out,
                    r##"<path d="M{x:.1},{:.1} C{:.1},{:.1} {:.1},{:.1} {x:.1},{:.1}" fill="none" stroke="#333"{dash} marker-end="url(#arrow)"/>"##,
                    y - 8.0,
                    x + reach,
                    y - 20.0,
                    x + reach,
                    y + 20.0,
                    y + 8.0
                );
                write_label(labels, (x + reach + 2.0, y), &label, "start");
                continue;
            }
            let (c0, c1) = (src.center(), dst.center());
            let p0 = if l.chart.is_descendant(target, t.source) {
                (c1.0, src.y + 4.0)
            } else {
                src.boundary_toward(c1)
            };
            let p1 = if l.chart.is_descendant(t.source, target) {
                (c0.0, dst.y + 4.0)
            } else {
                dst.boundary_toward(c0)
            };
            // Several arrows between the same pair bend apart so their labels do not overlap.
            let bend = match k {
                0 => 0.0,
                k if k % 2 == 1 => 30.0 * k.div_ceil(2) as f64,
                k => -30.0 * (k / 2) as f64,
            };
            let (dx, dy) = (p1.0 - p0.0, p1.1 - p0.1);
            let len = (dx * dx + dy * dy).sqrt().max(1e-9);
            let mid = ((p0.0 + p1.0) / 2.0, (p0.1 + p1.1) / 2.0);
            let ctrl = (mid.0 - dy / len * bend, mid.1 + dx / len * bend);
            let _ = writeln!(
                out,
                r##"<path d="M{:.1},{:.1} Q{:.1},{:.1} {:.1},{:.1}" fill="none" stroke="#333"{dash} marker-end="url(#arrow)"/>"##,
                p0.0, p0.1, ctrl.0, ctrl.1, p1.0, p1.1
            );
            let at = (0.25 * p0.0 + 0.5 * ctrl.0 + 0.25 * p1.0, 0.25 * p0.1 + 0.5 * ctrl.1 + 0.25 * p1.1);
            write_label(labels, at, &label, "middle");
        }
    }
}

fn write_label(out: &mut String, at: (f64, f64), label: &str, anchor: &str) {
    if label.is_empty() {
        return;
    }
    let short = shorten(label);
    let w = text_width(&short) * 0.85 + 6.0;
    let x = if anchor == "middle" { at.0 - w / 2.0 } else { at.0 - 3.0 };
    let _ = writeln!(
        out,
        r##"<g><title>{}</title><rect x="{x:.1}" y="{:.1}" width="{w:.1}" height="13" fill="white" fill-opacity="0.7"/><text x="{:.1}" y="{:.1}" text-anchor="{anchor}" font-size="9" fill="#003">{}</text></g>"##,
        esc(label),
        at.1 - 9.0,
        at.0,
        at.1 + 1.0,
        esc(&short)
    );
}
