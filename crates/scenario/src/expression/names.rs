//! What the names of an expression stand for: the variables it reads and the constants it may use besides the
//! file's parameters. The scenario builder resolves every name ([`Resolved`]) while the expression is parsed.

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

/// Named constants besides the file's parameters.
pub const CONSTANTS: [(&str, f64); 2] = [("pi", std::f64::consts::PI), ("π", std::f64::consts::PI)];
