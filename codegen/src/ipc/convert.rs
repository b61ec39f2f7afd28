//! Values between the two worlds: a class's attribute values as the FOM codec sees them
//! ([`cb3a_fom::codec::Value`], one per field) and the IPC message value
//! ([`cb3a_ipc::Value`]) that marshals with [`IpcMessage::format`].

use cb3a_fom::codec::Value as Fom;
use cb3a_ipc::Value as Ipc;

use super::{IpcMessage, IpcType};

/// A value does not fit the IPC message (or an IPC value does not fit the class).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}.{field}: {what}")]
pub struct ConvertError {
    pub message: String,
    pub field: String,
    pub what: String,
}

impl IpcMessage {
    /// The IPC value of one message: the lock-step fields, then `values` (one per
    /// [`IpcMessage::fields`] entry, same order).
    pub fn to_ipc(&self, step: i64, sender: i64, sequence: i64, values: &[Fom]) -> Result<Ipc, ConvertError> {
        let mut out = vec![Ipc::Int(step), Ipc::Int(sender), Ipc::Int(sequence)];
        if values.len() != self.fields.len() {
            return Err(self.err("", format!("{} values for {} fields", values.len(), self.fields.len())));
        }
        for (f, v) in self.fields.iter().zip(values) {
            push_field(&f.ty, v, &mut out).map_err(|what| self.err(&f.name, what))?;
        }
        Ok(Ipc::Struct(out))
    }

    /// The lock-step fields and the field values of an IPC message value.
    pub fn from_ipc(&self, value: &Ipc) -> Result<([i64; 3], Vec<Fom>), ConvertError> {
        let Ipc::Struct(parts) = value else { return Err(self.err("", "not a struct".into())) };
        let mut it = parts.iter();
        let mut lead = [0i64; 3];
        for (k, slot) in lead.iter_mut().enumerate() {
            *slot = match it.next() {
                Some(Ipc::Int(v)) => *v,
                _ => return Err(self.err(super::STEP_FIELDS[k], "missing or not an int".into())),
            };
        }
        let mut values = Vec::with_capacity(self.fields.len());
        for f in &self.fields {
            values.push(take_field(&f.ty, &mut it).map_err(|what| self.err(&f.name, what))?);
        }
        Ok((lead, values))
    }

    fn err(&self, field: &str, what: String) -> ConvertError {
        ConvertError { message: self.name.clone(), field: field.into(), what }
    }
}

/// Appends the IPC value(s) of one struct field: a variable array takes two (count, array).
fn push_field(t: &IpcType, v: &Fom, out: &mut Vec<Ipc>) -> Result<(), String> {
    match t {
        IpcType::VarArray { .. } | IpcType::Bytes { n: None } => {
            let items = to_ipc(t, v)?;
            let n = match &items {
                Ipc::Array(a) => a.len(),
                _ => 0,
            };
            out.push(Ipc::Int(n as i64));
            out.push(items);
        }
        _ => out.push(to_ipc(t, v)?),
    }
    Ok(())
}

fn take_field<'a>(t: &IpcType, it: &mut impl Iterator<Item = &'a Ipc>) -> Result<Fom, String> {
    if matches!(t, IpcType::VarArray { .. } | IpcType::Bytes { n: None }) {
        it.next().ok_or("missing array count")?;
    }
    from_ipc(t, it.next().ok_or("missing")?)
}

fn int_of(v: &Fom) -> Option<i128> {
    match v {
        Fom::Int(i) | Fom::Enum(i) => Some(i128::from(*i)),
        Fom::UInt(u) => Some(i128::from(*u)),
        Fom::Bool(b) => Some(i128::from(*b)),
        _ => None,
    }
}

fn to_ipc(t: &IpcType, v: &Fom) -> Result<Ipc, String> {
    let bad = || format!("{} does not fit {t:?}", v.shape());
    Ok(match t {
        IpcType::Num { float: true, ipc, .. } => {
            let Fom::Float(x) = v else { return Err(bad()) };
            if *ipc == "float" { Ipc::Float(*x as f32) } else { Ipc::Double(*x) }
        }
        IpcType::Num { signed: true, .. } => {
            Ipc::Int(int_of(v).and_then(|i| i64::try_from(i).ok()).ok_or_else(bad)?)
        }
        IpcType::Num { .. } => Ipc::UInt(int_of(v).and_then(|i| u64::try_from(i).ok()).ok_or_else(bad)?),
        IpcType::Bool => match v {
            Fom::Bool(b) => Ipc::Bool(*b),
            _ => Ipc::Bool(int_of(v).ok_or_else(bad)? != 0),
        },
        IpcType::String => match v {
            Fom::String(s) => Ipc::String(s.clone()),
            _ => return Err(bad()),
        },
        IpcType::Enum { max, .. } => {
            let raw = int_of(v).ok_or_else(bad)?;
            match u32::try_from(raw) {
                Ok(e) if e <= *max => Ipc::Enum(e),
                _ => return Err(format!("enumerator value {raw} outside 0..={max}")),
            }
        }
        IpcType::EnumInt => Ipc::Int(int_of(v).and_then(|i| i64::try_from(i).ok()).ok_or_else(bad)?),
        IpcType::Struct { fields, .. } => {
            let Fom::Record(vs) = v else { return Err(bad()) };
            if vs.len() != fields.len() {
                return Err(format!("record of {} fields, format has {}", vs.len(), fields.len()));
            }
            let mut out = Vec::new();
            for ((name, ft), fv) in fields.iter().zip(vs) {
                push_field(ft, fv, &mut out).map_err(|e| format!("{name}: {e}"))?;
            }
            Ipc::Struct(out)
        }
        IpcType::FixedArray { elem, n } => {
            let Fom::Array(items) = v else { return Err(bad()) };
            if items.len() != *n as usize {
                return Err(format!("{} elements, format has {n}", items.len()));
            }
            Ipc::Array(items.iter().map(|x| to_ipc(elem, x)).collect::<Result<_, _>>()?)
        }
        IpcType::VarArray { elem } => {
            let Fom::Array(items) = v else { return Err(bad()) };
            Ipc::Array(items.iter().map(|x| to_ipc(elem, x)).collect::<Result<_, _>>()?)
        }
        IpcType::Bytes { n } => {
            let bytes: Vec<u8> = match v {
                Fom::Bytes(b) => b.clone(),
                Fom::Array(items) => items
                    .iter()
                    .map(|x| int_of(x).and_then(|i| u8::try_from(i).ok()))
                    .collect::<Option<_>>()
                    .ok_or_else(bad)?,
                _ => return Err(bad()),
            };
            if let Some(n) = n
                && bytes.len() != *n as usize
            {
                return Err(format!("{} octets, format has {n}", bytes.len()));
            }
            Ipc::Array(bytes.into_iter().map(|b| Ipc::UInt(b.into())).collect())
        }
    })
}

fn from_ipc(t: &IpcType, v: &Ipc) -> Result<Fom, String> {
    let bad = || format!("IPC value does not fit {t:?}");
    Ok(match (t, v) {
        (IpcType::Num { .. }, Ipc::Double(x)) => Fom::Float(*x),
        (IpcType::Num { .. }, Ipc::Float(x)) => Fom::Float(f64::from(*x)),
        (IpcType::Num { .. } | IpcType::EnumInt, Ipc::Int(i)) => Fom::Int(*i),
        (IpcType::Num { .. }, Ipc::UInt(u)) => Fom::UInt(*u),
        (IpcType::Num { .. }, Ipc::Char(c)) => Fom::UInt(u64::from(*c)),
        (IpcType::Bool, Ipc::Bool(b)) => Fom::Bool(*b),
        (IpcType::String, Ipc::String(s)) => Fom::String(s.clone()),
        (IpcType::Enum { .. }, Ipc::Enum(e)) => Fom::Enum(i64::from(*e)),
        (IpcType::EnumInt, Ipc::Enum(e)) => Fom::Enum(i64::from(*e)),
        (IpcType::Struct { fields, .. }, Ipc::Struct(parts)) => {
            let mut it = parts.iter();
            let mut out = Vec::with_capacity(fields.len());
            for (name, ft) in fields {
                out.push(take_field(ft, &mut it).map_err(|e| format!("{name}: {e}"))?);
            }
            Fom::Record(out)
        }
        (IpcType::FixedArray { elem, .. } | IpcType::VarArray { elem }, Ipc::Array(items)) => {
            Fom::Array(items.iter().map(|x| from_ipc(elem, x)).collect::<Result<_, _>>()?)
        }
        (IpcType::Bytes { .. }, Ipc::Array(items)) => Fom::Bytes(
            items
                .iter()
                .map(|x| match x {
                    Ipc::UInt(u) => u8::try_from(*u).ok(),
                    Ipc::Int(i) => u8::try_from(*i).ok(),
                    Ipc::Char(c) => Some(*c),
                    _ => None,
                })
                .collect::<Option<_>>()
                .ok_or_else(bad)?,
        ),
        _ => return Err(bad()),
    })
}
