//! The recording file: a header (JSON), every message event in a compact binary form, and a
//! trailer (JSON) with the end of the run and its state log.
//!
//! ```text
//! "CB3AREC1"  u32 LE header length  header JSON
//! events:  tag u8 = 1 delivery | 2 publication | 3 end of step | 0 end of events
//!          1, 2: varint time µs, u8 component, u8 kind, u8 value count,
//!                per value: u8 field index, varint length, bytes
//!          3:    varint time µs
//! u32 LE trailer length  trailer JSON
//! ```
//! Every read is bounds-checked: a truncated or corrupt file is an error naming the byte
//! offset, never a panic, and no length read from the file allocates more than it holds.

use serde::{Deserialize, Serialize};

use crate::component::SimTime;
use crate::messages::{Message, MessageKind};

pub(super) const MAGIC: &[u8; 8] = b"CB3AREC1";

/// What the run was: enough to build its components again.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// The scenario file's path when recorded (relative paths in it resolve against it).
    pub scenario_path: String,
    pub scenario_text: String,
    /// The seed the run used (after any `--seed`).
    pub seed: u64,
    /// Step length (µs).
    pub step_us: i64,
    /// Component names in build order; events index this list.
    pub components: Vec<String>,
}

/// How the run ended, and its state log.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trailer {
    pub end_time_us: i64,
    /// The outcome as `cb3a run` prints it, if there was one.
    pub outcome: Option<String>,
    pub log: Vec<LoggedLine>,
}

/// One state-log line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LoggedLine {
    pub time_us: i64,
    pub source: String,
    pub text: String,
    pub json: Option<String>,
}

/// One recorded event.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// `msg` delivered to component `to` at the start of the step at `time`.
    Delivered { time: SimTime, to: usize, msg: Message },
    /// `msg` published by component `from` in the step at `time`.
    Published { time: SimTime, from: usize, msg: Message },
    /// Every component has done the step at `time`.
    StepDone { time: SimTime },
}

/// A recording that cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FormatError {
    #[error("not a cb3a recording (no CB3AREC1 magic)")]
    Magic,
    #[error("byte {offset}: truncated: {what}")]
    Truncated { offset: usize, what: &'static str },
    #[error("byte {offset}: {what}")]
    Corrupt { offset: usize, what: String },
    #[error("{0}: {1}")]
    Json(&'static str, String),
}

fn kind_index(kind: MessageKind) -> u8 {
    MessageKind::ALL.iter().position(|k| *k == kind).map_or(u8::MAX, |i| i as u8)
}

fn put_varint(out: &mut Vec<u8>, mut v: u64) {
    while v >= 0x80 {
        out.push((v as u8) | 0x80);
        v >>= 7;
    }
    out.push(v as u8);
}

/// Appends one message event; `scratch` is reused between calls.
pub(super) fn put_message(
    out: &mut Vec<u8>,
    tag: u8,
    time: SimTime,
    component: usize,
    msg: &Message,
    scratch: &mut Vec<(usize, Vec<u8>)>,
) {
    out.push(tag);
    put_varint(out, time.micros().max(0) as u64);
    out.push(component.min(u8::MAX as usize) as u8);
    out.push(kind_index(msg.kind()));
    scratch.clear();
    msg.encode(scratch);
    out.push(scratch.len().min(u8::MAX as usize) as u8);
    for (index, bytes) in scratch.iter().take(u8::MAX as usize) {
        out.push((*index).min(u8::MAX as usize) as u8);
        put_varint(out, bytes.len() as u64);
        out.extend_from_slice(bytes);
    }
}

pub(super) fn put_step_done(out: &mut Vec<u8>, time: SimTime) {
    out.push(3);
    put_varint(out, time.micros().max(0) as u64);
}

pub(super) fn put_json<T: Serialize>(out: &mut Vec<u8>, value: &T) -> Result<(), FormatError> {
    let text = serde_json::to_vec(value).map_err(|e| FormatError::Json("encode", e.to_string()))?;
    let len = u32::try_from(text.len()).map_err(|_| FormatError::Json("encode", "over 4 GiB".into()))?;
    out.extend_from_slice(&len.to_le_bytes());
    out.extend_from_slice(&text);
    Ok(())
}

/// A cursor over a recording's bytes.
pub(super) struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    pub(super) fn new(bytes: &'a [u8]) -> Result<Self, FormatError> {
        if bytes.get(..MAGIC.len()) != Some(&MAGIC[..]) {
            return Err(FormatError::Magic);
        }
        Ok(Reader { bytes, at: MAGIC.len() })
    }

    pub(super) fn position(&self) -> usize {
        self.at
    }

    pub(super) fn seek(&mut self, at: usize) {
        self.at = at.min(self.bytes.len());
    }

    fn take(&mut self, n: usize, what: &'static str) -> Result<&'a [u8], FormatError> {
        let end = self.at.checked_add(n).filter(|e| *e <= self.bytes.len());
        let Some(end) = end else { return Err(FormatError::Truncated { offset: self.at, what }) };
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }

    fn byte(&mut self, what: &'static str) -> Result<u8, FormatError> {
        Ok(self.take(1, what)?[0])
    }

    fn varint(&mut self, what: &'static str) -> Result<u64, FormatError> {
        let mut v: u64 = 0;
        for shift in (0..64).step_by(7) {
            let b = self.byte(what)?;
            v |= u64::from(b & 0x7f) << shift;
            if b & 0x80 == 0 {
                return Ok(v);
            }
        }
        Err(FormatError::Corrupt { offset: self.at, what: format!("{what}: varint longer than 64 bits") })
    }

    pub(super) fn json<T: for<'de> Deserialize<'de>>(
        &mut self,
        what: &'static str,
    ) -> Result<T, FormatError> {
        let len = u32::from_le_bytes(self.take(4, what)?.try_into().unwrap_or([0; 4])) as usize;
        let text = self.take(len, what)?;
        serde_json::from_slice(text).map_err(|e| FormatError::Json(what, e.to_string()))
    }

    /// The next event, or `None` at the end-of-events tag.
    pub(super) fn event(&mut self, components: usize) -> Result<Option<Event>, FormatError> {
        let start = self.at;
        let tag = self.byte("event tag")?;
        let time = |v: u64| SimTime(i64::try_from(v).unwrap_or(i64::MAX));
        match tag {
            0 => Ok(None),
            3 => Ok(Some(Event::StepDone { time: time(self.varint("step time")?) })),
            1 | 2 => {
                let t = time(self.varint("event time")?);
                let component = self.byte("component")? as usize;
                if component >= components {
                    return Err(FormatError::Corrupt {
                        offset: start,
                        what: format!("component {component}"),
                    });
                }
                let k = self.byte("kind")? as usize;
                let kind = *MessageKind::ALL.get(k).ok_or_else(|| FormatError::Corrupt {
                    offset: start,
                    what: format!("message kind {k}"),
                })?;
                let count = self.byte("value count")?;
                let mut values = Vec::with_capacity(count as usize);
                for _ in 0..count {
                    let index = self.byte("field index")? as usize;
                    let len = usize::try_from(self.varint("value length")?).unwrap_or(usize::MAX);
                    values.push((index, self.take(len, "value")?));
                }
                let msg = kind.decode(&values, None).map_err(|e| FormatError::Corrupt {
                    offset: start,
                    what: format!("{} does not decode: {e}", kind.name()),
                })?;
                Ok(Some(if tag == 1 {
                    Event::Delivered { time: t, to: component, msg }
                } else {
                    Event::Published { time: t, from: component, msg }
                }))
            }
            other => Err(FormatError::Corrupt { offset: start, what: format!("unknown event tag {other}") }),
        }
    }
}
