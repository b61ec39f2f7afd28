//! Route-planner benchmark: an RRT detour around a group of 10 obstacles.
//!
//! Target: median under 5 ms in a release build. The baseline, measured in the
//! same run, is one straight-line check of the start-goal segment against the
//! same 10 inflated obstacles (what the planner does on every position update);
//! the ratio says how many such checks one full plan costs.
//!
//! Run: `cargo bench -p cb3a-federates --bench planner`

use std::hint::black_box;
use std::time::{Duration, Instant};

use cb3a_federates::models::{PlannerParams, RoutePlanner};
use nalgebra::{Point2, Point3};

const RUNS: u64 = 200;

fn planner_with_cluster(seed: u64) -> RoutePlanner {
    let mut p = RoutePlanner::new(PlannerParams::default(), seed).unwrap_or_else(|e| panic!("params: {e}"));
    // Two staggered rows of five masts straddling the track.
    for i in 0..10 {
        let (row, col) = ((i / 5) as f64, (i % 5) as f64);
        p.add_obstacle(Point2::new(-160.0 + col * 80.0 + row * 40.0, 900.0 + row * 120.0), 10.0, 200.0);
    }
    p
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v.get(v.len() / 2).copied().unwrap_or_default()
}

fn main() {
    let (start, goal) = (Point3::new(0.0, 0.0, 50.0), Point3::new(0.0, 2000.0, 50.0));

    let checker = planner_with_cluster(0);
    let batch = 1000;
    let mut check_times = Vec::new();
    for _ in 0..RUNS {
        let t = Instant::now();
        for _ in 0..batch {
            black_box(checker.blocking(black_box(&start), black_box(&goal)));
        }
        check_times.push(t.elapsed() / batch);
    }

    let mut plan_times = Vec::new();
    let mut waypoints = 0;
    let mut failures = 0;
    for seed in 0..RUNS {
        let mut p = planner_with_cluster(seed);
        let t = Instant::now();
        let r = p.plan_detour(black_box(&start), 0.0, black_box(&goal));
        plan_times.push(t.elapsed());
        match r {
            Ok(w) => waypoints += w.len(),
            Err(_) => failures += 1,
        }
    }

    let base = median(check_times);
    let plan = median(plan_times.clone());
    let worst = plan_times.iter().max().copied().unwrap_or_default();
    println!("planner bench ({RUNS} seeds, 10 obstacles, 2 km leg)");
    println!("  baseline: one segment check vs 10 obstacles  median {:>10.3} us", base.as_secs_f64() * 1e6);
    println!(
        "  RRT detour plan                               median {:>10.3} us  (max {:.3} us)",
        plan.as_secs_f64() * 1e6,
        worst.as_secs_f64() * 1e6
    );
    println!("  ratio plan / segment check: {:.0}x", plan.as_secs_f64() / base.as_secs_f64().max(1e-12));
    println!("  target median < 5 ms: {}", if plan < Duration::from_millis(5) { "met" } else { "NOT met" });
    println!(
        "  plans failed: {failures}/{RUNS}, mean waypoints {:.1}",
        waypoints as f64 / (RUNS - failures).max(1) as f64
    );
}
