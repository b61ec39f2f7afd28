//! Recursive-descent parser for IPC format strings.

use super::{Format, FormatRegistry, Prim};
use crate::error::FormatError;

const MAX_DEPTH: usize = 64;
/// Largest element count of one fixed array.
const MAX_FIXED_ELEMENTS: u64 = 1 << 24;

/// Parses a format string that uses no named formats.
pub fn parse_format(text: &str) -> Result<Format, FormatError> {
    parse_with(text, &FormatRegistry::default())
}

pub(super) fn parse_with(text: &str, registry: &FormatRegistry) -> Result<Format, FormatError> {
    let mut p = Parser { text, bytes: text.as_bytes(), pos: 0, registry, depth: 0 };
    let f = p.format()?;
    p.skip_ws();
    if let Some(c) = p.peek() {
        return Err(p.unexpected(c, "end of format"));
    }
    check_var_arrays(text, &f)?;
    Ok(f)
}

struct Parser<'a> {
    text: &'a str,
    bytes: &'a [u8],
    pos: usize,
    registry: &'a FormatRegistry,
    depth: usize,
}

impl<'a> Parser<'a> {
    fn skip_ws(&mut self) {
        while self.bytes.get(self.pos).is_some_and(|b| b.is_ascii_whitespace()) {
            self.pos += 1;
        }
    }

    fn peek(&self) -> Option<char> {
        self.text.get(self.pos..).and_then(|s| s.chars().next())
    }

    fn unexpected(&self, found: char, expected: &'static str) -> FormatError {
        FormatError::Unexpected { format: self.text.to_string(), at: self.pos, found, expected }
    }

    fn end(&self) -> FormatError {
        FormatError::UnexpectedEnd { format: self.text.to_string(), at: self.pos }
    }

    fn expect(&mut self, want: char, expected: &'static str) -> Result<(), FormatError> {
        self.skip_ws();
        match self.peek() {
            Some(c) if c == want => {
                self.pos += c.len_utf8();
                Ok(())
            }
            Some(c) => Err(self.unexpected(c, expected)),
            None => Err(self.end()),
        }
    }

    fn ident(&mut self) -> Option<(usize, &'a str)> {
        self.skip_ws();
        let text = self.text;
        let start = self.pos;
        while self.bytes.get(self.pos).is_some_and(|b| b.is_ascii_alphanumeric() || *b == b'_') {
            self.pos += 1;
        }
        (self.pos > start).then(|| (start, &text[start..self.pos]))
    }

    fn number(&mut self) -> Result<u32, FormatError> {
        self.skip_ws();
        let start = self.pos;
        while self.bytes.get(self.pos).is_some_and(u8::is_ascii_digit) {
            self.pos += 1;
        }
        if start == self.pos {
            return match self.peek() {
                Some(c) => Err(self.unexpected(c, "a number")),
                None => Err(self.end()),
            };
        }
        let text = &self.text[start..self.pos];
        text.parse().map_err(|_| FormatError::BadNumber {
            format: self.text.to_string(),
            at: start,
            text: text.to_string(),
        })
    }

    fn numbers(&mut self, close: char) -> Result<Vec<u32>, FormatError> {
        let mut v = vec![self.number()?];
        loop {
            self.skip_ws();
            match self.peek() {
                Some(',') => {
                    self.pos += 1;
                    v.push(self.number()?);
                }
                Some(c) if c == close => {
                    self.pos += 1;
                    return Ok(v);
                }
                Some(c) => return Err(self.unexpected(c, "',' or the closing bracket")),
                None => return Err(self.end()),
            }
        }
    }

    fn format(&mut self) -> Result<Format, FormatError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(FormatError::TooDeep { format: self.text.to_string(), limit: MAX_DEPTH });
        }
        let r = self.format_inner();
        self.depth -= 1;
        r
    }

    fn format_inner(&mut self) -> Result<Format, FormatError> {
        self.skip_ws();
        match self.peek() {
            None => Err(self.end()),
            Some('{') => {
                self.pos += 1;
                self.struct_or_enum()
            }
            Some('[') => {
                self.pos += 1;
                let elem = self.format()?;
                self.expect(':', "':' before the array dimensions")?;
                let at = self.pos;
                let dims = self.numbers(']')?;
                // Zero or enormous dimensions would let a tiny body describe unbounded work
                // for the unmarshaller; IPC has no use for either.
                let total = dims.iter().try_fold(1u64, |a, d| a.checked_mul(u64::from(*d)));
                if dims.contains(&0) || total.is_none_or(|t| t > MAX_FIXED_ELEMENTS) {
                    return Err(FormatError::BadDimensions { format: self.text.to_string(), at, dims });
                }
                Ok(Format::FixedArray { elem: Box::new(elem), dims })
            }
            Some('<') => {
                self.pos += 1;
                let elem = self.format()?;
                self.expect(':', "':' before the length field number")?;
                let fields = self.numbers('>')?;
                Ok(Format::VarArray { elem: Box::new(elem), fields })
            }
            Some('*') => {
                self.pos += 1;
                Ok(Format::Pointer(Box::new(self.format()?)))
            }
            Some(c) if c.is_ascii_alphabetic() || c == '_' => {
                let Some((at, name)) = self.ident() else { return Err(self.unexpected(c, "a type")) };
                if let Some(p) = Prim::ALL.iter().find(|p| p.name() == name) {
                    return Ok(Format::Prim(*p));
                }
                match self.registry.get(name) {
                    Some(f) => Ok(f.clone()),
                    None => Err(FormatError::UnknownName {
                        format: self.text.to_string(),
                        at,
                        name: name.to_string(),
                    }),
                }
            }
            Some(c) => Err(self.unexpected(c, "a type, '{', '[', '<' or '*'")),
        }
    }

    fn struct_or_enum(&mut self) -> Result<Format, FormatError> {
        let save = self.pos;
        if let Some((_, "enum")) = self.ident() {
            self.skip_ws();
            if self.peek() == Some(':') {
                self.pos += 1;
                let max = self.number()?;
                self.expect('}', "'}' after the enum maximum")?;
                return Ok(Format::Enum { names: Vec::new(), max });
            }
            let mut names = Vec::new();
            loop {
                match self.ident() {
                    Some((_, n)) => names.push(n.to_string()),
                    None => {
                        return match self.peek() {
                            Some(c) => Err(self.unexpected(c, "an enum name")),
                            None => Err(self.end()),
                        };
                    }
                }
                self.skip_ws();
                match self.peek() {
                    Some(',') => self.pos += 1,
                    Some('}') => {
                        self.pos += 1;
                        let max = names.len().saturating_sub(1) as u32;
                        return Ok(Format::Enum { names, max });
                    }
                    Some(c) => return Err(self.unexpected(c, "',' or '}'")),
                    None => return Err(self.end()),
                }
            }
        }
        self.pos = save;
        let mut fields = vec![self.format()?];
        loop {
            self.skip_ws();
            match self.peek() {
                Some(',') => {
                    self.pos += 1;
                    fields.push(self.format()?);
                }
                Some('}') => {
                    self.pos += 1;
                    return Ok(Format::Struct(fields));
                }
                Some(c) => return Err(self.unexpected(c, "',' or '}'")),
                None => return Err(self.end()),
            }
        }
    }
}

/// A variable array's length fields must be integer fields of the struct that directly
/// encloses it; checked once here so marshalling can rely on it.
fn check_var_arrays(text: &str, f: &Format) -> Result<(), FormatError> {
    fn walk(text: &str, f: &Format, parent: Option<&[Format]>) -> Result<(), FormatError> {
        match f {
            Format::VarArray { elem, fields } => {
                for k in fields {
                    let ok = parent
                        .and_then(|p| p.get((*k as usize).wrapping_sub(1)))
                        .is_some_and(|ff| matches!(ff, Format::Prim(p) if p.is_integer()));
                    if !ok {
                        return Err(FormatError::BadVarArrayField { format: text.to_string(), field: *k });
                    }
                }
                walk(text, elem, None)
            }
            Format::Struct(fs) => fs.iter().try_for_each(|x| walk(text, x, Some(fs))),
            Format::FixedArray { elem, .. } | Format::Pointer(elem) => walk(text, elem, None),
            Format::Prim(_) | Format::Enum { .. } => Ok(()),
        }
    }
    walk(text, f, None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_ipc_manual_examples() {
        let t1 = parse_format("{int, {enum : 3}, [double:2,3], double}").unwrap();
        assert_eq!(t1.to_string(), "{int, {enum : 3}, [double:2,3], double}");
        let mut reg = FormatRegistry::new();
        reg.define("T1", "{int, {enum : 3}, [double:2,3], double}").unwrap();
        let t2 = reg.parse("{string, int, <T1:2>, {enum WaitVal, SendVal, ReceiveVal, ListenVal}}").unwrap();
        let Format::Struct(fs) = &t2 else { panic!("struct expected") };
        assert_eq!(fs.len(), 4);
        assert!(matches!(&fs[2], Format::VarArray { elem, fields } if **elem == t1 && fields == &[2]));
        assert_eq!(
            fs[3],
            Format::Enum {
                names: vec!["WaitVal".into(), "SendVal".into(), "ReceiveVal".into(), "ListenVal".into()],
                max: 3
            }
        );
    }

    #[test]
    fn display_round_trips() {
        for s in [
            "{int, <byte:1>}",
            "*{int, string, int, format, format}",
            "[byte:25]",
            "{int, *double, short, <string:1,3>}",
        ] {
            assert_eq!(parse_format(s).unwrap().to_string(), s);
        }
    }

    #[test]
    fn errors_name_the_position() {
        assert!(matches!(parse_format("{int, dubble}"), Err(FormatError::UnknownName { at: 6, .. })));
        assert!(matches!(parse_format("{int, "), Err(FormatError::UnexpectedEnd { .. })));
        assert!(matches!(parse_format("[int:x]"), Err(FormatError::Unexpected { at: 5, .. })));
        assert!(matches!(parse_format("int int"), Err(FormatError::Unexpected { at: 4, .. })));
        assert!(matches!(
            parse_format("{double, <int:1>}"),
            Err(FormatError::BadVarArrayField { field: 1, .. })
        ));
        assert!(matches!(parse_format("<int:1>"), Err(FormatError::BadVarArrayField { .. })));
        assert!(matches!(parse_format("[int:99999999999]"), Err(FormatError::BadNumber { .. })));
        assert!(matches!(parse_format("[int:0]"), Err(FormatError::BadDimensions { .. })));
        assert!(matches!(parse_format("[int:65536,65536]"), Err(FormatError::BadDimensions { .. })));
        let deep = "*".repeat(100) + "int";
        assert!(matches!(parse_format(&deep), Err(FormatError::TooDeep { .. })));
    }
}
