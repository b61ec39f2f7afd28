//! World model: scenario loading, swept collisions (no tunnelling), clearances.
#![allow(clippy::unwrap_used)]

use cb3a_federates::models::{HitTarget, ObstacleConfig, ObstacleShape, World, WorldConfig, WorldError};
use nalgebra::Point3;

fn world(obstacles: Vec<ObstacleConfig>) -> World {
    World::new(&WorldConfig { obstacles, ..WorldConfig::default() }, 1).unwrap()
}

fn mast(id: u32, e: f64, n: f64, radius: f64, height: f64) -> ObstacleConfig {
    ObstacleConfig {
        id,
        name: format!("mast{id}"),
        shape: ObstacleShape::Cylinder { centre: [e, n], radius, height },
    }
}

#[test]
fn a_scenario_world_loads_from_toml() {
    let text = r#"
        [terrain]
        flat_height = 0.0
        [terrain.height_field]
        origin_east = -100.0
        origin_north = -100.0
        spacing = 100.0
        cols = 3
        rows = 3
        heights = [0, 0, 0, 0, 10, 0, 0, 0, 0]
        [wind]
        speed = 5.0
        from_deg = 270.0
        gust = { intensity = 1.0, min_period = 3.0, max_period = 20.0, components = 4 }
        [[obstacles]]
        id = 1
        name = "tower"
        kind = "cylinder"
        centre = [0.0, 0.0]
        radius = 3.0
        height = 60.0
        [[obstacles]]
        id = 2
        name = "barn"
        kind = "building"
        centre = [200.0, 0.0]
        half_extents = [20.0, 10.0]
        yaw_deg = 30.0
        height = 12.0
        [[obstacles]]
        id = 3
        kind = "power_line"
        a = [-300.0, 0.0]
        b = [-300.0, 400.0]
        height = 25.0
        clearance = 2.0
    "#;
    let cfg: WorldConfig = toml::from_str(text).unwrap();
    let w = World::new(&cfg, 9).unwrap();
    assert_eq!(w.obstacles().len(), 3);
    // The tower stands on the 10 m hill in the middle of the height field.
    assert!((w.obstacles()[0].top() - 70.0).abs() < 1e-9);
    assert!((w.obstacles()[2].top() - 27.0).abs() < 1e-9);
    assert_eq!(w.obstacles()[1].name(), "barn");
}

#[test]
fn a_fast_aircraft_does_not_tunnel_through_a_thin_mast() {
    let w = world(vec![mast(5, 0.0, 0.0, 0.3, 100.0)]);
    // 600 m in one step, both ends far from the mast.
    let (a, b) = (Point3::new(-300.0, 0.4, 50.0), Point3::new(300.0, 0.4, 50.0));
    let hit = w.sweep(&a, &b, 1.0).unwrap();
    assert_eq!(hit.target, HitTarget::Obstacle { id: 5, name: "mast5".into() });
    // Sphere of 1 m touching a 0.3 m mast, 0.4 m off the centre line.
    let touch_x = -((1.3f64).powi(2) - 0.16).sqrt();
    assert!((hit.point.x - touch_x).abs() < 1e-3, "{:?}", hit.point);
    assert!((hit.fraction - (touch_x + 300.0) / 600.0).abs() < 1e-5);
    // Above the top the same sweep is clear.
    assert!(w.sweep(&Point3::new(-300.0, 0.4, 102.0), &Point3::new(300.0, 0.4, 102.0), 1.0).is_none());
}

#[test]
fn the_first_of_several_obstacles_is_reported() {
    let w = world(vec![mast(1, 100.0, 0.0, 5.0, 50.0), mast(2, 50.0, 0.0, 5.0, 50.0)]);
    let hit = w.sweep(&Point3::new(0.0, 0.0, 20.0), &Point3::new(200.0, 0.0, 20.0), 1.0).unwrap();
    assert!(matches!(hit.target, HitTarget::Obstacle { id: 2, .. }), "{hit:?}");
}

#[test]
fn rotated_building_is_hit_where_its_footprint_is() {
    let b = ObstacleConfig {
        id: 9,
        name: "hangar".into(),
        shape: ObstacleShape::Building {
            centre: [0.0, 0.0],
            half_extents: [50.0, 5.0],
            yaw_deg: 90.0,
            height: 20.0,
        },
    };
    let w = world(vec![b]);
    // Yawed 90°, the long side runs north-south: a line 30 m north crosses it.
    assert!(w.sweep(&Point3::new(-100.0, 30.0, 10.0), &Point3::new(100.0, 30.0, 10.0), 0.5).is_some());
    // Unrotated it would reach x = ±50 on the east-west axis; rotated it does not.
    assert!(w.sweep(&Point3::new(30.0, -100.0, 10.0), &Point3::new(30.0, 100.0, 10.0), 0.5).is_none());
}

#[test]
fn power_line_is_struck_at_cable_height_and_cleared_below() {
    let line = ObstacleConfig {
        id: 4,
        name: "line".into(),
        shape: ObstacleShape::PowerLine { a: [0.0, -200.0], b: [0.0, 200.0], height: 30.0, clearance: 2.0 },
    };
    let w = world(vec![line]);
    assert!(w.sweep(&Point3::new(-50.0, 0.0, 31.0), &Point3::new(50.0, 0.0, 31.0), 1.0).is_some());
    assert!(w.sweep(&Point3::new(-50.0, 0.0, 20.0), &Point3::new(50.0, 0.0, 20.0), 1.0).is_none());
    // Beyond the poles there is no cable.
    assert!(w.sweep(&Point3::new(-50.0, 300.0, 30.0), &Point3::new(50.0, 300.0, 30.0), 1.0).is_none());
}

#[test]
fn descending_into_flat_ground_reports_ground_impact() {
    let w = world(vec![]);
    let hit = w.sweep(&Point3::new(0.0, 0.0, 10.0), &Point3::new(100.0, 0.0, -10.0), 1.0).unwrap();
    assert_eq!(hit.target, HitTarget::Ground);
    assert!((hit.point.z - 1.0).abs() < 1e-9 && (hit.point.x - 45.0).abs() < 1e-9, "{:?}", hit.point);
}

#[test]
fn clearances_measure_distance_to_the_surface() {
    let w = world(vec![mast(1, 100.0, 0.0, 5.0, 50.0)]);
    let c = w.clearances_from_point(&Point3::new(0.0, 0.0, 20.0));
    assert_eq!(c.len(), 1);
    assert!((c[0].distance - 95.0).abs() < 1e-6);
    let s = w.clearances_from_segment(&Point3::new(0.0, 30.0, 20.0), &Point3::new(200.0, 30.0, 20.0));
    assert!((s[0].distance - 25.0).abs() < 1e-6, "{s:?}");
    let above = w.clearances_from_point(&Point3::new(100.0, 0.0, 80.0));
    assert!((above[0].distance - 30.0).abs() < 1e-6);
}

#[test]
fn bad_obstacles_are_typed_errors_naming_the_obstacle() {
    let err =
        World::new(&WorldConfig { obstacles: vec![mast(3, 0.0, 0.0, -1.0, 10.0)], ..Default::default() }, 1)
            .unwrap_err();
    assert!(matches!(&err, WorldError::Obstacle { id: 3, reason } if reason.contains("radius")), "{err}");
    let dup = World::new(
        &WorldConfig {
            obstacles: vec![mast(3, 0.0, 0.0, 1.0, 10.0), mast(3, 9.0, 0.0, 1.0, 10.0)],
            ..Default::default()
        },
        1,
    )
    .unwrap_err();
    assert_eq!(dup, WorldError::DuplicateId(3));
    let bad_kind: Result<WorldConfig, _> = toml::from_str("[[obstacles]]\nid = 1\nkind = \"pyramid\"\n");
    assert!(bad_kind.is_err());
}

/// Segment-to-point distance in the horizontal plane, computed independently of parry.
fn seg_dist(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> f64 {
    let (abx, aby) = (b.0 - a.0, b.1 - a.1);
    let len2 = abx * abx + aby * aby;
    let t = if len2 > 0.0 { (((c.0 - a.0) * abx + (c.1 - a.1) * aby) / len2).clamp(0.0, 1.0) } else { 0.0 };
    ((a.0 + abx * t - c.0).powi(2) + (a.1 + aby * t - c.1).powi(2)).sqrt()
}

proptest::proptest! {
    /// Level sweeps of any length past a mast hit it exactly when the path comes
    /// within mast radius + sphere radius of its axis: nothing tunnels.
    #[test]
    fn level_sweeps_hit_a_mast_iff_they_pass_within_reach(
        ax in -500.0f64..500.0, ay in -500.0f64..500.0, bx in -500.0f64..500.0, by in -500.0f64..500.0,
        z in 5.0f64..90.0, mast_r in 0.2f64..5.0, ball_r in 0.5f64..2.0,
    ) {
        let w = world(vec![mast(1, 0.0, 0.0, mast_r, 100.0)]);
        let reach = mast_r + ball_r;
        let d = seg_dist((ax, ay), (bx, by), (0.0, 0.0));
        proptest::prop_assume!((d - reach).abs() > 1e-3);
        let hit = w.sweep(&Point3::new(ax, ay, z), &Point3::new(bx, by, z), ball_r);
        proptest::prop_assert_eq!(hit.is_some(), d < reach, "d {} reach {} hit {:?}", d, reach, hit);
        if let Some(h) = hit {
            let c = w.clearances_from_point(&h.point);
            proptest::prop_assert!((c[0].distance - ball_r).abs() < 1e-3, "contact at {:?}", c);
        }
    }
}

proptest::proptest! {
    /// Ground impact on a random height field is the first point where the path
    /// comes down to the surface: clear before it (checked by dense sampling),
    /// touching at it, and `None` only when the whole path stays clear.
    #[test]
    fn ground_contact_on_height_fields_is_the_first_touch(
        heights in proptest::collection::vec(0.0f64..80.0, 16),
        a in (-50.0f64..350.0, -50.0f64..350.0, 20.0f64..120.0),
        b in (-50.0f64..350.0, -50.0f64..350.0, -10.0f64..120.0),
    ) {
        let terrain = cb3a_federates::models::TerrainConfig {
            flat_height: 0.0,
            height_field: Some(cb3a_federates::models::HeightFieldConfig {
                origin_east: 0.0, origin_north: 0.0, spacing: 100.0, cols: 4, rows: 4, heights,
            }),
        };
        let w = World::new(&WorldConfig { terrain, ..WorldConfig::default() }, 1).unwrap();
        let (pa, pb) = (Point3::new(a.0, a.1, a.2), Point3::new(b.0, b.1, b.2));
        let gap = |t: f64| {
            let p = pa + (pb - pa) * t;
            p.z - 1.0 - w.terrain().height_at(p.x, p.y)
        };
        proptest::prop_assume!(gap(0.0) > 1e-6);
        let hit = w.sweep(&pa, &pb, 1.0);
        let end = hit.as_ref().map_or(1.0, |h| h.fraction);
        for i in 0..2000 {
            let t = end * i as f64 / 2000.0;
            proptest::prop_assert!(gap(t) > -1e-6, "below ground at t={} before the reported contact {:?}", t, hit);
        }
        if let Some(h) = hit {
            proptest::prop_assert_eq!(h.target, HitTarget::Ground);
            proptest::prop_assert!(gap(h.fraction).abs() < 1e-6, "gap {} at contact", gap(h.fraction));
        }
    }
}
