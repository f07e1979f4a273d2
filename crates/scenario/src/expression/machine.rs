//! The machine programs run on: its instruction set and its interpreter, the only code that evaluates an
//! expression.
//!
//! The machine has one register, the accumulator (`acc`), and a small stack. A leaf (a number or an input) loads the
//! accumulator, first pushing it when it holds a value still needed; a function of one argument replaces the
//! accumulator; an operation of two arguments combines it with the value it pops, or with a number or an input named
//! by the instruction itself (`c*x1` is two instructions: load `x1`, multiply by `c` from the left). Each operation
//! in each of these forms is its own opcode, so an instruction is dispatched by one `match`.
//!
//! Every instruction applies its operation by the `apply` method of [`BinaryOperator`], [`Function`] or
//! [`Function2`], the methods constant folding uses too, to its operands in the tree's order (left operand first).

use super::functions::{BinaryOperator, Function, Function2};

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

/// An operation of two arguments: an operator or a function of two arguments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Operation {
    Add,
    Subtract,
    Multiply,
    Divide,
    Power,
    Atan2,
    Min,
    Max,
}

impl Operation {
    /// The operation of an operator.
    pub(super) fn of_operator(op: BinaryOperator) -> Self {
        match op {
            BinaryOperator::Add => Operation::Add,
            BinaryOperator::Subtract => Operation::Subtract,
            BinaryOperator::Multiply => Operation::Multiply,
            BinaryOperator::Divide => Operation::Divide,
            BinaryOperator::Power => Operation::Power,
        }
    }

    /// The operation of a function of two arguments.
    pub(super) fn of_function(f: Function2) -> Self {
        match f {
            Function2::Atan2 => Operation::Atan2,
            Function2::Min => Operation::Min,
            Function2::Max => Operation::Max,
        }
    }

    /// `a ∘ b`, by the operator's or function's own `apply`.
    #[inline(always)]
    fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Operation::Add => BinaryOperator::Add.apply(a, b),
            Operation::Subtract => BinaryOperator::Subtract.apply(a, b),
            Operation::Multiply => BinaryOperator::Multiply.apply(a, b),
            Operation::Divide => BinaryOperator::Divide.apply(a, b),
            Operation::Power => BinaryOperator::Power.apply(a, b),
            Operation::Atan2 => Function2::Atan2.apply(a, b),
            Operation::Min => Function2::Min.apply(a, b),
            Operation::Max => Function2::Max.apply(a, b),
        }
    }
}

/// Where an operation of two arguments finds its operands besides the accumulator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Form {
    /// `acc = pop ∘ acc`: the left operand was computed first.
    Pop,
    /// `acc = acc ∘ pop`: the right operand was computed first.
    PopReversed,
    /// `acc = acc ∘ c`.
    ConstantRight(f64),
    /// `acc = c ∘ acc`.
    ConstantLeft(f64),
    /// `acc = acc ∘ input`.
    LoadRight(Input),
    /// `acc = input ∘ acc`.
    LoadLeft(Input),
}

/// Declares the instruction set: the leaves, `Negate`, one opcode per function and one per operation and [`Form`],
/// with the constructors the compiler uses and the interpreter.
macro_rules! machine {
    (
        functions { $($function:ident),* $(,)? }
        operations { $($op:ident: $pop:ident $reversed:ident $right:ident $left:ident $load_right:ident $load_left:ident;)* }
    ) => {
        /// One instruction (16 bytes). "push" stores the accumulator on the stack, "pop" takes the top of the stack.
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub(super) enum Instruction {
            /// `acc = c`.
            Constant(f64),
            /// push; `acc = c`.
            PushConstant(f64),
            /// `acc = input`.
            Load(Input),
            /// push; `acc = input`.
            PushLoad(Input),
            /// `acc = −acc`.
            Negate,
            $(
                /// `acc = f(acc)`.
                $function,
            )*
            $(
                /// `acc = pop ∘ acc`.
                $pop,
                /// `acc = acc ∘ pop`.
                $reversed,
                /// `acc = acc ∘ c`.
                $right(f64),
                /// `acc = c ∘ acc`.
                $left(f64),
                /// `acc = acc ∘ input`.
                $load_right(Input),
                /// `acc = input ∘ acc`.
                $load_left(Input),
            )*
        }

        impl Instruction {
            /// `acc = f(acc)`.
            pub(super) fn function(f: Function) -> Self {
                match f {
                    $(Function::$function => Instruction::$function,)*
                }
            }

            /// `op` in `form`.
            pub(super) fn operation(op: Operation, form: Form) -> Self {
                match (op, form) {
                    $(
                        (Operation::$op, Form::Pop) => Instruction::$pop,
                        (Operation::$op, Form::PopReversed) => Instruction::$reversed,
                        (Operation::$op, Form::ConstantRight(c)) => Instruction::$right(c),
                        (Operation::$op, Form::ConstantLeft(c)) => Instruction::$left(c),
                        (Operation::$op, Form::LoadRight(input)) => Instruction::$load_right(input),
                        (Operation::$op, Form::LoadLeft(input)) => Instruction::$load_left(input),
                    )*
                }
            }

            /// The change of the stack's depth: +1 for a push, −1 for a pop.
            pub(super) fn stack_effect(self) -> isize {
                match self {
                    Instruction::PushConstant(_) | Instruction::PushLoad(_) => 1,
                    $(Instruction::$pop | Instruction::$reversed => -1,)*
                    _ => 0,
                }
            }
        }

        /// Runs `code` on a stack of `N` values. `N` is a power of two at least the deepest the program's stack gets
        /// (checked when it was compiled), so `% N` never wraps and spares the bounds checks.
        #[inline(always)]
        pub(super) fn run<I: Inputs + ?Sized, const N: usize>(code: &[Instruction], inputs: &I) -> f64 {
            const { assert!(N.is_power_of_two()) };
            let mut stack = [0.0f64; N];
            let mut top = 0usize;
            let mut acc = 0.0f64;
            for instruction in code {
                match *instruction {
                    Instruction::Constant(c) => acc = c,
                    Instruction::PushConstant(c) => {
                        stack[top % N] = acc;
                        top += 1;
                        acc = c;
                    }
                    Instruction::Load(input) => acc = inputs.value(input),
                    Instruction::PushLoad(input) => {
                        stack[top % N] = acc;
                        top += 1;
                        acc = inputs.value(input);
                    }
                    Instruction::Negate => acc = -acc,
                    $(Instruction::$function => acc = Function::$function.apply(acc),)*
                    $(
                        Instruction::$pop => {
                            top = top.wrapping_sub(1);
                            acc = Operation::$op.apply(stack[top % N], acc);
                        }
                        Instruction::$reversed => {
                            top = top.wrapping_sub(1);
                            acc = Operation::$op.apply(acc, stack[top % N]);
                        }
                        Instruction::$right(c) => acc = Operation::$op.apply(acc, c),
                        Instruction::$left(c) => acc = Operation::$op.apply(c, acc),
                        Instruction::$load_right(input) => acc = Operation::$op.apply(acc, inputs.value(input)),
                        Instruction::$load_left(input) => acc = Operation::$op.apply(inputs.value(input), acc),
                    )*
                }
            }
            acc
        }
    };
}

machine! {
    functions {
        Sin, Cos, Tan, Asin, Acos, Atan, Sinh, Cosh, Tanh, Asinh, Acosh, Atanh, Exp, Ln, Log2, Log10, Sqrt, Cbrt, Abs,
        Signum, Floor, Ceil, Round, Trunc,
    }
    operations {
        Add: AddPop AddPopReversed AddConstant ConstantAdd AddLoad LoadAdd;
        Subtract: SubtractPop SubtractPopReversed SubtractConstant ConstantSubtract SubtractLoad LoadSubtract;
        Multiply: MultiplyPop MultiplyPopReversed MultiplyConstant ConstantMultiply MultiplyLoad LoadMultiply;
        Divide: DividePop DividePopReversed DivideConstant ConstantDivide DivideLoad LoadDivide;
        Power: PowerPop PowerPopReversed PowerConstant ConstantPower PowerLoad LoadPower;
        Atan2: Atan2Pop Atan2PopReversed Atan2Constant ConstantAtan2 Atan2Load LoadAtan2;
        Min: MinPop MinPopReversed MinConstant ConstantMin MinLoad LoadMin;
        Max: MaxPop MaxPopReversed MaxConstant ConstantMax MaxLoad LoadMax;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_instruction_is_two_words() {
        assert_eq!(std::mem::size_of::<Instruction>(), 16);
    }
}
