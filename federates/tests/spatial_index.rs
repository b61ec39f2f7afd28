//! The world's spatial index answers exactly what a scan of every obstacle answers: the same
//! ray hits, the same first contact of a swept sphere, and closest approaches within the
//! documented tolerance, on seeded random fields of every obstacle kind.
#![allow(clippy::unwrap_used)]

use cb3a_federates::models::{
    CLEARANCE_TOLERANCE, ClearanceTracker, HitTarget, ObstacleConfig, ObstacleShape, World, WorldConfig,
};
use nalgebra::{Point3, Vector3};
use parry3d_f64::query::Ray;
use proptest::prelude::*;

fn obstacle(id: u32, kind: u8, e: f64, n: f64, size: f64, height: f64) -> ObstacleConfig {
    let shape = match kind % 3 {
        0 => ObstacleShape::Cylinder { centre: [e, n], radius: size, height },
        1 => ObstacleShape::Building { centre: [e, n], half_extents: [size * 2.0, size], yaw_deg: e, height },
        _ => ObstacleShape::PowerLine { a: [e, n], b: [e + 10.0 * size, n + 5.0], height, clearance: 1.0 },
    };
    ObstacleConfig { id, name: format!("o{id}"), shape }
}

fn field() -> impl Strategy<Value = World> {
    prop::collection::vec((0u8..3, -800.0..800.0f64, -800.0..800.0f64, 1.0..12.0f64, 5.0..80.0f64), 1..120)
        .prop_map(|obs| {
            let obstacles = obs
                .into_iter()
                .enumerate()
                .map(|(i, (k, e, n, s, h))| obstacle(i as u32 + 1, k, e, n, s, h))
                .collect();
            World::new(&WorldConfig { obstacles, ..Default::default() }, 1).unwrap()
        })
}

/// The nearest hit over every obstacle, first configured on a tie.
fn brute_ray(world: &World, origin: &Point3<f64>, dir: &Vector3<f64>, max: f64) -> Option<(usize, f64)> {
    let ray = Ray::new(*origin, dir.normalize());
    let mut best: Option<(usize, f64)> = None;
    for (i, ob) in world.obstacles().iter().enumerate() {
        if let Some(d) = ob.shape().cast_ray(ob.pose(), &ray, max, true)
            && best.is_none_or(|(_, b)| d < b)
        {
            best = Some((i, d));
        }
    }
    best
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn ray_casts_match_a_scan_of_every_obstacle(
        world in field(),
        origin in (-900.0..900.0f64, -900.0..900.0f64, 1.0..100.0f64),
        azimuths in prop::collection::vec((0.0..std::f64::consts::TAU, -0.3..0.3f64), 40),
    ) {
        let o = Point3::new(origin.0, origin.1, origin.2);
        for (az, el) in azimuths {
            let dir = Vector3::new(az.sin() * el.cos(), az.cos() * el.cos(), el.sin());
            let got = world.cast_ray(&o, &dir, 600.0).map(|h| (h.index, h.distance));
            prop_assert_eq!(got, brute_ray(&world, &o, &dir, 600.0));
        }
    }

    /// The detector casts no ray when nothing is near: every obstacle a ray within `reach`
    /// hits must count as near, even in a world holding it alone.
    #[test]
    fn an_obstacle_a_ray_hits_is_near(
        world in field(),
        origin in (-900.0..900.0f64, -900.0..900.0f64, 1.0..100.0f64),
        reach in 50.0..600.0f64,
        azimuths in prop::collection::vec((0.0..std::f64::consts::TAU, -0.3..0.3f64), 40),
    ) {
        let o = Point3::new(origin.0, origin.1, origin.2);
        for (az, el) in azimuths {
            let dir = Vector3::new(az.sin() * el.cos(), az.cos() * el.cos(), el.sin());
            let Some((index, d)) = brute_ray(&world, &o, &dir, reach) else { continue };
            let ob = &world.obstacles()[index];
            let only = ObstacleConfig { id: ob.id(), name: ob.name().into(), shape: ob.spec().clone() };
            let alone = World::new(&WorldConfig { obstacles: vec![only], ..Default::default() }, 1).unwrap();
            prop_assert!(alone.any_obstacle_near(&o, reach), "obstacle {} is hit at {} m within {} m, yet not near", index, d, reach);
        }
    }

    #[test]
    fn sweeps_find_the_first_contact_a_scan_finds(
        world in field(),
        path in prop::collection::vec((-900.0..900.0f64, -900.0..900.0f64, 1.0..100.0f64), 2..30),
    ) {
        let bare = World::new(&WorldConfig::default(), 1).unwrap();
        // The reference: the same sweep in worlds holding each obstacle alone, first one wins.
        let alone: Vec<World> = world
            .obstacles()
            .iter()
            .map(|ob| {
                let only = ObstacleConfig { id: ob.id(), name: ob.name().into(), shape: ob.spec().clone() };
                World::new(&WorldConfig { obstacles: vec![only], ..Default::default() }, 1).unwrap()
            })
            .collect();
        let id_of = |t: &HitTarget| match t {
            HitTarget::Obstacle { id, .. } => *id,
            HitTarget::Ground => 0,
        };
        for w in path.windows(2) {
            let (a, b) = (Point3::new(w[0].0, w[0].1, w[0].2), Point3::new(w[1].0, w[1].1, w[1].2));
            let mut best = bare.sweep(&a, &b, 1.0).map(|h| (h.fraction, 0));
            for single in &alone {
                if let Some(h) = single.sweep(&a, &b, 1.0)
                    && id_of(&h.target) != 0
                    && best.is_none_or(|(t, _)| h.fraction < t)
                {
                    best = Some((h.fraction, id_of(&h.target)));
                }
            }
            let got = world.sweep(&a, &b, 1.0).map(|h| (h.fraction, id_of(&h.target)));
            prop_assert_eq!(got, best);
        }
    }

    #[test]
    fn tracked_closest_approaches_are_within_the_tolerance_of_measuring_every_step(
        world in field(),
        start in (-900.0..900.0f64, -900.0..900.0f64),
        heading in 0.0..std::f64::consts::TAU,
        turn in -0.02..0.02f64,
    ) {
        let mut tracker = ClearanceTracker::new(&world);
        let mut exact = vec![f64::INFINITY; world.obstacles().len()];
        let (mut e, mut n, mut h) = (start.0, start.1, heading);
        for _ in 0..600 {
            let p = Point3::new(e, n, 40.0);
            tracker.observe(&world, &p);
            for (x, c) in exact.iter_mut().zip(world.clearances_from_point(&p)) {
                *x = x.min(c.distance);
            }
            e += 1.2 * h.sin();
            n += 1.2 * h.cos();
            h += turn;
        }
        for (ob, want) in world.obstacles().iter().zip(&exact) {
            let got = tracker.by_id()[&ob.id()];
            prop_assert!(
                got >= *want && got * (1.0 - CLEARANCE_TOLERANCE) <= *want + 1e-9,
                "obstacle {}: tracked {got}, every step {want}", ob.id()
            );
        }
    }
}
