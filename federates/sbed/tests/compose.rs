//! Composing behaviour: `<foreach>`, `<donedata>` and `<invoke>` of SCXML child charts with
//! `<finalize>`, `autoforward` and `done.invoke` (issue 14).
#![allow(clippy::unwrap_used)]

use cb3a_sbed::{Event, Interpreter, Output, Problem, Time, Value, load_file, load_str};

fn chart(body: &str) -> Interpreter {
    let text = format!(
        r#"<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" datamodel="ecmascript">{body}</scxml>"#
    );
    Interpreter::new(load_str(&text, "test.scxml").unwrap())
}

fn var(sbed: &Interpreter, name: &str) -> Value {
    sbed.get_var(name).cloned().unwrap_or_else(|| panic!("{name} is not declared"))
}

#[test]
fn foreach_runs_the_body_per_item_of_a_copy_and_declares_item_and_index() {
    let body = r##"
      <datamodel><data id="list" expr="[3, 4, 5]"/><data id="sum" expr="0"/><data id="seen" expr="''"/></datamodel>
      <state id="S">
        <onentry>
          <foreach array="list" item="x" index="i">
            <assign location="sum" expr="sum + x * 10 + i"/>
            <assign location="list" expr="[]"/>
          </foreach>
          <foreach array="sum" item="y"><assign location="seen" expr="'ran'"/></foreach>
          <assign location="seen" expr="'after'"/>
        </onentry>
        <transition event="error.execution" target="Caught"/>
      </state>
      <state id="Caught"/>"##;
    let mut sbed = chart(body);
    sbed.start(Time::ZERO);
    // 30+0 + 40+1 + 50+2: all three items, though the body emptied the array.
    assert_eq!(var(&sbed, "sum"), Value::from(123.0));
    assert_eq!(var(&sbed, "x"), Value::from(5.0));
    assert_eq!(var(&sbed, "i"), Value::from(2.0));
    // A number is not an array: error.execution, and the rest of the block is skipped.
    assert_eq!(var(&sbed, "seen"), Value::from(""));
    assert_eq!(sbed.configuration(), ["Caught"]);
}

#[test]
fn donedata_is_the_data_of_the_done_event() {
    let body = r##"
      <datamodel><data id="got" expr="0"/><data id="text" expr="''"/></datamodel>
      <state id="P">
        <state id="A"><transition event="go" target="F"/></state>
        <final id="F"><donedata><param name="answer" expr="6 * 7"/></donedata></final>
        <transition event="done.state.P" target="Q"><assign location="got" expr="_event.data.answer"/></transition>
      </state>
      <state id="Q">
        <state id="B"><transition event="go" target="G"/></state>
        <final id="G"><donedata><content>all clear</content></donedata></final>
        <transition event="done.state.Q" target="End"><assign location="text" expr="_event.data"/></transition>
      </state>
      <final id="End"/>"##;
    let mut sbed = chart(body);
    sbed.start(Time::ZERO);
    sbed.send_external(Event::named("go"), Time::ZERO);
    assert_eq!(var(&sbed, "got"), Value::from(42.0));
    sbed.send_external(Event::named("go"), Time::ZERO);
    assert_eq!(var(&sbed, "text"), Value::from("all clear"));
    assert!(sbed.is_in_final());
}

/// A parent that invokes an inline child: the child greets its parent, answers `ping`s with
/// `pong`s, and finishes on `stop` with donedata.
const PARENT: &str = r##"
  <datamodel><data id="greeting" expr="''"/><data id="from" expr="''"/><data id="pongs" expr="0"/><data id="result" expr="0"/></datamodel>
  <state id="Run">
    <invoke id="kid" autoforward="true">
      <param name="start" expr="40"/>
      <content>
        <scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" datamodel="ecmascript" initial="Up">
          <datamodel><data id="start" expr="0"/><data id="count" expr="0"/></datamodel>
          <state id="Up">
            <onentry><send event="hello" target="#_parent"><param name="value" expr="start + 2"/></send></onentry>
            <transition event="ping"><assign location="count" expr="count + 1"/><send event="pong" target="#_parent"/></transition>
            <transition event="stop" target="Done"/>
          </state>
          <final id="Done"><donedata><param name="pings" expr="count"/></donedata></final>
        </scxml>
      </content>
      <finalize><assign location="from" expr="_event.invokeid"/></finalize>
    </invoke>
    <transition event="hello"><assign location="greeting" expr="_event.data.value"/></transition>
    <transition event="pong"><assign location="pongs" expr="pongs + 1"/></transition>
    <transition event="finish"><send event="stop" target="#_kid"/></transition>
    <transition event="done.invoke.kid" target="Over"><assign location="result" expr="_event.data.pings"/></transition>
  </state>
  <final id="Over"/>"##;

#[test]
fn an_invoked_child_talks_to_its_parent_and_reports_done_invoke() {
    let mut sbed = chart(PARENT);
    sbed.start(Time::ZERO);
    // The param overrode the child's <data>; the child's event came back with its invoke id,
    // and <finalize> ran on it before the transition.
    assert_eq!(var(&sbed, "greeting"), Value::from(42.0));
    assert_eq!(var(&sbed, "from"), Value::from("kid"));
    // autoforward: the host's ping reaches the child too, which answers.
    sbed.send_external(Event::named("ping"), Time::from_millis(10));
    sbed.send_external(Event::named("ping"), Time::from_millis(20));
    assert_eq!(var(&sbed, "pongs"), Value::from(2.0));
    // `#_kid` reaches the child; its top-level final sends done.invoke.kid with its donedata.
    sbed.send_external(Event::named("finish"), Time::from_millis(30));
    assert_eq!(var(&sbed, "result"), Value::from(2.0));
    assert!(sbed.is_in_final());
}

#[test]
fn leaving_the_state_cancels_the_child_and_its_timers() {
    let body = r##"
      <datamodel><data id="late" expr="0"/></datamodel>
      <state id="Wait">
        <invoke>
          <content>
            <scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0">
              <state id="C"><onentry><send event="late" target="#_parent" delay="5s"/><send event="cmd" target="#autopilot" delay="1s"/></onentry></state>
            </scxml>
          </content>
        </invoke>
        <transition event="late"><assign location="late" expr="1"/></transition>
        <transition event="leave" target="Away"/>
      </state>
      <state id="Away"><transition event="late"><assign location="late" expr="2"/></transition></state>"##;
    let mut sbed = chart(body);
    sbed.declare_target("#autopilot");
    sbed.start(Time::ZERO);
    // The child's delayed sends run on the parent's logical time; its host send reaches the host.
    assert_eq!(sbed.next_timer(), Some(Time::from_millis(1000)));
    let out = sbed.advance_to(Time::from_millis(1000));
    assert!(
        matches!(&out[..], [Output::Send { event, target, .. }] if event == "cmd" && target == "#autopilot")
    );
    sbed.send_external(Event::named("leave"), Time::from_millis(2000));
    assert_eq!(sbed.next_timer(), None, "the child was cancelled with its pending send");
    sbed.advance_to(Time::from_millis(10_000));
    assert_eq!(var(&sbed, "late"), Value::from(0.0));
}

#[test]
fn a_child_chart_from_a_file_loads_with_the_parent_and_self_invocation_is_refused() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sbed-compose");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("child.scxml"),
        r##"<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0"><final id="F"><donedata><content>{"ok": true}</content></donedata></final></scxml>"##,
    )
    .unwrap();
    std::fs::write(
        dir.join("parent.scxml"),
        r##"<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" datamodel="ecmascript">
          <datamodel><data id="ok" expr="false"/></datamodel>
          <state id="S"><invoke id="c" type="http://www.w3.org/TR/scxml/" src="child.scxml"/>
            <transition event="done.invoke.c" target="T"><assign location="ok" expr="_event.data.ok"/></transition></state>
          <state id="T"/></scxml>"##,
    )
    .unwrap();
    let mut sbed = Interpreter::new(load_file(dir.join("parent.scxml")).unwrap());
    sbed.start(Time::ZERO);
    assert_eq!(sbed.configuration(), ["T"]);
    assert_eq!(var(&sbed, "ok"), Value::Bool(true));

    std::fs::write(
        dir.join("loop.scxml"),
        r##"<scxml xmlns="http://www.w3.org/2005/07/scxml"><state id="S"><invoke src="loop.scxml"/></state></scxml>"##,
    )
    .unwrap();
    let err = load_file(dir.join("loop.scxml")).unwrap_err();
    assert!(err.to_string().contains("deep"), "{err}");

    let err = load_str(
        r#"<scxml xmlns="http://www.w3.org/2005/07/scxml"><state id="S"><invoke type="http://www.w3.org/TR/ccxml/" src="x"/></state></scxml>"#,
        "t.scxml",
    )
    .unwrap_err();
    assert!(
        matches!(err.problem(), Some(Problem::Unsupported { element, .. }) if element == "invoke"),
        "{err}"
    );
}
