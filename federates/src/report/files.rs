//! Trajectory (CSV and JSON lines) and message-trace writers.

use std::io::{self, BufWriter, Write};
use std::path::Path;

use super::{Recorder, ReportError, Sample, TraceEntry};

/// The columns of `trajectory.csv`, in order; the JSON lines use the same names.
pub const TRAJECTORY_COLUMNS: &[&str] = &[
    "time",
    "latitude",
    "longitude",
    "altitude",
    "east",
    "north",
    "up",
    "terrain",
    "heading",
    "bank",
    "pitch",
    "airspeed",
    "ground_speed",
    "climb_rate",
    "fuel",
    "phase",
    "sbed_state",
    "autopilot_mode",
    "target",
    "cross_track",
];

/// Every sample at least `period` seconds after the last one kept (the first and the last
/// sample are always kept, so the file shows where the flight ended).
pub(crate) fn decimate(samples: &[Sample], period: f64) -> Vec<&Sample> {
    let mut kept: Vec<&Sample> = Vec::new();
    for s in samples {
        if kept.last().is_none_or(|k| s.time - k.time >= period - 1e-9) {
            kept.push(s);
        }
    }
    if let (Some(last), Some(k)) = (samples.last(), kept.last())
        && !std::ptr::eq(last, *k)
    {
        kept.push(last);
    }
    kept
}

pub(crate) fn write_file(
    path: &Path,
    body: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), ReportError> {
    let file = std::fs::File::create(path).map_err(|e| ReportError::io(path, e))?;
    let mut w = BufWriter::new(file);
    body(&mut w).and_then(|()| w.flush()).map_err(|e| ReportError::io(path, e))
}

fn opt<T: std::fmt::Display>(v: Option<T>) -> String {
    v.map(|v| v.to_string()).unwrap_or_default()
}

/// `trajectory.csv`: a header of [`TRAJECTORY_COLUMNS`], then one line per sample.
pub fn write_trajectory_csv(w: &mut dyn Write, rec: &Recorder, samples: &[&Sample]) -> io::Result<()> {
    writeln!(w, "{}", TRAJECTORY_COLUMNS.join(","))?;
    for s in samples {
        let state = rec.state_names().get(s.state).map(String::as_str).unwrap_or("");
        writeln!(
            w,
            "{:.3},{:.8},{:.8},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.4},{},{},{},{},{}",
            s.time,
            s.latitude,
            s.longitude,
            s.altitude,
            s.east,
            s.north,
            s.up,
            s.terrain,
            s.heading,
            s.bank,
            s.pitch,
            s.airspeed,
            s.ground_speed,
            s.climb_rate,
            s.fuel,
            s.phase,
            state,
            s.mode,
            opt(s.target),
            opt(s.cross_track.map(|x| format!("{x:.3}"))),
        )?;
    }
    Ok(())
}

/// `trajectory.jsonl`: one JSON object per sample, keys as [`TRAJECTORY_COLUMNS`].
pub fn write_trajectory_jsonl(w: &mut dyn Write, rec: &Recorder, samples: &[&Sample]) -> io::Result<()> {
    for s in samples {
        let state = rec.state_names().get(s.state).map(String::as_str).unwrap_or("");
        let line = serde_json::json!({
            "time": s.time, "latitude": s.latitude, "longitude": s.longitude, "altitude": s.altitude,
            "east": s.east, "north": s.north, "up": s.up, "terrain": s.terrain,
            "heading": s.heading, "bank": s.bank, "pitch": s.pitch,
            "airspeed": s.airspeed, "ground_speed": s.ground_speed, "climb_rate": s.climb_rate,
            "fuel": s.fuel, "phase": s.phase, "sbed_state": state, "autopilot_mode": s.mode,
            "target": s.target, "cross_track": s.cross_track,
        });
        writeln!(w, "{line}")?;
    }
    Ok(())
}

/// `messages.jsonl`: every publication and delivery in order, with the content of
/// interactions.
pub fn write_trace(w: &mut dyn Write, trace: &[TraceEntry]) -> io::Result<()> {
    for e in trace {
        let line = serde_json::json!({
            "time": e.time.as_secs_f64(),
            "event": if e.published { "publish" } else { "deliver" },
            "component": e.component,
            "kind": e.kind,
            "content": e.content,
        });
        writeln!(w, "{line}")?;
    }
    Ok(())
}
