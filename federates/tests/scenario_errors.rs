//! Scenario files are written by hand, so every mistake must come back as an error that
//! names the file and the field (and the line, where TOML knows it), never as a panic or a
//! silently used default.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};

use cb3a_federates::scenario::{Scenario, ScenarioError};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const FILE: &str = "federations/geosurv2/mission.toml";

fn mission_text() -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..").join(FILE);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn parse(text: &str) -> Result<Scenario, ScenarioError> {
    Scenario::parse(text, Path::new(FILE))
}

/// Replaces the first occurrence of `from` (which must exist) by `to`.
fn edit(from: &str, to: &str) -> String {
    let text = mission_text();
    assert!(text.contains(from), "mission.toml no longer contains {from:?}");
    text.replacen(from, to, 1)
}

/// The 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

fn syntax_message(result: Result<Scenario, ScenarioError>) -> String {
    match result {
        Err(e @ ScenarioError::Syntax { .. }) => {
            let shown = e.to_string();
            assert!(shown.starts_with(FILE), "error does not name the file: {shown}");
            shown
        }
        other => panic!("expected a syntax error, got {other:?}"),
    }
}

fn invalid_field(result: Result<Scenario, ScenarioError>) -> (String, String) {
    match result {
        Err(ScenarioError::Invalid { path, field, message }) => {
            assert_eq!(path, Path::new(FILE));
            (field, message)
        }
        other => panic!("expected an Invalid error, got {other:?}"),
    }
}

#[test]
fn the_unmodified_mission_loads() {
    let s = parse(&mission_text()).unwrap();
    assert_eq!(s.name, "geosurv2-mission");
    assert_eq!(s.plan.len(), 6);
}

#[test]
fn an_unknown_key_is_an_error_naming_the_key_and_its_line() {
    let text = edit("max_time = 1500.0", "max_time = 1500.0\nmax_tiem = 10.0");
    let message = syntax_message(parse(&text));
    assert!(message.contains("max_tiem"), "{message}");
    assert!(message.contains(&format!("line {}", line_of(&text, "max_tiem"))), "{message}");
}

#[test]
fn a_value_of_the_wrong_type_names_the_field_and_its_line() {
    let text = edit("speed = 30.0", "speed = \"fast\"");
    let message = syntax_message(parse(&text));
    assert!(message.contains("speed"), "{message}");
    assert!(message.contains(&format!("line {}", line_of(&text, "\"fast\""))), "{message}");
}

#[test]
fn a_survey_waypoint_without_start_names_that_waypoint() {
    let text = edit("start = [0.0, 2000.0]\n", "");
    let (field, message) = invalid_field(parse(&text));
    // The survey waypoint is the second entry of the plan.
    assert_eq!(field, "plan[1].start");
    assert!(message.contains("survey waypoint 2"), "{message}");
}

#[test]
fn a_duplicate_waypoint_id_names_the_plan_and_the_id() {
    let text = edit("id = 3", "id = 2");
    let (field, message) = invalid_field(parse(&text));
    // The third entry repeats the second's id.
    assert_eq!(field, "plan[2].id");
    assert!(message.contains("waypoint id 2") && message.contains("plan[1]"), "{message}");
}

#[test]
fn a_negative_or_zero_step_names_run_step() {
    for step in ["-0.02", "0.0", "nan", "2.0"] {
        let text = edit("step = 0.02", &format!("step = {step}"));
        let (field, message) = invalid_field(parse(&text));
        assert_eq!(field, "run.step", "step = {step}");
        assert!(message.contains("(0, 1]"), "{message}");
    }
}

#[test]
fn a_non_positive_waypoint_speed_names_the_waypoint() {
    let text = edit("speed = 28.0", "speed = -1.0");
    let (field, _) = invalid_field(parse(&text));
    assert_eq!(field, "plan[1].speed");
}

#[test]
fn a_missing_plan_is_an_error() {
    let text = mission_text();
    let cut = text.find("[[plan]]").unwrap();
    let message = syntax_message(parse(&text[..cut]));
    assert!(message.contains("plan"), "{message}");
}

/// ASCII fragments that, spliced in anywhere, make TOML or the schema unhappy.
const SPLICES: &[&str] = &[
    "=",
    "[",
    "]",
    "[[plan]]",
    "\"",
    "'",
    "\n",
    "-",
    "nan",
    "inf",
    "1e999",
    "{",
    "}",
    ",",
    "#",
    "\\u",
    "id = 1",
    "leg = \"orbit\"",
    "[run]",
    "step = -1",
    "0x",
    "true",
];

fn mutate(rng: &mut ChaCha8Rng, original: &[u8]) -> String {
    let mut bytes = original.to_vec();
    for _ in 0..rng.random_range(1..4) {
        let at = rng.random_range(0..=bytes.len());
        match rng.random_range(0..4) {
            0 => bytes.truncate(at),
            1 => {
                let end = (at + rng.random_range(1..40)).min(bytes.len());
                bytes.drain(at..end);
            }
            2 => {
                let s = SPLICES[rng.random_range(0..SPLICES.len())];
                bytes.splice(at..at, s.bytes());
            }
            _ => {
                if at < bytes.len() {
                    bytes[at] = rng.random_range(0x20..0x7f);
                }
            }
        }
    }
    // Byte surgery can split a multi-byte character; what a user can save is text.
    String::from_utf8_lossy(&bytes).into_owned()
}

#[test]
fn mutated_missions_give_errors_naming_where_never_panics() {
    let original = mission_text();
    let mut rng = ChaCha8Rng::seed_from_u64(2008);
    let (mut syntax, mut invalid, mut accepted) = (0, 0, 0);
    for round in 0..1500 {
        let text = mutate(&mut rng, original.as_bytes());
        match parse(&text) {
            Ok(_) => accepted += 1,
            Err(ScenarioError::Syntax { path, message }) => {
                assert_eq!(path, Path::new(FILE));
                assert!(message.contains("line"), "round {round}: no line in {message}\n{text}");
                syntax += 1;
            }
            Err(ScenarioError::Invalid { field, message, .. }) => {
                assert!(!field.is_empty(), "round {round}: no field for {message}");
                invalid += 1;
            }
            Err(e @ ScenarioError::Io { .. }) => panic!("parse does no I/O, got {e}"),
        }
    }
    // The mutations must actually exercise both error kinds, or the test proves nothing.
    assert!(syntax > 100 && invalid > 0, "syntax {syntax}, invalid {invalid}, accepted {accepted}");
}

#[test]
fn a_non_finite_waypoint_position_names_the_field() {
    // TOML spells NaN and infinity; a waypoint there would fly the aircraft to NaN silently.
    for (from, to, field) in [
        ("east = 0.0\nnorth = 1500.0", "east = nan\nnorth = 1500.0", "plan[0].east"),
        ("north = 4000.0\naltitude = 70.0", "north = inf\naltitude = 70.0", "plan[1].north"),
        ("altitude = 100.0", "altitude = -inf", "plan[0].altitude"),
        ("start = [400.0, 4000.0]", "start = [nan, 4000.0]", "plan[2].start"),
    ] {
        let (got, message) = invalid_field(parse(&edit(from, to)));
        assert_eq!(got, field, "{to}: {message}");
        assert!(message.contains("finite"), "{message}");
    }
}

#[test]
fn a_non_finite_launch_site_or_home_altitude_names_the_field() {
    let (field, _) = invalid_field(parse(&edit("heading = 0.0", "heading = nan")));
    assert_eq!(field, "launch.heading");
    let (field, _) = invalid_field(parse(&edit(
        "[launch]",
        "[home]\nlatitude = 45.0\nlongitude = -75.0\naltitude = inf\n\n[launch]",
    )));
    assert_eq!(field, "home.altitude");
}
