//! The thesis's scenarios (`federations/geosurv2/*.toml`) run end to end through the runner
//! and the in-process RTI (scenario 4 also over IPC). Each test states what the thesis shows
//! from the SBED state log and the flown trajectory: crash or not, the states in order, the
//! closest approach to every obstacle and the cross-track error once the track is resumed.
//!
//! A mission takes about a second in release builds; run with `--release`.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use cb3a_federates::component::{Outcome, SimTime};
use cb3a_federates::components::{self, AircraftComponent, SbedComponent, TrajectoryPoint};
use cb3a_federates::messages::types::FlightPhaseEnum;
use cb3a_federates::runner::{self, RunOptions, RunReport};
use cb3a_federates::scenario::{Middleware, Scenario};
use cb3a_sbed::TransitionRecord;

fn load(name: &str) -> Scenario {
    let path: PathBuf = [env!("CARGO_MANIFEST_DIR"), "federations", "geosurv2", name].iter().collect();
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn run(scenario: &Scenario, record_deliveries: bool) -> RunReport {
    let parts = components::build(scenario).unwrap_or_else(|e| panic!("{e}"));
    runner::run(scenario, parts, RunOptions { record_deliveries, ..Default::default() })
        .unwrap_or_else(|e| panic!("{}: {e}", scenario.name))
}

fn aircraft(report: &RunReport) -> &AircraftComponent {
    report.components.iter().find_map(|c| c.as_any().downcast_ref::<AircraftComponent>()).unwrap()
}

fn sbed(report: &RunReport) -> &SbedComponent {
    report.components.iter().find_map(|c| c.as_any().downcast_ref::<SbedComponent>()).unwrap()
}

fn secs(t: cb3a_sbed::Time) -> f64 {
    SimTime(t.as_micros()).as_secs_f64()
}

/// States entered, in order, consecutive repeats removed.
fn states_entered(report: &RunReport) -> Vec<String> {
    let mut v: Vec<String> = Vec::new();
    for r in sbed(report).state_log() {
        for s in &r.entered {
            if v.last() != Some(s) {
                v.push(s.clone());
            }
        }
    }
    v
}

/// Panics naming the first of `names` not entered, in order, after the ones before it.
fn assert_in_order(states: &[String], names: &[&str]) {
    let mut from = 0;
    for n in names {
        match states.get(from..).and_then(|rest| rest.iter().position(|s| s == n)) {
            Some(i) => from += i + 1,
            None => panic!("{n} not entered after position {from} in {states:?}"),
        }
    }
}

/// (entry, exit) times of every orbit, from the state log; exit is infinite if never left.
fn orbits(report: &RunReport) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    for r in sbed(report).state_log() {
        if r.entered.iter().any(|s| s == "Orbit") {
            out.push((secs(r.time), f64::INFINITY));
        } else if r.exited.iter().any(|s| s == "Orbit")
            && let Some(last) = out.last_mut()
        {
            last.1 = secs(r.time);
        }
    }
    out
}

/// Transitions of the state log taken on `event`.
fn on_event<'a>(report: &'a RunReport, event: &str) -> Vec<&'a TransitionRecord> {
    sbed(report).state_log().iter().filter(|r| r.event.as_deref() == Some(event)).collect()
}

fn point_at(trajectory: &[TrajectoryPoint], t: f64) -> &TrajectoryPoint {
    trajectory.iter().find(|p| p.time.as_secs_f64() >= t - 1e-9).unwrap_or_else(|| trajectory.last().unwrap())
}

/// Largest distance from the north-south track `east = track_east` over the points flown
/// between `from` and `to` seconds while north of `north_min` and south of `north_max`.
fn max_cross_track(
    trajectory: &[TrajectoryPoint],
    (from, to): (f64, f64),
    track_east: f64,
    (north_min, north_max): (f64, f64),
) -> f64 {
    let pts: Vec<_> = trajectory
        .iter()
        .filter(|p| (from..=to).contains(&p.time.as_secs_f64()))
        .filter(|p| p.north > north_min && p.north < north_max)
        .collect();
    assert!(!pts.is_empty(), "no trajectory point between {from} s and {to} s on the track");
    pts.iter().map(|p| (p.east - track_east).abs()).fold(0.0, f64::max)
}

/// Seconds after `after` from which the aircraft stays within `tol` metres of the track
/// `east = track_east` until `until`; `None` if it never settles.
fn settle_time(
    trajectory: &[TrajectoryPoint],
    after: f64,
    until: f64,
    track_east: f64,
    tol: f64,
) -> Option<f64> {
    let window: Vec<_> =
        trajectory.iter().filter(|p| (after..=until).contains(&p.time.as_secs_f64())).collect();
    let last_out = window.iter().rposition(|p| (p.east - track_east).abs() >= tol);
    match last_out {
        None => Some(0.0),
        Some(i) => window.get(i + 1).map(|p| p.time.as_secs_f64() - after),
    }
}

/// The time the aircraft first comes within `r` metres (horizontally) of (east, north).
fn first_near(trajectory: &[TrajectoryPoint], east: f64, north: f64, r: f64) -> Option<f64> {
    trajectory.iter().find(|p| (p.east - east).hypot(p.north - north) < r).map(|p| p.time.as_secs_f64())
}

fn completed(report: &RunReport) {
    match &report.outcome {
        Some(Outcome::Completed { .. }) => {}
        other => panic!("expected completion, got {other:?}; states {:?}", states_entered(report)),
    }
}

/// Every obstacle of the world was passed with at least `margin` metres to its surface.
fn clear_of_all(report: &RunReport, margin: f64) {
    let ac = aircraft(report);
    let ids: Vec<u32> = ac.world().obstacles().iter().map(|o| o.id()).collect();
    for id in ids {
        let d = ac.min_clearance().get(&id).copied().unwrap_or(f64::NAN);
        assert!(d > margin, "came within {d:.1} m of obstacle {id} (margin {margin} m)");
    }
}

/// At an orbit's entry, the obstacles that make SBED orbit: within `reach` of the aircraft,
/// in the forward half, and higher than `clearance` below its altitude.
fn orbit_triggers(report: &RunReport, at: f64, reach: f64, clearance: f64) -> Vec<u32> {
    let ac = aircraft(report);
    let p = point_at(ac.trajectory(), at);
    let position = nalgebra::Point3::new(p.east, p.north, p.up);
    let (s, c) = p.heading_deg.to_radians().sin_cos();
    ac.world()
        .obstacles()
        .iter()
        .zip(ac.world().clearances_from_point(&position))
        .filter(|(o, d)| {
            let ahead = match o.spec() {
                cb3a_federates::models::ObstacleShape::Cylinder { centre, .. }
                | cb3a_federates::models::ObstacleShape::Building { centre, .. } => {
                    (centre[0] - p.east) * s + (centre[1] - p.north) * c > 0.0
                }
                cb3a_federates::models::ObstacleShape::PowerLine { .. } => true,
            };
            ahead && d.distance <= reach && o.top() + clearance > p.up
        })
        .map(|(o, _)| o.id())
        .collect()
}

#[test]
fn scenario_1_the_prototypal_mission_flies_every_leg_and_recovers_without_operator_input() {
    let scenario = load("mission.toml");
    assert!(scenario.gcs.iter().all(|a| a.command == cb3a_federates::scenario::GcsCommand::Launch));
    let report = run(&scenario, false);
    completed(&report);
    let states = states_entered(&report);
    assert_in_order(
        &states,
        &[
            "SelfTest",
            "Ready",
            "Launch",
            "FlyRoute",
            "FlySurvey",
            "FlySurvey",
            "FlySurvey",
            "FlyRoute",
            "WindEstimationPass",
            "ReleasePass",
            "Release",
            "SystemShutdown",
        ],
    );
    assert!(!states.iter().any(|s| s == "Orbit" || s == "EmergencyRecovery"), "{states:?}");
    // The accepted waypointReached events, in order: route, the three legs, home, the landing
    // zone (wind pass), the release point.
    let reached: Vec<f64> = on_event(&report, "waypointReached")
        .into_iter()
        .filter(|r| !r.targets.is_empty())
        .map(|r| secs(r.time))
        .collect();
    assert_eq!(reached.len(), 7, "{reached:?}");
    // Each survey leg is flown on its track once the turn onto it is done: from 700 m into
    // the leg (legs 3 and 4 start with a 400 m wide U-turn) to 200 m before its end.
    let trajectory = aircraft(&report).trajectory();
    let mut worst = 0.0f64;
    let legs = [(0.0, (2300.0, 3800.0)), (400.0, (2200.0, 3300.0)), (800.0, (2700.0, 3800.0))];
    for (k, (east, norths)) in legs.into_iter().enumerate() {
        let xte = max_cross_track(trajectory, (reached[k], reached[k + 1]), east, norths);
        assert!(xte < 10.0, "survey leg {} (east {east}): cross-track error {xte:.1} m", k + 2);
        worst = worst.max(xte);
    }
    // Landed under the canopy near the landing zone (0, 0).
    let end = trajectory.last().unwrap();
    assert_eq!(end.phase, FlightPhaseEnum::Landed);
    let miss = end.east.hypot(end.north);
    assert!(miss < 100.0, "landed {miss:.0} m from the landing zone");
    eprintln!(
        "scenario 1: completed at {:?}; survey xte at most {worst:.1} m; landed {miss:.1} m from the zone",
        report.end_time
    );
}

#[test]
fn scenario_2_planner_climbs_over_groups_1_and_2_and_sbed_orbits_over_group_3() {
    let scenario = load("obstacles.toml");
    let report = run(&scenario, false);
    completed(&report);
    let states = states_entered(&report);
    assert_in_order(&states, &["Launch", "FlySurvey", "Orbit", "FlySurvey", "Recovery", "SystemShutdown"]);

    let orbits = orbits(&report);
    assert_eq!(orbits.len(), 1, "orbits {orbits:?}");
    let (orbit_in, orbit_out) = orbits[0];

    // The planner's routes were taken before the orbit: one per group, each inserting
    // temporary waypoints (ids from 10000 on) ahead of the survey waypoint.
    let accepted: Vec<f64> = on_event(&report, "updateRoute")
        .into_iter()
        .filter(|r| !r.targets.is_empty())
        .map(|r| secs(r.time))
        .collect();
    assert!(accepted.len() >= 2, "updateRoute accepted at {accepted:?}");
    assert!(accepted[0] < orbit_in && accepted[1] < orbit_in, "accepted {accepted:?}, orbit at {orbit_in}");
    let plan = sbed(&report).plan();
    assert!(plan.waypoints().iter().filter(|w| w.temporary).count() >= 4, "{plan:?}");

    // Groups 1 and 2 were flown over on the planner's waypoints, before any orbit.
    let ac = aircraft(&report);
    let trajectory = ac.trajectory();
    for (north, top, group) in [(2410.0, 90.0, 1), (4000.0, 90.0, 2)] {
        let over: Vec<_> =
            trajectory.iter().filter(|p| (p.north - north).abs() < 20.0 && p.east.abs() < 40.0).collect();
        assert!(!over.is_empty(), "never passed group {group}");
        assert!(over.iter().all(|p| p.up > top + 5.0), "passed group {group} below its top + 5 m");
    }
    let at_group_1 = first_near(trajectory, 0.0, 2410.0, 30.0).unwrap();
    assert!(at_group_1 < orbit_in);

    // The orbit was for group 3 only: at its entry no other obstacle was within the OAZ
    // (at most 2 R_min + V·t_resp ≈ 260 m here; 300 m is checked) and high enough to matter.
    let oaz_bound = 300.0;
    let triggers = orbit_triggers(&report, orbit_in, oaz_bound, scenario.sbed.obstacle_margin);
    assert!(!triggers.is_empty(), "nothing within {oaz_bound} m at the orbit entry");
    assert!(triggers.iter().all(|id| [31, 32].contains(id)), "orbit entered for {triggers:?}");

    // Over group 3 above its top, clear of everything, back on the track after the orbit.
    let over_3: Vec<_> =
        trajectory.iter().filter(|p| (p.north - 4160.0).abs() < 20.0 && p.east.abs() < 40.0).collect();
    assert!(!over_3.is_empty() && over_3.iter().all(|p| p.up > 140.0), "did not fly over group 3");
    clear_of_all(&report, 10.0);
    let leg_end = first_near(trajectory, 0.0, 5600.0, 35.0).unwrap();
    let settle = settle_time(trajectory, orbit_out, leg_end, 0.0, 15.0).unwrap();
    assert!(settle < 45.0, "back within 15 m of the track only {settle:.1} s after the orbit");
    let xte = max_cross_track(trajectory, (orbit_out + 45.0, leg_end), 0.0, (1250.0, 5560.0));
    assert!(xte < 5.0, "cross-track error {xte:.1} m from 45 s after the orbit to the leg end");
    let before = max_cross_track(trajectory, (0.0, orbit_in), 0.0, (1250.0, 5560.0));
    assert!(before < 15.0, "cross-track error {before:.1} m before the orbit (planner legs)");
    eprintln!(
        "scenario 2: updateRoute at {accepted:?}; orbit {orbit_in:.2}..{orbit_out:.2} s; clearance {:?}; \
         xte before orbit {before:.1} m; within 15 m {settle:.1} s after it, then at most {xte:.1} m",
        ac.min_clearance()
    );
}

#[test]
fn scenario_3_inverted_v_without_the_orbit_crashes_into_a_deeper_tower() {
    let report = run(&load("inverted-v-no-orbit.toml"), false);
    let detail = match &report.outcome {
        Some(Outcome::Crashed { detail, .. }) => detail.clone(),
        other => panic!("expected a crash, got {other:?}; states {:?}", states_entered(&report)),
    };
    let states = states_entered(&report);
    assert_in_order(&states, &["Launch", "FlyRoute", "FlySurvey"]);
    assert!(!states.iter().any(|s| s == "Orbit"), "{states:?}");
    assert!(orbits(&report).is_empty());
    // It went through the gap between the tips (ids 1, 2) and hit one of the deeper towers.
    assert!(detail.starts_with("hit ") && detail.contains("tower (id "), "{detail}");
    assert!(!detail.contains("(id 1)") && !detail.contains("(id 2)"), "hit a tip: {detail}");
    let ac = aircraft(&report);
    for tip in [1, 2] {
        assert!(ac.min_clearance()[&tip] > 20.0, "tip {tip}: {:?}", ac.min_clearance());
    }
    // Clearance is measured from the centre of the collision sphere: the tower hit is the
    // only one that came within its radius (plus one step of flight).
    let touch = ac.aircraft().params().collision_radius + 0.6;
    let hit: Vec<_> = ac.min_clearance().iter().filter(|(_, d)| **d <= touch).map(|(id, _)| *id).collect();
    assert_eq!(hit.len(), 1, "{:?}", ac.min_clearance());
    assert!(detail.contains(&format!("(id {})", hit[0])), "{detail} vs {hit:?}");
    assert_eq!(ac.trajectory().last().unwrap().phase, FlightPhaseEnum::Crashed);
    eprintln!("scenario 3: {detail}; clearance {:?}", ac.min_clearance());
}

/// Scenario 4's assertions, whichever middleware carried the run.
fn check_scenario_4(report: &RunReport) -> (f64, f64, f64) {
    completed(report);
    let states = states_entered(report);
    assert_in_order(
        &states,
        &["Launch", "FlyRoute", "FlySurvey", "Orbit", "FlySurvey", "FlyRoute", "Recovery", "SystemShutdown"],
    );
    let orbits = orbits(report);
    assert_eq!(orbits.len(), 1, "orbits {orbits:?}");
    let (orbit_in, orbit_out) = orbits[0];
    let ac = aircraft(report);
    let trajectory = ac.trajectory();
    // The orbit began before the tips: the OAZ was breached by the formation, not passed.
    let at_entry = point_at(trajectory, orbit_in);
    assert!(at_entry.north < 2000.0, "orbit entered at {:.0} m north", at_entry.north);
    // It crossed the formation above the towers' tops (90 m) ...
    let over: Vec<_> =
        trajectory.iter().filter(|p| (1990.0..=2310.0).contains(&p.north) && p.east.abs() < 70.0).collect();
    assert!(!over.is_empty(), "never crossed the formation");
    let lowest = over.iter().map(|p| p.up).fold(f64::INFINITY, f64::min);
    assert!(lowest > 95.0, "crossed the formation as low as {lowest:.1} m");
    // ... clear of every tower, and went on along the original track.
    clear_of_all(report, 10.0);
    let leg_end = first_near(trajectory, 0.0, 3400.0, 35.0).unwrap();
    let settle = settle_time(trajectory, orbit_out, leg_end, 0.0, 15.0).unwrap();
    assert!(settle < 40.0, "back within 15 m of the track only {settle:.1} s after the orbit");
    let xte = max_cross_track(trajectory, (orbit_out + 40.0, leg_end), 0.0, (1250.0, 3360.0));
    assert!(xte < 5.0, "cross-track error {xte:.1} m from 40 s after the orbit to the leg end");
    let min = ac.min_clearance().values().copied().fold(f64::INFINITY, f64::min);
    (orbit_out - orbit_in, settle, min)
}

/// The deliveries grouped by step and receiver, each receiver's messages in arrival order.
fn per_receiver(report: &RunReport) -> Vec<(SimTime, String, &'static str)> {
    let mut v = report.deliveries.clone();
    // A stable sort keeps the order in which each receiver got its messages.
    v.sort_by(|x, y| (x.0, &x.1).cmp(&(y.0, &y.1)));
    v
}

#[test]
fn scenario_4_inverted_v_with_the_orbit_climbs_over_and_completes_on_rti_and_ipc_alike() {
    let rti = load("inverted-v-orbit.toml");
    assert_eq!(rti.run.middleware, Middleware::Rti);
    let mut ipc = rti.clone();
    ipc.run.middleware = Middleware::Ipc;
    let a = run(&rti, true);
    let b = run(&ipc, true);
    let (orbit_s, settle, min) = check_scenario_4(&a);
    check_scenario_4(&b);
    assert_eq!(a.outcome, b.outcome);
    // Issue 4: the same inputs give the same message sequence on both middlewares. Each
    // component is handed its messages only once every wrapper has delivered the step, so
    // what must match is the sequence each receiver gets, step by step; the order in which
    // the runner polled the wrappers within a step (IPC messages travel through central's
    // thread) is not part of it.
    let (a_seq, b_seq) = (per_receiver(&a), per_receiver(&b));
    assert!(a_seq.len() > 10_000, "{} deliveries", a_seq.len());
    assert_eq!(a_seq.len(), b_seq.len());
    if let Some(i) = (0..a_seq.len()).find(|&i| a_seq[i] != b_seq[i]) {
        panic!("delivery {i} differs: RTI {:?}, IPC {:?}", a_seq[i], b_seq[i]);
    }
    assert_eq!(aircraft(&a).trajectory(), aircraft(&b).trajectory());
    eprintln!(
        "scenario 4: orbit {orbit_s:.1} s; min clearance {min:.1} m; within 15 m of the track {settle:.1} s \
         after the orbit; {} deliveries; \
         RTI {:?}, IPC {:?}",
        a_seq.len(),
        a.wall_time,
        b.wall_time
    );
}

#[test]
fn scenario_5_the_leg_end_waypoint_reached_during_the_orbit_does_not_break_it() {
    let report = run(&load("leg-end-obstacle.toml"), false);
    completed(&report);
    let orbits = orbits(&report);
    assert_eq!(orbits.len(), 1, "orbits {orbits:?}");
    let (orbit_in, orbit_out) = orbits[0];
    // waypointReached for the leg end arrived while orbiting and was taken by Orbit's own
    // targetless transition: the plan advanced, the orbit went on.
    let in_orbit: Vec<_> = on_event(&report, "waypointReached")
        .into_iter()
        .filter(|r| (orbit_in..orbit_out).contains(&secs(r.time)))
        .collect();
    assert_eq!(in_orbit.len(), 1, "{in_orbit:?}");
    let reached = in_orbit[0];
    assert_eq!(reached.source, "Orbit");
    assert!(reached.targets.is_empty() && reached.exited.is_empty(), "{reached:?}");
    let reached_at = secs(reached.time);
    assert!(orbit_out - reached_at > 10.0, "orbit left {:.1} s after the waypoint", orbit_out - reached_at);
    // The orbit ended on its own exit (above the mast, back on the heading) into the junction,
    // which then took up the next survey leg.
    let exit = sbed(&report).state_log().iter().find(|r| secs(r.time) == orbit_out && r.source == "Orbit");
    let exit = exit.unwrap();
    assert_eq!(exit.event, None);
    assert_eq!(exit.targets, vec!["Dispatch".to_string()]);
    assert_eq!(sbed(&report).plan().waypoints().iter().find(|w| w.id == 2).map(|w| w.id), Some(2));
    let states = states_entered(&report);
    assert_in_order(&states, &["FlySurvey", "Orbit", "Dispatch", "FlySurvey", "FlyRoute", "Recovery"]);
    clear_of_all(&report, 10.0);
    // The second leg (east 400, southward) is flown on its track.
    let trajectory = aircraft(&report).trajectory();
    let leg_3_end = first_near(trajectory, 400.0, 1200.0, 35.0).unwrap();
    let settle = settle_time(trajectory, orbit_out, leg_3_end, 400.0, 15.0).unwrap();
    assert!(settle < 60.0, "on the next leg's track only {settle:.1} s after the orbit");
    let xte = max_cross_track(trajectory, (orbit_out + 60.0, leg_3_end), 400.0, (1240.0, 2900.0));
    assert!(xte < 5.0, "cross-track error {xte:.1} m on the next leg");
    eprintln!(
        "scenario 5: orbit {orbit_in:.2}..{orbit_out:.2} s, leg end reached at {reached_at:.2} s; \
         clearance {:?}; on the next leg's track {settle:.1} s after the orbit, then at most {xte:.1} m",
        aircraft(&report).min_clearance()
    );
}

#[test]
fn the_same_scenario_and_seed_give_the_same_log_and_trajectory() {
    let scenario = load("obstacles.toml");
    let a = run(&scenario, false);
    let b = run(&scenario, false);
    assert!(a.log.len() > 100);
    assert_eq!(a.log, b.log);
    assert_eq!(a.end_time, b.end_time);
    assert!(aircraft(&a).trajectory() == aircraft(&b).trajectory(), "trajectories differ");
    assert_eq!(sbed(&a).state_log(), sbed(&b).state_log());
}

#[test]
fn every_scenario_file_in_federations_loads() {
    let dir: PathBuf = [env!("CARGO_MANIFEST_DIR"), "federations"].iter().collect();
    let mut files = vec![dir.join("reference.toml")];
    for entry in std::fs::read_dir(dir.join("geosurv2")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            files.push(path);
        }
    }
    assert!(files.len() >= 6, "{files:?}");
    for f in files {
        let s = Scenario::load(&f).unwrap_or_else(|e| panic!("{e}"));
        components::build(&s).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
    }
}
