//! The expression language of guards, `expr` attributes and locations (documented in docs/sbed.md).
//!
//! Expressions are parsed once when a chart is loaded, so a typo fails at load with its position,
//! and evaluated many times at run time against the datamodel.

use crate::datamodel::VarRef;
use crate::model::Sym;

mod call;
mod eval;
mod parse;

pub(crate) use call::{Callee, Functions};
pub(crate) use eval::{EvalContext, eval, eval_bool};
pub(crate) use parse::{parse_expr, parse_location};

/// A parsed expression.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Expr {
    Literal(crate::Value),
    Var(VarRef),
    Field(Box<Expr>, Sym),
    Index(Box<Expr>, Box<Expr>),
    Array(Vec<Expr>),
    Unary(UnOp, Box<Expr>),
    Binary(BinOp, Box<Expr>, Box<Expr>),
    /// A call of a built-in or host-registered function; the name may be dotted (`plan.kindOf`).
    Call(Callee, Box<[Expr]>),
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
    pub(crate) var: VarRef,
    pub(crate) fields: Box<[Sym]>,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.var.name)?;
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
        Expr::Call(callee, args) => {
            if &*callee.name == "In"
                && let [Expr::Literal(crate::Value::String(s))] = &args[..]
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

/// Calls `visit` on every variable reference, so the loader can give each its slot.
pub(crate) fn vars_mut(expr: &mut Expr, visit: &mut dyn FnMut(&mut VarRef)) {
    match expr {
        Expr::Var(v) => visit(v),
        Expr::Call(_, items) => items.iter_mut().for_each(|i| vars_mut(i, visit)),
        Expr::Array(items) => items.iter_mut().for_each(|i| vars_mut(i, visit)),
        Expr::Field(e, _) | Expr::Unary(_, e) => vars_mut(e, visit),
        Expr::Index(a, b) | Expr::Binary(_, a, b) => {
            vars_mut(a, visit);
            vars_mut(b, visit);
        }
        Expr::Literal(_) => {}
    }
}

/// Calls `visit` on every field and function name, so the loader can share their text.
pub(crate) fn syms_mut(expr: &mut Expr, visit: &mut dyn FnMut(&mut Sym)) {
    match expr {
        Expr::Call(callee, items) => {
            visit(&mut callee.name);
            items.iter_mut().for_each(|i| syms_mut(i, visit));
        }
        Expr::Array(items) => items.iter_mut().for_each(|i| syms_mut(i, visit)),
        Expr::Field(e, name) => {
            visit(name);
            syms_mut(e, visit);
        }
        Expr::Unary(_, e) => syms_mut(e, visit),
        Expr::Index(a, b) | Expr::Binary(_, a, b) => {
            syms_mut(a, visit);
            syms_mut(b, visit);
        }
        Expr::Literal(_) | Expr::Var(_) => {}
    }
}
