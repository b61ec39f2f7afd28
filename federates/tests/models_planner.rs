//! Route planner: obstacle database, climb-over, seeded RRT detours, planning delay.
#![allow(clippy::unwrap_used)]

use cb3a_federates::models::{
    Detection, PlanError, PlannerParams, RouteKind, RoutePlanner, RrtParams, Waypoint,
};
use nalgebra::{Point2, Point3, Vector2};
use proptest::prelude::*;

fn seg_point_distance(a: Vector2<f64>, b: Vector2<f64>, c: Vector2<f64>) -> f64 {
    let ab = b - a;
    let t = ((c - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
    (a + ab * t - c).norm()
}

/// Checks, independently of the planner, that every edge keeps out of every
/// inflated obstacle and every turn's fillet fits the edges (R·tan(Δ/2) ≤ half an
/// edge shared with another turn, all of an edge ending at the goal).
fn check_path(
    path: &[Vector2<f64>],
    course: Vector2<f64>,
    obstacles: &[(Vector2<f64>, f64)],
    infl: f64,
    r: f64,
) {
    for w in path.windows(2) {
        for (c, rad) in obstacles {
            let d = seg_point_distance(w[0], w[1], *c);
            assert!(
                d >= rad + infl - 1e-6,
                "edge {:?}->{:?} passes {d:.2} m from {c:?} (needs {})",
                w[0],
                w[1],
                rad + infl
            );
        }
    }
    let n = path.len();
    for i in 0..n - 1 {
        let out = path[i + 1] - path[i];
        let d_in = if i == 0 { course } else { (path[i] - path[i - 1]).normalize() };
        let delta = d_in.angle(&out.normalize());
        let l_out = if i + 2 == n { out.norm() } else { out.norm() / 2.0 };
        let l_in = if i == 0 { f64::INFINITY } else { (path[i] - path[i - 1]).norm() / 2.0 };
        let need = r * (delta / 2.0).tan();
        assert!(
            need <= l_out.min(l_in) * (1.0 + 1e-6),
            "turn {:.1}° at {:?} needs {need:.1} m",
            delta.to_degrees(),
            path[i]
        );
    }
}

fn planner(seed: u64) -> RoutePlanner {
    RoutePlanner::new(PlannerParams::default(), seed).unwrap()
}

/// Ten obstacles in a cluster across the track from (0, 0) north to (0, 2000).
fn cluster() -> Vec<(Vector2<f64>, f64)> {
    (0..10)
        .map(|i| {
            let (row, col) = (i / 5, i % 5);
            (Vector2::new(-160.0 + col as f64 * 80.0 + row as f64 * 40.0, 900.0 + row as f64 * 120.0), 10.0)
        })
        .collect()
}

fn full_path(start: Point3<f64>, wps: &[Point3<f64>], goal: Point3<f64>) -> Vec<Vector2<f64>> {
    std::iter::once(start)
        .chain(wps.iter().copied())
        .chain(std::iter::once(goal))
        .map(|p| p.xy().coords)
        .collect()
}

#[test]
fn detour_around_ten_obstacles_is_clear_and_flyable() {
    let mut p = planner(1);
    for (c, r) in cluster() {
        p.add_obstacle(Point2::from(c), r, 200.0);
    }
    let (start, goal) = (Point3::new(0.0, 0.0, 50.0), Point3::new(0.0, 2000.0, 50.0));
    let wps = p.plan_detour(&start, 0.0, &goal).unwrap();
    assert!(!wps.is_empty());
    assert!(wps.iter().all(|w| w.z == 50.0));
    let params = p.params().clone();
    check_path(
        &full_path(start, &wps, goal),
        Vector2::new(0.0, 1.0),
        &cluster(),
        params.inflation_m,
        params.rrt.turn_radius_m,
    );
}

#[test]
fn same_seed_same_path_other_seed_other_path() {
    let plan = |seed| {
        let mut p = planner(seed);
        for (c, r) in cluster() {
            p.add_obstacle(Point2::from(c), r, 200.0);
        }
        p.plan_detour(&Point3::new(0.0, 0.0, 50.0), 0.0, &Point3::new(0.0, 2000.0, 50.0)).unwrap()
    };
    assert_eq!(plan(7), plan(7));
    assert_ne!(plan(7), plan(8));
}

#[test]
fn an_enclosed_goal_is_a_typed_no_path_error() {
    let params = PlannerParams {
        rrt: RrtParams { max_iterations: 1500, ..RrtParams::default() },
        ..Default::default()
    };
    let mut p = RoutePlanner::new(params, 3).unwrap();
    for k in 0..24 {
        let a = k as f64 * std::f64::consts::TAU / 24.0;
        p.add_obstacle(Point2::new(400.0 * a.sin(), 2000.0 + 400.0 * a.cos()), 30.0, 300.0);
    }
    let err = p.plan_detour(&Point3::new(0.0, 0.0, 50.0), 0.0, &Point3::new(0.0, 2000.0, 50.0)).unwrap_err();
    assert_eq!(err, PlanError::NoPath(1500));
    let err = p.plan_detour(&Point3::new(0.0, 0.0, 50.0), 0.0, &Point3::new(0.0, 2400.0, 50.0)).unwrap_err();
    assert!(matches!(err, PlanError::GoalBlocked(..)), "{err}");
}

#[test]
fn a_low_obstacle_far_enough_ahead_is_climbed_over() {
    let mut p = planner(1);
    p.add_obstacle(Point2::new(0.0, 1500.0), 10.0, 70.0);
    p.set_destination(Waypoint { id: 4, position: Point3::new(0.0, 3000.0, 50.0) });
    let up = p.update(0.0, &Point3::new(0.0, 0.0, 50.0), 0.0, 35.0).unwrap().unwrap();
    assert_eq!((up.cur_id, up.kind), (4, RouteKind::ClimbOver));
    assert_eq!(up.waypoints.len(), 2);
    let (w1, w2) = (up.waypoints[0], up.waypoints[1]);
    assert!(w1.z >= 70.0 + p.params().climb_margin_m && w1.z == w2.z);
    assert!(w1.y < 1500.0 - 10.0 - p.params().inflation_m && w2.y > 1500.0 + 10.0 + p.params().inflation_m);
    // Planned once: the same destination and database do not re-plan every update.
    assert_eq!(p.update(1.0, &Point3::new(0.0, 35.0, 50.0), 0.0, 35.0).unwrap(), None);
}

#[test]
fn an_issued_climb_route_is_not_replanned_for_autopilot_lag() {
    let mut p = planner(1);
    p.add_obstacle(Point2::new(0.0, 1500.0), 10.0, 70.0);
    p.set_destination(Waypoint { id: 4, position: Point3::new(0.0, 3000.0, 50.0) });
    let up = p.update(0.0, &Point3::new(0.0, 0.0, 50.0), 0.0, 35.0).unwrap().unwrap();
    let (w1, w2) = (up.waypoints[0], up.waypoints[1]);
    // At w1 the aircraft is still 5 m short of the climb, inside the vertical
    // margin but well above the real top: flying on to w2 is kept.
    p.set_destination(Waypoint { id: 101, position: w2 });
    let lagging = Point3::new(w1.x, w1.y, w1.z - 5.0);
    assert_eq!(p.update(40.0, &lagging, 0.0, 35.0).unwrap(), None);
    // The same lag toward a waypoint it did not issue counts with full margins:
    // the planner reacts (here: no flyable detour that close, a typed error).
    p.set_destination(Waypoint { id: 102, position: Point3::new(w2.x, w2.y + 1.0, w2.z) });
    let reaction = p.update(41.0, &lagging, 0.0, 35.0);
    assert!(!matches!(reaction, Ok(None)), "{reaction:?}");
}

#[test]
fn a_tall_or_close_obstacle_is_flown_around() {
    let mut p = planner(1);
    p.add_obstacle(Point2::new(0.0, 300.0), 10.0, 400.0);
    p.set_destination(Waypoint { id: 4, position: Point3::new(0.0, 3000.0, 50.0) });
    let up = p.update(0.0, &Point3::new(0.0, 0.0, 50.0), 0.0, 35.0).unwrap().unwrap();
    assert_eq!(up.kind, RouteKind::Detour);
    let params = p.params().clone();
    check_path(
        &full_path(Point3::new(0.0, 0.0, 50.0), &up.waypoints, Point3::new(0.0, 3000.0, 50.0)),
        Vector2::new(0.0, 1.0),
        &[(Vector2::new(0.0, 300.0), 10.0)],
        params.inflation_m,
        params.rrt.turn_radius_m,
    );
    // A new obstacle on the way triggers a new plan for the same destination.
    p.add_obstacle(Point2::new(0.0, 2000.0), 10.0, 400.0);
    assert!(p.update(1.0, &Point3::new(0.0, 35.0, 50.0), 0.0, 35.0).unwrap().is_some());
}

#[test]
fn the_answer_is_released_only_after_the_planning_delay() {
    let mut p = RoutePlanner::new(PlannerParams { planning_delay_s: 5.0, ..Default::default() }, 1).unwrap();
    p.add_obstacle(Point2::new(0.0, 600.0), 10.0, 400.0);
    p.set_destination(Waypoint { id: 2, position: Point3::new(0.0, 3000.0, 50.0) });
    assert_eq!(p.update(10.0, &Point3::new(0.0, 0.0, 50.0), 0.0, 35.0).unwrap(), None);
    assert_eq!(p.pending().map(|(t, _)| t), Some(15.0));
    assert_eq!(p.update(14.9, &Point3::new(0.0, 170.0, 50.0), 0.0, 35.0).unwrap(), None);
    let up = p.update(15.0, &Point3::new(0.0, 175.0, 50.0), 0.0, 35.0).unwrap().unwrap();
    assert_eq!((up.cur_id, up.planned_at), (2, 10.0));
    assert!(p.pending().is_none());
}

#[test]
fn repeated_detections_of_one_mast_merge_into_one_entry_covering_it() {
    let mut p = planner(1);
    // A mast of radius 8 at (30, 500) seen from three points along the track.
    for y in [0.0f64, 100.0, 200.0] {
        let (dx, dy) = (30.0, 500.0 - y);
        let centre_dist = (dx * dx + dy * dy).sqrt();
        let det = Detection {
            obstacle_id: 99,
            distance: centre_dist - 8.0,
            direction_deg: dx.atan2(dy).to_degrees(),
            height: 60.0,
            width_deg: 2.0 * (8.0 / centre_dist).asin().to_degrees(),
        };
        p.observe(&Point3::new(0.0, y, 40.0), 0.0, &det);
    }
    assert_eq!(p.obstacles().len(), 1);
    let o = &p.obstacles()[0];
    assert_eq!((o.sightings, o.top), (3, 60.0));
    let centre_err = (o.centre - Point2::new(30.0, 500.0)).norm();
    assert!(centre_err + 8.0 <= o.radius + 1e-6 || centre_err < 2.0, "{o:?}");
    // The line through the mast is blocked, a line well clear of it is not.
    assert_eq!(p.blocking(&Point3::new(30.0, 0.0, 40.0), &Point3::new(30.0, 900.0, 40.0)), vec![0]);
    assert!(p.blocking(&Point3::new(200.0, 0.0, 40.0), &Point3::new(200.0, 900.0, 40.0)).is_empty());
}

#[test]
fn non_finite_inputs_are_typed_errors() {
    let mut p = planner(1);
    let err =
        p.plan_detour(&Point3::new(f64::NAN, 0.0, 50.0), 0.0, &Point3::new(0.0, 2000.0, 50.0)).unwrap_err();
    assert_eq!(err, PlanError::NonFinite("start"));
    p.set_destination(Waypoint { id: 1, position: Point3::new(0.0, 100.0, 50.0) });
    assert!(matches!(
        p.update(0.0, &Point3::new(0.0, 0.0, f64::INFINITY), 0.0, 35.0),
        Err(PlanError::NonFinite(_))
    ));
}

#[test]
fn bad_planner_params_are_typed_errors() {
    let bad = PlannerParams { rrt: RrtParams { step_m: 0.0, ..RrtParams::default() }, ..Default::default() };
    assert!(matches!(RoutePlanner::new(bad, 1), Err(PlanError::BadParam { name: "rrt.step_m", .. })));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn rrt_paths_keep_clear_of_inflated_obstacles_on_random_fields(
        seed in any::<u64>(),
        field in prop::collection::vec((-200.0f64..200.0, 300.0f64..1700.0, 5.0f64..30.0), 3..12),
    ) {
        let mut p = planner(seed);
        let infl = p.params().inflation_m;
        let obstacles: Vec<(Vector2<f64>, f64)> = field.iter().map(|(e, n, r)| (Vector2::new(*e, *n), *r)).collect();
        for (c, r) in &obstacles {
            p.add_obstacle(Point2::from(*c), *r, 150.0);
        }
        let (start, goal) = (Point3::new(0.0, 0.0, 50.0), Point3::new(0.0, 2000.0, 50.0));
        match p.plan_detour(&start, 0.0, &goal) {
            Ok(wps) => {
                let r = p.params().rrt.turn_radius_m;
                check_path(&full_path(start, &wps, goal), Vector2::new(0.0, 1.0), &obstacles, infl, r);
            }
            Err(e) => prop_assert!(matches!(e, PlanError::NoPath(_)), "{e}"),
        }
    }
}
