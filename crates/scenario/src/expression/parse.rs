//! The expression language of scenario files: lexer and recursive-descent parser with the usual precedence, name
//! resolution and constant folding.
//!
//! ```text
//! expression := term (("+" | "-") term)*            left-associative
//! term       := unary (("*" | "/") unary)*          left-associative
//! unary      := ("-" | "+") unary | power           so -x^2 = -(x^2), -a*b = (-a)*b
//! power      := atom ("^" unary)?                   right-associative: a^b^c = a^(b^c)
//! atom       := number | name | function "(" expression ("," expression)? ")" | "(" expression ")"
//! name       := identifier ("." identifier)?        x1, t, g, pendulum2.x1
//! number     := digits ("." digits?)? (("e" | "E") ("+" | "-")? digits)?   also .5
//! ```
//!
//! Operations are applied in exactly this order (no reassociation), so `a*b*c` is `(a*b)*c` as in Rust. Subtrees
//! without variables are folded into one number while parsing, with the same `f64` operations the evaluator uses.

use std::fmt;

/// A byte range in an expression's text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Span {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
}

impl Span {
    fn join(self, other: Span) -> Span {
        Span { start: self.start.min(other.start), end: self.end.max(other.end) }
    }
}

/// Why an expression could not be read: what is wrong and where (a byte range of the expression's text).
#[derive(Debug, Clone, PartialEq)]
pub struct ExpressionError {
    /// Where in the expression.
    pub span: Span,
    /// What is wrong.
    pub message: String,
}

/// A variable an expression reads, as resolved from its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variable {
    /// `x{k+1}`: component `k` (0-based) of the subsystem's own state.
    State(usize),
    /// `t`: time.
    Time,
    /// `<name>.x{k+1}`: component `component` of subsystem `subsystem`'s state (network index).
    NeighbourState {
        /// Network index of the subsystem.
        subsystem: usize,
        /// 0-based component.
        component: usize,
    },
}

/// What a name stands for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Resolved {
    /// A constant (a parameter, `pi`).
    Constant(f64),
    /// A variable.
    Variable(Variable),
}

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

/// Named constants besides the file's parameters.
pub const CONSTANTS: [(&str, f64); 2] = [("pi", std::f64::consts::PI), ("π", std::f64::consts::PI)];

impl Function {
    /// The name exmex knows the function by.
    pub fn exmex_name(self) -> &'static str {
        match self {
            Function::Ln => "ln",
            other => FUNCTIONS.iter().find(|(_, f)| *f == other).map(|(name, _)| *name).expect("listed"),
        }
    }

    /// Applies the function (the same `f64` method exmex's operator calls).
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
    /// The name (exmex's binary operator of the same name).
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
    /// Number of leaves (numbers and variable occurrences): the nodes of exmex's flat representation.
    pub fn leaves(&self) -> usize {
        match self {
            Ast::Number(_) | Ast::Variable(_) => 1,
            Ast::Negate(a) | Ast::Function(_, a) => a.leaves(),
            Ast::Binary(_, a, b) | Ast::Function2(_, a, b) => a.leaves() + b.leaves(),
        }
    }

    /// Evaluates the tree directly (the reference semantics the compiled form must reproduce bit for bit).
    pub fn evaluate(&self, variables: &[f64]) -> f64 {
        match self {
            Ast::Number(v) => *v,
            Ast::Variable(i) => variables[*i],
            Ast::Negate(a) => -a.evaluate(variables),
            Ast::Binary(op, a, b) => op.apply(a.evaluate(variables), b.evaluate(variables)),
            Ast::Function(f, a) => f.apply(a.evaluate(variables)),
            Ast::Function2(f, a, b) => f.apply(a.evaluate(variables), b.evaluate(variables)),
        }
    }

    /// Writes the tree with every operation parenthesised, variables named by `name`, numbers exactly.
    pub fn write(&self, out: &mut String, name: &dyn Fn(usize) -> String, top: bool) {
        match self {
            Ast::Number(v) => out.push_str(&format_number(*v)),
            Ast::Variable(i) => out.push_str(&name(*i)),
            Ast::Negate(a) => {
                if !top {
                    out.push('(');
                }
                out.push('-');
                a.write(out, name, false);
                if !top {
                    out.push(')');
                }
            }
            Ast::Binary(op, a, b) => {
                if !top {
                    out.push('(');
                }
                a.write(out, name, false);
                out.push_str(&format!(" {} ", op.symbol()));
                b.write(out, name, false);
                if !top {
                    out.push(')');
                }
            }
            Ast::Function(f, a) => {
                out.push_str(f.exmex_name());
                out.push('(');
                a.write(out, name, true);
                out.push(')');
            }
            Ast::Function2(f, a, b) => {
                out.push_str(f.name());
                out.push('(');
                a.write(out, name, true);
                out.push_str(", ");
                b.write(out, name, true);
                out.push(')');
            }
        }
    }
}

/// A number as the shortest text that reads back to the same `f64` (`Display` of `f64`; never exponent notation).
pub fn format_number(value: f64) -> String {
    format!("{value}")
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

impl Parsed {
    /// The expression as understood: every operation parenthesised, parameters replaced by their values.
    pub fn understood(&self) -> String {
        let mut out = String::new();
        self.ast.write(&mut out, &|i| self.names[i].clone(), true);
        out
    }
}

/// Deepest nesting of parentheses, unary operators and powers the parser accepts.
pub const MAX_NESTING: usize = 200;

/// The largest number of distinct variables in one expression.
pub const MAX_VARIABLES: usize = 9999;

/// The longest expression, in tokens (numbers, names, operators, parentheses). It bounds the depth of the tree, which
/// the compiler and the derivatives walk recursively.
pub const MAX_TOKENS: usize = 4000;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Token {
    Number(f64),
    Name,
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    Open,
    Close,
    Comma,
    End,
}

#[derive(Debug, Clone, Copy)]
struct Lexed {
    token: Token,
    span: Span,
}

fn is_name_start(c: char) -> bool {
    c.is_alphabetic() || c == '_'
}

fn is_name_continue(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

fn lex(text: &str) -> Result<Vec<Lexed>, ExpressionError> {
    let mut tokens = Vec::new();
    let chars: Vec<(usize, char)> = text.char_indices().collect();
    let byte_at = |i: usize| chars.get(i).map_or(text.len(), |(b, _)| *b);
    let mut i = 0;
    while i < chars.len() {
        let (start, c) = chars[i];
        if c.is_whitespace() {
            i += 1;
            continue;
        }
        let single = |token| Lexed { token, span: Span { start, end: start + c.len_utf8() } };
        let simple = match c {
            '+' => Some(Token::Plus),
            '-' => Some(Token::Minus),
            '/' => Some(Token::Slash),
            '^' => Some(Token::Caret),
            '(' => Some(Token::Open),
            ')' => Some(Token::Close),
            ',' => Some(Token::Comma),
            '*' => {
                if chars.get(i + 1).is_some_and(|(_, n)| *n == '*') {
                    return Err(ExpressionError {
                        span: Span { start, end: start + 2 },
                        message: "`**` is not an operator here; write powers as `x^2`".into(),
                    });
                }
                Some(Token::Star)
            }
            _ => None,
        };
        if let Some(token) = simple {
            tokens.push(single(token));
            i += 1;
            continue;
        }
        if c.is_ascii_digit() || (c == '.' && chars.get(i + 1).is_some_and(|(_, n)| n.is_ascii_digit())) {
            let mut j = i;
            while j < chars.len() && chars[j].1.is_ascii_digit() {
                j += 1;
            }
            if j < chars.len() && chars[j].1 == '.' {
                j += 1;
                while j < chars.len() && chars[j].1.is_ascii_digit() {
                    j += 1;
                }
            }
            if j < chars.len() && (chars[j].1 == 'e' || chars[j].1 == 'E') {
                let mut k = j + 1;
                if k < chars.len() && (chars[k].1 == '+' || chars[k].1 == '-') {
                    k += 1;
                }
                if k < chars.len() && chars[k].1.is_ascii_digit() {
                    while k < chars.len() && chars[k].1.is_ascii_digit() {
                        k += 1;
                    }
                    j = k;
                }
            }
            let mut end = j;
            // A number glued to a name or a second dot (`2x`, `1.2.3`, `1e`) is one bad token.
            while end < chars.len() && (is_name_continue(chars[end].1) || chars[end].1 == '.') {
                end += 1;
            }
            let span = Span { start, end: byte_at(end) };
            let literal = &text[span.start..span.end];
            if end != j {
                let message = if chars[j].1 == '.' {
                    format!("`{literal}` is not a number")
                } else {
                    format!("`{literal}` is not a number (write `2*x`, not `2x`; exponents as `1e-3`)")
                };
                return Err(ExpressionError { span, message });
            }
            let value: f64 = literal
                .parse()
                .map_err(|_| ExpressionError { span, message: format!("`{literal}` is not a number") })?;
            if !value.is_finite() {
                return Err(ExpressionError { span, message: format!("`{literal}` is out of the range of f64") });
            }
            tokens.push(Lexed { token: Token::Number(value), span });
            i = end;
            continue;
        }
        if is_name_start(c) {
            let mut j = i + 1;
            while j < chars.len() && is_name_continue(chars[j].1) {
                j += 1;
            }
            if j < chars.len() && chars[j].1 == '.' {
                if j + 1 < chars.len() && is_name_start(chars[j + 1].1) {
                    j += 2;
                    while j < chars.len() && is_name_continue(chars[j].1) {
                        j += 1;
                    }
                } else {
                    let span = Span { start, end: byte_at(j + 1) };
                    return Err(ExpressionError {
                        span,
                        message: format!(
                            "expected a state name after `{}`, e.g. `{}x1`",
                            &text[start..span.end],
                            &text[start..span.end]
                        ),
                    });
                }
            }
            tokens.push(Lexed { token: Token::Name, span: Span { start, end: byte_at(j) } });
            i = j;
            continue;
        }
        let span = Span { start, end: start + c.len_utf8() };
        let message = match c {
            '=' | '<' | '>' | '!' | '&' | '|' => {
                format!("`{c}`: comparisons and logic are not part of the expression language")
            }
            '[' | ']' | '{' | '}' => format!("`{c}`: group with round parentheses `(` `)`"),
            ';' => "`;`: an expression is a single formula".into(),
            _ => format!("unexpected character `{c}`"),
        };
        return Err(ExpressionError { span, message });
    }
    if tokens.len() > MAX_TOKENS {
        return Err(ExpressionError {
            span: Span { start: 0, end: text.len() },
            message: format!(
                "the expression has {} tokens, more than the limit of {MAX_TOKENS}; split it",
                tokens.len()
            ),
        });
    }
    tokens.push(Lexed { token: Token::End, span: Span { start: text.len(), end: text.len() } });
    Ok(tokens)
}

/// Parses `text`. `resolve` turns a name (`x1`, `t`, `g`, `pendulum2.x1`) into a constant or a variable, or says why
/// it cannot be used here.
pub fn parse(text: &str, resolve: &dyn Fn(&str) -> Result<Resolved, String>) -> Result<Parsed, ExpressionError> {
    let tokens = lex(text)?;
    let mut parser = Parser { text, tokens, position: 0, resolve, variables: Vec::new(), names: Vec::new(), depth: 0 };
    if parser.peek().token == Token::End {
        return Err(ExpressionError {
            span: Span { start: 0, end: text.len() },
            message: "the expression is empty".into(),
        });
    }
    let (ast, _) = parser.expression()?;
    let next = parser.peek();
    match next.token {
        Token::End => {}
        Token::Close => {
            return Err(ExpressionError { span: next.span, message: "`)` without a matching `(`".into() });
        }
        _ => {
            return Err(ExpressionError {
                span: next.span,
                message: format!("expected an operator before `{}`", parser.slice(next.span)),
            });
        }
    }
    Ok(Parsed { ast, variables: parser.variables, names: parser.names })
}

struct Parser<'a> {
    text: &'a str,
    tokens: Vec<Lexed>,
    position: usize,
    resolve: &'a dyn Fn(&str) -> Result<Resolved, String>,
    variables: Vec<Variable>,
    names: Vec<String>,
    depth: usize,
}

type Parse = Result<(Ast, Span), ExpressionError>;

impl Parser<'_> {
    fn peek(&self) -> Lexed {
        self.tokens[self.position]
    }

    fn advance(&mut self) -> Lexed {
        let token = self.tokens[self.position];
        if token.token != Token::End {
            self.position += 1;
        }
        token
    }

    fn slice(&self, span: Span) -> &str {
        &self.text[span.start..span.end]
    }

    fn describe(&self, lexed: Lexed) -> String {
        match lexed.token {
            Token::End => "the end of the expression".into(),
            _ => format!("`{}`", self.slice(lexed.span)),
        }
    }

    fn nest(&mut self, span: Span) -> Result<(), ExpressionError> {
        self.depth += 1;
        if self.depth > MAX_NESTING {
            return Err(ExpressionError { span, message: format!("nested more than {MAX_NESTING} levels deep") });
        }
        Ok(())
    }

    fn expression(&mut self) -> Parse {
        let (mut left, mut span) = self.term()?;
        loop {
            let op = match self.peek().token {
                Token::Plus => BinaryOperator::Add,
                Token::Minus => BinaryOperator::Subtract,
                _ => return Ok((left, span)),
            };
            self.advance();
            let (right, right_span) = self.term()?;
            span = span.join(right_span);
            left = fold_binary(op, left, right, span, self.text)?;
        }
    }

    fn term(&mut self) -> Parse {
        let (mut left, mut span) = self.unary()?;
        loop {
            let op = match self.peek().token {
                Token::Star => BinaryOperator::Multiply,
                Token::Slash => BinaryOperator::Divide,
                Token::Number(_) | Token::Name | Token::Open => {
                    let next = self.peek();
                    return Err(ExpressionError {
                        span: next.span,
                        message: format!(
                            "expected an operator between `{}` and `{}` (write `*` for products)",
                            self.slice(span),
                            self.slice(next.span)
                        ),
                    });
                }
                _ => return Ok((left, span)),
            };
            self.advance();
            let (right, right_span) = self.unary()?;
            span = span.join(right_span);
            left = fold_binary(op, left, right, span, self.text)?;
        }
    }

    fn unary(&mut self) -> Parse {
        let next = self.peek();
        match next.token {
            Token::Minus | Token::Plus => {
                self.advance();
                self.nest(next.span)?;
                let (operand, span) = self.unary()?;
                self.depth -= 1;
                let span = next.span.join(span);
                if next.token == Token::Plus {
                    return Ok((operand, span));
                }
                let ast = match operand {
                    Ast::Number(v) => Ast::Number(-v),
                    other => Ast::Negate(Box::new(other)),
                };
                Ok((ast, span))
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Parse {
        let (base, span) = self.atom()?;
        if self.peek().token != Token::Caret {
            return Ok((base, span));
        }
        let caret = self.advance();
        self.nest(caret.span)?;
        let (exponent, exponent_span) = self.unary()?;
        self.depth -= 1;
        let span = span.join(exponent_span);
        Ok((fold_binary(BinaryOperator::Power, base, exponent, span, self.text)?, span))
    }

    fn expect_close(&mut self, open: Span, what: &str) -> Result<Span, ExpressionError> {
        let next = self.peek();
        match next.token {
            Token::Close => Ok(self.advance().span),
            Token::End => Err(ExpressionError { span: open, message: format!("`(` {what}is never closed") }),
            Token::Comma => Err(ExpressionError {
                span: next.span,
                message: format!("unexpected `,`{}", if what.is_empty() { "" } else { " (too many arguments)" }),
            }),
            _ => Err(ExpressionError {
                span: next.span,
                message: format!("expected `)`, found {}", self.describe(next)),
            }),
        }
    }

    fn atom(&mut self) -> Parse {
        let next = self.advance();
        match next.token {
            Token::Number(v) => Ok((Ast::Number(v), next.span)),
            Token::Open => {
                self.nest(next.span)?;
                if self.peek().token == Token::Close {
                    return Err(ExpressionError { span: next.span, message: "empty parentheses `()`".into() });
                }
                let (inner, _) = self.expression()?;
                let close = self.expect_close(next.span, "")?;
                self.depth -= 1;
                Ok((inner, next.span.join(close)))
            }
            Token::Name => {
                let name = self.slice(next.span).to_string();
                if self.peek().token == Token::Open {
                    return self.call(&name, next.span);
                }
                if FUNCTIONS.iter().any(|(f, _)| *f == name) || FUNCTIONS2.iter().any(|(f, _)| *f == name) {
                    return Err(ExpressionError {
                        span: next.span,
                        message: format!("`{name}` is a function: write `{name}(…)`"),
                    });
                }
                match (self.resolve)(&name) {
                    Ok(Resolved::Constant(value)) => Ok((Ast::Number(value), next.span)),
                    Ok(Resolved::Variable(variable)) => {
                        let index = match self.variables.iter().position(|v| *v == variable) {
                            Some(index) => index,
                            None => {
                                if self.variables.len() >= MAX_VARIABLES {
                                    return Err(ExpressionError {
                                        span: next.span,
                                        message: format!("more than {MAX_VARIABLES} distinct variables"),
                                    });
                                }
                                self.variables.push(variable);
                                self.names.push(name);
                                self.variables.len() - 1
                            }
                        };
                        Ok((Ast::Variable(index), next.span))
                    }
                    Err(message) => Err(ExpressionError { span: next.span, message }),
                }
            }
            Token::End => Err(ExpressionError {
                span: next.span,
                message: "the expression ends where a number, a name or `(` should follow".into(),
            }),
            Token::Close => {
                Err(ExpressionError { span: next.span, message: "expected a number, a name or `(` before `)`".into() })
            }
            _ => Err(ExpressionError {
                span: next.span,
                message: format!("expected a number, a name or `(`, found {}", self.describe(next)),
            }),
        }
    }

    fn call(&mut self, name: &str, name_span: Span) -> Parse {
        let open = self.advance();
        self.nest(open.span)?;
        if let Some((_, function)) = FUNCTIONS.iter().find(|(f, _)| *f == name) {
            if self.peek().token == Token::Close {
                return Err(ExpressionError { span: open.span, message: format!("`{name}` takes one argument") });
            }
            let (argument, _) = self.expression()?;
            if self.peek().token == Token::Comma {
                return Err(ExpressionError {
                    span: self.peek().span,
                    message: format!("`{name}` takes one argument"),
                });
            }
            let close = self.expect_close(open.span, &format!("of `{name}(` "))?;
            self.depth -= 1;
            let span = name_span.join(close);
            let ast = match argument {
                Ast::Number(v) => Ast::Number(checked(function.apply(v), span, self.text)?),
                other => Ast::Function(*function, Box::new(other)),
            };
            return Ok((ast, span));
        }
        if let Some((_, function)) = FUNCTIONS2.iter().find(|(f, _)| *f == name) {
            let (first, _) = self.expression()?;
            let comma = self.peek();
            if comma.token != Token::Comma {
                return Err(ExpressionError {
                    span: comma.span,
                    message: format!("`{name}` takes two arguments: `{name}(a, b)`"),
                });
            }
            self.advance();
            let (second, _) = self.expression()?;
            let close = self.expect_close(open.span, &format!("of `{name}(` "))?;
            self.depth -= 1;
            let span = name_span.join(close);
            let ast = match (first, second) {
                (Ast::Number(a), Ast::Number(b)) => Ast::Number(checked(function.apply(a, b), span, self.text)?),
                (a, b) => Ast::Function2(*function, Box::new(a), Box::new(b)),
            };
            return Ok((ast, span));
        }
        let mut names: Vec<&str> = FUNCTIONS.iter().map(|(f, _)| *f).collect();
        names.extend(FUNCTIONS2.iter().map(|(f, _)| *f));
        let suggestion =
            crate::suggest::closest(name, &names).map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default();
        Err(ExpressionError {
            span: name_span,
            message: format!("unknown function `{name}`{suggestion}; the functions are {}", names.join(", ")),
        })
    }
}

fn checked(value: f64, span: Span, text: &str) -> Result<f64, ExpressionError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ExpressionError {
            span,
            message: format!("the constant `{}` evaluates to {value}", &text[span.start..span.end]),
        })
    }
}

fn fold_binary(op: BinaryOperator, left: Ast, right: Ast, span: Span, text: &str) -> Result<Ast, ExpressionError> {
    Ok(match (left, right) {
        (Ast::Number(a), Ast::Number(b)) => Ast::Number(checked(op.apply(a, b), span, text)?),
        (a, b) => Ast::Binary(op, Box::new(a), Box::new(b)),
    })
}

impl fmt::Display for Parsed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.understood())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn resolver(name: &str) -> Result<Resolved, String> {
        match name {
            "x1" => Ok(Resolved::Variable(Variable::State(0))),
            "x2" => Ok(Resolved::Variable(Variable::State(1))),
            "t" => Ok(Resolved::Variable(Variable::Time)),
            "p.x1" => Ok(Resolved::Variable(Variable::NeighbourState { subsystem: 3, component: 0 })),
            "g" => Ok(Resolved::Constant(10.0)),
            "G" => Ok(Resolved::Constant(9.81)),
            "pi" => Ok(Resolved::Constant(std::f64::consts::PI)),
            other => Err(format!("unknown name `{other}`")),
        }
    }

    fn read(text: &str) -> Parsed {
        parse(text, &resolver).unwrap_or_else(|e| panic!("{text}: {e:?}"))
    }

    fn error(text: &str) -> ExpressionError {
        parse(text, &resolver).expect_err(text)
    }

    #[test]
    fn precedence_is_the_usual_one() {
        let x = [3.0, 2.0, 0.5, 7.0];
        for (text, expected) in [
            ("-x1^2", -9.0),
            ("(-x1)^2", 9.0),
            ("2^x1^2", 2f64.powf(9.0)),
            ("x1 - x2 - 1", 0.0),
            ("x1 / x2 / 2", 0.75),
            ("x1 * x2 / 4", 1.5),
            ("x1 + x2 * 2", 7.0),
            ("-x1 * x2", -6.0),
            ("x1^-1", 1.0 / 3.0),
            ("+x1", 3.0),
            ("2e-1 * x1", 0.6000000000000001),
            (".5 * x1", 1.5),
            ("atan2(x2, x1)", 2f64.atan2(3.0)),
            ("max(x1, x2) - min(x1, x2)", 1.0),
            ("log(x1)", 3f64.ln()),
        ] {
            let parsed = read(text);
            let variables: Vec<f64> = parsed
                .variables
                .iter()
                .map(|v| match v {
                    Variable::State(k) => x[*k],
                    Variable::Time => x[2],
                    Variable::NeighbourState { .. } => x[3],
                })
                .collect();
            assert_eq!(parsed.ast.evaluate(&variables), expected, "{text}");
        }
    }

    #[test]
    fn operations_keep_their_order_and_constants_fold() {
        // The paper's nominal dynamics: the constant folds as ((15·g)·0.5)/G, the order Rust evaluates it in.
        let parsed = read("-(15*g*0.5/G)*sin(x1) - (2/G)*x2");
        let k = 15.0 * 10.0 * 0.5 / 9.81;
        assert_eq!(
            parsed.ast,
            Ast::Binary(
                BinaryOperator::Subtract,
                Box::new(Ast::Binary(
                    BinaryOperator::Multiply,
                    Box::new(Ast::Number(-k)),
                    Box::new(Ast::Function(Function::Sin, Box::new(Ast::Variable(0))))
                )),
                Box::new(Ast::Binary(
                    BinaryOperator::Multiply,
                    Box::new(Ast::Number(2.0 / 9.81)),
                    Box::new(Ast::Variable(1))
                ))
            )
        );
        assert_eq!(parsed.understood(), format!("({} * sin(x1)) - ({} * x2)", -k, 2.0 / 9.81));
        assert_eq!(read("x1*x2*x2").understood(), "(x1 * x2) * x2");
        assert_eq!(read("sin(pi/2) + 0*x1").ast.leaves(), 3);
        assert_eq!(read("p.x1 + x1 + p.x1").variables.len(), 2);
    }

    #[test]
    fn errors_carry_the_position_of_the_bad_token() {
        for (text, span, fragment) in [
            ("sin(x1", (3, 4), "never closed"),
            ("x1 + )", (5, 6), "before `)`"),
            ("x1 + ", (5, 5), "ends where"),
            ("x1)", (2, 3), "without a matching"),
            ("2x1", (0, 3), "not a number"),
            ("x1 x2", (3, 5), "expected an operator between `x1` and `x2`"),
            ("sine(x1)", (0, 4), "did you mean `sin`"),
            ("y + 1", (0, 1), "unknown name `y`"),
            ("x1 ** 2", (3, 5), "x^2"),
            ("x1 = 2", (3, 4), "comparisons"),
            ("1/0 + x1", (0, 3), "evaluates to inf"),
            ("sqrt(-1) * x1", (0, 8), "evaluates to NaN"),
            ("", (0, 0), "empty"),
            ("sin", (0, 3), "is a function"),
            ("sin(x1, x2)", (6, 7), "one argument"),
            ("atan2(x1)", (8, 9), "two arguments"),
            ("p.", (0, 2), "state name after"),
            ("1e999", (0, 5), "range"),
            ("()", (0, 1), "empty parentheses"),
            ("x1 + 1.2.3", (5, 10), "not a number"),
        ] {
            let e = error(text);
            assert_eq!((e.span.start, e.span.end), span, "{text}: {}", e.message);
            assert!(e.message.contains(fragment), "{text}: {}", e.message);
        }
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_stack_overflow() {
        let text = format!("{}x1{}", "(".repeat(500), ")".repeat(500));
        assert!(error(&text).message.contains("nested"));
        let text = format!("{}x1", "-".repeat(500));
        assert!(error(&text).message.contains("nested"));
    }
}
