//! The OFZ guarantee (thesis ch. 7) as a property: with a 180° forward detector reaching at
//! least the OAZ radius and the orbit manoeuvre enabled, no field of static obstacles makes
//! the UAV collide. SBED orbits inside the OFZ (diameter 2 R_min, inside the 2 R_min OFZ
//! radius) as soon as anything high enough enters the OAZ, climbs above it and goes on.
//!
//! 200 seeded random fields of towers and buildings around a straight survey leg, split in
//! four tests so the cores share them; every field is a pure function of its seed (ChaCha8),
//! so a failure names the seed that reproduces it. The route planner is kept out (its answer
//! never comes): the property is the sequencer's alone. Run with `--release`.
#![allow(clippy::unwrap_used)]

use std::fmt::Write as _;
use std::path::Path;

use cb3a_federates::component::Outcome;
use cb3a_federates::components::{self, AircraftComponent, SbedComponent};
use cb3a_federates::runner::{self, RunOptions};
use cb3a_federates::scenario::Scenario;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Survey track: from (0, LEG_START) to (0, LEG_END), north-bound, at LEG_ALTITUDE.
const LEG_START: f64 = 300.0;
const LEG_END: f64 = 2500.0;
const LEG_ALTITUDE: f64 = 60.0;
/// Obstacles stand between these norths, within FIELD_HALF_WIDTH of the track.
const FIELD_NORTH: (f64, f64) = (800.0, 2200.0);
const FIELD_HALF_WIDTH: f64 = 250.0;
/// Bounded run: launch, climb and the leg take about 100 s; orbits add about 30 s each, the
/// recovery just past the leg end about 30 s.
const MAX_TIME_S: f64 = 240.0;

/// The largest OAZ radius the field can produce: R_min = V²/(g tan 35°) at the highest
/// ground speed (leg speed + the strongest wind), OAZ = 2 R_min + V × response time (1 s).
fn oaz_bound() -> f64 {
    let v: f64 = 28.0 + 5.0 + 2.0;
    let r_min = v * v / (9.81 * 35f64.to_radians().tan());
    2.0 * r_min + v
}

/// One field's scenario text. Components exchange messages at 25 Hz (`run.step` 0.04; the
/// airframe still integrates at 50 Hz) to halve the cost of a run; the OAZ's one-second
/// response time covers the few steps a detection takes to reach the autopilot.
fn field(seed: u64) -> String {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let chart = Path::new(env!("CARGO_MANIFEST_DIR")).join("federations/uavsim/geosurv2.scxml");
    let range = oaz_bound() + rng.random_range(0.0..150.0);
    let mut s = String::new();
    writeln!(
        s,
        "name = \"ofz-{seed}\"\nseed = {seed}\n[run]\nstep = 0.04\nmax_time = {MAX_TIME_S}\n\
         [sbed]\nchart = {chart:?}\noperational_altitude = 40.0\norbit_enabled = true\n\
         [detector]\nrange_m = {range}\n[planner]\nplanning_delay_s = 1.0e9\n\
         [world.wind]\nspeed = {}\nfrom_deg = {}",
        rng.random_range(0.0..5.0),
        rng.random_range(0.0..360.0)
    )
    .unwrap();
    let count = rng.random_range(3..=12);
    for id in 1..=count {
        let centre = [
            rng.random_range(-FIELD_HALF_WIDTH..FIELD_HALF_WIDTH),
            rng.random_range(FIELD_NORTH.0..FIELD_NORTH.1),
        ];
        // Tops from well below the leg (not a threat, never seen) to far above it.
        let height = rng.random_range(30.0..150.0);
        writeln!(s, "[[world.obstacles]]\nid = {id}\nname = \"obstacle {id}\"").unwrap();
        if rng.random_bool(0.6) {
            let radius = rng.random_range(3.0..20.0);
            writeln!(s, "kind = \"cylinder\"\ncentre = {centre:?}\nradius = {radius}\nheight = {height}")
                .unwrap();
        } else {
            let half = [rng.random_range(5.0..40.0), rng.random_range(5.0..40.0)];
            let yaw = rng.random_range(0.0..180.0);
            writeln!(
                s,
                "kind = \"building\"\ncentre = {centre:?}\nhalf_extents = {half:?}\nyaw_deg = {yaw}\nheight = {height}"
            )
            .unwrap();
        }
    }
    writeln!(
        s,
        "[[plan]]\nid = 1\nleg = \"survey\"\nstart = [0.0, {LEG_START}]\neast = 0.0\nnorth = {LEG_END}\n\
         altitude = {LEG_ALTITUDE}\nspeed = 28.0\n\
         [[plan]]\nid = 2\nleg = \"recovery\"\neast = 0.0\nnorth = 2700.0\naltitude = 60.0\nspeed = 28.0\n\
         [[gcs]]\nat = 1.0\ncommand = \"launch\""
    )
    .unwrap();
    s
}

#[derive(Debug, Default)]
struct Tally {
    runs: u32,
    with_orbit: u32,
    orbits: u32,
    leg_done: u32,
    min_clearance: f64,
    /// Seed and obstacle id of the closest approach.
    closest: (u64, u32),
}

/// Flies the fields of `seeds`; panics with the seed and the scenario on any collision.
fn fly(seeds: std::ops::Range<u64>) -> Tally {
    let mut t = Tally { min_clearance: f64::INFINITY, ..Default::default() };
    for seed in seeds {
        let text = field(seed);
        let scenario =
            Scenario::parse(&text, Path::new("ofz.toml")).unwrap_or_else(|e| panic!("{e}\n{text}"));
        let parts = components::build(&scenario).unwrap();
        let report = runner::run(&scenario, parts, RunOptions::default()).unwrap();
        let find = |name: &str| report.components.iter().find(|c| c.name() == name).unwrap().as_any();
        let ac = find("aircraft").downcast_ref::<AircraftComponent>().unwrap();
        let sbed = find("sbed").downcast_ref::<SbedComponent>().unwrap();
        if let Some(Outcome::Crashed { detail, .. } | Outcome::Aborted { detail, .. }) = &report.outcome {
            panic!("seed {seed}: {detail}\nclearance {:?}\n{text}", ac.min_clearance());
        }
        // Clearance is to the centre of the collision sphere: touching is within its radius.
        let radius = ac.aircraft().params().collision_radius;
        for (id, d) in ac.min_clearance() {
            assert!(*d > radius, "seed {seed}: obstacle {id} at {d:.2} m\n{text}");
            if *d < t.min_clearance {
                t.min_clearance = *d;
                t.closest = (seed, *id);
            }
        }
        let orbits =
            sbed.state_log().iter().filter(|r| r.entered.iter().any(|s| s == "Orbit")).count() as u32;
        t.runs += 1;
        t.orbits += orbits;
        t.with_orbit += u32::from(orbits > 0);
        t.leg_done += u32::from(sbed.plan().current_id() != Some(1));
    }
    eprintln!("{t:?}");
    t
}

/// Each quarter of the 200 fields must exercise the orbit and mostly finish the leg, or the
/// absence of collisions would say little.
fn check(t: &Tally) {
    assert_eq!(t.runs, 50);
    assert!(t.with_orbit >= 20, "only {} of {} fields made SBED orbit", t.with_orbit, t.runs);
    assert!(t.leg_done >= 40, "only {} of {} runs finished the leg in {MAX_TIME_S} s", t.leg_done, t.runs);
}

#[test]
fn ofz_no_collision_fields_0_to_49() {
    check(&fly(0..50));
}

#[test]
fn ofz_no_collision_fields_50_to_99() {
    check(&fly(50..100));
}

#[test]
fn ofz_no_collision_fields_100_to_149() {
    check(&fly(100..150));
}

#[test]
fn ofz_no_collision_fields_150_to_199() {
    check(&fly(150..200));
}

#[test]
fn the_detector_reaches_past_the_largest_oaz() {
    // The premise of the property, checked on the fields themselves.
    for seed in 0..200 {
        let s = Scenario::parse(&field(seed), Path::new("ofz.toml")).unwrap();
        assert!(s.detector.range_m >= oaz_bound() && s.detector.fov_deg >= 180.0, "seed {seed}");
        assert!(s.sbed.orbit_enabled);
    }
}
