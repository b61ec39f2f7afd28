//! The overview picture (SVG): the flight seen from above, the track coloured by SBED
//! state, and below it altitude and terrain against the distance flown.

use plotters::prelude::*;

use super::files::decimate;
use super::geo::{Footprint, footprint};
use super::{Report, Sample};
use crate::flight_plan::LegKind;

/// Picture size (px).
const WIDTH: u32 = 900;
const HEIGHT: u32 = 1150;
/// Height of the altitude panel (px).
const PROFILE_HEIGHT: u32 = 300;
/// The track is drawn from one sample every this many seconds.
const PLOT_PERIOD_S: f64 = 0.5;

/// Colours of SBED states, by order of first visit (state index).
const STATE_COLOURS: &[(u8, u8, u8)] = &[
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (23, 190, 207),
    (188, 189, 34),
    (127, 127, 127),
];

/// The colour the track has while the sequencer is in the state of index `state`
/// ([`super::Recorder::state_names`]).
pub fn state_colour(state: usize) -> (u8, u8, u8) {
    STATE_COLOURS[state % STATE_COLOURS.len()]
}

fn rgb((r, g, b): (u8, u8, u8)) -> RGBColor {
    RGBColor(r, g, b)
}

/// Runs of consecutive samples in one state, each sharing its first point with the end of
/// the previous run so the line has no gaps.
fn runs<'a>(samples: &[&'a Sample]) -> Vec<(usize, Vec<&'a Sample>)> {
    let mut out: Vec<(usize, Vec<&Sample>)> = Vec::new();
    for s in samples {
        match out.last_mut() {
            Some((state, points)) if *state == s.state => points.push(s),
            Some((_, points)) => {
                let joint = points.last().copied();
                out.push((s.state, joint.into_iter().chain([*s]).collect()));
            }
            None => out.push((s.state, vec![s])),
        }
    }
    out
}

/// The bounds (east, north) of everything drawn, padded, with the aspect of the panel.
fn bounds(report: &Report, samples: &[&Sample], aspect: f64) -> ((f64, f64), (f64, f64)) {
    let mut xs: Vec<f64> = samples.iter().map(|s| s.east).collect();
    let mut ys: Vec<f64> = samples.iter().map(|s| s.north).collect();
    for w in report.plan() {
        xs.push(w.east);
        ys.push(w.north);
    }
    for o in report.recorder.world().map(|w| w.obstacles()).unwrap_or_default() {
        let aabb = o.aabb();
        xs.extend([aabb.mins.x, aabb.maxs.x]);
        ys.extend([aabb.mins.y, aabb.maxs.y]);
    }
    let lo = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (mut x0, mut x1, mut y0, mut y1) = (lo(&xs), hi(&xs), lo(&ys), hi(&ys));
    if !(x0.is_finite() && y0.is_finite()) {
        (x0, x1, y0, y1) = (-100.0, 100.0, -100.0, 100.0);
    }
    let pad = 0.05 * (x1 - x0).max(y1 - y0).max(100.0);
    (x0, x1, y0, y1) = (x0 - pad, x1 + pad, y0 - pad, y1 + pad);
    // Same metres per pixel on both axes.
    let (w, h) = (x1 - x0, y1 - y0);
    if w / h < aspect {
        let grow = (h * aspect - w) / 2.0;
        (x0, x1) = (x0 - grow, x1 + grow);
    } else {
        let grow = (w / aspect - h) / 2.0;
        (y0, y1) = (y0 - grow, y1 + grow);
    }
    ((x0, x1), (y0, y1))
}

fn circle(cx: f64, cy: f64, r: f64) -> Vec<(f64, f64)> {
    (0..=72)
        .map(|i| {
            let a = std::f64::consts::TAU * f64::from(i) / 72.0;
            (cx + r * a.cos(), cy + r * a.sin())
        })
        .collect()
}

/// The overview as SVG text.
pub fn svg(report: &Report) -> Result<String, String> {
    let mut out = String::new();
    draw(report, &mut out).map_err(|e| e.to_string())?;
    Ok(out)
}

fn draw(report: &Report, out: &mut String) -> Result<(), Box<dyn std::error::Error>> {
    let rec = &report.recorder;
    let samples = decimate(rec.samples(), PLOT_PERIOD_S);
    let root = SVGBackend::with_string(out, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, bottom) = root.split_vertically(HEIGHT - PROFILE_HEIGHT);

    let plot_w = f64::from(WIDTH - 90);
    let plot_h = f64::from(HEIGHT - PROFILE_HEIGHT - 90);
    let ((x0, x1), (y0, y1)) = bounds(report, &samples, plot_w / plot_h);
    let mut map = ChartBuilder::on(&top)
        .caption(report.summary_title(), ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    map.configure_mesh().x_desc("east (m)").y_desc("north (m)").light_line_style(WHITE.mix(0.0)).draw()?;

    for o in rec.world().map(|w| w.obstacles()).unwrap_or_default() {
        let style = RGBColor(120, 120, 120);
        match footprint(o.spec()) {
            Footprint::Ring(ring) => {
                let pts: Vec<(f64, f64)> = ring.iter().map(|[e, n]| (*e, *n)).collect();
                map.draw_series([Polygon::new(pts.clone(), style.mix(0.5).filled())])?;
                map.draw_series([PathElement::new(pts, style.stroke_width(1))])?;
            }
            Footprint::Line(a, b) => {
                map.draw_series([PathElement::new(vec![(a[0], a[1]), (b[0], b[1])], style.stroke_width(2))])?;
            }
        }
        let c = o.aabb().center();
        map.draw_series([Text::new(format!("{:.0} m", o.top()), (c.x, c.y), ("sans-serif", 11))])?;
    }
    for orbit in rec.orbits() {
        map.draw_series([PathElement::new(circle(orbit.east, orbit.north, orbit.ofz), RED.stroke_width(1))])?;
        map.draw_series([PathElement::new(
            circle(orbit.east, orbit.north, orbit.oaz),
            RGBColor(255, 160, 0).stroke_width(1),
        )])?;
    }
    let plan: Vec<(f64, f64)> = report.plan().iter().map(|w| (w.east, w.north)).collect();
    map.draw_series([PathElement::new(plan, BLACK.mix(0.4).stroke_width(1))])?
        .label("plan")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.mix(0.4)));
    for w in report.plan().iter().filter(|w| w.leg == LegKind::Survey) {
        if let Some((e, n)) = w.start {
            map.draw_series([PathElement::new(
                vec![(e, n), (w.east, w.north)],
                GREEN.mix(0.35).stroke_width(8),
            )])?;
        }
    }
    map.draw_series(report.plan().iter().map(|w| {
        EmptyElement::at((w.east, w.north))
            + Rectangle::new([(-4, -4), (4, 4)], BLACK.stroke_width(1))
            + Text::new(format!("{}", w.id), (6, -14), ("sans-serif", 13))
    }))?;
    map.draw_series(
        rec.temporary_waypoints().iter().map(|[e, n, _]| TriangleMarker::new((*e, *n), 5, MAGENTA.filled())),
    )?
    .label("temporary waypoint")
    .legend(|(x, y)| TriangleMarker::new((x + 10, y), 5, MAGENTA.filled()));

    let mut labelled = vec![false; rec.state_names().len()];
    for (state, points) in runs(&samples) {
        let colour = rgb(state_colour(state));
        let line = map.draw_series([PathElement::new(
            points.iter().map(|s| (s.east, s.north)).collect::<Vec<_>>(),
            colour.stroke_width(3),
        )])?;
        if let Some(seen) = labelled.get_mut(state)
            && !*seen
        {
            *seen = true;
            let name = rec.state_names().get(state).cloned().unwrap_or_default();
            line.label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3)));
        }
    }
    if let Some((e, n, _)) = report.crash() {
        map.draw_series([Cross::new((e, n), 9, RED.stroke_width(3))])?
            .label("crash")
            .legend(|(x, y)| Cross::new((x + 10, y), 5, RED.stroke_width(2)));
    }
    map.configure_series_labels().background_style(WHITE.mix(0.85)).border_style(BLACK).draw()?;

    // Altitude and terrain against the distance flown.
    let mut along = Vec::with_capacity(samples.len());
    let mut d = 0.0;
    for (i, s) in samples.iter().enumerate() {
        if i > 0 {
            d += (s.east - samples[i - 1].east).hypot(s.north - samples[i - 1].north);
        }
        along.push(d);
    }
    let zmax = samples.iter().map(|s| s.up.max(s.terrain)).fold(10.0, f64::max) * 1.1;
    let zmin = samples.iter().map(|s| s.terrain.min(s.up)).fold(0.0, f64::min);
    let mut profile = ChartBuilder::on(&bottom)
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(0.0..d.max(1.0), zmin..zmax)?;
    profile.configure_mesh().x_desc("distance flown (m)").y_desc("up (m)").draw()?;
    profile
        .draw_series(AreaSeries::new(
            along.iter().zip(&samples).map(|(x, s)| (*x, s.terrain)),
            zmin,
            RGBColor(160, 120, 80).mix(0.4),
        ))?
        .label("terrain")
        .legend(|(x, y)| {
            Rectangle::new([(x, y - 4), (x + 20, y + 4)], RGBColor(160, 120, 80).mix(0.4).filled())
        });
    let mut i: usize = 0;
    for (state, points) in runs(&samples) {
        let start = i.saturating_sub(usize::from(i > 0));
        let xs = &along[start..start + points.len()];
        i = start + points.len();
        profile.draw_series([PathElement::new(
            xs.iter().zip(&points).map(|(x, s)| (*x, s.up)).collect::<Vec<_>>(),
            rgb(state_colour(state)).stroke_width(2),
        )])?;
    }
    profile.configure_series_labels().background_style(WHITE.mix(0.85)).border_style(BLACK).draw()?;
    root.present()?;
    Ok(())
}
