//! `cargo bench -p cb3a-rti --bench hperf` (add `-- --long` for bigger runs,
//! `-- --inproc` or `-- --tcp` for one transport only, `-- --latency` for round trips only).
//! Prints throughput and round-trip figures with the raw TCP floor of the same run.

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let has = |f: &str| args.iter().any(|a| a == f);
    let long = has("--long");
    let mut cfg = cb3a_rti::bench::BenchConfig::default();
    if has("--inproc") {
        cfg.tcp = false;
    }
    if has("--tcp") {
        cfg.in_process = false;
    }
    if has("--latency") {
        cfg.payloads.clear();
    }
    if long {
        cfg.loops *= 10;
        cfg.tcp_loops *= 5;
        cfg.pings *= 5;
    }
    match cb3a_rti::bench::run_hperf(&cfg) {
        Ok(report) => print!("{report}"),
        Err(e) => {
            eprintln!("hperf failed: {e}");
            std::process::exit(1);
        }
    }
}
