//! The operations of the expression language and the `f64` function each applies: the binary operators, the
//! functions of one and of two arguments, and their names. These `apply` methods are the only definition of an
//! operation: constant folding while parsing, the simplification of derivatives and the evaluator all call them.

/// Functions of one argument, with the `f64` method each applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    /// sin
    Sin,
    /// cos
    Cos,
    /// tan
    Tan,
    /// asin
    Asin,
    /// acos
    Acos,
    /// atan
    Atan,
    /// sinh
    Sinh,
    /// cosh
    Cosh,
    /// tanh
    Tanh,
    /// asinh
    Asinh,
    /// acosh
    Acosh,
    /// atanh
    Atanh,
    /// exp
    Exp,
    /// ln (also written `log`)
    Ln,
    /// log2
    Log2,
    /// log10
    Log10,
    /// sqrt
    Sqrt,
    /// cbrt
    Cbrt,
    /// abs
    Abs,
    /// signum
    Signum,
    /// floor
    Floor,
    /// ceil
    Ceil,
    /// round
    Round,
    /// trunc
    Trunc,
}

/// The one-argument functions, by name (`log` is the natural logarithm, like `ln`).
pub const FUNCTIONS: [(&str, Function); 25] = [
    ("sin", Function::Sin),
    ("cos", Function::Cos),
    ("tan", Function::Tan),
    ("asin", Function::Asin),
    ("acos", Function::Acos),
    ("atan", Function::Atan),
    ("sinh", Function::Sinh),
    ("cosh", Function::Cosh),
    ("tanh", Function::Tanh),
    ("asinh", Function::Asinh),
    ("acosh", Function::Acosh),
    ("atanh", Function::Atanh),
    ("exp", Function::Exp),
    ("ln", Function::Ln),
    ("log", Function::Ln),
    ("log2", Function::Log2),
    ("log10", Function::Log10),
    ("sqrt", Function::Sqrt),
    ("cbrt", Function::Cbrt),
    ("abs", Function::Abs),
    ("signum", Function::Signum),
    ("floor", Function::Floor),
    ("ceil", Function::Ceil),
    ("round", Function::Round),
    ("trunc", Function::Trunc),
];

/// The two-argument functions, by name.
pub const FUNCTIONS2: [(&str, Function2); 3] =
    [("atan2", Function2::Atan2), ("min", Function2::Min), ("max", Function2::Max)];

impl Function {
    /// The function's name (`ln` for the natural logarithm, which files may also write `log`).
    pub fn name(self) -> &'static str {
        FUNCTIONS.iter().find(|(_, f)| *f == self).map(|(name, _)| *name).expect("listed")
    }

    /// Applies the function.
    #[inline]
    pub fn apply(self, a: f64) -> f64 {
        match self {
            Function::Sin => a.sin(),
            Function::Cos => a.cos(),
            Function::Tan => a.tan(),
            Function::Asin => a.asin(),
            Function::Acos => a.acos(),
            Function::Atan => a.atan(),
            Function::Sinh => a.sinh(),
            Function::Cosh => a.cosh(),
            Function::Tanh => a.tanh(),
            Function::Asinh => a.asinh(),
            Function::Acosh => a.acosh(),
            Function::Atanh => a.atanh(),
            Function::Exp => a.exp(),
            Function::Ln => a.ln(),
            Function::Log2 => a.log2(),
            Function::Log10 => a.log10(),
            Function::Sqrt => a.sqrt(),
            Function::Cbrt => a.cbrt(),
            Function::Abs => a.abs(),
            Function::Signum => a.signum(),
            Function::Floor => a.floor(),
            Function::Ceil => a.ceil(),
            Function::Round => a.round(),
            Function::Trunc => a.trunc(),
        }
    }
}

/// Functions of two arguments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function2 {
    /// atan2(y, x)
    Atan2,
    /// min(a, b)
    Min,
    /// max(a, b)
    Max,
}

impl Function2 {
    /// The function's name.
    pub fn name(self) -> &'static str {
        FUNCTIONS2.iter().find(|(_, f)| *f == self).map(|(name, _)| *name).expect("listed")
    }

    /// Applies the function.
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Function2::Atan2 => a.atan2(b),
            Function2::Min => a.min(b),
            Function2::Max => a.max(b),
        }
    }
}

/// Binary operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinaryOperator {
    /// a + b
    Add,
    /// a − b
    Subtract,
    /// a · b
    Multiply,
    /// a / b
    Divide,
    /// a^b (`powf`)
    Power,
}

impl BinaryOperator {
    /// The operator's symbol.
    pub fn symbol(self) -> &'static str {
        match self {
            BinaryOperator::Add => "+",
            BinaryOperator::Subtract => "-",
            BinaryOperator::Multiply => "*",
            BinaryOperator::Divide => "/",
            BinaryOperator::Power => "^",
        }
    }

    /// Applies the operator.
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            BinaryOperator::Add => a + b,
            BinaryOperator::Subtract => a - b,
            BinaryOperator::Multiply => a * b,
            BinaryOperator::Divide => a / b,
            BinaryOperator::Power => a.powf(b),
        }
    }
}
