//! Loading a big chart stays within a bounded multiple of its size (issue 14: a 38 MB chart took
//! 1.1 GB of memory, 29x). This dense chart (every state with guards, assigns, a log, a send
//! with params) is the worst case: it took 22.6x before the element tree borrowed from the text
//! and was freed while building, 8.5x before names were interned, and about 6.8x now, so the
//! bound here is 8x. A chart in the style users write has the issue's bound, 5x
//! (`load_memory_mission.rs`). Below 5x for this one needs a flatter expression model and an
//! element tree built one top-level state at a time. Measured as the process's peak resident
//! set (Linux `VmHWM`, reset through
//! `/proc/self/clear_refs` just before the load) above what was resident before it; this file
//! holds one test so nothing else runs in the process meanwhile.
#![allow(clippy::unwrap_used)]

use cb3a_sbed::load_str;
use cb3a_test_support::memory::peak_above;

/// A chart of `states` states in the style of a hand-written mission chart: guards, assigns,
/// logs, sends with params, raises.
fn big_chart(states: usize) -> String {
    let mut text = String::from(
        r#"<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" datamodel="ecmascript" initial="s0">
  <datamodel><data id="x" expr="0"/><data id="limit">{"max": 10, "min": 0}</data></datamodel>
"#,
    );
    for i in 0..states {
        let j = (i * 7 + 1) % states;
        text.push_str(&format!(
            r##"  <state id="s{i}">
    <onentry>
      <assign location="x" expr="x + {i}"/>
      <log label="trace" expr="'entered s{i}, x = ' + x"/>
    </onentry>
    <transition event="go.{i}" cond="x &gt; {i} &amp;&amp; In('s{j}') || limit.max &lt; x" target="s{j}">
      <send event="report" target="#autopilot" delay="1s"><param name="value" expr="x * 2"/><param name="state" expr="'s{i}'"/></send>
    </transition>
    <transition event="back" target="s0"/>
    <onexit><raise event="left.s{i}"/></onexit>
  </state>
"##
        ));
    }
    text.push_str("</scxml>\n");
    text
}

#[test]
fn loading_a_dense_big_chart_peaks_under_eight_times_its_size() {
    let text = big_chart(12_000);
    assert!(text.len() > 5_000_000, "{} bytes", text.len());
    let (chart, peak, kept) = peak_above(|| load_str(&text, "big.scxml")).unwrap();
    let chart = chart.unwrap();
    assert_eq!(chart.state_ids().len(), 12_000);
    let ratio = peak as f64 / text.len() as f64;
    eprintln!(
        "chart {:.1} MB: peak {:.1} MB above the text while loading ({ratio:.2}x), {:.1} MB resident after ({:.2}x)",
        text.len() as f64 / 1e6,
        peak as f64 / 1e6,
        kept as f64 / 1e6,
        kept as f64 / text.len() as f64
    );
    assert!(ratio < 8.0, "loading peaked at {ratio:.2}x the chart's size");
}
