//! The grammar: a recursive-descent parser over the lexer's tokens with the usual precedence; it resolves every
//! name and folds constant subtrees into numbers.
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
//! without variables are folded into one number while parsing, with the same `f64` operations the evaluator uses
//! (the `apply` methods of [`functions`](super::functions)). A constant that folds to an infinite or NaN value is an
//! error at its span.

use super::error::{ExpressionError, Span};
use super::functions::{BinaryOperator, FUNCTIONS, FUNCTIONS2};
use super::lexer::{Lexed, Token, lex};
use super::names::{Resolved, Variable};
use super::tree::{Ast, Parsed};

/// Deepest nesting of parentheses, unary operators and powers the parser accepts.
pub const MAX_NESTING: usize = 200;

/// The largest number of distinct variables in one expression.
pub const MAX_VARIABLES: usize = 9999;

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expression::functions::Function;
    use crate::expression::program::evaluate_tree;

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
            assert_eq!(evaluate_tree(&parsed.ast, &variables), expected, "{text}");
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
