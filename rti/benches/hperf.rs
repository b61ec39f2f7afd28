//! `cargo bench -p cb3a-rti --bench hperf` (add `-- --long` for bigger runs).
//! Prints throughput and round-trip figures with the raw TCP floor of the same run.

fn main() {
    let long = std::env::args().any(|a| a == "--long");
    let mut cfg = cb3a_rti::bench::BenchConfig::default();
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
