//! The parsed, folded expression tree and the parse result that names its variables.

use super::functions::{BinaryOperator, Function, Function2};
use super::names::Variable;

/// A parsed, folded expression tree. Variables are indices into [`Parsed::variables`].
#[derive(Debug, Clone, PartialEq)]
pub enum Ast {
    /// A number (literal, parameter or folded constant subtree).
    Number(f64),
    /// A variable.
    Variable(usize),
    /// −a
    Negate(Box<Ast>),
    /// a ∘ b
    Binary(BinaryOperator, Box<Ast>, Box<Ast>),
    /// f(a)
    Function(Function, Box<Ast>),
    /// f(a, b)
    Function2(Function2, Box<Ast>, Box<Ast>),
}

impl Ast {
    /// Number of leaves (numbers and variable occurrences).
    pub fn leaves(&self) -> usize {
        match self {
            Ast::Number(_) | Ast::Variable(_) => 1,
            Ast::Negate(a) | Ast::Function(_, a) => a.leaves(),
            Ast::Binary(_, a, b) | Ast::Function2(_, a, b) => a.leaves() + b.leaves(),
        }
    }
}

/// A parsed expression: the folded tree, its distinct variables (in order of first appearance) and their names.
#[derive(Debug, Clone, PartialEq)]
pub struct Parsed {
    /// The tree.
    pub ast: Ast,
    /// The distinct variables; `Ast::Variable(i)` is `variables[i]`.
    pub variables: Vec<Variable>,
    /// The names the variables were written with.
    pub names: Vec<String>,
}
