//! The built-in anomaly kinds, one file each: the paper's replay (Section II.B) and those beyond it (the paper's
//! future work; docs/model.md §4): denial of service (hold, packet drop), false data injection (bias, ramp,
//! scaling) and measurement noise. Each is a small [`AnomalyKind`](crate::AnomalyKind) with its
//! [`KindDescriptor`]; one schedule may mix kinds and channels.
//!
//! | kind | delivered value during `[t_h, t_h + t_d)` |
//! |---|---|
//! | [`Replay`](replay::Replay) | `x_j(t − τ)` (eq. 25, 27) |
//! | [`Hold`](hold::Hold) | `x_j(t_h)`: the last value before the window, frozen (DoS) |
//! | [`PacketDrop`](drop::PacketDrop) | the channel is sampled every `period`; each sample after the first is lost with `probability`; receivers hold the last delivered one |
//! | [`Bias`](bias::Bias) | `x_jk(t) + b_k` |
//! | [`Ramp`](ramp::Ramp) | `x_jk(t) + r_k (t − t_h)` |
//! | [`Scale`](scale::Scale) | `g_k x_jk(t)` |
//! | [`Noise`](noise::Noise) | `x_jk(t) + σ_k ξ`, `ξ ~ N(0, 1)` drawn afresh every `period` (piecewise constant, so the ODE stays an ODE) |
//!
//! Per-component parameters take one value (every component) or one per component of the attacked channels.
//! Random kinds draw from a counter-based generator keyed by (seed, window, channel, component, packet), so a run is
//! reproducible and independent of evaluation order.
//!
//! Adding a kind is one file here (its type, its `impl AnomalyKind` and its `pub static DESCRIPTOR`) and one line
//! in the list below; a kind defined outside this crate is added at run time with
//! [`registry::register`](crate::registry::register).

use crate::descriptor::KindDescriptor;

/// Declares the built-in kinds' modules and lists their descriptors, in this order (the order of legends and
/// messages).
macro_rules! built_in_kinds {
    ($($kind:ident),* $(,)?) => {
        $(pub mod $kind;)*

        /// The descriptors of the built-in kinds, in order.
        pub(crate) static BUILT_IN: &[&KindDescriptor] = &[$(&$kind::DESCRIPTOR),*];
    };
}

built_in_kinds! {
    replay,
    hold,
    drop,
    bias,
    ramp,
    scale,
    noise,
}

/// Sampling period of `drop` and redraw period of `noise` when a window gives none, in seconds.
pub const DEFAULT_PACKET_PERIOD: f64 = 0.01;

/// One value for every component, or one per component.
#[derive(Debug, Clone, PartialEq)]
pub struct ComponentValues(pub Vec<f64>);

impl ComponentValues {
    /// The value for component `k` (0-based).
    #[inline]
    pub fn get(&self, k: usize) -> f64 {
        if self.0.len() == 1 { self.0[0] } else { self.0[k] }
    }

    /// The values as kind parameters: `name` for one value, `name1`, `name2`, … (1-based) for one per component.
    pub fn parameters(&self, name: &str) -> Vec<(String, f64)> {
        if self.0.len() == 1 {
            vec![(name.to_string(), self.0[0])]
        } else {
            self.0.iter().enumerate().map(|(k, v)| (format!("{name}{}", k + 1), *v)).collect()
        }
    }

    /// The largest value in magnitude (keeping its sign).
    pub fn largest(&self) -> f64 {
        self.0.iter().copied().fold(0.0, |a: f64, b| if b.abs() > a.abs() { b } else { a })
    }

    /// Checks the number of values against the order of an attacked channel: one, or one per state.
    pub fn check(&self, name: &str, order: usize) -> Result<(), String> {
        match self.0.len() {
            0 => Err(format!("`{name}` is empty; give one value or one per state")),
            1 => Ok(()),
            n if n == order => Ok(()),
            n => Err(format!(
                "`{name}` has {n} values but an attacked channel has {order} states; give one value or {order}"
            )),
        }
    }
}

/// The splitmix64 finaliser: a counter-based generator for reproducible draws (seeded kinds here, generated networks
/// in `resilient-cases`), the same on every platform and thread count.
pub fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A uniform number in (0, 1) determined by its key alone.
fn uniform(key: [u64; 5]) -> f64 {
    let mut h = 0u64;
    for k in key {
        h = splitmix64(h ^ k);
    }
    ((h >> 11) as f64 + 0.5) / (1u64 << 53) as f64
}

/// The packet index of time `t` in a window starting at `start` with period `period` (0 at the start).
fn packet(t: f64, start: f64, period: f64) -> u64 {
    ((t - start) / period + 1e-9).floor().max(0.0) as u64
}

fn packet_times(start: f64, end: f64, period: f64, out: &mut Vec<f64>) {
    // Computed as start + k·period, never by repeated addition; capped so a tiny period cannot flood the plan.
    let count = ((end - start) / period).ceil().min(1e6) as u64;
    out.extend((1..count).map(|k| start + k as f64 * period).filter(|t| *t < end));
}

#[cfg(test)]
mod tests {
    use super::bias::Bias;
    use super::*;
    use crate::AnomalyKind;

    #[test]
    fn component_values_are_checked_against_the_order() {
        let bias = Bias { offsets: ComponentValues(vec![0.1, 0.2, 0.3]) };
        assert!(bias.check_order(3).is_ok());
        assert!(bias.check_order(2).unwrap_err().contains("3 values"));
        assert!(Bias { offsets: ComponentValues(vec![0.5]) }.check_order(4).is_ok());
        assert_eq!(bias.parameters()[2], ("offset3".to_string(), 0.3));
    }
}
