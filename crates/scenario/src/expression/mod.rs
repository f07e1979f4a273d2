//! Expressions of scenario files: parsed once into a tree, compiled into flat programs, evaluated without
//! allocation and without name lookup.
//!
//! * [`parse`] reads the text ([`lexer`], then [`parser`] with the usual precedence; the grammar is in [`parser`]),
//!   resolves every name ([`names`]) and folds constant subtrees, giving the tree [`Ast`] ([`tree`]). Every error
//!   carries the span of the bad token ([`error`]); a constant that folds to an infinite or NaN value (`1/0`,
//!   `exp(1000)`) is an error there.
//! * [`Expression::compile`] compiles the tree into a [`Program`] ([`program`]): a flat list of instructions for
//!   the accumulator machine of [`machine`], with numbers and inputs ([`Input`]) resolved, run on a fixed-size stack
//!   on the call stack. The machine is the only evaluator. It applies every operation of the tree once, in the
//!   tree's order, with the `f64` function constant folding uses ([`functions`]), so a file computes exactly what
//!   the same formula written in Rust computes, to the last bit (`x^2` is `powf`, `sin` is `f64::sin`; only the
//!   sign and payload of a NaN are left unspecified, as Rust leaves them). A value that becomes infinite or NaN
//!   during a run (`1/x1` at `x1 = 0`) is returned as it is; the simulator reports it as a divergence.
//! * Partial derivatives are taken symbolically on the tree ([`derivative`](mod@derivative)) and compiled into
//!   programs the same way, so gradients also evaluate without allocation. An expression that applies a
//!   discontinuous function (`signum`, `floor`, `ceil`, `round`, `trunc`) to a variable reports its gradient as not
//!   provided.
//! * [`format`](mod@format) writes a tree back as text, every operation parenthesised (what `resilient check` shows).

pub mod derivative;
pub mod error;
pub mod format;
pub mod functions;
pub mod lexer;
pub mod machine;
pub mod names;
pub mod parser;
pub mod program;
pub mod tree;

pub use error::{ExpressionError, Span};
pub use functions::{BinaryOperator, FUNCTIONS, FUNCTIONS2, Function, Function2};
pub use lexer::MAX_TOKENS;
pub use machine::{Input, Inputs};
pub use names::{CONSTANTS, Resolved, Variable};
pub use parser::{MAX_NESTING, MAX_VARIABLES, parse};
pub use program::{MAX_STACK, Program};
pub use tree::{Ast, Parsed};

use derivative::derivative;

/// A compiled expression: evaluates without allocation, and gives its partial derivatives (unless it applies a
/// discontinuous function to a variable).
#[derive(Debug, Clone)]
pub struct Expression {
    text: Box<str>,
    understood: Box<str>,
    inputs: Box<[Input]>,
    value: Program,
    /// ∂/∂`inputs[k]` for every k, or `None` when not differentiable.
    derivatives: Option<Box<[Program]>>,
}

impl Expression {
    /// Compiles a parsed expression; `input` says where each of its variables is read from. `text` is the expression
    /// as written (kept for display).
    pub fn compile(text: &str, parsed: &Parsed, input: impl Fn(Variable) -> Input) -> Result<Self, String> {
        let inputs: Box<[Input]> = parsed.variables.iter().map(|v| input(*v)).collect();
        let value = Program::compile(&parsed.ast, &inputs)?;
        let derivatives = (0..inputs.len())
            .map(|k| derivative(&parsed.ast, k))
            .collect::<Option<Vec<Ast>>>()
            .map(|trees| trees.iter().map(|tree| Program::compile(tree, &inputs)).collect::<Result<Box<[_]>, _>>())
            .transpose()?;
        Ok(Self { text: text.into(), understood: parsed.understood().into(), inputs, value, derivatives })
    }

    /// The expression as written in the file.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The expression as understood: every operation parenthesised, parameters replaced by their values.
    pub fn understood(&self) -> &str {
        &self.understood
    }

    /// The distinct inputs the expression reads, in slot order.
    pub fn inputs(&self) -> &[Input] {
        &self.inputs
    }

    /// True when the expression reads no variable.
    pub fn is_constant(&self) -> bool {
        self.inputs.is_empty()
    }

    /// The program that computes the value.
    pub fn program(&self) -> &Program {
        &self.value
    }

    /// The programs of the partial derivatives, one per input (in the order of [`Expression::inputs`]), or `None`
    /// when the expression is not differentiable.
    pub fn derivative_programs(&self) -> Option<&[Program]> {
        self.derivatives.as_deref()
    }

    /// True when the partial derivatives are available (no discontinuous function of a variable).
    pub fn is_differentiable(&self) -> bool {
        self.derivatives.is_some()
    }

    /// Evaluates the expression, reading its variables from `inputs`. Allocation-free.
    #[inline]
    pub fn evaluate<I: Inputs>(&self, inputs: &I) -> f64 {
        self.value.evaluate(inputs)
    }

    /// Calls `sink(input, ∂f/∂input)` for every variable the expression reads and returns `true`, or returns
    /// `false` (calling nothing) when the expression is not differentiable. Allocation-free.
    pub fn gradient<I: Inputs>(&self, inputs: &I, mut sink: impl FnMut(Input, f64)) -> bool {
        let Some(derivatives) = &self.derivatives else {
            return false;
        };
        for (derivative, input) in derivatives.iter().zip(&self.inputs) {
            sink(*input, derivative.evaluate(inputs));
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Inputs laid out as `State(k)` → `values[k]`, `Time` → `values[8]`, neighbour `(j, c)` → `values[9 + 2j + c]`.
    struct Flat<'a>(&'a [f64]);
    impl Inputs for Flat<'_> {
        fn value(&self, input: Input) -> f64 {
            match input {
                Input::State(k) => self.0[k as usize],
                Input::Time => self.0[8],
                Input::NeighbourState { neighbour, component } => {
                    self.0[9 + 2 * neighbour as usize + component as usize]
                }
            }
        }
    }

    /// The value of parameter `k`.
    const K: f64 = 0.75;

    fn resolver(name: &str) -> Result<Resolved, String> {
        if let Some(k) = name.strip_prefix('x').and_then(|k| k.parse::<usize>().ok()) {
            return Ok(Resolved::Variable(Variable::State(k - 1)));
        }
        match name {
            "t" => Ok(Resolved::Variable(Variable::Time)),
            "a.x1" => Ok(Resolved::Variable(Variable::NeighbourState { subsystem: 0, component: 0 })),
            "b.x2" => Ok(Resolved::Variable(Variable::NeighbourState { subsystem: 1, component: 1 })),
            "k" => Ok(Resolved::Constant(K)),
            other => Err(format!("unknown name `{other}`")),
        }
    }

    fn input(variable: Variable) -> Input {
        match variable {
            Variable::State(k) => Input::State(k as u32),
            Variable::Time => Input::Time,
            Variable::NeighbourState { subsystem, component } => {
                Input::NeighbourState { neighbour: subsystem as u32, component: component as u32 }
            }
        }
    }

    fn compile(text: &str) -> Expression {
        let parsed = parse(text, &resolver).unwrap_or_else(|e| panic!("{text}: {e:?}"));
        Expression::compile(text, &parsed, input).unwrap()
    }

    const VALUES: [f64; 13] = [0.7, -1.3, 2.1, 0.4, -0.9, 1.7, 0.2, -2.2, 1.25, 0.33, -0.8, 1.9, -0.15];

    #[test]
    fn the_papers_terms_evaluate_as_native_code() {
        let (x1, x2) = (VALUES[0], VALUES[1]);
        let k = 15.0 * 10.0 * 0.5 / 9.81;
        for (text, native) in [
            ("-(15*10*0.5/9.81)*sin(x1) - (2/9.81)*x2", -k * x1.sin() - 2.0 / 9.81 * x2),
            ("x1*cos(x2*x2)", x1 * (x2 * x2).cos()),
            ("0.5*x1*x2", 0.5 * x1 * x2),
            ("x1*x2*x2", x1 * x2 * x2),
            ("cos(0.5*exp(x1))", (0.5 * x1.exp()).cos()),
            ("a.x1*b.x2 + sin(t)", VALUES[9] * VALUES[12] + VALUES[8].sin()),
        ] {
            let expression = compile(text);
            assert_eq!(expression.evaluate(&Flat(&VALUES)).to_bits(), native.to_bits(), "{text}");
        }
    }

    #[test]
    fn constants_and_derivatives() {
        let constant = compile("k*4 - 1");
        assert!(constant.is_constant());
        assert_eq!(constant.evaluate(&Flat(&VALUES)), 2.0);
        assert_eq!(constant.program().len(), 1);
        assert!(constant.gradient(&Flat(&VALUES), |_, _| panic!("no variable")));

        // ∂/∂x1 (x1²·sin x2 + t) = 2 x1 sin x2, ∂/∂x2 = x1² cos x2, ∂/∂t = 1.
        let expression = compile("x1^2*sin(x2) + t");
        let (x1, x2) = (VALUES[0], VALUES[1]);
        let mut seen = Vec::new();
        assert!(expression.gradient(&Flat(&VALUES), |input, d| seen.push((input, d))));
        assert_eq!(seen.len(), 3);
        for (input, d) in seen {
            let expected = match input {
                Input::State(0) => 2.0 * x1 * x2.sin(),
                Input::State(1) => x1 * x1 * x2.cos(),
                Input::Time => 1.0,
                other => panic!("{other:?}"),
            };
            assert!((d - expected).abs() < 1e-14, "{input:?}: {d} vs {expected}");
        }
        let not_smooth = compile("floor(x1) + x2");
        assert!(!not_smooth.is_differentiable());
        assert!(not_smooth.derivative_programs().is_none());
        assert!(!not_smooth.gradient(&Flat(&VALUES), |_, _| {}));
    }

    #[test]
    fn long_expressions_keep_their_order() {
        // 40 products: ((t0 − t1) − t2) − … with t_k = (k mod 7 + 0.5)·x_(1 + k mod 8), as Rust computes it.
        let text: String = (0..40).map(|k| format!("{}.5*x{}", k % 7, 1 + k % 8)).collect::<Vec<_>>().join(" - ");
        let term = |k: usize| ((k % 7) as f64 + 0.5) * VALUES[k % 8];
        let native = (1..40).fold(term(0), |sum, k| sum - term(k));
        let expression = compile(&text);
        assert_eq!(expression.evaluate(&Flat(&VALUES)).to_bits(), native.to_bits());
        assert_eq!(expression.program().stack(), 1, "a left-leaning sum keeps one partial sum on the stack");
        let mut count = 0;
        assert!(expression.gradient(&Flat(&VALUES), |_, _| count += 1));
        assert_eq!(count, 8);
    }

    /// An expression generated for the cross-check: its text, and its value computed by Rust code that shares
    /// nothing with the parser or the evaluator.
    #[derive(Debug, Clone)]
    enum Term {
        Name(&'static str),
        Number(f64),
        Negate(Box<Term>),
        Binary(&'static str, Box<Term>, Box<Term>),
        Call(&'static str, Box<Term>),
        Call2(&'static str, Box<Term>, Box<Term>),
    }

    impl Term {
        /// The text, operands of operators in parentheses unless they are names, numbers or calls.
        fn text(&self) -> String {
            let operand = |t: &Term| match t {
                Term::Negate(_) | Term::Binary(..) => format!("({})", t.text()),
                _ => t.text(),
            };
            match self {
                Term::Name(name) => name.to_string(),
                Term::Number(v) => format!("{v}"),
                Term::Negate(a) => format!("-{}", operand(a)),
                Term::Binary(op, a, b) => format!("{} {op} {}", operand(a), operand(b)),
                Term::Call(f, a) => format!("{f}({})", a.text()),
                Term::Call2(f, a, b) => format!("{f}({}, {})", a.text(), b.text()),
            }
        }

        fn native(&self, values: &[f64]) -> f64 {
            match self {
                Term::Name(name) => match *name {
                    "t" => values[8],
                    "a.x1" => values[9],
                    "b.x2" => values[12],
                    "k" => K,
                    x => values[x[1..].parse::<usize>().unwrap() - 1],
                },
                Term::Number(v) => *v,
                Term::Negate(a) => -a.native(values),
                Term::Binary(op, a, b) => {
                    let (a, b) = (a.native(values), b.native(values));
                    match *op {
                        "+" => a + b,
                        "-" => a - b,
                        "*" => a * b,
                        "/" => a / b,
                        "^" => a.powf(b),
                        other => unreachable!("{other}"),
                    }
                }
                Term::Call(f, a) => {
                    let a = a.native(values);
                    match *f {
                        "sin" => a.sin(),
                        "cos" => a.cos(),
                        "tan" => a.tan(),
                        "exp" => a.exp(),
                        "ln" => a.ln(),
                        "tanh" => a.tanh(),
                        "abs" => a.abs(),
                        "sqrt" => a.sqrt(),
                        "atan" => a.atan(),
                        "floor" => a.floor(),
                        other => unreachable!("{other}"),
                    }
                }
                Term::Call2(f, a, b) => {
                    let (a, b) = (a.native(values), b.native(values));
                    match *f {
                        "atan2" => a.atan2(b),
                        "min" => a.min(b),
                        "max" => a.max(b),
                        other => unreachable!("{other}"),
                    }
                }
            }
        }
    }

    /// Random expressions over the grammar, with every kind of node, nested up to 8 levels.
    fn term() -> impl Strategy<Value = Term> {
        let leaf = prop_oneof![
            prop_oneof![
                Just("x1"),
                Just("x2"),
                Just("x3"),
                Just("x8"),
                Just("t"),
                Just("a.x1"),
                Just("b.x2"),
                Just("k")
            ]
            .prop_map(Term::Name),
            prop_oneof![(0.0f64..5.0), Just(0.0), Just(1.0), Just(2.0)].prop_map(Term::Number),
        ];
        leaf.prop_recursive(8, 96, 2, |inner| {
            prop_oneof![
                3 => (prop_oneof![Just("+"), Just("-"), Just("*"), Just("/"), Just("^")], inner.clone(), inner.clone())
                    .prop_map(|(op, a, b)| Term::Binary(op, Box::new(a), Box::new(b))),
                1 => inner.clone().prop_map(|a| Term::Negate(Box::new(a))),
                1 => (
                    prop_oneof![
                        Just("sin"),
                        Just("cos"),
                        Just("tan"),
                        Just("exp"),
                        Just("ln"),
                        Just("tanh"),
                        Just("abs"),
                        Just("sqrt"),
                        Just("atan"),
                        Just("floor")
                    ],
                    inner.clone()
                )
                    .prop_map(|(f, a)| Term::Call(f, Box::new(a))),
                1 => (prop_oneof![Just("atan2"), Just("min"), Just("max")], inner.clone(), inner)
                    .prop_map(|(f, a, b)| Term::Call2(f, Box::new(a), Box::new(b))),
            ]
        })
    }

    /// A value of an input: ordinary, or one where operations reach their edges (0, −0, 1, large).
    fn value() -> impl Strategy<Value = f64> {
        prop_oneof![6 => -3.0f64..3.0, 1 => Just(0.0), 1 => Just(-0.0), 1 => Just(1.0), 1 => Just(-1e3)]
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

        /// The program computes what the same formula written as Rust code computes, bit for bit, at random
        /// inputs. A NaN matches any NaN: Rust leaves the sign and payload of a NaN result unspecified (the
        /// compiler may swap the operands of `a + b`, which picks the other NaN), so no evaluator can promise them.
        #[test]
        fn programs_compute_what_rust_computes_bit_for_bit(
            term in term(),
            values in proptest::collection::vec(value(), 13),
        ) {
            let text = term.text();
            let parsed = match parse(&text, &resolver) {
                Ok(parsed) => parsed,
                // Constant subtrees that fold to NaN or inf are refused; nothing to compare.
                Err(e) => {
                    prop_assert!(e.message.contains("evaluates to"), "{text}: {e:?}");
                    return Ok(());
                }
            };
            let expression = Expression::compile(&text, &parsed, input).unwrap();
            let got = expression.evaluate(&Flat(&values));
            let want = term.native(&values);
            prop_assert!(got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                "{text} at {values:?}: program {got} vs Rust {want} (as understood: {})", parsed.understood());
        }
    }
}
