//! `[[obstacle_field]]`: random obstacle fields in the scenario format. A field is a pure
//! function of its seed, places what it is asked where it is asked, and the scenario's
//! seed (or `reseed`) draws a new one.
#![allow(clippy::unwrap_used)]

use std::path::Path;

use cb3a_federates::models::ObstacleShape;
use cb3a_federates::scenario::{Scenario, ScenarioError};

const PLAN: &str = r#"
name = "fields"
seed = 3
[launch]
east = 0.0
north = 0.0
[[plan]]
id = 1
leg = "route"
east = 0.0
north = 1000.0
altitude = 80.0
speed = 30.0
[[plan]]
id = 2
leg = "survey"
start = [500.0, 1000.0]
east = 500.0
north = 3000.0
altitude = 80.0
speed = 28.0
[[world.obstacles]]
id = 40
kind = "cylinder"
centre = [100.0, 100.0]
radius = 2.0
height = 20.0
"#;

fn load(field: &str) -> Result<Scenario, ScenarioError> {
    Scenario::parse(&format!("{PLAN}\n[[obstacle_field]]\n{field}"), Path::new("fields.toml"))
}

fn centre(shape: &ObstacleShape) -> [f64; 2] {
    match shape {
        ObstacleShape::Cylinder { centre, .. } | ObstacleShape::Building { centre, .. } => *centre,
        ObstacleShape::PowerLine { a, b, .. } => [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0],
    }
}

fn height(shape: &ObstacleShape) -> f64 {
    match shape {
        ObstacleShape::Cylinder { height, .. }
        | ObstacleShape::Building { height, .. }
        | ObstacleShape::PowerLine { height, .. } => *height,
    }
}

#[test]
fn the_same_seed_draws_the_same_field_and_another_seed_another() {
    let a = load("count = 50").unwrap();
    let b = load("count = 50").unwrap();
    assert_eq!(a.world.obstacles, b.world.obstacles);
    let mut c = load("count = 50").unwrap();
    c.reseed(4).unwrap();
    assert_ne!(a.world.obstacles, c.world.obstacles);
    assert_eq!(c.world.obstacles.len(), 51, "the listed obstacle stays, the field is drawn again");
    c.reseed(3).unwrap();
    assert_eq!(a.world.obstacles, c.world.obstacles, "back to seed 3, back to the first field");
}

#[test]
fn a_field_with_its_own_seed_ignores_the_scenario_seed() {
    let mut a = load("count = 20\nseed = 99").unwrap();
    let before = a.world.obstacles.clone();
    a.reseed(12345).unwrap();
    assert_eq!(a.world.obstacles, before);
}

#[test]
fn obstacles_stand_along_the_chosen_leg_within_the_offset() {
    let s =
        load("count = 300\nlegs = [2]\noffset = [20.0, 60.0]\nkinds = [\"cylinder\"]\nheight = [5.0, 9.0]")
            .unwrap();
    let drawn = &s.world.obstacles[1..];
    assert_eq!(drawn.len(), 300);
    for o in drawn {
        let [e, n] = centre(&o.shape);
        // Leg 2 runs north from (500, 1000) to (500, 3000).
        let lateral = (e - 500.0).abs();
        assert!((20.0 - 1e-9..=60.0 + 1e-9).contains(&lateral), "{o:?}");
        assert!((1000.0..=3000.0).contains(&n), "{o:?}");
        assert!(matches!(o.shape, ObstacleShape::Cylinder { .. }));
        assert!((5.0..=9.0).contains(&height(&o.shape)));
        assert!(o.id > 40, "ids follow the listed ones: {}", o.id);
    }
    let east_side = drawn.iter().filter(|o| centre(&o.shape)[0] > 500.0).count();
    assert!((100..=200).contains(&east_side), "both sides of the track: {east_side} of 300 east");
    let mut ids: Vec<u32> = s.world.obstacles.iter().map(|o| o.id).collect();
    ids.dedup();
    assert_eq!(ids.len(), 301);
}

#[test]
fn area_fields_fill_the_rectangle_and_keep_the_catapult_clear() {
    let s = load(
        "count = 400\nplacement = \"area\"\narea = [[-300.0, -300.0], [300.0, 300.0]]\nkeep_clear = 120.0",
    )
    .unwrap();
    let kinds = |f: fn(&ObstacleShape) -> bool| s.world.obstacles[1..].iter().filter(|o| f(&o.shape)).count();
    assert!(kinds(|k| matches!(k, ObstacleShape::Cylinder { .. })) > 50);
    assert!(kinds(|k| matches!(k, ObstacleShape::Building { .. })) > 50);
    assert!(kinds(|k| matches!(k, ObstacleShape::PowerLine { .. })) > 50);
    for o in &s.world.obstacles[1..] {
        let [e, n] = centre(&o.shape);
        assert!((-300.0..300.0).contains(&e) && (-300.0..300.0).contains(&n), "{o:?}");
        // No part of it within keep_clear of the catapult at (0, 0).
        let reach = match &o.shape {
            ObstacleShape::Cylinder { radius, .. } => *radius,
            ObstacleShape::Building { half_extents, .. } => half_extents[0].hypot(half_extents[1]),
            ObstacleShape::PowerLine { a, b, clearance, .. } => {
                (a[0] - b[0]).hypot(a[1] - b[1]) / 2.0 + clearance
            }
        };
        assert!(e.hypot(n) - reach >= 120.0 - 1e-9, "{o:?}");
    }
}

#[test]
fn a_drawn_scenario_builds_a_world_of_every_obstacle() {
    let s = load("count = 2000\nheight = [3.0, 12.0]").unwrap();
    let world = cb3a_federates::models::World::new(&s.world, 1).unwrap();
    assert_eq!(world.obstacles().len(), 2001);
}

#[test]
fn bad_fields_are_refused_naming_the_key() {
    for (text, field) in [
        ("count = 0", "obstacle_field[0].count"),
        ("count = 5\nheight = [20.0, 10.0]", "obstacle_field[0].height"),
        ("count = 5\nlegs = [7]", "obstacle_field[0].legs"),
        ("count = 5\nplacement = \"area\"", "obstacle_field[0].area"),
        ("count = 5\nfirst_id = 38", "obstacle_field[0].first_id"),
        ("count = 5\nkinds = []", "obstacle_field[0].kinds"),
    ] {
        match load(text) {
            Err(ScenarioError::Invalid { field: f, message, .. }) => {
                assert_eq!(f, field, "{text}: {message}")
            }
            other => panic!("{text}: expected an invalid field, got {other:?}"),
        }
    }
    let e = load("count = 5\ncolour = \"red\"").unwrap_err().to_string();
    assert!(e.contains("colour"), "{e}");
}
