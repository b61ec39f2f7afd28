//! A study's tables and chart: CSV (one row per run), Markdown (the aggregate per cell and
//! every run) and an SVG chart of completion and collision rates with their intervals.

use std::fmt::Write as _;

use plotters::prelude::*;

use super::stats::{CellSummary, RunRow};
use super::{Cell, Study};

/// A CSV field, quoted when it must be.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}

fn num(v: f64) -> String {
    if v.is_finite() { format!("{v:.3}") } else { String::new() }
}

/// The per-run table: cell values, seed, outcome and figures.
pub fn write_csv(study: &Study, rows: &[RunRow]) -> String {
    let axes: Vec<&str> =
        study.cells.first().map(|c| c.values.iter().map(|(k, _)| k.as_str()).collect()).unwrap_or_default();
    let mut out = String::from("cell");
    for a in &axes {
        let _ = write!(out, ",{}", field(a));
    }
    out.push_str(
        ",seed,outcome,end_time_s,flight_time_s,distance_m,min_clearance_m,orbit_time_s,orbits,detail\n",
    );
    for r in rows {
        let _ = write!(out, "{}", r.cell);
        if let Some(c) = study.cells.get(r.cell) {
            for (_, v) in &c.values {
                let _ = write!(out, ",{}", field(&v.to_string()));
            }
        }
        let _ = writeln!(
            out,
            ",{},{},{},{},{},{},{},{},{}",
            r.seed,
            r.verdict.as_str(),
            num(r.end_time),
            num(r.flight_time),
            num(r.distance),
            num(r.min_clearance),
            num(r.orbit_time),
            r.orbits,
            field(&r.detail)
        );
    }
    out
}

/// The aggregate table, one row per cell.
pub fn write_cells_csv(study: &Study, cells: &[CellSummary]) -> String {
    let mut out = String::from(
        "cell,label,runs,completed,crashed,completion_rate,completion_low,completion_high,\
         collision_rate,collision_low,collision_high,min_clearance_m,mean_clearance_m,\
         mean_orbit_time_s,mean_flight_time_s\n",
    );
    for (s, cell) in cells.iter().zip(&study.cells) {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{},{},{},{}",
            s.cell,
            field(&cell.label()),
            s.runs,
            s.completed,
            s.crashed,
            s.completion_rate(),
            s.completion.low,
            s.completion.high,
            s.collision_rate(),
            s.collision.low,
            s.collision.high,
            num(s.min_clearance),
            num(s.mean_clearance),
            num(s.mean_orbit_time),
            num(s.mean_flight_time)
        );
    }
    out
}

fn pct(v: f64) -> String {
    format!("{:.1} %", v * 100.0)
}

fn metres(v: f64) -> String {
    if v.is_finite() { format!("{v:.1}") } else { "-".into() }
}

/// The aggregate table per cell, then every run.
pub fn write_markdown(study: &Study, rows: &[RunRow], cells: &[CellSummary]) -> String {
    let mut out = String::new();
    let seeds = match (study.seeds.first(), study.seeds.last()) {
        (Some(a), Some(b)) => format!("seeds {a}..={b}"),
        _ => "no seeds".into(),
    };
    let _ = writeln!(
        out,
        "# Study: {} cells x {} ({seeds}), {} runs\n",
        cells.len(),
        study.seeds.len(),
        rows.len()
    );
    let _ = writeln!(out, "Intervals are 95 % Wilson score intervals.\n");
    out.push_str("| cell | runs | completed | collision rate (95 % CI) | min clearance m | mean clearance m | mean time in Orbit s | mean flight time s |\n");
    out.push_str("|---|---|---|---|---|---|---|---|\n");
    for (s, cell) in cells.iter().zip(&study.cells) {
        let _ = writeln!(
            out,
            "| {} | {} | {} ({}) | {} ({} – {}) | {} | {} | {:.1} | {:.1} |",
            cell.label(),
            s.runs,
            s.completed,
            pct(s.completion_rate()),
            pct(s.collision_rate()),
            pct(s.collision.low),
            pct(s.collision.high),
            metres(s.min_clearance),
            metres(s.mean_clearance),
            s.mean_orbit_time,
            s.mean_flight_time
        );
    }
    out.push_str("\n## Runs\n\n| cell | seed | outcome | flight time s | distance m | min clearance m | time in Orbit s | detail |\n");
    out.push_str("|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {:.1} | {:.0} | {} | {:.1} | {} |",
            r.cell,
            r.seed,
            r.verdict.as_str(),
            r.flight_time,
            r.distance,
            metres(r.min_clearance),
            r.orbit_time,
            r.detail.replace('|', "/")
        );
    }
    out
}

/// Completion and collision rate per cell as bars with their 95 % intervals, as SVG text.
pub fn write_chart(cells: &[CellSummary], labels: &[Cell]) -> Result<String, String> {
    let mut svg = String::new();
    let width = (220 + 110 * cells.len() as u32).clamp(480, 2400);
    {
        let root = SVGBackend::with_string(&mut svg, (width, 420)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let n = cells.len().max(1) as f64;
        let mut chart = ChartBuilder::on(&root)
            .caption("Completion and collision rate per cell (95 % intervals)", ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(60)
            .y_label_area_size(50)
            .build_cartesian_2d(-0.5..n - 0.5, 0.0..1.0)
            .map_err(|e| e.to_string())?;
        let label_of = |x: &f64| {
            let i = x.round();
            if (x - i).abs() > 1e-6 || i < 0.0 {
                return String::new();
            }
            labels.get(i as usize).map(Cell::label).unwrap_or_default()
        };
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(cells.len().max(2))
            .x_label_formatter(&label_of)
            .y_desc("rate")
            .draw()
            .map_err(|e| e.to_string())?;
        let bars = [("completion", GREEN.mix(0.7), -0.2), ("collision", RED.mix(0.7), 0.2)];
        for (name, colour, offset) in bars {
            let rate =
                |s: &CellSummary| if name == "completion" { s.completion_rate() } else { s.collision_rate() };
            let ci = |s: &CellSummary| if name == "completion" { s.completion } else { s.collision };
            chart
                .draw_series(cells.iter().enumerate().map(|(i, s)| {
                    let x = i as f64 + offset;
                    Rectangle::new([(x - 0.17, 0.0), (x + 0.17, rate(s))], colour.filled())
                }))
                .map_err(|e| e.to_string())?
                .label(name)
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], colour.filled()));
            chart
                .draw_series(cells.iter().enumerate().map(|(i, s)| {
                    let x = i as f64 + offset;
                    let c = ci(s);
                    PathElement::new(vec![(x, c.low), (x, c.high)], BLACK.stroke_width(2))
                }))
                .map_err(|e| e.to_string())?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}
