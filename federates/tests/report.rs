//! `cb3a run --out`: every summary figure recomputed from the trajectory file and the
//! scenario's obstacles; KML and GeoJSON read back with real parsers; the overview SVG
//! rendered to pixels. One run of the obstacle scenario (obstacles, planner detours, an
//! orbit) feeds every test.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use nalgebra::Point3;

use cb3a_federates::components::{self, AircraftComponent};
use cb3a_federates::models::World;
use cb3a_federates::report::{Recorder, Summary, TRAJECTORY_COLUMNS, state_colour};
use cb3a_federates::runner::{self, RunOptions};
use cb3a_federates::scenario::Scenario;

struct Run {
    dir: tempfile::TempDir,
    scenario: Scenario,
    summary: Summary,
    state_names: Vec<String>,
    /// The aircraft model's own closest approach per obstacle (checked at every sub-step).
    model_clearance: Vec<(u32, f64)>,
}

fn scenario(name: &str) -> Scenario {
    let path: PathBuf = [env!("CARGO_MANIFEST_DIR"), "..", "federations", "geosurv2", name].iter().collect();
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn run() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| {
        let scenario = scenario("obstacles.toml");
        let mut rec = Recorder::new(&scenario, true).unwrap();
        let report = runner::run(
            &scenario,
            components::build(&scenario).unwrap(),
            RunOptions { observer: Some(&mut rec), ..Default::default() },
        )
        .unwrap();
        let aircraft =
            report.components.iter().find_map(|c| c.as_any().downcast_ref::<AircraftComponent>()).unwrap();
        let model_clearance = aircraft.min_clearance().iter().map(|(k, v)| (*k, *v)).collect();
        let state_names = rec.state_names().to_vec();
        let finished = rec.finish(report.outcome.clone(), report.end_time, &report.log);
        let dir = tempfile::tempdir().unwrap();
        // Every step, so the file holds exactly the samples the summary was computed from.
        finished.write_all(dir.path(), scenario.run.step).unwrap();
        Run { dir, summary: finished.summary.clone(), scenario, state_names, model_clearance }
    })
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// trajectory.csv as rows of named fields.
fn rows(dir: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let text = read(dir, "trajectory.csv");
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    assert_eq!(header, TRAJECTORY_COLUMNS);
    lines.map(|l| header.iter().cloned().zip(l.split(',').map(String::from)).collect()).collect()
}

fn num(row: &std::collections::HashMap<String, String>, k: &str) -> f64 {
    row[k].parse().unwrap_or_else(|e| panic!("{k} = {:?}: {e}", row[k]))
}

#[test]
fn summary_figures_are_those_of_the_trajectory_file() {
    let run = run();
    let rows = rows(run.dir.path());
    let s = &run.summary;
    assert!(s.outcome.as_ref().is_some_and(|o| o.to_string().starts_with("completed")), "{:?}", s.outcome);

    // Distance: the sum of the horizontal segments of the trajectory.
    let mut distance = 0.0;
    for w in rows.windows(2) {
        distance +=
            (num(&w[1], "east") - num(&w[0], "east")).hypot(num(&w[1], "north") - num(&w[0], "north"));
    }
    assert!((distance - s.distance).abs() < 1.0, "file {distance} vs summary {}", s.distance);
    assert!(s.distance > 5000.0, "the mission flies kilometres: {}", s.distance);

    // Flight time: leaving the rail to touching down.
    let airborne = |r: &std::collections::HashMap<String, String>| {
        r["phase"] == "flying" || r["phase"] == "under_parachute"
    };
    let up = rows.iter().find(|r| airborne(r)).map(|r| num(r, "time")).unwrap();
    let down = rows.iter().find(|r| r["phase"] == "landed").map(|r| num(r, "time")).unwrap();
    assert!((down - up - s.flight_time).abs() < 1e-6, "{} vs {}", down - up, s.flight_time);

    // Fuel.
    let used = num(&rows[0], "fuel") - num(rows.last().unwrap(), "fuel");
    assert!((used - (s.fuel_start - s.fuel_end)).abs() < 1e-3, "{used}");

    // Time in each state: one step per row.
    let step = run.scenario.run.step;
    for st in &s.states {
        let n = rows.iter().filter(|r| r["sbed_state"] == st.state).count();
        assert!((n as f64 * step - st.seconds).abs() < 1e-6, "{}: {n} rows vs {} s", st.state, st.seconds);
    }
    for must in ["Launch", "FlyRoute", "FlySurvey", "Orbit", "WindEstimationPass", "Release"] {
        assert!(s.states.iter().any(|t| t.state.starts_with(must)), "{must} missing from {:?}", s.states);
    }

    // Closest approach: recomputed from the rows and the scenario's obstacles.
    let world = World::new(&run.scenario.world, 0).unwrap();
    assert_eq!(s.obstacles.len(), run.scenario.world.obstacles.len());
    for o in &s.obstacles {
        let ob = world.obstacles().iter().find(|w| w.id() == o.id).unwrap();
        let mut best = f64::INFINITY;
        for r in rows.iter().filter(|r| airborne(r)) {
            let p = Point3::new(num(r, "east"), num(r, "north"), num(r, "up"));
            best = best.min(ob.shape().distance_to_point(ob.pose(), &p, true));
        }
        assert!((best - o.distance).abs() < 0.01, "obstacle {}: file {best} vs summary {}", o.id, o.distance);
        // The model checks every sub-step, the samples once a step: never closer than it saw.
        let model = run.model_clearance.iter().find(|(id, _)| *id == o.id).unwrap().1;
        assert!(
            o.distance >= model - 1e-9 && o.distance - model < 2.0,
            "{}: {} vs {model}",
            o.id,
            o.distance
        );
    }

    // Worst cross-track per leg, after capture: one leg per run of rows on one track.
    let mut legs: Vec<(String, bool, Option<f64>)> = Vec::new();
    let mut on_leg = false;
    for r in &rows {
        if r["autopilot_mode"] != "leg" || r["cross_track"].is_empty() {
            on_leg = false;
            continue;
        }
        if !on_leg || legs.last().is_some_and(|l| l.0 != r["target"]) {
            legs.push((r["target"].clone(), false, None));
        }
        on_leg = true;
        let x = num(r, "cross_track").abs();
        let Some(leg) = legs.last_mut() else { continue };
        leg.1 |= x <= 5.0;
        if leg.1 {
            leg.2 = Some(leg.2.map_or(x, |w: f64| w.max(x)));
        }
    }
    assert_eq!(legs.len(), s.legs.len(), "{legs:?} vs {:?}", s.legs);
    assert!(s.legs.len() >= 4, "three survey legs, one resumed after the orbit: {:?}", s.legs);
    for (file, leg) in legs.iter().zip(&s.legs) {
        assert_eq!(file.0, leg.waypoint.to_string());
        match (file.2, leg.worst) {
            (Some(a), Some(b)) => assert!((a - b).abs() < 0.01, "leg {}: {a} vs {b}", leg.waypoint),
            (a, b) => assert_eq!(a.is_some(), b.is_some(), "leg {}", leg.waypoint),
        }
    }
    // Messages: every position update the autopilot published reached SBED and the planner.
    let (published, delivered) = s.messages["PositionUpdate"];
    assert!(published > 1000 && delivered >= 2 * published - 2, "{published} {delivered}");
    let table = s.table();
    for o in &s.obstacles {
        assert!(table.contains(&o.name), "{table}");
    }
}

fn lon_lat_alt_ok(run: &Run, p: [f64; 3]) {
    let h = run.scenario.home;
    assert!((p[0] - h.longitude).abs() < 0.2, "longitude first: {p:?}");
    assert!((p[1] - h.latitude).abs() < 0.2, "latitude second: {p:?}");
    assert!(
        p[2] > h.altitude - 5.0 && p[2] < h.altitude + 1000.0,
        "altitude third, above the ellipsoid: {p:?}"
    );
}

#[test]
fn kml_parses_with_track_plan_waypoints_and_closed_obstacle_rings() {
    use quick_xml::events::Event;
    let run = run();
    let text = read(run.dir.path(), "flight.kml");
    let mut reader = quick_xml::Reader::from_str(&text);
    let mut path: Vec<String> = Vec::new();
    let mut placemarks = 0;
    let mut rings = 0;
    let mut names = Vec::new();
    loop {
        match reader.read_event().unwrap() {
            Event::Start(e) => path.push(String::from_utf8(e.name().as_ref().to_vec()).unwrap()),
            Event::End(e) => {
                let name = path.pop().unwrap();
                assert_eq!(name.as_bytes(), e.name().as_ref());
                if name == "Placemark" {
                    placemarks += 1;
                }
            }
            Event::Text(t) => {
                let t = t.decode().unwrap().to_string();
                match path.last().map(String::as_str) {
                    Some("name") => names.push(t),
                    Some("coordinates") => {
                        let pts: Vec<[f64; 3]> = t
                            .split_whitespace()
                            .map(|tuple| {
                                let v: Vec<f64> = tuple.split(',').map(|x| x.parse().unwrap()).collect();
                                assert_eq!(v.len(), 3, "{tuple}");
                                [v[0], v[1], v[2]]
                            })
                            .collect();
                        assert!(!pts.is_empty());
                        for p in &pts {
                            lon_lat_alt_ok(run, *p);
                        }
                        if path.iter().any(|p| p == "LinearRing") {
                            rings += 1;
                            assert!(pts.len() >= 4 && pts.first() == pts.last(), "ring not closed: {pts:?}");
                        }
                    }
                    _ => {}
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    assert!(path.is_empty());
    let obstacles = run.scenario.world.obstacles.len();
    let plan = run.scenario.plan.len();
    assert!(placemarks >= 2 + plan + obstacles, "{placemarks} placemarks");
    assert!(rings >= 1, "cylinders and buildings are polygons");
    assert!(names.iter().any(|n| n == "track") && names.iter().any(|n| n == "plan"), "{names:?}");
    assert!(names.iter().any(|n| n == "temporary waypoint"), "the planner's detour is drawn");
}

#[test]
fn geojson_is_a_feature_collection_in_lon_lat_alt_with_closed_polygons() {
    let run = run();
    let doc: serde_json::Value = serde_json::from_str(&read(run.dir.path(), "flight.geojson")).unwrap();
    assert_eq!(doc["type"], "FeatureCollection");
    let features = doc["features"].as_array().unwrap();
    let kind = |k: &str| features.iter().filter(|f| f["properties"]["kind"] == k).collect::<Vec<_>>();
    let pos = |v: &serde_json::Value| -> [f64; 3] {
        let a = v.as_array().unwrap();
        assert_eq!(a.len(), 3);
        [a[0].as_f64().unwrap(), a[1].as_f64().unwrap(), a[2].as_f64().unwrap()]
    };
    let track = kind("track");
    assert_eq!(track.len(), 1);
    assert_eq!(track[0]["geometry"]["type"], "LineString");
    let coords = track[0]["geometry"]["coordinates"].as_array().unwrap();
    assert!(coords.len() > 1000);
    for c in coords {
        lon_lat_alt_ok(run, pos(c));
    }
    assert_eq!(kind("waypoint").len(), run.scenario.plan.len());
    assert!(!kind("temporary_waypoint").is_empty());
    let obstacles = kind("obstacle");
    assert_eq!(obstacles.len(), run.scenario.world.obstacles.len());
    let mut polygons = 0;
    for o in obstacles {
        let g = &o["geometry"];
        match g["type"].as_str().unwrap() {
            "Polygon" => {
                polygons += 1;
                let ring = g["coordinates"][0].as_array().unwrap();
                assert!(ring.len() >= 4);
                assert_eq!(pos(&ring[0]), pos(ring.last().unwrap()), "ring closed");
                // RFC 7946: exterior rings counter-clockwise (positive shoelace area in lon/lat).
                let pts: Vec<[f64; 3]> = ring.iter().map(pos).collect();
                let area: f64 = pts.windows(2).map(|w| w[0][0] * w[1][1] - w[1][0] * w[0][1]).sum();
                assert!(area > 0.0, "exterior ring clockwise: {area}");
                for p in pts {
                    lon_lat_alt_ok(run, p);
                }
            }
            "LineString" => {}
            other => panic!("obstacle geometry {other}"),
        }
        assert!(o["properties"]["top_m_above_home"].as_f64().unwrap() > 0.0);
    }
    assert!(polygons >= 1);
}

#[test]
fn the_overview_svg_renders_with_the_track_in_its_state_colours() {
    let run = run();
    let svg = read(run.dir.path(), "overview.svg");
    let mut options = resvg::usvg::Options::default();
    // Labels need a font; the track and the shapes do not, and the checks below hold without.
    options.fontdb_mut().load_system_fonts();
    // Debian's fonts-dejavu has no "Arial", fontdb's default for sans-serif.
    options.fontdb_mut().set_sans_serif_family("DejaVu Sans");
    let tree = resvg::usvg::Tree::from_str(&svg, &options).unwrap();
    let size = tree.size().to_int_size();
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height()).unwrap();
    resvg::render(&tree, resvg::tiny_skia::Transform::default(), &mut pixmap.as_mut());
    if let Some(out) = std::env::var_os("CB3A_OVERVIEW_PNG") {
        pixmap.save_png(out).unwrap();
    }
    let px: Vec<[u8; 4]> = pixmap.data().chunks(4).map(|c| [c[0], c[1], c[2], c[3]]).collect();
    let drawn = px.iter().filter(|p| p[3] > 0 && !(p[0] > 245 && p[1] > 245 && p[2] > 245)).count();
    assert!(drawn * 50 > px.len(), "only {drawn} of {} pixels are not background", px.len());
    // The states the aircraft spent longest in must show in their own colour.
    for st in run.summary.states.iter().filter(|s| s.seconds > 30.0) {
        let i = run.state_names.iter().position(|n| *n == st.state).unwrap();
        let (r, g, b) = state_colour(i);
        let n = px
            .iter()
            .filter(|p| p[3] == 255 && p[0].abs_diff(r) < 4 && p[1].abs_diff(g) < 4 && p[2].abs_diff(b) < 4)
            .count();
        assert!(n > 50, "{} ({r},{g},{b}) shows in {n} pixels", st.state);
    }
}
