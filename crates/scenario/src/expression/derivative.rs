//! Symbolic partial derivatives of a parsed expression tree.
//!
//! The rules are the textbook ones, built with simplifying constructors (`0·a = 0`, `1·a = a`, `a + 0 = a`, constants
//! folded), so derivatives stay about the size of the expression. Functions that are Lipschitz but not everywhere
//! differentiable get their almost-everywhere derivative: `abs' = signum`, and `min`/`max` the derivative of the
//! argument that is selected (the average where they tie). The discontinuous `signum`, `floor`, `ceil`, `round`
//! and `trunc` have no useful derivative for a Lipschitz estimate, so an expression using them on a variable has
//! no gradient.
//!
//! A derivative is a tree like any expression's, compiled into a [`Program`](super::program::Program) the same way.

use super::functions::{BinaryOperator, Function, Function2};
use super::tree::Ast;

/// ∂ast/∂(variable `variable`), or `None` when the expression applies a discontinuous function to that variable.
pub fn derivative(ast: &Ast, variable: usize) -> Option<Ast> {
    if !contains(ast, variable) {
        return Some(Ast::Number(0.0));
    }
    Some(match ast {
        Ast::Number(_) => Ast::Number(0.0),
        Ast::Variable(v) => Ast::Number(if *v == variable { 1.0 } else { 0.0 }),
        Ast::Negate(a) => negate(derivative(a, variable)?),
        Ast::Binary(op, a, b) => {
            let (da, db) = (derivative(a, variable)?, derivative(b, variable)?);
            let (a, b) = (a.as_ref().clone(), b.as_ref().clone());
            match op {
                BinaryOperator::Add => add(da, db),
                BinaryOperator::Subtract => subtract(da, db),
                BinaryOperator::Multiply => add(multiply(da, b.clone()), multiply(a, db)),
                BinaryOperator::Divide => {
                    subtract(divide(da, b.clone()), divide(multiply(a, db), multiply(b.clone(), b)))
                }
                BinaryOperator::Power => {
                    if !contains(&b, variable) {
                        // d(a^c) = c·a^(c−1)·da
                        multiply(multiply(b.clone(), power(a, subtract(b, Ast::Number(1.0)))), da)
                    } else if !contains(&a, variable) {
                        // d(c^b) = c^b·ln(c)·db
                        multiply(multiply(power(a.clone(), b), call(Function::Ln, a)), db)
                    } else {
                        // d(a^b) = a^b·(db·ln a + b·da/a)
                        let rate = add(
                            multiply(db, call(Function::Ln, a.clone())),
                            divide(multiply(b.clone(), da), a.clone()),
                        );
                        multiply(power(a, b), rate)
                    }
                }
            }
        }
        Ast::Function(f, a) => {
            let da = derivative(a, variable)?;
            let a = a.as_ref().clone();
            let square = |x: Ast| multiply(x.clone(), x);
            let outer = match f {
                Function::Sin => call(Function::Cos, a),
                Function::Cos => negate(call(Function::Sin, a)),
                Function::Tan => add(Ast::Number(1.0), square(call(Function::Tan, a))),
                Function::Asin => divide(Ast::Number(1.0), call(Function::Sqrt, subtract(Ast::Number(1.0), square(a)))),
                Function::Acos => {
                    negate(divide(Ast::Number(1.0), call(Function::Sqrt, subtract(Ast::Number(1.0), square(a)))))
                }
                Function::Atan => divide(Ast::Number(1.0), add(Ast::Number(1.0), square(a))),
                Function::Sinh => call(Function::Cosh, a),
                Function::Cosh => call(Function::Sinh, a),
                Function::Tanh => subtract(Ast::Number(1.0), square(call(Function::Tanh, a))),
                Function::Asinh => divide(Ast::Number(1.0), call(Function::Sqrt, add(square(a), Ast::Number(1.0)))),
                Function::Acosh => {
                    divide(Ast::Number(1.0), call(Function::Sqrt, subtract(square(a), Ast::Number(1.0))))
                }
                Function::Atanh => divide(Ast::Number(1.0), subtract(Ast::Number(1.0), square(a))),
                Function::Exp => call(Function::Exp, a),
                Function::Ln => divide(Ast::Number(1.0), a),
                Function::Log2 => divide(Ast::Number(1.0), multiply(a, Ast::Number(std::f64::consts::LN_2))),
                Function::Log10 => divide(Ast::Number(1.0), multiply(a, Ast::Number(std::f64::consts::LN_10))),
                Function::Sqrt => divide(Ast::Number(1.0), multiply(Ast::Number(2.0), call(Function::Sqrt, a))),
                Function::Cbrt => divide(Ast::Number(1.0), multiply(Ast::Number(3.0), square(call(Function::Cbrt, a)))),
                Function::Abs => call(Function::Signum, a),
                Function::Signum | Function::Floor | Function::Ceil | Function::Round | Function::Trunc => return None,
            };
            multiply(outer, da)
        }
        Ast::Function2(f, a, b) => {
            let (da, db) = (derivative(a, variable)?, derivative(b, variable)?);
            let (a, b) = (a.as_ref().clone(), b.as_ref().clone());
            match f {
                // ∂ atan2(y, x) = (x·dy − y·dx)/(x² + y²)
                Function2::Atan2 => divide(
                    subtract(multiply(b.clone(), da), multiply(a.clone(), db)),
                    add(multiply(b.clone(), b), multiply(a.clone(), a)),
                ),
                // min: da where a < b, db where b < a, the average where they tie; max the other way round.
                Function2::Min | Function2::Max => {
                    let selector = if *f == Function2::Min { subtract(b, a) } else { subtract(a, b) };
                    add(
                        multiply(Ast::Number(0.5), add(da.clone(), db.clone())),
                        multiply(multiply(Ast::Number(0.5), call(Function::Signum, selector)), subtract(da, db)),
                    )
                }
            }
        }
    })
}

/// True when `ast` reads variable `variable`.
pub fn contains(ast: &Ast, variable: usize) -> bool {
    match ast {
        Ast::Number(_) => false,
        Ast::Variable(v) => *v == variable,
        Ast::Negate(a) | Ast::Function(_, a) => contains(a, variable),
        Ast::Binary(_, a, b) | Ast::Function2(_, a, b) => contains(a, variable) || contains(b, variable),
    }
}

fn number(ast: &Ast) -> Option<f64> {
    match ast {
        Ast::Number(v) => Some(*v),
        _ => None,
    }
}

fn is(ast: &Ast, value: f64) -> bool {
    number(ast) == Some(value)
}

fn binary(op: BinaryOperator, a: Ast, b: Ast) -> Ast {
    match (number(&a), number(&b)) {
        (Some(x), Some(y)) => Ast::Number(op.apply(x, y)),
        _ => Ast::Binary(op, Box::new(a), Box::new(b)),
    }
}

fn negate(a: Ast) -> Ast {
    match a {
        Ast::Number(v) => Ast::Number(-v),
        Ast::Negate(inner) => *inner,
        other => Ast::Negate(Box::new(other)),
    }
}

fn add(a: Ast, b: Ast) -> Ast {
    if is(&a, 0.0) {
        b
    } else if is(&b, 0.0) {
        a
    } else {
        binary(BinaryOperator::Add, a, b)
    }
}

fn subtract(a: Ast, b: Ast) -> Ast {
    if is(&b, 0.0) {
        a
    } else if is(&a, 0.0) {
        negate(b)
    } else {
        binary(BinaryOperator::Subtract, a, b)
    }
}

fn multiply(a: Ast, b: Ast) -> Ast {
    if is(&a, 0.0) || is(&b, 0.0) {
        Ast::Number(0.0)
    } else if is(&a, 1.0) {
        b
    } else if is(&b, 1.0) {
        a
    } else if is(&a, -1.0) {
        negate(b)
    } else if is(&b, -1.0) {
        negate(a)
    } else {
        binary(BinaryOperator::Multiply, a, b)
    }
}

fn divide(a: Ast, b: Ast) -> Ast {
    if is(&a, 0.0) {
        Ast::Number(0.0)
    } else if is(&b, 1.0) {
        a
    } else {
        binary(BinaryOperator::Divide, a, b)
    }
}

fn power(a: Ast, b: Ast) -> Ast {
    if is(&b, 1.0) {
        a
    } else if is(&b, 0.0) {
        Ast::Number(1.0)
    } else {
        binary(BinaryOperator::Power, a, b)
    }
}

fn call(f: Function, a: Ast) -> Ast {
    match a {
        Ast::Number(v) => Ast::Number(f.apply(v)),
        other => Ast::Function(f, Box::new(other)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expression::program::evaluate_tree;
    use crate::expression::{Resolved, Variable, parse};

    fn resolver(name: &str) -> Result<Resolved, String> {
        match name {
            "x" => Ok(Resolved::Variable(Variable::State(0))),
            "y" => Ok(Resolved::Variable(Variable::State(1))),
            other => Err(format!("unknown `{other}`")),
        }
    }

    /// Every rule against a central difference, at points away from kinks and singularities.
    #[test]
    fn derivatives_match_central_differences() {
        let expressions = [
            "x*y + 3*x - y/2",
            "x/y",
            "x^3 - 2^y + x^y",
            "-sin(x)*cos(y) + tan(x*y)",
            "asin(x/3) + acos(y/3) + atan(x*y)",
            "sinh(x) + cosh(y) + tanh(x - y)",
            "asinh(x) + acosh(y + 3) + atanh(x/2)",
            "exp(x*y) + ln(y + 3) + log2(x + 2) + log10(y + 4)",
            "sqrt(x + 2) + cbrt(y + 5)",
            "abs(x - 0.1) * y",
            "atan2(y, x) + min(x, y) + max(x*x, y)",
            "x^2*sin(y) + 1",
        ];
        let points = [(0.7, 1.3), (0.4, 2.1), (1.1, 0.6)];
        for text in expressions {
            let parsed = parse(text, &resolver).unwrap();
            for variable in 0..parsed.variables.len() {
                let d = derivative(&parsed.ast, variable).unwrap_or_else(|| panic!("{text}"));
                for (x, y) in points {
                    let at = |dx: f64| {
                        let mut values: Vec<f64> =
                            parsed.variables.iter().map(|v| if *v == Variable::State(0) { x } else { y }).collect();
                        values[variable] += dx;
                        values
                    };
                    let h = 1e-6;
                    let numeric =
                        (evaluate_tree(&parsed.ast, &at(h)) - evaluate_tree(&parsed.ast, &at(-h))) / (2.0 * h);
                    let symbolic = evaluate_tree(&d, &at(0.0));
                    assert!(
                        (symbolic - numeric).abs() < 1e-6 * numeric.abs().max(1.0),
                        "∂({text})/∂{} at ({x}, {y}): {symbolic} vs {numeric}",
                        parsed.names[variable]
                    );
                }
            }
        }
    }

    #[test]
    fn simplification_keeps_derivatives_small() {
        let parsed = parse("3*x + y", &resolver).unwrap();
        assert_eq!(derivative(&parsed.ast, 0), Some(Ast::Number(3.0)));
        let parsed = parse("x*x", &resolver).unwrap();
        // d(x·x) = x + x
        assert_eq!(
            derivative(&parsed.ast, 0),
            Some(Ast::Binary(BinaryOperator::Add, Box::new(Ast::Variable(0)), Box::new(Ast::Variable(0))))
        );
        let parsed = parse("floor(x) + y", &resolver).unwrap();
        assert_eq!(derivative(&parsed.ast, 0), None, "floor jumps: no derivative for a Lipschitz estimate");
        assert_eq!(derivative(&parsed.ast, 1), Some(Ast::Number(1.0)), "the other variable is unaffected");
    }
}
