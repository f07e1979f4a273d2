//! Expressions of scenario files, parsed once and evaluated by exmex into preassigned slots.
//!
//! [`parse`] reads the text ([`lexer`], then [`parser`] with the usual precedence; the grammar is in [`parser`]),
//! resolves every name ([`names`]), and folds constant subtrees into the tree [`Ast`] ([`tree`]). [`Expression::compile`] then hands exmex the tree written out with every
//! operation parenthesised, so exmex applies the operations in exactly the tree's order. (exmex's own priorities
//! differ from the usual ones: it binds `/` tighter than `*` and unary minus tighter than `^`. Writing every
//! operation out makes them irrelevant.) Variables get internal names `_s0000`, `_s0001`, … in slot order. exmex binds
//! variables in alphabetical order, so its order is the slot order, and each exmex expression carries a slot table
//! that says where every value comes from ([`Input`]). Evaluation gathers the values into a stack buffer and calls
//! exmex: no allocation and no string lookup.
//!
//! exmex evaluates an expression of up to [`MAX_PIECE_LEAVES`] leaves (numbers and variable occurrences) without
//! allocating. A larger tree is split at its root into pieces of at most that size, recombined by the same `f64`
//! operation, so evaluation never allocates and the order of operations stays the tree's.
//!
//! Partial derivatives are taken symbolically on the tree ([`derivative`](mod@derivative)) and compiled the same way, so gradients
//! also evaluate without allocation. An expression that applies a discontinuous function (`signum`, `floor`,
//! `ceil`, `round`, `trunc`) to a variable reports its gradient as not provided.

pub mod derivative;
pub mod error;
pub mod format;
pub mod functions;
pub mod lexer;
pub mod names;
pub mod parser;
pub mod tree;

use exmex::prelude::*;

use derivative::derivative;

pub use error::{ExpressionError, Span};
pub use format::format_number;
pub use functions::{BinaryOperator, FUNCTIONS, FUNCTIONS2, Function, Function2};
pub use lexer::MAX_TOKENS;
pub use names::{CONSTANTS, Resolved, Variable};
pub use parser::{MAX_NESTING, MAX_VARIABLES, parse};
pub use tree::{Ast, Parsed};

/// The largest number of leaves (numbers and variable occurrences) exmex evaluates without allocating (its
/// `N_NODES_ON_STACK`). Larger expressions are split into pieces of at most this size.
pub const MAX_PIECE_LEAVES: usize = 32;

/// Where the value of one variable comes from when an expression is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Input {
    /// Component `k` (0-based) of the subsystem's own state `x_i`.
    State(u32),
    /// The time `t`.
    Time,
    /// Component `component` of the `neighbour`-th neighbour's state, in the subsystem's neighbour list `N_i`.
    NeighbourState {
        /// Position in the neighbour list.
        neighbour: u32,
        /// 0-based component.
        component: u32,
    },
}

/// The values an evaluation reads.
pub trait Inputs {
    /// The value of `input`.
    fn value(&self, input: Input) -> f64;
}

/// One exmex expression of at most [`MAX_PIECE_LEAVES`] leaves, with its slot table.
#[derive(Debug, Clone)]
struct Piece {
    /// Boxed: a `FlatEx` holds its nodes inline (several kB), and the compiled tree is built recursively.
    flat: Box<FlatEx<f64>>,
    inputs: Box<[Input]>,
}

impl Piece {
    #[inline(never)]
    fn new(ast: &Ast, inputs: &[Input]) -> Result<Self, String> {
        let text = exmex_text(ast);
        let flat = FlatEx::<f64>::parse(&text)
            .map(Box::new)
            .map_err(|e| format!("internal error: exmex rejected `{text}`: {e}"))?;
        let inputs = slot_table(&flat, inputs)?;
        if inputs.len() > MAX_PIECE_LEAVES {
            return Err(format!("internal error: a piece of `{text}` has more than {MAX_PIECE_LEAVES} variables"));
        }
        Ok(Self { flat, inputs })
    }

    #[inline]
    fn evaluate<I: Inputs>(&self, inputs: &I) -> f64 {
        let mut buffer = [0.0f64; MAX_PIECE_LEAVES];
        let values = &mut buffer[..self.inputs.len()];
        for (value, input) in values.iter_mut().zip(self.inputs.iter()) {
            *value = inputs.value(*input);
        }
        self.flat.eval(values).expect("the slot table has one value per exmex variable")
    }
}

/// The slot table of an exmex expression: for each of its variables (alphabetical = slot order), the input.
fn slot_table(flat: &FlatEx<f64>, inputs: &[Input]) -> Result<Box<[Input]>, String> {
    flat.var_names()
        .iter()
        .map(|name| {
            name.strip_prefix("_s")
                .and_then(|digits| digits.parse::<usize>().ok())
                .and_then(|slot| inputs.get(slot).copied())
                .ok_or_else(|| format!("internal error: exmex reports an unknown variable `{name}`"))
        })
        .collect()
}

/// The evaluation tree: exmex pieces recombined by `f64` operations where the expression was too large for one.
#[derive(Debug, Clone)]
enum Compiled {
    Constant(f64),
    Piece(Box<Piece>),
    Negate(Box<Compiled>),
    Binary(BinaryOperator, Box<Compiled>, Box<Compiled>),
    Function(Function, Box<Compiled>),
    Function2(Function2, Box<Compiled>, Box<Compiled>),
}

impl Compiled {
    fn new(ast: &Ast, inputs: &[Input]) -> Result<Self, String> {
        if let Ast::Number(v) = ast {
            return Ok(Compiled::Constant(*v));
        }
        if ast.leaves() <= MAX_PIECE_LEAVES {
            return Ok(Compiled::Piece(Box::new(Piece::new(ast, inputs)?)));
        }
        let node = |a: &Ast| Compiled::new(a, inputs).map(Box::new);
        Ok(match ast {
            Ast::Negate(a) => Compiled::Negate(node(a)?),
            Ast::Binary(op, a, b) => Compiled::Binary(*op, node(a)?, node(b)?),
            Ast::Function(f, a) => Compiled::Function(*f, node(a)?),
            Ast::Function2(f, a, b) => Compiled::Function2(*f, node(a)?, node(b)?),
            Ast::Number(_) | Ast::Variable(_) => unreachable!("a leaf fits in one piece"),
        })
    }

    #[inline]
    fn evaluate<I: Inputs>(&self, inputs: &I) -> f64 {
        match self {
            Compiled::Constant(v) => *v,
            Compiled::Piece(piece) => piece.evaluate(inputs),
            Compiled::Negate(a) => -a.evaluate(inputs),
            Compiled::Binary(op, a, b) => op.apply(a.evaluate(inputs), b.evaluate(inputs)),
            Compiled::Function(f, a) => f.apply(a.evaluate(inputs)),
            Compiled::Function2(f, a, b) => f.apply(a.evaluate(inputs), b.evaluate(inputs)),
        }
    }

    fn pieces(&self) -> usize {
        match self {
            Compiled::Constant(_) => 0,
            Compiled::Piece(_) => 1,
            Compiled::Negate(a) | Compiled::Function(_, a) => a.pieces(),
            Compiled::Binary(_, a, b) | Compiled::Function2(_, a, b) => a.pieces() + b.pieces(),
        }
    }
}

/// The tree as exmex text: every operation parenthesised, negative numbers as `(-v)`, variables `_s0000`, ….
/// Non-finite numbers (which only derivatives can fold to, e.g. `d/dx (−2)^x`) are written `(0/0)`, `(1/0)`.
fn exmex_text(ast: &Ast) -> String {
    fn write(ast: &Ast, out: &mut String) {
        match ast {
            Ast::Number(v) if v.is_nan() => out.push_str("(0/0)"),
            Ast::Number(v) if v.is_infinite() => out.push_str(if *v > 0.0 { "(1/0)" } else { "(-(1/0))" }),
            Ast::Number(v) if v.is_sign_negative() => {
                out.push_str("(-");
                out.push_str(&format_number(-v));
                out.push(')');
            }
            Ast::Number(v) => out.push_str(&format_number(*v)),
            Ast::Variable(i) => out.push_str(&format!("_s{i:04}")),
            Ast::Negate(a) => {
                out.push_str("(-");
                write(a, out);
                out.push(')');
            }
            Ast::Binary(op, a, b) => {
                out.push('(');
                write(a, out);
                out.push_str(op.symbol());
                write(b, out);
                out.push(')');
            }
            Ast::Function(f, a) => {
                out.push_str(f.exmex_name());
                out.push('(');
                write(a, out);
                out.push(')');
            }
            Ast::Function2(f, a, b) => {
                out.push('(');
                write(a, out);
                out.push(' ');
                out.push_str(f.name());
                out.push(' ');
                write(b, out);
                out.push(')');
            }
        }
    }
    let mut out = String::new();
    write(ast, &mut out);
    out
}

/// A compiled expression: evaluates without allocation, and gives its partial derivatives (unless it applies a
/// discontinuous function to a variable).
#[derive(Debug, Clone)]
pub struct Expression {
    text: String,
    understood: String,
    inputs: Vec<Input>,
    value: Compiled,
    derivatives: Option<Vec<Compiled>>,
}

impl Expression {
    /// Compiles a parsed expression; `input` says where each of its variables is read from. `text` is the expression
    /// as written (kept for display).
    pub fn compile(text: &str, parsed: &Parsed, input: impl Fn(Variable) -> Input) -> Result<Self, String> {
        let inputs: Vec<Input> = parsed.variables.iter().map(|v| input(*v)).collect();
        let value = Compiled::new(&parsed.ast, &inputs)?;
        let derivatives = (0..inputs.len())
            .map(|k| derivative(&parsed.ast, k))
            .collect::<Option<Vec<Ast>>>()
            .map(|trees| trees.iter().map(|tree| Compiled::new(tree, &inputs)).collect::<Result<Vec<_>, _>>())
            .transpose()?;
        Ok(Self { text: text.to_string(), understood: parsed.understood(), inputs, value, derivatives })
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

    /// Number of exmex expressions evaluation calls (1 for expressions up to [`MAX_PIECE_LEAVES`] leaves, 0 for
    /// constants).
    pub fn piece_count(&self) -> usize {
        self.value.pieces()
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
    /// `false` (calling nothing) when exmex cannot differentiate the expression.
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

    #[test]
    fn the_compiled_tree_is_small() {
        // The tree is built and walked recursively; its nodes must stay a few words.
        assert!(std::mem::size_of::<Compiled>() <= 32, "{}", std::mem::size_of::<Compiled>());
    }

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

    fn resolver(name: &str) -> Result<Resolved, String> {
        if let Some(k) = name.strip_prefix('x').and_then(|k| k.parse::<usize>().ok()) {
            return Ok(Resolved::Variable(Variable::State(k - 1)));
        }
        match name {
            "t" => Ok(Resolved::Variable(Variable::Time)),
            "a.x1" => Ok(Resolved::Variable(Variable::NeighbourState { subsystem: 0, component: 0 })),
            "b.x2" => Ok(Resolved::Variable(Variable::NeighbourState { subsystem: 1, component: 1 })),
            "k" => Ok(Resolved::Constant(0.75)),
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

    fn compile(text: &str) -> (Parsed, Expression) {
        let parsed = parse(text, &resolver).unwrap_or_else(|e| panic!("{text}: {e:?}"));
        let expression = Expression::compile(text, &parsed, input).unwrap();
        (parsed, expression)
    }

    fn reference(parsed: &Parsed, values: &[f64]) -> f64 {
        let variables: Vec<f64> = parsed.variables.iter().map(|v| Flat(values).value(input(*v))).collect();
        parsed.ast.evaluate(&variables)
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
            let (_, expression) = compile(text);
            assert_eq!(expression.evaluate(&Flat(&VALUES)).to_bits(), native.to_bits(), "{text}");
            assert_eq!(expression.piece_count(), 1);
        }
    }

    #[test]
    fn constants_and_derivatives() {
        let (_, constant) = compile("k*4 - 1");
        assert!(constant.is_constant());
        assert_eq!(constant.evaluate(&Flat(&VALUES)), 2.0);
        assert_eq!(constant.piece_count(), 0);
        assert!(constant.gradient(&Flat(&VALUES), |_, _| panic!("no variable")));

        // ∂/∂x1 (x1²·sin x2 + t) = 2 x1 sin x2, ∂/∂x2 = x1² cos x2, ∂/∂t = 1.
        let (_, expression) = compile("x1^2*sin(x2) + t");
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
        let (_, not_smooth) = compile("floor(x1) + x2");
        assert!(!not_smooth.is_differentiable());
        assert!(!not_smooth.gradient(&Flat(&VALUES), |_, _| {}));
    }

    #[test]
    fn large_expressions_are_split_and_keep_their_order() {
        // 40 terms of two leaves each: 80 leaves, more than one exmex piece.
        let text: String = (0..40).map(|k| format!("{}.5*x{}", k % 7, 1 + k % 8)).collect::<Vec<_>>().join(" - ");
        let (parsed, expression) = compile(&text);
        assert!(parsed.ast.leaves() > MAX_PIECE_LEAVES);
        assert!(expression.piece_count() >= 3, "{}", expression.piece_count());
        assert_eq!(expression.evaluate(&Flat(&VALUES)).to_bits(), reference(&parsed, &VALUES).to_bits());
        let mut count = 0;
        assert!(expression.gradient(&Flat(&VALUES), |_, _| count += 1));
        assert_eq!(count, 8);
    }

    /// Random expression text over the grammar, with every kind of node.
    fn expression_text() -> impl Strategy<Value = String> {
        let leaf = prop_oneof![
            (0u32..8).prop_map(|k| format!("x{}", k + 1)),
            Just("t".to_string()),
            Just("a.x1".to_string()),
            Just("b.x2".to_string()),
            Just("k".to_string()),
            (0.0f64..5.0).prop_map(|v| format!("{v}")),
        ];
        leaf.prop_recursive(6, 64, 3, |inner| {
            prop_oneof![
                (inner.clone(), prop_oneof![Just("+"), Just("-"), Just("*"), Just("/"), Just("^")], inner.clone())
                    .prop_map(|(a, op, b)| format!("{a} {op} {b}")),
                (inner.clone(), prop_oneof![Just("+"), Just("-"), Just("*"), Just("/")], inner.clone())
                    .prop_map(|(a, op, b)| format!("({a}) {op} ({b})")),
                inner.clone().prop_map(|a| format!("-{a}")),
                inner.clone().prop_map(|a| format!("-({a})")),
                (
                    prop_oneof![Just("sin"), Just("cos"), Just("exp"), Just("tanh"), Just("abs"), Just("sqrt")],
                    inner.clone()
                )
                    .prop_map(|(f, a)| format!("{f}({a})")),
                (prop_oneof![Just("atan2"), Just("min"), Just("max")], inner.clone(), inner)
                    .prop_map(|(f, a, b)| format!("{f}({a}, {b})")),
            ]
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

        /// exmex, handed the parenthesised tree, computes exactly what the tree says, bit for bit.
        #[test]
        fn exmex_reproduces_the_tree_bit_for_bit(text in expression_text()) {
            let parsed = match parse(&text, &resolver) {
                Ok(parsed) => parsed,
                // Constant subtrees that fold to NaN or inf are rejected; nothing to compare.
                Err(e) => { prop_assert!(e.message.contains("evaluates to"), "{text}: {e:?}"); return Ok(()); }
            };
            let expression = Expression::compile(&text, &parsed, input).unwrap();
            for shift in [0.0, 0.37, -1.1] {
                let values: Vec<f64> = VALUES.iter().map(|v| v + shift).collect();
                let got = expression.evaluate(&Flat(&values));
                let want = reference(&parsed, &values);
                prop_assert!(got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                    "{text}: exmex {got} vs tree {want} (as understood: {})", parsed.understood());
            }
        }
    }
}
