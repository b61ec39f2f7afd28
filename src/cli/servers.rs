//! `cb3a rti` and `cb3a ipc central`: the middleware servers, for runs across processes
//! and machines.

use std::process::ExitCode;

use clap::{Args, Subcommand};

use super::CliError;

/// `cb3a rti`: serve the RTI over TCP.
#[derive(Debug, Args)]
pub struct RtiArgs {
    /// Address to listen on. Loopback by default; use 0.0.0.0:PORT to serve other machines
    /// (then --secret is required).
    #[arg(long, default_value = "127.0.0.1:8989")]
    pub listen: String,
    /// Shared secret every federate must present (`cb3a federate --secret`, or the same
    /// environment variable). Required to listen beyond loopback.
    #[arg(long, env = cb3a_rti::SECRET_ENV, hide_env_values = true)]
    pub secret: Option<String>,
    /// Largest protocol frame accepted, in bytes; a larger one closes that connection.
    #[arg(long, default_value_t = cb3a_rti::ServerLimits::default().max_frame)]
    pub max_frame: usize,
    /// Bytes held for a federate that is not reading before it is dropped and resigned.
    #[arg(long, default_value_t = cb3a_rti::ServerLimits::default().send_queue_bytes)]
    pub send_queue_bytes: usize,
    /// Connections served at once; more are refused. Keep below `ulimit -n`.
    #[arg(long, default_value_t = cb3a_rti::ServerLimits::default().max_connections)]
    pub max_connections: usize,
    /// Federates joined to one federation at once.
    #[arg(long, default_value_t = cb3a_rti::ServerLimits::default().max_federates_per_federation)]
    pub max_federates: u32,
    /// Seconds a connection may stay silent before joining a federation.
    #[arg(long, default_value_t = cb3a_rti::ServerLimits::default().idle_timeout.as_secs_f64())]
    pub idle_timeout: f64,
    /// Seconds a joined federate may stay silent (off unless given: a federate waiting for
    /// a time grant sends nothing).
    #[arg(long)]
    pub joined_idle_timeout: Option<f64>,
    /// Seconds for the rest of a frame to arrive once it has begun.
    #[arg(long, default_value_t = cb3a_rti::ServerLimits::default().frame_timeout.as_secs_f64())]
    pub frame_timeout: f64,
    /// Bytes of incomplete frames held across all connections.
    #[arg(long, default_value_t = cb3a_rti::ServerLimits::default().partial_frame_bytes)]
    pub partial_frame_bytes: usize,
    /// Address for HLA 4 Federate Protocol federates (docs/fedpro.md), beside the native
    /// port and in the same federations; `off` to not serve it. Default 127.0.0.1:15164,
    /// skipped with a warning when that port is taken (an explicit address must bind).
    #[arg(long, value_name = "ADDR")]
    pub fedpro: Option<String>,
    /// Serve TLS on both ports with this certificate chain (PEM, leaf first); clients use
    /// tls:// and fedpros:// with the signing CA as --tls-ca. Needs --tls-key.
    #[arg(long, value_name = "FILE", requires = "tls_key")]
    pub tls_cert: Option<std::path::PathBuf>,
    /// Private key (PEM) of --tls-cert.
    #[arg(long, value_name = "FILE", requires = "tls_cert")]
    pub tls_key: Option<std::path::PathBuf>,
    /// Keep every completed federation save as a file in this directory (created when
    /// missing), and offer the saves already there to `requestFederationRestore`
    /// (docs/save-restore.md). A damaged file there stops the server, naming it.
    #[arg(long, value_name = "DIR")]
    pub save_dir: Option<std::path::PathBuf>,
}

fn seconds(flag: &str, s: f64) -> Result<std::time::Duration, CliError> {
    std::time::Duration::try_from_secs_f64(s).map_err(|e| CliError::Other(format!("--{flag} {s}: {e}")))
}

#[derive(Debug, Subcommand)]
pub enum IpcCommand {
    /// Run a CMU-IPC-compatible central (routed mode unless --direct).
    Central {
        /// TCP port (CMU IPC's default is 1381).
        #[arg(long, short, default_value_t = cb3a_ipc::central::DEFAULT_PORT)]
        port: u16,
        /// Interface to bind. Loopback by default; 0.0.0.0 serves other machines.
        #[arg(long, default_value = "127.0.0.1")]
        bind: std::net::IpAddr,
        /// Direct mode, as the real `central -c`: each module listens on a port of its own
        /// and publishers send straight to their subscribers; central only tells them who
        /// listens where, and routes what a publisher cannot send directly (to a module
        /// that does not listen). Peers are reached by the host name each module reports,
        /// so across machines those names must resolve.
        #[arg(long)]
        direct: bool,
    },
}

pub fn run_rti(args: RtiArgs) -> Result<ExitCode, CliError> {
    let limits = cb3a_rti::ServerLimits {
        max_frame: args.max_frame,
        send_queue_bytes: args.send_queue_bytes,
        max_connections: args.max_connections,
        max_federates_per_federation: args.max_federates,
        idle_timeout: seconds("idle-timeout", args.idle_timeout)?,
        joined_idle_timeout: args
            .joined_idle_timeout
            .map(|s| seconds("joined-idle-timeout", s))
            .transpose()?,
        frame_timeout: seconds("frame-timeout", args.frame_timeout)?,
        partial_frame_bytes: args.partial_frame_bytes,
        ..Default::default()
    };
    let tls = match (&args.tls_cert, &args.tls_key) {
        (Some(cert), Some(key)) => {
            Some(cb3a_rti::ServerTls::from_pem_files(cert, key).map_err(|e| CliError::Other(e.to_string()))?)
        }
        _ => None,
    };
    let (native, fedpro_scheme) = if tls.is_some() { ("tls", "fedpros") } else { ("tcp", "fedpro") };
    // The Federate Protocol server keeps the same limits.
    let fedpro_config =
        cb3a_rti::fedpro::FedproConfig { limits: limits.clone(), tls: tls.clone(), ..Default::default() };
    let config = cb3a_rti::ServerConfig { limits, secret: args.secret, tls, ..Default::default() };
    let rti = match &args.save_dir {
        Some(dir) => {
            cb3a_rti::InProcessRti::with_save_dir(dir).map_err(|e| CliError::Other(e.to_string()))?
        }
        None => cb3a_rti::InProcessRti::new(),
    };
    let server = cb3a_rti::spawn_server_for(&args.listen, config, rti.clone())?;
    let fedpro = match args.fedpro.as_deref() {
        Some("off") => None,
        Some(addr) => Some(
            cb3a_rti::fedpro::spawn_fedpro_server(addr, fedpro_config, rti)
                .map_err(|e| CliError::Other(format!("the Federate Protocol listener on {addr}: {e}")))?,
        ),
        None => {
            let addr = format!("127.0.0.1:{}", cb3a_rti::fedpro::DEFAULT_PORT);
            match cb3a_rti::fedpro::spawn_fedpro_server(&addr, fedpro_config, rti) {
                Ok(f) => Some(f),
                Err(e) => {
                    eprintln!("warning: not serving the Federate Protocol: {e} (use --fedpro ADDR)");
                    None
                }
            }
        }
    };
    // The first stdout line is the bound address, so scripts can listen on port 0. Both
    // lines go out in one write, and a closed stdout is ignored: a reader that takes the
    // first line and hangs up must not stop the server (println! would panic on EPIPE).
    let mut banner = format!("cb3a RTI listening on {native}://{}\n", server.local_addr());
    if let Some(f) = &fedpro {
        banner.push_str(&format!("cb3a RTI Federate Protocol on {fedpro_scheme}://{}\n", f.local_addr()));
    }
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(banner.as_bytes()).and_then(|()| out.flush());
    drop(out);
    // The servers run on their own threads until the process is stopped, or until one
    // can no longer serve: then the process exits non-zero, never serving on without it.
    let (tx, stopped) = std::sync::mpsc::channel();
    let native_tx = tx.clone();
    std::thread::spawn(move || native_tx.send(("RTI", server.wait())));
    if let Some(f) = fedpro {
        std::thread::spawn(move || tx.send(("Federate Protocol", f.wait())));
    }
    match stopped.recv() {
        Ok((which, Err(e))) => Err(CliError::Other(format!("the {which} server stopped: {e}"))),
        Ok((which, Ok(()))) => Err(CliError::Other(format!("the {which} server stopped"))),
        Err(_) => Err(CliError::Other("the RTI servers stopped".into())),
    }
}

pub fn run_ipc(cmd: IpcCommand) -> Result<ExitCode, CliError> {
    match cmd {
        IpcCommand::Central { port, bind, direct } => {
            let config = cb3a_ipc::CentralConfig {
                addr: std::net::SocketAddr::new(bind, port),
                direct,
                ..Default::default()
            };
            let handle = cb3a_ipc::start_central(&config)
                .map_err(|e| CliError::Other(format!("central on {}: {e}", config.addr)))?;
            let mode = if direct { " (direct mode)" } else { "" };
            let unix = handle.unix_path().map(|p| format!(" and {}", p.display())).unwrap_or_default();
            eprintln!("cb3a IPC central listening on {}{unix}{mode}", handle.addr());
            handle.wait();
            Ok(ExitCode::SUCCESS)
        }
    }
}
