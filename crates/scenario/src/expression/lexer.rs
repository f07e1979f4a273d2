//! The lexer: an expression's text as tokens (numbers, names, operators, parentheses, commas), each with its span.
//! Mistakes a token alone shows (`2x`, `**`, `1.2.3`, `=`) are reported here, at the token.

use super::error::{ExpressionError, Span};

/// The longest expression, in tokens (numbers, names, operators, parentheses). It bounds the depth of the tree, which
/// the compiler and the derivatives walk recursively.
pub const MAX_TOKENS: usize = 4000;

/// A token's kind; a name's text is its span's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Token {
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

/// A token and where it is.
#[derive(Debug, Clone, Copy)]
pub(super) struct Lexed {
    /// What it is.
    pub(super) token: Token,
    /// Where it is.
    pub(super) span: Span,
}

fn is_name_start(c: char) -> bool {
    c.is_alphabetic() || c == '_'
}

fn is_name_continue(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// The tokens of `text`, ending with [`Token::End`] (an empty span at the end of the text).
pub(super) fn lex(text: &str) -> Result<Vec<Lexed>, ExpressionError> {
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
