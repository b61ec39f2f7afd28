//! The expression language of guards, `expr` attributes and locations (documented in docs/sbed.md).
//!
//! Expressions are parsed once when a chart is loaded, so a typo fails at load with its position,
//! and evaluated many times at run time against the datamodel.

mod eval;
mod parse;

pub(crate) use eval::{EvalContext, eval, eval_bool};
pub(crate) use parse::{parse_expr, parse_location};

/// A parsed expression.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Expr {
    Literal(crate::Value),
    Var(String),
    Field(Box<Expr>, String),
    Index(Box<Expr>, Box<Expr>),
    Array(Vec<Expr>),
    Unary(UnOp, Box<Expr>),
    Binary(BinOp, Box<Expr>, Box<Expr>),
    /// A call of a built-in or host-registered function; `name` may be dotted (`plan.kindOf`).
    Call(String, Vec<Expr>),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum UnOp {
    /// Unary `+`: ECMAScript ToNumber.
    Plus,
    Neg,
    Not,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Rem,
    Eq,
    Ne,
    StrictEq,
    StrictNe,
    Lt,
    Le,
    Gt,
    Ge,
    And,
    Or,
}

/// An assignable place: a variable followed by zero or more field names (`a.b.c`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Location {
    pub(crate) var: String,
    pub(crate) fields: Vec<String>,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.var)?;
        for field in &self.fields {
            write!(f, ".{field}")?;
        }
        Ok(())
    }
}

/// Calls `visit` with the string argument of every `In('...')` whose argument is a literal, so the
/// loader can check the state exists.
pub(crate) fn in_literals<'a>(expr: &'a Expr, visit: &mut dyn FnMut(&'a str)) {
    match expr {
        Expr::Call(name, args) => {
            if name == "In"
                && let [Expr::Literal(crate::Value::String(s))] = args.as_slice()
            {
                visit(s);
            }
            for a in args {
                in_literals(a, visit);
            }
        }
        Expr::Field(e, _) | Expr::Unary(_, e) => in_literals(e, visit),
        Expr::Index(a, b) | Expr::Binary(_, a, b) => {
            in_literals(a, visit);
            in_literals(b, visit);
        }
        Expr::Array(items) => items.iter().for_each(|i| in_literals(i, visit)),
        Expr::Literal(_) | Expr::Var(_) => {}
    }
}
