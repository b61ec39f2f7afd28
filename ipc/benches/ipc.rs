//! `cargo bench -p cb3a-ipc --bench ipc`: routed round trip (median, p99) and subscriber
//! throughput through our central, beside a raw TCP ping-pong floor from the same run.
//! Optional args: `ROUND_TRIPS THROUGHPUT_MESSAGES`.

fn main() {
    let mut cfg = cb3a_ipc::bench::BenchConfig::default();
    let args: Vec<usize> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    if let Some(n) = args.first() {
        cfg.round_trips = *n;
    }
    if let Some(n) = args.get(1) {
        cfg.throughput_messages = *n;
    }
    match cb3a_ipc::bench::run(&cfg) {
        Ok(report) => print!("{report}"),
        Err(e) => {
            eprintln!("ipc bench failed: {e}");
            std::process::exit(1);
        }
    }
}
