//! Event-processing cost of the interpreter, as ratios to a trivial chart measured in the same
//! run. Run: `cargo bench -p cb3a-sbed --bench step` (from the workspace root).
//!
//! Every event is timed on its own, so the tail shows: the target (issue 11) is a GeoSurv II
//! `positionUpdate` at or under 10 µs at the 99th percentile. The thesis puts the sequencer under
//! a fixed response budget (< 1 s); this also shows how far below it one event is.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

use cb3a_sbed::{Event, Interpreter, Time, Value, load_file, load_str};

const ROUNDS: usize = 20_000;
/// Events run before timing starts, so caches and the allocator's free lists are warm.
const WARM_UP: usize = 2_000;
/// The issue-11 target for one GeoSurv II positionUpdate, p99.
const TARGET_P99_NS: f64 = 10_000.0;

struct Stats {
    mean: f64,
    p50: f64,
    p99: f64,
    max: f64,
}

fn per_event(label: &str, sbed: &mut Interpreter, events: &[Event]) -> Stats {
    let mut now = sbed.now();
    let mut samples = Vec::with_capacity(ROUNDS);
    for i in 0..WARM_UP + ROUNDS {
        now = now.saturating_add(Time::from_millis(100));
        let Some(e) = events.get(i % events.len()) else { break };
        let e = e.clone();
        let start = Instant::now();
        black_box(sbed.send_external(e, now));
        let ns = start.elapsed().as_nanos() as f64;
        if i >= WARM_UP {
            samples.push(ns);
        }
        // The host drains the state log as it goes (as the SBED component does).
        if i % 64 == 0 {
            black_box(sbed.take_state_log());
        }
    }
    samples.sort_by(f64::total_cmp);
    let at = |q: f64| samples.get(((samples.len() as f64 - 1.0) * q) as usize).copied().unwrap_or(0.0);
    let stats = Stats {
        mean: samples.iter().sum::<f64>() / samples.len().max(1) as f64,
        p50: at(0.5),
        p99: at(0.99),
        max: at(1.0),
    };
    println!(
        "{label:<48} mean {:>8.0} ns  p50 {:>8.0} ns  p99 {:>8.0} ns  max {:>9.0} ns",
        stats.mean, stats.p50, stats.p99, stats.max
    );
    stats
}

fn geosurv() -> Interpreter {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../federations/uavsim/geosurv2.scxml");
    let chart = match load_file(&path) {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    };
    let mut sbed = Interpreter::new(chart);
    for target in ["#autopilot", "#parachute", "#surveySensors", "#obstacleDetector"] {
        sbed.declare_target(target);
    }
    sbed.register_function("plan.currentId", Box::new(|_| Ok(Value::from(2.0))));
    sbed.register_function("plan.kindOf", Box::new(|_| Ok(Value::from("survey"))));
    sbed.register_function("plan.isTemporary", Box::new(|_| Ok(Value::Bool(false))));
    sbed.start(Time::ZERO);
    sbed.send_external(Event::named("systemReady"), Time::ZERO);
    sbed.send_external(Event::named("launch"), Time::ZERO);
    sbed
}

fn position(altitude: f64, heading: f64) -> Event {
    Event::new(
        "positionUpdate",
        Value::object([
            ("latitude", Value::from(45.0)),
            ("longitude", Value::from(-75.0)),
            ("altitude", Value::from(altitude)),
            ("heading", Value::from(heading)),
            ("groundSpeed", Value::from(30.0)),
            ("track", Value::from(heading)),
            ("east", Value::from(0.0)),
            ("north", Value::from(0.0)),
        ]),
    )
}

fn main() {
    let trivial = load_str(
        r#"<scxml xmlns="http://www.w3.org/2005/07/scxml"><state id="A"><transition event="e"/></state></scxml>"#,
        "trivial.scxml",
    );
    let mut base = Interpreter::new(match trivial {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    });
    base.start(Time::ZERO);
    let baseline = per_event("baseline: targetless transition, 1 state", &mut base, &[Event::named("e")]);

    let mut sbed = geosurv();
    let pos = per_event("GeoSurv II positionUpdate in FlySurvey", &mut sbed, &[position(120.0, 0.0)]);

    let mut sbed = geosurv();
    let obstacle = Event::new(
        "obstacleDetected",
        Value::object([
            ("distance", Value::from(100.0)),
            ("direction", Value::from(0.0)),
            ("height", Value::from(130.0)),
        ]),
    );
    // Enter Orbit, climb over, come back through history: three events per cycle.
    let cycle = [position(120.0, 0.0), obstacle, position(150.0, 0.0)];
    let orbit = per_event("GeoSurv II orbit-and-resume cycle (per event)", &mut sbed, &cycle);

    println!();
    println!(
        "positionUpdate / baseline: mean {:.1}x, p99 {:.1}x",
        pos.mean / baseline.mean,
        pos.p99 / baseline.p99
    );
    println!(
        "orbit cycle event / baseline: mean {:.1}x, p99 {:.1}x",
        orbit.mean / baseline.mean,
        orbit.p99 / baseline.p99
    );
    println!(
        "positionUpdate p99 {:.2} us against the 10 us target: {}",
        pos.p99 / 1000.0,
        if pos.p99 <= TARGET_P99_NS { "met" } else { "MISSED" }
    );
    println!("positionUpdate p99 / 1 s budget = {:.2e}", pos.p99 / 1.0e9);
}
