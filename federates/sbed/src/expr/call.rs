//! Function calls in expressions: the math built-ins, resolved when the expression is parsed,
//! and the host's registered functions, looked up by name.
//!
//! A host function shadows a built-in of the same name, so a built-in call goes straight to its
//! arithmetic only while no registered name could shadow one ([`Functions::shadows_math`]);
//! its arguments are evaluated to numbers on the stack, so a guard such as
//! `pow(max(a, b), 2)` allocates nothing.

use std::collections::HashMap;

use crate::Value;
use crate::interp::SharedFn;

/// The callee of a call expression: the name as written, and the built-in it names, if any.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Callee {
    pub(crate) name: crate::model::Sym,
    pub(crate) math: Option<MathFn>,
}

impl Callee {
    pub(crate) fn new(name: crate::model::Sym) -> Callee {
        let math = MathFn::named(&name);
        Callee { name, math }
    }
}

/// The host's functions by name, as the interpreter holds them.
#[derive(Default, Clone)]
pub(crate) struct Functions {
    by_name: HashMap<String, SharedFn>,
    /// Some registered name is also a built-in's (`max`, `Math.max`): calls then look the name
    /// up first, as they would without the built-in shortcut.
    shadows_math: bool,
}

impl Functions {
    pub(crate) fn insert(&mut self, name: String, f: SharedFn) {
        self.shadows_math |= MathFn::named(&name).is_some();
        self.by_name.insert(name, f);
    }

    pub(crate) fn get(&self, name: &str) -> Option<&SharedFn> {
        self.by_name.get(name)
    }

    /// The built-in a call runs without a name lookup, if nothing registered shadows it.
    pub(crate) fn unshadowed(&self, callee: &Callee) -> Option<MathFn> {
        if self.shadows_math { None } else { callee.math }
    }
}

/// The number built-ins (also reachable as `Math.<name>`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum MathFn {
    Sqrt,
    Abs,
    Sin,
    Cos,
    Tan,
    Atan,
    Floor,
    Ceil,
    Round,
    ToRadians,
    ToDegrees,
    Atan2,
    Pow,
    Hypot,
    Min,
    Max,
}

impl MathFn {
    pub(crate) fn named(name: &str) -> Option<MathFn> {
        Some(match name.strip_prefix("Math.").unwrap_or(name) {
            "sqrt" => MathFn::Sqrt,
            "abs" => MathFn::Abs,
            "sin" => MathFn::Sin,
            "cos" => MathFn::Cos,
            "tan" => MathFn::Tan,
            "atan" => MathFn::Atan,
            "floor" => MathFn::Floor,
            "ceil" => MathFn::Ceil,
            "round" => MathFn::Round,
            "toRadians" => MathFn::ToRadians,
            "toDegrees" => MathFn::ToDegrees,
            "atan2" => MathFn::Atan2,
            "pow" => MathFn::Pow,
            "hypot" => MathFn::Hypot,
            "min" => MathFn::Min,
            "max" => MathFn::Max,
            _ => return None,
        })
    }

    /// Applies the function to `count` arguments: `first` holds the first two (as numbers),
    /// `fold` the running min or max of all of them. `name` is the call's name, for errors.
    pub(crate) fn apply(self, name: &str, count: usize, first: [f64; 2], fold: f64) -> Result<Value, String> {
        if let Some(n) = self.number(count, first, fold) {
            return Ok(Value::Number(n));
        }
        let short = name.strip_prefix("Math.").unwrap_or(name);
        Err(match self.arity() {
            Some(1) => format!("{short}() takes 1 argument, got {count}"),
            Some(n) => format!("{short}() takes {n} arguments, got {count}"),
            // ECMAScript's Math.min() is +Infinity; this language has always refused it.
            None => format!("unknown function `{name}`"),
        })
    }

    /// The number of arguments the function takes; None for min and max (one or more).
    fn arity(self) -> Option<usize> {
        match self {
            MathFn::Atan2 | MathFn::Pow | MathFn::Hypot => Some(2),
            MathFn::Min | MathFn::Max => None,
            _ => Some(1),
        }
    }

    /// [`MathFn::apply`]'s result when the arguments fit; None when their count is wrong.
    pub(crate) fn number(self, count: usize, first: [f64; 2], fold: f64) -> Option<f64> {
        let [x, y] = first;
        match self.arity() {
            Some(n) if n != count => return None,
            None if count == 0 => return None,
            _ => {}
        }
        Some(match self {
            MathFn::Sqrt => x.sqrt(),
            MathFn::Abs => x.abs(),
            MathFn::Sin => x.sin(),
            MathFn::Cos => x.cos(),
            MathFn::Tan => x.tan(),
            MathFn::Atan => x.atan(),
            MathFn::Floor => x.floor(),
            MathFn::Ceil => x.ceil(),
            MathFn::Round => x.round(),
            MathFn::ToRadians => x.to_radians(),
            MathFn::ToDegrees => x.to_degrees(),
            MathFn::Atan2 => x.atan2(y),
            MathFn::Pow => x.powf(y),
            MathFn::Hypot => x.hypot(y),
            MathFn::Min | MathFn::Max => fold,
        })
    }

    /// The start of the fold over the arguments: min and max fold from the infinities.
    pub(crate) fn fold_start(self) -> f64 {
        match self {
            MathFn::Max => f64::NEG_INFINITY,
            _ => f64::INFINITY,
        }
    }

    /// One step of the fold (only min and max use it).
    pub(crate) fn fold(self, acc: f64, x: f64) -> f64 {
        match self {
            MathFn::Min => f64::min(acc, x),
            MathFn::Max => f64::max(acc, x),
            _ => acc,
        }
    }
}
