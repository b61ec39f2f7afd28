//! `batch`: a study over seeds and a grid gives the same table every time, whatever the
//! number of threads, one row per (cell, seed) in that order; a bad grid is refused before
//! anything flies.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};

use cb3a_federates::batch::{self, BatchError, RunVerdict, Study};

/// A short study: 30 s of flight into a random field, two detector ranges, two seeds.
fn scenario(dir: &Path) -> PathBuf {
    let chart = Path::new(env!("CARGO_MANIFEST_DIR")).join("../federations/uavsim/geosurv2.scxml");
    let text = format!(
        r#"
name = "batch-test"
seed = 1
[batch]
seeds = [1, 2]
[batch.grid]
"detector.range_m" = [250.0, 320.0]
[run]
step = 0.04
max_time = 30.0
[sbed]
chart = {chart:?}
operational_altitude = 30.0
[[obstacle_field]]
count = 30
placement = "area"
area = [[-300.0, 300.0], [300.0, 1200.0]]
keep_clear = 200.0
[[plan]]
id = 1
leg = "survey"
start = [0.0, 200.0]
east = 0.0
north = 2000.0
altitude = 50.0
speed = 28.0
[[gcs]]
at = 1.0
command = "launch"
"#
    );
    let path = dir.join("study.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_study_gives_the_same_table_on_one_thread_and_on_two() {
    let dir = tempfile::tempdir().unwrap();
    let study = Study::load(&scenario(dir.path()), None, Vec::new()).unwrap();
    assert_eq!((study.cells.len(), study.seeds.len()), (2, 2));
    let one = study.run(1, &|_| {}).unwrap();
    let two = study.run(2, &|_| {}).unwrap();
    let order: Vec<(usize, u64)> = one.iter().map(|r| (r.cell, r.seed)).collect();
    assert_eq!(order, [(0, 1), (0, 2), (1, 1), (1, 2)]);
    assert_eq!(batch::write_csv(&study, &one), batch::write_csv(&study, &two));
    let cells = batch::summarize(&one, 2);
    assert_eq!(
        batch::write_cells_csv(&study, &cells),
        batch::write_cells_csv(&study, &batch::summarize(&two, 2))
    );
    assert_eq!(batch::write_markdown(&study, &one, &cells), batch::write_markdown(&study, &two, &cells));
    // Different seeds draw different fields, so the runs differ.
    assert!(one.iter().all(|r| r.verdict == RunVerdict::NoOutcome || r.verdict == RunVerdict::Crashed));
    assert!(one[0].min_clearance != one[1].min_clearance, "{:?}", &one[..2]);
    assert!(one.iter().all(|r| r.flight_time > 15.0 && r.distance > 400.0), "{one:?}");
    let csv = batch::write_csv(&study, &one);
    assert!(csv.starts_with("cell,detector.range_m,seed,outcome,"), "{csv}");
    assert_eq!(csv.lines().count(), 5);
    let svg = batch::write_chart(&cells, &study.cells).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("detector.range_m=250.0"), "{svg}");
}

#[test]
fn the_command_line_grid_and_seeds_replace_the_files() {
    let dir = tempfile::tempdir().unwrap();
    let grid = vec![("sbed.orbit_enabled".to_string(), vec![toml::Value::Boolean(false)])];
    let study = Study::load(&scenario(dir.path()), Some([7, 8]), grid).unwrap();
    assert_eq!(study.seeds, [7, 8]);
    let labels: Vec<String> = study.cells.iter().map(|c| c.label()).collect();
    assert_eq!(
        labels,
        [
            "detector.range_m=250.0 sbed.orbit_enabled=false",
            "detector.range_m=320.0 sbed.orbit_enabled=false"
        ]
    );
    let s = study.scenario(&study.cells[1], 8).unwrap();
    assert!(!s.sbed.orbit_enabled && s.detector.range_m == 320.0 && s.seed == 8);
}

#[test]
fn a_grid_key_the_scenario_does_not_have_is_refused_before_anything_flies() {
    let dir = tempfile::tempdir().unwrap();
    let grid = vec![("detector.rnage_m".to_string(), vec![toml::Value::Float(1.0)])];
    match Study::load(&scenario(dir.path()), None, grid) {
        Err(e @ BatchError::Grid { .. }) => assert!(e.to_string().contains("rnage_m"), "{e}"),
        other => panic!("expected a grid error, got {other:?}"),
    }
    let grid = vec![("detector.range_m".to_string(), vec![toml::Value::Float(-5.0)])];
    let e = Study::load(&scenario(dir.path()), None, grid).unwrap_err().to_string();
    assert!(e.contains("range_m"), "{e}");
    let e = Study::load(&scenario(dir.path()), Some([9, 3]), Vec::new()).unwrap_err().to_string();
    assert!(e.contains("seeds"), "{e}");
}
