//! Lexer and precedence-climbing parser for the expression language.

use super::{BinOp, Callee, Expr, Location, UnOp};
use crate::Value;
use crate::datamodel::VarRef;

/// What is wrong with an expression, and at which character offset (0-based) in its text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct SyntaxError {
    pub(crate) offset: usize,
    pub(crate) message: String,
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(f64),
    Str(String),
    Ident(String),
    Punct(&'static str),
}

const PUNCTS: [&str; 22] = [
    "===", "!==", "==", "!=", "<=", ">=", "&&", "||", "<", ">", "+", "-", "*", "/", "%", "!", "(", ")", ",",
    ".", "[", "]",
];

fn lex(text: &str) -> Result<Vec<(usize, Tok)>, SyntaxError> {
    let chars: Vec<(usize, char)> = text.char_indices().collect();
    let mut out = Vec::new();
    let mut i = 0;
    let err = |offset: usize, message: String| SyntaxError { offset, message };
    while let Some(&(pos, c)) = chars.get(i) {
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit()
            || (c == '.' && chars.get(i + 1).is_some_and(|(_, d)| d.is_ascii_digit()))
        {
            let start = i;
            while chars.get(i).is_some_and(|(_, d)| d.is_ascii_digit() || *d == '.') {
                i += 1;
            }
            if chars.get(i).is_some_and(|(_, d)| *d == 'e' || *d == 'E') {
                i += 1;
                if chars.get(i).is_some_and(|(_, d)| *d == '+' || *d == '-') {
                    i += 1;
                }
                while chars.get(i).is_some_and(|(_, d)| d.is_ascii_digit()) {
                    i += 1;
                }
            }
            let lexeme: String = chars[start..i].iter().map(|(_, c)| c).collect();
            let n = lexeme.parse::<f64>().map_err(|_| err(pos, format!("bad number `{lexeme}`")))?;
            out.push((pos, Tok::Num(n)));
        } else if c == '\'' || c == '"' {
            i += 1;
            let mut s = String::new();
            loop {
                match chars.get(i) {
                    None => return Err(err(pos, "unterminated string literal".into())),
                    Some(&(_, q)) if q == c => break,
                    Some(&(_, '\\')) => {
                        let escaped = chars.get(i + 1).map(|(_, e)| *e);
                        s.push(match escaped {
                            Some('n') => '\n',
                            Some('t') => '\t',
                            Some(other) => other,
                            None => return Err(err(pos, "unterminated string literal".into())),
                        });
                        i += 2;
                        continue;
                    }
                    Some(&(_, ch)) => s.push(ch),
                }
                i += 1;
            }
            i += 1;
            out.push((pos, Tok::Str(s)));
        } else if c.is_alphabetic() || c == '_' || c == '$' {
            let start = i;
            while chars.get(i).is_some_and(|(_, d)| d.is_alphanumeric() || *d == '_' || *d == '$') {
                i += 1;
            }
            out.push((pos, Tok::Ident(chars[start..i].iter().map(|(_, c)| c).collect())));
        } else if (c == '+' || c == '-') && chars.get(i + 1).is_some_and(|(_, d)| *d == c) {
            // ECMAScript reads `++x` as an increment, never as `+(+x)`: refuse rather than guess.
            return Err(err(
                pos,
                format!(
                    "`{c}{c}` (increment/decrement) is not supported; write `{c} {c}x` for a double sign"
                ),
            ));
        } else {
            let rest = &text[pos..];
            let Some(p) = PUNCTS.iter().find(|p| rest.starts_with(**p)) else {
                return Err(err(pos, format!("unexpected character `{c}`")));
            };
            i += p.chars().count();
            out.push((pos, Tok::Punct(p)));
        }
    }
    Ok(out)
}

struct Parser {
    toks: Vec<(usize, Tok)>,
    at: usize,
    end: usize,
    depth: usize,
}

/// Nesting bound, so a hostile document cannot overflow the stack of the recursive parser.
const MAX_DEPTH: usize = 128;

/// Bound on the height of the parsed tree. Evaluation (and dropping the tree) recurses once per
/// level, and a flat `1+1+…` or `a[0][0]…` is parsed by loops, not recursion, so the nesting
/// bound alone would let it through to overflow the stack at run time.
pub(crate) const MAX_HEIGHT: usize = 256;

fn binop(p: &str) -> Option<(BinOp, u8)> {
    Some(match p {
        "||" => (BinOp::Or, 1),
        "&&" => (BinOp::And, 2),
        "==" => (BinOp::Eq, 3),
        "!=" => (BinOp::Ne, 3),
        "===" => (BinOp::StrictEq, 3),
        "!==" => (BinOp::StrictNe, 3),
        "<" => (BinOp::Lt, 4),
        "<=" => (BinOp::Le, 4),
        ">" => (BinOp::Gt, 4),
        ">=" => (BinOp::Ge, 4),
        "+" => (BinOp::Add, 5),
        "-" => (BinOp::Sub, 5),
        "*" => (BinOp::Mul, 6),
        "/" => (BinOp::Div, 6),
        "%" => (BinOp::Rem, 6),
        _ => return None,
    })
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.at).map(|(_, t)| t)
    }
    fn offset(&self) -> usize {
        self.toks.get(self.at).map_or(self.end, |(o, _)| *o)
    }
    fn err<T>(&self, message: impl Into<String>) -> Result<T, SyntaxError> {
        Err(SyntaxError { offset: self.offset(), message: message.into() })
    }
    fn eat(&mut self, p: &str) -> bool {
        if matches!(self.peek(), Some(Tok::Punct(q)) if *q == p) {
            self.at += 1;
            true
        } else {
            false
        }
    }
    fn expect(&mut self, p: &str) -> Result<(), SyntaxError> {
        if self.eat(p) { Ok(()) } else { self.err(format!("expected `{p}`")) }
    }

    /// Checks a new node of height `h` against [`MAX_HEIGHT`] before it is built.
    fn grow(&self, h: usize, at: usize) -> Result<usize, SyntaxError> {
        if h > MAX_HEIGHT {
            return Err(SyntaxError {
                offset: at,
                message: format!("expression more than {MAX_HEIGHT} operations deep; split it with <assign>"),
            });
        }
        Ok(h)
    }

    fn expr(&mut self, min_prec: u8) -> Result<Expr, SyntaxError> {
        self.expr_h(min_prec).map(|(e, _)| e)
    }

    /// An expression and its tree height.
    fn expr_h(&mut self, min_prec: u8) -> Result<(Expr, usize), SyntaxError> {
        let (mut lhs, mut h) = self.unary()?;
        while let Some(Tok::Punct(p)) = self.peek() {
            let Some((op, prec)) = binop(p) else { break };
            if prec < min_prec {
                break;
            }
            let at = self.offset();
            self.at += 1;
            let (rhs, rh) = self.expr_h(prec + 1)?;
            h = self.grow(h.max(rh) + 1, at)?;
            lhs = Expr::Binary(op, Box::new(lhs), Box::new(rhs));
        }
        Ok((lhs, h))
    }

    fn unary(&mut self) -> Result<(Expr, usize), SyntaxError> {
        if self.depth >= MAX_DEPTH {
            return self.err(format!("expression nested more than {MAX_DEPTH} deep"));
        }
        self.depth += 1;
        let e = self.unary_inner();
        self.depth -= 1;
        e
    }

    fn unary_inner(&mut self) -> Result<(Expr, usize), SyntaxError> {
        let at = self.offset();
        let op = if self.eat("-") {
            UnOp::Neg
        } else if self.eat("!") {
            UnOp::Not
        } else if self.eat("+") {
            UnOp::Plus
        } else {
            return self.postfix();
        };
        let (e, h) = self.unary()?;
        Ok((Expr::Unary(op, Box::new(e)), self.grow(h + 1, at)?))
    }

    fn postfix(&mut self) -> Result<(Expr, usize), SyntaxError> {
        let (mut e, mut h) = self.primary()?;
        loop {
            let at = self.offset();
            if self.eat(".") {
                let Some(Tok::Ident(name)) = self.peek().cloned() else {
                    return self.err("expected a field name after `.`");
                };
                self.at += 1;
                if matches!(self.peek(), Some(Tok::Punct("("))) {
                    // `plan.kindOf(x)`: a dotted function name, only directly on a variable path.
                    let Some(prefix) = dotted_name(&e) else {
                        return self.err("a call needs a plain (dotted) function name");
                    };
                    self.at += 1;
                    let (args, ah) = self.args()?;
                    h = self.grow(h.max(ah) + 1, at)?;
                    e = Expr::Call(Callee::new(format!("{prefix}.{name}").into()), args.into());
                } else {
                    h = self.grow(h + 1, at)?;
                    e = Expr::Field(Box::new(e), name.into());
                }
            } else if self.eat("[") {
                let (index, ih) = self.expr_h(0)?;
                self.expect("]")?;
                h = self.grow(h.max(ih) + 1, at)?;
                e = Expr::Index(Box::new(e), Box::new(index));
            } else {
                return Ok((e, h));
            }
        }
    }

    /// Call arguments up to the closing `)`, and the height of the tallest.
    fn args(&mut self) -> Result<(Vec<Expr>, usize), SyntaxError> {
        self.list(")")
    }

    /// Comma-separated expressions up to `close`, and the height of the tallest.
    fn list(&mut self, close: &str) -> Result<(Vec<Expr>, usize), SyntaxError> {
        let mut items = Vec::new();
        let mut h = 0;
        if self.eat(close) {
            return Ok((items, h));
        }
        loop {
            let (e, eh) = self.expr_h(0)?;
            h = h.max(eh);
            items.push(e);
            if self.eat(close) {
                items.shrink_to_fit();
                return Ok((items, h));
            }
            self.expect(",")?;
        }
    }

    fn primary(&mut self) -> Result<(Expr, usize), SyntaxError> {
        let at = self.offset();
        let Some(tok) = self.peek().cloned() else {
            return self.err("expression ends too early");
        };
        self.at += 1;
        match tok {
            Tok::Num(n) => Ok((Expr::Literal(Value::Number(n)), 1)),
            Tok::Str(s) => Ok((Expr::Literal(Value::String(s)), 1)),
            Tok::Ident(name) => Ok(match name.as_str() {
                "true" => (Expr::Literal(Value::Bool(true)), 1),
                "false" => (Expr::Literal(Value::Bool(false)), 1),
                "null" => (Expr::Literal(Value::Null), 1),
                "undefined" => (Expr::Literal(Value::Undefined), 1),
                _ if self.eat("(") => {
                    let (args, h) = self.args()?;
                    (Expr::Call(Callee::new(name.into()), args.into()), self.grow(h + 1, at)?)
                }
                _ => (Expr::Var(VarRef::new(name)), 1),
            }),
            Tok::Punct("(") => {
                let e = self.expr_h(0)?;
                self.expect(")")?;
                Ok(e)
            }
            Tok::Punct("[") => {
                let (items, h) = self.list("]")?;
                Ok((Expr::Array(items), self.grow(h + 1, at)?))
            }
            Tok::Punct(p) => {
                self.at -= 1;
                self.err(format!("unexpected `{p}`"))
            }
        }
    }
}

fn dotted_name(e: &Expr) -> Option<String> {
    match e {
        Expr::Var(v) => Some(v.name.to_string()),
        Expr::Field(inner, f) => dotted_name(inner).map(|p| format!("{p}.{f}")),
        _ => None,
    }
}

/// Parses a whole expression.
pub(crate) fn parse_expr(text: &str) -> Result<Expr, SyntaxError> {
    let toks = lex(text)?;
    let mut p = Parser { toks, at: 0, end: text.len(), depth: 0 };
    let e = p.expr(0)?;
    if p.at < p.toks.len() {
        return p.err("unexpected text after the expression");
    }
    Ok(e)
}

/// Parses an assignable location: `name` or `name.field.field`.
pub(crate) fn parse_location(text: &str) -> Result<Location, SyntaxError> {
    let expr = parse_expr(text)?;
    let mut fields = Vec::new();
    let mut e = &expr;
    loop {
        match e {
            Expr::Var(v) => {
                fields.reverse();
                return Ok(Location { var: v.clone(), fields: fields.into() });
            }
            Expr::Field(inner, f) => {
                fields.push(f.clone());
                e = inner;
            }
            _ => {
                return Err(SyntaxError {
                    offset: 0,
                    message: "a location must be a variable or a dotted field path".into(),
                });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Sym;

    #[test]
    fn precedence_and_calls() {
        let e = parse_expr("1 + 2 * 3 == 7 && In('s1')").unwrap();
        let Expr::Binary(BinOp::And, lhs, rhs) = e else { panic!("top is &&") };
        assert!(matches!(*lhs, Expr::Binary(BinOp::Eq, _, _)));
        assert_eq!(*rhs, Expr::Call(Callee::new("In".into()), vec![Expr::Literal(Value::from("s1"))].into()));
        let call = parse_expr("plan.kindOf(plan.currentId())").unwrap();
        assert!(
            matches!(call, Expr::Call(ref c, ref a) if &*c.name == "plan.kindOf" && c.math.is_none() && a.len() == 1)
        );
    }

    #[test]
    fn syntax_errors_name_the_offset() {
        let e = parse_expr("Var1 + ").unwrap_err();
        assert_eq!(e.offset, 7);
        let e = parse_expr("a # b").unwrap_err();
        assert_eq!(e.offset, 2);
        assert!(parse_expr("'open").is_err());
        let deep = format!("{}1{}", "(".repeat(10_000), ")".repeat(10_000));
        assert!(parse_expr(&deep).unwrap_err().message.contains("nested"));
        assert!(parse_expr(&"!".repeat(10_000)).is_err());
        assert!(parse_location("a + 1").is_err());
        assert_eq!(&*parse_location("a.b").unwrap().fields, &[Sym::from("b")]);
    }
}
