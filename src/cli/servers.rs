//! `cb3a rti` and `cb3a ipc central`: the middleware servers, for runs across processes
//! and machines.

use std::process::ExitCode;

use clap::{Args, Subcommand};

use super::CliError;

/// `cb3a rti`: serve the RTI over TCP.
#[derive(Debug, Args)]
pub struct RtiArgs {
    /// Address to listen on. Loopback by default; use 0.0.0.0:PORT to serve other machines.
    #[arg(long, default_value = "127.0.0.1:8989")]
    pub listen: String,
    /// Largest protocol frame accepted, in bytes; a larger one closes that connection.
    #[arg(long, default_value_t = 16 * 1024 * 1024)]
    pub max_frame: usize,
    /// Address for HLA 4 Federate Protocol federates (docs/fedpro.md), beside the native
    /// port and in the same federations; `off` to not serve it. Default 127.0.0.1:15164,
    /// skipped with a warning when that port is taken (an explicit address must bind).
    #[arg(long, value_name = "ADDR")]
    pub fedpro: Option<String>,
}

#[derive(Debug, Subcommand)]
pub enum IpcCommand {
    /// Run a CMU-IPC-compatible central (routed mode).
    Central {
        /// TCP port (CMU IPC's default is 1381).
        #[arg(long, short, default_value_t = cb3a_ipc::central::DEFAULT_PORT)]
        port: u16,
        /// Interface to bind. Loopback by default; 0.0.0.0 serves other machines.
        #[arg(long, default_value = "127.0.0.1")]
        bind: std::net::IpAddr,
    },
}

pub fn run_rti(args: RtiArgs) -> Result<ExitCode, CliError> {
    let config = cb3a_rti::ServerConfig { max_frame: args.max_frame, ..Default::default() };
    let rti = cb3a_rti::InProcessRti::new();
    let server = cb3a_rti::spawn_server_for(&args.listen, config, rti.clone())?;
    let fedpro = match args.fedpro.as_deref() {
        Some("off") => None,
        Some(addr) => Some(cb3a_rti::fedpro::spawn_fedpro_server(addr, Default::default(), rti)?),
        None => {
            let addr = format!("127.0.0.1:{}", cb3a_rti::fedpro::DEFAULT_PORT);
            match cb3a_rti::fedpro::spawn_fedpro_server(&addr, Default::default(), rti) {
                Ok(f) => Some(f),
                Err(e) => {
                    eprintln!("warning: not serving the Federate Protocol: {e} (use --fedpro ADDR)");
                    None
                }
            }
        }
    };
    // The first stdout line is the bound address, so scripts can listen on port 0.
    println!("cb3a RTI listening on tcp://{}", server.local_addr());
    if let Some(f) = &fedpro {
        println!("cb3a RTI Federate Protocol on fedpro://{}", f.local_addr());
    }
    use std::io::Write;
    let _ = std::io::stdout().flush();
    loop {
        // The server runs on its own thread until the process is stopped.
        std::thread::park();
    }
}

pub fn run_ipc(cmd: IpcCommand) -> Result<ExitCode, CliError> {
    match cmd {
        IpcCommand::Central { port, bind } => {
            let config =
                cb3a_ipc::CentralConfig { addr: std::net::SocketAddr::new(bind, port), ..Default::default() };
            let handle = cb3a_ipc::start_central(&config)
                .map_err(|e| CliError::Other(format!("central on {}: {e}", config.addr)))?;
            eprintln!("cb3a IPC central listening on {}", handle.addr());
            handle.wait();
            Ok(ExitCode::SUCCESS)
        }
    }
}
