//! Evaluation of parsed expressions against the datamodel.
//!
//! Semantics follow ECMAScript where the subset overlaps (truthiness, `+` concatenating when a
//! string is involved, `==` converting numbers and strings), so the W3C tests written for the
//! ECMAScript datamodel run unchanged.

use std::borrow::Cow;

use super::call::{Callee, Functions, MathFn};
use super::{BinOp, Expr, UnOp};
use crate::Value;
use crate::datamodel::Vars;

/// Everything an expression can see.
pub(crate) struct EvalContext<'a> {
    pub(crate) vars: &'a Vars,
    pub(crate) functions: &'a Functions,
    pub(crate) in_state: &'a dyn Fn(&str) -> bool,
}

fn to_number(v: &Value) -> f64 {
    match v {
        Value::Number(n) => *n,
        Value::Bool(b) => f64::from(u8::from(*b)),
        Value::Null => 0.0,
        Value::String(s) if s.trim().is_empty() => 0.0,
        Value::String(s) => s.trim().parse().unwrap_or(f64::NAN),
        Value::Undefined | Value::Array(_) | Value::Object(_) => f64::NAN,
    }
}

fn loose_eq(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Undefined | Value::Null, Value::Undefined | Value::Null) => true,
        (Value::Undefined | Value::Null, _) | (_, Value::Undefined | Value::Null) => false,
        (Value::Number(_) | Value::Bool(_), Value::String(_) | Value::Bool(_))
        | (Value::String(_) | Value::Bool(_), Value::Number(_)) => to_number(a) == to_number(b),
        _ => a == b,
    }
}

fn compare(op: BinOp, a: &Value, b: &Value) -> bool {
    if let (Value::String(x), Value::String(y)) = (a, b) {
        return match op {
            BinOp::Lt => x < y,
            BinOp::Le => x <= y,
            BinOp::Gt => x > y,
            _ => x >= y,
        };
    }
    let (x, y) = (to_number(a), to_number(b));
    match op {
        BinOp::Lt => x < y,
        BinOp::Le => x <= y,
        BinOp::Gt => x > y,
        _ => x >= y,
    }
}

/// Evaluates `expr`; the error text becomes the data of the `error.execution` event.
pub(crate) fn eval(expr: &Expr, cx: &EvalContext<'_>) -> Result<Value, String> {
    if let Some(n) = number(expr, cx) {
        return Ok(Value::Number(n));
    }
    eval_ref(expr, cx).map(Cow::into_owned)
}

/// The value of an expression that is arithmetic on numbers all the way down (number
/// literals, variables and paths holding numbers, `+ - * / %`, unary minus and plus, the
/// unshadowed math built-ins), computed as the general evaluation would, without its
/// borrowed-or-owned values and error texts. None for anything else (a string, an undefined
/// name, any other operator), which the general evaluation then does from the start.
fn number(expr: &Expr, cx: &EvalContext<'_>) -> Option<f64> {
    match expr {
        Expr::Literal(v) => v.as_f64(),
        Expr::Var(var) => cx.vars.get(var)?.as_f64(),
        Expr::Field(..) => borrowed_path(expr, cx.vars)?.as_f64(),
        Expr::Unary(UnOp::Neg, e) => number(e, cx).map(|x| -x),
        Expr::Unary(UnOp::Plus, e) => number(e, cx),
        Expr::Binary(op @ (BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div | BinOp::Rem), a, b) => {
            let (a, b) = (number(a, cx)?, number(b, cx)?);
            Some(match op {
                BinOp::Add => a + b,
                BinOp::Sub => a - b,
                BinOp::Mul => a * b,
                BinOp::Div => a / b,
                _ => a % b,
            })
        }
        Expr::Call(callee, args) => {
            let f = cx.functions.unshadowed(callee)?;
            let mut first = [f64::NAN; 2];
            let mut fold = f.fold_start();
            for (i, arg) in args.iter().enumerate() {
                let x = number(arg, cx)?;
                if let Some(slot) = first.get_mut(i) {
                    *slot = x;
                }
                fold = f.fold(fold, x);
            }
            f.number(args.len(), first, fold)
        }
        _ => None,
    }
}

/// A field of a value that may be borrowed from the datamodel: borrowing in, borrowing out, so
/// `_event.data.latitude` copies one number, not the event.
fn field<'a>(base: Cow<'a, Value>, name: &str) -> Cow<'a, Value> {
    match base {
        Cow::Borrowed(Value::Object(map)) => {
            map.get(name).map_or(Cow::Owned(Value::Undefined), Cow::Borrowed)
        }
        Cow::Owned(Value::Object(mut map)) => Cow::Owned(map.remove(name).unwrap_or_default()),
        other => Cow::Owned(other.field(name)),
    }
}

/// A plain path (`_event.data.altitude`) read in place: the value it names in the datamodel,
/// or None when it is anything else on the way (a missing variable or key, a non-object),
/// which the general evaluation then handles with its errors and `undefined`s.
fn borrowed_path<'a>(expr: &'a Expr, vars: &'a Vars) -> Option<&'a Value> {
    match expr {
        Expr::Var(var) => vars.get(var),
        Expr::Field(inner, name) => match borrowed_path(inner, vars)? {
            Value::Object(map) => small_map_get(map, name),
            _ => None,
        },
        _ => None,
    }
}

/// A key's value in a map of a few keys (an event's data, `_event` itself): a walk comparing
/// for equality, which mostly stops at the length, is cheaper there than the ordered search of
/// `get`, whose every step compares the text.
fn small_map_get<'a>(map: &'a std::collections::BTreeMap<String, Value>, name: &str) -> Option<&'a Value> {
    if map.len() > SMALL_MAP {
        return map.get(name);
    }
    map.iter().find_map(|(k, v)| (k == name).then_some(v))
}

/// Up to this many keys a map is searched by [`small_map_get`]'s walk.
const SMALL_MAP: usize = 16;

/// The slot a numeric index names in an array of `len` items (a whole number in range).
fn array_slot(len: usize, n: f64) -> Option<usize> {
    (n.fract() == 0.0 && n >= 0.0 && n < len as f64).then_some(n as usize)
}

/// Evaluates `expr`, borrowing from the datamodel where the result is a variable or a part of
/// one; the evaluator's hot path allocates nothing for reads of numbers and fields.
pub(crate) fn eval_ref<'a>(expr: &'a Expr, cx: &EvalContext<'a>) -> Result<Cow<'a, Value>, String> {
    Ok(match expr {
        Expr::Literal(v) => Cow::Borrowed(v),
        Expr::Var(var) => match cx.vars.get(var) {
            Some(v) => Cow::Borrowed(v),
            None => return Err(format!("`{}` is not defined", var.name)),
        },
        Expr::Field(inner, name) => {
            if let Some(v) = borrowed_path(expr, cx.vars) {
                return Ok(Cow::Borrowed(v));
            }
            let base = eval_ref(inner, cx)?;
            if matches!(*base, Value::Undefined | Value::Null) {
                return Err(format!("cannot read field `{name}` of {}", base.type_name()));
            }
            field(base, name)
        }
        Expr::Index(inner, index) => {
            let base = eval_ref(inner, cx)?;
            let index = eval_ref(index, cx)?;
            if matches!(*base, Value::Undefined | Value::Null) {
                return Err(format!("cannot index {}", base.type_name()));
            }
            match (base, &*index) {
                (Cow::Borrowed(Value::Array(items)), Value::Number(n)) => array_slot(items.len(), *n)
                    .and_then(|i| items.get(i))
                    .map_or(Cow::Owned(Value::Undefined), Cow::Borrowed),
                (Cow::Owned(Value::Array(mut items)), Value::Number(n)) => {
                    Cow::Owned(array_slot(items.len(), *n).map(|i| items.swap_remove(i)).unwrap_or_default())
                }
                (base, key) => {
                    let key = key.to_string();
                    field(base, &key)
                }
            }
        }
        other => Cow::Owned(eval_owned(other, cx)?),
    })
}

/// The forms that compute a new value.
fn eval_owned(expr: &Expr, cx: &EvalContext<'_>) -> Result<Value, String> {
    Ok(match expr {
        Expr::Literal(_) | Expr::Var(_) | Expr::Field(..) | Expr::Index(..) => eval(expr, cx)?,
        Expr::Array(items) => Value::Array(items.iter().map(|i| eval(i, cx)).collect::<Result<_, _>>()?),
        Expr::Unary(UnOp::Plus, e) => Value::Number(to_number(&*eval_ref(e, cx)?)),
        Expr::Unary(UnOp::Neg, e) => Value::Number(-to_number(&*eval_ref(e, cx)?)),
        Expr::Unary(UnOp::Not, e) => Value::Bool(!eval_ref(e, cx)?.truthy()),
        Expr::Binary(BinOp::And, a, b) => {
            let a = eval_ref(a, cx)?;
            if a.truthy() { eval(b, cx)? } else { a.into_owned() }
        }
        Expr::Binary(BinOp::Or, a, b) => {
            let a = eval_ref(a, cx)?;
            if a.truthy() { a.into_owned() } else { eval(b, cx)? }
        }
        Expr::Binary(op, a, b) => {
            let (a, b) = (eval_ref(a, cx)?, eval_ref(b, cx)?);
            let (a, b) = (&*a, &*b);
            match op {
                BinOp::Add => match (a, b) {
                    (Value::String(_) | Value::Array(_) | Value::Object(_), _)
                    | (_, Value::String(_) | Value::Array(_) | Value::Object(_)) => {
                        Value::String(format!("{a}{b}"))
                    }
                    _ => Value::Number(to_number(a) + to_number(b)),
                },
                BinOp::Sub => Value::Number(to_number(a) - to_number(b)),
                BinOp::Mul => Value::Number(to_number(a) * to_number(b)),
                BinOp::Div => Value::Number(to_number(a) / to_number(b)),
                BinOp::Rem => Value::Number(to_number(a) % to_number(b)),
                BinOp::Eq => Value::Bool(loose_eq(a, b)),
                BinOp::Ne => Value::Bool(!loose_eq(a, b)),
                BinOp::StrictEq => Value::Bool(a == b),
                BinOp::StrictNe => Value::Bool(a != b),
                BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge => Value::Bool(compare(*op, a, b)),
                // Short-circuit operators returned above; this arm only keeps the match total.
                BinOp::And | BinOp::Or => Value::Undefined,
            }
        }
        Expr::Call(callee, args) => return call(callee, args, cx),
    })
}

fn call(callee: &Callee, args: &[Expr], cx: &EvalContext<'_>) -> Result<Value, String> {
    let name = &*callee.name;
    if name == "In" {
        return match args {
            [arg] => match &*eval_ref(arg, cx)? {
                Value::String(id) => Ok(Value::Bool((cx.in_state)(id))),
                _ => Err("In() takes one state id string".into()),
            },
            _ => Err("In() takes one state id string".into()),
        };
    }
    if let Some(f) = cx.functions.unshadowed(callee) {
        return math(f, name, args.iter().map(|a| eval_ref(a, cx).map(|v| to_number(&v))));
    }
    let values: Vec<Value> = args.iter().map(|a| eval(a, cx)).collect::<Result<_, _>>()?;
    if let Some(f) = cx.functions.get(name) {
        return f(&values).map_err(|e| format!("{name}(): {e}"));
    }
    match callee.math {
        Some(f) => math(f, name, values.iter().map(|v| Ok(to_number(v)))),
        None => Err(format!("unknown function `{name}`")),
    }
}

/// A built-in over its arguments as numbers, taken one by one (an error in any is the call's
/// error): no argument list is built.
fn math(f: MathFn, name: &str, numbers: impl Iterator<Item = Result<f64, String>>) -> Result<Value, String> {
    let mut first = [f64::NAN; 2];
    let mut fold = f.fold_start();
    let mut count = 0;
    for x in numbers {
        let x = x?;
        if let Some(slot) = first.get_mut(count) {
            *slot = x;
        }
        fold = f.fold(fold, x);
        count += 1;
    }
    f.apply(name, count, first, fold)
}

/// Evaluates a guard to its truthiness.
pub(crate) fn eval_bool(expr: &Expr, cx: &EvalContext<'_>) -> Result<bool, String> {
    eval_ref(expr, cx).map(|v| v.truthy())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::parse_expr;

    fn run(text: &str) -> Result<Value, String> {
        let mut vars = Vars::default();
        vars.insert("Var1", Value::Number(2.0));
        vars.insert(
            "_event",
            Value::object([
                ("name", Value::from("pos")),
                ("data", Value::object([("altitude", Value::from(120.0))])),
            ]),
        );
        let functions = Functions::default();
        let in_state = |s: &str| s == "s1";
        let cx = EvalContext { vars: &vars, functions: &functions, in_state: &in_state };
        eval(&parse_expr(text).unwrap(), &cx)
    }

    #[test]
    fn arithmetic_strings_and_fields() {
        assert_eq!(run("Var1 + 1").unwrap(), Value::Number(3.0));
        assert_eq!(run("'a' + Var1").unwrap(), Value::from("a2"));
        assert_eq!(run("7 % 4 - -1").unwrap(), Value::Number(4.0));
        assert_eq!(run("_event.data.altitude >= 100 && _event.name == 'pos'").unwrap(), Value::Bool(true));
        assert_eq!(run("In('s1') && !In('s2')").unwrap(), Value::Bool(true));
        assert_eq!(run("Var1 == '2'").unwrap(), Value::Bool(true));
        assert_eq!(run("Var1 === '2'").unwrap(), Value::Bool(false));
        assert!((run("sqrt(16) + tan(0)").unwrap().as_f64().unwrap() - 4.0).abs() < 1e-12);
        assert_eq!(run("_event.data.missing").unwrap(), Value::Undefined);
    }

    #[test]
    fn errors_are_reported_not_panicked() {
        assert!(run("nope + 1").unwrap_err().contains("nope"));
        assert!(run("_event.data.missing.deeper").is_err());
        assert!(run("frobnicate(1)").unwrap_err().contains("frobnicate"));
    }
}
