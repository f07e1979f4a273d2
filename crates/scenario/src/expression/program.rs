//! The compiler: an expression tree as a flat [`Program`] for the [`machine`](super::machine), with numbers and
//! inputs ([`Input`]) resolved, so evaluation looks up no name and allocates nothing.
//!
//! Every operation of the tree becomes one instruction that applies it once, to the same operands in the same order
//! (left operand first), so the program computes exactly the tree's value, bit for bit. Only the order in which the
//! two operands of an operation are *computed* may differ from the text: the operand that needs more stack is
//! computed first (Sethi–Ullman order), which changes no value (operations have no side effects) and bounds the
//! stack by log₂ of the number of leaves. Each program is checked when it is compiled: it pops no empty stack and
//! stays within the stack it runs on, so evaluation indexes a fixed-size array on the call stack and cannot panic.

use super::machine::{Form, Input, Inputs, Instruction, Operation, run};
use super::tree::Ast;

/// The deepest stack any program may need: more than any tree can (its need is at most log₂ of its leaves).
pub const MAX_STACK: usize = 64;

/// The stack of programs of fewer than [`SMALL_PROGRAM`] instructions: a tree of fewer than 2⁸ leaves needs at most 7
/// values on the stack, so a smaller array to set up per evaluation suffices.
const SMALL_STACK: usize = 8;

/// Programs shorter than this run on [`SMALL_STACK`].
const SMALL_PROGRAM: usize = 1 << SMALL_STACK;

/// A compiled expression: a flat list of instructions.
#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    code: Box<[Instruction]>,
}

/// The size (nodes) of a subtree and the stack it needs when computed with nothing to keep, stored in post-order.
#[derive(Debug, Clone, Copy)]
struct Shape {
    size: usize,
    need: usize,
}

/// A leaf: a number or an input.
#[derive(Debug, Clone, Copy)]
enum Leaf {
    Number(f64),
    Input(Input),
}

/// Records the shapes of `ast`'s subtrees in post-order (children before their parent); returns the root's.
fn shapes(ast: &Ast, out: &mut Vec<Shape>) -> Shape {
    let shape = match ast {
        Ast::Number(_) | Ast::Variable(_) => Shape { size: 1, need: 0 },
        Ast::Negate(a) | Ast::Function(_, a) => {
            let a = shapes(a, out);
            Shape { size: a.size + 1, need: a.need }
        }
        Ast::Binary(_, a, b) | Ast::Function2(_, a, b) => {
            let (sa, sb) = (shapes(a, out), shapes(b, out));
            let need = if is_leaf(b) {
                sa.need
            } else if is_leaf(a) {
                sb.need
            } else {
                // The operand computed second keeps the first one's value on the stack.
                sa.need.max(sb.need).max(sa.need.min(sb.need) + 1)
            };
            Shape { size: sa.size + sb.size + 1, need }
        }
    };
    out.push(shape);
    shape
}

fn is_leaf(ast: &Ast) -> bool {
    matches!(ast, Ast::Number(_) | Ast::Variable(_))
}

struct Compiler<'a> {
    shapes: Vec<Shape>,
    inputs: &'a [Input],
    code: Vec<Instruction>,
}

impl Compiler<'_> {
    fn leaf(&self, ast: &Ast) -> Result<Option<Leaf>, String> {
        Ok(match ast {
            Ast::Number(v) => Some(Leaf::Number(*v)),
            Ast::Variable(i) => Some(Leaf::Input(self.inputs.get(*i).copied().ok_or_else(|| {
                format!("internal error: variable {i} of an expression of {} variables", self.inputs.len())
            })?)),
            _ => None,
        })
    }

    /// Emits the code of `ast`, whose shape is `shapes[at]`, leaving its value in the accumulator. `keep`: the
    /// accumulator holds a value still needed, so the first load pushes it.
    fn emit(&mut self, ast: &Ast, at: usize, keep: bool) -> Result<(), String> {
        if let Some(leaf) = self.leaf(ast)? {
            self.code.push(match (leaf, keep) {
                (Leaf::Number(c), false) => Instruction::Constant(c),
                (Leaf::Number(c), true) => Instruction::PushConstant(c),
                (Leaf::Input(input), false) => Instruction::Load(input),
                (Leaf::Input(input), true) => Instruction::PushLoad(input),
            });
            return Ok(());
        }
        match ast {
            Ast::Negate(a) => {
                self.emit(a, at - 1, keep)?;
                self.code.push(Instruction::Negate);
            }
            Ast::Function(f, a) => {
                self.emit(a, at - 1, keep)?;
                self.code.push(Instruction::function(*f));
            }
            Ast::Binary(op, a, b) => self.binary(Operation::of_operator(*op), a, b, at, keep)?,
            Ast::Function2(f, a, b) => self.binary(Operation::of_function(*f), a, b, at, keep)?,
            Ast::Number(_) | Ast::Variable(_) => unreachable!("leaves are emitted above"),
        }
        Ok(())
    }

    fn binary(&mut self, op: Operation, a: &Ast, b: &Ast, at: usize, keep: bool) -> Result<(), String> {
        let b_at = at - 1;
        let a_at = b_at - self.shapes[b_at].size;
        let form = if let Some(leaf) = self.leaf(b)? {
            self.emit(a, a_at, keep)?;
            match leaf {
                Leaf::Number(c) => Form::ConstantRight(c),
                Leaf::Input(input) => Form::LoadRight(input),
            }
        } else if let Some(leaf) = self.leaf(a)? {
            self.emit(b, b_at, keep)?;
            match leaf {
                Leaf::Number(c) => Form::ConstantLeft(c),
                Leaf::Input(input) => Form::LoadLeft(input),
            }
        } else if self.shapes[a_at].need >= self.shapes[b_at].need {
            self.emit(a, a_at, keep)?;
            self.emit(b, b_at, true)?;
            Form::Pop
        } else {
            self.emit(b, b_at, keep)?;
            self.emit(a, a_at, true)?;
            Form::PopReversed
        };
        self.code.push(Instruction::operation(op, form));
        Ok(())
    }
}

impl Program {
    /// Compiles `ast`; its variable `i` reads `inputs[i]`. Fails only on a variable outside `inputs`, or (an internal
    /// error) on a program that would not fit its stack.
    pub fn compile(ast: &Ast, inputs: &[Input]) -> Result<Self, String> {
        let mut shapes = Vec::new();
        let root = self::shapes(ast, &mut shapes);
        let mut compiler = Compiler { code: Vec::with_capacity(root.size), shapes, inputs };
        compiler.emit(ast, root.size - 1, false)?;
        let program = Program { code: compiler.code.into_boxed_slice() };
        match program.deepest_stack() {
            Some(deepest) if deepest == root.need && deepest <= program.stack_size() => Ok(program),
            other => Err(format!(
                "internal error: a program's stack reaches {other:?} (expected {}, room for {})",
                root.need,
                program.stack_size()
            )),
        }
    }

    /// Number of instructions.
    pub fn len(&self) -> usize {
        self.code.len()
    }

    /// True for the empty program (never compiled: every tree has a leaf).
    pub fn is_empty(&self) -> bool {
        self.code.is_empty()
    }

    /// The deepest the stack gets (values besides the accumulator).
    pub fn stack(&self) -> usize {
        self.deepest_stack().expect("checked when compiled")
    }

    /// The number of values the stack the program runs on holds: a small array for programs shorter than 256
    /// instructions, [`MAX_STACK`] for longer ones.
    pub fn stack_size(&self) -> usize {
        if self.code.len() < SMALL_PROGRAM { SMALL_STACK } else { MAX_STACK }
    }

    /// Replays the stack effects: the deepest stack, or `None` if the program pops an empty stack or ends with
    /// values left on it.
    fn deepest_stack(&self) -> Option<usize> {
        let (mut depth, mut deepest) = (0usize, 0usize);
        for instruction in self.code.iter() {
            depth = depth.checked_add_signed(instruction.stack_effect())?;
            deepest = deepest.max(depth);
        }
        (depth == 0).then_some(deepest)
    }

    /// Evaluates the program, reading its inputs from `inputs`. Allocation-free.
    #[inline]
    pub fn evaluate<I: Inputs + ?Sized>(&self, inputs: &I) -> f64 {
        if self.code.len() < SMALL_PROGRAM {
            run::<I, SMALL_STACK>(&self.code, inputs)
        } else {
            run::<I, MAX_STACK>(&self.code, inputs)
        }
    }
}

/// `ast` evaluated by its program, its variable `i` read from `values[i]`: for tests of the parser and the
/// derivatives.
#[cfg(test)]
pub(super) fn evaluate_tree(ast: &Ast, values: &[f64]) -> f64 {
    struct Slots<'a>(&'a [f64]);
    impl Inputs for Slots<'_> {
        fn value(&self, input: Input) -> f64 {
            match input {
                Input::State(i) => self.0[i as usize],
                other => unreachable!("{other:?}"),
            }
        }
    }
    let inputs: Vec<Input> = (0..values.len()).map(|i| Input::State(i as u32)).collect();
    Program::compile(ast, &inputs).expect("compiles").evaluate(&Slots(values))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expression::{Resolved, Variable, parse};

    /// Inputs `x1 … x8` as `State(0 … 7)`.
    struct State<'a>(&'a [f64]);
    impl Inputs for State<'_> {
        fn value(&self, input: Input) -> f64 {
            match input {
                Input::State(k) => self.0[k as usize],
                other => unreachable!("{other:?}"),
            }
        }
    }

    fn program(text: &str) -> Program {
        let resolve = |name: &str| match name.strip_prefix('x').and_then(|k| k.parse::<usize>().ok()) {
            Some(k) => Ok(Resolved::Variable(Variable::State(k - 1))),
            None => Err(format!("unknown name `{name}`")),
        };
        let parsed = parse(text, &resolve).unwrap_or_else(|e| panic!("{text}: {e:?}"));
        let inputs: Vec<Input> = parsed
            .variables
            .iter()
            .map(|v| match v {
                Variable::State(k) => Input::State(*k as u32),
                other => unreachable!("{other:?}"),
            })
            .collect();
        Program::compile(&parsed.ast, &inputs).unwrap()
    }

    const X: [f64; 8] = [0.7, -1.3, 2.1, 0.4, -0.9, 1.7, 0.2, -2.2];

    #[test]
    fn numbers_and_inputs_are_operands_of_the_instructions() {
        // load x1; sin; multiply by −k from the left; push and load x2; multiply by c from the left; subtract.
        let nominal = program("-1.5*sin(x1) - 0.2*x2");
        assert_eq!(nominal.len(), 6);
        assert_eq!(nominal.stack(), 1);
        assert_eq!(nominal.evaluate(&State(&X)).to_bits(), (-1.5 * X[0].sin() - 0.2 * X[1]).to_bits());
        // load x2; multiply by x2; cos; multiply by x1 from the left.
        let uncertainty = program("x1*cos(x2*x2)");
        assert_eq!(uncertainty.len(), 4);
        assert_eq!(uncertainty.stack(), 0);
    }

    #[test]
    fn the_operand_needing_more_stack_is_computed_first() {
        // sin(x1) − (sin(x2) − (… − sin(x8))): computed left first, every level would keep a value on the stack.
        let text = (1..=8).map(|k| format!("sin(x{k})")).collect::<Vec<_>>().join(" - (") + &")".repeat(7);
        let right_leaning = program(&text);
        assert_eq!(right_leaning.stack(), 1);
        let native = (1..8).rev().fold(X[7].sin(), |inner, k| X[k - 1].sin() - inner);
        assert_eq!(right_leaning.evaluate(&State(&X)).to_bits(), native.to_bits());

        // A balanced tree of 2⁴ calls needs 4: the most any tree of 16 leaves needs.
        let pair = |a: String, b: String| format!("({a})*({b})");
        let mut level: Vec<String> = (0..16).map(|k| format!("sin(x{})", 1 + k % 8)).collect();
        while level.len() > 1 {
            level = level.chunks(2).map(|p| pair(p[0].clone(), p[1].clone())).collect();
        }
        assert_eq!(program(&level[0]).stack(), 4);
    }

    #[test]
    fn long_programs_run_on_the_large_stack() {
        // ((((x1 + sin(x2)) + sin(x3)) + …): 300 terms, every one a call, so at least 600 instructions.
        let text = std::iter::once("x1".to_string())
            .chain((1..300).map(|k| format!("sin(x{})", 1 + k % 8)))
            .collect::<Vec<_>>()
            .join(" + ");
        let long = program(&text);
        assert!(long.len() >= 600, "{}", long.len());
        assert_eq!(long.stack_size(), MAX_STACK);
        let native = (1..300).fold(X[0], |sum, k| sum + X[k % 8].sin());
        assert_eq!(long.evaluate(&State(&X)).to_bits(), native.to_bits());
        assert_eq!(program("x1 + sin(x2)").stack_size(), SMALL_STACK);
    }

    #[test]
    fn programs_that_would_leave_their_stack_are_caught() {
        let unbalanced = Program { code: vec![Instruction::Constant(1.0), Instruction::PushConstant(2.0)].into() };
        assert_eq!(unbalanced.deepest_stack(), None, "a value left on the stack");
        let code = vec![Instruction::Constant(1.0), Instruction::operation(Operation::Add, Form::Pop)];
        assert_eq!(Program { code: code.into() }.deepest_stack(), None, "a pop of the empty stack");
    }
}
