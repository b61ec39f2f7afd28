//! A big chart in the style users write stays under 5x its size while loading (issue 14: a
//! 38 MB chart took 1.1 GB, 29x). The chart is the GeoSurv II mission chart itself, its states
//! repeated side by side under renamed ids until the document is 38 MB: comments, datamodel,
//! guards, sends and all. (The denser synthetic chart of `load_memory.rs`, every state packed
//! with expressions, is the worst case and has its own, looser bound.) Measured as in
//! `load_memory.rs`; this file holds one test so nothing else runs in the process meanwhile.
#![allow(clippy::unwrap_used)]

use std::collections::BTreeSet;

use cb3a_sbed::load_str;
use cb3a_test_support::memory::peak_above;

/// `text` with every `id`, `target` and `initial` attribute naming one of `ids`, and every
/// `In('id')`, given the suffix `_k`.
fn rename(text: &str, ids: &BTreeSet<String>, k: usize) -> String {
    let mut out = String::with_capacity(text.len() + text.len() / 20);
    let mut rest = text;
    while let Some(at) = rest.find(['"', '\'']) {
        let (before, after) = rest.split_at(at);
        out.push_str(before);
        let quote = &after[..1];
        let opens_value = if quote == "\"" {
            ["id=", "target=", "initial="]
                .iter()
                .any(|a| before.strip_suffix(a).is_some_and(|b| b.ends_with(char::is_whitespace)))
        } else {
            before.ends_with("In(")
        };
        out.push_str(quote);
        // Only a value that names states is read to its end; any other quote (an apostrophe in
        // a comment, an attribute that may hold `In('...')`) is passed over alone.
        let len = if opens_value { after[1..].find(quote) } else { None };
        let Some(len) = len else {
            rest = &after[1..];
            continue;
        };
        let renamed: Vec<String> = after[1..1 + len]
            .split_whitespace()
            .map(|v| if ids.contains(v) { format!("{v}_{k}") } else { v.to_owned() })
            .collect();
        out.push_str(&renamed.join(" "));
        out.push_str(quote);
        rest = &after[len + 2..];
    }
    out.push_str(rest);
    out
}

fn mission_style_chart(min_bytes: usize) -> (String, usize) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../federations/uavsim/geosurv2.scxml");
    let mission = std::fs::read_to_string(path).unwrap();
    let open_end = mission.find("<scxml").and_then(|s| mission[s..].find('>').map(|e| s + e + 1)).unwrap();
    let datamodel_end = mission.find("</datamodel>").unwrap() + "</datamodel>".len();
    let states = &mission[datamodel_end..mission.rfind("</scxml>").unwrap()];
    let ids: BTreeSet<String> = states
        .match_indices(" id=\"")
        .filter_map(|(i, m)| {
            let v = &states[i + m.len()..];
            v.find('"').map(|e| v[..e].to_owned())
        })
        .collect();
    let mut text = rename(&mission[..open_end], &ids, 0);
    text.push_str(&mission[open_end..datamodel_end]);
    let mut copies = 0;
    while text.len() < min_bytes {
        text.push_str(&rename(states, &ids, copies));
        copies += 1;
    }
    text.push_str("</scxml>\n");
    (text, copies)
}

#[test]
fn loading_a_38_mb_mission_style_chart_peaks_under_five_times_its_size() {
    let (text, copies) = mission_style_chart(38_000_000);
    let (chart, peak, _) = peak_above(|| load_str(&text, "mission-x.scxml")).unwrap();
    let chart = chart.unwrap();
    let per_copy = chart.state_ids().len() / copies;
    assert_eq!(per_copy * copies, chart.state_ids().len(), "every copy loads all its states");
    assert!(per_copy >= 15, "{per_copy} states per copy of the mission chart");
    let ratio = peak as f64 / text.len() as f64;
    eprintln!(
        "mission-style chart {:.1} MB ({copies} copies, {} states): peak {:.1} MB above the text ({ratio:.2}x)",
        text.len() as f64 / 1e6,
        chart.state_ids().len(),
        peak as f64 / 1e6,
    );
    assert!(ratio < 5.0, "loading peaked at {ratio:.2}x the chart's size");
}
