//! Parachute recovery sequence driving the aircraft model.
#![allow(clippy::unwrap_used)]

use cb3a_federates::models::{
    Aircraft, AircraftParams, Phase, Recovery, RecoveryAction, RecoveryParams, RecoveryState, World,
    WorldConfig,
};
use nalgebra::Point3;

#[test]
fn normal_recovery_cuts_engine_then_deploys_then_lands() {
    let world = World::new(&WorldConfig::default(), 1).unwrap();
    let mut ac =
        Aircraft::new_flying(AircraftParams::default(), Point3::new(0.0, 0.0, 80.0), 0.0, 35.0).unwrap();
    let mut rec = Recovery::new(RecoveryParams { chute_delay_s: 1.0, inflation_s: 1.5 }).unwrap();
    let mut log: Vec<(f64, RecoveryAction)> = Vec::new();
    let t0 = 2.0;
    for _ in 0..(t0 / ac.dt()) as usize {
        ac.step(&world);
    }
    for a in rec.release(ac.time()) {
        log.push((ac.time(), a));
        a.apply(&mut ac);
    }
    assert!(!ac.state().engine_on);
    assert!(matches!(rec.state(), RecoveryState::EngineCut { .. }));
    assert_eq!(ac.state().phase, Phase::Flying, "gliding until the chute is out");
    let mut states = vec![rec.state()];
    for _ in 0..(60.0 / ac.dt()) as usize {
        ac.step(&world);
        for a in rec.update(ac.time(), &ac.state().phase) {
            log.push((ac.time(), a));
            a.apply(&mut ac);
        }
        if states.last() != Some(&rec.state()) {
            states.push(rec.state());
        }
    }
    assert_eq!(log.len(), 2);
    assert_eq!(log[0].1, RecoveryAction::CutEngine);
    assert_eq!(log[1].1, RecoveryAction::DeployParachute);
    assert!((log[1].0 - log[0].0 - 1.0).abs() < 0.03, "chute {} s after the cut", log[1].0 - log[0].0);
    let kinds: Vec<&str> = states
        .iter()
        .map(|s| match s {
            RecoveryState::Armed => "armed",
            RecoveryState::EngineCut { .. } => "cut",
            RecoveryState::ChuteDeployed { .. } => "deployed",
            RecoveryState::Descending => "descending",
            RecoveryState::Landed => "landed",
            RecoveryState::Crashed => "crashed",
        })
        .collect();
    assert_eq!(kinds, vec!["cut", "deployed", "descending", "landed"]);
    assert_eq!(ac.state().phase, Phase::Landed);
    // A second command does nothing once the sequence has run.
    assert!(rec.release(100.0).is_empty() && rec.emergency(100.0).is_empty());
}

#[test]
fn emergency_recovery_is_immediate() {
    let mut ac =
        Aircraft::new_flying(AircraftParams::default(), Point3::new(0.0, 0.0, 80.0), 0.0, 35.0).unwrap();
    let mut rec = Recovery::new(RecoveryParams::default()).unwrap();
    let actions = rec.emergency(5.0);
    assert_eq!(actions, vec![RecoveryAction::CutEngine, RecoveryAction::DeployParachute]);
    for a in actions {
        a.apply(&mut ac);
    }
    assert_eq!(ac.state().phase, Phase::UnderParachute);
    assert!(matches!(rec.state(), RecoveryState::ChuteDeployed { at } if at == 5.0));
}

#[test]
fn negative_delays_are_rejected() {
    let err = Recovery::new(RecoveryParams { chute_delay_s: -1.0, inflation_s: 0.0 }).unwrap_err();
    assert!(err.to_string().contains("chute_delay_s"));
}
