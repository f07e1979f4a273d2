//! Where an expression could not be read: a byte range of its text and what is wrong there.

/// A byte range in an expression's text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Span {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
}

impl Span {
    /// The smallest span covering both.
    pub(super) fn join(self, other: Span) -> Span {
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
