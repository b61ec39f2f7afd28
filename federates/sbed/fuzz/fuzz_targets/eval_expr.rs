//! `cargo +nightly fuzz run eval_expr` (from federates/sbed/): any text as a `<data expr>`, a
//! guard and an `<assign>` either fails to load with an error or is evaluated (to a value or an
//! `error.execution`); never a panic or a stack overflow.
#![no_main]

use cb3a_sbed::{Event, Interpreter, Time, load_str};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(expr) = std::str::from_utf8(data) else { return };
    // Escaped for an attribute value, so the fuzzer explores expressions, not XML.
    let attr = expr.replace('&', "&amp;").replace('<', "&lt;").replace('"', "&quot;");
    let text = format!(
        r#"<scxml xmlns="http://www.w3.org/2005/07/scxml" datamodel="ecmascript">
             <datamodel><data id="a" expr="[1, [2, 3], 'x']"/><data id="v" expr="{attr}"/></datamodel>
             <state id="S"><transition event="e" cond="{attr}" target="T"><assign location="a" expr="{attr}"/></transition></state>
             <state id="T"/>
           </scxml>"#
    );
    let Ok(chart) = load_str(&text, "fuzz.scxml") else { return };
    let mut sbed = Interpreter::new(chart);
    sbed.start(Time::ZERO);
    sbed.send_external(Event::named("e"), Time::ZERO);
});
