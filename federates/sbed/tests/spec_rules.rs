//! Rules of the W3C SCXML recommendation the interpreter once broke (issue 14), one per test:
//! send targets, `_event` fields, `_ioprocessors`, namespaces, content and the expression
//! language's edges.
#![allow(clippy::unwrap_used)]

use cb3a_sbed::{Event, Interpreter, Output, Problem, Time, Value, load_str};

fn chart(body: &str) -> Interpreter {
    let text = format!(
        r#"<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" datamodel="ecmascript">{body}</scxml>"#
    );
    Interpreter::new(load_str(&text, "test.scxml").unwrap())
}

fn load_problem(body: &str) -> Problem {
    let text = format!(r#"<scxml xmlns="http://www.w3.org/2005/07/scxml">{body}</scxml>"#);
    match load_str(&text, "test.scxml") {
        Ok(_) => panic!("loaded: {body}"),
        Err(e) => e.problem().cloned().unwrap(),
    }
}

fn host_sends(out: &[Output]) -> Vec<String> {
    out.iter()
        .filter_map(|o| match o {
            Output::Send { event, target, .. } => Some(format!("{event}->{target}")),
            Output::Log { .. } => None,
        })
        .collect()
}

#[test]
fn a_send_to_an_undeclared_target_raises_error_execution_and_ends_the_block() {
    let body = r##"
      <datamodel><data id="after" expr="0"/><data id="sid" expr="''"/></datamodel>
      <state id="S">
        <onentry>
          <send event="cmd" target="#autopilot"/>
          <send id="bad" event="cmd" target="#nowhere"/>
          <assign location="after" expr="1"/>
        </onentry>
        <transition event="error.execution" cond="after == 0" target="Caught">
          <assign location="sid" expr="_event.sendid"/>
        </transition>
      </state>
      <state id="Caught"/>"##;
    let mut sbed = chart(body);
    sbed.declare_target("#autopilot");
    let out = sbed.start(Time::ZERO);
    assert_eq!(sbed.configuration(), ["Caught"]);
    // The declared target still reaches the host; the undeclared one never does.
    assert_eq!(host_sends(&out), ["cmd->#autopilot"]);
    // The error event names the failed send.
    assert_eq!(sbed.get_var("sid"), Some(&Value::from("bad")));
    assert!(out.iter().any(|o| matches!(o, Output::Log { message, .. } if message.contains("#nowhere"))));
}

#[test]
fn a_session_target_naming_no_session_raises_error_communication() {
    let body = r##"
      <datamodel><data id="after" expr="0"/></datamodel>
      <state id="S">
        <onentry>
          <send event="ghost" target="#_scxml_nosuchsession"/>
          <assign location="after" expr="1"/>
          <send event="self" targetexpr="'#_scxml_' + _sessionid"/>
        </onentry>
        <transition event="error.communication" cond="after == 1" target="T"/>
        <transition event="error" target="Wrong"/>
      </state>
      <state id="T"><transition event="self" target="Pass"/></state>
      <state id="Pass"/><state id="Wrong"/>"##;
    let mut sbed = chart(body);
    let out = sbed.start(Time::ZERO);
    // Delivery failed, the block went on, and the send to our own session arrived.
    assert_eq!(sbed.configuration(), ["Pass"]);
    assert!(host_sends(&out).is_empty());
}

#[test]
fn event_sendid_is_blank_unless_the_sender_gave_an_id() {
    let body = r##"
      <datamodel><data id="first" expr="'unset'"/><data id="second" expr="'unset'"/></datamodel>
      <state id="S">
        <onentry><send event="anon"/><send event="named" id="mine"/></onentry>
        <transition event="anon"><assign location="first" expr="_event.sendid"/></transition>
        <transition event="named" target="Done"><assign location="second" expr="_event.sendid"/></transition>
      </state>
      <state id="Done"/>"##;
    let mut sbed = chart(body);
    sbed.start(Time::ZERO);
    assert_eq!(sbed.configuration(), ["Done"]);
    assert_eq!(sbed.get_var("first"), Some(&Value::Undefined));
    assert_eq!(sbed.get_var("second"), Some(&Value::from("mine")));
}

#[test]
fn ioprocessors_are_keyed_by_the_processor_type_uri() {
    let body = r##"
      <state id="S">
        <transition cond="_ioprocessors['http://www.w3.org/TR/scxml/#SCXMLEventProcessor'].location == '#_scxml_' + _sessionid" target="Pass"/>
        <transition target="Fail"/>
      </state>
      <state id="Pass"/><state id="Fail"/>"##;
    let mut sbed = chart(body);
    sbed.start(Time::ZERO);
    assert_eq!(sbed.configuration(), ["Pass"]);
}

#[test]
fn a_namespace_prefixed_document_loads() {
    let text = r#"<?xml version="1.0"?>
      <ns0:scxml xmlns:ns0="http://www.w3.org/2005/07/scxml" version="1.0" initial="a">
        <ns0:state id="a"><ns0:transition event="go" target="b"/></ns0:state>
        <ns0:final id="b"/>
      </ns0:scxml>"#;
    let mut sbed = Interpreter::new(load_str(text, "prefixed.scxml").unwrap());
    sbed.start(Time::ZERO);
    sbed.send_external(Event::named("go"), Time::ZERO);
    assert!(sbed.is_in_final());
    // A prefix bound to another namespace is still not SCXML.
    let other = r#"<x:scxml xmlns:x="urn:other"><x:state id="a"/></x:scxml>"#;
    let err = load_str(other, "other.scxml").unwrap_err();
    assert!(matches!(err.problem(), Some(Problem::NotScxml(n)) if n == "x:scxml"), "{err}");
}

#[test]
fn inline_content_is_the_text_not_an_expression() {
    let body = r##"
      <datamodel><data id="text" expr="''"/><data id="obj" expr="0"/></datamodel>
      <state id="S">
        <onentry>
          <send event="t"><content>  hello
            world </content></send>
          <send event="j"><content>{"a": 1}</content></send>
        </onentry>
        <transition event="t"><assign location="text" expr="_event.data"/></transition>
        <transition event="j" target="Done"><assign location="obj" expr="_event.data.a"/></transition>
      </state>
      <state id="Done"/>"##;
    let mut sbed = chart(body);
    sbed.start(Time::ZERO);
    assert_eq!(sbed.configuration(), ["Done"]);
    assert_eq!(sbed.get_var("text"), Some(&Value::from("hello world")));
    assert_eq!(sbed.get_var("obj"), Some(&Value::from(1.0)));
}

#[test]
fn unary_plus_converts_to_a_number_and_increment_is_refused() {
    let body = r##"
      <datamodel><data id="n" expr="+'3'"/><data id="b" expr="+true"/><data id="d" expr="1 - - 1"/></datamodel>
      <state id="S"/>"##;
    let mut sbed = chart(body);
    sbed.start(Time::ZERO);
    assert_eq!(sbed.get_var("n"), Some(&Value::from(3.0)));
    assert_eq!(sbed.get_var("b"), Some(&Value::from(1.0)));
    assert_eq!(sbed.get_var("d"), Some(&Value::from(2.0)));
    for text in ["++x", "x--", "1 + ++x"] {
        let p = load_problem(&format!(
            r#"<datamodel><data id="x" expr="1"/></datamodel><state id="S"><onentry><assign location="x" expr="{text}"/></onentry></state>"#
        ));
        assert!(
            matches!(&p, Problem::BadExpr { message, .. } if message.contains("increment")),
            "{text}: {p}"
        );
    }
}

#[test]
fn a_long_flat_expression_is_refused_at_load_not_overflowing_when_evaluated() {
    let sum = vec!["1"; 20_000].join("+");
    let index = format!("a{}", "[0]".repeat(20_000));
    let fields = format!("a{}", ".b".repeat(20_000));
    for text in [sum, index, fields] {
        let p = load_problem(&format!(
            r#"<datamodel><data id="a" expr="[0]"/></datamodel><state id="S"><transition cond="{text}" target="S"/></state>"#
        ));
        assert!(matches!(&p, Problem::BadExpr { message, .. } if message.contains("deep")), "{p}");
    }
    // A long but reasonable sum still loads and evaluates.
    let sum = vec!["1"; 200].join("+");
    let mut sbed = chart(&format!(r#"<datamodel><data id="s" expr="{sum}"/></datamodel><state id="S"/>"#));
    sbed.start(Time::ZERO);
    assert_eq!(sbed.get_var("s"), Some(&Value::from(200.0)));
}

#[test]
fn a_chart_lists_its_literal_send_targets_for_the_host_to_declare() {
    let text = r##"<scxml xmlns="http://www.w3.org/2005/07/scxml" datamodel="ecmascript">
      <datamodel><data id="t" expr="'#dyn'"/></datamodel>
      <state id="S">
        <onentry><if cond="true"><send event="a" target="#b"/><else/><foreach array="[1]" item="i"><send event="a" target="#a"/></foreach></if></onentry>
        <transition event="x"><send event="a" target="#b"/><send event="a" targetexpr="t"/><send event="self"/></transition>
      </state></scxml>"##;
    assert_eq!(load_str(text, "t.scxml").unwrap().send_targets(), ["#a", "#b"]);
}
