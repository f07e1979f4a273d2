//! The one dispatch from a network's order to code compiled for it.

/// Evaluates `$body` with `const $order: usize` set to the network's uniform order `$value` when it is 1–4, and to 0
/// otherwise (subsystems of several orders, or above 4: the code then reads each block's length from the network's
/// offsets). Code generic over the order then runs its loops over a subsystem's state a constant number of times.
/// Used by the right-hand side ([`ClosedLoop`](crate::ClosedLoop)) and the metric grid, so the orders compiled for
/// are listed once.
macro_rules! with_uniform_order {
    ($value:expr, $order:ident => $body:expr) => {
        match $value {
            1 => {
                const $order: usize = 1;
                $body
            }
            2 => {
                const $order: usize = 2;
                $body
            }
            3 => {
                const $order: usize = 3;
                $body
            }
            4 => {
                const $order: usize = 4;
                $body
            }
            _ => {
                const $order: usize = 0;
                $body
            }
        }
    };
}

pub(crate) use with_uniform_order;
