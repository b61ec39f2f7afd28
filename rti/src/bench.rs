//! hperf-style benchmarks (after Portico's hperf): throughput of N objects × updates per
//! loop with 100 B and 1 KB payloads, and ping/ack round trips; in-process and over
//! loopback TCP (the native protocol and the HLA 4 Federate Protocol), next to a raw TCP
//! ping-pong measured in the same run as the floor.
//! Wall-clock time is read here, in a driver, never in the core.

pub mod ddm;
mod floors;
pub mod load;

use std::fmt;
use std::sync::Arc;
use std::time::{Duration, Instant};

use cb3a_fom::{Attribute, Dialect, InteractionClass, ObjectClass, ObjectModel, Order, Parameter};
use prost::bytes::Bytes;

use crate::ambassador::RtiAmbassador;
use crate::callback::Callback;
use crate::endpoint::Endpoint;
use crate::error::RtiError;
use crate::fedpro::{FedproConfig, FedproServer, spawn_fedpro_server};
use crate::inproc::InProcessRti;
use crate::server::{ServerConfig, ServerHandle, spawn_server_for};
use crate::types::{
    AttributeHandle, FederationOptions, InteractionClassHandle, ObjectInstanceHandle, ParameterHandle,
};

/// What to run. The defaults finish in a few seconds on a 2-core machine.
#[derive(Debug, Clone)]
pub struct BenchConfig {
    /// Objects updated per loop.
    pub objects: usize,
    /// Loops in the in-process throughput run.
    pub loops: usize,
    /// Loops in the TCP throughput run.
    pub tcp_loops: usize,
    /// Payload sizes in bytes.
    pub payloads: Vec<usize>,
    /// Round trips per latency run.
    pub pings: usize,
    pub in_process: bool,
    pub tcp: bool,
    /// Also the same TCP runs over the Federate Protocol (`fedpro://`), beside native.
    pub fedpro: bool,
}

impl Default for BenchConfig {
    fn default() -> Self {
        BenchConfig {
            objects: 100,
            loops: 2_000,
            tcp_loops: 2_000,
            payloads: vec![100, 1024],
            pings: 2_000,
            in_process: true,
            tcp: true,
            fedpro: true,
        }
    }
}

/// One throughput measurement.
#[derive(Debug, Clone)]
pub struct Throughput {
    pub transport: &'static str,
    pub payload: usize,
    pub reflections: u64,
    pub seconds: f64,
}

impl Throughput {
    pub fn per_second(&self) -> f64 {
        self.reflections as f64 / self.seconds.max(1e-12)
    }
}

/// One round-trip measurement, in microseconds.
#[derive(Debug, Clone)]
pub struct Latency {
    pub transport: &'static str,
    pub samples: usize,
    pub median_us: f64,
    pub p99_us: f64,
}

/// Everything measured by [`run_hperf`].
#[derive(Debug, Clone, Default)]
pub struct BenchReport {
    pub throughput: Vec<Throughput>,
    /// Floors of the same run, per payload: a bare in-memory queue of the same payloads
    /// (`transport` "raw queue") and a raw loopback TCP stream of length-prefixed messages
    /// ("raw tcp"). Each RTI row is printed as a fraction of its floor.
    pub floors: Vec<Throughput>,
    pub latency: Vec<Latency>,
    /// The raw TCP ping-pong of the same run: the floor for the RTI's TCP round trip.
    pub raw_tcp: Option<Latency>,
    /// The same ping-pong through a relay thread pair that only copies bytes: what any
    /// federate -> server -> federate design pays in hops alone (four one-way TCP hops
    /// instead of two), before doing any RTI work. Context for the raw TCP ratio.
    pub raw_relay: Option<Latency>,
}

impl fmt::Display for BenchReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "throughput (reflections received per second; floors measured in the same run)")?;
        for t in self.throughput.iter().chain(&self.floors) {
            write!(
                f,
                "  {:<10} {:>5} B  {:>10} messages in {:>8.3} s = {:>12.0} /s",
                t.transport,
                t.payload,
                t.reflections,
                t.seconds,
                t.per_second()
            )?;
            let floor_name = if matches!(t.transport, "tcp" | "fedpro") { "raw tcp" } else { "raw queue" };
            let floor = self.floors.iter().find(|x| x.transport == floor_name && x.payload == t.payload);
            if let Some(fl) = floor.filter(|_| !t.transport.starts_with("raw")) {
                write!(f, "  = {:.3} of {floor_name}", t.per_second() / fl.per_second().max(1e-9))?;
            }
            let native = self.throughput.iter().find(|x| x.transport == "tcp" && x.payload == t.payload);
            if let Some(n) = native.filter(|_| t.transport == "fedpro") {
                write!(f, "  = {:.3} of native tcp", t.per_second() / n.per_second().max(1e-9))?;
            }
            writeln!(f)?;
        }
        writeln!(f, "round trip (ping/ack)")?;
        let floor = self.raw_tcp.as_ref().map(|r| r.median_us);
        let relay = self.raw_relay.as_ref().map(|r| r.median_us);
        for l in self.latency.iter().chain(&self.raw_tcp).chain(&self.raw_relay) {
            write!(
                f,
                "  {:<10} median {:>8.1} us  p99 {:>8.1} us  ({} samples)",
                l.transport, l.median_us, l.p99_us, l.samples
            )?;
            if let Some(fl) = floor.filter(|_| matches!(l.transport, "tcp" | "fedpro" | "raw relay")) {
                write!(f, "  = {:.2} x raw TCP", l.median_us / fl.max(1e-9))?;
            }
            if let Some(r) = relay.filter(|_| matches!(l.transport, "tcp" | "fedpro")) {
                write!(f, " = {:.2} x raw relay", l.median_us / r.max(1e-9))?;
            }
            let native = self.latency.iter().find(|x| x.transport == "tcp").map(|n| n.median_us);
            if let Some(n) = native.filter(|_| l.transport == "fedpro") {
                write!(f, " = {:.2} x native tcp", l.median_us / n.max(1e-9))?;
            }
            writeln!(f)?;
        }
        Ok(())
    }
}

fn attribute(name: &str) -> Attribute {
    Attribute {
        name: name.into(),
        datatype: "HLAopaqueData".into(),
        update_type: Default::default(),
        update_condition: String::new(),
        ownership: String::new(),
        sharing: Default::default(),
        transportation: "HLAbestEffort".into(),
        order: Order::Receive,
        dimensions: Vec::new(),
        semantics: String::new(),
        location: Default::default(),
    }
}

fn interaction(name: &str, parent: Option<usize>, params: &[&str]) -> InteractionClass {
    let qualified = if parent.is_some() { format!("HLAinteractionRoot.{name}") } else { name.to_string() };
    InteractionClass {
        name: name.into(),
        qualified_name: qualified,
        parent,
        sharing: Default::default(),
        transportation: "HLAreliable".into(),
        order: Order::Receive,
        dimensions: Vec::new(),
        semantics: String::new(),
        parameters: params
            .iter()
            .map(|p| Parameter {
                name: (*p).into(),
                datatype: "HLAopaqueData".into(),
                semantics: String::new(),
                location: Default::default(),
            })
            .collect(),
        location: Default::default(),
    }
}

/// The hperf FOM: `TestObject(payload)`, `Ping(payload)`, `Ack(payload)`.
pub fn hperf_model() -> Arc<ObjectModel> {
    let mut m = ObjectModel::empty(Dialect::Ieee1516_2010);
    for (name, qualified, parent, attrs) in [
        ("HLAobjectRoot", "HLAobjectRoot", None, vec![]),
        ("TestObject", "HLAobjectRoot.TestObject", Some(0), vec![attribute("payload")]),
    ] {
        m.object_classes.push(ObjectClass {
            name: name.into(),
            qualified_name: qualified.into(),
            parent,
            sharing: Default::default(),
            semantics: String::new(),
            attributes: attrs,
            location: Default::default(),
        });
    }
    m.interaction_classes.push(interaction("HLAinteractionRoot", None, &[]));
    m.interaction_classes.push(interaction("Ping", Some(0), &["payload"]));
    m.interaction_classes.push(interaction("Ack", Some(0), &["payload"]));
    Arc::new(m)
}

struct Roles {
    sender: RtiAmbassador,
    receiver: RtiAmbassador,
    objects: Vec<ObjectInstanceHandle>,
    attr: AttributeHandle,
    ping: InteractionClassHandle,
    ack: InteractionClassHandle,
    param: ParameterHandle,
    ack_param: ParameterHandle,
}

fn setup(local: &Endpoint, remote: &Endpoint, federation: &str, objects: usize) -> Result<Roles, RtiError> {
    let mut admin = RtiAmbassador::connect(local)?;
    admin.create_federation_execution_with_model(federation, hperf_model(), FederationOptions::default())?;
    let mut sender = RtiAmbassador::connect(remote)?;
    sender.join_federation_execution("sender", "hperf", federation)?;
    let mut receiver = RtiAmbassador::connect(remote)?;
    receiver.join_federation_execution("receiver", "hperf", federation)?;
    let class = sender.get_object_class_handle("TestObject")?;
    let attr = sender.get_attribute_handle(class, "payload")?;
    let ping = sender.get_interaction_class_handle("Ping")?;
    let ack = sender.get_interaction_class_handle("Ack")?;
    let param = sender.get_parameter_handle(ping, "payload")?;
    let ack_param = sender.get_parameter_handle(ack, "payload")?;
    sender.publish_object_class_attributes(class, &[attr])?;
    sender.publish_interaction_class(ping)?;
    sender.subscribe_interaction_class(ack)?;
    receiver.subscribe_object_class_attributes(class, &[attr])?;
    receiver.subscribe_interaction_class(ping)?;
    receiver.publish_interaction_class(ack)?;
    let objects =
        (0..objects).map(|_| sender.register_object_instance(class)).collect::<Result<Vec<_>, _>>()?;
    // Drain the discoveries so the measured loop sees reflections only.
    let mut discovered = 0;
    let deadline = Instant::now() + Duration::from_secs(10);
    while discovered < objects.len() && Instant::now() < deadline {
        receiver.evoke_callbacks(Duration::from_millis(10), |cb| {
            if matches!(cb, Callback::DiscoverObjectInstance { .. }) {
                discovered += 1;
            }
        })?;
    }
    Ok(Roles { sender, receiver, objects, attr, ping, ack, param, ack_param })
}

/// Untimed loops run before an in-memory measurement (RTI and floor alike), so that a
/// row's figure does not include one-off costs: first-touch page faults, queue growth,
/// cold caches. The timed loops then measure the steady state that a long mission sees.
fn warm_up_loops(cfg: &BenchConfig) -> usize {
    (cfg.loops / 10).max(1)
}

fn count_reflections(cb: &Callback) -> u64 {
    u64::from(matches!(cb, Callback::ReflectAttributeValues { .. }))
}

fn inproc_throughput(cfg: &BenchConfig, payload: usize) -> Result<Throughput, RtiError> {
    let ep = Endpoint::in_process(&InProcessRti::new());
    let mut r = setup(&ep, &ep, "hperf", cfg.objects)?;
    let bytes = Bytes::from(vec![0xA5u8; payload]);
    let mut run = |loops: usize| -> Result<u64, RtiError> {
        let mut got = 0u64;
        for _ in 0..loops {
            for &o in &r.objects {
                r.sender.update_attribute_values(o, vec![(r.attr, bytes.clone())], b"", None)?;
            }
            r.receiver.evoke_callbacks(Duration::ZERO, |cb| got += count_reflections(&cb))?;
        }
        Ok(got)
    };
    run(warm_up_loops(cfg))?;
    let start = Instant::now();
    let got = run(cfg.loops)?;
    let seconds = start.elapsed().as_secs_f64();
    Ok(Throughput { transport: "in-process", payload, reflections: got, seconds })
}

/// Which TCP protocol a remote run speaks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Wire {
    Native,
    Fedpro,
}

impl Wire {
    fn name(self) -> &'static str {
        match self {
            Wire::Native => "tcp",
            Wire::Fedpro => "fedpro",
        }
    }
}

/// A server of either protocol, kept alive for the run (dropping it stops it).
enum Served {
    Native { _server: ServerHandle },
    Fedpro { _server: FedproServer },
}

fn serve(wire: Wire, rti: &InProcessRti) -> Result<(Served, Endpoint), RtiError> {
    Ok(match wire {
        Wire::Native => {
            let s = spawn_server_for("127.0.0.1:0", ServerConfig::default(), rti.clone())?;
            let ep = s.endpoint();
            (Served::Native { _server: s }, ep)
        }
        Wire::Fedpro => {
            let s = spawn_fedpro_server("127.0.0.1:0", FedproConfig::default(), rti.clone())?;
            let ep = Endpoint::Fedpro(s.local_addr().to_string());
            (Served::Fedpro { _server: s }, ep)
        }
    })
}

fn tcp_throughput(cfg: &BenchConfig, payload: usize, wire: Wire) -> Result<Throughput, RtiError> {
    let rti = InProcessRti::new();
    let (_server, endpoint) = serve(wire, &rti)?;
    let r = setup(&Endpoint::in_process(&rti), &endpoint, "hperf", cfg.objects)?;
    let Roles { mut sender, mut receiver, objects, attr, .. } = r;
    let expected = (cfg.tcp_loops * objects.len()) as u64;
    let counter = std::thread::spawn(move || -> Result<(u64, Instant), RtiError> {
        let mut got = 0u64;
        let deadline = Instant::now() + Duration::from_secs(60);
        while got < expected && Instant::now() < deadline {
            receiver.evoke_callbacks(Duration::from_millis(50), |cb| got += count_reflections(&cb))?;
        }
        Ok((got, Instant::now()))
    });
    let bytes = Bytes::from(vec![0xA5u8; payload]);
    let start = Instant::now();
    for _ in 0..cfg.tcp_loops {
        for &o in &objects {
            sender.update_attribute_values(o, vec![(attr, bytes.clone())], b"", None)?;
        }
        sender.flush()?;
    }
    let (got, end) =
        counter.join().map_err(|_| RtiError::RTIinternalError("receiver thread panicked".into()))??;
    let seconds = end.duration_since(start).as_secs_f64();
    drop(sender);
    Ok(Throughput { transport: wire.name(), payload, reflections: got, seconds })
}

fn stats(transport: &'static str, mut us: Vec<f64>) -> Latency {
    us.sort_by(f64::total_cmp);
    let at = |q: f64| us.get(((us.len() as f64 - 1.0) * q).round() as usize).copied().unwrap_or(0.0);
    Latency { transport, samples: us.len(), median_us: at(0.5), p99_us: at(0.99) }
}

fn is_ack(cb: &Callback, ack: InteractionClassHandle) -> bool {
    matches!(cb, Callback::ReceiveInteraction { class, .. } if *class == ack)
}

fn inproc_latency(cfg: &BenchConfig) -> Result<Latency, RtiError> {
    let ep = Endpoint::in_process(&InProcessRti::new());
    let mut r = setup(&ep, &ep, "hperf-lat", 1)?;
    let payload = Bytes::from(vec![1u8; 100]);
    let mut samples = Vec::with_capacity(cfg.pings);
    for _ in 0..cfg.pings {
        let t0 = Instant::now();
        r.sender.send_interaction(r.ping, vec![(r.param, payload.clone())], b"", None)?;
        let mut pings = Vec::new();
        r.receiver.evoke_callbacks(Duration::ZERO, |cb| pings.push(cb))?;
        for _ in pings {
            r.receiver.send_interaction(r.ack, vec![(r.ack_param, payload.clone())], b"", None)?;
        }
        let mut acked = false;
        r.sender.evoke_callbacks(Duration::ZERO, |cb| acked |= is_ack(&cb, r.ack))?;
        if acked {
            samples.push(t0.elapsed().as_secs_f64() * 1e6);
        }
    }
    Ok(stats("in-process", samples))
}

fn tcp_latency(cfg: &BenchConfig, wire: Wire) -> Result<Latency, RtiError> {
    let rti = InProcessRti::new();
    let (_server, endpoint) = serve(wire, &rti)?;
    let r = setup(&Endpoint::in_process(&rti), &endpoint, "hperf-lat", 1)?;
    let Roles { mut sender, mut receiver, ping, ack, param, ack_param, .. } = r;
    let pings = cfg.pings;
    let echo = std::thread::spawn(move || -> Result<(), RtiError> {
        let mut seen = 0;
        let deadline = Instant::now() + Duration::from_secs(60);
        while seen < pings && Instant::now() < deadline {
            let mut got = Vec::new();
            receiver.evoke_callbacks(Duration::from_millis(100), |cb| {
                if let Callback::ReceiveInteraction { parameters, .. } = cb {
                    got.push(parameters.into_iter().map(|(_, v)| (ack_param, v)).collect::<Vec<_>>());
                }
            })?;
            for p in got {
                seen += 1;
                receiver.send_interaction(ack, p, b"", None)?;
            }
            receiver.flush()?;
        }
        Ok(())
    });
    let payload = Bytes::from(vec![1u8; 100]);
    let mut samples = Vec::with_capacity(pings);
    for _ in 0..pings {
        let t0 = Instant::now();
        sender.send_interaction(ping, vec![(param, payload.clone())], b"", None)?;
        sender.flush()?;
        let got = sender.wait_for(Duration::from_secs(5), |cb| is_ack(cb, ack), |_| {})?;
        if got.is_some() {
            samples.push(t0.elapsed().as_secs_f64() * 1e6);
        }
    }
    echo.join().map_err(|_| RtiError::RTIinternalError("echo thread panicked".into()))??;
    Ok(stats(wire.name(), samples))
}

/// Runs the configured measurements (what `cb3a bench rti` prints).
pub fn run_hperf(cfg: &BenchConfig) -> Result<BenchReport, RtiError> {
    let mut report = BenchReport::default();
    if cfg.in_process {
        for &p in &cfg.payloads {
            report.throughput.push(inproc_throughput(cfg, p)?);
            report.floors.push(floors::raw_queue_throughput(cfg, p));
        }
        report.latency.push(inproc_latency(cfg)?);
    }
    if cfg.tcp {
        for &p in &cfg.payloads {
            report.throughput.push(tcp_throughput(cfg, p, Wire::Native)?);
            if cfg.fedpro {
                report.throughput.push(tcp_throughput(cfg, p, Wire::Fedpro)?);
            }
            report.floors.push(floors::raw_tcp_throughput(cfg, p)?);
        }
        report.raw_tcp = Some(floors::raw_tcp_latency(cfg)?);
        report.latency.push(tcp_latency(cfg, Wire::Native)?);
        if cfg.fedpro {
            report.latency.push(tcp_latency(cfg, Wire::Fedpro)?);
        }
        report.raw_relay = Some(floors::raw_relay_latency(cfg)?);
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tiny_run_counts_every_reflection() {
        let cfg = BenchConfig {
            objects: 3,
            loops: 5,
            tcp_loops: 4,
            payloads: vec![10],
            pings: 5,
            ..Default::default()
        };
        let r = run_hperf(&cfg).unwrap();
        assert_eq!(r.throughput[0].reflections, 15);
        assert_eq!(r.throughput[1].reflections, 12);
        assert_eq!((r.throughput[2].transport, r.throughput[2].reflections), ("fedpro", 12));
        assert_eq!(
            r.latency.iter().map(|l| l.transport).collect::<Vec<_>>(),
            ["in-process", "tcp", "fedpro"]
        );
        assert!(r.latency.iter().all(|l| l.samples == 5));
        assert_eq!(r.raw_tcp.as_ref().map(|l| l.samples), Some(5));
        assert_eq!(r.raw_relay.as_ref().map(|l| l.samples), Some(5));
        let text = r.to_string();
        assert!(text.contains("x raw TCP") && text.contains("x raw relay"), "{text}");
        assert!(text.contains("of raw tcp") && text.contains("of raw queue"), "{text}");
        assert!(text.contains("of native tcp") && text.contains("x native tcp"), "{text}");
        assert_eq!(r.floors.len(), 2);
        assert!(r.floors.iter().all(|f| f.reflections > 0));
    }
}
