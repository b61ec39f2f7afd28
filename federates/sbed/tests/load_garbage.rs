//! The GeoSurv II chart, damaged: a chart is edited by hand, so every truncation and every
//! mutation must load or fail with an error naming the file, line and column, never panic.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use cb3a_sbed::{LoadError, Problem, load_str};

const ORIGIN: &str = "geosurv2.scxml";

fn chart_text() -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../federations/uavsim/geosurv2.scxml");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// SplitMix64: a seeded generator, so every run tries the same damage.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Checks that a failed load points into the text it was given, and returns the line.
fn check_position(err: &LoadError, text: &str, what: &str) -> usize {
    let Some((line, col)) = err.position() else { panic!("{what}: no position in {err}") };
    // One past the last line is where "unexpected end of document" is reported.
    let lines = text.lines().count().max(1) + 1;
    assert!((1..=lines).contains(&line), "{what}: line {line} outside 1..={lines}: {err}");
    assert!(col >= 1, "{what}: column {col}: {err}");
    assert!(err.to_string().starts_with(&format!("{ORIGIN}:{line}:{col}: ")), "{what}: {err}");
    line
}

#[test]
fn the_chart_loads_unmodified() {
    load_str(&chart_text(), ORIGIN).unwrap();
}

#[test]
fn every_truncation_before_the_end_is_an_error_with_a_position() {
    let text = chart_text();
    let end = text.rfind("</scxml>").unwrap() + "</scxml>".len();
    // Every character boundary in the last 100 bytes, every 9th before that.
    let cuts = (0..end).filter(|&i| text.is_char_boundary(i) && (i + 100 >= end || i % 9 == 0));
    for cut in cuts {
        let short = &text[..cut];
        match load_str(short, ORIGIN) {
            Ok(_) => panic!("a chart cut at byte {cut} of {end} loaded"),
            Err(e) => {
                check_position(&e, short, &format!("cut at {cut}"));
            }
        }
    }
}

/// Fragments that, spliced in anywhere, break XML, SCXML or the expression language.
const SPLICES: &[&str] = &[
    "<",
    ">",
    "/>",
    "\"",
    "'",
    "&",
    "&amp",
    "<!--",
    "]]>",
    "<state id=\"Mission\">",
    "</state>",
    "</scxml>",
    "<transition target=\"nowhere\"/>",
    " traget=\"x\"",
    " cond=\"((\"",
    " expr=\"1 +\"",
    "<parallel>",
    "<history/>",
    "<final/>",
    "<raise/>",
    "<send delay=\"-1s\"/>",
    "\u{0}",
    "é",
    "<?xml?>",
    " initial=\"Ghost\"",
    "<script>",
    "In('",
    "\n",
];

fn mutate(rng: &mut Rng, text: &str) -> String {
    let mut s = text.to_owned();
    for _ in 0..1 + rng.below(3) {
        // Work on character boundaries: the loader takes text, not bytes.
        let mut at = rng.below(s.len() + 1);
        while !s.is_char_boundary(at) {
            at -= 1;
        }
        match rng.below(3) {
            0 => {
                let mut end = (at + 1 + rng.below(60)).min(s.len());
                while !s.is_char_boundary(end) {
                    end += 1;
                }
                s.replace_range(at..end, "");
            }
            1 => s.insert_str(at, SPLICES[rng.below(SPLICES.len())]),
            _ => {
                let c = char::from(b' ' + rng.below(95) as u8);
                s.insert(at, c);
            }
        }
    }
    s
}

#[test]
fn mutated_charts_load_or_name_where_never_panic() {
    let text = chart_text();
    let mut rng = Rng(2008);
    let (mut failed, mut loaded) = (0, 0);
    let mut kinds = std::collections::BTreeSet::new();
    for round in 0..800 {
        let damaged = mutate(&mut rng, &text);
        match load_str(&damaged, ORIGIN) {
            Ok(_) => loaded += 1,
            Err(e) => {
                check_position(&e, &damaged, &format!("round {round}"));
                let p = e.problem().unwrap();
                kinds.insert(format!("{p:?}").split(['(', ' ']).next().unwrap().to_owned());
                failed += 1;
            }
        }
    }
    // The damage must reach past the XML parser into SCXML and expression checks.
    assert!(failed > 250 && kinds.len() >= 5, "failed {failed}, loaded {loaded}, problems {kinds:?}");
}

#[test]
fn a_mistyped_target_in_the_chart_names_its_line() {
    let text = chart_text();
    // The first <transition> with a target (a <send> has a target attribute too).
    let mut from = 0;
    let at = loop {
        let tag = from + text[from..].find("<transition").unwrap();
        let end = tag + text[tag..].find('>').unwrap();
        if let Some(p) = text[tag..end].find("target=\"") {
            break tag + p + "target=\"".len();
        }
        from = end;
    };
    let mut damaged = text.clone();
    damaged.insert_str(at, "Typo");
    let err = load_str(&damaged, ORIGIN).unwrap_err();
    let line = check_position(&err, &damaged, "typo");
    assert_eq!(line, text[..at].lines().count(), "{err}");
    assert!(
        matches!(err.problem(), Some(Problem::UnknownState { attr, id }) if attr == "target" && id.starts_with("Typo")),
        "{err}"
    );
}
