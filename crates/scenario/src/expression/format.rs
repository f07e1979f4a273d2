//! Expressions written back as text: the tree with every operation parenthesised and numbers written exactly
//! (what `resilient check` shows as "understood").

use std::fmt;

use super::tree::{Ast, Parsed};

impl Ast {
    /// Writes the tree with every operation parenthesised, variables named by `name`, numbers exactly.
    pub fn write(&self, out: &mut String, name: &dyn Fn(usize) -> String, top: bool) {
        match self {
            Ast::Number(v) => out.push_str(&resilient_text::number::display(*v)),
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
                out.push_str(f.name());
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

impl Parsed {
    /// The expression as understood: every operation parenthesised, parameters replaced by their values.
    pub fn understood(&self) -> String {
        let mut out = String::new();
        self.ast.write(&mut out, &|i| self.names[i].clone(), true);
        out
    }
}

impl fmt::Display for Parsed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.understood())
    }
}
