//! KML (Google Earth) and GeoJSON (QGIS) of the flown track, the plan and the obstacles.
//! Coordinates are longitude, latitude, altitude (m above the WGS-84 ellipsoid, which the
//! local frame is anchored to), in that order in both formats.

use std::fmt::Write;

use nalgebra::Point3;
use serde_json::{Value, json};

use super::{Report, Sample};
use crate::models::{GeoFrame, ObstacleShape};

/// Vertices of a cylinder's outline.
const CIRCLE_VERTICES: usize = 24;

/// An obstacle seen from above (m, ENU).
pub(crate) enum Footprint {
    /// A closed ring, counter-clockwise, first vertex repeated last.
    Ring(Vec<[f64; 2]>),
    /// A cable from one pole to the other.
    Line([f64; 2], [f64; 2]),
}

pub(crate) fn footprint(shape: &ObstacleShape) -> Footprint {
    match shape {
        ObstacleShape::Cylinder { centre, radius, .. } => {
            let mut ring: Vec<[f64; 2]> = (0..CIRCLE_VERTICES)
                .map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / CIRCLE_VERTICES as f64;
                    [centre[0] + radius * a.cos(), centre[1] + radius * a.sin()]
                })
                .collect();
            ring.push(ring[0]);
            Footprint::Ring(ring)
        }
        ObstacleShape::Building { centre, half_extents: [hx, hy], yaw_deg, .. } => {
            // Clockwise from north is a negative rotation about up.
            let (s, c) = (-yaw_deg.to_radians()).sin_cos();
            let mut ring: Vec<[f64; 2]> = [(-hx, -hy), (*hx, -hy), (*hx, *hy), (-hx, *hy)]
                .iter()
                .map(|(x, y)| [centre[0] + x * c - y * s, centre[1] + x * s + y * c])
                .collect();
            ring.push(ring[0]);
            Footprint::Ring(ring)
        }
        ObstacleShape::PowerLine { a, b, .. } => Footprint::Line(*a, *b),
    }
}

fn lon_lat_alt(frame: &GeoFrame, east: f64, north: f64, up: f64) -> [f64; 3] {
    let g = frame.to_geodetic(&Point3::new(east, north, up));
    [g.lon_deg, g.lat_deg, g.alt_m]
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn kml_coords(points: &[[f64; 3]]) -> String {
    points.iter().map(|[lon, lat, alt]| format!("{lon:.8},{lat:.8},{alt:.2}")).collect::<Vec<_>>().join(" ")
}

/// The plan's waypoints, in flying order, as (id, leg, east, north, altitude).
fn plan_points(report: &Report) -> Vec<(i32, &'static str, f64, f64, f64)> {
    report.plan().iter().map(|w| (w.id, w.leg.as_str(), w.east, w.north, w.altitude)).collect()
}

/// The flight as a KML document: the track, the plan, every waypoint, the obstacles
/// (extruded to their tops) and the crash point.
pub fn kml(report: &Report, samples: &[&Sample]) -> String {
    let frame = report.recorder.frame();
    let mut k = String::new();
    let _ = writeln!(k, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(k, r#"<kml xmlns="http://www.opengis.net/kml/2.2"><Document>"#);
    let _ = writeln!(k, "<name>{}</name>", escape(&report.summary_title()));
    let _ = writeln!(
        k,
        r#"<Style id="track"><LineStyle><color>ff0000ff</color><width>2</width></LineStyle></Style><Style id="plan"><LineStyle><color>ffff0000</color><width>1</width></LineStyle></Style><Style id="obstacle"><LineStyle><color>ff0080ff</color></LineStyle><PolyStyle><color>800080ff</color></PolyStyle></Style>"#
    );
    let track: Vec<[f64; 3]> = samples.iter().map(|s| [s.longitude, s.latitude, s.altitude]).collect();
    let _ = writeln!(
        k,
        "<Placemark><name>track</name><styleUrl>#track</styleUrl><LineString><altitudeMode>absolute</altitudeMode><coordinates>{}</coordinates></LineString></Placemark>",
        kml_coords(&track)
    );
    let plan: Vec<[f64; 3]> =
        plan_points(report).iter().map(|&(_, _, e, n, a)| lon_lat_alt(frame, e, n, a)).collect();
    let _ = writeln!(
        k,
        "<Placemark><name>plan</name><styleUrl>#plan</styleUrl><LineString><altitudeMode>absolute</altitudeMode><coordinates>{}</coordinates></LineString></Placemark>",
        kml_coords(&plan)
    );
    for (&(id, leg, ..), p) in plan_points(report).iter().zip(&plan) {
        let _ = writeln!(
            k,
            "<Placemark><name>waypoint {id} ({leg})</name><Point><altitudeMode>absolute</altitudeMode><coordinates>{}</coordinates></Point></Placemark>",
            kml_coords(&[*p])
        );
    }
    for [e, n, a] in report.recorder.temporary_waypoints() {
        let _ = writeln!(
            k,
            "<Placemark><name>temporary waypoint</name><Point><altitudeMode>absolute</altitudeMode><coordinates>{}</coordinates></Point></Placemark>",
            kml_coords(&[lon_lat_alt(frame, *e, *n, *a)])
        );
    }
    for o in report.recorder.world().map(|w| w.obstacles()).unwrap_or_default() {
        let name = escape(&format!("{} (id {}, top {:.0} m)", o.name(), o.id(), o.top()));
        let geometry = match footprint(o.spec()) {
            Footprint::Ring(ring) => {
                let ring: Vec<[f64; 3]> =
                    ring.iter().map(|[e, n]| lon_lat_alt(frame, *e, *n, o.top())).collect();
                format!(
                    "<Polygon><extrude>1</extrude><altitudeMode>absolute</altitudeMode><outerBoundaryIs><LinearRing><coordinates>{}</coordinates></LinearRing></outerBoundaryIs></Polygon>",
                    kml_coords(&ring)
                )
            }
            Footprint::Line(a, b) => format!(
                "<LineString><extrude>1</extrude><altitudeMode>absolute</altitudeMode><coordinates>{}</coordinates></LineString>",
                kml_coords(&[
                    lon_lat_alt(frame, a[0], a[1], o.top()),
                    lon_lat_alt(frame, b[0], b[1], o.top())
                ])
            ),
        };
        let _ =
            writeln!(k, "<Placemark><name>{name}</name><styleUrl>#obstacle</styleUrl>{geometry}</Placemark>");
    }
    if let Some((e, n, u)) = report.crash() {
        let _ = writeln!(
            k,
            "<Placemark><name>crash</name><Point><altitudeMode>absolute</altitudeMode><coordinates>{}</coordinates></Point></Placemark>",
            kml_coords(&[lon_lat_alt(frame, e, n, u)])
        );
    }
    k.push_str("</Document></kml>\n");
    k
}

fn feature(geometry: Value, properties: Value) -> Value {
    json!({ "type": "Feature", "geometry": geometry, "properties": properties })
}

/// The flight as a GeoJSON FeatureCollection (RFC 7946): the track and the plan as
/// LineStrings, waypoints and the crash as Points, obstacles as Polygons (power lines as
/// LineStrings) with their heights in the properties.
pub fn geojson(report: &Report, samples: &[&Sample]) -> String {
    let frame = report.recorder.frame();
    let mut features = Vec::new();
    let track: Vec<[f64; 3]> = samples.iter().map(|s| [s.longitude, s.latitude, s.altitude]).collect();
    features.push(feature(json!({"type": "LineString", "coordinates": track}), json!({"kind": "track"})));
    let points = plan_points(report);
    let plan: Vec<[f64; 3]> = points.iter().map(|&(_, _, e, n, a)| lon_lat_alt(frame, e, n, a)).collect();
    features.push(feature(json!({"type": "LineString", "coordinates": plan}), json!({"kind": "plan"})));
    for (&(id, leg, ..), p) in points.iter().zip(&plan) {
        features.push(feature(
            json!({"type": "Point", "coordinates": p}),
            json!({"kind": "waypoint", "id": id, "leg": leg}),
        ));
    }
    for [e, n, a] in report.recorder.temporary_waypoints() {
        features.push(feature(
            json!({"type": "Point", "coordinates": lon_lat_alt(frame, *e, *n, *a)}),
            json!({"kind": "temporary_waypoint"}),
        ));
    }
    for o in report.recorder.world().map(|w| w.obstacles()).unwrap_or_default() {
        let geometry = match footprint(o.spec()) {
            Footprint::Ring(ring) => {
                let ring: Vec<[f64; 3]> =
                    ring.iter().map(|[e, n]| lon_lat_alt(frame, *e, *n, o.top())).collect();
                json!({"type": "Polygon", "coordinates": [ring]})
            }
            Footprint::Line(a, b) => json!({"type": "LineString", "coordinates": [
                lon_lat_alt(frame, a[0], a[1], o.top()), lon_lat_alt(frame, b[0], b[1], o.top())
            ]}),
        };
        features.push(feature(
            geometry,
            json!({"kind": "obstacle", "id": o.id(), "name": o.name(), "top_m_above_home": o.top()}),
        ));
    }
    if let Some((e, n, u)) = report.crash() {
        features.push(feature(
            json!({"type": "Point", "coordinates": lon_lat_alt(frame, e, n, u)}),
            json!({"kind": "crash"}),
        ));
    }
    let doc = json!({ "type": "FeatureCollection", "features": features });
    format!("{doc}\n")
}
