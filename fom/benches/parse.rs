//! Parse speed of the 1 MB RPR FOM 2.0 (1516-2010), against a baseline measured in the same
//! run: quick-xml merely reading every event of the same text.
//!
//! `FOM_CORPUS=../shared/foms cargo bench -p cb3a-fom --bench parse`

use std::hint::black_box;
use std::path::PathBuf;
use std::time::{Duration, Instant};

const RUNS: usize = 31;

fn corpus_file() -> Option<PathBuf> {
    let dir = std::env::var_os("FOM_CORPUS")?;
    let dir = PathBuf::from(dir);
    let dir =
        if dir.is_relative() { PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..").join(dir) } else { dir };
    Some(dir.join("rpr2.0-siso/annexB-informative/RPR_FOM_v2.0_1516-2010.xml"))
}

fn median(mut samples: Vec<Duration>) -> Duration {
    samples.sort();
    samples.get(samples.len() / 2).copied().unwrap_or_default()
}

fn time(mut f: impl FnMut()) -> Duration {
    f(); // warm-up
    median(
        (0..RUNS)
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed()
            })
            .collect(),
    )
}

fn main() {
    let Some(path) = corpus_file() else {
        println!("FOM_CORPUS is not set: skipping the parse benchmark");
        return;
    };
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) => {
            println!("cannot read {}: {e}", path.display());
            return;
        }
    };
    let baseline = time(|| {
        let mut reader = quick_xml::Reader::from_str(&text);
        let mut n = 0usize;
        loop {
            match reader.read_event() {
                Ok(quick_xml::events::Event::Eof) | Err(_) => break,
                Ok(_) => n += 1,
            }
        }
        black_box(n);
    });
    let parse = time(|| {
        black_box(cb3a_fom::parse_str(&text, "RPR_FOM_v2.0_1516-2010.xml").ok());
    });
    let mim = cb3a_fom::standard_mim();
    let load = time(|| {
        let m = cb3a_fom::parse_str(&text, "RPR_FOM_v2.0_1516-2010.xml");
        black_box(m.ok().map(|m| cb3a_fom::merge(&[mim.clone(), m])));
    });
    let ratio = |d: Duration| d.as_secs_f64() / baseline.as_secs_f64().max(1e-12);
    println!("RPR_FOM_v2.0_1516-2010.xml ({} bytes), median of {RUNS}:", text.len());
    println!("  baseline quick-xml read all events : {:>8.3} ms  (1.00x)", baseline.as_secs_f64() * 1e3);
    println!(
        "  parse_str                          : {:>8.3} ms  ({:.2}x)",
        parse.as_secs_f64() * 1e3,
        ratio(parse)
    );
    println!(
        "  parse_str + merge with MIM         : {:>8.3} ms  ({:.2}x)",
        load.as_secs_f64() * 1e3,
        ratio(load)
    );
}
