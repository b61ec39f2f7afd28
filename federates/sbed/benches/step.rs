//! Event-processing cost of the interpreter, as ratios to a trivial chart measured in the same
//! run. Run: `cargo bench -p cb3a-sbed --bench step` (from the workspace root).
//!
//! The thesis puts the sequencer under a fixed response budget (< 1 s); this shows how far below
//! it one GeoSurv II event is, relative to the cheapest possible event.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

use cb3a_sbed::{Event, Interpreter, Time, Value, load_file, load_str};

const ROUNDS: usize = 20_000;

fn per_event(label: &str, sbed: &mut Interpreter, events: &[Event]) -> f64 {
    let mut now = sbed.now();
    let start = Instant::now();
    for i in 0..ROUNDS {
        now = now.saturating_add(Time::from_millis(100));
        let Some(e) = events.get(i % events.len()) else { break };
        black_box(sbed.send_external(e.clone(), now));
    }
    let ns = start.elapsed().as_nanos() as f64 / ROUNDS as f64;
    let _ = sbed.take_state_log();
    println!("{label:<48} {ns:>10.0} ns/event");
    ns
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
    println!("positionUpdate / baseline = {:.1}x", pos / baseline);
    println!("orbit cycle event / baseline = {:.1}x", orbit / baseline);
    println!("positionUpdate / 1 s budget = {:.2e}", pos / 1.0e9);
}
