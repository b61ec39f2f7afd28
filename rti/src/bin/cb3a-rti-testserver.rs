//! An RTI server run as a separate process by the RTI's tests, so that they can start it
//! with its own resource limits (`prlimit --nofile=...`):
//!
//! `cb3a-rti-testserver [MAX_CONNECTIONS]`
//!
//! Serves on 127.0.0.1 (a free port), prints `LISTENING <addr>`, and serves until stdin
//! closes (the test ends) or the server can no longer serve (exit status 1). The stdin line
//! `buffered` is answered with the server's own accounting:
//! `BUFFERED <partial frame bytes> <send queue bytes> <open connections>`.

use std::io::{BufRead, Write};
use std::process::ExitCode;

use cb3a_rti::{ServerConfig, ServerLimits, spawn_server_with};

fn main() -> ExitCode {
    let mut limits = ServerLimits::default();
    if let Some(n) = std::env::args().nth(1) {
        match n.parse() {
            Ok(n) => limits.max_connections = n,
            Err(e) => {
                eprintln!("cb3a-rti-testserver: MAX_CONNECTIONS {n:?}: {e}");
                return ExitCode::from(2);
            }
        }
    }
    let server = match spawn_server_with("127.0.0.1:0", ServerConfig { limits, ..ServerConfig::default() }) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("cb3a-rti-testserver: {e}");
            return ExitCode::FAILURE;
        }
    };
    println!("LISTENING {}", server.local_addr());
    let _ = std::io::stdout().flush();
    let accounts = server.accounts();
    std::thread::spawn(move || {
        for line in std::io::stdin().lock().lines() {
            let Ok(line) = line else { break };
            if line.trim() == "buffered" {
                let b = accounts.buffered();
                println!("BUFFERED {} {} {}", b.partial_frames, b.send_queues, b.connections);
                let _ = std::io::stdout().flush();
            }
        }
        std::process::exit(0);
    });
    match server.wait() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("cb3a-rti-testserver: {e}");
            ExitCode::FAILURE
        }
    }
}
