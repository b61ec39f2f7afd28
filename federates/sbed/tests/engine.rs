//! Behaviour of the interpreter that charts rely on, one rule per test.
#![allow(clippy::unwrap_used)]

use cb3a_sbed::{Event, Interpreter, Output, Problem, Time, Value, load_str};

fn chart(body: &str) -> Interpreter {
    let text = format!(
        r#"<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" datamodel="ecmascript">{body}</scxml>"#
    );
    Interpreter::new(load_str(&text, "test.scxml").unwrap())
}

fn ev(name: &str) -> Event {
    Event::named(name)
}

#[test]
fn shallow_history_restores_the_child_deep_history_the_leaf() {
    let body = r#"
      <state id="P" initial="A">
        <history id="Hs" type="shallow"><transition target="A"/></history>
        <history id="Hd" type="deep"><transition target="A"/></history>
        <state id="A" initial="A1">
          <state id="A1"><transition event="next" target="A2"/></state>
          <state id="A2"/>
        </state>
        <state id="B"/>
        <transition event="leave" target="Out"/>
      </state>
      <state id="Out">
        <transition event="shallow" target="Hs"/>
        <transition event="deep" target="Hd"/>
      </state>"#;
    let mut sbed = chart(body);
    sbed.start(Time::ZERO);
    sbed.send_external(ev("next"), Time::ZERO);
    assert_eq!(sbed.configuration(), ["P", "A", "A2"]);
    sbed.send_external(ev("leave"), Time::ZERO);
    sbed.send_external(ev("shallow"), Time::ZERO);
    // Shallow history remembers A, and A is entered by its own default: A1.
    assert_eq!(sbed.configuration(), ["P", "A", "A1"]);
    sbed.send_external(ev("next"), Time::ZERO);
    sbed.send_external(ev("leave"), Time::ZERO);
    sbed.send_external(ev("deep"), Time::ZERO);
    // Deep history remembers the leaf A2 itself.
    assert_eq!(sbed.configuration(), ["P", "A", "A2"]);
}

#[test]
fn history_default_is_used_before_the_parent_was_ever_visited() {
    let body = r#"
      <state id="Start"><transition event="go" target="H"/></state>
      <state id="P">
        <history id="H"><transition target="Q2"/></history>
        <state id="Q1"/><state id="Q2"/>
      </state>"#;
    let mut sbed = chart(body);
    sbed.start(Time::ZERO);
    sbed.send_external(ev("go"), Time::ZERO);
    assert_eq!(sbed.configuration(), ["P", "Q2"]);
}

#[test]
fn eventless_junction_chain_settles_in_one_macrostep() {
    let body = r#"
      <datamodel><data id="kind" expr="'survey'"/></datamodel>
      <state id="Idle"><transition event="decide" target="J1"/></state>
      <state id="J1">
        <transition cond="kind == 'route'" target="Route"/>
        <transition target="J2"/>
      </state>
      <state id="J2">
        <transition cond="kind == 'survey'" target="Survey"/>
        <transition target="Route"/>
      </state>
      <state id="Route"/><state id="Survey"/>"#;
    let mut sbed = chart(body);
    sbed.start(Time::ZERO);
    sbed.send_external(ev("decide"), Time::from_millis(5));
    assert_eq!(sbed.configuration(), ["Survey"]);
    let log = sbed.state_log();
    let hops: Vec<(Option<&str>, &str)> =
        log.iter().skip(1).map(|r| (r.event.as_deref(), r.source.as_str())).collect();
    // The event selects the first hop; the junction hops are eventless, same logical time.
    assert_eq!(hops, [(Some("decide"), "Idle"), (None, "J1"), (None, "J2")]);
    assert!(log.iter().skip(1).all(|r| r.time == Time::from_millis(5)));
    assert_eq!(log.last().unwrap().guard.as_deref(), Some("kind == 'survey'"));
}

#[test]
fn document_order_and_descendant_priority() {
    let body = r#"
      <state id="P">
        <transition event="e" target="FromParent"/>
        <state id="C">
          <transition event="e" target="First"/>
          <transition event="e" target="Second"/>
        </state>
      </state>
      <state id="First"/><state id="Second"/><state id="FromParent"/>"#;
    let mut sbed = chart(body);
    sbed.start(Time::ZERO);
    sbed.send_external(ev("e"), Time::ZERO);
    assert_eq!(sbed.configuration(), ["First"]);
}

#[test]
fn parallel_regions_conflict_resolved_by_document_order() {
    let body = r#"
      <parallel id="Par">
        <state id="R1"><transition event="e" target="X"/></state>
        <state id="R2"><transition event="e" target="Y"/></state>
      </parallel>
      <state id="X"/><state id="Y"/>"#;
    let mut sbed = chart(body);
    sbed.start(Time::ZERO);
    assert_eq!(sbed.configuration(), ["Par", "R1", "R2"]);
    sbed.send_external(ev("e"), Time::ZERO);
    assert_eq!(sbed.configuration(), ["X"]);
}

#[test]
fn internal_transition_does_not_exit_its_compound_source() {
    let body = r#"
      <datamodel><data id="exits" expr="0"/></datamodel>
      <state id="P" initial="A">
        <onexit><assign location="exits" expr="exits + 1"/></onexit>
        <transition event="internal" type="internal" target="B"/>
        <transition event="external" target="B"/>
        <state id="A"/><state id="B"/>
      </state>"#;
    let mut sbed = chart(body);
    sbed.start(Time::ZERO);
    sbed.send_external(ev("internal"), Time::ZERO);
    assert_eq!(sbed.configuration(), ["P", "B"]);
    assert_eq!(sbed.get_var("exits"), Some(&Value::Number(0.0)));
    sbed.send_external(ev("external"), Time::ZERO);
    assert_eq!(sbed.get_var("exits"), Some(&Value::Number(1.0)));
}

#[test]
fn bad_evaluation_raises_error_execution_and_stops_the_block() {
    let body = r#"
      <datamodel><data id="after" expr="0"/></datamodel>
      <state id="S">
        <onentry>
          <assign location="after" expr="missing + 1"/>
          <assign location="after" expr="99"/>
        </onentry>
        <transition event="error.execution" cond="after == 0" target="Caught"/>
      </state>
      <state id="Caught">
        <transition event="check" cond="nope.x" target="S"/>
        <transition event="error" target="GuardErr"/>
      </state>
      <state id="GuardErr"/>"#;
    let mut sbed = chart(body);
    let out = sbed.start(Time::ZERO);
    assert_eq!(sbed.configuration(), ["Caught"]);
    assert!(out.iter().any(|o| matches!(o, Output::Log { label: Some(l), message } if l == "error.execution" && message.contains("missing"))));
    // A guard that fails to evaluate counts as false and raises error.execution.
    sbed.send_external(ev("check"), Time::ZERO);
    assert_eq!(sbed.configuration(), ["GuardErr"]);
}

#[test]
fn delayed_send_fires_on_logical_time_and_cancel_removes_it() {
    let body = r##"
      <state id="S">
        <onentry>
          <send id="t1" event="tick" target="#autopilot" delay="2s"><param name="n" expr="1"/></send>
          <send id="t2" event="timeout" delayexpr="'500ms'"/>
        </onentry>
        <transition event="stop"><cancel sendid="t1"/></transition>
        <transition event="timeout" target="T"/>
      </state>
      <state id="T"/>"##;
    let mut sbed = chart(body);
    sbed.declare_target("#autopilot");
    sbed.start(Time::from_millis(1000));
    assert_eq!(sbed.next_timer(), Some(Time::from_millis(1500)));
    assert!(sbed.advance_to(Time::from_millis(1499)).is_empty());
    assert_eq!(sbed.configuration(), ["S"]);
    sbed.advance_to(Time::from_millis(1500));
    assert_eq!(sbed.configuration(), ["T"]);
    assert_eq!(sbed.next_timer(), Some(Time::from_millis(3000)));
    let out = sbed.advance_to(Time::from_millis(3000));
    assert_eq!(
        out,
        [Output::Send {
            event: "tick".into(),
            target: "#autopilot".into(),
            data: Value::object([("n", Value::from(1.0))])
        }]
    );

    let mut cancelled = chart(body);
    cancelled.start(Time::ZERO);
    cancelled.send_external(ev("stop"), Time::from_millis(100));
    cancelled.advance_to(Time::from_millis(600));
    assert_eq!(cancelled.next_timer(), None, "t1 was cancelled, t2 fired");
    assert!(cancelled.advance_to(Time::from_millis(10_000)).is_empty());
}

#[test]
fn host_functions_and_variables_are_visible_to_the_chart() {
    let body = r#"
      <datamodel><data id="limit" expr="100"/></datamodel>
      <state id="Low"><transition event="pos" cond="twice(_event.data.altitude) &gt;= limit" target="High"/></state>
      <state id="High"/>"#;
    let mut sbed = chart(body);
    sbed.register_function(
        "twice",
        Box::new(|args: &[Value]| match args {
            [Value::Number(x)] => Ok(Value::Number(2.0 * x)),
            _ => Err("twice(number)".into()),
        }),
    );
    sbed.start(Time::ZERO);
    sbed.set_var("limit", Value::from(150.0));
    sbed.send_external(Event::new("pos", Value::object([("altitude", Value::from(70.0))])), Time::ZERO);
    assert_eq!(sbed.configuration(), ["Low"]);
    sbed.send_external(Event::new("pos", Value::object([("altitude", Value::from(80.0))])), Time::ZERO);
    assert_eq!(sbed.configuration(), ["High"]);
}

#[test]
fn a_host_function_shadows_the_built_in_of_its_name() {
    let body = r#"
      <datamodel><data id="m" expr="0"/><data id="s" expr="0"/></datamodel>
      <state id="S"><transition event="go" target="T">
        <assign location="m" expr="max(1, 2)"/>
        <assign location="s" expr="Math.sqrt(16)"/>
      </transition></state>
      <state id="T"/>"#;
    let mut plain = chart(body);
    plain.start(Time::ZERO);
    plain.send_external(ev("go"), Time::ZERO);
    assert_eq!((plain.get_var("m"), plain.get_var("s")), (Some(&Value::from(2.0)), Some(&Value::from(4.0))));

    let mut shadowed = chart(body);
    shadowed.register_function("max", Box::new(|_| Ok(Value::from(-1.0))));
    shadowed.start(Time::ZERO);
    shadowed.send_external(ev("go"), Time::ZERO);
    // `max` is the host's; `Math.sqrt` is still the built-in.
    assert_eq!(shadowed.get_var("m"), Some(&Value::from(-1.0)));
    assert_eq!(shadowed.get_var("s"), Some(&Value::from(4.0)));
}

#[test]
fn built_in_arity_errors_name_the_function() {
    let body = r#"
      <datamodel><data id="r" expr="''"/></datamodel>
      <state id="S">
        <transition event="go"><assign location="r" expr="pow(2)"/></transition>
        <transition event="none"><assign location="r" expr="Math.min()"/></transition>
        <transition event="error.execution"><assign location="r" expr="_event.data.message"/></transition>
      </state>"#;
    let mut sbed = chart(body);
    sbed.start(Time::ZERO);
    sbed.send_external(ev("go"), Time::ZERO);
    let r = sbed.get_var("r").and_then(Value::as_str).unwrap_or_default().to_owned();
    assert!(r.contains("pow() takes 2 arguments, got 1"), "{r}");
    sbed.send_external(ev("none"), Time::ZERO);
    let r = sbed.get_var("r").and_then(Value::as_str).unwrap_or_default().to_owned();
    assert!(r.contains("unknown function `Math.min`"), "{r}");
}

#[test]
fn data_sent_with_a_recycled_value_is_exactly_what_the_host_filled_in() {
    let body = r#"
      <datamodel><data id="a" expr="0"/><data id="keys" expr="''"/></datamodel>
      <state id="S">
        <transition event="pos"><assign location="a" expr="_event.data.altitude"/></transition>
        <transition event="other"><assign location="keys" expr="_event.data"/></transition>
      </state>"#;
    let mut sbed = chart(body);
    sbed.start(Time::ZERO);
    sbed.send_external(Event::new("other", Value::object([("x", Value::from(1.0))])), Time::ZERO);
    for altitude in [10.0, 20.0] {
        sbed.send_external_with("pos", Time::ZERO, |d| {
            d.refill_object([("altitude", Value::from(altitude)), ("east", Value::from(1.0))])
        });
        assert_eq!(sbed.get_var("a"), Some(&Value::from(altitude)));
    }
    // The recycled value held the first event's `{x: 1}`: none of it leaks into the new data.
    sbed.send_external_with("other", Time::ZERO, |d| d.refill_object([("y", Value::from(2.0))]));
    assert_eq!(sbed.get_var("keys"), Some(&Value::object([("y", Value::from(2.0))])));
    assert_eq!(sbed.get_var("_event").map(|e| e.field("name")), Some(Value::from("other")));
}

#[test]
fn done_events_and_top_level_final() {
    let body = r#"
      <state id="Work" initial="W1">
        <state id="W1"><transition event="finish" target="WDone"/></state>
        <final id="WDone"/>
        <transition event="done.state.Work" target="End"/>
      </state>
      <final id="End"/>"#;
    let mut sbed = chart(body);
    sbed.start(Time::ZERO);
    assert!(!sbed.is_in_final());
    sbed.send_external(ev("finish"), Time::ZERO);
    assert!(sbed.is_in_final());
    assert!(!sbed.is_running());
    assert!(sbed.send_external(ev("finish"), Time::ZERO).is_empty());
}

#[test]
fn state_log_has_line_and_json_forms() {
    let body = r#"<state id="A"><transition event="go" cond="1 &lt; 2" target="B"/></state><state id="B"/>"#;
    let mut sbed = chart(body);
    sbed.start(Time::ZERO);
    sbed.send_external(ev("go"), Time::from_millis(2500));
    let rec = sbed.state_log().last().unwrap();
    assert_eq!(rec.to_line(), "2.500s go: A -> B [1 < 2 = true] exit A; enter B");
    let json: serde_json::Value = serde_json::from_str(&rec.to_json_line()).unwrap();
    assert_eq!(json["time"], 2_500_000);
    assert_eq!(json["event"], "go");
    assert_eq!(json["from"], serde_json::json!(["A"]));
    assert_eq!(json["entered"], serde_json::json!(["B"]));
    assert_eq!(json["guard_value"], true);
}

fn load_error(body: &str) -> (usize, Problem) {
    let text = format!("<scxml xmlns=\"http://www.w3.org/2005/07/scxml\">\n{body}\n</scxml>");
    let err = load_str(&text, "bad.scxml").unwrap_err();
    let (line, _) = err.position().unwrap();
    assert!(err.to_string().starts_with(&format!("bad.scxml:{line}:")), "{err}");
    (line, err.problem().unwrap().clone())
}

#[test]
fn load_errors_name_the_line_and_the_problem() {
    let (line, p) = load_error("<state id=\"a\">\n  <transition event=\"e\" target=\"nowhere\"/>\n</state>");
    assert_eq!((line, p), (3, Problem::UnknownState { attr: "target".into(), id: "nowhere".into() }));

    let (line, p) =
        load_error("<state id=\"a\" initial=\"b\">\n<state id=\"x\"/>\n</state>\n<state id=\"b\"/>");
    assert_eq!(line, 2);
    assert!(matches!(p, Problem::Inconsistent(m) if m.contains("`b` is not a descendant of `a`")));

    let (line, p) =
        load_error("<state id=\"a\"/>\n<state id=\"b\">\n<transition cond=\"x ==\" target=\"a\"/></state>");
    assert_eq!(line, 4);
    assert!(matches!(p, Problem::BadExpr { ref attr, .. } if attr == "cond"));

    let (line, p) = load_error("<state id=\"a\"/>\n<state id=\"a\"/>");
    assert_eq!((line, p), (3, Problem::DuplicateId { id: "a".into(), first_line: 2 }));

    let (line, p) = load_error("<state id=\"p\">\n<history id=\"h\"/>\n<state id=\"c\"/></state>");
    assert_eq!(line, 3);
    assert!(matches!(p, Problem::Inconsistent(m) if m.contains("no default")));

    let (_, p) = load_error("<state id=\"a\"><onentry><script>x = 1</script></onentry></state>");
    assert!(matches!(p, Problem::Unsupported { ref element, .. } if element == "script"));

    let (line, p) = load_error("<state id=\"a\">\n<transition cond=\"In('ghost')\" target=\"a\"/></state>");
    assert_eq!((line, p), (3, Problem::UnknownState { attr: "In()".into(), id: "ghost".into() }));

    let (line, p) =
        load_error("<state id=\"a\"><onentry><send event=\"x\" delay=\"3 parsecs\"/></onentry></state>");
    assert_eq!(line, 2);
    assert!(matches!(p, Problem::BadAttr { ref attr, .. } if attr == "delay"));

    let err = load_str("<scxml>\n<state id=\"a\">\n</scxml>", "broken.scxml").unwrap_err();
    assert!(matches!(err.problem(), Some(Problem::Xml(_))), "{err}");
    assert_eq!(err.position().map(|p| p.0), Some(3));
}

#[test]
fn runaway_charts_return_control_to_the_host() {
    // An eventless cycle and an undelayed self-send loop both end with error.execution.
    let mut cycle = chart(
        r#"<state id="A"><transition target="B"/></state><state id="B"><transition target="A"/></state>"#,
    );
    let out = cycle.start(Time::ZERO);
    assert!(out.iter().any(|o| matches!(o, Output::Log { message, .. } if message.contains("microsteps"))));
    let mut echo =
        chart(r#"<state id="A"><transition event="ping"><send event="ping"/></transition></state>"#);
    echo.start(Time::ZERO);
    let out = echo.send_external(ev("ping"), Time::ZERO);
    assert!(out.iter().any(|o| matches!(o, Output::Log { message, .. } if message.contains("send loop"))));
}

#[test]
fn misspelt_attributes_are_rejected_not_ignored() {
    let (line, p) = load_error("<state id=\"a\">\n<transition event=\"e\" traget=\"a\"/></state>");
    assert_eq!(line, 3);
    assert!(
        matches!(p, Problem::UnknownAttr { ref element, ref attr, .. } if element == "transition" && attr == "traget")
    );
}
