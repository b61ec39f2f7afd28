//! DDM benchmark: the cost of an update when subscribers filter by regions, beside the
//! same update without DDM, measured in one run (`cb3a bench rti-ddm`).
//!
//! One sender owns `objects` objects; `subscribers` federates subscribe to their one
//! attribute. In the DDM run every subscriber subscribes in `regions / subscribers`
//! regions on one dimension and every object updates in one region of its own, laid out
//! so that each update reaches about `overlap` of the subscribers. In the baseline run the
//! same federates subscribe plainly: every update reaches everyone. Both runs go through
//! the in-process RTI (no transport cost) and drain every receiver after each loop.

use std::fmt;
use std::time::{Duration, Instant};

use crate::ambassador::RtiAmbassador;
use crate::callback::Callback;
use crate::endpoint::Endpoint;
use crate::error::RtiError;
use crate::inproc::InProcessRti;
use crate::types::{
    AttributeHandle, DimensionHandle, FomModule, ObjectClassHandle, ObjectInstanceHandle, RangeBounds,
    RegionHandle,
};
use prost::bytes::Bytes;

/// What to run; the defaults take a few seconds.
#[derive(Debug, Clone)]
pub struct DdmBenchConfig {
    pub objects: usize,
    pub subscribers: usize,
    /// Subscription regions in all (split evenly over the subscribers).
    pub regions: usize,
    /// Loops of one update per object.
    pub loops: usize,
    pub payload: usize,
}

impl Default for DdmBenchConfig {
    fn default() -> Self {
        DdmBenchConfig { objects: 100, subscribers: 10, regions: 1_000, loops: 200, payload: 100 }
    }
}

/// One run's figures.
#[derive(Debug, Clone)]
pub struct DdmRun {
    pub label: &'static str,
    pub updates: u64,
    pub reflections: u64,
    pub seconds: f64,
}

impl DdmRun {
    pub fn ns_per_update(&self) -> f64 {
        self.seconds * 1e9 / (self.updates.max(1) as f64)
    }
}

#[derive(Debug, Clone)]
pub struct DdmReport {
    pub config: DdmBenchConfig,
    pub ddm: DdmRun,
    pub plain: DdmRun,
}

impl fmt::Display for DdmReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let c = &self.config;
        writeln!(
            f,
            "DDM: {} objects, {} subscribers, {} subscription regions, {} loops, {} B (in process)",
            c.objects, c.subscribers, c.regions, c.loops, c.payload
        )?;
        let possible = (c.objects * c.subscribers * c.loops) as f64;
        for r in [&self.ddm, &self.plain] {
            writeln!(
                f,
                "  {:<22} {:>9} updates {:>10} reflections ({:>5.1}% of possible) in {:>7.3} s = {:>9.0} ns/update",
                r.label,
                r.updates,
                r.reflections,
                100.0 * r.reflections as f64 / possible.max(1.0),
                r.seconds,
                r.ns_per_update()
            )?;
        }
        writeln!(
            f,
            "  cost per update with regions / without: {:.2}",
            self.ddm.ns_per_update() / self.plain.ns_per_update().max(1e-9)
        )?;
        writeln!(
            f,
            "  reproduce: cb3a bench rti-ddm --objects {} --subscribers {} --regions {} --loops {}",
            c.objects, c.subscribers, c.regions, c.loops
        )
    }
}

/// One dimension `X` of upper bound 1,000,000; `Thing.v` is updated along it.
const DDM_FOM: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<objectModel xmlns="http://standards.ieee.org/IEEE1516-2010">
  <modelIdentification><name>ddm-bench</name><type>FOM</type><version>1</version></modelIdentification>
  <objects><objectClass><name>HLAobjectRoot</name>
    <objectClass><name>Thing</name><sharing>PublishSubscribe</sharing>
      <attribute><name>v</name><dataType>HLAopaqueData</dataType><updateType>Conditional</updateType><updateCondition>NA</updateCondition><ownership>NoTransfer</ownership><sharing>PublishSubscribe</sharing><dimensions><dimension>X</dimension></dimensions><transportation>HLAbestEffort</transportation><order>Receive</order></attribute>
    </objectClass>
  </objectClass></objects>
  <dimensions><dimension><name>X</name><dataType>HLAinteger32BE</dataType><upperBound>1000000</upperBound><normalization>linear (x, 0, 1000000)</normalization><value>[0..1000000)</value></dimension></dimensions>
</objectModel>
"#;

const SPAN: u64 = 1_000_000;

struct Setup {
    sender: RtiAmbassador,
    receivers: Vec<RtiAmbassador>,
    objects: Vec<ObjectInstanceHandle>,
    attr: AttributeHandle,
}

fn region(
    rti: &mut RtiAmbassador,
    x: DimensionHandle,
    lower: u64,
    upper: u64,
) -> Result<RegionHandle, RtiError> {
    let r = rti.create_region(&[x])?;
    rti.set_range_bounds(r, x, RangeBounds::new(lower, upper.min(SPAN)))?;
    rti.commit_region_modifications(&[r])?;
    Ok(r)
}

fn setup(cfg: &DdmBenchConfig, with_regions: bool) -> Result<Setup, RtiError> {
    let ep = Endpoint::in_process(&InProcessRti::new());
    let mut sender = RtiAmbassador::connect(&ep)?;
    sender.create_federation_execution("ddm-bench", &[FomModule::new("ddm-bench.xml", DDM_FOM)])?;
    sender.join_federation_execution("sender", "bench", "ddm-bench")?;
    let class: ObjectClassHandle = sender.get_object_class_handle("Thing")?;
    let attr = sender.get_attribute_handle(class, "v")?;
    let x = sender.get_dimension_handle("X")?;
    sender.publish_object_class_attributes(class, &[attr])?;
    let subscribers = cfg.subscribers.max(1);
    let per = (cfg.regions / subscribers).max(1);
    // Subscriber i's regions are narrow slices spread over the whole dimension, offset by
    // i, so that different subscribers see different objects.
    let slice = SPAN / (per as u64 * subscribers as u64).max(1);
    let mut receivers = Vec::with_capacity(subscribers);
    for i in 0..subscribers {
        let mut r = RtiAmbassador::connect(&ep)?;
        r.join_federation_execution(&format!("sub{i}"), "bench", "ddm-bench")?;
        if with_regions {
            let mut regions = Vec::with_capacity(per);
            for k in 0..per {
                let lower = (k * subscribers + i) as u64 * slice;
                regions.push(region(&mut r, x, lower, lower + slice)?);
            }
            r.subscribe_object_class_attributes_with_regions(class, vec![(vec![attr], regions)])?;
        } else {
            r.subscribe_object_class_attributes(class, &[attr])?;
        }
        receivers.push(r);
    }
    // Object j updates in a region as wide as a few subscriber slices.
    let width = slice * (subscribers as u64 / 2).max(1);
    let mut objects = Vec::with_capacity(cfg.objects);
    for j in 0..cfg.objects {
        let o = sender.register_object_instance(class)?;
        if with_regions {
            let lower = (j as u64 * 7_919 * slice) % SPAN;
            let u = region(&mut sender, x, lower, lower + width)?;
            sender.associate_regions_for_updates(o, vec![(vec![attr], vec![u])])?;
        }
        objects.push(o);
    }
    for r in &mut receivers {
        r.evoke_callbacks(Duration::ZERO, |_| {})?;
    }
    Ok(Setup { sender, receivers, objects, attr })
}

fn measure(cfg: &DdmBenchConfig, with_regions: bool, label: &'static str) -> Result<DdmRun, RtiError> {
    let mut s = setup(cfg, with_regions)?;
    let payload = Bytes::from(vec![0x5Au8; cfg.payload]);
    let mut run = |loops: usize| -> Result<u64, RtiError> {
        let mut got = 0u64;
        for _ in 0..loops {
            for &o in &s.objects {
                s.sender.update_attribute_values(o, vec![(s.attr, payload.clone())], b"", None)?;
            }
            for r in &mut s.receivers {
                r.evoke_callbacks(Duration::ZERO, |cb| {
                    got += u64::from(matches!(cb, Callback::ReflectAttributeValues { .. }))
                })?;
            }
        }
        Ok(got)
    };
    run((cfg.loops / 10).max(1))?;
    let start = Instant::now();
    let reflections = run(cfg.loops)?;
    let seconds = start.elapsed().as_secs_f64();
    Ok(DdmRun { label, updates: (cfg.loops * cfg.objects) as u64, reflections, seconds })
}

/// Runs the DDM and the plain variant back to back.
pub fn run_ddm(cfg: &DdmBenchConfig) -> Result<DdmReport, RtiError> {
    let ddm = measure(cfg, true, "with regions (DDM)")?;
    let plain = measure(cfg, false, "without regions")?;
    Ok(DdmReport { config: cfg.clone(), ddm, plain })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regions_filter_and_the_plain_run_reaches_everyone() {
        let cfg = DdmBenchConfig { objects: 8, subscribers: 4, regions: 40, loops: 3, payload: 8 };
        let report = run_ddm(&cfg).unwrap();
        let possible = (cfg.objects * cfg.subscribers * cfg.loops) as u64;
        assert_eq!(report.plain.reflections, possible);
        assert!(report.ddm.reflections > 0, "{report}");
        assert!(report.ddm.reflections < possible, "{report}");
        assert!(report.to_string().contains("cost per update with regions / without"));
    }
}
