//! The robust term ū_i,3 of the control law and the update law of λ̂_i (eq. 13, 17), and the choice the paper leaves
//! open in it (docs/model.md §3).
//!
//! Eq. 13 and 17 print ū_i,3 = −λ̂_i Ω_i and λ̂_i' = ζ_i z_in Ω_i. The step after eq. 16 needs
//! z_in (η_i − θ*ᵀπ_i) ≤ z_in λ*_i Ω_i, which holds for z_in ≥ 0 only. The design of the approximation-based control
//! the paper builds on (Farrell & Polycarpou, *Adaptive Approximation Based Control*) multiplies both by a switching
//! function s(z_in, Ω_i): sgn(z_in), or its smooth version tanh(z_in Ω_i / ε). Every law here is one such s:
//!
//! * `literal` — s = 1: the paper as printed (the default);
//! * `sign` — s = sgn(z_in): ū_i,3 = −λ̂_i Ω_i sgn(z_in), λ̂_i' = ζ_i |z_in| Ω_i;
//! * `smooth:ε` — s = tanh(z_in Ω_i / ε): ū_i,3 = −λ̂_i Ω_i tanh(z_in Ω_i / ε), λ̂_i' = ζ_i z_in Ω_i tanh(z_in Ω_i / ε).
//!
//! The default ε = 0.05 of `smooth` is chosen so that RK4 at the paper's step dt = 1e-3 resolves the law. Its slope
//! λ̂_i Ω_i² / ε at z_in = 0 is a stiffness the step must resolve: with λ̂ ≈ 7 and Ω = ‖x‖ up to about 3 in the
//! transients, about 1 300 s⁻¹ at ε = 0.05 (h·λ ≈ 1.3, inside RK4's stability interval |hλ| ≤ 2.78) but about
//! 6 300 s⁻¹ at ε = 0.01 (outside it). Measured on `paper:bounded-duration` (Ω = ‖x‖₂): RK4 at dt = 1e-3 and DP5 at
//! rtol 1e-8 agree on every MSE to 1e-6 at ε = 0.05 and to 3e-6 at ε = 0.03, but differ by 1.6e-2 at ε = 0.01, where
//! RK4 chatters (at dt = 3e-4 it agrees with DP5 again). 0.05 keeps a margin over 0.03 for states larger than the
//! paper's. The price is a boundary layer: |a| − a tanh(a/ε) ≤ 0.2785 ε for every a (Polycarpou & Ioannou), so the
//! smooth law leaves V̇_i ≤ −γ Σ_k z_ik² + 0.2785 ε λ*_i, an ultimate bound of order √(0.2785 ε λ*_i / γ) on z_in
//! instead of the sign law's asymptotic convergence; on the paper's scenarios its MSEs lie within 0.025 of the sign
//! law's (docs/model.md §3).

use std::fmt::Debug;

use crate::adaptive::ControlOutput;

/// A robust law: the switching function s(z_in, Ω_i) with ū_i,3 = −λ̂_i Ω_i s and λ̂_i' = ζ_i z_in Ω_i s.
///
/// Implementations must not allocate in [`switching`](Self::switching).
pub trait RobustLaw: Send + Sync + Debug {
    /// s(z_in, Ω_i), in [−1, 1] for the laws of the paper's family.
    fn switching(&self, last_error: f64, bounding_value: f64) -> f64;

    /// True when s jumps where z_in changes sign (the adaptive integrator then holds the mode over each step, locates
    /// each sign change and slides where the field holds z_in at 0, docs/model.md §3).
    fn switches(&self) -> bool {
        false
    }

    /// Its name in summaries and on the command line (`literal`, `sign`, `smooth:0.01`).
    fn describe(&self) -> String;
}

/// The built-in robust laws.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StandardRobustLaw {
    /// s = 1 (eq. 13, 17 as printed).
    Literal,
    /// s = sgn(z_in) (s = 0 at z_in = 0).
    Sign,
    /// s = tanh(z_in Ω_i / ε).
    Smooth {
        /// ε > 0.
        epsilon: f64,
    },
}

impl StandardRobustLaw {
    /// The default ε of [`StandardRobustLaw::Smooth`] (see the module's documentation for why).
    pub const DEFAULT_EPSILON: f64 = 0.05;

    /// Parses `literal`, `sign`, `smooth` (ε = [`DEFAULT_EPSILON`](Self::DEFAULT_EPSILON)) or `smooth:ε`.
    pub fn from_keyword(keyword: &str) -> Result<Self, String> {
        match keyword {
            "literal" => Ok(StandardRobustLaw::Literal),
            "sign" => Ok(StandardRobustLaw::Sign),
            "smooth" => Ok(StandardRobustLaw::Smooth { epsilon: Self::DEFAULT_EPSILON }),
            other => match other.strip_prefix("smooth:") {
                Some(text) => match text.parse::<f64>() {
                    Ok(epsilon) if epsilon.is_finite() && epsilon > 0.0 => Ok(StandardRobustLaw::Smooth { epsilon }),
                    _ => Err(format!("the ε of `smooth:ε` must be a finite number > 0, got `{text}`")),
                },
                None => Err(format!("must be literal, sign, smooth or smooth:ε, got `{other}`")),
            },
        }
    }
}

impl RobustLaw for StandardRobustLaw {
    #[inline]
    fn switching(&self, last_error: f64, bounding_value: f64) -> f64 {
        match *self {
            StandardRobustLaw::Literal => 1.0,
            StandardRobustLaw::Sign => {
                if last_error > 0.0 {
                    1.0
                } else if last_error < 0.0 {
                    -1.0
                } else {
                    0.0
                }
            }
            StandardRobustLaw::Smooth { epsilon } => (last_error * bounding_value / epsilon).tanh(),
        }
    }

    fn switches(&self) -> bool {
        matches!(self, StandardRobustLaw::Sign)
    }

    fn describe(&self) -> String {
        match self {
            StandardRobustLaw::Literal => "literal".into(),
            StandardRobustLaw::Sign => "sign".into(),
            StandardRobustLaw::Smooth { epsilon } => format!("smooth:{epsilon}"),
        }
    }
}

impl ControlOutput {
    /// The same output with the switching factor held at `switching` instead of the law's s (an integrator that
    /// holds the mode of a switching law over a step, or Filippov's equivalent value s_eq ∈ [−1, 1] on the
    /// switching surface): ū_i,3 = −λ̂_i Ω_i s changes by λ̂_i Ω_i (s − `switching`), where `bounding_parameter` is
    /// the λ̂_i the control used. Holding the law's own value returns the output unchanged.
    #[inline]
    pub fn with_switching(self, switching: f64, bounding_parameter: f64) -> ControlOutput {
        if switching == self.switching {
            return self;
        }
        let control = self.control + bounding_parameter * self.bounding_value * (self.switching - switching);
        ControlOutput { control, switching, ..self }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keywords_and_names_round_trip() {
        for text in ["literal", "sign", "smooth:0.01", "smooth:0.5"] {
            assert_eq!(StandardRobustLaw::from_keyword(text).unwrap().describe(), text);
        }
        assert_eq!(
            StandardRobustLaw::from_keyword("smooth").unwrap(),
            StandardRobustLaw::Smooth { epsilon: StandardRobustLaw::DEFAULT_EPSILON }
        );
        for bad in ["smooth:0", "smooth:-1", "smooth:x", "signum", ""] {
            assert!(StandardRobustLaw::from_keyword(bad).is_err(), "{bad}");
        }
    }

    /// s for each law at hand-picked points: tanh(0.3·2/0.01) = tanh(60) = 1 to the last bit; tanh(0.001·2/0.01)
    /// = tanh(0.2) = 0.197375320224904.
    #[test]
    fn switching_functions_by_hand() {
        let smooth = StandardRobustLaw::Smooth { epsilon: 0.01 };
        assert_eq!(StandardRobustLaw::Literal.switching(-0.3, 2.0), 1.0);
        assert_eq!(StandardRobustLaw::Sign.switching(-0.3, 2.0), -1.0);
        assert_eq!(StandardRobustLaw::Sign.switching(0.3, 2.0), 1.0);
        assert_eq!(StandardRobustLaw::Sign.switching(0.0, 2.0), 0.0);
        assert_eq!(smooth.switching(0.3, 2.0), 1.0);
        assert!((smooth.switching(0.001, 2.0) - 0.197_375_320_224_904).abs() < 1e-15);
        assert!((smooth.switching(-0.001, 2.0) + 0.197_375_320_224_904).abs() < 1e-15);
        assert!(StandardRobustLaw::Sign.switches() && !smooth.switches() && !StandardRobustLaw::Literal.switches());
    }

    /// Holding s: u = −λ̂ Ω s + rest, so with λ̂ = 1.5, Ω = 2 and s = 1 → s = −0.25 the control grows by
    /// 1.5 · 2 · 1.25 = 3.75; holding the law's own s changes nothing.
    #[test]
    fn a_held_switching_factor_by_hand() {
        let output = ControlOutput { control: 0.5, last_error: 0.1, bounding_value: 2.0, switching: 1.0 };
        let held = output.with_switching(-0.25, 1.5);
        assert_eq!(held.switching, -0.25);
        assert!((held.control - 4.25).abs() < 1e-15);
        assert_eq!(held.last_error, 0.1);
        assert_eq!(output.with_switching(1.0, 1.5), output);
    }
}
