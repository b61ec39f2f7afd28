//! IPC format strings: the parsed model ([`Format`]), its parser, and the formatter
//! serialization central uses to describe formats to clients.
//!
//! Supported subset: `int uint short ushort long ulong char byte ubyte boolean float double
//! string`, `{a, b, ...}` structs, `[t:n,m]` fixed arrays, `<t:k>` variable arrays whose
//! length is field `k` (1-based) of the enclosing struct, `*t` pointers, `{enum A, B}` and
//! `{enum : max}`, and named formats resolved through a [`FormatRegistry`].

mod parse;
mod serial;

use std::collections::HashMap;
use std::fmt;

pub use parse::parse_format;
pub use serial::{deserialize_formatter, serialize_formatter};

use crate::error::FormatError;

/// Primitive types, with the numeric ids IPC uses for them in serialized formatters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Prim {
    Int,
    UInt,
    Short,
    UShort,
    Long,
    ULong,
    Char,
    Byte,
    UByte,
    Boolean,
    Float,
    Double,
    String,
    /// A serialized formatter; only appears in central's own message formats.
    Format,
}

impl Prim {
    pub const ALL: [Prim; 14] = [
        Prim::Int,
        Prim::UInt,
        Prim::Short,
        Prim::UShort,
        Prim::Long,
        Prim::ULong,
        Prim::Char,
        Prim::Byte,
        Prim::UByte,
        Prim::Boolean,
        Prim::Float,
        Prim::Double,
        Prim::String,
        Prim::Format,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Prim::Int => "int",
            Prim::UInt => "uint",
            Prim::Short => "short",
            Prim::UShort => "ushort",
            Prim::Long => "long",
            Prim::ULong => "ulong",
            Prim::Char => "char",
            Prim::Byte => "byte",
            Prim::UByte => "ubyte",
            Prim::Boolean => "boolean",
            Prim::Float => "float",
            Prim::Double => "double",
            Prim::String => "string",
            Prim::Format => "format",
        }
    }

    /// Id in IPC's primitive formatter table (`formatters.h`: INT_FMT 1 ... ULONG_FMT 30).
    /// int/boolean/double/byte/string/format are confirmed by the capture.
    pub fn ipc_id(self) -> i32 {
        match self {
            Prim::Int => 1,
            Prim::Boolean => 2,
            Prim::Float => 3,
            Prim::Double => 4,
            Prim::Byte => 5,
            Prim::String => 7,
            Prim::Format => 8,
            Prim::UByte => 9,
            Prim::Char => 16,
            Prim::Short => 17,
            Prim::Long => 18,
            Prim::UShort => 28,
            Prim::UInt => 29,
            Prim::ULong => 30,
        }
    }

    /// Bytes on the wire; `None` for variable-size types.
    pub fn wire_size(self) -> Option<usize> {
        match self {
            Prim::Char | Prim::Byte | Prim::UByte => Some(1),
            Prim::Short | Prim::UShort => Some(2),
            // boolean travels as a 4-byte int (newModuleConnect's reply in the capture).
            Prim::Int | Prim::UInt | Prim::Boolean | Prim::Float => Some(4),
            // LP64 senders: long is 8 bytes (unverified against the real library).
            Prim::Long | Prim::ULong | Prim::Double => Some(8),
            Prim::String | Prim::Format => None,
        }
    }

    /// Integer types usable as the length field of a variable array.
    pub fn is_integer(self) -> bool {
        matches!(
            self,
            Prim::Int
                | Prim::UInt
                | Prim::Short
                | Prim::UShort
                | Prim::Long
                | Prim::ULong
                | Prim::Byte
                | Prim::UByte
                | Prim::Char
        )
    }
}

/// A parsed format.
#[derive(Debug, Clone, PartialEq)]
pub enum Format {
    Prim(Prim),
    Struct(Vec<Format>),
    /// `[elem:d1,d2,...]`, row-major.
    FixedArray {
        elem: Box<Format>,
        dims: Vec<u32>,
    },
    /// `<elem:k1,...>`: element count is the product of the enclosing struct's fields k1...
    VarArray {
        elem: Box<Format>,
        fields: Vec<u32>,
    },
    Pointer(Box<Format>),
    /// `{enum A, B}` (names) or `{enum : max}` (no names); travels as a 4-byte int.
    Enum {
        names: Vec<String>,
        max: u32,
    },
}

impl Format {
    /// The transport format central stores for variable-length messages.
    pub fn varcontent() -> Format {
        Format::Struct(vec![
            Format::Prim(Prim::Int),
            Format::VarArray { elem: Box::new(Format::Prim(Prim::Byte)), fields: vec![1] },
        ])
    }

    /// True for [`Format::varcontent`], checked without building one.
    pub fn is_varcontent(&self) -> bool {
        match self {
            Format::Struct(fs) => matches!(
                fs.as_slice(),
                [Format::Prim(Prim::Int), Format::VarArray { elem, fields }]
                    if **elem == Format::Prim(Prim::Byte) && fields.as_slice() == [1]
            ),
            _ => false,
        }
    }

    /// Smallest number of bytes any value of this format occupies on the wire; used to
    /// reject absurd array counts before allocating.
    pub fn min_wire_size(&self) -> usize {
        match self {
            Format::Prim(Prim::String) => 5,
            Format::Prim(Prim::Format) => 4,
            Format::Prim(p) => p.wire_size().unwrap_or(1),
            Format::Struct(fs) => fs.iter().map(Format::min_wire_size).sum(),
            Format::FixedArray { elem, dims } => {
                let n = dims.iter().fold(1usize, |a, d| a.saturating_mul(*d as usize));
                n.saturating_mul(elem.min_wire_size())
            }
            Format::VarArray { .. } => 4,
            Format::Pointer(_) => 1,
            Format::Enum { .. } => 4,
        }
    }
}

fn write_list<T: fmt::Display>(f: &mut fmt::Formatter<'_>, items: &[T]) -> fmt::Result {
    for (i, it) in items.iter().enumerate() {
        if i > 0 {
            f.write_str(", ")?;
        }
        write!(f, "{it}")?;
    }
    Ok(())
}

/// Canonical format-string spelling, the way IPC's own examples write it
/// (`{int, double, string}`); parsing the output gives back the same [`Format`].
impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Format::Prim(p) => f.write_str(p.name()),
            Format::Struct(fs) => {
                f.write_str("{")?;
                write_list(f, fs)?;
                f.write_str("}")
            }
            Format::FixedArray { elem, dims } => {
                write!(f, "[{elem}:")?;
                let d: Vec<String> = dims.iter().map(|d| d.to_string()).collect();
                f.write_str(&d.join(","))?;
                f.write_str("]")
            }
            Format::VarArray { elem, fields } => {
                write!(f, "<{elem}:")?;
                let d: Vec<String> = fields.iter().map(|d| d.to_string()).collect();
                f.write_str(&d.join(","))?;
                f.write_str(">")
            }
            Format::Pointer(inner) => write!(f, "*{inner}"),
            Format::Enum { names, max } => {
                if names.is_empty() {
                    write!(f, "{{enum : {max}}}")
                } else {
                    f.write_str("{enum ")?;
                    write_list(f, names)?;
                    f.write_str("}")
                }
            }
        }
    }
}

/// Named formats (`IPC_defineFormat`). Names are expanded at parse time, so a parsed
/// [`Format`] never refers to the registry again.
#[derive(Debug, Clone, Default)]
pub struct FormatRegistry {
    named: HashMap<String, Format>,
}

impl FormatRegistry {
    pub fn new() -> Self {
        Self::default()
    }

    /// Parses `format` (which may use earlier names) and stores it as `name`.
    pub fn define(&mut self, name: &str, format: &str) -> Result<&Format, FormatError> {
        let parsed = parse::parse_with(format, self)?;
        self.named.insert(name.to_string(), parsed);
        Ok(&self.named[name])
    }

    pub fn get(&self, name: &str) -> Option<&Format> {
        self.named.get(name)
    }

    /// Parses a format string, expanding the names defined here.
    pub fn parse(&self, format: &str) -> Result<Format, FormatError> {
        parse::parse_with(format, self)
    }
}
