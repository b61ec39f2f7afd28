//! Generation speed on RPR FOM 2.0 (the 1 MB monolithic 1516-2010 file).
//!
//! `FOM_CORPUS=../shared/foms cargo bench -p cb3a-codegen --bench generate`
//! (a relative FOM_CORPUS is taken from the workspace root). Prints the median of N runs
//! (`BENCH_N`, default 15) of: parsing+merging the file (the baseline), generating from
//! the parsed model, and both; figures are also given as ratios to the baseline measured in
//! the same run. Target: generate < 150 ms.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const RPR: &str = "rpr2.0-siso/annexB-informative/RPR_FOM_v2.0_1516-2010.xml";

fn corpus() -> Option<PathBuf> {
    let dir = PathBuf::from(std::env::var_os("FOM_CORPUS")?);
    Some(if dir.is_relative() { Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(dir) } else { dir })
}

fn median(mut f: impl FnMut(), n: usize) -> Duration {
    let mut times: Vec<Duration> = (0..n)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed()
        })
        .collect();
    times.sort();
    times.get(n / 2).copied().unwrap_or_default()
}

fn main() {
    let Some(dir) = corpus() else {
        println!("FOM_CORPUS is not set: skipping the generate benchmark (set FOM_CORPUS=../shared/foms)");
        return;
    };
    let n: usize = std::env::var("BENCH_N").ok().and_then(|s| s.parse().ok()).unwrap_or(15).max(1);
    let path = dir.join(RPR);
    let model = match cb3a_fom::load_modules(&[&path]) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("cannot load {}: {e}", path.display());
            std::process::exit(1);
        }
    };
    let opts = cb3a_codegen::Options::default();
    let mut size = 0;
    let parse = median(
        || {
            std::hint::black_box(cb3a_fom::load_modules(&[&path]).ok());
        },
        n,
    );
    let generate = median(
        || {
            size = cb3a_codegen::generate_source(&model, &opts).map(|s| s.len()).unwrap_or(0);
        },
        n,
    );
    let both = median(
        || {
            let m = cb3a_fom::load_modules(&[&path]);
            std::hint::black_box(m.ok().and_then(|m| cb3a_codegen::generate_source(&m, &opts).ok()));
        },
        n,
    );
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let ratio = |d: Duration| d.as_secs_f64() / parse.as_secs_f64().max(1e-9);
    println!(
        "RPR FOM 2.0: {} datatypes, {} object classes, {} interaction classes, {size} bytes generated",
        model.datatypes.len(),
        model.object_classes.len(),
        model.interaction_classes.len()
    );
    println!("median of {n} runs");
    println!("parse + merge (baseline)    {:8.2} ms   1.00x", ms(parse));
    println!("generate (parse excluded)   {:8.2} ms   {:.2}x baseline", ms(generate), ratio(generate));
    println!("parse + generate            {:8.2} ms   {:.2}x baseline", ms(both), ratio(both));
    println!("target: generate < 150 ms: {}", if ms(generate) < 150.0 { "met" } else { "NOT met" });
}
